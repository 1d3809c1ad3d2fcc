"""The paper's prototype (Fig. 5b) as a worked example: which (r, p) give 28.5 kg from 0.219 kg."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from core.defaults import DEFAULTS
from core.devices.energy import require_nonnegative, require_positive
from core.devices.flywheel import SHAPES, inertia_factor
from core.errors import InerterLabError


@dataclass(frozen=True)
class PitchCurve:
    """Screw pitch against flywheel radius for a target inertance (Eq. (5)-(6)).

    Attributes
    ----------
    shape : str
        Flywheel shape.
    mass : float
        Flywheel mass m [kg].
    inertance : float
        Target inertance b [kg].
    inner_ratio : float
        ``ri / r`` of an annulus [-].
    extra_inertia : float
        Inertia of nut, bearing and screw parts spinning with the flywheel [kg·m²].
    radius : numpy.ndarray
        Flywheel radii r [m].
    pitch : numpy.ndarray
        Screw pitch p giving ``inertance`` at each radius [m].
    drive_ratio : numpy.ndarray
        ``2 pi r / p`` [-]: the flywheel rim travels this many times the terminal stroke.
    """

    shape: str
    mass: float
    inertance: float
    inner_ratio: float
    extra_inertia: float
    radius: np.ndarray
    pitch: np.ndarray
    drive_ratio: np.ndarray

    def to_dict(self) -> dict:
        """JSON-ready output in SI units."""
        return {
            "shape": self.shape,
            "mass_kg": self.mass,
            "inertance_kg": self.inertance,
            "inner_ratio": self.inner_ratio,
            "extra_inertia_kgm2": self.extra_inertia,
            "radius_m": self.radius.tolist(),
            "pitch_m": self.pitch.tolist(),
            "drive_ratio": self.drive_ratio.tolist(),
        }


def prototype_ratio(
    shape: str = "ring",
    inertance: float = DEFAULTS["device.prototype_inertance"],
    mass: float = DEFAULTS["device.prototype_core_mass"],
    inner_ratio: float = 0.0,
) -> float:
    """The drive ratio ``2 pi r / p`` that turns ``mass`` into ``inertance`` (Eq. (6)).

    From ``b = k m r**2 (2 pi / p)**2``: ``2 pi r / p = sqrt(b / (k m))``; about 11.4 for the
    prototype's 28.5 kg from 0.219 kg on a thin ring (k = 1), about 16.1 on a disc (k = 1/2).

    Parameters
    ----------
    shape : str
        ``"ring"``, ``"disc"`` or ``"annulus"``.
    inertance : float
        Target inertance b [kg]; default the prototype's 28.5 kg.
    mass : float
        Flywheel mass m [kg]; default the prototype's 0.219 kg.
    inner_ratio : float
        ``ri / r`` of an annulus [-], in [0, 1).

    Returns
    -------
    float
        ``2 pi r / p`` [-].
    """
    k = _factor(shape, inner_ratio)
    b = require_positive(inertance, "target inertance", "kg")
    m = require_positive(mass, "flywheel mass", "kg")
    return math.sqrt(b / (k * m))


def prototype_pitch(
    radius: float | np.ndarray,
    shape: str = "ring",
    inertance: float = DEFAULTS["device.prototype_inertance"],
    mass: float = DEFAULTS["device.prototype_core_mass"],
    inner_ratio: float = 0.0,
    extra_inertia: float = 0.0,
) -> PitchCurve:
    """The screw pitch that gives ``inertance`` from a flywheel of ``mass`` at each radius.

    Solving Eq. (5) ``b = J (2 pi / p)**2`` with ``J = k m r**2 + J_extra`` for p:
    ``p = 2 pi sqrt(J / b)``. The paper gives neither r nor p for its prototype (28.5 kg from
    0.219 kg); every point of this curve fits it.

    Parameters
    ----------
    radius : float or array
        Flywheel radii r [m], each > 0.
    shape : str
        ``"ring"`` (Eq. (6)), ``"disc"`` or ``"annulus"``.
    inertance : float
        Target inertance b [kg]; default the prototype's 28.5 kg.
    mass : float
        Flywheel mass m [kg]; default the prototype's 0.219 kg.
    inner_ratio : float
        ``ri / r`` of an annulus [-], in [0, 1).
    extra_inertia : float
        Nut, bearing and screw parts spinning with the flywheel [kg·m²].

    Returns
    -------
    PitchCurve
        Radii [m], pitches [m] and drive ratios ``2 pi r / p`` [-].
    """
    k = _factor(shape, inner_ratio)
    b = require_positive(inertance, "target inertance", "kg")
    m = require_positive(mass, "flywheel mass", "kg")
    j_extra = require_nonnegative(extra_inertia, "extra inertia", "kg·m²")
    r = np.atleast_1d(np.asarray(radius, dtype=float))
    if r.size == 0 or not np.all(np.isfinite(r) & (r > 0.0)):
        raise InerterLabError("flywheel radii must be positive finite numbers [m]")
    pitch = 2.0 * np.pi * np.sqrt((k * m * r**2 + j_extra) / b)
    return PitchCurve(
        shape=shape,
        mass=m,
        inertance=b,
        inner_ratio=float(inner_ratio) if shape == "annulus" else 0.0,
        extra_inertia=j_extra,
        radius=r,
        pitch=pitch,
        drive_ratio=2.0 * np.pi * r / pitch,
    )


def _factor(shape: str, inner_ratio: float) -> float:
    if shape not in SHAPES:
        raise InerterLabError(f"unknown flywheel shape {shape!r}; choose one of {', '.join(SHAPES)}")
    ratio = require_nonnegative(inner_ratio, "inner radius ratio ri/r", "-")
    if shape == "annulus" and ratio >= 1.0:
        raise InerterLabError(f"inner radius ratio ri/r must be below 1, got {ratio:g}")
    return inertia_factor(shape, ratio)
