"""Production hardening of the Flask server under the Dash app: headers, a body cap, no tracebacks.

``harden(server)`` is called once by app.py. It holds for every way the app is served
(``python app.py``, gunicorn, the test servers), so what the tests see is what production sends.
"""

from __future__ import annotations

import os

from flask import Flask, Response
from werkzeug.exceptions import HTTPException, InternalServerError, RequestEntityTooLarge

from core.defaults import DEFAULTS

#: Largest request body the server reads [bytes]. A 50 MB recording arrives base64-encoded in a
#: JSON callback body: 4/3 x 50 MB = 66.7 MB, plus the page's other state; 72 MB covers that.
MAX_REQUEST_BYTES: int = int(DEFAULTS["server.max_request_bytes"])

#: Sent with every response. The app needs its own origin only (Bootstrap is vendored in assets/),
#: but Dash and Plotly evaluate inline scripts and styles, hence 'unsafe-inline'/'unsafe-eval'.
SECURITY_HEADERS: dict[str, str] = {
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Content-Security-Policy": "frame-ancestors 'none'",
    "Referrer-Policy": "same-origin",
    "Cross-Origin-Opener-Policy": "same-origin",
}


def _plain(status: int, text: str) -> Response:
    return Response(text + "\n", status=status, mimetype="text/plain")


def harden(server: Flask) -> Flask:
    """Add security headers, cap request bodies, hide tracebacks and take the signing key.

    Parameters
    ----------
    server : flask.Flask
        The Dash app's server (``app.server``).

    Returns
    -------
    flask.Flask
        The same server, for chaining.

    Notes
    -----
    ``DASH_SECRET_KEY`` becomes ``server.secret_key``: Dash signs background-job handles and
    page tokens with it, so every host and worker behind one address must share it.
    """
    secret = os.environ.get("DASH_SECRET_KEY")
    if secret:
        server.secret_key = secret
    server.config["MAX_CONTENT_LENGTH"] = MAX_REQUEST_BYTES
    # Never let an exception reach the WSGI server's own (possibly verbose) error page.
    server.config["PROPAGATE_EXCEPTIONS"] = False

    @server.after_request
    def _security_headers(response: Response) -> Response:
        for name, value in SECURITY_HEADERS.items():
            response.headers.setdefault(name, value)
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
