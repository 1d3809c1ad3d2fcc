"""What the browser tests share: waiting for the page, reading a figure as plotly.js holds it."""

from __future__ import annotations

import time


def wait_until(predicate, timeout: float = 10.0):
    """``predicate()``'s first truthy value, polled every 0.1 s; AssertionError after ``timeout`` [s]."""
    end = time.time() + timeout
    while time.time() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError("condition not met in time")
