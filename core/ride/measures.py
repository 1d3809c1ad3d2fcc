"""The ride measures J1, J1w, J3 (J3_rel), J5 of one design on one road: see :mod:`core.ride`."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from core.errors import InerterLabError
from core.network import Network
from core.quarter_car.model import quarter_car_coefficients, validate
from core.rational.h2 import WK_DEN, WK_NUM, h2_norm_squared, h2_quartic
from core.rational.poly import list_mul
from core.ride.polynomials import RidePolynomials, polynomials_of
from core.road.spectrum import Road

#: Standard gravity [m/s^2] for the static wheel load (m1 + m2) g.
GRAVITY = 9.80665
#: The ride measures, by Smith & Wang's names, and their units.
MEASURES = ("J1", "J1w", "J3", "J5")
MEASURE_UNITS = {"J1": "m/s²", "J1w": "m/s²", "J3": "N", "J5": "m"}
MEASURE_LABELS = {"J1": "RMS body acceleration", "J1w": "RMS Wk-weighted body acceleration",
                  "J3": "RMS dynamic tyre load", "J5": "RMS suspension travel"}


@dataclass(frozen=True)
class RideMeasures:
    """Smith & Wang's ride measures of one design on one road.

    Attributes
    ----------
    J1 : float
        RMS body acceleration [m/s^2].
    J1w : float
        RMS ISO 2631-1 Wk-weighted body acceleration [m/s^2].
    J3 : float
        RMS dynamic tyre load [N].
    J3_rel : float
        J3 / ((m1 + m2) g): the share of the static wheel load [-].
    J5 : float
        RMS suspension travel [m].
    road : Road
        The road.
    static_load : float
        (m1 + m2) g [N].
    unbounded : bool
        True when some measure is infinite (an undamped mode); those values are ``inf``.
    """

    J1: float
    J1w: float
    J3: float
    J3_rel: float
    J5: float
    road: Road
    static_load: float
    unbounded: bool = False

    def value(self, measure: str) -> float:
        """The measure ``"J1"``, ``"J1w"``, ``"J3"``, ``"J5"`` (or ``"J3_rel"``)."""
        if measure not in (*MEASURES, "J3_rel"):
            raise InerterLabError(f"unknown ride measure {measure!r}; use one of {', '.join(MEASURES)}",
                                  field="objective")
        return getattr(self, measure)

    @property
    def unbounded_measures(self) -> tuple[str, ...]:
        """Names of the infinite measures."""
        return tuple(m for m in MEASURES if not math.isfinite(getattr(self, m)))

    def to_dict(self) -> dict:
        """``{"J1", "J1w", "J3", "J3_rel", "J5", "static_load", "unbounded", "kappa", "speed", "road"}``.

        Infinite values stay ``inf`` here (lossless); the CLI's JSON writes them as null.
        """
        return {"J1": self.J1, "J1w": self.J1w, "J3": self.J3, "J3_rel": self.J3_rel, "J5": self.J5,
                "static_load": self.static_load, "unbounded": self.unbounded, **self.road.to_dict()}

    @classmethod
    def from_dict(cls, data: Mapping) -> RideMeasures:
        """The inverse of :meth:`to_dict` (None read as inf)."""
        def num(key):
            return math.inf if data[key] is None else float(data[key])
        return cls(num("J1"), num("J1w"), num("J3"), num("J3_rel"), num("J5"), Road.from_dict(data),
                   float(data["static_load"]), bool(data["unbounded"]))


def _norm(polys: RidePolynomials, output: str, weight: tuple | None = None) -> float:
    tf = polys.velocity_transfer(output)
    if tf is None:
        return math.inf
    num, den = tf
    if weight is not None:
        num, den = list_mul(num, weight[0]), list_mul(den, weight[1])
    return math.sqrt(h2_norm_squared(num, den))


def measures_of(polys: RidePolynomials, road: Road) -> RideMeasures:
    """The four measures of ``polys`` on ``road`` (2 pi sqrt(V kappa) ||H||_2 each)."""
    gain = road.rms_factor
    j1 = gain * _norm(polys, "body_acc")
    j1w = gain * _norm(polys, "body_acc", (WK_NUM, WK_DEN)) if math.isfinite(j1) else math.inf
    j3 = gain * _norm(polys, "tyre_load")
    j5 = gain * _norm(polys, "travel")
    load = polys.mass * GRAVITY
    values = (j1, j1w, j3, j5)
    return RideMeasures(j1, j1w, j3, j3 / load, j5, road, load,
                        unbounded=not all(math.isfinite(v) for v in values))


def ride_measures(design: Network | RidePolynomials, road: Road) -> RideMeasures:
    """J1, J1w, J3 (and J3_rel), J5 of any network (or its :class:`RidePolynomials`) on ``road``.

    Parameters
    ----------
    design : Network or RidePolynomials
        A network with a tyre spring at its input and a body mass at its output.
    road : Road

    Returns
    -------
    RideMeasures
    """
    return measures_of(polynomials_of(design), road)


def quarter_car_measure(measure: str, m1: float, m2: float, k1: float, k2: float, c: float, b: float,
                        rms_factor: float) -> float:
    """One measure of S2 (S1 when b = 0), unchecked scalar arithmetic: the optimisers' inner loop.

    Parameters
    ----------
    measure : {"J1", "J1w", "J3", "J5"}
    m1, m2, k1, k2, c, b : float
        The quarter car [kg, kg, N/m, N/m, N*s/m, kg].
    rms_factor : float
        ``Road.rms_factor`` = 2 pi sqrt(V kappa).

    Returns
    -------
    float
        The measure [m/s^2, N or m]; ``inf`` for an undamped design.
    """
    mm = m1 + m2
    d4, d3, d2, d1, d0 = quarter_car_coefficients(m1, m2, k1, k2, c, b)[1]
    # Over road velocity: s N2 / D, k1 (N1 - D) / (s D) = -k1 s (d4 s^2 + d3 s + k2 mm) / D, and
    # (N2 - N1) / (s D) = -k1 m2 s / D (the constant terms cancel exactly, Eq. 20's N and D).
    if measure == "J1":
        sq = h2_quartic(k1 * b, k1 * c, k1 * k2, 0.0, d4, d3, d2, d1, d0)
    elif measure == "J3":
        sq = h2_quartic(k1 * d4, k1 * d3, k1 * k2 * mm, 0.0, d4, d3, d2, d1, d0)
    elif measure == "J5":
        sq = h2_quartic(0.0, 0.0, k1 * m2, 0.0, d4, d3, d2, d1, d0)
    elif measure == "J1w":
        if not (d3 > 0.0 and d1 > 0.0):
            return math.inf
        sq = h2_norm_squared(list_mul((0.0, k1 * k2, k1 * c, k1 * b), WK_NUM), list_mul((d0, d1, d2, d3, d4), WK_DEN))
    else:
        raise InerterLabError(f"unknown ride measure {measure!r}; use one of {', '.join(MEASURES)}",
                              field="objective")
    return rms_factor * math.sqrt(sq)


def quarter_car_measures(m1: float, m2: float, k1: float, k2: float, c: float, b: float,
                         road: Road) -> RideMeasures:
    """The four measures of S2 (S1 when b = 0) with the paper's parameters, fast (scalar arithmetic).

    Parameters
    ----------
    m1, m2 : float
        Wheel and body masses [kg].
    k1, k2 : float
        Tyre and suspension stiffnesses [N/m].
    c : float
        Damping [N*s/m]; 0 gives unbounded measures.
    b : float
        Inertance [kg].
    road : Road

    Returns
    -------
    RideMeasures
    """
    validate(m1, m2, k1, k2, c, b)
    gain = road.rms_factor
    j1, j1w, j3, j5 = (quarter_car_measure(m, m1, m2, k1, k2, c, b, gain) for m in MEASURES)
    load = (m1 + m2) * GRAVITY
    return RideMeasures(j1, j1w, j3, j3 / load, j5, road, load,
                        unbounded=not all(math.isfinite(v) for v in (j1, j1w, j3, j5)))



def polynomial_measure(polys: RidePolynomials, measure: str, rms_factor: float) -> float:
    """One measure of any design's :class:`RidePolynomials` (what :func:`measures_of` computes four of).

    Parameters
    ----------
    polys : RidePolynomials
    measure : {"J1", "J1w", "J3", "J5"}
    rms_factor : float
        ``Road.rms_factor`` = 2 pi sqrt(V kappa).
    """
    if measure == "J1":
        return rms_factor * _norm(polys, "body_acc")
    if measure == "J1w":
        return rms_factor * _norm(polys, "body_acc", (WK_NUM, WK_DEN))
    if measure == "J3":
        return rms_factor * _norm(polys, "tyre_load")
    if measure == "J5":
        return rms_factor * _norm(polys, "travel")
    raise InerterLabError(f"unknown ride measure {measure!r}; use one of {', '.join(MEASURES)}", field="objective")
