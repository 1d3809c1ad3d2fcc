"""/topology: placeholder until the Topology page arrives (its owner replaces this module)."""

import dash
import dash_bootstrap_components as dbc
from dash import dcc, html

dash.register_page(__name__, path="/topology", name="Topology", order=4, title="InerterLab · Topology")


def layout(**_query) -> html.Div:
    """What this page will hold."""
    return html.Div(
        [
            html.H2("Topology", className="h3"),
            dbc.Alert(
                [
                    html.Strong("Coming soon. "),
                    "Build a network of springs, dampers, masses and two-terminal masses, see its node-branch matrix (Eq. 1 and Eq. 13) and which elements are tied to the ground, and get its DMF. Until then: python -m core topology --layout S2.",
                ],
                color="info",
            ),
            html.P(["The engine lives in ", html.Code("core/topology.py"), ". Meanwhile try the ",
                    dcc.Link("explorer", href="/explorer"), "."]),
        ]
    )
