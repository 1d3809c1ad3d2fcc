"""A slow optimisation does not stall the app: a second user's explorer latency while sweeps run.

Starts gunicorn (gunicorn.conf.py) on 127.0.0.1, then measures one explorer user (slider ->
figure requests, one after another with a short pause) twice: alone, and while optimiser users
run 60-point sweeps back to back as background callbacks (the browser's protocol: the first POST
returns signed cacheKey/job handles, then the client polls with them until the result arrives).
Prints median and p99 of both phases and how many sweeps finished.

    python benchmarks/background_isolation.py [--seconds 20] [--optimisers 1] [--redis-url URL]

With ``--redis-url`` (and ``celery -A worker worker`` running against it) the sweeps go to Celery.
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

import requests

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from load_explorer import Gunicorn, explorer_bodies, percentile  # noqa: E402

SWEEP_POINTS = 60


def page_token(url: str) -> str:
    """The signed per-page-load ``end_id`` the renderer echoes as ``endId`` (binds job handles)."""
    html = requests.get(url + "/optimizer", timeout=30).text
    config = json.loads(html.split('<script id="_dash-config" type="application/json">')[1].split("</script>")[0])
    return config["end_id"]


def sweep_body(url: str) -> dict:
    """The sweep callback's request, as the renderer posts it on a click of 'Run sweep'."""
    dep = next(d for d in requests.get(url + "/_dash-dependencies", timeout=10).json()
               if "optimizer-sweep-result.data" in d["output"])
    state = {"optimizer-sweep-param": "k2", "optimizer-sweep-start": 20e3, "optimizer-sweep-stop": 150e3,
             "optimizer-sweep-n": SWEEP_POINTS}
    outputs = [{"id": part.rsplit(".", 1)[0], "property": part.rsplit(".", 1)[1]}
               for part in dep["output"].strip(".").split("...")]
    return {
        "output": dep["output"], "outputs": outputs,
        "inputs": [{"id": "optimizer-sweep-run", "property": "n_clicks", "value": 1}],
        "changedPropIds": ["optimizer-sweep-run.n_clicks"],
        "state": [{"id": s["id"], "property": s["property"], "value": state.get(s["id"], {})} for s in dep["state"]],
    }


def run_sweep(session: requests.Session, url: str, body: dict, end_id: str, stop_at: float) -> bool:
    """One sweep through the background protocol; True when its result arrived."""
    first = session.post(url + "/_dash-update-component", params={"endId": end_id}, json=body, timeout=30).json()
    handles = {"endId": end_id, "cacheKey": first["cacheKey"], "job": first["job"]}
    while time.monotonic() < stop_at + 60:
        time.sleep(0.5)  # the renderer polls every second (interval=1000); twice as often here
        answer = session.post(url + "/_dash-update-component", params=handles, json=body, timeout=30).json()
        if "response" in answer:
            return "optimizer-sweep-result" in answer["response"]
    return False


def optimiser_user(url: str, stop_at: float, done: list) -> None:
    session = requests.Session()
    body, end_id = sweep_body(url), page_token(url)
    while time.monotonic() < stop_at:
        done.append(run_sweep(session, url, body, end_id, stop_at))


def explorer_user(url: str, bodies: list[bytes], seconds: float, pause_s: float = 0.05) -> list[float]:
    """One person moving a slider: a request, its answer, a short pause, the next one."""
    session = requests.Session()
    latencies, i = [], 0
    stop_at = time.monotonic() + seconds
    while time.monotonic() < stop_at:
        t0 = time.perf_counter()
        response = session.post(url + "/_dash-update-component", data=bodies[i % len(bodies)],
                                headers={"Content-Type": "application/json"}, timeout=30)
        latencies.append((time.perf_counter() - t0) * 1e3)
        if response.status_code != 200:
            raise SystemExit(f"explorer request failed: HTTP {response.status_code}")
        i += 1
        time.sleep(pause_s)
    return latencies


def summary(latencies: list[float]) -> str:
    lat = sorted(latencies)
    return (f"{len(lat)} requests, median {statistics.median(lat):.1f} ms, p95 {percentile(lat, 95):.1f} ms, "
            f"p99 {percentile(lat, 99):.1f} ms, max {lat[-1]:.1f} ms")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="length of each phase")
    parser.add_argument("--optimisers", type=int, default=1, help="users running sweeps back to back")
    parser.add_argument("--redis-url", default=None, help="serve background callbacks through Celery")
    args = parser.parse_args()
    env = {"REDIS_URL": args.redis_url} if args.redis_url else {}
    load_before = os.getloadavg()
    with Gunicorn(extra_env=env) as server:
        bodies = explorer_bodies(server.url)
        explorer_user(server.url, bodies, 2.0)  # warm both workers
        alone = explorer_user(server.url, bodies, args.seconds)
        done: list[bool] = []
        stop_at = time.monotonic() + args.seconds + 1.0
        optimisers = [threading.Thread(target=optimiser_user, args=(server.url, stop_at, done), daemon=True)
                      for _ in range(args.optimisers)]
        for thread in optimisers:
            thread.start()
        time.sleep(1.0)  # the first sweep is under way
        busy = explorer_user(server.url, bodies, args.seconds)
        for thread in optimisers:
            thread.join(timeout=120)
    manager = "Celery via " + args.redis_url if args.redis_url else "diskcache (a process per job)"
    print(f"background manager: {manager}; {os.cpu_count()} cores; load average before {load_before[0]:.2f}, "
          f"after {os.getloadavg()[0]:.2f}")
    print(f"  explorer alone:                   {summary(alone)}")
    print(f"  explorer while {args.optimisers} user(s) sweep:   {summary(busy)}")
    print(f"  {SWEEP_POINTS}-point sweeps finished meanwhile: {sum(done)} of {len(done)} started")
    ratio = statistics.median(busy) / statistics.median(alone)
    print(f"  median slowdown x{ratio:.2f}")


if __name__ == "__main__":
    main()
