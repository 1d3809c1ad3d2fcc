"""/devices: the eight two-terminal masses of Tab. 1, from geometry to inertance, live.

The inputs are built from the registry's parameter records (``core.devices.DEVICES``), so the page
knows no device. Callbacks read their inputs, call ``core.devices.design`` and the helpers of
``pages._devices_model`` and ``pages._devices_figures``, and return. ``?device=lever`` opens a device.
The slider/text sync runs in the browser (``assets/clientside.js: inerterlab.syncSliderText``).
"""

from __future__ import annotations

import dash
import dash_bootstrap_components as dbc
from dash import ALL, Input, Output, State, callback, ctx, dcc, html

from core.devices import DEVICES, DeviceType, Param, design, device_type, prototype_ratio
from core.errors import InerterLabError
from core.numbers import read_number
from pages import _devices_model as model
from pages import _format as fmt
from pages._components import graph, sync_slider_and_text
from pages._devices_figures import prototype_figure
from pages._ids import AppIds
from pages._ids import DevicesIds as Ids
from pages._links import link_query, quoted

dash.register_page(__name__, path="/devices", name="Devices", order=3, title="InerterLab · Device designer",
                   description="The eight two-terminal masses of Tab. 1, from geometry to inertance")

#: The paper's prototype (Fig. 5): the device the page opens with.
DEFAULT_DEVICE = "ballscrew"


SHOWN, HIDDEN = {}, {"display": "none"}


# --- layout pieces ------------------------------------------------------------------------------

def _tile(kind: DeviceType) -> html.Div:
    return html.Div(
        [
            html.Img(src=dash.get_asset_url(f"devices/{kind.id}.svg"), className="device-thumb",
                     alt=f"schematic of Tab. 1 No. {kind.number}"),
            html.Div(f"{kind.number} · {kind.transmission}", className="fw-semibold small lh-sm mt-1"),
            html.Div(f"{kind.mass_core}, {kind.terminal_motion}", className="device-tile-sub lh-sm"),
        ]
    )


def picker(device: str) -> dbc.RadioItems:
    """The eight device types of Tab. 1 as tiles with their schematics."""
    return dbc.RadioItems(
        id=Ids.DEVICE, value=device,
        options=[{"label": _tile(kind), "value": kind.id} for kind in DEVICES.values()],
        class_name="device-picker", input_class_name="btn-check",
        label_class_name="btn btn-outline-primary device-tile", label_checked_class_name="active",
    )


def _number_row(p: Param, text: object, shown: bool) -> html.Div:
    lo, hi, step = p.slider
    try:
        at = min(max(read_number(str(text)), lo), hi)  # the browser's rule too (core.numbers)
    except (TypeError, ValueError):
        at = min(max(float(p.default), lo), hi)  # a bad text keeps the slider at the default
    return html.Div(
        [
            html.Label(f"{p.label} [{p.unit}]", title=p.help, className="small mb-0 fw-semibold"),
            dbc.Row(
                [
                    dbc.Col(dcc.Slider(id={"type": Ids.SLIDER, "param": p.name}, min=lo, max=hi, step=step,
                                       value=at, updatemode="drag",
                                       marks={lo: fmt.slider_mark(lo, p.unit), hi: fmt.slider_mark(hi, p.unit)}),
                            xs=7, class_name="pt-2"),
                    dbc.Col(dbc.InputGroup(
                        [dbc.Input(id={"type": Ids.TEXT, "param": p.name}, value=str(text), type="text",
                                   inputmode="decimal", size="sm", name=f"devices-text-{p.name}",
                                   autocomplete="off"),
                         dbc.InputGroupText(p.unit, class_name="small")],
                        size="sm"), xs=5),
                ],
                class_name="g-2 align-items-center",
            ),
        ],
        id={"type": Ids.ROW, "param": p.name}, className="mb-2 param-row", style=SHOWN if shown else HIDDEN,
        **{"data-param": p.name},
    )


def _choice_row(p: Param, value: object) -> html.Div:
    return html.Div(
        [
            html.Label(p.label, title=p.help, className="small mb-0 fw-semibold d-block"),
            dbc.RadioItems(id={"type": Ids.CHOICE, "param": p.name}, value=value, inline=True,
                           options=[{"label": model.CHOICE_LABELS.get(c, c), "value": c} for c in p.choices],
                           class_name="small"),
        ],
        id={"type": Ids.ROW, "param": p.name}, className="mb-2", **{"data-param": p.name},
    )


def geometry(kind: DeviceType, typed: dict | None = None) -> list:
    """One row a parameter of ``kind``: sliders with text boxes, choices as radio items.

    ``typed`` holds what was typed before (text or choice by name); the rest take their defaults.
    """
    values = {p.name: fmt.typed(p.default) if not p.is_choice else p.default for p in kind.params}
    values.update(typed or {})
    shown = model.visible(kind, values)
    return [_choice_row(p, values[p.name]) if p.is_choice else _number_row(p, values[p.name], shown[p.name])
            for p in kind.params]


def _typed_box(box_id: str, label: str, value: float, unit: str, help_text: str) -> html.Div:
    return html.Div(dbc.InputGroup(
        [dbc.InputGroupText(label, class_name="small"),
         dbc.Input(id=box_id, value=fmt.typed(value), type="text", inputmode="decimal", size="sm",
                   name=box_id, autocomplete="off"),
         dbc.InputGroupText(unit, class_name="small")],
        size="sm", class_name="mb-1",
    ), title=help_text)


def operating_point(rotary: bool) -> list:
    """The relative velocity (mm/s, or rad/s and a conversion screw for rotary terminals)."""
    return [
        html.Div(
            [_typed_box(Ids.VELOCITY, "Relative velocity v", model.VELOCITY_MM_S, "mm/s",
                        "relative terminal velocity; the paper's rig ran at 123 mm/s")],
            id=Ids.LINEAR, style=HIDDEN if rotary else SHOWN,
        ),
        html.Div(
            [_typed_box(Ids.ANGULAR_VELOCITY, "Relative angular speed ω", model.ANGULAR_VELOCITY_RAD_S, "rad/s",
                        "relative angular speed of the terminals (2π rad/s = 1 rev/s)"),
             _typed_box(Ids.CONVERSION, "Conversion screw lead p", model.CONVERSION_PITCH, "m",
                        "lead of a screw that turns this rotary device into a linear inerter"),
             html.Div("A rotary device sits between body and wheel through such a screw: m_i = b_rot (2π/p)².",
                      className="small text-muted")],
            id=Ids.ROTARY, style=SHOWN if rotary else HIDDEN,
        ),
    ]


def _caption(kind: DeviceType) -> list:
    return [
        html.Div(f"Tab. 1 No. {kind.number}: {kind.name}", className="fw-semibold"),
        html.Div(f"{kind.motion_transformation} · {kind.transmission} · {kind.mass_core}",
                 className="text-muted"),
        html.Div(kind.description),
        html.Div(html.Code(model.FORMULAS[kind.id], className="text-body"), className="mt-1"),
    ]


def _result(title: str, value: str, hint: str, value_id: str | None = None, headline: bool = False) -> dbc.Col:
    """One number on a card. A headline number (three a row) stays in view on a phone, so it is
    short there: its hint shows on a wide screen only."""
    extra = {"id": value_id} if value_id else {}
    return dbc.Col(dbc.Card(dbc.CardBody(
        [html.Div(title, className="small text-muted lh-sm"),
         html.Div(value, className="fs-5 fw-bold number text-nowrap", **extra),
         html.Div(hint, className="small text-muted lh-sm" + (" d-none d-lg-block" if headline else ""))],
        class_name="py-1 px-2 py-lg-2 px-lg-3" if headline else "py-2 px-3"), class_name="h-100"),
        xs=4 if headline else 6, class_name="mb-2")


def headline(shown: model.DesignView) -> dbc.Row:
    """The three numbers that follow the hand: inertance, gravitational mass, b/m (or the radius)."""
    return dbc.Row(
        [
            _result("Inertance", shown.inertance, shown.inertance_hint, Ids.INERTANCE, headline=True),
            _result("Gravitational mass", shown.gravitational_mass, "of the moving parts", headline=True),
            _result("Amplification b/m" if shown.s2_usable else "Equivalent radius",
                    shown.amplification, shown.amplification_hint, headline=True),
        ],
        class_name="g-2",
    )


def results_panel(shown: model.DesignView) -> list:
    """The rest of one design: speed and energy, its S2 verdict and note, the lever's Eq. (3), the
    explorer button."""
    link = shown.explorer
    parts = [
        dbc.Row(
            [
                _result("Speed", shown.speed, shown.speed_hint),
                _result("Kinetic energy", shown.kinetic_energy, shown.kinetic_energy_hint),
            ],
            class_name="g-2",
        ),
    ]
    if shown.paper:
        parts.append(dbc.Alert([html.Strong("The lever of Eq. (3). "), shown.paper], id=Ids.PAPER,
                               color="warning", class_name="small py-2 mb-2"))
    parts += [
        dbc.Alert([html.Strong(shown.s2_title + ". "), shown.note],
                  color="success" if shown.s2_usable else "secondary", class_name="small py-2 mb-2"),
        html.Div(
            [
                dbc.Button("Use as m_i in the explorer", id=Ids.USE, href=link.href or "/explorer",
                           disabled=link.href is None, color="primary", size="sm", class_name="me-2"),
                html.Span(link.reason, id=Ids.USE_REASON, className="small text-muted"),
            ],
            className="d-flex align-items-center flex-wrap gap-1",
        ),
    ]
    return parts


def _prototype_card() -> dbc.Card:
    return dbc.Card(
        [
            dbc.CardHeader("The prototype of Fig. 5b: which r and p?", class_name="small fw-semibold"),
            dbc.CardBody(
                [
                    html.P(
                        "The paper gives m_i = 28.5 kg from a 0.219 kg flywheel but neither "
                        "radius nor pitch. Eq. (6) fixes only their ratio: "
                        f"2πr/p = {prototype_ratio('ring'):.2f} for a thin ring, "
                        f"{prototype_ratio('disc'):.2f} for a solid disc. Every "
                        "point of a curve fits the prototype; the ball screw is marked.",
                        className="small mb-1",
                    ),
                    graph(Ids.PROTOTYPE, "inerterlab-prototype-r-p", height="300px"),
                ]
            ),
        ]
    )


def layout(**query) -> html.Div:
    """The device designer; ``?device=<id>`` (an id of ``core.devices.DEVICES``) opens that device.

    The results follow the hand as the explorer's figure does, with the same classes of
    ``assets/style.css`` (``explorer-layout``: controls and a side; ``explorer-figure``: what stays in
    view): on a wide screen the controls sit left of the results; on a narrow one the three headline
    numbers come first and stick to the top above the sliders, the rest follows the controls.
    """
    query, problems = link_query(query)
    device = query.get("device", DEFAULT_DEVICE)
    if device not in DEVICES:
        problems.append(f"link: unknown device {quoted(device)}; choose one of {', '.join(DEVICES)}. "
                        "Showing the ball screw.")
        device = DEFAULT_DEVICE
    problem = " ".join(problems) or None
    kind = DEVICES[device]
    controls = [
        dbc.Card(
            [
                dbc.CardHeader(
                    [html.Span("Geometry (SI units)", className="small fw-semibold"),
                     dbc.Button("defaults", id=Ids.RESET, color="link", size="sm",
                                class_name="p-0 float-end small",
                                title="every value of this device back to its default")]),
                dbc.CardBody(geometry(kind), id=Ids.GEOMETRY),
            ],
            class_name="mb-3",
        ),
        dbc.Card(
            [dbc.CardHeader("Operating point", class_name="small fw-semibold"),
             dbc.CardBody(operating_point(kind.rotary))],
            class_name="mb-3",
        ),
    ]
    followed = [
        dbc.Alert(id=Ids.ALERT, color="danger", is_open=False, class_name="py-2 small mb-2"),
        html.Div(id=Ids.RESULTS, className="pt-2 pt-lg-0"),
    ]
    rest = [
        dbc.Row(
            [
                dbc.Col(html.Figure(
                    [html.Img(id=Ids.SCHEMATIC, src=dash.get_asset_url(f"devices/{kind.id}.svg"),
                              className="device-schematic", alt="schematic of the device"),
                     html.Figcaption(_caption(kind), id=Ids.CAPTION, className="small")],
                    className="mb-2"), md=5),
                dbc.Col(html.Div(id=Ids.DETAILS), md=7),
            ],
            class_name="g-3 mb-3",
        ),
        _prototype_card(),
    ]
    return html.Div(
        [
            dcc.Store(id=Ids.TYPED, data={}),
            html.H2("Device designer", className="h3"),
            html.P(
                "Pick one of the eight two-terminal masses of Tab. 1 and set its geometry: the inertance "
                "follows from the kinetic energy of its moving parts, b = Σ mᵢ (vᵢ/v)² + Σ Jᵢ (ωᵢ/v)², "
                "for every device alike.",
                className="text-muted",
            ),
            dbc.Alert(problem, id=Ids.LINK_ALERT, color="warning", is_open=problem is not None, dismissable=True,
                      class_name="py-2 small"),
            picker(device),
            html.Div(
                [
                    html.Div(
                        [html.Div(followed, className="explorer-figure"),
                         html.Div(rest, className="explorer-extra")],
                        className="explorer-side",
                    ),
                    html.Div(controls, className="explorer-controls"),
                ],
                className="explorer-layout mt-3",
            ),
        ]
    )


# --- callbacks ----------------------------------------------------------------------------------

# A parameter's slider and text box follow each other in the browser.
sync_slider_and_text(Ids.SLIDER, Ids.TEXT)


@callback(
    Output(Ids.GEOMETRY, "children"),
    Output(Ids.SCHEMATIC, "src"),
    Output(Ids.CAPTION, "children"),
    Output(Ids.LINEAR, "style"),
    Output(Ids.ROTARY, "style"),
    Input(Ids.DEVICE, "value"),
    Input(Ids.RESET, "n_clicks"),
    State(Ids.TYPED, "data"),
    prevent_initial_call=True,
)
def show_device(device, _reset, typed):
    """A new device type (or the defaults button) rebuilds the geometry; what was typed comes back."""
    kind = device_type(device)
    before = None if ctx.triggered_id == Ids.RESET else (typed or {}).get(device)
    return (geometry(kind, before), dash.get_asset_url(f"devices/{kind.id}.svg"), _caption(kind),
            HIDDEN if kind.rotary else SHOWN, SHOWN if kind.rotary else HIDDEN)


@callback(
    Output({"type": Ids.ROW, "param": ALL}, "style"),
    Input({"type": Ids.CHOICE, "param": ALL}, "value"),
    State(Ids.DEVICE, "value"),
    prevent_initial_call=True,
)
def show_applying(choices, device):
    """Rows of parameters that do not apply under the choices are hidden (their text is kept)."""
    kind = device_type(device)
    shown = model.visible(kind, model.choice_values(kind, choices))
    # One style a row on the page (the rows of the device the form was built for), by its parameter.
    try:
        rows = [item["id"]["param"] for item in dash.callback_context.outputs_list]
    except dash.exceptions.MissingCallbackContextException:  # called directly (tests): the device's rows
        rows = [p.name for p in kind.params]
    return [SHOWN if shown.get(name, True) else HIDDEN for name in rows]


#: What the alert adds when the boxes cannot be designed: the results on screen are not theirs.
STALE = "The results below are still those of the last values that could be designed."


@callback(
    Output(Ids.RESULTS, "children"),
    Output(Ids.DETAILS, "children"),
    Output(Ids.PROTOTYPE, "figure"),
    Output(Ids.ALERT, "children"),
    Output(Ids.ALERT, "is_open"),
    Output({"type": Ids.TEXT, "param": ALL}, "invalid"),
    Output(Ids.VELOCITY, "invalid"),
    Output(Ids.ANGULAR_VELOCITY, "invalid"),
    Output(Ids.CONVERSION, "invalid"),
    Output(Ids.TYPED, "data"),
    Input({"type": Ids.TEXT, "param": ALL}, "value"),
    Input({"type": Ids.CHOICE, "param": ALL}, "value"),
    Input(Ids.VELOCITY, "value"),
    Input(Ids.ANGULAR_VELOCITY, "value"),
    Input(Ids.CONVERSION, "value"),
    State(Ids.DEVICE, "value"),
    State(Ids.TYPED, "data"),
    State(AppIds.STORE, "data"),
)
def update_design(texts, choices, velocity, angular_velocity, conversion, device, typed, store):
    """Geometry to design: the results, the prototype figure, or the problems with the last results kept."""
    kind = device_type(device)
    numbers = model.number_params(kind)
    if len(texts) != len(numbers):
        raise dash.exceptions.PreventUpdate  # the geometry of another device is still on its way
    chosen = model.choice_values(kind, choices)
    typed = {**(typed or {}), device: {**{p.name: t for p, t in zip(numbers, texts)}, **chosen}}
    params, problems = model.parse_geometry(kind, texts, chosen)
    messages = list(problems.values())
    velocity_bad = False
    try:
        speed = model.parse_velocity(kind, velocity, angular_velocity)
    except InerterLabError as exc:
        messages.append(str(exc))
        velocity_bad = True
    result = None
    if not messages:
        try:
            result = design(device, params, velocity=speed)
        except InerterLabError as exc:  # out of the physical range, or a combination (inner radius >= radius)
            label = next((f"{p.label} [{p.unit}]: " for p in numbers if p.name == exc.field), "")
            messages.append(f"{label}{exc}")
            problems[exc.field] = str(exc)
    invalid = [p.name in problems for p in numbers]
    flags = (velocity_bad and not kind.rotary, velocity_bad and kind.rotary)
    if result is None:
        nothing = dash.no_update
        alert = [html.Div(m) for m in messages] + [html.Div(STALE, className="fst-italic")]
        return (nothing, nothing, nothing, alert, True, invalid, *flags, nothing, typed)
    shown = model.design_view(result, conversion, (store or {}).get("explorer"))
    conversion_bad = kind.rotary and shown.explorer.href is None
    return (headline(shown), results_panel(shown), prototype_figure(result), None, False, invalid, *flags,
            conversion_bad, typed)
