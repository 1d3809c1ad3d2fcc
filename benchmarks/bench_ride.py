"""Speed of the ride measures (issue 11): one exact measure, an S2 optimisation, a Pareto front, /ride.

Prints the median (and the best) of repeated runs beside each goal:

- all four measures of one design (``quarter_car_measures``): goal <= 50 us;
- S2 optimised for J1 (``optimize("S2", objective="J1")``): goal <= 20 ms;
- a 30-point Pareto front of S2 (``quarter_car_pareto``): goal <= 1 s;
- the /ride slider callback, posted as the browser posts it (``/_dash-update-component``, Flask's
  test client: routing, the callback, JSON encoding), S1 and S2 and with a preset: goal <= 15 ms.

    python benchmarks/bench_ride.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.optimise.paper import optimise  # noqa: E402
from core.optimise.pareto import quarter_car_pareto  # noqa: E402
from core.ride import quarter_car_measures  # noqa: E402
from core.road.spectrum import Road  # noqa: E402
from pages import _format as fmt  # noqa: E402
from pages import _ride_model as model  # noqa: E402
from pages._ids import RideIds  # noqa: E402

SW = {"m1": 35.0, "m2": 250.0, "k1": 150e3, "k2": 120e3}  # Smith & Wang's car


def timed(fn, n: int) -> list[float]:
    """Wall times [s] of ``n`` calls of ``fn`` after one warm-up call."""
    fn()
    out = []
    for _ in range(n):
        start = time.perf_counter()
        fn()
        out.append(time.perf_counter() - start)
    return out


def line(what: str, times: list[float], unit: float, unit_name: str, goal: float) -> None:
    median = statistics.median(times) / unit
    best = min(times) / unit
    verdict = "yes" if median <= goal else "NO"
    print(f"{what:<46} median {median:8.3g} {unit_name}   best {best:8.3g} {unit_name}   "
          f"goal <= {goal:g} {unit_name}: {verdict}")


def measure_block(repeat: int) -> list[float]:
    """Seconds per call of the four measures, over blocks of calls (a single call is below the clock's grain)."""
    road = Road()
    per_block = 2000

    def block():
        for _ in range(per_block):
            quarter_car_measures(30.0, 350.0, 230e3, 50e3, 9019.0, 214.2, road)

    return [t / per_block for t in timed(block, repeat)]


def update_callback(dependencies: list[dict]) -> dict:
    """The registered callback that outputs /ride's transfer figure."""
    for dep in dependencies:
        if f"{RideIds.TRANSFER}.figure" in dep["output"]:
            return dep
    raise SystemExit("no callback outputs /ride's transfer figure")


def request_body(dep: dict, state: dict, sliders: tuple[str, ...], study) -> dict:
    """The JSON body the renderer posts for ``state``."""
    text_ids = [{"type": RideIds.TEXT, "param": name} for name in sliders]
    outputs = []
    for part in dep["output"].strip(".").split("..."):
        component, prop = part.rsplit(".", 1)
        if component.startswith("{"):  # the ALL pattern of the slider boxes
            outputs.append([{"id": i, "property": prop} for i in text_ids])
        else:
            outputs.append({"id": component, "property": prop})
    inputs = [
        [{"id": i, "property": "value", "value": fmt.typed(state[i["param"]])} for i in text_ids],
        {"id": RideIds.KAPPA, "property": "value", "value": fmt.typed(state["kappa"])},
        {"id": RideIds.ROAD, "property": "value", "value": state["road"]},
        {"id": RideIds.PRESET, "property": "value", "value": state["preset"] or None},
        {"id": RideIds.OBJECTIVE, "property": "value", "value": state["objective"]},
        {"id": RideIds.STUDY, "property": "data", "value": study},
    ]
    return {"output": dep["output"], "outputs": outputs, "inputs": inputs,
            "state": [{"id": RideIds.NETWORK, "property": "data", "value": ""}],
            "changedPropIds": [f'{json.dumps(text_ids[0], sort_keys=True, separators=(",", ":"))}.value']}


def callback_times(client, dep, base: dict, sliders, study, n: int) -> tuple[list[float], int]:
    lo, hi, step = model.PARAMS["k2"].slider
    walk = [lo + ((i * 7) % int((hi - lo) / step)) * step for i in range(n + 5)]
    times, size = [], 0
    for i, k2 in enumerate(walk):
        body = request_body(dep, {**base, "k2": k2}, sliders, study)
        start = time.perf_counter()
        response = client.post("/_dash-update-component", json=body)
        elapsed = time.perf_counter() - start
        if response.status_code != 200:
            raise SystemExit(f"callback failed: {response.status_code} {response.data[:300]!r}")
        if i >= 5:
            times.append(elapsed)
            size = max(size, len(response.data))
    return times, size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    q = args.quick
    print(f"load average (1 min) {os.getloadavg()[0]:.2f}")

    line("four measures of one design (S2)", measure_block(5 if q else 15), 1e-6, "us", 50)
    line("S2 optimised for J1 (S&W car, k2 120 kN/m)",
         timed(lambda: optimise("S2", **SW, objective="J1"), 10 if q else 40), 1e-3, "ms", 20)
    line("S2 optimised for J1w", timed(lambda: optimise("S2", **SW, objective="J1w"), 5 if q else 15),
         1e-3, "ms", 100)
    line("30-point S2 Pareto front, J1 vs J3",
         timed(lambda: quarter_car_pareto("S2", **SW, n=30), 3 if q else 7), 1, "s", 1)

    from app import app
    from pages import ride

    client = app.server.test_client()
    client.get("/ride")
    dep = update_callback(client.get("/_dash-dependencies").get_json())
    base = model.default_state()
    n = 40 if q else 150
    times, size = callback_times(client, dep, base, ride.SLIDERS, None, n)
    line(f"/ride slider callback, S1 + S2 ({size / 1e3:.0f} kB)", times, 1e-3, "ms", 15)
    with_preset = {**base, "preset": "series_inerter_damper"}
    study = model.studies(with_preset)
    times, size = callback_times(client, dep, with_preset, ride.SLIDERS, study, n)
    line(f"  ... with a preset and a study ({size / 1e3:.0f} kB)", times, 1e-3, "ms", 15)
    print(f"{'(the study itself: fronts, layout table, preset optimum)':<46} "
          f"{timed(lambda: model.studies(with_preset), 1 if q else 3)[-1]:8.3g} s (background callback)")


if __name__ == "__main__":
    main()
