"""/road: the recompute after a control change (server time) and the animation's frame rate in Chromium.

1. Posts the request the browser sends when a /road control changes (``/_dash-update-component``
   through Flask's test client: routing, both simulations, the figure, JSON encoding) for a walk of
   heights, speeds, roads, designs and both tunings (the first change of each design and tuning,
   cold, with the comfort tuning's optimisation, is timed apart); prints median and p95 server time and the response size.
   Goal (issue 12): <= 50 ms.
2. Serves the app on a free port, opens /road in headless Chromium, plays the animation at 1x and
   at 1/4x and reads assets/road.js's own counters: frames drawn over the wall time (fps), the median
   time to draw a frame, and the ``/_dash-update-component`` requests made while playing (must be 0).
   Goal: >= 30 fps. Then the same in classroom mode.

    python benchmarks/bench_road_browser.py [--n 100] [--no-browser]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.road.profiles import ROAD_TEST_PARAMS  # noqa: E402
from pages import _road_model as model  # noqa: E402
from pages._ids import RoadIds  # noqa: E402

GOAL_MS = 50.0
GOAL_FPS = 30.0
REQUESTS = ("return performance.getEntriesByType('resource')"
            ".filter((e) => e.name.includes('/_dash-update-component')).length")


def road_callback(dependencies: list[dict]) -> dict:
    for dep in dependencies:
        if f"{RoadIds.RUN}.data" in dep["output"]:
            return dep
    raise SystemExit("no callback outputs the road run")


def request_body(dep: dict, design: str, values: dict, tuning: str = "paper") -> dict:
    """The JSON body the renderer posts when a control changes to ``values``."""
    control_ids = [{"type": RoadIds.CONTROL, "param": p} for p in model.PAGE_PARAMS]
    row_ids = [{"type": RoadIds.ROW, "param": p} for p in model.PAGE_PARAMS]
    outputs = []
    for part in dep["output"].strip(".").split("..."):
        component, prop = part.rsplit(".", 1)
        outputs.append([{"id": i, "property": prop} for i in row_ids] if component.startswith("{")
                       else {"id": component, "property": prop})
    return {
        "output": dep["output"], "outputs": outputs,
        "inputs": [{"id": RoadIds.DESIGN, "property": "value", "value": design},
                   {"id": RoadIds.TUNING, "property": "value", "value": tuning},
                   [{"id": i, "property": "value", "value": values[i["param"]]} for i in control_ids]],
        "changedPropIds": [json.dumps(control_ids[1], sort_keys=True, separators=(",", ":")) + ".value"],
        "state": [[{"id": i, "property": "id", "value": i} for i in control_ids],
                  {"id": RoadIds.MODE, "property": "data", "value": "lab"}],
    }


def server_time(n: int) -> None:
    from app import app

    client = app.server.test_client()
    client.get("/road")
    dep = road_callback(client.get("/_dash-dependencies").get_json())
    base = {name: ROAD_TEST_PARAMS[name].default for name in model.PAGE_PARAMS}
    # Each design under each tuning once, cold: the comfort tuning's J1 optimisation runs here, once a
    # process (pages._road_model caches it), and every later change reuses it.
    first = {}
    for tuning in model.TUNINGS:
        for design in model.design_ids():
            start = time.perf_counter()
            response = client.post("/_dash-update-component", json=request_body(dep, design, base, tuning))
            first[design, tuning] = (time.perf_counter() - start) * 1e3
            if response.status_code != 200:
                raise SystemExit(f"callback failed: {response.status_code} {response.data[:300]!r}")
    print("first change for each design and tuning (cold caches: simulations, and for comfort the optimisation):")
    for tuning in model.TUNINGS:
        print(f"  {tuning:<8} " + "  ".join(f"{d} {first[d, tuning]:.0f} ms" for d in model.design_ids()))
    cases = []
    for i in range(n + 10):
        values = dict(base, height=0.01 + 0.005 * (i % 20), speed=5.0 + (i % 7) * 2.5)
        if i % 5 == 4:
            values["road"] = ("kerb", "sine", "sweep", "random")[i // 5 % 4]
        design = model.design_ids()[i % len(model.design_ids())] if i % 3 == 2 else "s2"
        cases.append((design, values, model.TUNINGS[i // 2 % 2]))
    times, sizes = [], []
    for i, (design, values, tuning) in enumerate(cases):
        body = request_body(dep, design, values, tuning)
        start = time.perf_counter()
        response = client.post("/_dash-update-component", json=body)
        elapsed = (time.perf_counter() - start) * 1e3
        if response.status_code != 200:
            raise SystemExit(f"callback failed: {response.status_code} {response.data[:300]!r}")
        if i >= 10:
            times.append(elapsed)
            sizes.append(len(response.data))
    median, p95 = statistics.median(times), statistics.quantiles(times, n=20)[-1]
    print(f"/road control change -> both runs, figure, numbers: {len(times)} changes (3 s at 1 ms each)")
    print(f"  server time   median {median:.2f} ms   p95 {p95:.2f} ms   (goal <= {GOAL_MS:g} ms: "
          f"{'met' if median <= GOAL_MS else 'NOT met'})")
    print(f"  response size median {statistics.median(sizes) / 1e3:.1f} kB, largest {max(sizes) / 1e3:.1f} kB")


def _serve():
    import logging

    from werkzeug.serving import make_server

    from app import app

    logging.getLogger("werkzeug").setLevel(logging.ERROR)  # no line a request

    server = make_server("127.0.0.1", 0, app.server, threaded=True)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def _wait(driver, script: str, timeout: float = 20.0):
    end = time.time() + timeout
    while time.time() < end:
        value = driver.execute_script(script)
        if value:
            return value
        time.sleep(0.1)
    raise SystemExit(f"timed out waiting for: {script}")


def browser_fps(seconds: float) -> None:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options

    os.environ.setdefault("SE_OFFLINE", "true")
    server = _serve()
    options = Options()
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1600"):
        options.add_argument(flag)
    options.binary_location = os.environ.get("DASH_TEST_CHROMEPATH", "/usr/bin/chromium")
    driver = webdriver.Chrome(options=options)
    base = f"http://127.0.0.1:{server.server_port}"
    ready = ("return document.querySelectorAll('#road-stage .road-car').length === 2 && "
             "document.querySelector('#road-graph-wrap .js-plotly-plot .main-svg') !== null")
    try:
        print(f"animation in headless Chromium ({driver.capabilities.get('browserVersion', '?')}), "
              f"{seconds:g} s of wall time each")
        for mode, query in (("lab", ""), ("classroom", "?classroom=1")):
            driver.get(base + "/road" + query)
            _wait(driver, ready)
            for speed in (1.0, 0.25):
                if mode == "lab":
                    driver.execute_script(f"document.querySelector('[data-speed=\"{speed:g}\"]').click();")
                before = driver.execute_script(REQUESTS)
                driver.execute_script("document.getElementById('road-replay').click();")
                time.sleep(seconds if speed < 1 else min(seconds, 2.8))  # 1x ends after the 3 s run
                status = driver.execute_script("return window.inerterlabRoad.status()")
                during = driver.execute_script(REQUESTS) - before
                fps = 1000.0 * status["frames"] / status["elapsedMs"] if status["elapsedMs"] else 0.0
                label = f"{mode}, {status['speed']:g}x"
                print(f"  {label:<16} {fps:6.1f} fps ({status['frames']} frames in {status['elapsedMs'] / 1e3:.2f} s), "
                      f"draw median {status['renderMedianMs']:.2f} ms, server requests while playing: {during} "
                      f"(goal >= {GOAL_FPS:g} fps: {'met' if fps >= GOAL_FPS and during == 0 else 'NOT met'})")
                if mode == "classroom":
                    break  # classroom mode has one speed
    finally:
        driver.quit()
        server.shutdown()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=100, help="control changes to time")
    parser.add_argument("--seconds", type=float, default=4.0, help="wall time of each animation measure")
    parser.add_argument("--no-browser", action="store_true", help="only the server time")
    args = parser.parse_args()
    print(f"load average (1 min): {os.getloadavg()[0]:.2f}")
    server_time(args.n)
    if not args.no_browser:
        browser_fps(args.seconds)


if __name__ == "__main__":
    main()
