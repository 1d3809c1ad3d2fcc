"""Which layout is best, and by how much: every layout optimised against the optimised S1, per k2.

Smith & Wang (2004) tabulate, for static stiffnesses k2 over a range, the improvement of each strut
over the conventional one (a damper alone, S1), each optimised for the same measure on the same
road and car. Here the layouts are S1 (c), S2 (c and the parallel inerter b) and every stored
preset network other than s1 and s2 (``core.presets``: the series inerter-damper, ...), each preset
optimised over its ``free`` branches except the static spring A, which is held at the row's k2, with
the car's masses and tyre written into its branches C, D and E. Improvements come from
:func:`core.improvement.improvement_pct` (positive: better than S1).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from core.errors import InerterLabError
from core.improvement import improvement_pct
from core.optimise.paper import optimise
from core.presets import Preset, presets
from core.quarter_car.model import VEHICLE_PARAMS, validate
from core.ride import RideMeasures, ride_measures
from core.optimise.ride_network import NetworkRideProblem
from core.optimise.ride import check_constraints, check_objective
from core.road.spectrum import Road

#: The car's branches in every preset (the paper's letters): body m2, wheel m1, tyre k1, static k2.
CAR_BRANCHES = {"m2": "C", "m1": "D", "k1": "E"}
STATIC_SPRING = "A"
MAX_ROWS = 50

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class LayoutOptimum:
    """One layout optimised at one k2.

    Attributes
    ----------
    layout : str
        ``"S1"``, ``"S2"`` or a preset id.
    params : dict
        The optimal values (``c``, ``b`` for S1/S2; branch names for a preset) [SI units].
    value : float
        The objective there [its unit].
    measures : RideMeasures
        All four measures there.
    improvement_pct : float or None
        ``100 (S1's value - value) / S1's value`` [%]; None when undefined.
    """

    layout: str
    params: Mapping[str, float]
    value: float
    measures: RideMeasures
    improvement_pct: float | None

    def to_dict(self) -> dict:
        """JSON-ready, lossless."""
        return {"layout": self.layout, "params": dict(self.params), "value": self.value,
                "improvement_pct": self.improvement_pct, "measures": self.measures.to_dict()}


@dataclass(frozen=True)
class LayoutComparison:
    """Rows of layouts optimised per k2.

    Attributes
    ----------
    objective : str
        The measure optimised (``"J1"``, ``"J1w"``, ``"J3"``, ``"J5"``).
    layouts : tuple of str
        Ids in column order, S1 first.
    titles : dict
        ``{id: title}``.
    k2 : tuple of float
        The rows' static stiffnesses [N/m].
    rows : tuple of tuple of LayoutOptimum
        ``rows[i][j]``: layout j at k2[i].
    road : Road
    vehicle : dict
        ``m1, m2, k1`` [kg, kg, N/m].
    constraints : dict
        ``{measure: limit}`` every optimum meets.
    elapsed_s : float
    cancelled : bool
        True when stopped before the last row.
    """

    objective: str
    layouts: tuple[str, ...]
    titles: Mapping[str, str]
    k2: tuple[float, ...]
    rows: tuple[tuple[LayoutOptimum, ...], ...]
    road: Road
    vehicle: Mapping[str, float]
    constraints: Mapping[str, float]
    elapsed_s: float = 0.0
    cancelled: bool = False

    def to_dict(self) -> dict:
        """The CLI's ``compare-layouts`` document: ``{"rows": [{"k2": ..., "layouts": {id: {...}}}], ...}``."""
        return {
            "objective": self.objective, "layouts": list(self.layouts), "titles": dict(self.titles),
            "road": self.road.to_dict(), "vehicle": dict(self.vehicle), "constraints": dict(self.constraints),
            "rows": [{"k2": k2, "layouts": {o.layout: o.to_dict() for o in row}} for k2, row in zip(self.k2, self.rows)],
            "elapsed_s": self.elapsed_s, "cancelled": self.cancelled,
        }


def check_k2_values(values: Sequence[float]) -> tuple[float, ...]:
    """The k2 of the rows, each in the vehicle's physical range, at most :data:`MAX_ROWS`."""
    values = tuple(float(v) for v in values)
    if not 1 <= len(values) <= MAX_ROWS:
        raise InerterLabError(f"a comparison needs from 1 to {MAX_ROWS} values of k2, got {len(values)}", field="n")
    for v in values:
        VEHICLE_PARAMS["k2"].check(v)
    return values


def comparison_presets() -> tuple[Preset, ...]:
    """The stored presets compared beside S1 and S2 (all but s1 and s2 themselves)."""
    return tuple(p for p in presets() if p.id not in ("s1", "s2"))


class _PresetLayout:
    """A preset with the car written in and its model built once for every row."""

    def __init__(self, preset: Preset, car: Mapping[str, float], k2_range: tuple[float, float]) -> None:
        self.id = preset.id
        net = preset.network.with_values({branch: car[key] for key, branch in CAR_BRANCHES.items()})
        self.network = net
        self.bounds = {k: v for k, v in preset.free.items() if k != STATIC_SPRING and v[0] < v[1]}
        self.problem = NetworkRideProblem(net, self.bounds, held=(STATIC_SPRING,),
                                          held_bounds={STATIC_SPRING: k2_range})
        self.start: dict[str, float] | None = None

    def optimise(self, objective: str, k2: float, road: Road, limits: Mapping[str, float]):
        values, _ = self.problem.solve(objective, road.rms_factor, limits, self.start, {STATIC_SPRING: k2})
        self.start = values  # the next row starts from here
        optimum = self.network.with_values({**values, STATIC_SPRING: k2})
        return values, ride_measures(optimum, road)


def compare_layouts(
    k2_values: Sequence[float],
    objective: str = "J1",
    m1: float = 35.0,
    m2: float = 250.0,
    k1: float = 150e3,
    road: Road | None = None,
    constraints: Mapping[str, float | None] | None = None,
    layouts: Sequence[str] | None = None,
    progress: Progress | None = None,
    cancelled: Callable[[], bool] | None = None,
) -> LayoutComparison:
    """Each layout optimised for ``objective`` at each k2, and its improvement over the optimised S1.

    Parameters
    ----------
    k2_values : sequence of float
        Static stiffnesses of the rows [N/m].
    objective : {"J1", "J1w", "J3", "J5"}
        The measure optimised and compared.
    m1, m2, k1 : float
        The car [kg, kg, N/m]; default Smith & Wang's (35 kg, 250 kg, 150 kN/m).
    road : Road, optional
        Default Smith & Wang's (kappa 5e-7 m^3/cycle, 25 m/s).
    constraints : mapping, optional
        ``{measure: limit}`` every layout's optimum must meet.
    layouts : sequence of str, optional
        Ids to compare besides S1 (``"S2"`` and preset ids); default all.
    progress : callable, optional
        ``progress(done, total)`` after each row.
    cancelled : callable, optional
        Returns True to stop after the current row.

    Returns
    -------
    LayoutComparison
    """
    begin = time.perf_counter()
    objective = check_objective(objective, allow_j=False)
    validate(m1, m2, k1, 1e3, 0.0, 0.0)
    k2s = check_k2_values(k2_values)
    road = Road() if road is None else road
    limits = check_constraints(constraints)
    car = {"m1": m1, "m2": m2, "k1": k1}
    available = {p.id: p for p in comparison_presets()}
    wanted = ["S2", *available] if layouts is None else [str(x) for x in layouts if str(x) != "S1"]
    unknown = [x for x in wanted if x != "S2" and x not in available]
    if unknown:
        raise InerterLabError(f"unknown layout(s) {unknown}; use S2 or a preset: {', '.join(available)}",
                              field="layouts")
    k2_range = (min(k2s) * 0.5, max(k2s) * 1.5)
    networks = {x: _PresetLayout(available[x], car, k2_range) for x in wanted if x != "S2"}
    titles = {"S1": "S1: damper (Fig. 2)", "S2": "S2: damper and parallel inerter (Fig. 8)",
              **{x: available[x].title for x in networks}}
    rows = []
    for i, k2 in enumerate(k2s, start=1):
        if cancelled is not None and cancelled():
            break
        s1 = optimise("S1", **car, k2=k2, objective=objective, road=road, constraints=limits)
        ref = s1.value
        row = [LayoutOptimum("S1", {"c": s1.c}, ref, s1.measures, 0.0)]
        for x in wanted:
            if x == "S2":
                r = optimise("S2", **car, k2=k2, objective=objective, road=road, constraints=limits)
                params, measures = {"c": r.c, "b": r.b}, r.measures
            else:
                params, measures = networks[x].optimise(objective, k2, road, limits)
            value = measures.value(objective)
            row.append(LayoutOptimum(x, params, value, measures, improvement_pct(ref, value)))
        rows.append(tuple(row))
        if progress is not None:
            progress(i, len(k2s))
    return LayoutComparison(objective, ("S1", *wanted), titles, k2s[: len(rows)], tuple(rows), road,
                            car, limits, time.perf_counter() - begin, cancelled=len(rows) < len(k2s))


def k2_grid(k2_min: float = 10e3, k2_max: float = 120e3, n: int = 6) -> np.ndarray:
    """``n`` values of k2 evenly spaced from ``k2_min`` to ``k2_max`` [N/m] (Smith & Wang's range)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= MAX_ROWS:
        raise InerterLabError(f"n must be from 1 to {MAX_ROWS}, got {n!r}", field="n")
    if not (np.isfinite(k2_min) and np.isfinite(k2_max)) or not 0 < k2_min <= k2_max:
        raise InerterLabError(f"need 0 < k2_min <= k2_max, got {k2_min:g} and {k2_max:g}", field="k2_min")
    return np.linspace(k2_min, k2_max, n) if n > 1 else np.array([float(k2_min)])

