"""/devices: placeholder until the Device designer page arrives (its owner replaces this module)."""

import dash
import dash_bootstrap_components as dbc
from dash import dcc, html

dash.register_page(__name__, path="/devices", name="Devices", order=3, title="InerterLab · Device designer")


def layout(**_query) -> html.Div:
    """What this page will hold."""
    return html.Div(
        [
            html.H2("Device designer", className="h3"),
            dbc.Alert(
                [
                    html.Strong("Coming soon. "),
                    "Design a two-terminal mass from its parts: the eight combinations of Tab. 1 (lever, hydraulic, ball screw, rack and gear, and their rotary forms), geometry sliders with units, the resulting inertial mass m_i and its amplification over the gravitational mass, and the paper's 28.5 kg prototype (Fig. 5). Until then: python -m core device --help.",
                ],
                color="info",
            ),
            html.P(["The engine lives in ", html.Code("core/devices/"), ". Meanwhile try the ",
                    dcc.Link("explorer", href="/explorer"), "."]),
        ]
    )
