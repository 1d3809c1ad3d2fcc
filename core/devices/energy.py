"""The kinetic-energy-equivalent principle: one function gives the inertance of every device.

For a relative terminal velocity ``v`` every moving part ``i`` has a translational speed ``v_i`` and a
spin ``omega_i`` that the transmission fixes as multiples of ``v``. Equating the stored kinetic energy
with that of one equivalent mass, ``1/2 b v**2 = sum 1/2 m_i v_i**2 + sum 1/2 J_i omega_i**2``, gives

    b = sum m_i (v_i / v)**2 + sum J_i (omega_i / v)**2.

For rotary terminals ``v`` is the relative angular speed [rad/s] and ``b`` the rotational inertance
[kg*m2]; the same sum holds with the ratios measured per radian.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from core.errors import InerterLabError


@dataclass(frozen=True)
class MovingPart:
    """One moving part of a device and how fast the transmission drives it.

    Parameters
    ----------
    name : str
        What the part is ("flywheel", "fluid slug", ...).
    mass : float
        Gravitational mass [kg].
    inertia : float
        Moment of inertia about its own spin axis [kg*m2].
    speed_ratio : float
        Translational speed per relative terminal speed, ``v_i / v`` [-] for linear terminals,
        [m/rad] for rotary ones.
    spin_ratio : float
        Spin per relative terminal speed, ``omega_i / v`` [rad/m] for linear terminals, [-] for
        rotary ones.
    role : str
        ``"core"`` (the mass core of Tab. 1), ``"flywheel"`` (a spinning core, reported in rpm) or
        ``"extra"`` (nut, bearing, screw, gears, lever bar).
    """

    name: str
    mass: float = 0.0
    inertia: float = 0.0
    speed_ratio: float = 0.0
    spin_ratio: float = 0.0
    role: str = "core"

    @property
    def contribution(self) -> float:
        """This part's share of the inertance, ``m (v_i/v)**2 + J (omega_i/v)**2`` [kg or kg*m2]."""
        return self.mass * self.speed_ratio**2 + self.inertia * self.spin_ratio**2

    def to_dict(self) -> dict:
        """JSON-ready fields, with the part's inertance share."""
        return {
            "name": self.name,
            "role": self.role,
            "mass_kg": self.mass,
            "inertia_kgm2": self.inertia,
            "speed_ratio": self.speed_ratio,
            "spin_ratio": self.spin_ratio,
            "contribution": self.contribution,
        }


def energy_inertance(parts: Iterable[MovingPart]) -> float:
    """Inertance from the kinetic-energy-equivalent principle.

    ``b = sum m_i (v_i/v)**2 + sum J_i (omega_i/v)**2``; Eq. (4) and Eq. (5)-(6) are special cases.

    Parameters
    ----------
    parts : iterable of MovingPart
        Every part that moves relative to the terminal the device is referred to.

    Returns
    -------
    float
        Inertance [kg] for linear terminals, rotational inertance [kg*m2] for rotary ones.
    """
    return float(math.fsum(part.contribution for part in parts))


def require_positive(value: float, what: str, unit: str) -> float:
    """``value`` as a float if it is finite and > 0, else an InerterLabError naming ``what``."""
    number = _as_float(value, what)
    if not (math.isfinite(number) and number > 0.0):
        raise InerterLabError(f"{what} must be a positive finite number [{unit}], got {value!r}")
    return number


def require_nonnegative(value: float, what: str, unit: str) -> float:
    """``value`` as a float if it is finite and >= 0, else an InerterLabError naming ``what``."""
    number = _as_float(value, what)
    if not (math.isfinite(number) and number >= 0.0):
        raise InerterLabError(f"{what} must be a finite number >= 0 [{unit}], got {value!r}")
    return number


def _as_float(value: object, what: str) -> float:
    if isinstance(value, bool):
        raise InerterLabError(f"{what} must be a number, got {value!r}")
    try:
        return float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise InerterLabError(f"{what} must be a number, got {value!r}") from None
