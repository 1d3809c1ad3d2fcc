"""The eight two-terminal masses of Tab. 1: parameters with units and ranges, and their moving parts.

Each device type lists its geometry as :class:`Param` records (name, label, unit, bounds, default,
slider range, when it applies), so a page can build its inputs without knowing the device, and a
``parts`` function that turns a resolved parameter dict into the :class:`MovingPart` records whose
kinetic energy defines the inertance (:func:`core.devices.energy.energy_inertance`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from core.defaults import DEVICE_PARAMS
from core.params import Param
from core.devices.energy import MovingPart
from core.devices.flywheel import MASS_SOURCES, SHAPES, flywheel

#: Parameter values after defaults are filled in; a parameter that does not apply is None.
Params = Mapping[str, Any]

TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class DeviceType:
    """One row of Tab. 1.

    Attributes
    ----------
    id : str
        Short key (``"lever"``, ``"ballscrew"``, ...), also the CLI subcommand.
    number : int
        Row number in Tab. 1.
    terminal_motion : str
        ``"rectilinear"`` or ``"rotary"`` (Tab. 1 column 2).
    mass_core : str
        ``"mass block"`` or ``"flywheel"`` (column 3).
    motion_transformation : str
        Column 4, e.g. ``"Rectilinear - rotary"``.
    transmission : str
        Column 5, e.g. ``"Screw"``.
    description : str
        How the parts move, one or two sentences (for a schematic caption).
    params : tuple of Param
        Geometry parameters in display order.
    parts : callable
        ``parts(params) -> tuple[MovingPart, ...]`` for resolved parameters.
    equation : str or None
        The paper's equation for this device, where it gives one.
    paper_inertance : callable or None
        ``paper_inertance(params) -> float``: the paper's formula where it differs from the
        energy principle (the lever, Eq. (3)-(4)).
    """

    id: str
    number: int
    terminal_motion: str
    mass_core: str
    motion_transformation: str
    transmission: str
    description: str
    params: tuple[Param, ...]
    parts: Callable[[Params], tuple[MovingPart, ...]]
    equation: str | None = None
    paper_inertance: Callable[[Params], float] | None = None

    @property
    def name(self) -> str:
        """Name from the Tab. 1 columns, e.g. ``"Screw + flywheel, rectilinear terminals"``."""
        return f"{self.transmission} + {self.mass_core}, {self.terminal_motion} terminals"

    @property
    def rotary(self) -> bool:
        """True when the terminals rotate (rows 5-8): inertance in kg·m²."""
        return self.terminal_motion == "rotary"

    def param(self, name: str) -> Param:
        """The parameter called ``name`` (KeyError if the device has none)."""
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)

    def defaults(self) -> dict[str, float | str]:
        """Every parameter at its default value."""
        return {p.name: p.default for p in self.params}

    def to_dict(self) -> dict:
        """JSON-ready description without the functions."""
        return {
            "id": self.id,
            "number": self.number,
            "name": self.name,
            "terminal_motion": self.terminal_motion,
            "mass_core": self.mass_core,
            "motion_transformation": self.motion_transformation,
            "transmission": self.transmission,
            "description": self.description,
            "equation": self.equation,
            "inertance_unit": "kg·m²" if self.rotary else "kg",
            "params": [p.to_dict() for p in self.params],
        }


#: Decades beyond a device slider's ends that its physical range reaches: no device of the kind is
#: three decades off a real one, and products of values further out leave double precision.
PHYSICAL_DECADES = 3


def _number(key: str, name: str, label: str, unit: str, help: str, **when: tuple[str, ...]) -> Param:
    """A numeric parameter whose default and slider range live in ``DEVICE_PARAMS[key]``."""
    default, lo, hi, step = DEVICE_PARAMS[key]
    positive = lo > 0.0  # ranges starting at 0 belong to optional extras (>= 0)
    return Param(
        name=name,
        label=label,
        unit=unit,
        default=default,
        minimum=lo * 10.0**-PHYSICAL_DECADES if positive else 0.0,
        maximum=hi * 10.0**PHYSICAL_DECADES,
        positive=positive,
        slider=(lo, hi, step),
        active_when=tuple(when.items()),
        help=help,
    )


def _flywheel_params() -> tuple[Param, ...]:
    return (
        Param("shape", "Flywheel shape", "-", "ring", choices=SHAPES,
              help="thin ring J = m r² (Eq. 6), solid disc ½ m r², annulus ½ m (r² + ri²)"),
        Param("mass_from", "Flywheel mass from", "-", "mass", choices=MASS_SOURCES,
              help="give the mass, or compute it from thickness and material density"),
        _number("flywheel.mass", "mass", "Flywheel mass m", "kg", "gravitational mass of the flywheel",
                mass_from=("mass",)),
        _number("flywheel.radius", "radius", "Flywheel radius r", "m", "outer radius"),
        _number("flywheel.inner_radius", "inner_radius", "Inner radius ri", "m",
                "inner radius of an annulus, below r", shape=("annulus",)),
        _number("flywheel.thickness", "thickness", "Thickness t", "m", "axial thickness",
                mass_from=("density",)),
        _number("flywheel.material_density", "material_density", "Material density ρ", "kg/m³",
                "density of the flywheel material (steel 7850)", mass_from=("density",)),
        _number("flywheel.extra_inertia", "extra_inertia", "Extra inertia on flywheel axis", "kg·m²",
                "nut, bearing, screw or shaft spinning with the flywheel"),
        _number("flywheel.extra_mass", "extra_mass", "Extra mass on flywheel axis", "kg",
                "gravitational mass of those parts"),
    )


def _wheel(p: Params) -> tuple[MovingPart, ...]:
    """Flywheel and its co-spinning extras, each with unit spin ratio (scaled by the caller)."""
    fw = flywheel(
        shape=str(p["shape"]),
        radius=p["radius"],
        mass=p["mass"],
        inner_radius=p["inner_radius"],
        thickness=p["thickness"],
        material_density=p["material_density"],
    )
    return (
        MovingPart(f"flywheel ({fw.shape})", mass=fw.mass, inertia=fw.inertia, role="flywheel"),
        MovingPart("parts on the flywheel axis", mass=p["extra_mass"], inertia=p["extra_inertia"],
                   role="extra"),
    )


def _spun(parts: tuple[MovingPart, ...], spin_ratio: float) -> tuple[MovingPart, ...]:
    return tuple(
        MovingPart(q.name, q.mass, q.inertia, q.speed_ratio, spin_ratio, q.role) for q in parts
    )


# --- the eight rows of Tab. 1 -------------------------------------------------------------------

def _lever_parts(p: Params) -> tuple[MovingPart, ...]:
    a, b = p["arm_a"], p["arm_b"]
    return (
        # The block at arm b moves b/a times as fast as the terminal at arm a.
        MovingPart("mass block", mass=p["mass"], speed_ratio=b / a, role="core"),
        # The bar spins at v / a; its inertia about the pivot holds all its kinetic energy.
        MovingPart("lever bar", mass=p["extra_mass"], inertia=p["extra_inertia"],
                   spin_ratio=1.0 / a, role="extra"),
    )


def _lever_paper(p: Params) -> float:
    return p["arm_b"] / p["arm_a"] * p["mass"]


def _hydraulic_parts(p: Params) -> tuple[MovingPart, ...]:
    rho, length = p["density"], p["length"]
    a1, a2 = p["piston_area"], p["channel_area"]
    # Continuity: the slug in the channel runs A1/A2 times as fast as the piston.
    return (MovingPart("fluid slug in channel", mass=rho * length * a2, speed_ratio=a1 / a2, role="core"),)


def _ballscrew_parts(p: Params) -> tuple[MovingPart, ...]:
    # One lead p of travel turns the nut and flywheel once: omega = 2 pi v / p.
    return _spun(_wheel(p), TWO_PI / p["pitch"])


def _rackpinion_parts(p: Params) -> tuple[MovingPart, ...]:
    rp, n = p["pinion_radius"], p["gear_ratio"]
    return _spun(_wheel(p), n / rp) + (
        MovingPart("pinion", inertia=p["pinion_inertia"], spin_ratio=1.0 / rp, role="extra"),
    )


def _rotary_screw_parts(p: Params) -> tuple[MovingPart, ...]:
    # Per radian of relative rotation the nut-block advances p / (2 pi).
    return (
        MovingPart("mass block (nut)", mass=p["mass"], speed_ratio=p["pitch"] / TWO_PI, role="core"),
        MovingPart("screw", inertia=p["extra_inertia"], spin_ratio=1.0, role="extra"),
    )


def _rotary_gearrack_parts(p: Params) -> tuple[MovingPart, ...]:
    return (
        MovingPart("mass block (rack)", mass=p["mass"], speed_ratio=p["gear_radius"], role="core"),
        MovingPart("gear", inertia=p["extra_inertia"], spin_ratio=1.0, role="extra"),
    )


def _rotary_gear_parts(p: Params) -> tuple[MovingPart, ...]:
    return _spun(_wheel(p), p["gear_ratio"])


def _rotary_hydraulic_parts(p: Params) -> tuple[MovingPart, ...]:
    rho, length, area = p["density"], p["channel_length"], p["channel_area"]
    per_rad = p["displacement"] / TWO_PI
    return (
        # The pump delivers D omega; the fluid in the helix runs at D omega / A.
        MovingPart("fluid in helical channel", mass=rho * length * area, speed_ratio=per_rad / area, role="core"),
        MovingPart("pump gears", inertia=p["extra_inertia"], spin_ratio=1.0, role="extra"),
    )


def _block_params(device: str, transmission_param: Param, extra_label: str) -> tuple[Param, ...]:
    return (
        _number(f"{device}.mass", "mass", "Block mass m", "kg", "gravitational mass of the mass block"),
        transmission_param,
        _number(f"{device}.extra_inertia", "extra_inertia", extra_label, "kg·m²",
                "inertia of the part turning with the terminals"),
    )


def _build_registry() -> Mapping[str, DeviceType]:
    flywheel_params = _flywheel_params()
    devices = (
        DeviceType(
            "lever", 1, "rectilinear", "mass block", "Rectilinear - Rectilinear", "Lever",
            "A lever pivots on terminal 1; terminal 2 drives it at arm a, the mass block rides at arm b.",
            (
                _number("lever.mass", "mass", "Block mass m", "kg", "gravitational mass of the block"),
                _number("lever.arm_a", "arm_a", "Terminal arm a", "m", "pivot to the terminal-2 joint"),
                _number("lever.arm_b", "arm_b", "Mass arm b", "m", "pivot to the mass block"),
                _number("lever.extra_inertia", "extra_inertia", "Lever bar inertia about pivot", "kg·m²",
                        "the bar's own moment of inertia about the pivot"),
                _number("lever.extra_mass", "extra_mass", "Lever bar mass", "kg", "the bar's gravitational mass"),
            ),
            _lever_parts, equation="Eq. (3)-(4)", paper_inertance=_lever_paper,
        ),
        DeviceType(
            "hydraulic", 2, "rectilinear", "mass block", "Rectilinear - Rectilinear", "Hydraulic",
            "A piston of area A1 pushes fluid through a channel of area A2 and length l; "
            "the fluid slug is the mass block.",
            (
                _number("hydraulic.density", "density", "Fluid density ρ", "kg/m³", "density of the fluid"),
                _number("hydraulic.length", "length", "Channel length l", "m", "length of the channel"),
                _number("hydraulic.piston_area", "piston_area", "Piston area A1", "m²", "effective piston area"),
                _number("hydraulic.channel_area", "channel_area", "Channel area A2", "m²",
                        "cross-section of the channel"),
            ),
            _hydraulic_parts,
        ),
        DeviceType(
            "ballscrew", 3, "rectilinear", "flywheel", "Rectilinear - rotary", "Screw",
            "A ball screw of lead p between the terminals turns a nut carrying the flywheel (Fig. 5).",
            flywheel_params[:2] + (
                _number("ballscrew.pitch", "pitch", "Screw pitch (lead) p", "m", "travel per revolution"),
            ) + flywheel_params[2:],
            _ballscrew_parts, equation="Eq. (5)-(6)",
        ),
        DeviceType(
            "rackpinion", 4, "rectilinear", "flywheel", "Rectilinear - rotary", "Rack-gear",
            "A rack on terminal 2 turns a pinion of radius rp; a gear step-up n drives the flywheel.",
            flywheel_params[:2] + (
                _number("rackpinion.pinion_radius", "pinion_radius", "Pinion pitch radius rp", "m",
                        "pitch radius of the pinion on the rack"),
                _number("rackpinion.gear_ratio", "gear_ratio", "Gear step-up n", "-",
                        "flywheel speed over pinion speed"),
                _number("rackpinion.pinion_inertia", "pinion_inertia", "Pinion inertia", "kg·m²",
                        "inertia of the pinion and its shaft"),
            ) + flywheel_params[2:],
            _rackpinion_parts,
        ),
        DeviceType(
            "rotary_screw", 5, "rotary", "mass block", "Rotary - rectilinear", "Screw",
            "The relative rotation of the terminals turns a screw of lead p; the nut is the mass block.",
            _block_params(
                "rotary_screw",
                _number("rotary_screw.pitch", "pitch", "Screw pitch (lead) p", "m", "travel per revolution"),
                "Screw inertia",
            ),
            _rotary_screw_parts,
        ),
        DeviceType(
            "rotary_gearrack", 6, "rotary", "mass block", "Rotary - rectilinear", "Gear-rack",
            "The relative rotation turns a gear of pitch radius rg driving a rack, the mass block.",
            _block_params(
                "rotary_gearrack",
                _number("rotary_gearrack.gear_radius", "gear_radius", "Gear pitch radius rg", "m",
                        "pitch radius of the gear on the rack"),
                "Gear inertia",
            ),
            _rotary_gearrack_parts,
        ),
        DeviceType(
            "rotary_gear", 7, "rotary", "flywheel", "Rotary - rotary", "Gear",
            "A gear train of step-up n between the rotary terminals spins the flywheel.",
            flywheel_params[:2] + (
                _number("rotary_gear.gear_ratio", "gear_ratio", "Gear step-up n", "-",
                        "flywheel speed over relative terminal speed"),
            ) + flywheel_params[2:],
            _rotary_gear_parts,
        ),
        DeviceType(
            "rotary_hydraulic", 8, "rotary", "flywheel", "Rotary - rotary", "Hydraulic",
            "A gear pump of displacement D driven by the relative rotation circulates fluid through a "
            "helical channel; the spinning fluid is the flywheel.",
            (
                _number("rotary_hydraulic.density", "density", "Fluid density ρ", "kg/m³", "density of the fluid"),
                _number("rotary_hydraulic.channel_length", "channel_length", "Channel length l", "m",
                        "developed length of the helical channel"),
                _number("rotary_hydraulic.channel_area", "channel_area", "Channel area A", "m²",
                        "cross-section of the channel"),
                _number("rotary_hydraulic.displacement", "displacement", "Pump displacement D", "m³/rev",
                        "volume delivered per revolution"),
                _number("rotary_hydraulic.extra_inertia", "extra_inertia", "Pump gear inertia", "kg·m²",
                        "inertia of the pump gears"),
            ),
            _rotary_hydraulic_parts,
        ),
    )
    return MappingProxyType({d.id: d for d in devices})


#: The eight device types of Tab. 1 keyed by id, in table order.
DEVICES: Mapping[str, DeviceType] = _build_registry()
