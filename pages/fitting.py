"""/fitting: upload rig recordings, identify inertance, damping and friction by both methods, plot them.

State lives in three stores: the uploaded files (by file name, the key of their bytes kept on the
server by pages/_upload_store.py), what is known about them (previews, order, which are fitted) and
the column/unit choice per file. Callbacks read those, hand the work to ``core.recording``/
``core.fitting`` and ``pages._fitting_figures``, and return.
A file or a choice that cannot be read shows an alert; the last good files and results stay.
"""


import math
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

import dash
import dash_bootstrap_components as dbc
from dash import ALL, Input, Output, State, callback, clientside_callback, ctx, dcc, html

from core.defaults import DEFAULTS
from core.errors import InerterLabError
from core.fitting import dynamic_mass_curve, fit_least_squares, fitted_curves, results_csv
from core.recording import ROLES, field_name, preview_table, read_recording, split_unit, unit_factor
from core.serialize import dumps
from pages import _fitting_figures as figures
from pages import _upload_store as upload_store
from pages._components import graph

dash.register_page(__name__, path="/fitting", name="Fitting", order=5, title="InerterLab · Rig-data fitting",
                   description="Identify inertance, damping and friction from test-rig recordings")


class Ids(StrEnum):
    """Ids of this page (kept here, not in pages/_ids.py, which belongs to the app shell)."""

    UPLOAD = "fitting-upload"
    REJECTED = "fitting-rejected"  # files the browser refused for size: {"files": [{name, size}], "at": ms}
    LISTENER = "fitting-listener"
    EXAMPLE = "fitting-example"
    LOAD_EXAMPLE = "fitting-load-example"
    CLEAR = "fitting-clear"
    FILES = "fitting-files"  # {file name: key of its bytes in pages._upload_store}
    META = "fitting-meta"  # {"order", "previews", "problems", "current", "included", "fresh"}
    SETTINGS = "fitting-settings"  # {file name: {role: {"col": header, "unit": unit}}}
    RESULT = "fitting-result"  # {"names", "csv", "json"} of the last good fit
    UPLOAD_ALERT = "fitting-upload-alert"
    SIZE_ALERT = "fitting-size-alert"
    FIT_ALERT = "fitting-fit-alert"
    CURRENT = "fitting-current"
    INCLUDE = "fitting-include"
    # Pattern-matching types: {"type": COL, "role": "time"} and {"type": UNIT, "role": "time"}.
    COL = "fitting-col"
    UNIT = "fitting-unit"
    PREVIEW = "fitting-preview"
    FINDING = "fitting-finding"
    PAPER_CARD = "fitting-paper"
    LSQ_CARD = "fitting-lsq"
    WARNINGS = "fitting-warnings"
    GRAPH_X = "fitting-graph-x"
    GRAPH_F = "fitting-graph-force"
    GRAPH_RESIDUAL = "fitting-graph-residual"
    GRAPH_LOOP = "fitting-graph-loop"
    GRAPH_FREQ = "fitting-graph-frequency"
    GRAPH_DYNAMIC = "fitting-graph-dynamic-mass"
    CSV = "fitting-csv-button"
    JSON = "fitting-json-button"
    DOWNLOAD_CSV = "fitting-download-csv"
    DOWNLOAD_JSON = "fitting-download-json"


EXAMPLES_DIR = Path(__file__).resolve().parent.parent / "examples"

#: The shipped recordings (scripts/make_examples.py writes them from these parameters; examples/README.md).
EXAMPLES = {
    "paper_eq9_eq12.csv": (
        "The paper's own signals",
        "Eq. (9) x₀ = 0.9152 sin(0.0999 t − 5.5103) + 14.3425 mm and Eq. (12) F₀ = −311.6868 sin(0.0999 t − 0.5505) N, "
        "t in ms; 5 periods, no noise.",
    ),
    "paper_eq9_eq12_noisy.csv": (
        "The paper's signals with noise",
        "The same, 20 periods, with white noise sized to the paper's Δ₁ = 0.0358 mm and Δ₂ = 41.57 N.",
    ),
    "rig_realistic.csv": (
        "A realistic rig recording",
        "b = 28.5 kg, c = 1200 N·s/m, f_c = 35 N at 4 Hz (x amplitude 4.894 mm), offsets and noise, "
        "force in kN, semicolons, two broken rows.",
    ),
    "stepped_sine.tsv": (
        "A stepped sine (several frequencies)",
        "b = 30 kg, c = 800 N·s/m, k = 20 kN/m; 5 cycles each at 2, 3, 5, 8, 12 Hz; tab-delimited, t in s.",
    ),
}
DEFAULT_EXAMPLE = "paper_eq9_eq12.csv"

#: Unit choices per role, as the pickers show them (``read_recording`` takes these spellings).
UNIT_OPTIONS = {"time": ("s", "ms", "us"), "displacement": ("m", "mm", "um"), "force": ("N", "kN")}
UNIT_LABELS = {"us": "µs", "um": "µm"}
ROLE_LABELS = {"time": "Time", "displacement": "Displacement x", "force": "Force F"}
PREVIEW_ROWS = 8
MAX_BYTES = DEFAULTS["fitting.max_upload_bytes"]

#: The page's name for each field an engine error can carry (the CLI adds its flag instead).
FIELD_LABELS = {field_name(role, kind): f"the {label} {kind.replace('col', 'column')} picker"
                for role, label in (("time", "Time"), ("displacement", "Displacement"), ("force", "Force"))
                for kind in ("col", "unit")}


def page_message(exc: Exception) -> str:
    """An engine error with the page's label of its field (``... (the Time column picker)``)."""
    label = FIELD_LABELS.get(getattr(exc, "field", None))
    return f"{exc} ({label})" if label else str(exc)


def _mb(n_bytes: float) -> str:
    return f"{n_bytes / 1e6:.1f} MB"


# --------------------------------------------------------------------------------------------------
# Files: what an upload or an example adds to the stores
# --------------------------------------------------------------------------------------------------


data_url = upload_store.data_url


def example_data_url(name: str) -> str:
    """The data URL of the shipped example ``name`` (one of :data:`EXAMPLES`)."""
    if name not in EXAMPLES:
        raise InerterLabError(f"no example named {name!r}; choose one of {', '.join(EXAMPLES)}")
    return data_url((EXAMPLES_DIR / name).read_bytes())


def unit_option(role: str, unit: str | None) -> str | None:
    """The picker option meaning the same as ``unit`` as written in a header (None if unknown)."""
    if unit is None:
        return None
    try:
        factor = unit_factor(role, unit)
    except InerterLabError:
        return None
    return next((u for u in UNIT_OPTIONS[role] if unit_factor(role, u) == factor), None)


def default_settings(preview: dict) -> dict:
    """Column and unit per role as the preview guessed them; no unit in the header means SI."""
    settings = {}
    for role in ROLES:
        col = preview["roles"].get(role)
        written = preview["units"].get(role)
        settings[role] = {"col": col, "unit": UNIT_OPTIONS[role][0] if written is None else unit_option(role, written)}
    return settings


def read_kwargs(settings: dict) -> dict:
    """``read_recording`` keyword arguments of one file's settings."""
    flag = {"time": "time", "displacement": "disp", "force": "force"}
    out = {}
    for role in ROLES:
        choice = settings.get(role, {})
        out[f"{flag[role]}_col"] = choice.get("col")
        out[f"{flag[role]}_unit"] = choice.get("unit")
    return out


@dataclass(frozen=True)
class Added:
    """The outcome of adding files: the new stores and what to tell the user."""

    files: dict
    meta: dict
    messages: list
    color: str


def empty_meta() -> dict:
    """The file bookkeeping before anything is loaded."""
    return {"order": [], "previews": {}, "problems": {}, "current": None, "included": [], "fresh": []}


def add_files(files: dict | None, meta: dict | None, uploads: list[tuple[str, str]]) -> Added:
    """Add ``uploads`` (file name, data URL) to the stores; a file that cannot be read is refused.

    A readable table whose automatic reading fails (a column not found, an unknown unit) is kept but
    not fitted: the pickers can fix it. Previously loaded files are kept in every case.
    """
    files = dict(files or {})
    meta = {**empty_meta(), **(meta or {})}
    order, previews, problems = list(meta["order"]), dict(meta["previews"]), dict(meta["problems"])
    good, fixable, refused = [], [], []
    for name, contents in uploads:
        try:
            raw = upload_store.bytes_from_data_url(contents)
            preview = preview_table(raw, n_rows=PREVIEW_ROWS, max_bytes=MAX_BYTES).to_dict()
        except InerterLabError as exc:
            refused.append(html.Li([html.Strong(name), f": {page_message(exc)}"]))
            continue
        preview["name"] = name
        try:
            read_recording(raw, name=name, max_bytes=MAX_BYTES, **read_kwargs(default_settings(preview)))
            problems[name] = None
            good.append(name)
        except InerterLabError as exc:
            problems[name] = page_message(exc)
            fixable.append(name)
        # The bytes stay on the server; the browser store gets their key, not 67 MB of base64.
        files[name] = upload_store.put(raw)
        previews[name] = preview
        if name not in order:
            order.append(name)
    meta.update(order=order, previews=previews, problems=problems, fresh=good + fixable)
    if good or fixable:
        meta["current"] = (good + fixable)[-1]
    if good:
        # A new batch is what the user means to fit; older files stay loaded, unticked.
        meta["included"] = good
    messages = []
    if refused:
        messages.append(html.Div([html.Strong("Not loaded: "), html.Ul(refused, className="mb-1")]))
    if fixable:
        messages.append(html.Ul([
            html.Li([html.Strong(name), f" is loaded but not fitted: {problems[name]}. Choose its columns "
                     "and units below, then tick it under 'Fit together'."]) for name in fixable
        ], className="mb-1"))
    if (refused or fixable) and good:
        messages.append(html.Div(f"Loaded and fitted: {', '.join(good)}.", className="small"))
    elif refused and order:
        messages.append(html.Div(f"Still loaded: {', '.join(order)}.", className="small"))
    return Added(files, meta, messages, "danger" if refused else "warning")


# --------------------------------------------------------------------------------------------------
# The fit and what the page shows of it
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FitView:
    """Everything the fit callback shows for one good fit."""

    finding: object
    paper_card: object
    lsq_card: object
    warnings: object
    fig_x: object
    fig_force: object
    fig_residual: object
    fig_loop: object
    fig_frequency: object
    fig_dynamic: object
    result: dict


def _num(value: float | None, digits: int = 4, unit: str = "") -> str:
    if value is None or not math.isfinite(value):
        return "–"
    text = f"{value:.{digits}g}"
    if "e" in text:
        text = f"{value:.{digits - 1}e}"
    return f"{text} {unit}".strip()


def _row(label, value, hint=None) -> html.Tr:
    cells = [html.Th(label, className="fw-normal"), html.Td(value, className="number text-end")]
    return html.Tr(cells + [html.Td(hint or "", className="small text-muted")])


def paper_card(result) -> dbc.Card:
    """The paper's amplitude-ratio method (Eq. 7-12), in the units the paper prints."""
    header = dbc.CardHeader([html.Strong("The paper's method"), " — amplitude ratio, Eq. (7)–(12)"])
    paper = result.paper
    if paper is None:
        body = dbc.CardBody(html.P(
            "Several frequencies: the ratio m_i = |F|/|ẍ| needs one sinusoid, so it is given per frequency "
            "(the dynamic mass, plotted below against the ideal inerter).", className="small mb-0"))
        return dbc.Card([header, body], class_name="h-100")
    p = paper.in_units("ms", "mm")
    rows = [
        _row("m_i = |F₀| / (n₁ n₂²)", html.Strong(_num(paper.inertance, 4, "kg")), "Eq. (10)"),
        _row("n₁", _num(p["n1"], 5, "mm"), "amplitude of x₀, Eq. (9)"),
        _row("n₂", _num(p["n2"], 4, "rad/ms"), f"= {_num(paper.frequency, 4, 'Hz')}"),
        _row("n₃", _num(p["n3"], 5, "rad"), "phase of x₀"),
        _row("n₄", _num(p["n4"], 6, "mm"), "mean of x₀"),
        _row("F₀ amplitude", _num(paper.force_amplitude, 5, "N"), "Eq. (12)"),
        _row("Δ₁ mean absolute error", _num(p["delta1"], 3, "mm"), "Eq. (8)"),
        _row("Δ₂ mean absolute error", _num(paper.delta2, 4, "N"), "Eq. (11)"),
    ]
    note = html.P(
        "Δ₁, Δ₂ are mean absolute errors: Eq. (8) and (11) sum √((x₀ − x)²) = |x₀ − x|, although the paper "
        "calls them mean square errors. The ratio counts every force that is not in phase with ẍ as inertance.",
        className="small text-muted mb-0")
    table = dbc.Table(html.Tbody(rows), size="sm", borderless=True, class_name="table-compare mb-2")
    return dbc.Card([header, dbc.CardBody([table, note])], class_name="h-100")


def _interval(result, name: str, digits: int = 4) -> str:
    ci = result.ci95.get(name)
    return "" if ci is None else f"95 %: {_num(ci[0], digits)} … {_num(ci[1], digits)}"


def lsq_card(result) -> dbc.Card:
    """Least squares on F = b ẍ + c ẋ + f_c sgn(ẋ) + F₀ (+ k x)."""
    header = dbc.CardHeader([html.Strong("Least squares"), " — F = b ẍ + c ẋ + f_c sgn(ẋ) + F₀",
                             " + k x" if result.stiffness is not None else ""])
    if result.stiffness is None:
        stiffness = html.Span("not identifiable at one frequency", className="text-muted")
        k_hint = "k x and b ẍ are the same signal; b is b − k/ω²"
    else:
        stiffness, k_hint = _num(result.stiffness, 5, "N/m"), _interval(result, "stiffness", 5)
    phase = result.phase_force_vs_acceleration
    rows = [
        _row("inertance b", html.Strong(_num(result.inertance, 4, "kg")), _interval(result, "inertance")),
        _row("damping c", html.Strong(_num(result.damping, 4, "N·s/m")), _interval(result, "damping")),
        _row("friction f_c", _num(result.friction, 3, "N"), _interval(result, "friction", 3)),
        _row("stiffness k", stiffness, k_hint),
        _row("force offset F₀", ", ".join(_num(v, 4) for v in result.force_offset) + " N", "one per file"),
        _row("R²", f"{result.r2:.6f}", f"residual RMS {_num(result.residual_rms, 3, 'N')}"),
        _row("phase of F against ẍ", "–" if phase is None else f"{math.degrees(phase):.1f}°",
             "0° inerter, −90° damper"),
    ]
    note = html.P(f"{result.n_samples} samples; intervals assume white residuals (Student's t).",
                  className="small text-muted mb-0")
    table = dbc.Table(html.Tbody(rows), size="sm", borderless=True, class_name="table-compare mb-2")
    return dbc.Card([header, dbc.CardBody([table, note])], class_name="h-100")


def finding(result) -> dbc.Alert | None:
    """The plain statement of what the two methods disagree on, when they do (> 5 %)."""
    paper = result.paper
    if paper is None:
        return dbc.Alert(
            [html.Strong("Several frequencies. "),
             f"Jointly b = {_num(result.inertance, 4, 'kg')}, c = {_num(result.damping, 4, 'N·s/m')}"
             + (f", k = {_num(result.stiffness, 5, 'N/m')}" if result.stiffness is not None else "")
             + ". The dynamic mass |F|/|ẍ| (the paper's m_i at each frequency) changes with f, while an ideal "
               "inerter's would be flat at b."],
            color="info", class_name="py-2 mb-3")
    if abs(result.inertance - paper.inertance) <= 0.05 * abs(paper.inertance):
        return dbc.Alert([html.Strong("Both methods agree: "),
                          f"m_i = {_num(paper.inertance, 4, 'kg')}, b = {_num(result.inertance, 4, 'kg')}."],
                         color="success", class_name="py-2 mb-3")
    lag = -math.degrees(paper.phase_force_vs_acceleration)
    return dbc.Alert(
        [html.Strong("The ratio counted damping as inertance. "),
         f"The paper's amplitude ratio gives m_i = {_num(paper.inertance, 4, 'kg')}; least squares splits the "
         f"force into an in-phase part b = {_num(result.inertance, 4, 'kg')} and damping "
         f"c = {_num(result.damping / 1e3, 3, 'kN·s/m')}. F lags ẍ by {lag:.1f}° (an inerter's force is in "
         "phase with ẍ, a damper's lags by 90°), so the ratio |F|/|ẍ| folds the damping into 'inertance'."],
        color="warning", class_name="py-2 mb-3")


def fit_view(files: dict, settings: dict, included: list[str], current: str | None) -> FitView:
    """Read the ticked files with their settings, fit them together, and build what the page shows.

    Raises
    ------
    InerterLabError
        A file cannot be read with its settings, or the fit is impossible.
    """
    recordings = []
    for name in included:
        try:
            raw = upload_store.get(files[name])
            recordings.append(read_recording(raw, name=name, max_bytes=MAX_BYTES, **read_kwargs(settings.get(name, {}))))
        except InerterLabError as exc:
            raise InerterLabError(f"{name}: {page_message(exc)}") from exc
    result = fit_least_squares(recordings)
    index = included.index(current) if current in included else 0
    curves = fitted_curves(recordings[index], result, index=index)
    title = included[index] + (f" ({index + 1} of {len(included)})" if len(included) > 1 else "")
    several = len(result.frequencies) > 1
    return FitView(
        finding=finding(result),
        paper_card=paper_card(result),
        lsq_card=lsq_card(result),
        warnings=html.Ul([html.Li(w) for w in result.warnings], className="small text-muted mb-0"),
        fig_x=figures.displacement_figure(curves, title),
        fig_force=figures.force_figure(curves, title),
        fig_residual=figures.residual_figure(curves),
        fig_loop=figures.loop_figure(curves, result, index),
        fig_frequency=(figures.frequency_figure(result) if several else figures.empty_figure(
            "b(f) and c(f) need several frequencies: a stepped sine, or several files ticked together")),
        fig_dynamic=figures.dynamic_mass_figure(dynamic_mass_curve(result)),
        result={"names": list(included), "csv": results_csv(result), "json": dumps(result.to_dict())},
    )


def empty_view() -> FitView:
    """What the page shows before any file is fitted."""
    blank = figures.empty_figure("Upload a recording or load an example")
    hint = html.P("No recording fitted yet.", className="text-muted small mb-0")
    return FitView(None, hint, hint, None, blank, blank, blank, blank, blank, blank, {})


# --------------------------------------------------------------------------------------------------
# Layout
# --------------------------------------------------------------------------------------------------


def _upload_card(example: str) -> dbc.Card:
    return dbc.Card(
        [
            dbc.CardHeader("Recordings", class_name="small fw-semibold"),
            dbc.CardBody(
                [
                    dcc.Upload(
                        id=Ids.UPLOAD, multiple=True, max_size=MAX_BYTES,
                        children=html.Div([html.Div("Drag and drop CSV files here", className="fw-semibold"),
                                           html.Div(["or ", html.A("choose files"), " · several allowed · ",
                                                     f"up to {MAX_BYTES / 1e6:.0f} MB each"],
                                                    className="small text-muted")]),
                        className="fitting-drop text-center p-3 mb-2",
                        style={"border": "2px dashed #b4bcc2", "borderRadius": "0.5rem", "cursor": "pointer"},
                        style_active={"borderColor": "#18bc9c", "background": "#d1f2eb"},
                    ),
                    html.Div("Columns time, displacement, force with units in brackets: t [ms], x (mm), "
                             "Force (kN). Any order, delimiter sniffed.", className="small text-muted mb-2"),
                    dbc.Label("Load an example", html_for=Ids.EXAMPLE, class_name="small fw-semibold mb-0"),
                    dbc.InputGroup(
                        [
                            dbc.Select(id=Ids.EXAMPLE, value=example, size="sm",
                                       options=[{"label": title, "value": name}
                                                for name, (title, _) in EXAMPLES.items()]),
                            dbc.Button("Load", id=Ids.LOAD_EXAMPLE, color="primary", size="sm"),
                        ],
                        size="sm", class_name="mb-1",
                    ),
                    html.Div(id=f"{Ids.EXAMPLE}-note", className="small text-muted mb-2"),
                    dbc.Label("Fit together", html_for=Ids.INCLUDE, class_name="small fw-semibold mb-0"),
                    dbc.Checklist(id=Ids.INCLUDE, options=[], value=[], class_name="small"),
                    dbc.Button("Remove all files", id=Ids.CLEAR, color="link", size="sm", class_name="p-0 mt-1"),
                ]
            ),
        ],
        class_name="mb-3",
    )


def _picker_card() -> dbc.Card:
    rows = []
    for role in ROLES:
        rows.append(dbc.Row(
            [
                dbc.Col(dbc.Label(ROLE_LABELS[role], class_name="small mb-0"), xs=4, class_name="pt-1"),
                dbc.Col(dcc.Dropdown(id={"type": Ids.COL, "role": role}, options=[], clearable=False,
                                     placeholder="column…", className="small"), xs=5),
                dbc.Col(dcc.Dropdown(id={"type": Ids.UNIT, "role": role}, clearable=False, placeholder="unit",
                                     options=[{"label": UNIT_LABELS.get(u, u), "value": u}
                                              for u in UNIT_OPTIONS[role]], className="small"), xs=3),
            ],
            class_name="g-1 mb-1",
        ))
    return dbc.Card(
        [
            dbc.CardHeader("Columns and units", class_name="small fw-semibold"),
            dbc.CardBody(
                [
                    dbc.Label("File", html_for=Ids.CURRENT, class_name="small mb-0"),
                    dcc.Dropdown(id=Ids.CURRENT, options=[], clearable=False, placeholder="no file loaded",
                                 className="small mb-2"),
                    *rows,
                    html.Div("Prefilled from the header; a change refits at once.", className="small text-muted"),
                ]
            ),
        ],
        class_name="mb-3",
    )


def _figure_block(title: str, graph_id: str, filename: str, height: str = "390px") -> html.Div:
    return html.Div([html.H3(title, className="h6 mb-0 mt-2"), graph(graph_id, filename, height=height)])


def _initial_stores(example: str | None) -> tuple[dict, dict]:
    """The stores when the URL asks for an example (``/fitting?example=stepped_sine.tsv``)."""
    if example not in EXAMPLES:
        return {}, empty_meta()
    added = add_files({}, empty_meta(), [(example, example_data_url(example))])
    return added.files, added.meta


def layout(example: str | None = None, **_query) -> html.Div:
    """The fitting page; ``?example=<file>`` loads one of the shipped recordings at once."""
    files, meta = _initial_stores(example)
    return html.Div(
        [
            dcc.Store(id=Ids.FILES, data=files),
            dcc.Store(id=Ids.META, data=meta),
            dcc.Store(id=Ids.SETTINGS, data={}),
            dcc.Store(id=Ids.RESULT, data={}),
            dcc.Store(id=Ids.REJECTED),
            dcc.Store(id=Ids.LISTENER),
            html.H2("Rig-data fitting", className="h3"),
            html.P(
                "Upload a test-rig recording of the relative displacement x(t) and the force F(t) (Section 3, "
                "Fig. 6–7) and identify the device by two methods side by side: the paper's amplitude ratio "
                "m_i = |F|/|ẍ| (Eq. 7–12) and least squares on F = b ẍ + c ẋ + f_c sgn(ẋ) + F₀.",
                className="text-muted",
            ),
            dbc.Alert(
                [html.Strong("What the paper's own signals show. "),
                 "Fitted to Eq. (9) and (12), the amplitude ratio gives m_i = 34.12 kg, as the paper reports; "
                 "least squares gives b ≈ 8.4 kg of inertance and c ≈ 3.3 kN·s/m of damping. The force lags the "
                 "acceleration by 76°, so the ratio counted the damping as inertance. Load the example "
                 "'The paper's own signals' to see it."],
                color="light", class_name="small py-2", id="fitting-paper-note",
            ),
            dbc.Row(
                [
                    dbc.Col([_upload_card(example if example in EXAMPLES else DEFAULT_EXAMPLE), _picker_card()], lg=4),
                    dbc.Col(
                        [
                            dbc.Alert(id=Ids.SIZE_ALERT, color="danger", is_open=False, dismissable=True,
                                      class_name="py-2 small"),
                            dbc.Alert(id=Ids.UPLOAD_ALERT, color="danger", is_open=False, dismissable=True,
                                      class_name="py-2 small"),
                            dbc.Alert(id=Ids.FIT_ALERT, color="danger", is_open=False, class_name="py-2 small"),
                            html.Div(id=Ids.FINDING),
                            dbc.Row(
                                [dbc.Col(html.Div(id=Ids.PAPER_CARD), md=6, class_name="mb-2"),
                                 dbc.Col(html.Div(id=Ids.LSQ_CARD), md=6, class_name="mb-2")],
                                class_name="g-2",
                            ),
                            html.Div(
                                [
                                    dbc.Button("Download results CSV", id=Ids.CSV, size="sm", color="secondary",
                                               class_name="me-2", disabled=True),
                                    dbc.Button("Download results JSON", id=Ids.JSON, size="sm", color="secondary",
                                               disabled=True),
                                    dcc.Download(id=Ids.DOWNLOAD_CSV),
                                    dcc.Download(id=Ids.DOWNLOAD_JSON),
                                ],
                                className="mb-2",
                            ),
                            html.Details([html.Summary("Notes of the fit", className="small"),
                                          html.Div(id=Ids.WARNINGS)], className="mb-2"),
                        ],
                        lg=8,
                    ),
                ]
            ),
            dbc.Row(
                [
                    dbc.Col(_figure_block("Displacement: measured and fitted (Fig. 7a)", Ids.GRAPH_X,
                                          "inerterlab-fit-displacement"), lg=6),
                    dbc.Col(_figure_block("Force: measured and both models (Fig. 7b)", Ids.GRAPH_F,
                                          "inerterlab-fit-force"), lg=6),
                    dbc.Col(_figure_block("Force residuals", Ids.GRAPH_RESIDUAL, "inerterlab-fit-residuals"), lg=6),
                    dbc.Col(_figure_block("Force against acceleration", Ids.GRAPH_LOOP, "inerterlab-fit-loop"), lg=6),
                    dbc.Col(_figure_block("b(f) and c(f)", Ids.GRAPH_FREQ, "inerterlab-fit-frequency"), lg=6),
                    dbc.Col(_figure_block("Dynamic mass against the ideal inerter", Ids.GRAPH_DYNAMIC,
                                          "inerterlab-fit-dynamic-mass"), lg=6),
                ],
                class_name="g-3",
            ),
            html.H3("Preview of the file", className="h6 mt-3"),
            html.Div(id=Ids.PREVIEW),
        ]
    )


# --------------------------------------------------------------------------------------------------
# Callbacks
# --------------------------------------------------------------------------------------------------

# dcc.Upload drops a file above max_size without telling the server; this listener (installed once
# per browser window) reports such files to the REJECTED store, so the page can say so.
clientside_callback(
    f"""
    function(_id) {{
        if (!window.inerterlabFittingListener) {{
            window.inerterlabFittingListener = true;
            const report = function (event) {{
                const target = event.target;
                if (!target || !target.closest || !target.closest('#{Ids.UPLOAD}')) {{ return; }}
                const list = (event.dataTransfer && event.dataTransfer.files) || target.files || [];
                const big = Array.from(list).filter(f => f.size > {MAX_BYTES});
                if (big.length) {{
                    window.dash_clientside.set_props('{Ids.REJECTED}', {{data: {{
                        files: big.map(f => ({{name: f.name, size: f.size}})), at: Date.now()}}}});
                }}
            }};
            document.addEventListener('change', report, true);
            document.addEventListener('drop', report, true);
        }}
        return true;
    }}
    """,
    Output(Ids.LISTENER, "data"),
    Input(Ids.UPLOAD, "id"),
)


def size_message(rejected: dict) -> list:
    """The alert for files the browser refused for their size."""
    items = [html.Li([html.Strong(f["name"]), f" is {_mb(f['size'])}, above the limit of {_mb(MAX_BYTES)}"])
             for f in rejected.get("files", [])]
    return [html.Strong("Not loaded, too large: "), html.Ul(items, className="mb-1"),
            html.Div("Cut the recording or decimate it (a few periods at 20 samples a period are enough). "
                     "The files loaded before are kept.", className="small")]


@callback(Output(Ids.SIZE_ALERT, "children"), Output(Ids.SIZE_ALERT, "is_open"),
          Input(Ids.REJECTED, "data"), prevent_initial_call=True)
def show_rejected(rejected):
    """Name each file the browser refused for its size."""
    if not rejected or not rejected.get("files"):
        return dash.no_update, dash.no_update
    return size_message(rejected), True


@callback(Output(f"{Ids.EXAMPLE}-note", "children"), Input(Ids.EXAMPLE, "value"))
def describe_example(name):
    """Which known parameters made the chosen example."""
    title, made_from = EXAMPLES.get(name, ("", ""))
    return [html.Code(name), f": {made_from}"] if title else ""


@callback(
    Output(Ids.FILES, "data"),
    Output(Ids.META, "data"),
    Output(Ids.UPLOAD_ALERT, "children"),
    Output(Ids.UPLOAD_ALERT, "is_open"),
    Output(Ids.UPLOAD_ALERT, "color"),
    Output(Ids.UPLOAD, "contents"),
    Input(Ids.UPLOAD, "contents"),
    Input(Ids.LOAD_EXAMPLE, "n_clicks"),
    Input(Ids.CLEAR, "n_clicks"),
    State(Ids.UPLOAD, "filename"),
    State(Ids.EXAMPLE, "value"),
    State(Ids.FILES, "data"),
    State(Ids.META, "data"),
    prevent_initial_call=True,
)
def load_files(contents, _example_clicks, _clear_clicks, filenames, example, files, meta):
    """Uploads and examples join the loaded files; a file that cannot be read is named and left out."""
    nothing = dash.no_update
    trigger = ctx.triggered_id
    if trigger == Ids.CLEAR:
        return {}, empty_meta(), None, False, nothing, None
    if trigger == Ids.LOAD_EXAMPLE:
        uploads = [(example, example_data_url(example))]
    else:
        if not contents:
            return (nothing,) * 6
        if isinstance(contents, str):
            contents, filenames = [contents], [filenames]
        uploads = list(zip(filenames, contents))
    added = add_files(files, meta, uploads)
    # Contents are cleared so that the same file uploaded again fires this callback again.
    return added.files, added.meta, added.messages or None, bool(added.messages), added.color, None


def _picker_values(settings: dict) -> tuple[list, list]:
    return ([settings.get(r, {}).get("col") for r in ROLES], [settings.get(r, {}).get("unit") for r in ROLES])


def preview_table_view(preview: dict | None, settings: dict | None) -> object:
    """The first rows of the file as parsed, the columns in use marked with their role."""
    if not preview:
        return html.P("Load a file to see how it is read.", className="small text-muted")
    used = {choice.get("col"): role for role, choice in (settings or {}).items()}
    head = [html.Th([c, html.Br(), dbc.Badge(ROLE_LABELS[used[c]], color="success", class_name="fw-normal")]
                    if c in used else c) for c in preview["columns"]]
    body = [html.Tr([html.Td(cell) for cell in row]) for row in preview["rows"]]
    delimiter = {"\t": "tab", ",": "comma", ";": "semicolon"}.get(preview["delimiter"], preview["delimiter"])
    caption = (f"{preview['name']}: {preview['n_rows']} data rows, delimiter {delimiter}, decimal mark "
               f"'{preview['decimal']}'; the first {len(preview['rows'])} rows as read.")
    return html.Div([html.Div(caption, className="small text-muted mb-1"),
                     dbc.Table([html.Thead(html.Tr(head)), html.Tbody(body)], size="sm", bordered=True,
                               striped=True, responsive=True, class_name="small table-compare")])


@callback(
    Output(Ids.CURRENT, "options"),
    Output(Ids.CURRENT, "value"),
    Output(Ids.INCLUDE, "options"),
    Output(Ids.INCLUDE, "value"),
    Output({"type": Ids.COL, "role": ALL}, "options"),
    Output({"type": Ids.COL, "role": ALL}, "value"),
    Output({"type": Ids.UNIT, "role": ALL}, "value"),
    Output(Ids.SETTINGS, "data"),
    Output(Ids.PREVIEW, "children"),
    Input(Ids.META, "data"),
    Input(Ids.CURRENT, "value"),
    Input({"type": Ids.COL, "role": ALL}, "value"),
    Input({"type": Ids.UNIT, "role": ALL}, "value"),
    State(Ids.INCLUDE, "value"),
    State(Ids.SETTINGS, "data"),
)
def sync_pickers(meta, current, cols, units, included, settings):
    """The pickers show the chosen file's columns and units; a change is kept per file."""
    nothing = dash.no_update
    meta = {**empty_meta(), **(meta or {})}
    settings = {name: s for name, s in (settings or {}).items() if name in meta["order"]}
    trigger = ctx.triggered_id
    if trigger is None or trigger == Ids.META:
        for name in meta["order"]:
            if name in meta["fresh"] or name not in settings:
                settings[name] = default_settings(meta["previews"][name])
        current = meta["current"]
        included = [n for n in meta["included"] if n in meta["order"]]
    elif current in settings and isinstance(trigger, dict):
        role = trigger["role"]
        i = ROLES.index(role)
        choice = dict(settings[current][role])
        if trigger["type"] == Ids.COL:
            choice["col"] = cols[i]
            # A new column brings the unit its header names, if any.
            choice["unit"] = unit_option(role, split_unit(cols[i])[1]) or choice["unit"]
        else:
            choice["unit"] = units[i]
        settings[current] = {**settings[current], role: choice}
    if current not in settings:
        current = meta["order"][-1] if meta["order"] else None
    file_options = [{"label": n + ("" if not meta["problems"].get(n) else " (needs columns/units)"), "value": n}
                    for n in meta["order"]]
    preview = meta["previews"].get(current)
    col_options = [[{"label": c, "value": c} for c in (preview or {}).get("columns", [])] for _ in ROLES]
    col_values, unit_values = _picker_values(settings.get(current, {}))
    include_value = included if trigger is None or trigger == Ids.META else nothing
    return (file_options, current, file_options, include_value, col_options, col_values, unit_values, settings,
            preview_table_view(preview, settings.get(current)))


@callback(
    Output(Ids.FIT_ALERT, "children"),
    Output(Ids.FIT_ALERT, "is_open"),
    Output(Ids.FINDING, "children"),
    Output(Ids.PAPER_CARD, "children"),
    Output(Ids.LSQ_CARD, "children"),
    Output(Ids.WARNINGS, "children"),
    Output(Ids.GRAPH_X, "figure"),
    Output(Ids.GRAPH_F, "figure"),
    Output(Ids.GRAPH_RESIDUAL, "figure"),
    Output(Ids.GRAPH_LOOP, "figure"),
    Output(Ids.GRAPH_FREQ, "figure"),
    Output(Ids.GRAPH_DYNAMIC, "figure"),
    Output(Ids.RESULT, "data"),
    Output(Ids.CSV, "disabled"),
    Output(Ids.JSON, "disabled"),
    Input(Ids.SETTINGS, "data"),
    Input(Ids.INCLUDE, "value"),
    Input(Ids.CURRENT, "value"),
    State(Ids.FILES, "data"),
    State(Ids.RESULT, "data"),
)
def run_fit(settings, included, current, files, last):
    """Fit the ticked files together; on a problem the last good results stay and the alert says why."""
    files = files or {}
    included = [n for n in (included or []) if n in files]
    if not included:
        view = empty_view()
        return (None, False, *_view_outputs(view), True, True)
    try:
        view = fit_view(files, settings or {}, included, current)
    except InerterLabError as exc:
        shown = (last or {}).get("names")
        kept = f" The results below are still those of {', '.join(shown)}." if shown else ""
        message = [html.Strong("Cannot fit: "), page_message(exc), kept]
        return (message, True) + (dash.no_update,) * 13
    return (None, False, *_view_outputs(view), False, False)


def _view_outputs(view: FitView) -> tuple:
    return (view.finding, view.paper_card, view.lsq_card, view.warnings, view.fig_x, view.fig_force,
            view.fig_residual, view.fig_loop, view.fig_frequency, view.fig_dynamic, view.result)


def _download_name(result: dict, suffix: str) -> str:
    names = result.get("names") or ["fit"]
    stem = Path(names[0]).stem if len(names) == 1 else f"{Path(names[0]).stem}-and-{len(names) - 1}-more"
    return f"inerterlab-fit-{stem}.{suffix}"


@callback(Output(Ids.DOWNLOAD_CSV, "data"), Input(Ids.CSV, "n_clicks"), State(Ids.RESULT, "data"),
          prevent_initial_call=True)
def download_csv(_clicks, result):
    """Both methods' results as CSV (``core.fitting.results_csv``)."""
    if not result:
        return dash.no_update
    return dcc.send_string(result["csv"], _download_name(result, "csv"))


@callback(Output(Ids.DOWNLOAD_JSON, "data"), Input(Ids.JSON, "n_clicks"), State(Ids.RESULT, "data"),
          prevent_initial_call=True)
def download_json(_clicks, result):
    """Everything of the fit as JSON (``FitResult.to_dict()``)."""
    if not result:
        return dash.no_update
    return dcc.send_string(result["json"] + "\n", _download_name(result, "json"))
