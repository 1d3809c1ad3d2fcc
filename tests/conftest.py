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
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pytest

CHROMIUM = os.environ.get("DASH_TEST_CHROMEPATH", "/usr/bin/chromium")
CHROMEDRIVER = shutil.which("chromedriver")

# Each test process (an xdist worker, or the one process) has a cache folder of its own, made new
# for the run: the background jobs, the catalogue's store and the uploads of one never meet another's
# or a developer's ./cache. Set before app.py is imported (it opens the folder).
os.environ["INERTERLAB_CACHE_DIR"] = tempfile.mkdtemp(
    prefix=f"inerterlab-tests-{os.environ.get('PYTEST_XDIST_WORKER', 'main')}-",
    dir=os.environ.get("INERTERLAB_TEST_CACHE_ROOT"))

# Bytecode is kept, outside the tree. A machine that sets PYTHONDONTWRITEBYTECODE (this one does)
# made every xdist worker and each of the hundreds of `python -m core`, gunicorn and Celery processes
# the suite starts compile the app's modules again: 0.1-0.2 s of CPU a process, 7 s a worker's
# collection. Set before the workers and those processes start, so they inherit it.
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
os.environ.setdefault("PYTHONPYCACHEPREFIX", os.path.join(tempfile.gettempdir(), "inerterlab-pycache"))
sys.dont_write_bytecode = False
sys.pycache_prefix = os.environ["PYTHONPYCACHEPREFIX"]

# Selenium must not look for drivers online; dash.testing reads the browser binary from here.
os.environ.setdefault("SE_OFFLINE", "true")
if os.path.exists(CHROMIUM):
    os.environ.setdefault("DASH_TEST_CHROMEPATH", CHROMIUM)

# Every test process runs BLAS with the threads the app's processes use (background/threads.py): the
# count changes the order of BLAS's sums, and the production tests compare a worker's answers with
# ones computed here to the last bit.
from background.threads import follow_settings

follow_settings()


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


def pytest_xdist_auto_num_workers(config):
    """``-n auto`` (pytest.ini): a worker a core, and one more when browser tests may run.

    Each worker collects the whole suite (18 s of CPU measured here), so a worker that only queues for a
    core costs a collection; a browser test waits on Chromium and a server, and a third worker fills
    those waits on this 2-core machine. PYTEST_XDIST_AUTO_NUM_WORKERS still decides when set.
    """
    if os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS"):
        return None
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return cores if "not browser" in (config.option.markexpr or "") else cores + 1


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


@pytest.fixture(scope="session")
def browser_session(request, inerterlab_app, tmp_path_factory):
    """One Chromium and one app server for all the browser tests of this process (an xdist worker).

    A browser start and a server start cost about a second a test; :func:`duo` gives each test the
    same browser reset to a new visitor's (no cookies, no storage, no emulation, no downloads).
    """
    from dash.testing.application_runners import ThreadedRunner
    from dash.testing.composite import DashComposite

    downloads = tmp_path_factory.mktemp("download")
    option = request.config.getoption
    with ThreadedRunner() as runner, DashComposite(
        server=runner, browser=option("webdriver"), remote=option("remote"), remote_url=option("remote_url"),
        headless=option("headless"), options=request.config.hook.pytest_setup_options(),
        download_path=str(downloads), percy_assets_root=option("percy_assets"),
        percy_finalize=option("nopercyfinalize"), pause=option("pause"),
    ) as composite:
        composite.start_server(inerterlab_app, navigate=False, port=free_port())
        composite._url = composite.server.url  # what start_server's navigation would have set
        composite.added_scripts = []
        send = composite.driver.execute_cdp_cmd

        def execute_cdp_cmd(cmd: str, args: dict):
            # A script added to every new document outlives the test: note it, the reset removes it.
            result = send(cmd, args)
            if cmd == "Page.addScriptToEvaluateOnNewDocument":
                composite.added_scripts.append(result["identifier"])
            return result

        composite.driver.execute_cdp_cmd = execute_cdp_cmd

        def open_path(path: str) -> None:
            composite.driver.get(f"{composite.server_url}{path}")
            composite.wait_for_element("#react-entry-point ._dash-undo-redo, #app-navbar", timeout=10)

        composite.open = open_path
        composite.find_element = patient_find(composite)
        yield composite


#: How long ``duo.find_element`` looks for an element that is not there yet [s].
FIND_WAIT_S = 20


def patient_find(composite):
    """``composite.find_element`` that looks again for up to :data:`FIND_WAIT_S` before it fails.

    An element a test means to use is one a person would wait to see: a dcc.Dropdown's code comes in
    a chunk of its own after the page's other controls (twice found missing under load, 2026-12-18),
    and a callback's output lands a moment after its input. ``find_elements`` (plural) does not wait:
    it is how a test sees that something is absent.
    """
    from selenium.common.exceptions import NoSuchElementException
    from selenium.webdriver.common.by import By

    at_once = composite.find_element

    def find_element(selector, attribute="CSS_SELECTOR"):
        try:
            return at_once(selector, attribute)
        except NoSuchElementException:
            by = getattr(By, attribute.upper())
            return composite._wait_for(lambda driver: driver.find_element(by, selector), FIND_WAIT_S,
                                       f"no element {selector!r} after {FIND_WAIT_S} s")

    return find_element


def reset_browser(composite) -> None:
    """The shared browser as a new visitor finds it: a blank page, no cookies (so a new session),
    no local or session storage, no device emulation or added scripts, no downloads, no old logs."""
    driver = composite.driver
    if driver.current_url.startswith(composite.server_url):
        driver.execute_script("window.localStorage.clear(); window.sessionStorage.clear();")
    driver.get("about:blank")
    # Every cookie of the browser: WebDriver's delete_all_cookies removes only the current page's, and
    # on about:blank that is none, so the session cookie outlived the test, and a job an earlier test
    # left running made a later one "already have a job queued or running".
    driver.execute_cdp_cmd("Network.clearBrowserCookies", {})
    for identifier in composite.added_scripts:
        composite.driver.execute_cdp_cmd("Page.removeScriptToEvaluateOnNewDocument", {"identifier": identifier})
    composite.added_scripts.clear()
    driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
    # Tall enough that every control is above the fold: a person scrolls, a click here cannot.
    driver.set_window_size(1400, 2600)
    for kept in Path(composite.download_path).iterdir():
        kept.unlink()
    driver.get_log("browser")  # read and dropped: get_logs() reports this test's entries only
    composite._last_ts = 0


@pytest.fixture
def duo(browser_session):
    """The shared browser and app server, reset; the test opens pages with ``duo.open(path)``."""
    reset_browser(browser_session)
    return browser_session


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
