"""InerterLab: the Dash shell. Pages live in pages/, the engine in core/.

Start with ``python app.py`` (http://127.0.0.1:8050; ``HOST``/``PORT`` override, ``DASH_DEBUG=1``
turns on debug). WSGI servers take ``app:server``.
"""

from __future__ import annotations

import os

import dash
import dash_bootstrap_components as dbc
from dash import Dash, dcc, html

from background import make_background_manager
from pages._ids import AppIds


def navbar() -> dbc.Navbar:
    """The navbar, one link a registered page in ``order``."""
    links = [
        dbc.NavItem(dbc.NavLink(page["name"], href=page["relative_path"], active="exact"))
        for page in sorted(dash.page_registry.values(), key=lambda p: p["order"])
    ]
    return dbc.Navbar(
        dbc.Container(
            [
                dbc.NavbarBrand(
                    [html.Img(src=dash.get_asset_url("logo.svg"), height="28px", className="me-2"), "InerterLab"],
                    href="/",
                ),
                dbc.Nav(links, navbar=True, className="ms-auto flex-wrap"),
            ],
            fluid=True,
        ),
        id=AppIds.NAVBAR,
        color="primary",
        dark=True,
        className="mb-3",
    )


def create_app() -> Dash:
    """The app with every page of pages/ registered."""
    dash_app = Dash(
        __name__,
        use_pages=True,
        # Bootstrap (Flatly) is served from assets/ so the app needs no CDN.
        background_callback_manager=make_background_manager(),
        title="InerterLab",
        update_title=None,
    )
    dash_app.layout = html.Div(
        [
            navbar(),
            # One app-wide store: the explorer's last good parameters, read by the optimiser page.
            dcc.Store(id=AppIds.STORE, storage_type="session", data={}),
            dbc.Container(dash.page_container, fluid="xl", className="pb-5"),
        ]
    )
    return dash_app


app = create_app()
server = app.server


if __name__ == "__main__":
    app.run(
        host=os.environ.get("HOST", "127.0.0.1"),
        port=int(os.environ.get("PORT", "8050")),
        debug=os.environ.get("DASH_DEBUG") == "1",
    )
