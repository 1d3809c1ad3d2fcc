"""The flat-ride demonstration (Olley's rule): a half car whose rear ride frequency is above its front's
pitches less over a bump than the same car with the two frequencies swapped.

The front wheel meets a bump tau = (lf + lr) / V before the rear. If the rear axle oscillates faster,
its motion catches up with the front's a cycle or so later and the body ends in heave rather than
pitch; swapped, the rear falls further behind and the pitch grows (Olley's rule, as in Gillespie,
*Fundamentals of Vehicle Dynamics*, SAE 1992, ch. 5; Milliken & Milliken, *Race Car Vehicle
Dynamics*, SAE 1995). Each corner's ride frequency here is the body share over the static spring in
series with the tyre, f = sqrt(k_ride / m_s) / (2 pi), k_ride = k2 kt / (k2 + kt), and each axle's
strut is a damper at the stated damping ratio of that rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from core.car.model import Car, StrutSpec
from core.catalogue.structures import Strut
from core.errors import InerterLabError


def ride_spring(sprung_mass: float, tyre: float, frequency: float) -> float:
    """The static spring k2 [N/m] that gives one corner the ride frequency ``frequency`` [Hz].

    Parameters
    ----------
    sprung_mass : float
        The body's share on the corner [kg].
    tyre : float
        The tyre's stiffness kt [N/m], in series with k2.
    frequency : float
        The ride frequency sqrt(k_ride / m_s) / (2 pi) [Hz], k_ride = k2 kt / (k2 + kt).

    Raises
    ------
    InerterLabError
        When the frequency is not positive or needs a ride rate at or above the tyre's (field ``frequency``).
    """
    if not frequency > 0:
        raise InerterLabError(f"a ride frequency must be > 0 Hz, got {frequency:g}", field="frequency")
    rate = (2.0 * math.pi * frequency) ** 2 * sprung_mass
    if rate >= tyre:
        raise InerterLabError(f"a ride frequency of {frequency:g} Hz needs a ride rate of {rate:.4g} N/m, at or above "
                              f"the tyre's {tyre:.4g} N/m: choose a lower frequency", field="frequency")
    return rate * tyre / (tyre - rate)


@dataclass(frozen=True)
class FlatRide:
    """The two cars of the demonstration.

    Attributes
    ----------
    flat : Car
        Front at ``low``, rear at ``high`` [Hz]: Olley's flat ride.
    swapped : Car
        Front at ``high``, rear at ``low``.
    low, high : float
        The two ride frequencies [Hz].
    damping_ratio : float
        Of each axle's damper [-].
    """

    flat: Car
    swapped: Car
    low: float
    high: float
    damping_ratio: float

    def to_dict(self) -> dict:
        """The two car files and the frequencies."""
        return {"flat": self.flat.to_dict(), "swapped": self.swapped.to_dict(), "low": self.low, "high": self.high,
                "damping_ratio": self.damping_ratio}


def _tuned(car: Car, front_hz: float, rear_hz: float, damping_ratio: float) -> Car:
    corners = 2.0 if car.full else 1.0
    axles = []
    for axle, share, hz in ((car.front, car.lr, front_hz), (car.rear, car.lf, rear_hz)):
        sprung = car.mass * share / car.wheelbase / corners
        k2 = ride_spring(sprung, axle.tyre, hz)
        rate = k2 * axle.tyre / (k2 + axle.tyre)
        damper = StrutSpec(Strut.parse("c"), (2.0 * damping_ratio * math.sqrt(rate * sprung),))
        axles.append(replace(axle, k2=k2, strut=damper))
    return car.with_axles(*axles)


def flat_ride_pair(car: Car, low: float = 1.0, high: float = 1.25, damping_ratio: float = 0.25) -> FlatRide:
    """``car`` tuned for a flat ride (front ``low``, rear ``high`` [Hz]) and with the frequencies swapped.

    Every axle's strut becomes a damper at ``damping_ratio`` of its corner's ride rate; the body, the
    wheels and the tyres stay.

    Raises
    ------
    InerterLabError
        For ``low >= high`` (field ``frequency``), a damping ratio outside (0, 2] (field ``damping_ratio``),
        or a frequency the tyre cannot carry.
    """
    if not 0 < low < high:
        raise InerterLabError(f"the flat ride needs 0 < low < high, got {low:g} and {high:g} Hz", field="frequency")
    if not 0 < damping_ratio <= 2:
        raise InerterLabError(f"the damping ratio must be in (0, 2], got {damping_ratio:g}", field="damping_ratio")
    return FlatRide(_tuned(car, low, high, damping_ratio), _tuned(car, high, low, damping_ratio), low, high,
                    damping_ratio)
