"""What the device designer shows: typed text to parameters, a design to the strings of its panel.

Pure Python over ``core``: no dash, no plotly. ``pages/devices.py`` reads its inputs, calls
``core.devices.design`` and hands the result to :func:`design_view`; the figure is in
``pages/_devices_figures.py``; the tests call these directly. Numbers are written by ``pages._format``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from core.defaults import DEFAULTS, DEVICE_PARAMS
from core.devices import DeviceDesign, DeviceType, Param, rotary_to_linear
from core.errors import InerterLabError
from pages import _explorer_model as explorer_model
from pages import _format as fmt
from pages._typed import parse_typed

#: The inertance each device type's parts add up to (docs/devices.md), for the schematic's caption.
FORMULAS: Mapping[str, str] = {
    "lever": "m_i = (b/a)² m + J_bar/a²",
    "hydraulic": "m_i = ρ l A₁²/A₂",
    "ballscrew": "m_i = J (2π/p)², Eq. (5); ring J = m r², Eq. (6)",
    "rackpinion": "m_i = J n²/r_p² + J_pinion/r_p²",
    "rotary_screw": "b_rot = m (p/2π)² + J_screw",
    "rotary_gearrack": "b_rot = m r_g² + J_gear",
    "rotary_gear": "b_rot = J n²",
    "rotary_hydraulic": "b_rot = ρ l (D/2π)²/A + J_gears",
}

#: How the radio buttons of a choice parameter read.
CHOICE_LABELS: Mapping[str, str] = {
    "ring": "thin ring",
    "disc": "solid disc",
    "annulus": "annulus",
    "mass": "its mass m",
    "density": "thickness × density",
}

#: Linear devices take the relative velocity in mm/s (the paper's rig: 123 mm/s), rotary ones in rad/s.
VELOCITY_MM_S: float = 1e3 * DEFAULTS["device.rig_velocity"]
ANGULAR_VELOCITY_RAD_S: float = DEFAULTS["device.rig_angular_velocity"]
#: Lead of the screw that turns a rotary device (Tab. 1 rows 5-8) into a linear inerter [m]:
#: the ball screw's default, so a converted device is comparable with row 3.
CONVERSION_PITCH: float = DEVICE_PARAMS["ballscrew.pitch"][0]

def number_params(kind: DeviceType) -> tuple[Param, ...]:
    """The numeric parameters in display order (the order of the page's text boxes)."""
    return tuple(p for p in kind.params if not p.is_choice)


def choice_params(kind: DeviceType) -> tuple[Param, ...]:
    """The choice parameters in display order (the order of the page's radio items)."""
    return tuple(p for p in kind.params if p.is_choice)


def choice_values(kind: DeviceType, values: Sequence[object]) -> dict[str, object]:
    """The choices keyed by name, from the radio items' values in :func:`choice_params` order."""
    return {p.name: v for p, v in zip(choice_params(kind), values)}


def visible(kind: DeviceType, choices: Mapping[str, object]) -> dict[str, bool]:
    """Whether each parameter's row is shown under ``choices`` (a hidden row keeps its text)."""
    return {p.name: p.applies(choices) for p in kind.params}


def parse_number(text: object, label: str, unit: str, positive: bool) -> float:
    """A typed value as a float, or InerterLabError naming the box and what to type.

    Parameters
    ----------
    text : str or float or None
        What the user typed (or a slider's number).
    label, unit : str
        The box's label and unit, for the message.
    positive : bool
        True: the value must be > 0 (a dimension); False: >= 0 (an optional extra).
    """
    return parse_typed(text, f"{label} [{unit}]", positive)


def parse_geometry(
    kind: DeviceType, texts: Sequence[object], choices: Mapping[str, object]
) -> tuple[dict[str, object], dict[str, str]]:
    """The design parameters from the text boxes and choices; and one message per bad box.

    Parameters
    ----------
    kind : DeviceType
        The device type.
    texts : sequence
        The text boxes' values in :func:`number_params` order.
    choices : mapping
        The choice parameters' values by name.

    Returns
    -------
    params : dict
        Choices and the numbers of the parameters that apply [SI units], for ``core.devices.design``.
    problems : dict
        Parameter name to message, for each applying box that does not hold a valid number.
    """
    params: dict[str, object] = dict(choices)
    problems: dict[str, str] = {}
    for p, text in zip(number_params(kind), texts):
        if not p.applies(choices):
            continue  # hidden: its text waits for the choice that brings it back
        try:
            params[p.name] = parse_number(text, p.label, p.unit, p.positive)
        except InerterLabError as exc:
            problems[p.name] = str(exc)
    return params, problems


def parse_velocity(kind: DeviceType, velocity_mm_s: object, angular_velocity: object) -> float:
    """The relative velocity for ``core.devices.design``: [m/s] from mm/s, or [rad/s] for rotary ones."""
    if kind.rotary:
        return parse_number(angular_velocity, "Relative angular speed ω", "rad/s", positive=False)
    return 1e-3 * parse_number(velocity_mm_s, "Relative velocity v", "mm/s", positive=False)


@dataclass(frozen=True)
class Explorer:
    """What the "Use as m_i in the explorer" button does.

    Attributes
    ----------
    inertance : float or None
        The m_i it carries [kg]; None when the button is disabled.
    href : str or None
        ``/explorer?...&b=...``: the explorer's last parameters with this m_i.
    reason : str
        What the button carries, or why it is disabled.
    """

    inertance: float | None
    href: str | None
    reason: str


def explorer_link(result: DeviceDesign, conversion_pitch: object,
                  explorer_values: Mapping[str, float] | None = None) -> Explorer:
    """The explorer link for ``result``: its inertance as the S2 m_i (the explorer's query ``b``).

    Parameters
    ----------
    result : DeviceDesign
        The current design.
    conversion_pitch : str or float
        Lead of the screw a rotary device is driven through [m] (:func:`core.devices.rotary_to_linear`).
    explorer_values : mapping, optional
        The explorer's last good parameters (the app store's ``"explorer"``); defaults otherwise.
    """
    if result.rotary:
        try:
            lead = parse_number(conversion_pitch, "Conversion screw lead p", "m", positive=True)
        except InerterLabError as exc:
            return Explorer(None, None, f"Rotary terminals need a conversion screw: {exc}.")
        b = rotary_to_linear(result.inertance, lead)
        reason = (f"Through a screw of lead {fmt.quantity(1e3 * lead, 'mm')}: "
                  f"m_i = b_rot (2π/p)² = {fmt.quantity(b, 'kg')}.")
    else:
        b = result.inertance
        reason = f"Carries m_i = {fmt.quantity(b, 'kg')} to the explorer's S2."
    values = {**explorer_model.default_values(), **(explorer_values or {}), "b": float(fmt.typed(b))}
    return Explorer(b, "/explorer" + explorer_model.to_query(values), reason)


@dataclass(frozen=True)
class DesignView:
    """Everything the results panel shows for one good design (strings ready for the page)."""

    inertance: str
    inertance_hint: str
    gravitational_mass: str
    amplification: str
    amplification_hint: str
    speed: str
    speed_hint: str
    kinetic_energy: str
    kinetic_energy_hint: str
    s2_usable: bool
    s2_title: str
    note: str
    paper: str | None
    explorer: Explorer


def _velocity_text(result: DeviceDesign) -> str:
    if result.rotary:
        return f"at ω = {fmt.quantity(result.velocity, 'rad/s')}"
    return f"at v = {fmt.quantity(1e3 * result.velocity, 'mm/s')}"


def design_view(result: DeviceDesign, conversion_pitch: object = CONVERSION_PITCH,
                explorer_values: Mapping[str, float] | None = None) -> DesignView:
    """The results panel for ``result``: formatted numbers, the S2 verdict, the explorer link.

    Parameters
    ----------
    result : DeviceDesign
        From ``core.devices.design``.
    conversion_pitch : str or float
        Lead of a rotary device's conversion screw [m].
    explorer_values : mapping, optional
        The explorer's last good parameters.
    """
    unit = "kg·m²" if result.rotary else "kg"
    at = _velocity_text(result)
    if result.rotary:
        amplification = fmt.quantity(result.equivalent_radius * 1e3, "mm")
        amplification_hint = "b/m has units here: √(b/m), the radius of a ring of equal mass"
    else:
        amplification = fmt.quantity(result.amplification, "×")
        amplification_hint = "inertial over gravitational mass"
    if result.flywheel_speed_rpm is not None:
        speed, speed_hint = fmt.quantity(result.flywheel_speed_rpm, "rpm"), f"flywheel {at}"
    else:
        speed, speed_hint = fmt.quantity(result.core_speed, "m/s"), f"mass core (no flywheel) {at}"
    paper = None
    if result.paper_inertance is not None:
        paper = (f"Eq. (3) gives (b/a) m = {fmt.quantity(result.paper_inertance, 'kg')}, the energy principle "
                 f"(b/a)² m = {fmt.quantity(result.inertance, 'kg')} (a, b: the lever arms). {result.paper_note}")
    return DesignView(
        inertance=fmt.quantity(result.inertance, unit),
        inertance_hint=("rotational inertance (rotary terminals)" if result.rotary
                        else f"m_i; Eq. (3) prints {fmt.quantity(result.paper_inertance, 'kg')}" if paper
                        else "inertial mass m_i"),
        gravitational_mass=fmt.quantity(result.gravitational_mass, "kg"),
        amplification=amplification,
        amplification_hint=amplification_hint,
        speed=speed,
        speed_hint=speed_hint,
        kinetic_energy=fmt.quantity(result.kinetic_energy, "J"),
        kinetic_energy_hint=f"½ b v² {at}",
        s2_usable=result.usable_as_s2_inerter,
        s2_title=("Usable as the S2 inerter" if result.usable_as_s2_inerter
                  else "Not directly usable as the S2 inerter"),
        note=result.note,
        paper=paper,
        explorer=explorer_link(result, conversion_pitch, explorer_values),
    )
