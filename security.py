"""Production hardening of the Flask server under the Dash app: headers, a strict
Content-Security-Policy, a body cap, no tracebacks.

``harden(server)`` is called once by app.py. It holds for every way the app is served
(``python app.py``, gunicorn, the test servers), so what the tests see is what production sends.
"""

from __future__ import annotations

import secrets

from flask import Flask, Response, request
from werkzeug.exceptions import HTTPException, InternalServerError, RequestEntityTooLarge

from background import SESSION_COOKIE
from background.settings import MAX_REQUEST_BYTES as _MAX_REQUEST, settings

#: Largest request body the server reads [bytes]. A 50 MB recording arrives base64-encoded in a
#: JSON callback body: 4/3 x 50 MB = 66.7 MB, plus the page's other state; 72 MB covers that.
MAX_REQUEST_BYTES: int = _MAX_REQUEST

#: Sent with every response, beside the Content-Security-Policy (:func:`content_security_policy`).
SECURITY_HEADERS: dict[str, str] = {
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Referrer-Policy": "same-origin",
    "Cross-Origin-Opener-Policy": "same-origin",
}

#: The policy's directives; ``script-src`` gets the SHA-256 of each of Dash's inline scripts.
#: The app needs its own origin only (Bootstrap and plotly.js are served by the app, no CDN).
#: Scripts: no 'unsafe-inline', no 'unsafe-eval' (plotly.js 3+ and Dash's bundles call
#: ``Function(...)`` only as a fallback where ``globalThis`` is missing; tests/browser/test_csp.py).
#: Styles need 'unsafe-inline': Dash's renderer, its core components and plotly.js add ``<style>``
#: elements at run time (CSS-in-JS; with ``style-src 'self'`` Chromium refuses dozens on every
#: page), which no hash or nonce given at page load can cover. A style cannot run code, so scripts
#: stay strict. Images: ``data:``/``blob:`` for plotly's PNG/SVG export.
CSP_DIRECTIVES: dict[str, str] = {
    "default-src": "'self'",
    "script-src": "'self'",
    "style-src": "'self' 'unsafe-inline'",
    "img-src": "'self' data: blob:",
    "font-src": "'self' data:",
    "connect-src": "'self'",
    "object-src": "'none'",
    "base-uri": "'self'",
    "form-action": "'self'",
    "frame-ancestors": "'none'",
}


def content_security_policy(script_hashes: list[str] | tuple[str, ...] = ()) -> str:
    """The Content-Security-Policy header value.

    Parameters
    ----------
    script_hashes : sequence of str
        CSP source expressions of the inline scripts to allow (``'sha256-...'``), as
        ``dash.Dash.csp_hashes()`` returns them.
    """
    directives = dict(CSP_DIRECTIVES)
    directives["script-src"] = " ".join([directives["script-src"], *script_hashes])
    return "; ".join(f"{name} {value}" for name, value in directives.items())


def _dash_app_of(server: Flask):
    """The Dash app that serves through ``server``, if one was created (None for a bare Flask)."""
    from dash import _get_app

    candidate = _get_app.APP
    return candidate if candidate is not None and getattr(candidate, "server", None) is server else None


def _plain(status: int, text: str) -> Response:
    return Response(text + "\n", status=status, mimetype="text/plain")


def _inline_pending() -> list:
    """Clientside callbacks declared since the app last collected its inline scripts."""
    from dash import _callback

    return _callback.GLOBAL_INLINE_SCRIPTS


def harden(server: Flask, dash_app=None) -> Flask:
    """Add security headers and the CSP, cap request bodies, hide tracebacks, take the signing key.

    Parameters
    ----------
    server : flask.Flask
        The Dash app's server (``app.server``).
    dash_app : dash.Dash, optional
        The app whose inline scripts the CSP allows by hash; default: the Dash app created on
        ``server`` (none for a bare Flask server: then no inline script runs).

    Returns
    -------
    flask.Flask
        The same server, for chaining.

    Notes
    -----
    ``DASH_SECRET_KEY`` becomes ``server.secret_key``: Dash signs background-job handles and
    page tokens with it, so every host and worker behind one address must share it.

    The script hashes are taken on the first response, when every page has declared its
    clientside callbacks (each is an inline script of the index page), and kept.
    """
    secret = settings().secret_key
    if secret:
        server.secret_key = secret
    server.config["MAX_CONTENT_LENGTH"] = MAX_REQUEST_BYTES
    # Never let an exception reach the WSGI server's own (possibly verbose) error page.
    server.config["PROPAGATE_EXCEPTIONS"] = False

    policy: dict[int, str] = {}  # number of inline scripts -> header (they are fixed after start-up)

    def _policy() -> str:
        app = dash_app if dash_app is not None else _dash_app_of(server)
        if app is None:
            return policy.setdefault(0, content_security_policy())
        # pylint: disable=protected-access
        count = len(app._inline_scripts) + len(_inline_pending())
        if count not in policy:
            policy.clear()
            policy[count] = content_security_policy(app.csp_hashes())
        return policy[count]

    @server.after_request
    def _security_headers(response: Response) -> Response:
        for name, value in SECURITY_HEADERS.items():
            response.headers.setdefault(name, value)
        response.headers.setdefault("Content-Security-Policy", _policy())
        if response.mimetype == "text/html" and SESSION_COOKIE not in request.cookies:
            # Names the browser for the one-job-a-session rule (background.session_id); not a login.
            response.set_cookie(SESSION_COOKIE, secrets.token_hex(16), httponly=True, samesite="Lax",
                                secure=request.is_secure)
        return response

    @server.errorhandler(RequestEntityTooLarge)
    def _too_large(_exc: RequestEntityTooLarge) -> Response:
        return _plain(413, f"Request too large: the server reads at most {MAX_REQUEST_BYTES / 1e6:.0f} MB "
                           "a request. Upload smaller files, or fewer at once.")

    @server.errorhandler(Exception)
    def _no_traceback(exc: Exception) -> Response:
        if isinstance(exc, HTTPException) and not isinstance(exc, InternalServerError):
            return exc  # 404, 405, ...: Werkzeug's short pages carry no traceback
        if server.debug:
            raise exc  # debug mode: Dash's dev tools show the traceback to the developer
        server.logger.exception("unhandled error")
        return _plain(500, "Internal server error: the request could not be completed. "
                           "The server keeps running; try again or reload the page.")

    return server


#: What ``python app.py``'s server answers a request line it will not read (Python's http.server
#: stops at 65,536 characters): a crafted or mangled link, never one the app writes.
LINK_TOO_LONG_PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>InerterLab: this link is too long</title></head>
<body style="font-family: sans-serif; max-width: 40em; margin: 3em auto">
<h1>This link is too long to open</h1>
<p>The address has more than 65,536 characters, so the server did not read it (%(code)d: %(message)s).
A link InerterLab writes carries at most a few thousand, even with a network in it.</p>
<p><a href="/">Open InerterLab's home page</a>, or go back and copy the link again.</p>
</body></html>
"""


def dev_request_handler():
    """The development server's request handler: Werkzeug's, answering a request line that is too
    long with :data:`LINK_TOO_LONG_PAGE` instead of http.server's bare 414 page.

    gunicorn (production) has its own limit, ``limit_request_line`` (docs/production.md).
    """
    from werkzeug.serving import WSGIRequestHandler

    class DevRequestHandler(WSGIRequestHandler):
        def send_error(self, code, message=None, explain=None):
            if code == 414:
                self.error_message_format = LINK_TOO_LONG_PAGE
                self.error_content_type = "text/html;charset=utf-8"
            super().send_error(code, message, explain)

    return DevRequestHandler
