"""/topology: S1 and S2 as the paper's graphs and matrices, and a builder for any network.

Callbacks read inputs, hand them to the helpers below (which call ``core``) and to
``pages._topology_figures``, and return. The builder's rows are form inputs; the last good network
is kept in a store, so a bad edit or a bad upload shows an alert and loses nothing.
"""

import base64
import json
from dataclasses import dataclass
from enum import StrEnum

import dash
import dash_bootstrap_components as dbc
import numpy as np
from dash import ALL, MATCH, Input, Output, State, callback, ctx, dcc, html

from core import defaults
from core.errors import InerterLabError
from core.network import ELEMENTS, ELEMENT_UNITS, Network, network_from_json
from core.presets import load_preset, preset_ids
from core.response import band_peak, frequency_response
from core.topology import incidence
from pages._components import graph
from pages._topology_figures import PAPER_EQ1, PAPER_EQ13, dmf_figure, matrix_table, network_figure

dash.register_page(__name__, path="/topology", name="Topology", order=4, title="InerterLab · Topology",
                   description="The paper's graphs and node-branch matrices; build any network")


class Ids(StrEnum):
    """Component ids of this page (pattern-matching types carry ``{"type": ..., "row": i}``)."""

    PRESET = "topology-preset"
    ADD = "topology-add"
    UPLOAD = "topology-upload"
    UPLOAD_ALERT = "topology-upload-alert"
    SAVE = "topology-save"
    DOWNLOAD = "topology-download"
    ROWS = "topology-rows"
    OUTPUT_NODE = "topology-output-node"
    ALERT = "topology-alert"
    NETWORK = "topology-network"  # last good Network.to_dict()
    GRAPH = "topology-graph"
    MATRIX = "topology-matrix"
    DMF = "topology-dmf"
    READOUT = "topology-readout"
    NAME = "topology-name"
    ELEMENT = "topology-element"
    VALUE = "topology-value"
    NODE_A = "topology-node-a"
    NODE_B = "topology-node-b"
    SYMBOL = "topology-symbol"
    REMOVE = "topology-remove"


FIELDS = (Ids.NAME, Ids.ELEMENT, Ids.VALUE, Ids.NODE_A, Ids.NODE_B, Ids.SYMBOL)
KEYS = ("name", "element", "value", "node_a", "node_b", "symbol")
BAND = (defaults.DEFAULTS["band.fmin"], defaults.DEFAULTS["band.fmax"])
F_HZ = np.geomspace(0.1, BAND[1], 600)
DEFAULT_PRESET = "s2"


# ------------------------------------------------------------------ helpers (no dash state)


def rows_from_network(network: Network) -> list[dict]:
    """The builder's rows of ``network``: one dict a branch with the keys of :data:`KEYS`."""
    return [
        {"name": b.name, "element": b.element, "value": None if b.element == "source" else b.value,
         "node_a": b.nodes[0], "node_b": b.nodes[1], "symbol": b.symbol}
        for b in network.branches
    ]


def _node(value, where: str) -> int:
    if value is None or value == "":
        raise InerterLabError(f"{where}: a node number is missing; type an integer >= 0")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InerterLabError(f"{where}: node {value!r} is not an integer") from None
    if not number.is_integer():
        raise InerterLabError(f"{where}: node {value!r} is not an integer")
    return int(number)


def network_from_rows(rows: list[dict], output) -> Network:
    """The network of the builder's rows, or InerterLabError naming the row and the fix.

    Parameters
    ----------
    rows : list of dict
        Keys of :data:`KEYS`; ``value`` in the element's unit ([N/m], [N*s/m], [kg]).
    output : int or float
        The response node.
    """
    if not rows:
        raise InerterLabError("the network has no branches; add some or load a preset")
    branches = []
    for i, row in enumerate(rows):
        name = (row.get("name") or "").strip()
        where = f"row {i + 1}" + (f" ({name})" if name else "")
        item = {"name": name, "element": row.get("element"),
                "nodes": [_node(row.get("node_a"), where), _node(row.get("node_b"), where)]}
        if row.get("symbol"):
            item["symbol"] = str(row["symbol"])
        if item["element"] != "source":
            value = row.get("value")
            if value is None or value == "":
                unit = ELEMENT_UNITS.get(item["element"], "")
                raise InerterLabError(f"{where}: the value is missing or not a number [{unit}]")
            item["value"] = float(value)
        branches.append(item)
    sources = [b for b in branches if b["element"] == "source"]
    source_node = max(sources[0]["nodes"]) if sources else 1
    return Network.from_dict({"input": source_node, "output": _node(output, "output node"), "branches": branches})


def network_from_upload(contents: str, filename: str | None) -> Network:
    """The network in an uploaded file (dcc.Upload ``contents``, a base64 data URL)."""
    _, _, data = (contents or "").partition(",")
    try:
        raw = base64.b64decode(data, validate=True)
    except ValueError:
        raise InerterLabError(f"{filename or 'the upload'} could not be decoded; upload the JSON file again") from None
    return network_from_json(raw, source=filename or "the uploaded file")


def new_branch(rows: list[dict]) -> dict:
    """A row to add: the next free letter, a spring between wheel (2) and body (3)."""
    taken = {r.get("name") for r in rows}
    letters = [chr(c) for c in range(ord("A"), ord("Z") + 1)]
    name = next((c for c in letters if c not in taken), f"X{len(rows) + 1}")
    return {"name": name, "element": "spring", "value": 20000.0, "node_a": 2, "node_b": 3, "symbol": ""}


@dataclass(frozen=True)
class BuilderView:
    """Everything the builder shows for one good network."""

    network: dict
    graph: object
    matrix: object
    dmf: object
    readout: object


def _j_text(peak) -> str:
    return "∞ (undamped mode in band)" if peak.unbounded else f"{peak.J:.4f} at {peak.f_peak_hz:.3g} Hz"


def _curve(network: Network):
    num, den = network.transfer_polynomials()
    return frequency_response(num, den, F_HZ).dmf, band_peak(num, den, *BAND)


def builder_view(network: Network) -> BuilderView:
    """Graph, matrix, DMF against S1/S2 (Tab. 2 row 1) and the band peaks of ``network``."""
    dmf, peak = _curve(network)
    s1_dmf, s1_peak = _curve(load_preset("s1").network)
    s2_dmf, s2_peak = _curve(load_preset("s2").network)
    readout = html.Ul(
        [
            html.Li([html.Strong("your network: "), html.Span(_j_text(peak), id=f"{Ids.READOUT}-j")]),
            html.Li(["S1 (Tab. 2 row 1): ", _j_text(s1_peak)]),
            html.Li(["S2 (Tab. 2 row 1): ", _j_text(s2_peak)]),
        ],
        className="list-unstyled small mb-1",
    )
    topo = incidence(network)
    grounded = [b.name for b in network.branches if b.element == "mass"]
    inerters = [b.name for b in network.branches if b.element == "inerter"]
    if not inerters:
        tail = "there is no inerter."
    elif len(inerters) == 1:
        tail = f"the inerter's column {inerters[0]} leaves it empty."
    else:
        tail = f"the inerters' columns {', '.join(inerters)} leave it empty."
    note = html.P(f"Row 0 marks the masses {', '.join(grounded) or '(none)'}; {tail}", className="small text-muted")
    return BuilderView(
        network=network.to_dict(),
        graph=network_figure(network),
        matrix=html.Div([matrix_table(topo, table_id=f"{Ids.MATRIX}-table"), note]),
        dmf=dmf_figure([("S1", F_HZ, s1_dmf), ("S2", F_HZ, s2_dmf), ("your network", F_HZ, dmf)]),
        readout=readout,
    )


# ------------------------------------------------------------------ layout pieces


def branch_row(i: int, row: dict) -> html.Div:
    """One editable branch: name, element, value, two nodes, symbol, remove."""
    def cell(kind, **kw):
        return {"id": {"type": kind, "row": i}, "size": "sm", **kw}

    def named(kind, **kw):  # a name per cell lets a person's browser (and a test) find it
        return {**cell(kind, **kw), "name": f"{kind}-{i}"}

    return html.Div(dbc.Row(
        [
            dbc.Col(dbc.Input(**named(Ids.NAME, value=row["name"], type="text", placeholder="name")), xs=2),
            dbc.Col(dbc.Select(**cell(Ids.ELEMENT, value=row["element"],
                                      options=[{"label": e, "value": e} for e in ELEMENTS])), xs=3),
            dbc.Col(dbc.Input(**named(Ids.VALUE, value=row["value"], type="number", step="any", min=0,
                                     disabled=row["element"] == "source",
                                     placeholder=ELEMENT_UNITS.get(row["element"], ""))), xs=3),
            dbc.Col(dbc.Input(**named(Ids.NODE_A, value=row["node_a"], type="number", step=1, min=0)), xs=1, class_name="px-1"),
            dbc.Col(dbc.Input(**named(Ids.NODE_B, value=row["node_b"], type="number", step=1, min=0)), xs=1, class_name="px-1"),
            dbc.Col(dbc.Input(**named(Ids.SYMBOL, value=row.get("symbol", ""), type="text", placeholder="sym")), xs=1, class_name="px-1"),
            dbc.Col(dbc.Button("×", id={"type": Ids.REMOVE, "row": i}, size="sm", color="outline-danger",
                               title=f"remove branch {row['name']}", n_clicks=0), xs=1),
        ],
        class_name="g-1 mb-1 align-items-center",
    ), className="branch-row", **{"data-branch": row["name"]})


def render_rows(rows: list[dict]) -> list:
    """The form rows under a header."""
    header = dbc.Row(
        [dbc.Col(html.Small(t, className="text-muted"), xs=w) for t, w in
         (("name", 2), ("element", 3), ("value [N/m, N·s/m, kg]", 3), ("node", 1), ("node", 1), ("symbol", 1), ("", 1))],
        class_name="g-1",
    )
    return [header, *(branch_row(i, row) for i, row in enumerate(rows))]


def paper_panel(preset_id: str, figure_label: str, equation: str, printed) -> dbc.Card:
    """One of the paper's layouts: its graph and its matrix beside the matrix as printed."""
    network = load_preset(preset_id).network
    topo = incidence(network)
    same = np.array_equal(topo.matrix, np.array(printed))
    return dbc.Card(
        dbc.CardBody(
            [
                html.H3(f"{network.name.upper()} — {figure_label}", className="h5"),
                dcc.Graph(figure=network_figure(network), config={"displaylogo": False},
                          id=f"topology-paper-{preset_id}", style={"height": "400px"}),
                dbc.Row(
                    [
                        dbc.Col(matrix_table(topo, caption="computed from the network",
                                             table_id=f"topology-matrix-{preset_id}"), xs="auto"),
                        dbc.Col(matrix_table(topo, matrix=printed, caption=f"Eq. ({equation}) as printed"), xs="auto"),
                    ],
                    class_name="g-3",
                ),
                html.Small(
                    f"The two agree entry by entry{'' if same else ' — NOT: check the preset'}.",
                    className="text-success" if same else "text-danger",
                ),
            ]
        ),
        class_name="h-100",
    )


def layout(preset: str = DEFAULT_PRESET, **_query) -> html.Div:
    """The page; ``?preset=<id>`` starts the builder from that preset."""
    start = preset if preset in preset_ids() else DEFAULT_PRESET
    network = load_preset(start).network
    return html.Div(
        [
            html.H2("Topology", className="h3"),
            html.P(
                [
                    "A branch joins two nodes; node 0 is the ground of the inertial space. A mass has one genuine "
                    "terminal, so its column always marks row 0 (",
                    html.Span("orange", style={"backgroundColor": "#f6d7b0", "padding": "0 .25em"}),
                    "). The two-terminal mass m_i — an inerter, branch G — joins two free nodes; its column "
                    "leaves row 0 empty (",
                    html.Span("teal", style={"backgroundColor": "#c9f1e8", "padding": "0 .25em"}),
                    "). That is why it cannot be replaced by a mass.",
                ],
                className="lead fs-6",
            ),
            dbc.Row(
                [
                    dbc.Col(paper_panel("s1", "Fig. 2b", "1", PAPER_EQ1), lg=6, class_name="mb-3"),
                    dbc.Col(paper_panel("s2", "Fig. 8b", "13", PAPER_EQ13), lg=6, class_name="mb-3"),
                ]
            ),
            html.H3("Build a network", className="h4 mt-2"),
            dbc.Row(
                [
                    dbc.Col(
                        [
                            dbc.Row(
                                [
                                    dbc.Col(dbc.Select(id=Ids.PRESET, value=start,
                                                       options=[{"label": load_preset(p).title, "value": p}
                                                                for p in preset_ids()]), xs=12, md=7),
                                    dbc.Col(dbc.Button("Add branch", id=Ids.ADD, color="primary", size="sm", n_clicks=0),
                                            xs="auto"),
                                    dbc.Col(dbc.Button("Save JSON", id=Ids.SAVE, color="secondary", size="sm",
                                                       outline=True, n_clicks=0), xs="auto"),
                                ],
                                class_name="g-2 mb-2 align-items-center",
                            ),
                            dcc.Upload(
                                id=Ids.UPLOAD, accept=".json,application/json", multiple=False,
                                children=html.Div(["Load a network JSON: drop it here or ", html.A("choose a file")]),
                                className="border border-2 rounded text-center small py-2 mb-2",
                                style={"borderStyle": "dashed"},
                            ),
                            dbc.Alert(id=Ids.UPLOAD_ALERT, is_open=False, color="danger", dismissable=True,
                                      class_name="small py-2"),
                            html.Div(render_rows(rows_from_network(network)), id=Ids.ROWS),
                            dbc.InputGroup(
                                [dbc.InputGroupText("output node (the response)", class_name="small"),
                                 dbc.Input(id=Ids.OUTPUT_NODE, type="number", min=1, step=1, value=network.output)],
                                size="sm", class_name="mt-2 w-auto",
                            ),
                            dbc.Alert(id=Ids.ALERT, is_open=False, color="warning", class_name="small py-2 mt-2"),
                            html.Div(id=Ids.MATRIX, className="mt-3"),
                        ],
                        lg=6,
                    ),
                    dbc.Col(
                        [
                            html.Div(id=Ids.READOUT),
                            graph(Ids.DMF, "inerterlab-network-dmf", height="340px"),
                            dcc.Graph(id=Ids.GRAPH, config={"displaylogo": False}, style={"height": "420px"}),
                        ],
                        lg=6,
                    ),
                ]
            ),
            dcc.Store(id=Ids.NETWORK, data=network.to_dict()),
            dcc.Download(id=Ids.DOWNLOAD),
        ]
    )


# ------------------------------------------------------------------ callbacks


def _current_rows(values: list[list]) -> list[dict]:
    return [dict(zip(KEYS, cells)) for cells in zip(*values)]


@callback(
    Output(Ids.ROWS, "children"),
    Output(Ids.OUTPUT_NODE, "value"),
    Output(Ids.UPLOAD_ALERT, "children"),
    Output(Ids.UPLOAD_ALERT, "is_open"),
    Input(Ids.PRESET, "value"),
    Input(Ids.ADD, "n_clicks"),
    Input({"type": Ids.REMOVE, "row": ALL}, "n_clicks"),
    Input(Ids.UPLOAD, "contents"),
    State(Ids.UPLOAD, "filename"),
    State(Ids.OUTPUT_NODE, "value"),
    *(State({"type": kind, "row": ALL}, "value") for kind in FIELDS),
    prevent_initial_call=True,
)
def restructure(preset, _add, removes, contents, filename, output, *values):
    """Rows change shape: a preset, an added or removed branch, an uploaded file."""
    trigger = ctx.triggered_id
    rows = _current_rows(values)
    if trigger == Ids.PRESET:
        network = load_preset(preset).network
        return render_rows(rows_from_network(network)), network.output, None, False
    if trigger == Ids.ADD:
        return render_rows([*rows, new_branch(rows)]), dash.no_update, dash.no_update, dash.no_update
    if trigger == Ids.UPLOAD:
        try:
            network = network_from_upload(contents, filename)
        except InerterLabError as exc:
            return dash.no_update, dash.no_update, f"Not loaded, nothing changed: {exc}", True
        return render_rows(rows_from_network(network)), network.output, None, False
    # A remove button; freshly drawn buttons (n_clicks 0) fire too and must not remove anything.
    if isinstance(trigger, dict) and trigger.get("type") == Ids.REMOVE and ctx.triggered[0]["value"]:
        kept = [row for i, row in enumerate(rows) if i != trigger["row"]]
        return render_rows(kept), dash.no_update, dash.no_update, dash.no_update
    return dash.no_update, dash.no_update, dash.no_update, dash.no_update


@callback(
    Output(Ids.NETWORK, "data"),
    Output(Ids.GRAPH, "figure"),
    Output(Ids.MATRIX, "children"),
    Output(Ids.DMF, "figure"),
    Output(Ids.READOUT, "children"),
    Output(Ids.ALERT, "children"),
    Output(Ids.ALERT, "is_open"),
    Input(Ids.OUTPUT_NODE, "value"),
    *(Input({"type": kind, "row": ALL}, "value") for kind in FIELDS),
)
def rebuild(output, *values):
    """Any edit: the network, its graph, matrix and DMF; a bad network keeps the last good view."""
    try:
        view = builder_view(network_from_rows(_current_rows(values), output))
    except InerterLabError as exc:
        no = dash.no_update
        return no, no, no, no, no, f"Showing the last valid network. {exc}", True
    return view.network, view.graph, view.matrix, view.dmf, view.readout, None, False


@callback(
    Output({"type": Ids.VALUE, "row": MATCH}, "disabled"),
    Input({"type": Ids.ELEMENT, "row": MATCH}, "value"),
)
def source_has_no_value(element):
    """A source prescribes a displacement; it has no value to type."""
    return element == "source"


@callback(
    Output(Ids.DOWNLOAD, "data"),
    Input(Ids.SAVE, "n_clicks"),
    State(Ids.NETWORK, "data"),
    prevent_initial_call=True,
)
def save(_n, network):
    """The last valid network as JSON (the contract of docs/networks.md)."""
    return dcc.send_string(json.dumps(network, indent=2) + "\n", "network.json")
