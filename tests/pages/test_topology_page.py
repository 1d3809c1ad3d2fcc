"""The topology page's model, layout and callbacks called directly, compared with ``core``'s numbers."""

import base64
import json
from contextvars import copy_context

import dash
import numpy as np
import pytest
from dash._callback_context import context_value
from dash._utils import AttributeDict

from app import app  # noqa: F401  (registers the pages)
from core.errors import InerterLabError
from core.network import Network
from core.presets import load_preset, preset_ids
from core.quarter_car.model import quarter_car_band_peak
from core.rational.response import band_peak, evaluate
from core.network.topology import incidence
from pages import _topology_model as model
from pages import topology as page
from pages._ids import TopologyIds as Ids
from pages._topology_figures import PAPER_EQ1, PAPER_EQ13, matrix_table, network_figure, node_positions


def triggered(func, prop_id: str, value, *args):
    """Call a callback as Dash would after ``prop_id`` changed to ``value``."""
    def run():
        context_value.set(AttributeDict(triggered_inputs=[{"prop_id": prop_id, "value": value}]))
        return func(*args)
    return copy_context().run(run)


def columns(rows):
    """The callbacks' per-field lists (names, elements, values, node a, node b, symbols)."""
    return [[row[key] for row in rows] for key in model.KEYS]


def upload_of(text: str) -> str:
    return "data:application/json;base64," + base64.b64encode(text.encode()).decode()


def rows_in(children) -> list[str]:
    """Branch names of the rendered form rows."""
    return [div.to_plotly_json()["props"]["data-branch"] for div in children[1:]]


def walk(component):
    """Every component of a layout tree, depth first."""
    yield component
    children = getattr(component, "children", None)
    for child in children if isinstance(children, (list, tuple)) else [children]:
        if hasattr(child, "to_plotly_json"):
            yield from walk(child)


def by_id(layout, component_id):
    """The component of ``layout`` with ``component_id`` (exactly one)."""
    found = [c for c in walk(layout) if getattr(c, "id", None) == component_id]
    assert len(found) == 1, f"{component_id}: {len(found)} components"
    return found[0]


def table_entries(table) -> list[list[int]]:
    """The 0/1 entries of a matrix table, rows in order."""
    body = table.children[-1]
    return [[int(td.children) for td in tr.children[1:]] for tr in body.children]


S2_ROWS = model.rows_from_network(load_preset("s2").network)


# ------------------------------------------------------------------ the model


@pytest.mark.parametrize("preset_id", preset_ids())
def test_rows_round_trip_every_preset(preset_id):
    network = load_preset(preset_id).network
    back = model.network_from_rows(model.rows_from_network(network), network.output)
    assert back == network


@pytest.mark.parametrize(
    "edit, message, field",
    [
        ({"node_a": None}, "row 2 (B): a node number is missing", "branches[1].nodes"),
        ({"node_a": 2.5}, "row 2 (B): node 2.5 is not an integer", "branches[1].nodes"),
        ({"value": None}, "row 2 (B): the value is missing", "branches[1].value"),
        ({"element": "mass"}, "must be 0", "branches[1].nodes"),
        ({"value": -3.0}, "must be >= 0", "branches[1].value"),
        ({"name": "A"}, "duplicate branch names ['A']", "branches[1].name"),
    ],
)
def test_bad_rows_name_the_problem_and_the_box(edit, message, field):
    rows = [dict(r) for r in S2_ROWS]
    rows[1].update(edit)
    with pytest.raises(InerterLabError) as info:
        model.network_from_rows(rows, 3)
    assert message in str(info.value) and info.value.field == field


def test_invalid_cells_mark_the_row_and_box_of_the_field():
    cells, output = model.invalid_cells("branches[4].nodes", 7)
    assert cells["node_a"] == cells["node_b"] == [False] * 4 + [True] + [False] * 2
    assert not any(cells["value"]) and not output
    cells, output = model.invalid_cells("output", 7)
    assert output and not any(any(v) for v in cells.values())
    assert not any(any(v) for v in model.invalid_cells("branches", 7)[0].values())
    assert not any(any(v) for v in model.invalid_cells(None, 7)[0].values())


def test_new_branch_takes_the_next_free_letter():
    assert model.new_branch(S2_ROWS)["name"] == "H"


def test_reference_curves_are_s1_and_s2_of_tab2_row1():
    # Against the scalar Eq. (17)/(20) band peak at the printed c and m_i, independent of the network.
    s1, s2 = model.reference_curves()
    assert s1.peak.J == pytest.approx(quarter_car_band_peak(30, 350, 230e3, 50e3, 7967, 0, 0, 50)[0], rel=1e-9)
    assert s2.peak.J == pytest.approx(quarter_car_band_peak(30, 350, 230e3, 50e3, 9019, 214.2, 0, 50)[0], rel=1e-9)
    assert (s1.label, s2.label) == ("S1", "S2") and s1.f_hz[0] == pytest.approx(0.1) and s1.f_hz[-1] == 50


# ------------------------------------------------------------------ the live view


def test_rebuild_shows_the_network_and_its_dmf():
    data, graph, matrix, dmf, readout, alert, is_open, output_bad, *invalid = page.rebuild(3, *columns(S2_ROWS))
    network = Network.from_dict(data)
    assert network == load_preset("s2").network
    assert not is_open and alert is None and output_bad is False
    assert invalid == [[False] * 7] * 6
    # The matrix is the network's node-branch matrix (Eq. 13), the readout its exact band peak.
    np.testing.assert_array_equal(table_entries(matrix.children[0]), incidence(network).matrix)
    assert matrix.children[1].children == "Row 0 marks the masses C, D; the inerter's column G leaves it empty."
    j = by_id(readout, Ids.READOUT_J).children
    peak = band_peak(*network.transfer_polynomials(), 0, 50)
    assert j == f"{peak.J:.4f} at {peak.f_peak_hz:.3g} Hz"
    assert [t.name for t in dmf.data] == ["S1", "S2", "your network"]
    # The builder's curve is |x2/x0| of the network, point by point (Eq. 20 via the network).
    curve = dmf.data[-1]
    num, den = network.transfer_polynomials()
    np.testing.assert_allclose(curve.y, np.abs(evaluate(num, den, np.asarray(curve.x))), rtol=1e-12)
    assert band_peak(num, den, 0, 50).J == pytest.approx(1.2451964930564, rel=1e-9)


def test_adding_a_branch_changes_the_dmf():
    children, *_ = triggered(page.restructure, f"{Ids.ADD}.n_clicks", 1,
                             "s2", 1, [0] * 7, None, None, 3, *columns(S2_ROWS))
    assert rows_in(children) == list("ABCDEFGH")
    rows = [*S2_ROWS, model.new_branch(S2_ROWS)]
    before = page.rebuild(3, *columns(S2_ROWS))[3].data[-1].y
    after = page.rebuild(3, *columns(rows))[3].data[-1].y
    assert np.max(np.abs(np.asarray(after) - np.asarray(before))) > 1e-3


def test_a_bad_edit_keeps_the_last_good_view_says_why_and_marks_the_box():
    rows = [dict(r) for r in S2_ROWS]
    rows[2]["node_a"] = 2  # the mass C between 2 and 3: not a mass any more
    out = page.rebuild(3, *columns(rows))
    assert all(item is dash.no_update for item in out[:5])
    assert out[6] is True and "Showing the last valid network" in out[5] and "'C'" in out[5]
    invalid = dict(zip(model.KEYS, out[8:]))
    assert invalid["node_a"] == invalid["node_b"] == [False, False, True, False, False, False, False]
    assert not any(invalid["value"]) and out[7] is False


def test_an_output_node_that_is_no_free_node_marks_the_output_box():
    out = page.rebuild(7, *columns(S2_ROWS))
    assert out[6] is True and "output node 7" in out[5] and out[7] is True


def test_preset_choice_loads_its_rows():
    children, output, _, is_open = triggered(page.restructure, f"{Ids.PRESET}.value", "series_inerter_damper",
                                             "series_inerter_damper", 0, [0] * 7, None, None, 3, *columns(S2_ROWS))
    assert rows_in(children) == list("ABCDEFG") and output == 3 and not is_open


def test_remove_drops_that_row_only_on_a_real_click():
    remove_id = json.dumps({"row": 6, "type": Ids.REMOVE}, separators=(",", ":"))
    args = ("s2", 0, [0] * 7, None, None, 3, *columns(S2_ROWS))
    untouched = triggered(page.restructure, f"{remove_id}.n_clicks", 0, *args)
    assert all(item is dash.no_update for item in untouched)
    children, *_ = triggered(page.restructure, f"{remove_id}.n_clicks", 1, *args)
    assert rows_in(children) == list("ABCDEF")


def test_upload_of_a_good_file_replaces_the_rows():
    text = json.dumps(load_preset("spring_series_inerter_damper").to_dict())
    children, output, alert, is_open = triggered(
        page.restructure, f"{Ids.UPLOAD}.contents", upload_of(text),
        "s2", 0, [0] * 7, upload_of(text), "strut.json", 3, *columns(S2_ROWS))
    assert rows_in(children) == list("ABCDEFGH") and output == 3 and not is_open


@pytest.mark.parametrize(
    "text, message",
    [
        ('{"input": 1, "output": 3, "branches": [', "strut.json is not valid JSON"),
        (json.dumps({"input": 1, "output": 3, "branches": [{"name": "F", "element": "dashpot", "nodes": [0, 1]}]}),
         "unknown element 'dashpot'"),
    ],
)
def test_upload_of_a_bad_file_alerts_and_loses_nothing(text, message):
    children, output, alert, is_open = triggered(
        page.restructure, f"{Ids.UPLOAD}.contents", upload_of(text),
        "s2", 0, [0] * 7, upload_of(text), "strut.json", 3, *columns(S2_ROWS))
    assert children is dash.no_update and output is dash.no_update
    assert is_open is True and "Not loaded, nothing changed" in alert and message in alert


def test_save_downloads_the_last_good_network():
    data = page.rebuild(3, *columns(S2_ROWS))[0]
    sent = page.save(1, data)
    assert sent["filename"] == "network.json"
    assert Network.from_dict(json.loads(sent["content"])) == load_preset("s2").network


def test_value_box_is_disabled_for_the_source_only():
    assert page.source_has_no_value("source") is True
    assert page.source_has_no_value("damper") is False


@pytest.mark.parametrize("query, shown", [("series_inerter_damper", "series_inerter_damper"), ("nope", "s2")])
def test_layout_query_chooses_the_preset_and_ignores_unknown_ones(query, shown):
    layout = page.layout(preset=query)
    network = load_preset(shown).network
    assert by_id(layout, Ids.PRESET).value == shown
    assert rows_in(by_id(layout, Ids.ROWS).children) == [b.name for b in network.branches]
    assert Network.from_dict(by_id(layout, Ids.NETWORK).data) == network
    assert by_id(layout, Ids.OUTPUT_NODE).value == network.output


@pytest.mark.parametrize("table_id, preset_id, printed", [(Ids.S1_MATRIX, "s1", PAPER_EQ1),
                                                          (Ids.S2_MATRIX, "s2", PAPER_EQ13)])
def test_layout_shows_the_paper_matrices_computed_and_printed(table_id, preset_id, printed):
    layout = page.layout()
    computed = by_id(layout, table_id)
    np.testing.assert_array_equal(table_entries(computed), incidence(load_preset(preset_id).network).matrix)
    np.testing.assert_array_equal(table_entries(computed), printed)
    verdicts = [c.children for c in walk(layout) if isinstance(getattr(c, "children", None), str)
                and c.children.startswith("The two agree entry by entry")]
    assert verdicts == ["The two agree entry by entry."] * 2


# ------------------------------------------------------------------ figures and matrices


def marks(table) -> dict:
    """{(node, branch): data-mark} of the highlighted cells of a matrix table."""
    head, body = table.children[-2:]
    names = [th.children[0] for th in head.children.children[1:]]
    out = {}
    for tr in body.children:
        node = int(tr.children[0].children)
        for name, td in zip(names, tr.children[1:]):
            props = td.to_plotly_json()["props"]
            if "data-mark" in props:
                out[(node, name)] = props["data-mark"]
    return out


def test_s2_matrix_highlights_the_masses_in_row_0_and_not_the_inerter():
    found = marks(matrix_table(incidence(load_preset("s2").network)))
    assert found[(0, "C")] == found[(0, "D")] == "mass-ground"
    assert found[(0, "G")] == "inerter-ground"
    assert {k for k, v in found.items() if v == "inerter"} == {(1, "G"), (2, "G"), (3, "G")}


@pytest.mark.parametrize("preset_id, printed", [("s1", PAPER_EQ1), ("s2", PAPER_EQ13)])
def test_printed_matrices_are_the_computed_ones(preset_id, printed):
    np.testing.assert_array_equal(incidence(load_preset(preset_id).network).matrix, printed)


def test_graph_draws_masses_to_ground_and_the_inerter_between_free_nodes():
    network = load_preset("s2").network
    fig = network_figure(network)
    pos = node_positions(network)
    traces = {t.name: t for t in fig.data if t.name}
    mass_x = [x for x in traces["mass"].x if x is not None]
    mass_y = [y for y in traces["mass"].y if y is not None]
    ends = set(zip(mass_x[::41] + mass_x[40::41], mass_y[::41] + mass_y[40::41]))
    assert pos[0] in {(round(x, 9), round(y, 9)) for x, y in ends}
    inerter = [(x, y) for x, y in zip(traces["inerter"].x, traces["inerter"].y) if x is not None]
    assert {inerter[0], inerter[-1]} == {pos[2], pos[3]}


# ------------------------------------------------------------------ a network linked from /catalogue


def catalogue_network() -> Network:
    """A network the catalogue builds and links (its strut s(b,p(c,k)) in a quarter car)."""
    from core.catalogue.build import strut_network
    from core.catalogue.structures import Strut

    car = {"m1": 30.0, "m2": 350.0, "k1": 230e3, "k2": 50e3}
    return strut_network(Strut.parse("s(b,p(c,k))"), {"b": 900.0, "c": 8000.0, "kb": 3e4}, car)


def form_columns(layout) -> list[list]:
    """The builder's per-box lists as the page lays them out (the callbacks' inputs)."""
    boxes = [c for c in walk(layout) if isinstance(getattr(c, "id", None), dict)]
    return [[c.value for c in sorted((b for b in boxes if b.id["type"] == kind), key=lambda b: b.id["row"])]
            for kind in page.FIELDS]


def test_a_linked_network_opens_the_builder_on_it():
    from pages._links import encode_network

    network = catalogue_network()
    layout = page.layout(network=encode_network(network.to_dict()))
    cols = form_columns(layout)
    # The rows are the network's branches, the store the network, the alert closed.
    assert [dict(zip(model.KEYS, cells)) for cells in zip(*cols)] == model.rows_from_network(network)
    assert [b.name for b in network.branches] == cols[0]
    assert [b.value for b in network.branches if b.element != "source"] == [v for v in cols[2] if v is not None]
    assert Network.from_dict(by_id(layout, Ids.NETWORK).data) == network
    assert by_id(layout, Ids.OUTPUT_NODE).value == network.output
    assert by_id(layout, Ids.UPLOAD_ALERT).is_open is False
    # The first rebuild (from those boxes) shows that network's DMF and band peak.
    data, _, _, dmf, readout, _, is_open, *_ = page.rebuild(network.output, *cols)
    assert Network.from_dict(data) == network and not is_open
    num, den = network.transfer_polynomials()
    curve = dmf.data[-1]
    np.testing.assert_allclose(curve.y, np.abs(evaluate(num, den, np.asarray(curve.x))), rtol=1e-12)
    assert by_id(readout, Ids.READOUT_J).children == model.peak_text(band_peak(num, den, 0, 50))


@pytest.mark.parametrize(
    "link, message",
    [
        ("%%%not-base64", "not URL-safe base64 of a network's JSON"),
        ("eyJpbnB1dCI6IDF9", "branches"),  # {"input": 1}
    ],
)
def test_a_bad_link_alerts_naming_the_problem_and_keeps_the_default(link, message):
    layout = page.layout(network=link)
    alert = by_id(layout, Ids.UPLOAD_ALERT)
    assert alert.is_open is True and "The linked network was not loaded" in alert.children
    assert message in alert.children
    default = load_preset(model.DEFAULT_PRESET).network
    assert Network.from_dict(by_id(layout, Ids.NETWORK).data) == default
    assert form_columns(layout)[0] == [b.name for b in default.branches]


def test_an_invalid_linked_network_names_its_fault():
    from pages._links import encode_network

    bad = load_preset("s2").network.to_dict()
    bad = {**bad, "branches": [dict(b, element="dashpot") if b["name"] == "F" else b for b in bad["branches"]]}
    alert = by_id(page.layout(network=encode_network(bad)), Ids.UPLOAD_ALERT)
    assert alert.is_open is True and "unknown element 'dashpot'" in alert.children
