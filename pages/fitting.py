"""/fitting: placeholder until the Rig-data fitting page arrives (its owner replaces this module)."""

import dash
import dash_bootstrap_components as dbc
from dash import dcc, html

dash.register_page(__name__, path="/fitting", name="Fitting", order=5, title="InerterLab · Rig-data fitting")


def layout(**_query) -> html.Div:
    """What this page will hold."""
    return html.Div(
        [
            html.H2("Rig-data fitting", className="h3"),
            dbc.Alert(
                [
                    html.Strong("Coming soon. "),
                    "Upload a recording of the rig (displacement x(t) and force F(t), CSV) and identify the inertial mass m_i as in Section 3 (Eq. 7-12): the fitted sinusoid, the fitted force, m_i with its uncertainty, and the residuals. Until then the command line does it: python -m core fit FILE.",
                ],
                color="info",
            ),
            html.P(["The engine lives in ", html.Code("core/recording.py and core/fitting.py"), ". Meanwhile try the ",
                    dcc.Link("explorer", href="/explorer"), "."]),
        ]
    )
