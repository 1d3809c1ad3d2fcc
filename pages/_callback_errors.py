"""The last net under every callback: an error no callback caught becomes a message on the page.

Each page names the problems it expects (a bad value, an unreadable file) itself, next to the box.
What is left is a request no page expected: a crafted post, a value of a type no control sends, a
bug. Dash hands such an exception to the app's ``on_error`` (:func:`on_callback_error`): the
exception goes to the server's log (logger ``inerterlab.callbacks``, with its traceback), every
output of the callback keeps what it showed, and the shell's alert says that this view could not be
updated and may no longer match its inputs, instead of an HTTP 500 that leaves the page silently
stale. ``tests/pages/test_fuzz_callbacks.py`` posts any JSON to every callback and checks both.
"""

from __future__ import annotations

import logging

import dash
import dash_bootstrap_components as dbc

from pages._ids import AppIds

LOG = logging.getLogger("inerterlab.callbacks")


def error_alert() -> dbc.Alert:
    """The shell's alert for :func:`on_callback_error` (closed until an error)."""
    return dbc.Alert(id=AppIds.ERROR, color="danger", is_open=False, dismissable=True, className="app-error mb-2")


def on_callback_error(exc: Exception) -> None:
    """Dash's ``on_error``: log ``exc`` and tell the user; None keeps every output as it was."""
    outputs = ", ".join(sorted({str(o["id"]).split(".")[0] if isinstance(o, dict) else str(o)
                                for o in _outputs()}))
    LOG.error("callback %s failed: %s: %s", outputs or "?", type(exc).__name__, exc, exc_info=exc)
    dash.set_props(AppIds.ERROR, {
        "is_open": True,
        "children": ("This view could not be updated: the page sent something it could not read "
                     f"({type(exc).__name__}). What it shows may no longer match its boxes; "
                     "change a value again or reload the page. The error is in the server's log."),
    })


def _outputs() -> list:
    try:
        spec = dash.callback_context.outputs_list
    except Exception:  # outside a request: nothing to name
        return []
    flat = []
    for item in spec if isinstance(spec, list) else [spec]:
        flat.extend(item if isinstance(item, list) else [item])
    return flat
