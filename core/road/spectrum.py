"""Random roads after ISO 8608, in the convention of Smith & Wang (2004): Psi(n) = kappa n^-2.

ISO 8608 classifies roads by the one-sided displacement PSD at the reference spatial frequency
n0 = 0.1 cycle/m, Gd(n) = Gd(n0) (n / n0)^-w with waviness w = 2; the class values below are the
*geometric means* of each class (A: 16e-6 m^3, each next class x 4). Smith & Wang write the road as a
*two-sided* PSD Psi(n) = kappa |n|^-2 [m^3/cycle], so that

    kappa = Gd(n0) n0^2 / 2    [m^3/cycle]   (the 1/2: one-sided -> two-sided).

At speed V [m/s] the road's vertical velocity is white noise of two-sided PSD (2 pi)^2 V kappa
[m^2/s^2 per Hz], so the RMS of any output y is 2 pi sqrt(V kappa) ||H||_2, H the transfer function
from road velocity to y (``core.ride``). docs/ride.md sets this beside the other public conventions
(class bounds instead of means, angular n0 = 1 rad/m), which differ by factors of 2 to 16.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from core.errors import InerterLabError
from core.params import Param, table

#: ISO 8608 reference spatial frequency [cycle/m].
N0 = 0.1

#: ISO 8608 class means Gd(n0) [m^3] (one-sided, n0 = 0.1 cycle/m, w = 2).
ISO8608_GD: Mapping[str, float] = {
    "A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6,
    "E": 4096e-6, "F": 16384e-6, "G": 65536e-6, "H": 262144e-6,
}
ROAD_CLASSES = tuple(ISO8608_GD)

#: Smith & Wang's road roughness and speed (Vehicle System Dynamics 42(4), 2004, Section 3).
SMITH_WANG_KAPPA = 5e-7  # [m^3/cycle]
SMITH_WANG_SPEED = 25.0  # [m/s]

#: The road's parameters: one table for the CLI flags (--road, --kappa, --speed), the page controls,
#: validation and tests. ``road`` is a class name; absent, kappa applies directly.
ROAD_PARAMS: Mapping[str, Param] = table((
    Param("road", "ISO 8608 road class", "-", "", choices=ROAD_CLASSES,
          help="the ISO 8608 road class (A very good ... H very poor)"),
    Param("kappa", "κ road roughness", "m³/cycle", SMITH_WANG_KAPPA, minimum=0.0, maximum=1e-1,
          help="the road roughness, Psi(n) = kappa n^-2 two-sided"),
    Param("speed", "V speed", "m/s", SMITH_WANG_SPEED, minimum=0.0, maximum=150.0,
          slider=(1.0, 50.0, 0.5), help="the vehicle speed"),
))


def check_road_class(road_class: str) -> str:
    """The class letter, upper-cased, or InerterLabError (field ``road``)."""
    name = str(road_class).strip().upper()
    if name not in ISO8608_GD:
        raise InerterLabError(
            f"unknown ISO 8608 road class {road_class!r}; use one of {', '.join(ROAD_CLASSES)}", field="road")
    return name


def kappa_of_class(road_class: str) -> float:
    """kappa = Gd(n0) n0^2 / 2 of an ISO 8608 class [m^3/cycle] (two-sided Psi(n) = kappa n^-2).

    Parameters
    ----------
    road_class : str
        ``"A"`` ... ``"H"`` (class means).

    Returns
    -------
    float
        e.g. 8e-8 for A, 1.28e-6 for C.
    """
    return ISO8608_GD[check_road_class(road_class)] * N0**2 / 2.0


@dataclass(frozen=True)
class Road:
    """A random road Psi(n) = kappa |n|^-2 driven at a constant speed.

    Parameters
    ----------
    kappa : float
        Roughness [m^3/cycle], > 0 (two-sided spatial PSD times n^2).
    speed : float
        Vehicle speed V [m/s], > 0.
    road_class : str or None
        The ISO 8608 class kappa came from, if any (``"A"`` ... ``"H"``).
    """

    kappa: float = SMITH_WANG_KAPPA
    speed: float = SMITH_WANG_SPEED
    road_class: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "kappa", ROAD_PARAMS["kappa"].check(self.kappa))
        object.__setattr__(self, "speed", ROAD_PARAMS["speed"].check(self.speed))
        if self.road_class is not None:
            name = check_road_class(self.road_class)
            object.__setattr__(self, "road_class", name)
            if not math.isclose(self.kappa, kappa_of_class(name), rel_tol=1e-12):
                raise InerterLabError(
                    f"kappa {self.kappa:g} is not class {name}'s {kappa_of_class(name):g} m³/cycle; "
                    "give the class or kappa, not both", field="kappa")

    @classmethod
    def from_class(cls, road_class: str, speed: float = SMITH_WANG_SPEED) -> Road:
        """The road of an ISO 8608 class (its mean) at ``speed`` [m/s]."""
        name = check_road_class(road_class)
        return cls(kappa_of_class(name), speed, name)

    @property
    def gd_n0(self) -> float:
        """The equivalent ISO 8608 one-sided Gd(n0) = 2 kappa / n0^2 [m^3]."""
        return 2.0 * self.kappa / N0**2

    @property
    def velocity_psd(self) -> float:
        """Two-sided PSD of the road's vertical velocity, (2 pi)^2 V kappa [m^2/s^2 per Hz] (white)."""
        return (2.0 * math.pi) ** 2 * self.speed * self.kappa

    @property
    def rms_factor(self) -> float:
        """2 pi sqrt(V kappa) [m/s per sqrt(Hz)]: RMS of y = this times ||H||_2 (road velocity -> y)."""
        return 2.0 * math.pi * math.sqrt(self.speed * self.kappa)

    def to_dict(self) -> dict:
        """``{"kappa": m^3/cycle, "speed": m/s, "road": class or None}`` (the CLI's keys)."""
        return {"kappa": self.kappa, "speed": self.speed, "road": self.road_class}

    @classmethod
    def from_dict(cls, data: Mapping) -> Road:
        """The inverse of :meth:`to_dict`."""
        return cls(data["kappa"], data["speed"], data.get("road"))


def road_from(road: str | None = None, kappa: float | None = None, speed: float | None = None) -> Road:
    """A road from the front ends' three optional inputs: a class or kappa (not both), and a speed.

    Parameters
    ----------
    road : str, optional
        ISO 8608 class ``"A"`` ... ``"H"``.
    kappa : float, optional
        Roughness [m^3/cycle]; default Smith & Wang's 5e-7 when no class is given.
    speed : float, optional
        Speed [m/s]; default 25.
    """
    speed = SMITH_WANG_SPEED if speed is None else speed
    if road not in (None, ""):
        if kappa is not None:
            raise InerterLabError("give a road class or kappa, not both", field="kappa")
        return Road.from_class(road, speed)
    return Road(SMITH_WANG_KAPPA if kappa is None else kappa, speed)
