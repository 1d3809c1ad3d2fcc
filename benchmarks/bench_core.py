"""Core engine speed: DMF of S1 and S2 on 2,000 points and one exact band peak (median of many).

Goal (issue 2): one exact peak <= 200 us. Run: ``python benchmarks/bench_core.py``.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.quarter_car.model import QuarterCar, network, quarter_car_band_peak, quarter_car_polynomials  # noqa: E402
from core.rational.response import band_peak, frequency_grid, frequency_response  # noqa: E402


def median_us(fn, repeat: int = 2000) -> float:
    """Median wall time of one call [us] over ``repeat`` calls, after a warm-up."""
    for _ in range(20):
        fn()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e6


def main() -> None:
    f = frequency_grid(0.0, 50.0, 2000)
    s1 = network("S1", QuarterCar(k2=50e3, c=7967.0)).transfer_polynomials()
    s2 = network("S2", QuarterCar(k2=50e3, c=9019.0, b=214.2)).transfer_polynomials()
    car = (30.0, 350.0, 230e3, 50e3, 9019.0, 214.2)
    rows = [
        ("DMF S1, 2,000 points", median_us(lambda: frequency_response(*s1, f))),
        ("DMF S2, 2,000 points", median_us(lambda: frequency_response(*s2, f))),
        ("network assembly + polynomials (S2)",
         median_us(lambda: network("S2", QuarterCar(k2=50e3, c=9019.0, b=214.2)).transfer_polynomials())),
        ("exact peak, general (band_peak)", median_us(lambda: band_peak(*s2, 0.0, 50.0))),
        ("exact peak, S2 inner loop (quarter_car_band_peak)", median_us(lambda: quarter_car_band_peak(*car, 0.0, 50.0))),
        ("exact peak, general, from parameters",
         median_us(lambda: band_peak(*quarter_car_polynomials(*car), 0.0, 50.0))),
    ]
    width = max(len(name) for name, _ in rows)
    print(f"{'what':<{width}}  median [us]")
    for name, us in rows:
        print(f"{name:<{width}}  {us:10.1f}")
    print(f"goal: one exact peak <= 200 us -> {'met' if rows[3][1] <= 200 else 'NOT met'}")


if __name__ == "__main__":
    main()
