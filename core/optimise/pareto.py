"""Pareto fronts of ride comfort against road holding (J1 or J1w against J3) for any layout.

The front is traced by the epsilon-constraint method, which (unlike a weighted sum) reaches the
non-convex parts too: the two ends minimise x and y alone; between them each point minimises x
subject to y <= a limit, the limits evenly spaced from the first end's y to the second's, each
search seeded with the previous point's parameters. Points that another dominates (rounding at a
flat end) are dropped, so the points returned are mutually non-dominated, each optimal for its
limit, with the parameters that achieve it and all four measures recomputed there.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from core import defaults
from core.errors import InerterLabError
from core.network import Network
from core.optimise.network import resolve_bounds
from core.quarter_car.model import check_layout, validate
from core.ride import RideMeasures, quarter_car_measures, ride_measures
from core.optimise.ride_network import NetworkRideProblem
from core.optimise.ride import quarter_car_search
from core.road.spectrum import Road

PARETO_X = ("J1", "J1w")
PARETO_Y = ("J3",)
#: The y-optimal end is re-solved for the least x at y <= (1 + this) * least y: where y is flat
#: near its minimum that costs nothing in y and can gain much in x.
END_RELAX = 1e-6
#: Most points a front may ask for.
MAX_POINTS = 200

Solve = Callable[[str, Mapping[str, float], Mapping[str, float] | None], tuple[dict[str, float], RideMeasures]]


@dataclass(frozen=True)
class ParetoPoint:
    """One design on a front.

    Attributes
    ----------
    params : dict
        ``{"c": ..., "b": ...}`` (S1, S2) or ``{branch name: value}`` (a network) [SI units].
    measures : RideMeasures
        All four measures at ``params``.
    limit : float or None
        The limit on y this point is optimal for; None at the ends (x or y minimised alone).
    """

    params: Mapping[str, float]
    measures: RideMeasures
    limit: float | None = None

    def to_dict(self, x: str, y: str) -> dict:
        """``{x: ..., y: ..., "params": {...}, "measures": {...}, "limit": ...}``."""
        return {x: self.measures.value(x), y: self.measures.value(y), "params": dict(self.params),
                "measures": self.measures.to_dict(), "limit": self.limit}


@dataclass(frozen=True)
class ParetoFront:
    """Mutually non-dominated designs of one layout, ordered by increasing x (decreasing y).

    Attributes
    ----------
    x, y : str
        The measures traded (``"J1"`` or ``"J1w"`` against ``"J3"``).
    design : str
        ``"S1"``, ``"S2"`` or the network's name.
    points : tuple of ParetoPoint
    road : Road
    elapsed_s : float
        Wall time [s].
    """

    x: str
    y: str
    design: str
    points: tuple[ParetoPoint, ...]
    road: Road
    elapsed_s: float = 0.0

    def values(self, name: str) -> np.ndarray:
        """The measure ``name`` along the front."""
        return np.array([p.measures.value(name) for p in self.points])

    def to_dict(self) -> dict:
        """The CLI's ``pareto`` document: ``{"points": [{x: ..., y: ..., "params": {...}}, ...], ...}``."""
        return {"x": self.x, "y": self.y, "design": self.design, "road": self.road.to_dict(),
                "elapsed_s": self.elapsed_s, "points": [p.to_dict(self.x, self.y) for p in self.points]}


def check_axes(x: str, y: str) -> tuple[str, str]:
    """The two measures of a front, or InerterLabError (fields ``x``, ``y``)."""
    if x not in PARETO_X:
        raise InerterLabError(f"the front's x must be one of {', '.join(PARETO_X)} (comfort), got {x!r}", field="x")
    if y not in PARETO_Y:
        raise InerterLabError(f"the front's y must be {', '.join(PARETO_Y)} (road holding), got {y!r}", field="y")
    return x, y


def _check_points(n: int) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 2 <= n <= MAX_POINTS:
        raise InerterLabError(f"a front needs from 2 to {MAX_POINTS} points, got {n!r}", field="n")
    return int(n)


def non_dominated(points: Sequence[ParetoPoint], x: str, y: str) -> list[ParetoPoint]:
    """The points no other point dominates (<= in both x and y, < in one), by increasing x."""
    ordered = sorted(points, key=lambda p: (p.measures.value(x), p.measures.value(y)))
    kept: list[ParetoPoint] = []
    for p in ordered:
        if not kept or p.measures.value(y) < kept[-1].measures.value(y):
            if kept and p.measures.value(x) == kept[-1].measures.value(x):
                kept.pop()
            kept.append(p)
    return kept


def trace_front(solve: Solve, x: str, y: str, n: int) -> list[ParetoPoint]:
    """The epsilon-constraint front from ``solve(objective, limits, start) -> (params, measures)``."""
    a_params, a = solve(x, {}, None)
    b_params, b = solve(y, {}, a_params)
    y_hi, y_lo = a.value(y), b.value(y)
    points = [ParetoPoint(a_params, a)]
    if y_hi > y_lo * (1 + 1e-9):
        # The y-optimal end's x can be poor where y is flat: minimise x at (just above) the least y.
        b_limit = None
        try:
            b_params, b = solve(x, {y: y_lo * (1 + END_RELAX)}, b_params)
            b_limit = y_lo * (1 + END_RELAX)
        except InerterLabError:
            pass
        start = a_params
        for limit in np.linspace(y_hi, y_lo, n)[1:-1]:
            try:
                params, m = solve(x, {y: float(limit)}, start)
            except InerterLabError:  # a limit the search could not meet to its tolerance
                continue
            points.append(ParetoPoint(params, m, float(limit)))
            start = params
        points.append(ParetoPoint(b_params, b, b_limit))
    return non_dominated(points, x, y)


def quarter_car_pareto(
    layout: str,
    m1: float = defaults.DEFAULTS["vehicle.m1"],
    m2: float = defaults.DEFAULTS["vehicle.m2"],
    k1: float = defaults.DEFAULTS["vehicle.k1"],
    k2: float = defaults.DEFAULTS["vehicle.k2"],
    x: str = "J1",
    y: str = "J3",
    n: int = 30,
    road: Road | None = None,
    c_max: float | None = None,
    b_max: float | None = None,
) -> ParetoFront:
    """The front of S1 (over c) or S2 (over c and b) for the vehicle ``m1, m2, k1, k2``.

    Parameters
    ----------
    layout : {"S1", "S2"}
    m1, m2 : float
        Wheel and body masses [kg].
    k1, k2 : float
        Tyre and suspension stiffnesses [N/m].
    x : {"J1", "J1w"}
        Comfort measure [m/s^2].
    y : {"J3"}
        Road-holding measure [N].
    n : int
        Points asked for (fewer when some coincide).
    road : Road, optional
        Default Smith & Wang's.
    c_max, b_max : float, optional
        Search bounds [N*s/m], [kg]; default ``DEFAULTS['bounds.damper'|'bounds.inerter']``.

    Returns
    -------
    ParetoFront
    """
    begin = time.perf_counter()
    layout = check_layout(layout)
    validate(m1, m2, k1, k2, 0.0, 0.0)
    x, y = check_axes(x, y)
    n = _check_points(n)
    road = Road() if road is None else road
    c_max = float(c_max or defaults.DEFAULTS["bounds.damper"][1])
    b_max = float(b_max or defaults.DEFAULTS["bounds.inerter"][1]) if layout == "S2" else 0.0

    def solve(objective, limits, start):
        guess = (start["c"], start["b"]) if start else None
        c, b, _ = quarter_car_search(objective, layout, m1, m2, k1, k2, c_max, b_max, road.rms_factor,
                                     limits, guess)
        return {"c": c, "b": b}, quarter_car_measures(m1, m2, k1, k2, c, b, road)

    points = trace_front(solve, x, y, n)
    return ParetoFront(x, y, layout, tuple(points), road, time.perf_counter() - begin)


def network_pareto(
    network: Network,
    free: Sequence[str] | Mapping[str, tuple[float, float] | None],
    x: str = "J1",
    y: str = "J3",
    n: int = 30,
    road: Road | None = None,
    known_bounds: Mapping[str, tuple[float, float]] | None = None,
    seed: int = 0,
) -> ParetoFront:
    """The front of any network over its free branch values.

    Parameters
    ----------
    network : Network
        With a tyre spring at its input and a body mass at its output.
    free : sequence of str or mapping
        Branch names (``["B", "G"]``) or ``{name: (low, high) or None}``.
    x, y, n, road
        As :func:`quarter_car_pareto`.
    known_bounds : mapping, optional
        A preset's ``free`` bounds, used where ``free`` gives none.
    seed : int
        Seed of the searches' samples.

    Returns
    -------
    ParetoFront
        Points' ``params`` by branch name; measures recomputed from the network at them.
    """
    begin = time.perf_counter()
    x, y = check_axes(x, y)
    n = _check_points(n)
    road = Road() if road is None else road
    bounds = resolve_bounds(network, free, known_bounds)
    fixed = {k: lo for k, (lo, hi) in bounds.items() if lo == hi}
    base = network.with_values(fixed) if fixed else network
    search = {k: v for k, v in bounds.items() if k not in fixed}
    if not search:
        raise InerterLabError("every free branch has equal bounds: nothing to trade off", field="free")
    problem = NetworkRideProblem(base, search, seed=seed)

    def solve(objective, limits, start):
        values, _ = problem.solve(objective, road.rms_factor, limits, start)
        return {**fixed, **values}, ride_measures(base.with_values(values), road)

    points = trace_front(solve, x, y, n)
    return ParetoFront(x, y, network.name or "network", tuple(points), road, time.perf_counter() - begin)

