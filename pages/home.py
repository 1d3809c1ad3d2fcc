"""/: for a first-time visitor or a classroom: what a two-terminal mass is, S1 beside S2, the benefit."""

import dash
import dash_bootstrap_components as dbc
from dash import Input, Output, callback, dcc, html

from core.defaults import PAPER_TABLE2
from pages import _explorer_model as model
from pages import _format as fmt
from pages._explorer_figures import explorer_figure
from pages._figures import graph_config
from pages._ids import HomeIds as Ids

dash.register_page(__name__, path="/", name="Home", order=0, title="InerterLab",
                   description="Two-terminal masses in a passive suspension")

LINKS = (
    ("/explorer", "Explorer", "Move the sliders of S1 and S2 and watch the DMF curves and their peaks."),
    ("/optimizer", "Optimiser", "Reproduce Tab. 2, Fig. 9 and Fig. 10; sweep any vehicle parameter."),
    ("/devices", "Devices", "From flywheel, screw and lever to the inertial mass m_i (Tab. 1)."),
    ("/fitting", "Fitting", "Identify m_i from rig recordings of x(t) and F(t) (Section 3)."),
    ("/topology", "Topology", "Node-branch matrices: why a mass has only one genuine terminal."),
)


def _picture(src: str, caption: str) -> html.Figure:
    return html.Figure(
        [html.Img(src=dash.get_asset_url(src), className="figure-svg", alt=caption),
         html.Figcaption(caption, className="figure-caption small")],
        className="figure d-block text-center mb-0",
    )


def benefit(row: int) -> tuple[dict, str]:
    """The home figure and its sentence for Tab. 2 row ``row``."""
    view = model.explore(model.preset(row))
    pct = view.improvement_pct
    sentence = (f"At k₂ = {fmt.fixed(PAPER_TABLE2[row - 1]['k2'] / 1e3, 0, 'kN/m')} with the paper's optimised "
                f"parameters, the worst-case DMF (the band peak J) falls from "
                f"{fmt.peak_of(view.peak1, digits=3)} for S1 to {fmt.peak_of(view.peak2, digits=3)} for S2: {fmt.percent(pct, 1)} lower.")
    return explorer_figure(view), sentence


def layout(**_query) -> html.Div:
    """The home page."""
    return html.Div(
        [
            html.Div(
                [
                    html.H1("A mass with two terminals", className="display-6"),
                    html.P(
                        "A spring or a damper acts between its two ends. A mass does not: it has one genuine "
                        "terminal, itself, and the ground is its silent second one. A two-terminal mass "
                        "(a flywheel driven by a screw, a lever, a fluid column) frees that second terminal: "
                        "its force is mᵢ times the difference of the accelerations of its ends, and a small "
                        "flywheel of 0.2 kg can behave like 28 kg (Fig. 5).",
                        className="lead mb-2",
                    ),
                    html.P(
                        "InerterLab reproduces the paper 'Two-terminal manipulation of masses: application to "
                        "vibration isolation of passive suspensions' and lets you explore it.",
                        className="mb-0 text-muted",
                    ),
                ],
                className="home-hero p-4 mb-4",
            ),
            dbc.Row(
                [
                    dbc.Col(dbc.Card(dbc.CardBody([
                        html.H2("One terminal or two (Fig. 1)", className="h5"),
                        _picture("fig1-elements.svg", "Spring and damper have two terminals; a mass has one."),
                    ])), md=6, class_name="mb-3"),
                    dbc.Col(dbc.Card(dbc.CardBody([
                        html.H2("The symbols (Fig. 4)", className="h5"),
                        _picture("fig4-symbols.svg", "A mass element, and the two-terminal mass mᵢ."),
                    ])), md=6, class_name="mb-3"),
                ]
            ),
            html.H2("Two suspensions", className="h4 mt-2"),
            dbc.Row(
                [
                    dbc.Col(dbc.Card(dbc.CardBody([
                        _picture("s1-quarter-car.svg", "S1 (Fig. 2): body m₂ on spring k₂ and damper c."),
                        html.P("DMF₁ by Eq. (17). The body feels the road through k₂ and c only.",
                               className="small mb-0"),
                    ])), md=3, xs=6, class_name="mb-3"),
                    dbc.Col(dbc.Card(dbc.CardBody([
                        _picture("s2-quarter-car.svg", "S2 (Fig. 8): a two-terminal mass mᵢ in parallel."),
                        html.P("DMF₂ by Eq. (20). mᵢ sits between wheel and body, not on the ground.",
                               className="small mb-0"),
                    ])), md=3, xs=6, class_name="mb-3"),
                    dbc.Col(dbc.Card(dbc.CardBody([
                        html.H3("The benefit at a glance", className="h6"),
                        dcc.Graph(id=Ids.GRAPH, config=graph_config("inerterlab-benefit"),
                                  style={"height": "300px"}),
                        dbc.Label("k₂ of Tab. 2 [kN/m]", class_name="small mb-0"),
                        dcc.Slider(id=Ids.K2, min=1, max=len(PAPER_TABLE2), step=1, value=1,
                                   marks={n: f"{row['k2'] / 1e3:.0f}" for n, row in enumerate(PAPER_TABLE2, 1)},
                                   allow_direct_input=False),
                        html.P(id=Ids.READOUT, className="small mt-2 mb-0"),
                    ])), md=6, class_name="mb-3"),
                ]
            ),
            html.H2("Where to go next", className="h4 mt-2"),
            dbc.Row(
                [
                    dbc.Col(dcc.Link(dbc.Card(dbc.CardBody([html.H3(name, className="h6"),
                                                            html.P(text, className="small mb-0")]),
                                              class_name="h-100"),
                                     href=href, className="card-link-block"),
                            md=True, xs=12, class_name="mb-3")
                    for href, name, text in LINKS
                ]
            ),
        ]
    )


@callback(Output(Ids.GRAPH, "figure"), Output(Ids.READOUT, "children"), Input(Ids.K2, "value"))
def show_row(row):
    """The slider picks a row of Tab. 2."""
    return benefit(int(row or 1))
