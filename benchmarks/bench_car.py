"""The whole car's speed (issue 19 goals): all measures of a half car <= 1 ms, of a full car <= 3 ms,
a 10 s non-linear half-car bump run <= 100 ms; /ride and /road callbacks with a half car <= 50 ms server
time (the callbacks called in process, as Dash calls them, their figures and tables built; the JSON
encoding of the response is timed apart).

Run: ``python benchmarks/bench_car.py``. Median wall time and mean CPU time after a warm-up; the
load average is printed beside the figures (other processes share the machine's two cores).
"""

from __future__ import annotations

import dataclasses
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks._timing import median_ms, print_timings
from core.car import car_measures, load_car
from core.car.linear import car_system
from core.car.measures import car_measure
from core.car.runs import simulate_car, simulate_quarter
from core.quarter_car.model import QuarterCar, network
from core.road.profiles import RoadTest
from core.road.spectrum import Road


def page_calls():
    """The /ride and /road half-car callbacks as Dash calls them: (label, no-argument function) pairs."""
    from plotly.io.json import to_json_plotly

    import app  # noqa: F401  (registers the pages)
    from core.road.profiles import ROAD_TEST_PARAMS
    from pages import _car_model, _car_road, ride, road

    settings = _car_model.default_settings("half")

    def ride_call():
        texts = settings["texts"]
        ids = [{"type": ride.CarIds.TEXT, "param": f} for f in texts]
        sids = [{"type": ride.CarIds.STRUT, "axle": a} for a in settings["struts"]]
        return ride.update_car("half", list(texts.values()), list(settings["struts"].values()), [], ids, sids,
                               "C", "5e-7", "25")

    def road_call(bump: dict):
        texts = {**settings["texts"], _car_road.FREE_TRAVEL: "0.05"}
        ids = [{"type": road.CarIds.TEXT, "param": f} for f in texts]
        sids = [{"type": road.CarIds.STRUT, "axle": a} for a in settings["struts"]]
        names = road.model.PAGE_PARAMS
        cids = [{"type": road.Ids.CONTROL, "param": n} for n in names]
        values = [bump.get(n, ROAD_TEST_PARAMS[n].default) for n in names]
        return lambda: road.update_car("half", list(texts.values()), list(settings["struts"].values()), [], ids,
                                       sids, values, cids)

    default, hard = road_call({}), road_call({"height": 0.08, "length": 1.0})
    names = road.model.PAGE_PARAMS
    quarter_ids = [{"type": road.Ids.CONTROL, "param": n} for n in names]
    quarter_values = [ROAD_TEST_PARAMS[n].default for n in names]

    def quarter(contact: str, free_travel: str | None = None):
        return lambda: road.recompute("s2", "paper", quarter_values, quarter_ids, "lab", contact, "quarter",
                                      free_travel)

    shown = hard()
    return [
        ("/ride update_car, half car (exact measures, two tables)", ride_call),
        ("/road update_car, half car, default 3 s bump (both runs, side view, series)", default),
        ("/road update_car, half car, 8 cm x 1 m bump, lift-off and stops at 5 cm", hard),
        ("  of which: the two runs (non-linear and linear)", lambda: _car_road.parse(
            "half", {**settings["texts"], _car_road.FREE_TRAVEL: "0.05"}, settings["struts"], None,
            {"road": "bump", "height": 0.08, "length": 1.0})),
        ("  its response encoded as JSON (Dash's plotly encoder)", lambda: to_json_plotly(shown[:3])),
        ("  its link (the car boxes that differ from the example car)",
         lambda: _car_model.to_query("half", {**settings["texts"], "body.pitch_inertia": "2100"}, settings["struts"])),
        ("/road recompute, quarter cars S1 and S2, default bump, non-linear (the default)", quarter("unilateral")),
        ("/road recompute, the same, linear (?contact=linear, the page before)", quarter("linear")),
        ("/road recompute, quarter cars, default bump, bump stops at 2 cm acting", quarter("unilateral", "0.02")),
    ]


def main() -> None:
    from background.threads import follow_settings

    # As the app runs the engine (INERTERLAB_BLAS_THREADS, default 1; 0: OpenBLAS's own default).
    print(f"BLAS threads: {follow_settings()} (INERTERLAB_BLAS_THREADS, as in the app)")
    half = load_car(ROOT / "examples" / "half_car.json")
    full = load_car(ROOT / "examples" / "full_car.json")
    identical = dataclasses.replace(full, tracks="identical")
    coherent = dataclasses.replace(full, tracks="isotropic")  # B = the mean track, 1.5 m
    road = Road.from_class("C", 25.0)
    system = car_system(half)
    bump_10s = RoadTest(duration=10.0, dt=1e-3)
    hard = RoadTest(height=0.08, length=1.0, duration=10.0, dt=1e-3)
    s2 = network("S2", QuarterCar(c=9019.0, b=214.2))
    rows = [
        ("half car: all measures (car_measures)", median_ms(lambda: car_measures(half, road))),
        ("  of which: the state space (car_system, its strutless frame reused)", median_ms(lambda: car_system(half))),
        ("  the state space built whole (car_system(reuse=False))", median_ms(lambda: car_system(half, reuse=False))),
        ("half car: one measure, seat Wk (car_measure, the catalogue's)",
         median_ms(lambda: car_measure(half, "seat_acc_w", road))),
        ("  the measures of a given state space", median_ms(lambda: car_measures(half, road, system))),
        ("full car, independent tracks: all measures", median_ms(lambda: car_measures(full, road))),
        ("full car, identical tracks: all measures", median_ms(lambda: car_measures(identical, road))),
        ("full car, isotropic-road coherent tracks: all measures", median_ms(lambda: car_measures(coherent, road))),
        ("half car, 10 s non-linear, default bump (no lift-off)", median_ms(lambda: simulate_car(half, bump_10s), 10)),
        ("half car, 10 s non-linear, 8 cm x 1 m bump, stops at 5 cm",
         median_ms(lambda: simulate_car(half, hard, free_travel=0.05), 10)),
        ("full car, 10 s non-linear, 8 cm x 1 m bump (left track), stops at 5 cm",
         median_ms(lambda: simulate_car(full, hard, free_travel=0.05), 5)),
        ("quarter car S2, 10 s non-linear, default bump (lift-off), with the linear run",
         median_ms(lambda: simulate_quarter(s2, bump_10s), 10)),
    ]
    rows += [(label, median_ms(fn, 20)) for label, fn in page_calls()]
    print_timings(rows)
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
