"""The backlash model's fit: its force simulated on a finer grid than the recording's, and the search for the play.

At the recording's own rate the model is too coarse: a broadband test sampled ten times its top
frequency leaves a sample of 4 ms for a contact that parts and closes within a few ms, and the force
simulated from the analytic motion of ``examples/broadband/backlash.csv`` at its 250 Hz differs from the
force that made it (simulated at 2.5 kHz) by 33 % of its RMS (3 % on the fine grid below); the fitted
inertance came out 14 % high.
So x, xd and xdd (five-point differences at the recording's rate) are interpolated by cubic splines
onto a grid :func:`oversample` times finer (at least ``DEFAULTS['identify.backlash_rate']`` points a
period of the band's top), the contact is simulated there (``core.identify.models.backlash_response``)
and its force averaged over each recorded sample, so an impact keeps its momentum. (Interpolating x
alone and differentiating it on the fine grid amplifies the spline's error: 1 % in xdd; a polyphase
resampler's imaging: 60 %.)

The play is searched in two stages (:func:`search_gap`): a log grid over the whole range at a quarter
of the fine rate finds the basin, then a grid of 2 % steps within +-16 % of it at the full rate and a
parabola through the best three. Near the right play the residual is a narrow V, and a play that lets
one contact just graze (touch or not) changes one impact, so a smooth local optimiser from a coarse
start is misled; the dense second grid is not.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from core.defaults import DEFAULTS
from core.identify.models import backlash_response


def oversample(dt: float, f_high: float) -> int:
    """How many times finer than ``dt`` [s] the contact is simulated for a band up to ``f_high`` [Hz] (1 to 16)."""
    wanted = DEFAULTS["identify.backlash_rate"] * f_high * dt
    return int(min(max(math.ceil(wanted - 1e-9), 1), 16))


def fine_motion(x: np.ndarray, v: np.ndarray, a: np.ndarray, dt: float,
                q: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x [m], xd [m/s], xdd [m/s^2] on a grid ``q`` times finer, ``q`` points centred in each sample interval.

    Each is interpolated by a cubic spline of its own samples (``scipy.interpolate.CubicSpline``): the
    fine point j of sample i is at ``t_i + (j - (q - 1)/2) dt/q``.
    """
    if q == 1:
        return x, v, a
    from scipy.interpolate import CubicSpline

    t = np.arange(x.size) * dt
    fine = (np.arange(x.size * q) - (q - 1) / 2) * (dt / q)
    return tuple(CubicSpline(t, y)(fine) for y in (x, v, a))


def sampled_response(fine: tuple[np.ndarray, np.ndarray, np.ndarray], dt: float, q: int, gap: float) -> np.ndarray:
    """The backlash's force per unit inertance [m/s^2] averaged over each sample of the recording.

    Parameters
    ----------
    fine : (x, xd, xdd)
        The motion on the fine grid [m, m/s, m/s^2] (:func:`fine_motion`).
    dt : float
        The recording's sample interval [s].
    q : int
        Fine points a sample.
    gap : float
        Total play [m].
    """
    g = backlash_response(*fine, dt / q, gap)
    return g if q == 1 else g.reshape(-1, q).mean(axis=1)


def search_gap(rss: Callable[[float, int], float], bounds: tuple[float, float], q: int) -> float:
    """The play [m] that minimises ``rss(gap, q)`` within ``bounds`` [m] (module docstring).

    ``rss(gap, q)`` is the residual sum of squares with the contact simulated ``q`` times finer than
    the recording (the linear parameters solved for that play).
    """
    lo, hi = bounds
    coarse_q = max(1, q // 4)
    grid = np.geomspace(lo, hi, 16)
    start = min(grid, key=lambda g: rss(float(g), coarse_q))
    steps = np.exp(np.linspace(-0.16, 0.16, 15))
    trials = np.clip(start * steps, lo, hi)
    values = np.array([rss(float(g), q) for g in trials])
    i = int(np.argmin(values))
    best, best_value = float(trials[i]), float(values[i])
    if 0 < i < trials.size - 1:  # the vertex of the parabola through the best three, in log(gap)
        z, r = np.log(trials[i - 1:i + 2]), values[i - 1:i + 2]
        denominator = (z[0] - z[1]) * (z[0] - z[2]) * (z[1] - z[2])
        # Trials clipped to a bound coincide: no parabola through them (0/0 warned and gave NaN).
        a = (z[2] * (r[1] - r[0]) + z[1] * (r[0] - r[2]) + z[0] * (r[2] - r[1])) / denominator if denominator else 0.0
        if a > 0:
            b = (z[2] ** 2 * (r[0] - r[1]) + z[1] ** 2 * (r[2] - r[0]) + z[0] ** 2 * (r[1] - r[2])) / denominator
            vertex = float(np.exp(np.clip(-b / (2 * a), z[0], z[2])))
            value = rss(vertex, q)
            if value < best_value:
                best = vertex
    return best
