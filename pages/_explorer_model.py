"""What the explorer shows, computed from its parameters: the typed helper its callbacks hand work to.

Pure Python over ``core``: no dash, no plotly, so tests and the benchmark call it directly. The
explorer compares S1 (damping ``c1``) with S2 (damping ``c2`` and inertance ``b``) on one vehicle, as
Tab. 2 does: each layout has its own damping.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from urllib.parse import urlencode

import numpy as np

from core import defaults
from core.defaults import DEFAULTS, PAPER_TABLE2
from core.errors import InerterLabError
from core.improvement import improvement_pct
from core.optimise.paper import optimise
from core.params import Param, table
from core.quarter_car.model import VEHICLE_PARAMS, quarter_car_polynomials
from core.rational.response import BAND_PARAMS, Peak, band_peak, check_band, frequency_response, with_frequencies
from core.ride import MEASURE_LABELS, MEASURE_UNITS, MEASURES, quarter_car_measures
from core.road.spectrum import ROAD_PARAMS, Road, road_from
from pages import _format as fmt
from pages._typed import parse_typed


def _explorer_params() -> Mapping[str, Param]:
    # S1 and S2 each have their own damping (as in Tab. 2), both the quarter car's 'c'; S2's m_i is 'b'.
    car, band = VEHICLE_PARAMS, BAND_PARAMS
    return table((
        car["k2"],
        replace(car["c"], name="c1", label="c of S1 (damper only)", help="the damping of S1"),
        replace(car["c"], name="c2", label="c of S2 (with m_i)", default=DEFAULTS["s2.c"], help="the damping of S2"),
        replace(car["b"], label="m_i inertial mass of S2", default=DEFAULTS["s2.b"]),
        car["m1"], car["m2"], car["k1"],
        band["fmin"], band["fmax"],
    ))


#: The explorer's parameters in display order, from the quarter car's and the band's tables; the
#: query string uses the same names, SI units.
PARAMS: Mapping[str, Param] = _explorer_params()
NAMES: tuple[str, ...] = tuple(PARAMS)

#: Points of each curve (the issue's 2 x 2,000).
N_POINTS: int = int(DEFAULTS["response.n"])


def default_values() -> dict[str, float]:
    """Every explorer parameter at the paper's Tab. 2 row 1 values."""
    return {name: float(p.default) for name, p in PARAMS.items()}


def preset(row: int) -> dict[str, float]:
    """Explorer parameters of Tab. 2 row ``row`` (1-6) on the paper's vehicle and band.

    Parameters
    ----------
    row : int
        Row number as printed, 1 to 6.
    """
    if not 1 <= row <= len(PAPER_TABLE2):
        raise InerterLabError(f"Tab. 2 has rows 1-{len(PAPER_TABLE2)}, got {row}")
    printed = PAPER_TABLE2[row - 1]
    fmin, fmax = defaults.band()
    return {**default_values(), **defaults.vehicle(), "k2": printed["k2"], "c1": printed["c1"],
            "c2": printed["c2"], "b": printed["b2"], "fmin": fmin, "fmax": fmax}


def parse_value(name: str, text: object) -> float:
    """A typed value of parameter ``name`` as a float, or InerterLabError naming the problem.

    The value must lie in the parameter's physical range (``PARAMS[name].range_text``): outside it
    the polynomials' coefficients span more than double precision resolves.

    Parameters
    ----------
    name : str
        Parameter name (``"k2"``, ``"c1"``, ...).
    text : str or float or None
        What the user typed (or a slider's number).
    """
    param = PARAMS[name]
    value = parse_typed(text, f"{name} ({param.help}, {param.unit})", param.positive)
    return param.check(value)


def parse_values(texts: Mapping[str, object]) -> tuple[dict[str, float], list[str]]:
    """Parse every parameter; returns the good values and one message per bad one.

    A missing name takes its default. The band is checked as a pair (fmin < fmax).
    """
    values: dict[str, float] = {}
    errors: list[str] = []
    for name, param in PARAMS.items():
        try:
            values[name] = parse_value(name, texts.get(name, param.default))
        except InerterLabError as exc:
            errors.append(str(exc))
    if "fmin" in values and "fmax" in values:
        try:
            check_band(values["fmin"], values["fmax"])
        except InerterLabError as exc:
            errors.append(str(exc))
    return values, errors


def from_query(query: Mapping[str, object]) -> tuple[dict[str, float], list[str]]:
    """Explorer parameters from a URL query (``layout(**query)``): defaults, then ``preset``, then names.

    Bad values fall back to the default and are reported, so a mistyped link still opens.
    """
    base = default_values()
    errors: list[str] = []
    if "preset" in query:
        try:
            base = preset(int(str(query["preset"])))
        except (ValueError, InerterLabError):
            errors.append(f"preset must be a Tab. 2 row 1-{len(PAPER_TABLE2)}, got {query['preset']!r}")
    texts = {name: query.get(name, base[name]) for name in NAMES}
    values, problems = parse_values(texts)
    values = {name: values.get(name, base[name]) for name in NAMES}
    if problems:
        errors.extend(f"link: {p}; the default is used" for p in problems)
        if not values["fmin"] < values["fmax"]:
            values["fmin"], values["fmax"] = base["fmin"], base["fmax"]
    return values, errors


def to_query(values: Mapping[str, float], ride: Mapping[str, object] | None = None) -> str:
    """The query string (with ``?``) that reproduces ``values`` (and ``ride``, unless it is J's)."""
    query = {name: fmt.typed(values[name]) for name in NAMES}
    if ride and ride["measure"] != "J":
        query.update(measure=ride["measure"], speed=fmt.typed(ride["speed"]))
        if ride["road"]:
            query["road"] = ride["road"]
    return "?" + urlencode(query)


# --------------------------------------------------------------------------- the measure J


#: What the explorer shows and optimises: the paper's band peak J (Eq. 21, the default) or one of
#: the ride measures of ``core.ride`` under a random road (Smith & Wang's names).
MEASURE_CHOICES: tuple[str, ...] = ("J", *MEASURES)

#: The ride settings a page starts from: J, and for a ride measure Smith & Wang's road (no class:
#: kappa 5e-7 m^3/cycle) at their 25 m/s, as the CLI's ``ride`` defaults.
RIDE_DEFAULTS: Mapping[str, object] = {"measure": "J", "road": "", "speed": float(ROAD_PARAMS["speed"].default)}


def measure_label(measure: str) -> str:
    """``"band peak of the DMF"`` or the ride measure's name (``"RMS body acceleration"``)."""
    return "band peak of the DMF" if measure == "J" else MEASURE_LABELS[measure]


def measure_unit(measure: str) -> str:
    """``"-"`` for J, else the ride measure's unit (``"m/s²"``, ``"N"``, ``"m"``)."""
    return "-" if measure == "J" else MEASURE_UNITS[measure]


def parse_ride(measure: object, road: object, speed: object) -> tuple[dict, list[str]]:
    """The measure, road class (``""`` for Smith & Wang's kappa) and speed [m/s], and what is wrong.

    A bad entry falls back to :data:`RIDE_DEFAULTS` and is reported (each message names the field);
    None (a control without a value) is the default.
    """
    problems = []
    ride = dict(RIDE_DEFAULTS)
    measure = RIDE_DEFAULTS["measure"] if measure is None else measure
    speed = RIDE_DEFAULTS["speed"] if speed is None else speed
    if measure in MEASURE_CHOICES:
        ride["measure"] = measure
    else:
        problems.append(f"measure must be one of {', '.join(MEASURE_CHOICES)}, got {measure!r}")
    if road not in (None, ""):
        try:
            ride["road"] = str(ROAD_PARAMS["road"].check(str(road).strip().upper()))
        except InerterLabError as exc:
            problems.append(str(exc))
    param = ROAD_PARAMS["speed"]
    try:
        ride["speed"] = param.check(parse_typed(speed, f"speed ({param.help}, {param.unit})", param.positive))
    except InerterLabError as exc:
        problems.append(str(exc))
    return ride, problems


def ride_from_query(query: Mapping[str, object]) -> tuple[dict, list[str]]:
    """The ride settings of a URL query (``measure``, ``road``, ``speed``); bad ones say so."""
    ride, problems = parse_ride(query.get("measure", "J"), query.get("road", ""),
                                query.get("speed", RIDE_DEFAULTS["speed"]))
    return ride, [f"link: {p}; the default is used" for p in problems]


def road_of(ride: Mapping[str, object]) -> Road:
    """The random road of ride settings: an ISO 8608 class's mean, or Smith & Wang's kappa."""
    return road_from(ride["road"] or None, None, ride["speed"])


def road_text(ride: Mapping[str, object]) -> str:
    """The road in words: ``"ISO 8608 class C at 25 m/s"``."""
    road = road_of(ride)
    where = (f"ISO 8608 class {road.road_class}" if road.road_class
             else f"κ = {fmt.quantity(road.kappa, 'm³/cycle', 2)} (Smith & Wang)")
    return f"{where} at {fmt.quantity(road.speed, 'm/s', 3)}"


@dataclass(frozen=True)
class Comparison:
    """One measure of S1 and S2 on the explorer's vehicle, and how much S2 lowers it.

    Attributes
    ----------
    measure : str
        ``"J"`` (band peak of the DMF [-], Eq. 21) or ``"J1"``, ``"J1w"`` [m/s^2], ``"J3"`` [N], ``"J5"`` [m].
    s1, s2 : float
        The measure of S1 and of S2; inf when undamped.
    """

    measure: str
    s1: float
    s2: float

    @property
    def improvement_pct(self) -> float | None:
        """(S1 - S2) / S1 [%]; None when either is infinite."""
        return improvement_pct(self.s1, self.s2, self.s1)

    @property
    def improvement_vs_s2_pct(self) -> float | None:
        """(S1 - S2) / S2 [%]."""
        return improvement_pct(self.s1, self.s2, self.s2)


def compare(values: Mapping[str, float], ride: Mapping[str, object], band: ExplorerPeaks | None = None) -> Comparison:
    """S1 against S2 in the chosen measure: the band peaks (``band``, computed when not given) or the
    exact ride measure under the ride's road (``core.ride.quarter_car_measures``, H2 norms)."""
    measure = ride["measure"]
    if measure == "J":
        band = peaks(values) if band is None else band
        return Comparison("J", band.peak1.J, band.peak2.J)
    v, road = values, road_of(ride)
    s1 = quarter_car_measures(v["m1"], v["m2"], v["k1"], v["k2"], v["c1"], 0.0, road).value(measure)
    s2 = quarter_car_measures(v["m1"], v["m2"], v["k1"], v["k2"], v["c2"], v["b"], road).value(measure)
    return Comparison(measure, s1, s2)


@dataclass(frozen=True)
class ExplorerPeaks:
    """The band peaks of S1 and S2 and how much S2 lowers the worst case.

    Attributes
    ----------
    peak1, peak2 : Peak
        Band maxima of S1 and S2 (Eq. 21 before the minimisation over c, m_i).
    """

    peak1: Peak
    peak2: Peak

    @property
    def improvement_pct(self) -> float | None:
        """(J1 - J2) / J1 [%]: how much of S1's peak S2 removes; None when either is unbounded."""
        return improvement_pct(self.peak1.J, self.peak2.J, self.peak1.J)

    @property
    def improvement_vs_j2_pct(self) -> float | None:
        """(J1 - J2) / J2 [%]: how much higher S1's peak is than S2's."""
        return improvement_pct(self.peak1.J, self.peak2.J, self.peak2.J)


@dataclass(frozen=True)
class ExplorerView(ExplorerPeaks):
    """Both suspensions' DMF on one grid and their band peaks.

    Attributes
    ----------
    f_hz : ndarray
        Frequencies [Hz].
    dmf1, dmf2 : ndarray
        DMF of S1 and S2 [-] (Eq. 17, Eq. 20).
    fmin, fmax : float
        The band [Hz].
    """

    f_hz: np.ndarray
    dmf1: np.ndarray
    dmf2: np.ndarray
    fmin: float
    fmax: float




def frequency_axis(fmin: float, fmax: float, log_x: bool, n: int = N_POINTS) -> np.ndarray:
    """The plotting grid [Hz]: even in f, or even in log f (from fmax/1000 when fmin = 0)."""
    if log_x:
        return np.geomspace(max(fmin, fmax * 1e-3), fmax, n)
    return np.linspace(fmin, fmax, n)


def _polynomials(v: Mapping[str, float]):
    """(num, den) of S1 and of S2 for explorer parameters ``v`` (Eq. 17, Eq. 20)."""
    return (quarter_car_polynomials(v["m1"], v["m2"], v["k1"], v["k2"], v["c1"], 0.0),
            quarter_car_polynomials(v["m1"], v["m2"], v["k1"], v["k2"], v["c2"], v["b"]))


def peaks(values: Mapping[str, float]) -> ExplorerPeaks:
    """The exact band peaks of S1 and S2 for explorer parameters ``values`` (no curves).

    What the explorer's server callback computes on a slider move; the browser draws the curves.
    """
    (num1, den1), (num2, den2) = _polynomials(values)
    return ExplorerPeaks(peak1=band_peak(num1, den1, values["fmin"], values["fmax"]),
                         peak2=band_peak(num2, den2, values["fmin"], values["fmax"]))


def explore(values: Mapping[str, float], log_x: bool = False, n: int = N_POINTS) -> ExplorerView:
    """DMF curves and band peaks of S1 and S2 for explorer parameters ``values``.

    Parameters
    ----------
    values : mapping
        ``k2`` [N/m], ``c1``, ``c2`` [N*s/m], ``b`` [kg], ``m1``, ``m2`` [kg], ``k1`` [N/m],
        ``fmin``, ``fmax`` [Hz], already parsed (:func:`parse_values`).
    log_x : bool
        Space the grid evenly in log f.
    n : int
        Points of each curve.
    """
    v = values
    (num1, den1), (num2, den2) = _polynomials(v)
    both = peaks(v)
    # Through the peaks the numbers report: an even grid may step over a narrow resonance.
    f_hz = with_frequencies(frequency_axis(v["fmin"], v["fmax"], log_x, n),
                            [p.f_peak_hz for p in (both.peak1, both.peak2) if not p.unbounded])
    return ExplorerView(
        f_hz=f_hz,
        dmf1=frequency_response(num1, den1, f_hz).dmf,
        dmf2=frequency_response(num2, den2, f_hz).dmf,
        peak1=both.peak1,
        peak2=both.peak2,
        fmin=v["fmin"],
        fmax=v["fmax"],
    )


def optimised_values(values: Mapping[str, float], ride: Mapping[str, object] = RIDE_DEFAULTS) -> dict[str, float]:
    """``values`` with c1 from optimising S1, and c2, b from optimising S2, on the same vehicle and band,
    for the ride's measure (J, or a ride measure under its road)."""
    car = {k: values[k] for k in ("m1", "m2", "k1", "k2")}
    band = {"fmin": values["fmin"], "fmax": values["fmax"]}
    goal = {"objective": ride["measure"], "road": None if ride["measure"] == "J" else road_of(ride)}
    s1 = optimise("S1", **car, **band, **goal)
    s2 = optimise("S2", **car, **band, **goal)
    return {**values, "c1": s1.c, "c2": s2.c, "b": s2.b}


#: The explorer's device panel: a ball screw turning a flywheel (Tab. 1 row 3, Fig. 5).
DEVICE = "ballscrew"
DEVICE_FIELDS = ("mass", "radius", "pitch")
DEVICE_SHAPES = ("ring", "disc")


def device_inertance(shape: str, mass: object, radius: object, pitch: object):
    """The ball-screw flywheel device of the panel, designed by ``core.devices`` (Eq. 5-6).

    Parameters
    ----------
    shape : {"ring", "disc"}
        Flywheel shape.
    mass : float
        Flywheel mass m [kg].
    radius : float
        Flywheel radius r [m].
    pitch : float
        Screw pitch (lead) p [m].

    Returns
    -------
    core.devices.DeviceDesign
        ``inertance`` is m_i [kg].
    """
    from core.devices import design  # the device engine owns the physics

    for what, value in (("flywheel mass [kg]", mass), ("flywheel radius [m]", radius), ("screw pitch [m]", pitch)):
        if value is None or (isinstance(value, str) and not value.strip()):
            raise InerterLabError(f"{what} is empty: type a number")
    return design(DEVICE, {"shape": shape, "mass_from": "mass", "mass": mass, "radius": radius, "pitch": pitch})
