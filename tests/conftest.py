"""Browser fixtures: dash.testing's ``dash_duo`` driving Debian's headless Chromium.

Browser tests live in tests/browser and carry the ``browser`` mark. Without Chromium they are
skipped on a developer machine but fail under CI (``CI=true``): a browser test never silently
passes by not running.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import shutil
import socket
from dataclasses import dataclass

import pytest

CHROMIUM = os.environ.get("DASH_TEST_CHROMEPATH", "/usr/bin/chromium")
CHROMEDRIVER = shutil.which("chromedriver")

# Selenium must not look for drivers online; dash.testing reads the browser binary from here.
os.environ.setdefault("SE_OFFLINE", "true")
if os.path.exists(CHROMIUM):
    os.environ.setdefault("DASH_TEST_CHROMEPATH", CHROMIUM)


def browser_available() -> bool:
    """Whether Chromium and chromedriver are installed."""
    return os.path.exists(CHROMIUM) and CHROMEDRIVER is not None


def pytest_setup_options():
    """Chromium options of dash.testing (its own defaults add --no-sandbox, --disable-gpu, ...)."""
    from selenium.webdriver.chrome.options import Options

    options = Options()
    for flag in ("--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-background-networking",
                 "--window-size=1400,1000"):
        options.add_argument(flag)
    return options


def pytest_collection_modifyitems(config, items):
    """Skip browser tests without Chromium, except under CI where that is an error."""
    browser_items = [item for item in items if "browser" in item.keywords]
    if not browser_items or browser_available():
        return
    if os.environ.get("CI", "").lower() == "true":
        raise pytest.UsageError(
            f"CI=true but Chromium ({CHROMIUM}) or chromedriver is missing: install chromium and "
            "chromium-driver (.ci/run does) -- browser tests must not be skipped in CI"
        )
    skip = pytest.mark.skip(reason="Chromium or chromedriver not installed (apt-get install chromium chromium-driver)")
    for item in browser_items:
        item.add_marker(skip)


def require_program(path: str | None, what: str, package: str) -> str:
    """``path`` of a program some tests need; without it a skip on a developer machine, an error
    under CI (``CI=true``), where a test must never pass by not running."""
    if path:
        return path
    if os.environ.get("CI", "").lower() == "true":
        pytest.fail(f"CI=true but {what} is missing: apt-get install {package} (.ci/run does); "
                    "its tests must not be skipped in CI")
    pytest.skip(f"{what} not installed (apt-get install {package})")


def free_port() -> int:
    """A TCP port nobody listens on (never 8050: the developer's app may be there)."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture(scope="session")
def inerterlab_app():
    """The app object of app.py (pages registered once per session)."""
    from app import app

    return app


@pytest.fixture
def duo(dash_duo, inerterlab_app):
    """``dash_duo`` with the app started on a free port; the test opens pages with ``duo.open(path)``."""
    port = free_port()
    # Not navigate: every test opens its own page first, so loading the home page here (all of
    # Dash's and Plotly's scripts, a figure) was a second page load a test, about a second each.
    dash_duo.start_server(inerterlab_app, navigate=False, port=port)
    dash_duo._url = dash_duo.server.url  # what start_server's navigation would have set
    # Tall enough that every control is above the fold: a person scrolls, a click here cannot.
    dash_duo.driver.set_window_size(1400, 2600)

    def open_path(path: str) -> None:
        dash_duo.driver.get(f"{dash_duo.server_url}{path}")
        dash_duo.wait_for_element("#react-entry-point ._dash-undo-redo, #app-navbar", timeout=10)

    dash_duo.open = open_path
    return dash_duo


@dataclass(frozen=True)
class CliRun:
    """What one ``python -m core ...`` call returned: exit status, stdout and stderr."""

    code: int
    out: str
    err: str

    def json(self):
        """stdout as the one JSON document it must be (fails the test otherwise)."""
        assert self.code == 0, self.err
        return json.loads(self.out)


def run_cli(*args: object) -> CliRun:
    """``python -m core *args`` in this process, through ``core.cli.main`` (no interpreter start-up).

    A subprocess costs about a second of imports; the CLI's own smoke test keeps one real one.
    """
    from core.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([str(a) for a in args])
    return CliRun(code, out.getvalue(), err.getvalue())


@pytest.fixture
def cli():
    """``cli("peak", "--layout", "S2", "--json")`` -> :class:`CliRun`, in process."""
    return run_cli
