"""How fast the explorer's figure follows a key press on a slider, measured inside headless Chromium.

Starts ``python app.py`` (from ``--repo``, default this checkout) on a free port, opens /explorer in
headless Chromium, and presses ArrowRight / ArrowLeft on a slider ``--n`` times. The page records
the time of each keydown (a capturing listener on the document) and of each ``plotly_afterplot``
of the explorer's graph; one sample is the time from a keydown (its event timeStamp) to the first
afterplot after it. Between presses the script waits until the page is quiet (the numbers' server
callback answered, no redraw for ``--settle-ms``), so presses do not overlap. Prints median and p90.

Issue 12's goal: median <= 25 ms (73 ms, p90 83 ms before the curves were drawn in the browser).

    python benchmarks/bench_explorer_browser.py [--n 60] [--param k2] [--repo PATH] [--url URL]

``--repo`` measures another checkout (``git worktree add /tmp/before <commit>`` for a before/after);
``--url`` an app that is already running.
"""

from __future__ import annotations

import argparse
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = os.environ.get("DASH_TEST_CHROMEPATH", "/usr/bin/chromium")
CHROMEDRIVER = "/usr/bin/chromedriver"
FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-background-networking",
         "--window-size=1400,1000")
GOAL_MS = 25.0

# Recorded in the page: keydown times (the event's own timeStamp: when the browser took the key, so
# neither the listeners' order nor work done before this listener runs can hide time) and afterplot
# times (performance.now(); the same clock), in ms.
PROBE = """
window.__bench = {keys: [], plots: []};
document.addEventListener('keydown', (e) => window.__bench.keys.push(e.timeStamp), true);
const gd = document.querySelector('#explorer-graph .js-plotly-plot');
gd.on('plotly_afterplot', () => window.__bench.plots.push(performance.now()));
"""


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def start_app(repo: Path) -> tuple[subprocess.Popen, str]:
    """``python app.py`` of ``repo`` on a free port; returns the process and its base URL."""
    port = free_port()
    env = {**os.environ, "PORT": str(port), "HOST": "127.0.0.1",
           "INERTERLAB_CACHE_DIR": tempfile.mkdtemp(prefix="bench-explorer-")}
    env.pop("DASH_DEBUG", None)
    proc = subprocess.Popen([sys.executable, "app.py"], cwd=repo, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    for _ in range(200):
        try:
            urllib.request.urlopen(url + "/explorer", timeout=2)
            return proc, url
        except OSError:
            if proc.poll() is not None:
                raise SystemExit(f"app.py in {repo} exited with {proc.returncode}")
            time.sleep(0.1)
    proc.terminate()
    raise SystemExit("app.py did not start")


def driver():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    os.environ.setdefault("SE_OFFLINE", "true")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    return webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)


def wait_for(predicate, timeout: float = 10.0):
    end = time.time() + timeout
    while time.time() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.02)
    raise SystemExit("the page did not get there in time")


def measure(url: str, n: int, param: str, settle_ms: float, query: str = "") -> list[float]:
    """``n`` keydown -> afterplot latencies [ms] on slider ``param`` of ``/explorer<query>``."""
    from selenium.webdriver.common.keys import Keys

    browser = driver()
    try:
        browser.get(url + "/explorer" + query)
        wait_for(lambda: browser.execute_script(
            "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
            "return gd && gd._fullData && gd._fullData.length > 1;"))
        time.sleep(1.0)
        browser.execute_script(PROBE)
        thumb = browser.find_element("css selector", f'.param-row[data-param="{param}"] [role=slider]')
        browser.execute_script("arguments[0].scrollIntoView({block: 'center'}); arguments[0].focus();", thumb)
        samples = []
        for i in range(n + 5):
            # Back and forth, so the slider never sticks at an end.
            key = Keys.ARROW_RIGHT if (i // 10) % 2 == 0 else Keys.ARROW_LEFT
            before = browser.execute_script("return [window.__bench.keys.length, window.__bench.plots.length];")
            thumb.send_keys(key)
            wait_for(lambda: browser.execute_script(
                "const b = window.__bench; return b.keys.length > arguments[0] && "
                "b.plots.some(t => t > b.keys[b.keys.length - 1]);", before[0]))
            # Quiet: no request in flight and no redraw for settle_ms.
            wait_for(lambda: browser.execute_script(
                "const b = window.__bench; const last = b.plots[b.plots.length - 1];"
                "const busy = document.querySelector('[data-dash-is-loading=\"true\"]');"
                "return !busy && performance.now() - last > arguments[0];", settle_ms))
            if i >= 5:  # the first presses warm the JIT and the server
                key_t, plots = browser.execute_script(
                    "const b = window.__bench; return [b.keys[b.keys.length - 1], b.plots];")
                samples.append(min(t for t in plots if t > key_t) - key_t)
        return samples
    finally:
        browser.quit()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=60, help="key presses to time (>= 50 for the issue)")
    parser.add_argument("--param", default="k2", help="slider to press on")
    parser.add_argument("--settle-ms", type=float, default=250.0, help="quiet time between presses")
    parser.add_argument("--repo", type=Path, default=ROOT, help="checkout whose app.py to start")
    parser.add_argument("--url", help="measure an app already running here instead")
    parser.add_argument("--measure", default="J", help="the measure the explorer shows: J (the DMF) or a ride "
                        "measure J1, J1w, J3, J5 (its output's curves)")
    args = parser.parse_args()

    proc = None
    url = args.url
    if url is None:
        proc, url = start_app(args.repo)
    try:
        query = "" if args.measure == "J" else f"?measure={args.measure}&road=C&speed=20"
        samples = measure(url, args.n, args.param, args.settle_ms, query)
    finally:
        if proc is not None:
            proc.terminate()
            proc.wait(timeout=10)
    samples.sort()
    median = statistics.median(samples)
    p90 = samples[min(len(samples) - 1, int(round(0.9 * (len(samples) - 1))))]
    load = os.getloadavg()[0]
    print(f"explorer ({args.measure}) keydown -> plotly_afterplot over {len(samples)} presses on {args.param} "
          f"(load {load:.1f}): median {median:.1f} ms, p90 {p90:.1f} ms, min {samples[0]:.1f}, "
          f"max {samples[-1]:.1f}; goal median <= {GOAL_MS:.0f} ms: {'met' if median <= GOAL_MS else 'NOT met'}")


if __name__ == "__main__":
    main()
