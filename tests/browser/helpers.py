"""What the browser tests share: waiting for the page, reading a figure as plotly.js holds it."""

from __future__ import annotations

import json
import os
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


SETTLED = """
const plots = Array.from(document.querySelectorAll('.js-plotly-plot'));
return document.querySelectorAll('.dash-graph-spinner, [data-dash-is-loading="true"]').length === 0
    && Array.from(document.querySelectorAll('.dash-graph')).every((g) => g.querySelector('.js-plotly-plot .main-svg'))
    && plots.every((gd) => gd._fullLayout && gd.querySelector('.main-svg'));
"""


def settled(duo) -> bool:
    """Whether the page has stopped laying out: every figure's code loaded and drawn, no callback pending."""
    return bool(duo.driver.execute_script(SETTLED))


def settle(duo, timeout: float = 60.0) -> None:
    """Waits until the page is :func:`settled`. A click before that can land on whatever a figure
    arriving above pushes under it."""
    wait_until(lambda: settled(duo), timeout=timeout)


def in_sight(duo, element) -> bool:
    """Scrolls ``element`` to the bottom of the window; whether it is then wholly in sight (not under a
    part of the page that sticks to the top of a phone's screen)."""
    return duo.driver.execute_script(
        "arguments[0].scrollIntoView({block: 'end'}); const r = arguments[0].getBoundingClientRect();"
        "return r.top > 0 && r.bottom <= window.innerHeight;", element)


def walk(node):
    """Every Dash component of a layout tree, depth first (strings and None are skipped)."""
    if isinstance(node, (list, tuple)):
        for child in node:
            yield from walk(child)
        return
    if node is None or isinstance(node, (str, int, float)):
        return
    yield node
    yield from walk(getattr(node, "children", None))


def component_ids(tree) -> list[str]:
    """The DOM ids of a layout tree (a pattern-matching id as Dash writes it: sorted compact JSON)."""
    ids = []
    for component in walk(tree):
        value = getattr(component, "id", None)
        if isinstance(value, dict):
            value = json.dumps(value, sort_keys=True, separators=(",", ":"))
        if value is not None:
            ids.append(str(value))
    return ids


def text_of(node) -> str:
    """The text a component shows (its string children, joined)."""
    if isinstance(node, str):
        return node
    if isinstance(node, (list, tuple)):
        return "".join(text_of(child) for child in node)
    if node is None or isinstance(node, (int, float)):
        return "" if node is None else str(node)
    return text_of(getattr(node, "children", None))


def page_heading(tree) -> str:
    """The first h1 or h2 of a page's layout: what the page shows as its title."""
    from dash import html

    for component in walk(tree):
        if isinstance(component, (html.H1, html.H2)):
            return text_of(component).strip()
    return ""


def as_phone(duo, height: int = 900) -> None:
    """The page in a 390 px phone's viewport (CDP device emulation), checked not to scroll sideways."""
    duo.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                               {"width": 390, "height": height, "deviceScaleFactor": 1, "mobile": True})
    wait_until(lambda: duo.driver.execute_script("return window.innerWidth") == 390, timeout=10)
    widths = duo.driver.execute_script("return [window.innerWidth, document.documentElement.scrollWidth]")
    assert widths[1] <= 390, widths


def shot(duo, name: str) -> None:
    """A screenshot ``name``.png in the folder INERTERLAB_SHOTS names (none without it)."""
    folder = os.environ.get("INERTERLAB_SHOTS")
    if folder:
        duo.driver.save_screenshot(os.path.join(folder, f"{name}.png"))
