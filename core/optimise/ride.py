"""Minimising a ride measure, optionally subject to limits on others: the search behind the optimisers.

The ride measures are H2 norms: smooth (analytic) functions of the parameters wherever the design is
damped, unlike the band peak J (a max over frequency). So the search is a global coarse grid of
exact evaluations, then SLSQP (smooth, bounded, with inequality constraints) from the best few grid
cells, on the unit box. Constraints "measure <= limit" are handled as 1 - measure/limit >= 0.
Whatever the search returns, the caller reports the measures recomputed at the returned parameters.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from core.errors import InerterLabError
from core.ride.measures import MEASURE_UNITS, MEASURES, quarter_car_measure

#: A constraint met to this relative tolerance counts as met.
FEASIBLE_RTOL = 1e-7
_SEEDS = 2
_STEP = 1e-7  # difference step on the unit box
_SEED_SPREAD = 0.12  # seeds closer than this (in the unit box) are one basin
_GRID_C = 25  # S1: log-spaced dampings
_GRID_CB = (13, 9)  # S2: log c x b (b quadratically spaced); the landscape is smooth
_C_RANGE = 1e-5  # the smallest damping searched is c_max * this (c -> 0 is undamped: infinite RMS)

Values = Callable[[np.ndarray], Sequence[float]]


def check_objective(objective: str, allow_j: bool = True) -> str:
    """The objective's name (``"J"`` or a ride measure), or InerterLabError (field ``objective``)."""
    allowed = ("J", *MEASURES) if allow_j else MEASURES
    if objective not in allowed:
        raise InerterLabError(f"unknown objective {objective!r}; use one of {', '.join(allowed)}", field="objective")
    return objective


def constraint_field(measure: str) -> str:
    """The parameter name of a limit on ``measure`` (``"J3"`` -> ``"j3_max"``)."""
    return f"{measure.lower()}_max"


def check_constraints(constraints: Mapping[str, float | None] | None) -> dict[str, float]:
    """``{measure: limit}`` with each limit > 0 and finite (None entries dropped)."""
    out: dict[str, float] = {}
    for name, limit in (constraints or {}).items():
        if limit is None:
            continue
        if name not in MEASURES:
            raise InerterLabError(f"cannot limit {name!r}; limits apply to {', '.join(MEASURES)}", field="constraints")
        field = constraint_field(name)
        if isinstance(limit, bool) or not isinstance(limit, (int, float, np.floating, np.integer)) or not math.isfinite(limit) or limit <= 0:
            raise InerterLabError(f"the limit on {name} must be a number > 0 [{MEASURE_UNITS[name]}], got {limit!r}",
                                  field=field)
        out[name] = float(limit)
    return out


@dataclass(frozen=True)
class SmoothMinimum:
    """Where a search ended on the unit box.

    Attributes
    ----------
    u : ndarray
        The point in [0, 1]^n.
    values : tuple of float
        The objective, then each constrained measure, at ``u``.
    feasible : bool
        Every constraint met (to :data:`FEASIBLE_RTOL`).
    evaluations : int
        Calls of the evaluation function.
    """

    u: np.ndarray
    values: tuple[float, ...]
    feasible: bool
    evaluations: int


class _Counted:
    """The evaluation function with a one-point memory (SLSQP asks for objective and constraints apart)."""

    def __init__(self, values: Values) -> None:
        self.values = values
        self.count = 0
        self._last: tuple[bytes, tuple[float, ...]] | None = None
        self._grad: tuple[bytes, np.ndarray] | None = None

    def __call__(self, u: np.ndarray) -> tuple[float, ...]:
        key = np.asarray(u, dtype=float).tobytes()
        if self._last is None or self._last[0] != key:
            self.count += 1
            self._last = (key, tuple(float(v) for v in self.values(np.asarray(u, dtype=float))))
        return self._last[1]

    def jacobian(self, u: np.ndarray) -> np.ndarray:
        """d values / du by one-sided differences (inward at the box's faces), shape (outputs, n)."""
        key = np.asarray(u, dtype=float).tobytes()
        if self._grad is not None and self._grad[0] == key:
            return self._grad[1]
        here = np.asarray(self(u))
        cols = []
        for i in range(len(u)):
            step = _STEP if u[i] + _STEP <= 1.0 else -_STEP
            moved = np.array(u, dtype=float)
            moved[i] += step
            self.count += 1
            cols.append((np.asarray(self.values(moved), dtype=float) - here) / step)
        self._grad = (key, np.column_stack(cols))
        return self._grad[1]


def _violation(values: Sequence[float], limits: Sequence[float]) -> float:
    """Largest relative excess over a limit (<= 0 when all are met)."""
    return max((v / lim - 1.0 for v, lim in zip(values, limits)), default=-1.0)


def _refine(f: _Counted, u0: np.ndarray, limits: Sequence[float]) -> np.ndarray:
    """SLSQP from ``u0`` on the unit box, the objective scaled by its value at ``u0``."""
    scale = f(u0)[0]
    if not (math.isfinite(scale) and scale > 0):
        return u0

    def objective(u):
        return f(u)[0] / scale

    def objective_jac(u):
        return f.jacobian(u)[0] / scale

    cons = [{"type": "ineq", "fun": (lambda u, i=i, lim=lim: 1.0 - f(u)[i] / lim),
             "jac": (lambda u, i=i, lim=lim: -f.jacobian(u)[i] / lim)}
            for i, lim in enumerate(limits, start=1)]
    try:
        res = minimize(objective, u0, jac=objective_jac, method="SLSQP", bounds=[(0.0, 1.0)] * len(u0),
                       constraints=cons, options={"ftol": 1e-12, "maxiter": 60})
    except (ValueError, FloatingPointError):  # an undamped (infinite) step: keep the seed
        return u0
    return np.clip(res.x, 0.0, 1.0)


def smooth_minimum(values: Values, grid: np.ndarray, limits: Sequence[float] = (),
                   starts: Sequence[np.ndarray] = ()) -> SmoothMinimum:
    """Least objective on the unit box subject to ``values[1 + i] <= limits[i]``.

    Parameters
    ----------
    values : callable
        ``values(u) -> (objective, constrained measure, ...)`` for u in [0, 1]^n; ``inf`` where
        the design is undamped.
    grid : ndarray, shape (m, n)
        Points of the box evaluated first; the best few feasible local minima seed the refinement.
    limits : sequence of float
        Upper limits of the constrained measures.
    starts : sequence of ndarray
        Extra seeds (a previous optimum on a Pareto front, the starting values).

    Returns
    -------
    SmoothMinimum
        The best feasible point found; if no point is feasible, the least infeasible one.
    """
    f = _Counted(values)
    limits = tuple(limits)
    points = [np.asarray(u, dtype=float) for u in (*starts, *grid)]
    scored = []
    for u in points:
        v = f(u)
        bad = _violation(v[1:], limits)
        scored.append((bad > 0, bad if bad > 0 else v[0], u))
    seeds = [np.asarray(u, dtype=float) for u in starts]
    for _, _, u in sorted(scored, key=lambda t: (t[0], t[1])):
        # A given start (the previous point of a front) is near its optimum: one grid seed backs it up.
        if len(seeds) >= (1 if starts else _SEEDS) + len(starts):
            break
        if all(np.max(np.abs(u - other)) > _SEED_SPREAD for other in seeds):  # distinct basins
            seeds.append(u)
    best: tuple[tuple[bool, float], np.ndarray] | None = None
    for u0 in seeds:
        for u in (u0, _refine(f, u0, limits)):
            v = f(u)
            bad = _violation(v[1:], limits)
            key = (bad > FEASIBLE_RTOL, bad if bad > FEASIBLE_RTOL else v[0])
            if best is None or key < best[0]:
                best = (key, u)
    u = best[1]
    v = f(u)
    return SmoothMinimum(u, v, _violation(v[1:], limits) <= FEASIBLE_RTOL, f.count)


def infeasible_error(minimum: SmoothMinimum, constrained: Sequence[str], limits: Sequence[float]) -> InerterLabError:
    """The error for a limit no design within the bounds meets, naming the worst one."""
    excess = [v / lim for v, lim in zip(minimum.values[1:], limits)]
    worst = int(np.argmax(excess))
    name = constrained[worst]
    return InerterLabError(
        f"no design within the bounds meets {name} <= {limits[worst]:.6g} {MEASURE_UNITS[name]}: the "
        f"closest found has {name} = {minimum.values[1 + worst]:.6g} {MEASURE_UNITS[name]}; relax the "
        "limit or widen the bounds", field=constraint_field(name))


def quarter_car_search(objective: str, layout: str, m1: float, m2: float, k1: float, k2: float,
                       c_max: float, b_max: float, rms_factor: float,
                       constraints: Mapping[str, float] | None = None,
                       start: tuple[float, float] | None = None) -> tuple[float, float, SmoothMinimum]:
    """The damping c (S1) or c and inertance b (S2) minimising a ride measure, subject to limits.

    Parameters
    ----------
    objective : {"J1", "J1w", "J3", "J5"}
    layout : {"S1", "S2"}
    m1, m2, k1, k2 : float
        The vehicle [kg, kg, N/m, N/m].
    c_max, b_max : float
        Search bounds [N*s/m], [kg]; c is searched log-spaced from ``c_max * 1e-5``.
    rms_factor : float
        2 pi sqrt(V kappa) of the road.
    constraints : mapping, optional
        ``{measure: limit}``.
    start : (c, b), optional
        An extra seed (the previous point of a Pareto front).

    Returns
    -------
    c, b : float
        The optimum [N*s/m], [kg].
    minimum : SmoothMinimum
        ``values`` = (objective, each constrained measure) there.
    """
    limits = check_constraints(constraints)
    names = (objective, *limits)
    log_lo, log_hi = math.log(c_max * _C_RANGE), math.log(c_max)
    two = layout == "S2"

    def params(u: np.ndarray) -> tuple[float, float]:
        return math.exp(log_lo + u[0] * (log_hi - log_lo)), (u[1] * b_max if two else 0.0)

    def values(u: np.ndarray) -> list[float]:
        c, b = params(u)
        return [quarter_car_measure(name, m1, m2, k1, k2, c, b, rms_factor) for name in names]

    if two:
        uc, ub = np.meshgrid(np.linspace(0, 1, _GRID_CB[0]), np.linspace(0, 1, _GRID_CB[1]) ** 2, indexing="ij")
        grid = np.column_stack([uc.ravel(), ub.ravel()])
    else:
        grid = np.linspace(0, 1, _GRID_C)[:, None]
    starts = []
    if start is not None:
        c0, b0 = start
        u0 = [(math.log(min(max(c0, c_max * _C_RANGE), c_max)) - log_lo) / (log_hi - log_lo)]
        starts.append(np.array(u0 + ([min(max(b0 / b_max, 0.0), 1.0)] if two else [])))
    minimum = smooth_minimum(values, grid, tuple(limits.values()), starts)
    if not minimum.feasible:
        raise infeasible_error(minimum, tuple(limits), tuple(limits.values()))
    if not math.isfinite(minimum.values[0]):
        raise InerterLabError(f"{objective} is unbounded for every design within the bounds (an undamped mode)",
                              field="objective")
    c, b = params(minimum.u)
    return c, b, minimum
