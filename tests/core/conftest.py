"""Shared helpers of the engine tests: independent references (brute force, closed forms)."""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from core.rational.response import evaluate


def brute_force_peak(num, den, fmin: float, fmax: float, n: int = 20001) -> tuple[float, float]:
    """Max of |H| by a dense grid, each grid local maximum refined by a bounded scalar search.

    Independent of the stationary-polynomial method; reliable where peaks are wider than the grid step.
    """
    f = np.linspace(fmin, fmax, n)
    g = np.abs(evaluate(num, den, f))
    best_f, best_g = f[np.argmax(g)], g.max()
    padded = np.concatenate(([-np.inf], g, [-np.inf]))
    maxima = np.flatnonzero((padded[1:-1] >= padded[:-2]) & (padded[1:-1] >= padded[2:]))
    for k in maxima:  # edges included: a peak can sit just inside the band's end
        res = minimize_scalar(
            lambda x: -abs(evaluate(num, den, np.array([x]))[0]),
            bounds=(f[max(k - 1, 0)], f[min(k + 1, n - 1)]), method="bounded", options={"xatol": 1e-13},
        )
        if -res.fun > best_g:
            best_f, best_g = res.x, -res.fun
    return float(best_g), float(best_f)
