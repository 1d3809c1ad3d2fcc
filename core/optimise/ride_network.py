"""Minimising a ride measure of any network over its free branch values, optionally with limits.

The free values map to the unit box (log-spaced where the lower bound is > 0, and for a damper,
whose zero is undamped; linear otherwise), a Sobol sample of the box is evaluated through the fast
:class:`core.ride.model.NetworkRideModel`, and the best few points seed SLSQP
(:func:`core.optimise.ride.smooth_minimum`). The caller recomputes the measures from the network.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from core.errors import InerterLabError
from core.network import Network
from core.params import check_seed
from core.ride.measures import polynomial_measure
from core.ride.model import NetworkRideModel
from core.ride.polynomials import ride_polynomials
from core.optimise.ride import SmoothMinimum, check_constraints, infeasible_error, smooth_minimum

_DAMPER_RANGE = 1e-5  # a damper free from 0 is searched log-spaced from high * this
_ZERO_RANGE = 1e-7  # any other value free from 0, from high * this
_AGREE_RTOL = 1e-6  # the model's optimum and the network's own measure must agree this well
_SAMPLES_PER_PARAM = 32


class UnitBox:
    """The free values of a network as a point of [0, 1]^n and back.

    Parameters
    ----------
    elements : sequence of str
        Each free branch's element (``spring``, ``damper``, ``inerter``, ``mass``).
    bounds : sequence of (float, float)
        Each one's (low, high) [its unit], low < high.
    """

    def __init__(self, elements: Sequence[str], bounds: Sequence[tuple[float, float]]) -> None:
        self.log = []
        self.lo = []
        self.hi = []
        for element, (low, high) in zip(elements, bounds):
            # Log-spaced throughout. A zero lower bound becomes a small positive one: a damper at 0
            # is undamped, and an inerter or spring at 0 can leave a joint floating (a singular
            # network) or a mode so fast that no double-precision norm resolves it.
            floor = _DAMPER_RANGE if element == "damper" else _ZERO_RANGE
            self.log.append(True)
            self.lo.append(math.log(low if low > 0 else high * floor))
            self.hi.append(math.log(high))

    def values(self, u: Sequence[float]) -> list[float]:
        """The branch values at ``u``."""
        out = []
        for ui, log, lo, hi in zip(u, self.log, self.lo, self.hi):
            x = lo + min(max(float(ui), 0.0), 1.0) * (hi - lo)
            out.append(math.exp(x) if log else x)
        return out

    def point(self, values: Sequence[float]) -> np.ndarray:
        """``u`` of the branch values (clipped into the box)."""
        out = []
        for v, log, lo, hi in zip(values, self.log, self.lo, self.hi):
            x = math.log(max(v, math.exp(lo))) if log else v
            out.append(min(max((x - lo) / (hi - lo), 0.0), 1.0))
        return np.array(out)


class NetworkRideProblem:
    """A network's free values as a search problem for the ride measures, built once, solved often.

    Parameters
    ----------
    network : Network
        At its starting values.
    bounds : mapping
        ``{name: (low, high)}``, low < high, of the searched branches.
    held : sequence of str
        Branches the model also covers that each :meth:`solve` holds at a given value (the static
        spring k2 of a layout comparison's rows), with ``held_bounds`` to build the model at.
    held_bounds : mapping, optional
        ``{name: (low, high)}`` of the held branches.
    seed : int
        Seed of the Sobol sample.
    """

    def __init__(self, network: Network, bounds: Mapping[str, tuple[float, float]], held: Sequence[str] = (),
                 held_bounds: Mapping[str, tuple[float, float]] | None = None, seed: int = 0) -> None:
        seed = check_seed(seed)
        self.network = network
        self.names = list(bounds)
        self.held = list(held)
        self.box = UnitBox([network.branch(n).element for n in self.names], [bounds[n] for n in self.names])
        everything = {**dict(bounds), **(held_bounds or {})}
        model_names = self.names + self.held
        model_box = UnitBox([network.branch(n).element for n in model_names], [everything[n] for n in model_names])
        # Two interior values of each branch to build the model at (any distinct positive pair would do).
        lows, highs = model_box.values([0.35] * len(model_names)), model_box.values([0.65] * len(model_names))
        self._evaluate = _fast_or_exact(network, model_names, dict(zip(model_names, zip(lows, highs))),
                                        model_box.values([0.21 + 0.13 * i for i in range(len(model_names))]))
        from scipy.stats import qmc  # here: scipy.stats takes a second to import, most commands never need it

        self.grid = qmc.Sobol(len(self.names), scramble=True, seed=seed).random_base2(
            max(1, math.ceil(math.log2(_SAMPLES_PER_PARAM * len(self.names)))))

    def _exact(self, vals: Sequence[float]):
        return ride_polynomials(self.network.with_values(dict(zip(self.names + self.held, vals))))

    def _agrees(self, vals: Sequence[float], objective: str, rms_factor: float, minimum: SmoothMinimum) -> bool:
        """Whether the network's own ``objective`` at ``vals`` is the search's (model) value."""
        try:
            exact = polynomial_measure(self._exact(vals), objective, rms_factor)
        except (InerterLabError, np.linalg.LinAlgError):
            return False
        return math.isclose(exact, minimum.values[0], rel_tol=_AGREE_RTOL)

    def polynomials(self, values: Mapping[str, float]):
        """The ride polynomials with the searched and held branches at ``values``."""
        return self._evaluate([values[n] for n in self.names + self.held])

    def solve(self, objective: str, rms_factor: float, constraints: Mapping[str, float] | None = None,
              start: Mapping[str, float] | None = None, held: Mapping[str, float] | None = None,
              ) -> tuple[dict[str, float], SmoothMinimum]:
        """The searched values minimising ``objective`` subject to ``constraints``.

        Parameters
        ----------
        objective : {"J1", "J1w", "J3", "J5"}
        rms_factor : float
            2 pi sqrt(V kappa) of the road.
        constraints : mapping, optional
            ``{measure: limit}``.
        start : mapping, optional
            An extra seed by name (default: the network's own values).
        held : mapping, optional
            ``{name: value}`` of every held branch.

        Returns
        -------
        values : dict
            ``{name: value}`` of the searched branches.
        minimum : SmoothMinimum
            The search's end point and (model) values.
        """
        limits = check_constraints(constraints)
        measures = (objective, *limits)
        held_values = [float((held or {})[n]) for n in self.held]

        def measured(evaluate: Callable) -> Callable[[np.ndarray], list[float]]:
            def values(u: np.ndarray) -> list[float]:
                try:
                    polys = evaluate(self.box.values(u) + held_values)
                except (InerterLabError, np.linalg.LinAlgError):
                    return [math.inf] * len(measures)
                return [polynomial_measure(polys, m, rms_factor) for m in measures]
            return values

        first = start or {n: self.network.branch(n).value for n in self.names}
        seeds = [self.box.point([first[n] for n in self.names])]
        minimum = smooth_minimum(measured(self._evaluate), self.grid, tuple(limits.values()), seeds)
        if not self._agrees(self.box.values(minimum.u) + held_values, objective, rms_factor, minimum):
            # The model hid something the network has (a near-undamped fast mode): search on the network.
            minimum = smooth_minimum(measured(self._exact), self.grid, tuple(limits.values()), seeds + [minimum.u])
        if not minimum.feasible:
            raise infeasible_error(minimum, tuple(limits), tuple(limits.values()))
        if not math.isfinite(minimum.values[0]):
            raise InerterLabError(f"{objective} is unbounded for every candidate within the bounds (an undamped "
                                  "mode); widen the bounds or free a damper", field="objective")
        return dict(zip(self.names, self.box.values(minimum.u))), minimum


def network_ride_search(network: Network, bounds: Mapping[str, tuple[float, float]], objective: str,
                        rms_factor: float, constraints: Mapping[str, float] | None = None,
                        start: Mapping[str, float] | None = None, seed: int = 0,
                        ) -> tuple[dict[str, float], SmoothMinimum]:
    """One :meth:`NetworkRideProblem.solve`: the free values minimising ``objective`` subject to limits.

    Parameters
    ----------
    network : Network
        At its starting values (fixed values already set).
    bounds : mapping
        ``{name: (low, high)}`` of the searched branches, low < high.
    objective : {"J1", "J1w", "J3", "J5"}
    rms_factor : float
        2 pi sqrt(V kappa) of the road.
    constraints : mapping, optional
        ``{measure: limit}``.
    start : mapping, optional
        Extra seed values by name (default: the network's own values).
    seed : int
        Seed of the Sobol sample.
    """
    return NetworkRideProblem(network, bounds, seed=seed).solve(objective, rms_factor, constraints, start)


def _fast_or_exact(network: Network, names: Sequence[str], probes: Mapping[str, tuple[float, float]],
                   test: Sequence[float]) -> Callable:
    """The multi-affine model when it agrees with the network at ``test``, else the network itself."""
    try:
        model = NetworkRideModel(network, names, probes)
        if model.check(dict(zip(names, test))):
            return model.polynomials
    except (InerterLabError, np.linalg.LinAlgError):
        pass
    return lambda vals: ride_polynomials(network.with_values(dict(zip(names, vals))))
