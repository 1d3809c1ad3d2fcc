"""The performance index J of Eq. (21): the least band peak of the DMF over the damping c (S1) or
over c and the inertance b = m_i (S2), and the paper's Tab. 2 and Fig. 9 built from it. The same
optimiser minimises a ride measure instead (``objective="J1"`` ..., :mod:`core.optimise.ride`).

J is a min over parameters of a max over frequency: non-smooth where two peaks are equal, which is
where optima sit. The search is global by construction:

1. every point of a coarse grid over the whole box (log-spaced c, b from 0 to b_max) is evaluated
   with the exact band peak, vectorised (:func:`core.rational.response.band_peak_batch`);
2. the best few grid points in different cells seed a bounded local search (Brent for S1, Nelder-Mead
   restarted until it stops improving for S2) on the exact peak, and the best result wins.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize, minimize_scalar

from core import defaults
from core.errors import InerterLabError
from core.improvement import mean_improvement_pct
from core.quarter_car.model import VEHICLE_PARAMS, check_layout, quarter_car_band_peak, quarter_car_polynomials, validate
from core.rational.response import band_peak, band_peak_batch, check_band, local_maxima
from core.ride import RideMeasures, quarter_car_measures
from core.optimise.ride import check_constraints, check_objective, quarter_car_search
from core.road.spectrum import Road

#: Relative height within which another local maximum counts as one of the optimum's equal peaks.
EQUAL_PEAK_RTOL = 1e-4
_GRID_C = 32
_GRID_B = 24
_SEEDS = 3

Progress = Callable[[int, int], None]
Cancelled = Callable[[], bool]


@dataclass(frozen=True)
class OptimResult:
    """The optimum of Eq. (21) for one layout and vehicle.

    Attributes
    ----------
    layout : str
        ``"S1"`` or ``"S2"``.
    c : float
        Optimal damping [N*s/m].
    b : float
        Optimal inertance m_i [kg] (0 for S1).
    J : float
        The least band peak of the DMF [-].
    f_peak_hz : tuple of float
        Frequencies of the peaks at the optimum that reach J (usually two, equal) [Hz].
    evaluations : int
        Exact band-peak evaluations used.
    elapsed_s : float
        Wall time [s].
    vehicle : dict
        ``m1, m2, k1, k2, fmin, fmax`` the optimum is for.
    objective : str
        What was minimised: ``"J"`` (the band peak, Eq. 21) or a ride measure ``"J1"``, ``"J1w"``,
        ``"J3"``, ``"J5"`` (``core.ride``).
    value : float
        The objective at ``c, b`` [its unit]; equal to ``J`` for the objective J.
    road : Road or None
        The road of a ride objective.
    constraints : dict
        ``{measure: limit}`` met at the optimum.
    measures : RideMeasures or None
        The four ride measures at ``c, b`` (ride objectives).
    """

    layout: str
    c: float
    b: float
    J: float
    f_peak_hz: tuple[float, ...]
    evaluations: int
    elapsed_s: float
    vehicle: Mapping[str, float] = field(default_factory=dict, compare=False)
    objective: str = "J"
    value: float = math.nan
    road: Road | None = None
    constraints: Mapping[str, float] = field(default_factory=dict)
    measures: RideMeasures | None = None

    def to_dict(self) -> dict:
        """JSON-ready and lossless: the CLI's ``optimize`` keys, then ``objective``, ``value`` and,
        for a ride objective, the road, the limits and the four measures at the optimum."""
        out = {
            "c": self.c,
            "b": self.b,
            "J": self.J,
            "f_peak_hz": list(self.f_peak_hz),
            "evaluations": self.evaluations,
            "elapsed_s": self.elapsed_s,
            "objective": self.objective,
            "value": self.value,
            "layout": self.layout,
            "vehicle": dict(self.vehicle),
        }
        if self.road is not None:
            out["road"] = self.road.to_dict()
            out["constraints"] = dict(self.constraints)
        if self.measures is not None:
            out["measures"] = self.measures.to_dict()
        return out


class _Objective:
    """The band peak as a function of (c, b), counting evaluations."""

    def __init__(self, m1: float, m2: float, k1: float, k2: float, fmin: float, fmax: float) -> None:
        self.vehicle = (m1, m2, k1, k2)
        self.band = (fmin, fmax)
        self.evaluations = 0

    def __call__(self, c: float, b: float) -> float:
        self.evaluations += 1
        return quarter_car_band_peak(*self.vehicle, c, b, *self.band)[0]

    def grid(self, c: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Peaks on the grid c x b, shape (len(c), len(b))."""
        cc, bb = np.meshgrid(c, b, indexing="ij")
        cf, bf = cc.ravel(), bb.ravel()
        num, den = quarter_car_polynomials(*self.vehicle, cf, bf)
        self.evaluations += cf.size
        return band_peak_batch(num, den, *self.band)[0].reshape(cc.shape)


def _check_bound(name: str, value: float | None, default: float, unit: str, maximum: float = math.inf) -> float:
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) or not math.isfinite(value):
        raise InerterLabError(f"{name} must be a finite number [{unit}], got {value!r}", field=name)
    if not 0 < value <= maximum:
        raise InerterLabError(f"{name} must be > 0 and <= {maximum:g} (the physical range) [{unit}], got {value:g}",
                              field=name)
    return float(value)


def optimise(
    layout: str,
    m1: float = defaults.DEFAULTS["vehicle.m1"],
    m2: float = defaults.DEFAULTS["vehicle.m2"],
    k1: float = defaults.DEFAULTS["vehicle.k1"],
    k2: float = defaults.DEFAULTS["vehicle.k2"],
    fmin: float = defaults.DEFAULTS["band.fmin"],
    fmax: float = defaults.DEFAULTS["band.fmax"],
    c_max: float | None = None,
    b_max: float | None = None,
    objective: str = "J",
    road: Road | None = None,
    constraints: Mapping[str, float | None] | None = None,
) -> OptimResult:
    """J of Eq. (21) -- the least band peak of the DMF -- or the least ride measure, over c (S1) or (c, b) (S2).

    Parameters
    ----------
    layout : {"S1", "S2"}
        Fig. 2 or Fig. 8.
    m1, m2 : float
        Wheel and body masses [kg].
    k1, k2 : float
        Tyre and suspension stiffnesses [N/m].
    fmin, fmax : float
        The band [Hz] (the paper's: 0-50 Hz).
    c_max : float, optional
        Largest damping allowed [N*s/m]; default ``DEFAULTS['bounds.damper'][1]``.
    b_max : float, optional
        Largest inertance allowed [kg] (a real device's limit); default ``DEFAULTS['bounds.inerter'][1]``.
    objective : {"J", "J1", "J1w", "J3", "J5"}
        ``J`` the band peak (Eq. 21, the default); the others the ride measures of ``core.ride`` on
        ``road`` (RMS body acceleration, Wk-weighted, dynamic tyre load, suspension travel).
    road : Road, optional
        The road of a ride objective; default Smith & Wang's (kappa 5e-7 m^3/cycle, V 25 m/s).
    constraints : mapping, optional
        ``{measure: limit}``, e.g. ``{"J3": 600.0, "J5": 0.01}``: minimise the objective subject to
        each measure <= its limit [N, m, m/s^2] (ride objectives only).

    Returns
    -------
    OptimResult
        ``value`` is the objective at the reported ``c, b``; ``J`` is their band peak in every case.
    """
    start = time.perf_counter()
    layout = check_layout(layout)
    validate(m1, m2, k1, k2, 0.0, 0.0)
    check_band(fmin, fmax)
    objective = check_objective(objective)
    c_max = _check_bound("c_max", c_max, defaults.DEFAULTS["bounds.damper"][1], "N*s/m", VEHICLE_PARAMS["c"].maximum)
    b_max = _check_bound("b_max", b_max, defaults.DEFAULTS["bounds.inerter"][1], "kg",
                         VEHICLE_PARAMS["b"].maximum) if layout == "S2" else 0.0
    limits = check_constraints(constraints)
    if objective == "J" and limits:
        raise InerterLabError("limits on ride measures need a ride objective (J1, J1w, J3 or J5)", field="objective")
    vehicle = {"m1": m1, "m2": m2, "k1": k1, "k2": k2, "fmin": fmin, "fmax": fmax}
    if objective != "J":
        road = Road() if road is None else road
        c, b, found = quarter_car_search(objective, layout, m1, m2, k1, k2, c_max, b_max, road.rms_factor, limits)
        num, den = quarter_car_polynomials(m1, m2, k1, k2, c, b)
        peak = band_peak(num, den, fmin, fmax)
        tied = tuple(f for f, g in local_maxima(num, den, fmin, fmax) if g >= peak.J * (1 - EQUAL_PEAK_RTOL))
        measures = quarter_car_measures(m1, m2, k1, k2, c, b, road)
        return OptimResult(layout, float(c), float(b), float(peak.J), tied, found.evaluations,
                           time.perf_counter() - start, vehicle, objective, measures.value(objective), road,
                           limits, measures)
    objective = _Objective(m1, m2, k1, k2, fmin, fmax)
    c_min = c_max * 1e-7  # c = 0 leaves an undamped resonance; its peak is unbounded
    log_c = np.linspace(math.log(c_min), math.log(c_max), _GRID_C)
    b_grid = b_max * np.linspace(0.0, 1.0, _GRID_B) ** 2 if layout == "S2" else np.zeros(1)
    peaks = objective.grid(np.exp(log_c), b_grid)

    best = (math.inf, c_max, 0.0)
    for i, j in _seeds(peaks):
        if layout == "S1":
            found = _refine_c(objective, log_c, i)
        else:
            found = _refine_cb(objective, log_c, b_grid, i, j, b_max)
        best = min(best, found)
        if not math.isfinite(best[0]):
            break
    J, c, b = best
    if not math.isfinite(J):
        raise InerterLabError(
            "no damping in the allowed range keeps the band peak finite; raise c_max or narrow the band",
            field="c_max")
    num, den = quarter_car_polynomials(m1, m2, k1, k2, c, b)
    J = band_peak(num, den, fmin, fmax).J
    tied = tuple(f for f, g in local_maxima(num, den, fmin, fmax) if g >= J * (1 - EQUAL_PEAK_RTOL))
    return OptimResult(layout, float(c), float(b), float(J), tied, objective.evaluations,
                       time.perf_counter() - start, vehicle, value=float(J))


def _seeds(peaks: np.ndarray) -> list[tuple[int, int]]:
    """Grid cells of the best local minima of the coarse grid, best first (at most ``_SEEDS``)."""
    padded = np.pad(peaks, 1, constant_values=np.inf)
    centre = padded[1:-1, 1:-1]
    is_min = np.ones_like(centre, dtype=bool)
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if di or dj:
                is_min &= centre <= padded[1 + di : padded.shape[0] - 1 + di, 1 + dj : padded.shape[1] - 1 + dj]
    cells = np.argwhere(is_min & np.isfinite(centre))
    if cells.size == 0:
        cells = np.argwhere(centre == centre.min())
    order = np.argsort(centre[cells[:, 0], cells[:, 1]])
    return [tuple(cells[k]) for k in order[:_SEEDS]]


def _refine_c(objective: _Objective, log_c: np.ndarray, i: int) -> tuple[float, float, float]:
    """Brent's bounded search in log c over the two grid cells around ``i`` (S1)."""
    lo, hi = log_c[max(i - 1, 0)], log_c[min(i + 1, len(log_c) - 1)]
    res = minimize_scalar(lambda x: objective(math.exp(x), 0.0), bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-11})
    return float(res.fun), math.exp(res.x), 0.0


def _refine_cb(objective: _Objective, log_c: np.ndarray, b_grid: np.ndarray, i: int, j: int,
               b_max: float) -> tuple[float, float, float]:
    """Nelder-Mead in (log c, b / b_max), restarted from its own result until it stops improving.

    A restart with a fresh simplex gets Nelder-Mead off the ridge of two equal peaks, where a
    collapsed simplex can stall short of the optimum.
    """

    def f(x: np.ndarray) -> float:
        return objective(math.exp(x[0]), x[1] * b_max)

    x = np.array([log_c[i], b_grid[j] / b_max])
    step = np.array([log_c[1] - log_c[0], max(b_grid[min(j + 1, len(b_grid) - 1)] - b_grid[j], 1e-3 * b_max) / b_max])
    bounds = [(log_c[0], log_c[-1]), (0.0, 1.0)]
    value = f(x)
    for _ in range(6):
        simplex = np.array([x, x + [step[0], 0.0], x + [0.0, step[1]]])
        simplex[:, 1] = np.clip(simplex[:, 1], 0.0, 1.0)
        res = minimize(f, x, method="Nelder-Mead", bounds=bounds,
                       options={"initial_simplex": simplex, "xatol": 1e-8, "fatol": 1e-13, "maxiter": 4000})
        improved = value - res.fun
        if res.fun < value:
            x, value = res.x, float(res.fun)
        if improved <= 1e-12 * value:
            break
        step = np.maximum(np.abs(step) * 0.05, 1e-6)
    return value, math.exp(x[0]), float(x[1] * b_max)


# ---------------------------------------------------------------- Tab. 2, Fig. 9


@dataclass(frozen=True)
class Table2Result:
    """Tab. 2 reproduced: the optima of S1 and S2 at each k2, beside the paper's printed values.

    Attributes
    ----------
    rows : tuple of dict
        ``k2, c1, J1, c2, b2, J2`` and ``paper: {c1, c2, b2, J1, J2}`` (J at the printed c, m_i).
    improvement_pct : dict
        Average of (J1 - J2)/J2 and of (J1 - J2)/J1 over the rows [%].
    elapsed_s : float
        Wall time [s].
    """

    rows: tuple[dict, ...]
    improvement_pct: dict
    elapsed_s: float
    cancelled: bool = False

    def to_dict(self) -> dict:
        """The CLI's ``table2`` document."""
        return {"rows": [dict(r) for r in self.rows], "improvement_pct": dict(self.improvement_pct),
                "elapsed_s": self.elapsed_s}


def paper_J(layout: str, k2: float, c: float, b: float = 0.0, fmin: float = 0.0, fmax: float = 50.0) -> float:
    """J at printed parameters: the band peak of the paper's vehicle with ``k2, c, b`` [-]."""
    v = defaults.vehicle()
    num, den = quarter_car_polynomials(v["m1"], v["m2"], v["k1"], k2, c, b if check_layout(layout) == "S2" else 0.0)
    return band_peak(num, den, fmin, fmax).J


def table2(progress: Progress | None = None, cancelled: Cancelled | None = None) -> Table2Result:
    """Tab. 2 of the paper reproduced, each row beside the printed values and J at them.

    Parameters
    ----------
    progress : callable, optional
        ``progress(done, total)`` after each row.
    cancelled : callable, optional
        Returns True to stop after the current row; the result then holds the rows done.
    """
    start = time.perf_counter()
    vehicle = defaults.vehicle()
    fmin, fmax = defaults.band()
    rows = []
    for n, printed in enumerate(defaults.PAPER_TABLE2, start=1):
        if cancelled is not None and cancelled():
            break
        car = {**vehicle, "k2": printed["k2"]}
        s1 = optimise("S1", **car, fmin=fmin, fmax=fmax)
        s2 = optimise("S2", **car, fmin=fmin, fmax=fmax)
        rows.append({
            "k2": printed["k2"], "c1": s1.c, "J1": s1.J, "c2": s2.c, "b2": s2.b, "J2": s2.J,
            "f1_hz": list(s1.f_peak_hz), "f2_hz": list(s2.f_peak_hz),
            "paper": {
                "c1": printed["c1"], "c2": printed["c2"], "b2": printed["b2"],
                "J1": paper_J("S1", printed["k2"], printed["c1"], fmin=fmin, fmax=fmax),
                "J2": paper_J("S2", printed["k2"], printed["c2"], printed["b2"], fmin, fmax),
            },
        })
        if progress is not None:
            progress(n, len(defaults.PAPER_TABLE2))
    done = len(rows) < len(defaults.PAPER_TABLE2)
    pct = mean_improvement_pct([r["J1"] for r in rows], [r["J2"] for r in rows])
    return Table2Result(tuple(rows), pct, time.perf_counter() - start, cancelled=done)


# ---------------------------------------------------------------- sweeps (Fig. 9 generalised)

SWEEP_PARAMS = ("k2", "m1", "m2", "k1")


@dataclass(frozen=True)
class SweepResult:
    """S1 and S2 optimised at each value of one vehicle parameter.

    Attributes
    ----------
    param : str
        ``k2``, ``m1``, ``m2`` or ``k1``.
    values : tuple of float
        The parameter's values done [SI units].
    s1, s2 : tuple of OptimResult
        The optimum of each layout at each value.
    cancelled : bool
        True when the sweep stopped before its last point.
    """

    param: str
    values: tuple[float, ...]
    s1: tuple[OptimResult, ...]
    s2: tuple[OptimResult, ...]
    cancelled: bool = False

    def to_dict(self) -> dict:
        """JSON-ready: the values, each layout's c, b, J and peaks, the improvement."""
        return {
            "param": self.param,
            "values": list(self.values),
            "S1": [r.to_dict() for r in self.s1],
            "S2": [r.to_dict() for r in self.s2],
            "improvement_pct": mean_improvement_pct([r.J for r in self.s1], [r.J for r in self.s2]),
            "cancelled": self.cancelled,
        }


def sweep(
    param: str,
    values: Sequence[float],
    base: Mapping[str, float] | None = None,
    fmin: float = defaults.DEFAULTS["band.fmin"],
    fmax: float = defaults.DEFAULTS["band.fmax"],
    progress: Progress | None = None,
    cancelled: Cancelled | None = None,
    c_max: float | None = None,
    b_max: float | None = None,
) -> SweepResult:
    """Optimise S1 and S2 at each value of ``param`` (Fig. 9 is the sweep over k2).

    Parameters
    ----------
    param : {"k2", "m1", "m2", "k1"}
        The vehicle parameter swept.
    values : sequence of float
        Its values [SI units].
    base : dict, optional
        The other vehicle parameters ``m1, m2, k1, k2``; default the paper's vehicle.
    fmin, fmax : float
        The band [Hz].
    progress : callable, optional
        ``progress(done, total)`` after each point.
    cancelled : callable, optional
        Returns True to stop promptly; checked before each layout of each point.
    c_max, b_max : float, optional
        Bounds of the search [N*s/m], [kg].
    """
    if param not in SWEEP_PARAMS:
        raise InerterLabError(f"cannot sweep {param!r}; choose one of {', '.join(SWEEP_PARAMS)}", field="param")
    values = [float(v) for v in values]
    if not values:
        raise InerterLabError("a sweep needs at least one value", field="values")
    car = {**defaults.vehicle(), **(base or {})}
    car = {k: car[k] for k in ("m1", "m2", "k1", "k2")}
    s1: list[OptimResult] = []
    s2: list[OptimResult] = []
    stopped = False
    for n, value in enumerate(values, start=1):
        point = {**car, param: value}
        results = []
        for layout in ("S1", "S2"):
            if cancelled is not None and cancelled():
                stopped = True
                break
            results.append(optimise(layout, **point, fmin=fmin, fmax=fmax, c_max=c_max, b_max=b_max))
        if stopped:
            break
        s1.append(results[0])
        s2.append(results[1])
        if progress is not None:
            progress(n, len(values))
    return SweepResult(param, tuple(values[: len(s1)]), tuple(s1), tuple(s2), cancelled=stopped)
