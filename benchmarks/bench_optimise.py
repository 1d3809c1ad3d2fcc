"""Tab. 2 (12 optimisations) by the project's optimiser and by a straightforward search, side by side.

The straightforward search: the peak taken as the max of |H| on a dense 4,001-point grid over 0-50 Hz,
minimised by Nelder-Mead from each start of a coarse grid (5 values of c for S1; 4 x 4 of (c, b) for
S2), the best kept. Goal (issue 3): Tab. 2 in <= 0.5 s, >= 10x faster, with J equal or better.
Run: ``python benchmarks/bench_optimise.py``.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
from scipy.optimize import minimize  # noqa: E402

from core import defaults  # noqa: E402
from core.optimise.paper import table2  # noqa: E402
from core.quarter_car.model import quarter_car_polynomials  # noqa: E402
from core.rational.response import band_peak, evaluate  # noqa: E402

F_GRID = np.linspace(0.0, 50.0, 4001)


def grid_peak(k2: float, c: float, b: float) -> float:
    """max of the DMF on the dense grid (what a straightforward implementation computes)."""
    if c <= 0 or b < 0:
        return math.inf
    num, den = quarter_car_polynomials(30.0, 350.0, 230e3, k2, c, b)
    return float(np.abs(evaluate(num, den, F_GRID)).max())


def straightforward(k2: float) -> tuple[float, float]:
    """(J1, J2) by grid peak inside Nelder-Mead from a coarse grid of starts.

    Each J is then recomputed exactly at the parameters found: the grid peak under-estimates.
    """
    s1 = min(
        (minimize(lambda x: grid_peak(k2, x[0], 0.0), [c0], method="Nelder-Mead",
                  options={"xatol": 1e-3, "fatol": 1e-10, "maxiter": 2000})
         for c0 in np.geomspace(500, 50000, 5)),
        key=lambda r: r.fun,
    )
    s2 = min(
        (minimize(lambda x: grid_peak(k2, x[0], x[1]), [c0, b0], method="Nelder-Mead",
                  options={"xatol": 1e-3, "fatol": 1e-10, "maxiter": 4000})
         for c0 in np.geomspace(1000, 30000, 4) for b0 in (10.0, 100.0, 400.0, 1000.0)),
        key=lambda r: r.fun,
    )
    j1 = band_peak(*quarter_car_polynomials(30.0, 350.0, 230e3, k2, s1.x[0], 0.0), 0.0, 50.0).J
    j2 = band_peak(*quarter_car_polynomials(30.0, 350.0, 230e3, k2, s2.x[0], s2.x[1]), 0.0, 50.0).J
    return float(j1), float(j2)


def main() -> None:
    table2()  # warm-up (imports, caches)
    runs = []
    for _ in range(5):
        t0 = time.perf_counter()
        ours = table2()
        runs.append(time.perf_counter() - t0)
    t_ours = min(runs)
    t0 = time.perf_counter()
    theirs = [straightforward(row["k2"]) for row in defaults.PAPER_TABLE2]
    t_base = time.perf_counter() - t0

    print(f"{'k2 [kN/m]':>9} {'J1 ours':>10} {'J1 base':>10} {'J2 ours':>10} {'J2 base':>10}")
    not_worse = True
    for row, (j1, j2) in zip(ours.rows, theirs):
        print(f"{row['k2'] / 1e3:>9.0f} {row['J1']:>10.6f} {j1:>10.6f} {row['J2']:>10.6f} {j2:>10.6f}")
        not_worse &= row["J1"] <= j1 * (1 + 1e-12) and row["J2"] <= j2 * (1 + 1e-12)
    print(f"Tab. 2, project optimiser: {t_ours:.3f} s (best of 5; median {sorted(runs)[2]:.3f} s)")
    print(f"Tab. 2, straightforward search: {t_base:.3f} s")
    print(f"speed-up: {t_base / t_ours:.1f}x; J equal or better: {not_worse}")
    print(f"goal <= 0.5 s: {'met' if t_ours <= 0.5 else 'NOT met'}; goal >= 10x: {'met' if t_base / t_ours >= 10 else 'NOT met'}")


if __name__ == "__main__":
    main()
