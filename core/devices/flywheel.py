"""Flywheels, the spinning mass cores of Tab. 1 rows 3, 4 and 7: mass and moment of inertia."""

from __future__ import annotations

import math
from dataclasses import dataclass

from core.devices.energy import require_positive
from core.errors import InerterLabError

#: Flywheel shapes and the factor ``k`` in ``J = k m r**2`` (annulus: ``1/2 (1 + (ri/r)**2)``).
SHAPES = ("ring", "disc", "annulus")

#: Where the flywheel mass comes from: given directly, or from radius, thickness and material density.
MASS_SOURCES = ("mass", "density")


@dataclass(frozen=True)
class Flywheel:
    """A flywheel's shape, gravitational mass and moment of inertia about its axis.

    Attributes
    ----------
    shape : str
        ``"ring"``, ``"disc"`` or ``"annulus"``.
    mass : float
        Gravitational mass [kg].
    radius : float
        Outer radius [m].
    inner_radius : float
        Inner radius [m]; 0 for a disc, equal to ``radius`` for a thin ring.
    inertia : float
        Moment of inertia about the spin axis [kg*m2].
    """

    shape: str
    mass: float
    radius: float
    inner_radius: float
    inertia: float

    def to_dict(self) -> dict:
        """JSON-ready fields in SI units."""
        return {
            "shape": self.shape,
            "mass_kg": self.mass,
            "radius_m": self.radius,
            "inner_radius_m": self.inner_radius,
            "inertia_kgm2": self.inertia,
        }


def inertia_factor(shape: str, inner_ratio: float = 0.0) -> float:
    """The factor ``k`` of ``J = k m r**2`` for a flywheel shape.

    Parameters
    ----------
    shape : str
        ``"ring"`` (thin ring, k = 1, the paper's Eq. (6)), ``"disc"`` (k = 1/2) or ``"annulus"``
        (k = (1 + (ri/r)**2) / 2).
    inner_ratio : float
        Inner over outer radius ``ri / r`` [-], used by the annulus only.

    Returns
    -------
    float
        ``k`` [-].
    """
    if shape == "ring":
        return 1.0
    if shape == "disc":
        return 0.5
    if shape == "annulus":
        return 0.5 * (1.0 + inner_ratio**2)
    raise InerterLabError(f"unknown flywheel shape {shape!r}; choose one of {', '.join(SHAPES)}")


def flywheel(
    shape: str,
    radius: float,
    mass: float | None = None,
    inner_radius: float | None = None,
    thickness: float | None = None,
    material_density: float | None = None,
) -> Flywheel:
    """A flywheel from its shape and either its mass or its thickness and material density.

    Thin ring ``J = m r**2`` (Eq. (6)), solid disc ``J = 1/2 m r**2``, annulus
    ``J = 1/2 m (r**2 + ri**2)``. Given ``thickness`` and ``material_density`` instead of ``mass``,
    the mass is ``rho pi (r**2 - ri**2) t`` (disc: ``ri = 0``).

    Parameters
    ----------
    shape : str
        ``"ring"``, ``"disc"`` or ``"annulus"``.
    radius : float
        Outer radius r [m].
    mass : float, optional
        Gravitational mass m [kg]; give either this or ``thickness`` and ``material_density``.
    inner_radius : float, optional
        Inner radius ri [m], annulus only; must be below ``radius``.
    thickness : float, optional
        Axial thickness t [m], with ``material_density``.
    material_density : float, optional
        Density of the flywheel material [kg/m3], with ``thickness``.

    Returns
    -------
    Flywheel
        Shape, mass [kg], radii [m] and moment of inertia [kg*m2].
    """
    if shape not in SHAPES:
        raise InerterLabError(f"unknown flywheel shape {shape!r}; choose one of {', '.join(SHAPES)}")
    r = require_positive(radius, "flywheel radius", "m")
    ri = 0.0
    if shape == "annulus":
        if inner_radius is None:
            raise InerterLabError("an annulus flywheel needs an inner radius [m] below its radius")
        ri = require_positive(inner_radius, "flywheel inner radius", "m")
        if ri >= r:
            raise InerterLabError(
                f"flywheel inner radius {ri:g} m must be smaller than its radius {r:g} m; "
                "lower the inner radius or choose shape 'disc'"
            )
    elif shape == "ring":
        ri = r
    by_density = thickness is not None or material_density is not None
    if by_density and mass is not None:
        raise InerterLabError(
            "give the flywheel either its mass or its thickness and material density, not both"
        )
    if by_density:
        if shape == "ring":
            raise InerterLabError(
                "a thin ring has no cross-section to take a density over; "
                "use shape 'annulus' with an inner radius, or give the mass"
            )
        if thickness is None or material_density is None:
            raise InerterLabError("a flywheel mass from density needs both thickness [m] and material density [kg/m3]")
        t = require_positive(thickness, "flywheel thickness", "m")
        rho = require_positive(material_density, "flywheel material density", "kg/m3")
        m = rho * math.pi * (r**2 - ri**2) * t
    else:
        if mass is None:
            raise InerterLabError("a flywheel needs its mass [kg], or thickness [m] and material density [kg/m3]")
        m = require_positive(mass, "flywheel mass", "kg")
    inertia = inertia_factor(shape, ri / r) * m * r**2
    return Flywheel(shape=shape, mass=m, radius=r, inner_radius=ri, inertia=inertia)
