"""Two-terminal masses of Tab. 1: from geometry to inertance by the kinetic-energy principle.

``design("ballscrew", {"mass": 0.219, "radius": 0.029, "pitch": 0.016})`` returns a
:class:`DeviceDesign`; ``DEVICES`` lists the eight device types with their parameters, units and
slider ranges; ``prototype_pitch`` gives the (r, p) of the paper's 28.5 kg prototype (Fig. 5b).
"""

from core.devices.design import DeviceDesign, design, device_type, resolve_params, rotary_to_linear
from core.devices.energy import MovingPart, energy_inertance
from core.devices.flywheel import MASS_SOURCES, SHAPES, Flywheel, flywheel, inertia_factor
from core.devices.prototype import PitchCurve, prototype_pitch, prototype_ratio
from core.devices.registry import DEVICES, DeviceType, Param

__all__ = [
    "DEVICES",
    "MASS_SOURCES",
    "SHAPES",
    "DeviceDesign",
    "DeviceType",
    "Flywheel",
    "MovingPart",
    "Param",
    "PitchCurve",
    "design",
    "device_type",
    "energy_inertance",
    "flywheel",
    "inertia_factor",
    "prototype_pitch",
    "prototype_ratio",
    "resolve_params",
    "rotary_to_linear",
]
