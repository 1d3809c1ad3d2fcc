"""InerterLab: the Dash shell. Pages live in pages/, the engine in core/.

Start with ``python app.py`` (http://127.0.0.1:8050; ``HOST``/``PORT`` override, ``DASH_DEBUG=1``
turns on debug). WSGI servers take ``app:server``.
"""

from __future__ import annotations

import importlib
import pkgutil

import dash
import dash_bootstrap_components as dbc
from dash import ClientsideFunction, Dash, Input, Output, State, clientside_callback, dcc, html

from background import make_background_manager
from background.settings import settings
from background.threads import follow_settings
from pages._callback_errors import error_alert, on_callback_error
from pages._ids import AppIds
from pages._jobs import shell_stores
from security import dev_request_handler, harden


def navbar() -> dbc.Navbar:
    """The navbar, one link a registered page in ``order``; below Bootstrap's lg the links fold into a menu."""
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
                dbc.NavbarToggler([html.Span(className="navbar-toggler-icon"), html.Span("Menu", className="visually-hidden")],
                                  id=AppIds.NAV_TOGGLER, n_clicks=0),
                dbc.Collapse(dbc.Nav(links, navbar=True, className="ms-auto"), id=AppIds.NAV_COLLAPSE,
                             is_open=False, navbar=True),
            ],
            fluid=True,
        ),
        id=AppIds.NAVBAR,
        color="primary",
        dark=True,
        expand="lg",
        className="mb-3",
    )


# The menu opens and closes with its button and closes when a link is followed (in the browser).
clientside_callback(
    ClientsideFunction(namespace="inerterlab", function_name="toggleMenu"),
    Output(AppIds.NAV_COLLAPSE, "is_open"),
    Input(AppIds.NAV_TOGGLER, "n_clicks"),
    Input("_pages_location", "pathname"),
    State(AppIds.NAV_COLLAPSE, "is_open"),
    prevent_initial_call=True,
)

# A callback error's message (pages/_callback_errors) belongs to the page it happened on.
clientside_callback(
    ClientsideFunction(namespace="inerterlab", function_name="closed"),
    Output(AppIds.ERROR, "is_open"),
    Input("_pages_location", "pathname"),
    prevent_initial_call=True,
)


def register_pages() -> None:
    """Import every page module of pages/ (no leading ``_``) as ``pages.<name>``.

    Dash's own discovery executes page files without putting them in ``sys.modules``, which breaks
    dataclasses under ``from __future__ import annotations`` and pickling for background callbacks;
    a normal import does neither, and ``from pages import explorer`` then is the registered module.
    """
    import pages

    for info in sorted(pkgutil.iter_modules(pages.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"pages.{info.name}")
        entry = dash.page_registry.get(module.__name__)
        if entry is not None and not entry["supplied_layout"]:
            entry["layout"] = module.layout


def create_app() -> Dash:
    """The app with every page of pages/ registered."""
    dash_app = Dash(
        __name__,
        use_pages=True,
        pages_folder="",  # pages are imported by register_pages(), below
        # Bootstrap (Flatly) is served from assets/ so the app needs no CDN.
        background_callback_manager=make_background_manager(),
        title="InerterLab",
        update_title=None,
        # An error no callback caught: a message on the page and the server's log, never a 500.
        on_error=on_callback_error,
    )
    register_pages()
    dash_app.layout = html.Div(
        [
            navbar(),
            # One app-wide store: the explorer's last good parameters, read by the optimiser page.
            dcc.Store(id=AppIds.STORE, storage_type="session", data={}),
            # The background runs' stores (pages/_jobs.py): here, so a run outlives its page.
            *shell_stores(),
            dbc.Container([error_alert(), dash.page_container], fluid="xl", className="pb-5"),
        ]
    )
    return dash_app


# One OpenBLAS thread a process (INERTERLAB_BLAS_THREADS): the engine's matrices are small and the
# server runs several processes; the workers and jobs fork from here and keep it.
follow_settings()
app = create_app()
# Security headers, a request-body cap, no tracebacks; server.secret_key from DASH_SECRET_KEY.
server = harden(app.server)


if __name__ == "__main__":
    env = settings()
    # A link too long gets a page that says so.
    app.run(host=env.host, port=env.port, debug=env.debug, request_handler=dev_request_handler())
