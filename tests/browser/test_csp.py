"""The strict Content-Security-Policy holds in Chromium: every registered page (and the 404 page)
loads, draws its figures and exports one as PNG with no CSP violation, neither as a
``securitypolicyviolation`` event nor in the console.

The pages come from ``dash.page_registry``, so a page added later is covered without editing this.
"""

from __future__ import annotations

import dash
import pytest

from tests.browser.helpers import wait_until

pytestmark = pytest.mark.browser

# Runs before any script of each document (Chrome DevTools Protocol), so a violation during the
# page's own start-up is recorded too.
RECORD_VIOLATIONS = """
window.__csp = [];
document.addEventListener('securitypolicyviolation', (e) => window.__csp.push(
    [e.effectiveDirective, e.blockedURI, e.sourceFile + ':' + e.lineNumber, e.sample].join(' | ')));
"""

# Every figure is drawn, and plotly.js can export the first one (the PNG/SVG buttons): a data: image.
SETTLED = """
const graphs = Array.from(document.querySelectorAll('.js-plotly-plot'));
const drawn = graphs.every((gd) => gd._fullLayout && gd.querySelector('.main-svg'));
const loading = document.querySelector('[data-dash-is-loading="true"]');
return {graphs: graphs.length, drawn: drawn, loading: Boolean(loading),
        text: document.querySelector('#_pages_content') ? document.querySelector('#_pages_content').innerText.length : 0};
"""

EXPORT_PNG = """
const done = arguments[arguments.length - 1];
const gd = document.querySelector('.js-plotly-plot');
if (!gd) { done('no graph'); return; }
window.Plotly.toImage(gd, {format: 'png', width: 400, height: 300})
    .then((url) => done(url.slice(0, 22)), (err) => done('error: ' + err));
"""


def page_paths() -> list[str]:
    from app import app  # noqa: F401  (registers the pages)

    return sorted(page["relative_path"] for page in dash.page_registry.values()) + ["/no-such-page"]


def test_the_policy_is_strict(inerterlab_app):
    response = inerterlab_app.server.test_client().get("/")
    policy = dict(part.strip().split(" ", 1) for part in response.headers["Content-Security-Policy"].split(";"))
    script = policy["script-src"].split()
    assert script[0] == "'self'" and all(s.startswith("'sha256-") for s in script[1:])
    assert "'unsafe-inline'" not in script and "'unsafe-eval'" not in script
    assert policy["object-src"] == "'none'" and policy["base-uri"] == "'self'"
    assert policy["frame-ancestors"] == "'none'" and policy["default-src"] == "'self'"
    # One hash for each inline script of the index page (the renderer and the clientside callbacks).
    assert len(script) - 1 == response.text.count("<script>") - response.text.count("<!--[if IE]><script>") + 1


@pytest.mark.parametrize("path", page_paths())
def test_a_page_runs_under_the_policy_with_no_violation(duo, path):
    duo.driver.execute_cdp_cmd("Page.addScriptToEvaluateOnNewDocument", {"source": RECORD_VIOLATIONS})
    duo.open(path)
    state = wait_until(lambda: (lambda s: s if s["drawn"] and not s["loading"] and s["text"] else None)(
        duo.driver.execute_script(SETTLED)), timeout=90)  # /ride's first fronts job: seconds under load
    if state["graphs"]:
        duo.driver.set_script_timeout(20)
        assert duo.driver.execute_async_script(EXPORT_PNG) == "data:image/png;base64,"
    assert duo.driver.execute_script("return window.__csp") == []
    logs = duo.get_logs()
    assert not [entry for entry in logs if "Content Security Policy" in entry["message"]], logs
    assert logs == []
