"""Optimise any network over the branch values a user marks free: min over them of the band peak,
or of a ride measure (``objective="J1"`` ..., :mod:`core.optimise.ride_network`).

J(values) = max over f in [fmin, fmax] of DMF(f) (Eq. 16, 21), computed exactly by
:func:`core.rational.response.band_peak`, never sampled. J is not smooth (the maximiser jumps between
resonances) and can have several basins, so the search is global first -- differential evolution
over the bounds, seeded with the starting values -- and then polished by bounded Nelder-Mead,
which needs no gradient.

The S1/S2 optimiser of the paper's Tab. 2 is :mod:`core.optimise.paper`; this one takes any network.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from core import defaults
from core.errors import InerterLabError
from core.network import Network
from core.params import check_seed
from core.network.polynomials import transfer_error_bounds
from core.rational.response import band_peak, check_band, local_maxima
from core.ride import RideMeasures, ride_measures
from core.optimise.ride_network import network_ride_search
from core.optimise.ride import check_constraints, check_objective
from core.road.spectrum import Road

_D = defaults.DEFAULTS


@dataclass(frozen=True)
class NetworkOptimResult:
    """The optimum of a network over its free branch values.

    Attributes
    ----------
    values : dict
        ``{branch name: optimal value}`` in the branch's units ([N/m], [N*s/m], [kg]).
    J : float
        The band peak of the DMF at ``values`` [-].
    f_peak_hz : float
        Where that peak is [Hz].
    start_values : dict
        The free values before optimising.
    J_start : float
        The band peak before optimising [-] (``inf`` when unbounded).
    bounds : dict
        ``{branch name: (low, high)}`` searched.
    fmin, fmax : float
        The band [Hz].
    evaluations : int
        Band peaks computed.
    network : Network
        The network at the optimum.
    peaks : tuple of (float, float)
        Local maxima (f [Hz], DMF [-]) at the optimum, highest first (often two of equal height).
    objective : str
        ``"J"`` (the band peak) or the ride measure minimised (``"J1"``, ``"J1w"``, ``"J3"``, ``"J5"``).
    value, value_start : float
        The objective at ``values`` and at the start [its unit] (``J`` and ``J_start`` for J).
    road : Road or None
        The road of a ride objective.
    constraints : dict
        ``{measure: limit}`` met at the optimum.
    measures : RideMeasures or None
        The four ride measures at the optimum (ride objectives).
    """

    values: dict
    J: float
    f_peak_hz: float
    start_values: dict
    J_start: float
    bounds: dict
    fmin: float
    fmax: float
    evaluations: int
    network: Network
    peaks: tuple = ()
    objective: str = "J"
    value: float = math.nan
    value_start: float = math.nan
    road: Road | None = None
    constraints: Mapping[str, float] = field(default_factory=dict)
    measures: RideMeasures | None = None

    def to_dict(self) -> dict:
        """The CLI's ``optimize-network`` document (the optimised network included), then
        ``objective`` and ``value`` and, for a ride objective, the road, limits and measures."""
        out = {
            "values": dict(self.values),
            "J": self.J,
            "f_peak_hz": self.f_peak_hz,
            "start_values": dict(self.start_values),
            "J_start": self.J_start if math.isfinite(self.J_start) else None,
            "bounds": {k: list(v) for k, v in self.bounds.items()},
            "fmin": self.fmin,
            "fmax": self.fmax,
            "evaluations": self.evaluations,
            "peaks": [{"f_hz": f, "dmf": d} for f, d in self.peaks],
            "network": self.network.to_dict(),
            "objective": self.objective,
            "value": self.value,
        }
        if self.road is not None:
            out.update(value_start=self.value_start, road=self.road.to_dict(), constraints=dict(self.constraints),
                       measures=self.measures.to_dict())
        return out


def default_bounds(element: str) -> tuple[float, float]:
    """Search bounds of a free branch the user gives none for (``DEFAULTS['bounds.*']``).

    Parameters
    ----------
    element : str
        ``spring`` [N/m], ``damper`` [N*s/m], ``inerter`` [kg] or ``mass`` [kg].
    """
    key = f"bounds.{element}"
    if key not in _D:
        raise InerterLabError(f"a {element} has no value to optimise; mark a spring, damper, inerter or mass free",
                              field="free")
    low, high = _D[key]
    return float(low), float(high)


def resolve_bounds(
    network: Network,
    free: Sequence[str] | Mapping[str, tuple[float, float] | None],
    known: Mapping[str, tuple[float, float]] | None = None,
) -> dict[str, tuple[float, float]]:
    """Bounds of every free branch: given ones first, then ``known`` (a preset's), then the defaults.

    Parameters
    ----------
    network : Network
        Whose branches are named.
    free : sequence of str or mapping
        Names (``["B", "G"]``) or ``{name: (low, high) or None}``.
    known : mapping, optional
        ``{name: (low, high)}`` from the preset or network file's ``free`` entry.

    Returns
    -------
    dict
        ``{name: (low, high)}`` in the order given, in the branches' units.
    """
    items = free.items() if isinstance(free, Mapping) else ((name, None) for name in free)
    out: dict[str, tuple[float, float]] = {}
    names = [b.name for b in network.branches]
    for name, given in items:
        if name not in names:
            raise InerterLabError(f"free parameter {name!r} is not a branch of the network; use one of {names}",
                                  field="free")
        if name in out:
            raise InerterLabError(f"free parameter {name!r} is named twice", field="free")
        branch = network.branch(name)
        if branch.element == "source":
            raise InerterLabError(f"branch {name!r} is the source; it has no value to optimise", field="free")
        low, high = given if given is not None else (known or {}).get(name) or default_bounds(branch.element)
        if not (math.isfinite(low) and math.isfinite(high)) or not 0 <= low <= high:
            raise InerterLabError(f"bounds of {name!r} must satisfy 0 <= low <= high, finite; got [{low}, {high}]",
                                  field="bounds")
        if branch.element == "mass" and low <= 0:
            raise InerterLabError(f"bounds of the mass {name!r} must be > 0 [kg]; got low = {low}", field="bounds")
        out[name] = (float(low), float(high))
    if not out:
        raise InerterLabError("no free parameters: mark at least one branch free (e.g. the damper B and the "
                              "inerter G)", field="free")
    return out


def band_peak_of(network: Network, fmin: float, fmax: float, verify: bool = True) -> float:
    """J = max DMF over [fmin, fmax] of ``network`` [-] (Eq. 21); ``inf`` when unbounded.

    ``verify``: see :func:`core.rational.response.band_peak` (the search compares unverified peaks and
    verifies the optimum it reports)."""
    num, den = network.transfer_polynomials()
    errors = transfer_error_bounds(network) if verify else None
    return band_peak(num, den, fmin, fmax, verify=verify, coef_error=errors).J


def optimise_network(
    network: Network,
    free: Sequence[str] | Mapping[str, tuple[float, float] | None],
    fmin: float = _D["band.fmin"],
    fmax: float = _D["band.fmax"],
    known_bounds: Mapping[str, tuple[float, float]] | None = None,
    seed: int = _D["optimise_network.seed"],
    maxiter: int = _D["optimise_network.maxiter"],
    popsize: int = _D["optimise_network.popsize"],
    objective: str = "J",
    road: Road | None = None,
    constraints: Mapping[str, float | None] | None = None,
) -> NetworkOptimResult:
    """Minimise the band peak of the DMF -- or a ride measure -- over the free branch values, within bounds.

    For J: differential evolution (global, seeded with the starting values, deterministic for a
    given ``seed``) then bounded Nelder-Mead from its best point; the better of the two is returned.
    Candidates that make the network singular or undamped in the band count as a large penalty.
    For a ride measure (smooth): a Sobol sample and SLSQP, :mod:`core.optimise.ride_network`.

    Parameters
    ----------
    network : Network
        The network at its starting values.
    free : sequence of str or mapping
        The branches to optimise, e.g. ``["B", "G"]`` or ``{"B": (0, 2e4), "G": None}``.
    fmin, fmax : float
        The band [Hz] (the paper's is 0-50 Hz).
    known_bounds : mapping, optional
        ``{name: (low, high)}`` used where ``free`` gives none (a preset's ``free`` entry).
    seed : int
        Seed of differential evolution (and of the ride search's sample).
    maxiter, popsize : int
        Generations and members per parameter of differential evolution.
    objective : {"J", "J1", "J1w", "J3", "J5"}
        The band peak (default) or a ride measure of :mod:`core.ride` on ``road``.
    road : Road, optional
        The road of a ride objective; default Smith & Wang's.
    constraints : mapping, optional
        ``{measure: limit}``: minimise the ride objective subject to each measure <= its limit.

    Returns
    -------
    NetworkOptimResult
        ``value`` is the objective at ``values``, recomputed from the optimised network.
    """
    check_band(fmin, fmax)
    seed = check_seed(seed)
    objective = check_objective(objective)
    limits = check_constraints(constraints)
    if objective == "J" and limits:
        raise InerterLabError("limits on ride measures need a ride objective (J1, J1w, J3 or J5)", field="objective")
    bounds = resolve_bounds(network, free, known_bounds)
    names = list(bounds)
    start = {name: network.branch(name).value for name in names}
    fixed = {n: lo for n, (lo, hi) in bounds.items() if lo == hi}
    search = {n: bounds[n] for n in names if n not in fixed}
    if objective == "J":
        found, count = _band_peak_search(network, fixed, search, start, fmin, fmax, seed, maxiter, popsize)
    else:
        road = Road() if road is None else road
        base = network.with_values(fixed) if fixed else network
        found, minimum = network_ride_search(base, search, objective, road.rms_factor, limits, start, seed) \
            if search else ({}, None)
        count = minimum.evaluations if minimum else 0
    values = {**fixed, **found}
    optimum = network.with_values(values)
    num, den = optimum.transfer_polynomials()
    peak = band_peak(num, den, fmin, fmax, coef_error=transfer_error_bounds(optimum))
    if peak.unbounded and objective == "J":
        raise InerterLabError(
            "every candidate within the bounds leaves an undamped resonance in the band; widen the "
            "bounds or free a damper", field="bounds")
    ride: dict = {}
    if objective != "J":
        measures = ride_measures(optimum, road)
        try:
            value_start = ride_measures(network, road).value(objective)
        except InerterLabError:
            value_start = math.inf
        ride = dict(value=measures.value(objective), value_start=value_start, road=road, constraints=limits,
                    measures=measures)
    return NetworkOptimResult(
        values={n: values[n] for n in names},
        J=float(peak.J),
        f_peak_hz=float(peak.f_peak_hz),
        start_values=start,
        J_start=float(_start_peak(network, fmin, fmax)),
        bounds=bounds,
        fmin=float(fmin),
        fmax=float(fmax),
        evaluations=count,
        network=optimum,
        peaks=tuple(local_maxima(num, den, fmin, fmax)),
        objective=objective,
        **(ride or {"value": float(peak.J), "value_start": float(_start_peak(network, fmin, fmax))}),
    )


def _start_peak(network: Network, fmin: float, fmax: float) -> float:
    try:
        return band_peak_of(network, fmin, fmax)
    except (InerterLabError, np.linalg.LinAlgError):
        return math.inf


def _band_peak_search(network: Network, fixed: Mapping[str, float], search: Mapping[str, tuple[float, float]],
                      start: Mapping[str, float], fmin: float, fmax: float, seed: int, maxiter: int,
                      popsize: int) -> tuple[dict[str, float], int]:
    """The values of ``search`` minimising the band peak (differential evolution, then Nelder-Mead)."""
    names = list(search)
    penalty = float(_D["optimise_network.penalty"])
    count = 0

    def values_of(x: np.ndarray) -> dict[str, float]:
        return {**fixed, **{n: float(v) for n, v in zip(names, x)}}

    def objective(x: np.ndarray) -> float:
        nonlocal count
        count += 1
        try:
            j = band_peak_of(network.with_values(values_of(x)), fmin, fmax, verify=False)
        except (InerterLabError, np.linalg.LinAlgError):
            return penalty
        return j if math.isfinite(j) else penalty

    if not names:
        return {}, count
    lo = np.array([search[n][0] for n in names])
    hi = np.array([search[n][1] for n in names])
    x0 = np.clip([start[n] for n in names], lo, hi)
    de = optimize.differential_evolution(
        objective, list(zip(lo, hi)), x0=x0, seed=seed, maxiter=maxiter, popsize=popsize,
        tol=1e-10, polish=False, init="sobol",
    )
    # Nelder-Mead on the unit box: one tolerance fits parameters of any size.
    span = hi - lo
    nm = optimize.minimize(
        lambda u: objective(lo + u * span), (de.x - lo) / span, method="Nelder-Mead",
        bounds=[(0.0, 1.0)] * len(names),
        options={"xatol": 1e-10, "fatol": 1e-13, "maxiter": 4000 * len(names), "adaptive": True},
    )
    best = lo + nm.x * span if nm.fun <= de.fun else de.x
    return {n: float(v) for n, v in zip(names, best)}, count
