"""How fast the explorer's figure follows a key press on a slider, measured inside headless Chromium.

Starts ``python app.py`` (from ``--repo``, default this checkout) on a free port, opens /explorer in
headless Chromium, and presses ArrowRight / ArrowLeft on a slider ``--n`` times. The page records
the time of each keydown (a capturing listener on the document) and of each ``plotly_afterplot``
of the explorer's graph; one sample is the time from a keydown (its event timeStamp) to the first
afterplot after it. Between presses the script waits until the page is quiet (the numbers' server
callback answered, no redraw for ``--settle-ms``), so presses do not overlap. Prints median and p90,
and, for issue 18, the time from the key to the settled figure (its last redraw or the last change
of the J1 card's text, whichever is later: a write of the text already shown is no change), the
redraws a key press causes, and the redraws a second while the thumb is dragged for about 3 s (each
task that changed the curves' lines on the page, however they were drawn).

Issue 12's goal: median <= 25 ms (73 ms, p90 83 ms before the curves were drawn in the browser).
Issue 18's: settled <= 40 ms median, one redraw a key, >= 30 redraws/s in a drag.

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
#: Issue 18's goals: key -> settled figure (curves, markers, numbers), and redraws a second in a drag.
SETTLED_GOAL_MS = 40.0
DRAG_GOAL_PER_S = 30.0

# Recorded in the page: keydown times (the event's own timeStamp: when the browser took the key, so
# neither the listeners' order nor work done before this listener runs can hide time) and afterplot
# times (performance.now(); the same clock), in ms.
PROBE = """
window.__bench = {keys: [], plots: [], numbers: [], curves: [], moves: []};
document.addEventListener('keydown', (e) => window.__bench.keys.push(e.timeStamp), true);
document.addEventListener('pointermove', (e) => window.__bench.moves.push(e.timeStamp), true);
const gd = document.querySelector('#explorer-graph .js-plotly-plot');
gd.on('plotly_afterplot', () => window.__bench.plots.push(performance.now()));
// A drag's redraws: each time the curves' lines change on the page, however they were drawn (a whole
// redraw, plotly.js's animate, or explorer.js moving the paths): one observer call a task that
// changed them.
new MutationObserver((records) => {
    if (records.some((r) => r.target.classList && r.target.classList.contains('js-line'))) {
        window.__bench.curves.push(performance.now());
    }
}).observe(gd, {subtree: true, attributes: true, attributeFilter: ['d']});
// The numbers: J1's card changes its text (a write of the text already shown changes nothing one sees).
const card = document.querySelector('#explorer-j1');
let cardText = card.textContent;
new MutationObserver(() => {
    if (card.textContent !== cardText) {
        cardText = card.textContent;
        window.__bench.numbers.push(performance.now());
    }
}).observe(card, {subtree: true, childList: true, characterData: true});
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
    deadline = time.time() + 120  # the imports take 20 s on a machine busy with other suites
    while time.time() < deadline:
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


def measure(url: str, n: int, param: str, settle_ms: float, query: str = "") -> dict[str, list[float]]:
    """For ``n`` key presses on slider ``param`` of ``/explorer<query>``: ``first`` (keydown -> first
    afterplot [ms]), ``settled`` (keydown -> the last afterplot or numbers' change before the page is
    quiet [ms]), ``redraws`` (afterplots a key), ``drag_rate`` and ``moves_rate`` (:func:`drag_rate`)."""
    from selenium.webdriver.common.keys import Keys

    browser = driver()
    try:
        browser.get(url + "/explorer" + query)
        wait_for(lambda: browser.execute_script(
            "const gd = document.querySelector('#explorer-graph .js-plotly-plot');"
            "return gd && gd._fullData && gd._fullData.length > 1;"), timeout=60)
        time.sleep(1.0)
        browser.execute_script(PROBE)
        thumb = browser.find_element("css selector", f'.param-row[data-param="{param}"] [role=slider]')
        browser.execute_script("arguments[0].scrollIntoView({block: 'center'}); arguments[0].focus();", thumb)
        samples: dict[str, list[float]] = {"first": [], "settled": [], "redraws": []}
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
                key_t, plots, numbers = browser.execute_script(
                    "const b = window.__bench; return [b.keys[b.keys.length - 1], b.plots, b.numbers];")
                after = [t for t in plots if t > key_t]
                samples["first"].append(min(after) - key_t)
                samples["settled"].append(max(after + [t for t in numbers if t > key_t]) - key_t)
                samples["redraws"].append(float(len(after)))
        samples["drag_rate"], samples["moves_rate"] = map(list, zip(drag_rate(browser, thumb)))
        return samples
    finally:
        browser.quit()


def drag_rate(browser, thumb, seconds: float = 3.0) -> tuple[float, float]:
    """Redraws of the curves per second while the thumb is dragged back and forth for ``seconds``
    (real mouse events through the DevTools protocol, 4 px a step, as fast as they go through;
    selenium's action chains take about 0.1 s a step here), and the pointer moves a second that
    reached the page (the most there can be: a move the page is busy for is sent late)."""
    x, y = browser.execute_script(
        "const r = arguments[0].getBoundingClientRect(); return [r.left + r.width / 2, r.top + r.height / 2];", thumb)
    before = browser.execute_script("return [window.__bench.curves.length, window.__bench.moves.length];")

    def mouse(kind: str, at: float, **extra) -> None:
        browser.execute_cdp_cmd("Input.dispatchMouseEvent", {"type": kind, "x": at, "y": y, "button": "left",
                                                             "buttons": 1, **extra})

    mouse("mousePressed", x, clickCount=1)
    end, step, i = time.time() + seconds, 0, 0
    while time.time() < end:
        step += 4 if (i // 25) % 2 == 0 else -4
        mouse("mouseMoved", x + step)
        i += 1
    mouse("mouseReleased", x + step, clickCount=1)
    plots, moves = browser.execute_script(
        "return [window.__bench.curves.slice(arguments[0]), window.__bench.moves.slice(arguments[1])];", *before)
    if len(plots) < 2:
        return 0.0, len(moves)
    # Between the drag's first and last redraw.
    return (len(plots) - 1) / ((plots[-1] - plots[0]) / 1e3), len(moves) / ((moves[-1] - moves[0]) / 1e3)


def _spread(values: list[float]) -> str:
    values = sorted(values)
    p90 = values[min(len(values) - 1, int(round(0.9 * (len(values) - 1))))]
    return f"median {statistics.median(values):.1f} ms, p90 {p90:.1f} ms, min {values[0]:.1f}, max {values[-1]:.1f}"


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
    load = os.getloadavg()[0]
    first, settled = statistics.median(samples["first"]), statistics.median(samples["settled"])
    rate = samples["drag_rate"][0]
    print(f"explorer ({args.measure}), {len(samples['first'])} presses on {args.param}, load {load:.1f}")
    print(f"  keydown -> first plotly_afterplot: {_spread(samples['first'])}; "
          f"goal median <= {GOAL_MS:.0f} ms: {'met' if first <= GOAL_MS else 'NOT met'}")
    print(f"  keydown -> settled (last redraw or numbers): {_spread(samples['settled'])}; "
          f"goal median <= {SETTLED_GOAL_MS:.0f} ms: {'met' if settled <= SETTLED_GOAL_MS else 'NOT met'}")
    print(f"  redraws a key press: median {statistics.median(samples['redraws']):.0f}, "
          f"max {max(samples['redraws']):.0f}; goal 1")
    print(f"  while dragging: {rate:.1f} redraws/s; goal >= {DRAG_GOAL_PER_S:.0f}: "
          f"{'met' if rate >= DRAG_GOAL_PER_S else 'NOT met'} ({samples['moves_rate'][0]:.1f} pointer moves/s "
          "reached the page)")


if __name__ == "__main__":
    main()
