"""From a device type and its geometry to a design: inertance, mass, amplification, speed, energy."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from core.defaults import DEFAULTS
from core.devices.energy import MovingPart, energy_inertance, require_nonnegative, require_positive
from core.devices.registry import DEVICES, DeviceType
from core.errors import InerterLabError

RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)

_LINEAR_NOTE = (
    "Linear terminals: usable as the S2 inerter m_i between body and wheel "
    "(ideal transmission: no friction, backlash or elasticity)."
)
_ROTARY_NOTE = (
    "Rotary terminals: a rotational inertance [kg·m²]. To serve as the S2 inerter between body and "
    "wheel it needs a linear-to-rotary stage, e.g. a screw of lead p gives b = b_rot (2π/p)² [kg] "
    "(rotary_to_linear)."
)
_LEVER_NOTE = (
    "The paper's Eq. (3)-(4) print m_i = (b/a) m; a block at arm b moves b/a times as fast as the "
    "terminal at arm a and the lever multiplies its inertial force by b/a again, so the energy "
    "principle gives (b/a)² m. The two agree only for b = a."
)


@dataclass(frozen=True)
class DeviceDesign:
    """One designed two-terminal mass.

    Attributes
    ----------
    device : str
        Device id (key of ``DEVICES``).
    name : str
        Name from the Tab. 1 columns.
    number : int
        Row of Tab. 1.
    rotary : bool
        True for rotary terminals (rows 5-8).
    inertance : float
        Inertance b [kg], or rotational inertance [kg·m²] when ``rotary``.
    gravitational_mass : float
        Gravitational mass of the moving parts: mass core plus the extras given [kg].
    amplification : float or None
        ``inertance / gravitational_mass`` [-] for linear terminals; None for rotary ones,
        where the ratio has units (see ``equivalent_radius``).
    equivalent_radius : float or None
        Rotary only: ``sqrt(b / m)`` [m], the radius of a thin ring of the same mass giving the same
        rotational inertance directly.
    velocity : float
        Relative terminal velocity of the figures below [m/s], or [rad/s] when ``rotary``.
    flywheel_speed_rpm : float or None
        Flywheel speed at ``velocity`` [rpm]; None without a flywheel.
    core_speed : float or None
        Speed of a translating mass core (block, fluid) at ``velocity`` [m/s]; None for a flywheel.
    kinetic_energy : float
        Stored kinetic energy at ``velocity``, ``b v² / 2`` [J].
    usable_as_s2_inerter : bool
        Whether it can serve directly as the S2 inerter (linear terminals).
    note : str
        What the terminals mean for S2: linear ones serve directly, rotary ones need a
        linear-to-rotary stage (:func:`rotary_to_linear`).
    equation : str or None
        The paper's equation for this device.
    paper_inertance : float or None
        The paper's formula value where it differs from the energy principle (lever, Eq. (3)) [kg].
    paper_note : str or None
        Why ``paper_inertance`` differs from ``inertance``; None where the paper's formula agrees.
    parts : tuple of MovingPart
        The moving parts whose kinetic energy makes the inertance.
    params : tuple of (str, value)
        The parameters used (defaults filled in; None where a parameter does not apply).
    """

    device: str
    name: str
    number: int
    rotary: bool
    inertance: float
    gravitational_mass: float
    amplification: float | None
    equivalent_radius: float | None
    velocity: float
    flywheel_speed_rpm: float | None
    core_speed: float | None
    kinetic_energy: float
    usable_as_s2_inerter: bool
    note: str
    equation: str | None
    paper_inertance: float | None
    paper_note: str | None
    parts: tuple[MovingPart, ...]
    params: tuple[tuple[str, Any], ...]

    def to_dict(self) -> dict:
        """JSON-ready output; keys carry SI units (``inertance_kg`` or ``inertance_kgm2``)."""
        inertance_key = "inertance_kgm2" if self.rotary else "inertance_kg"
        velocity_key = "angular_velocity_rad_s" if self.rotary else "velocity_m_s"
        return {
            "device": self.device,
            "name": self.name,
            "tab1_row": self.number,
            "terminal_motion": "rotary" if self.rotary else "rectilinear",
            inertance_key: self.inertance,
            "gravitational_mass_kg": self.gravitational_mass,
            "amplification": self.amplification,
            "equivalent_radius_m": self.equivalent_radius,
            velocity_key: self.velocity,
            "flywheel_speed_rpm": self.flywheel_speed_rpm,
            "core_speed_m_s": self.core_speed,
            "kinetic_energy_j": self.kinetic_energy,
            "usable_as_s2_inerter": self.usable_as_s2_inerter,
            "note": self.note,
            "equation": self.equation,
            "paper_inertance_kg": self.paper_inertance,
            "paper_note": self.paper_note,
            "parts": [part.to_dict() for part in self.parts],
            "params": dict(self.params),
        }


def device_type(device: str) -> DeviceType:
    """The registry entry for ``device``, or an InerterLabError listing the known ids."""
    try:
        return DEVICES[device]
    except (KeyError, TypeError):  # TypeError: an unhashable id (a list from a JSON document)
        raise InerterLabError(
            f"unknown device {device!r}; choose one of {', '.join(DEVICES)}"
        ) from None


def resolve_params(
    device: str, params: Mapping[str, Any] | None = None, strict: bool = False
) -> dict[str, Any]:
    """Defaults filled in, choices checked, numbers validated; parameters that do not apply are None.

    Parameters
    ----------
    device : str
        Device id.
    params : mapping, optional
        Parameter values by name (SI units, see ``DEVICES[device].params``); missing ones take defaults.
    strict : bool
        Refuse a given parameter that does not apply under the chosen options (the CLI sets this,
        so ``--inner-radius`` with ``--shape disc`` is an error, not silently ignored).

    Returns
    -------
    dict
        Every parameter of the device: floats, choice strings, or None where not applicable.

    Raises
    ------
    InerterLabError
        An unknown parameter or choice, a value that is not a finite number, or one outside its
        Param's physical range (``field`` names it).
    """
    kind = device_type(device)
    given = dict(params or {})
    names = [p.name for p in kind.params]
    unknown = sorted(set(given) - set(names))
    if unknown:
        raise InerterLabError(
            f"unknown parameter {unknown[0]!r} for device {device!r}; known: {', '.join(names)}"
        )
    values = {**kind.defaults(), **{k: v for k, v in given.items() if v is not None}}
    for p in kind.params:
        if p.is_choice and values[p.name] not in p.choices:
            raise InerterLabError(
                f"{p.label} must be one of {', '.join(p.choices)}, got {values[p.name]!r}"
            )
    resolved: dict[str, Any] = {}
    for p in kind.params:
        if not p.applies(values):
            if strict and given.get(p.name) is not None:
                condition = " and ".join(f"{k} {'/'.join(v)}" for k, v in p.active_when)
                raise InerterLabError(f"{p.name} applies only with {condition}; drop it or change that option")
            resolved[p.name] = None
        elif p.is_choice:
            resolved[p.name] = values[p.name]
        else:
            require = require_positive if p.positive else require_nonnegative
            # Then the table's physical range: a 1e300 kg flywheel was designed and called usable.
            resolved[p.name] = p.check(require(values[p.name], p.label, p.unit))
    return resolved


def design(
    device: str,
    params: Mapping[str, Any] | None = None,
    velocity: float | None = None,
    strict: bool = False,
) -> DeviceDesign:
    """Design one two-terminal mass of Tab. 1 from its geometry by the energy principle.

    Parameters
    ----------
    device : str
        Device id, one of ``DEVICES`` (``"lever"``, ``"hydraulic"``, ``"ballscrew"``, ...).
    params : mapping, optional
        Geometry by parameter name [SI units]; missing ones take their defaults.
    velocity : float, optional
        Relative terminal velocity for speed and energy [m/s], or [rad/s] for rotary terminals.
        Default: the paper's rig speed ``DEFAULTS['device.rig_velocity']`` (0.123 m/s, Section 3),
        or ``DEFAULTS['device.rig_angular_velocity']`` for rotary terminals.
    strict : bool
        Refuse given parameters that do not apply (see :func:`resolve_params`).

    Returns
    -------
    DeviceDesign
        Inertance [kg or kg·m²], gravitational mass [kg], amplification, flywheel speed [rpm],
        kinetic energy [J] and notes.
    """
    kind = device_type(device)
    resolved = resolve_params(device, params, strict=strict)
    if velocity is None:
        velocity = DEFAULTS["device.rig_angular_velocity" if kind.rotary else "device.rig_velocity"]
    v = require_nonnegative(velocity, "relative velocity", "rad/s" if kind.rotary else "m/s")
    try:
        parts = kind.parts(resolved)
        b = energy_inertance(parts)
        mass = math.fsum(part.mass for part in parts)
        energy = 0.5 * b * v * v
    except (OverflowError, ZeroDivisionError):
        b = mass = energy = math.inf
    # Every dimension is > 0, so a zero mass or inertance is an underflow, as inf is an overflow.
    if not all(math.isfinite(x) for x in (b, mass, energy)) or mass <= 0 or b <= 0:
        raise InerterLabError(f"the {kind.name} cannot be computed with these values (a result over- or "
                              "underflows floating point); use dimensions and speeds nearer a real device's")
    wheels = [part for part in parts if part.role == "flywheel"]
    cores = [part for part in parts if part.role == "core"]
    paper = kind.paper_inertance(resolved) if kind.paper_inertance else None
    return DeviceDesign(
        device=kind.id,
        name=kind.name,
        number=kind.number,
        rotary=kind.rotary,
        inertance=b,
        gravitational_mass=mass,
        amplification=None if kind.rotary else b / mass,
        equivalent_radius=math.sqrt(b / mass) if kind.rotary else None,
        velocity=v,
        flywheel_speed_rpm=wheels[0].spin_ratio * v * RPM_PER_RAD_S if wheels else None,
        core_speed=cores[0].speed_ratio * v if cores else None,
        kinetic_energy=energy,
        usable_as_s2_inerter=not kind.rotary,
        note=_ROTARY_NOTE if kind.rotary else _LINEAR_NOTE,
        equation=kind.equation,
        paper_inertance=paper,
        paper_note=_LEVER_NOTE if paper is not None else None,
        parts=parts,
        params=tuple(resolved.items()),
    )


def rotary_to_linear(inertance_kgm2: float, pitch: float) -> float:
    """Linear inertance of a rotary device driven through a screw of lead ``pitch``.

    ``b = b_rot (2 pi / p)**2``, the conversion a rotary device of Tab. 1 (rows 5-8) needs to serve
    as the S2 inerter (compare Eq. (5)).

    Parameters
    ----------
    inertance_kgm2 : float
        Rotational inertance [kg·m²].
    pitch : float
        Lead of the converting screw [m].

    Returns
    -------
    float
        Inertance [kg].
    """
    b_rot = require_nonnegative(inertance_kgm2, "rotational inertance", "kg·m²")
    p = require_positive(pitch, "screw pitch", "m")
    return b_rot * (2.0 * math.pi / p) ** 2
