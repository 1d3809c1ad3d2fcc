"""/road, the pure part: the two designs, their runs over one road, the numbers, the animation's data
and the page's URL. Everything numeric is ``core.simulate``'s; nothing here imports dash."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from urllib.parse import urlencode

import numpy as np

from core.errors import InerterLabError
from core.improvement import improvement_pct
from core.presets import load_preset, preset_ids
from core.ride import RidePolynomials, ride_polynomials
from core.road_profiles import ROAD_TEST_PARAMS, RoadTest
from core.simulate import MEASURED, Simulation, simulate
from pages import _format as fmt
from pages._figures import typed_array
from pages._theme import COLOR_S1, COLOR_S2

#: The conventional suspension every design is compared with (Tab. 2 row 1).
BASELINE = "s1"
#: The design shown beside S1 by default: the paper's S2 at Tab. 2 row 1.
DEFAULT_DESIGN = "s2"
#: The road test's parameters the page offers (the time step stays at the table's default).
PAGE_PARAMS = tuple(name for name in ROAD_TEST_PARAMS if name != "dt")
#: Most samples a series sends to the browser (the numbers use every sample of the run).
MAX_POINTS = 1500
#: The ball screw's lead [m/turn] that turns the drawn flywheel: the prototype's 16 mm (Fig. 5).
SCREW_PITCH = 0.016
#: Tallest drawn motion [px] (the vertical scale is chosen so the largest displacement is this).
DRAWN_MOTION_PX = 42.0
#: The speed at which a sine or sweep (defined in time) is drawn passing under the car [m/s].
DRAWN_SPEED = 10.0

MEASURE_LABELS = {"body_acc": "body acceleration", "travel": "suspension travel", "tyre_force": "dynamic tyre force"}
#: How each measured series is shown: unit and the factor from SI.
DISPLAY = {"body_acc": ("m/s²", 1.0), "travel": ("mm", 1e3), "tyre_force": ("N", 1.0)}


def _rms(y: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(y))))


def design_ids() -> tuple[str, ...]:
    """The designs a user may set beside S1: every stored preset but S1, S2 first."""
    return tuple(i for i in preset_ids() if i != BASELINE)


@lru_cache(maxsize=None)
def design(preset_id: str) -> tuple[RidePolynomials, str, bool]:
    """The preset's outputs over one denominator, its title and whether it has an inerter.

    Cached: presets are files, and their polynomials do not change while the road does.
    """
    if preset_id not in preset_ids():
        raise InerterLabError(f"unknown design {preset_id!r}; use one of {', '.join(design_ids())}", field="design")
    preset = load_preset(preset_id)
    has_inerter = any(b.element == "inerter" for b in preset.network.branches)
    return ride_polynomials(preset.network), preset.title, has_inerter


def short_name(preset_id: str) -> str:
    """``"S1"``, ``"S2"`` or the preset's title before its colon."""
    return preset_id.upper() if preset_id in ("s1", "s2") else design(preset_id)[1].split(":")[0]


@dataclass(frozen=True)
class CarRun:
    """One design's run: its preset id, name, whether it has an inerter, the simulation."""

    id: str
    name: str
    has_inerter: bool
    sim: Simulation


@dataclass(frozen=True)
class RoadView:
    """S1 and a design over one road: the runs and everything the page shows of them."""

    test: RoadTest
    baseline: CarRun
    design: CarRun

    @property
    def cars(self) -> tuple[CarRun, CarRun]:
        return self.baseline, self.design

    def rows(self) -> list[dict]:
        """One row a measure: peak and RMS of both, in display units, and the design's improvement [%]."""
        a, b = self.baseline.sim, self.design.sim
        # The paper's own measure first: the body's displacement (the DMF's numerator).
        body = (float(np.abs(a.body).max()), float(np.abs(b.body).max()))
        out = [{"measure": "body", "label": "body displacement", "unit": "mm",
                "peak": (body[0] * 1e3, body[1] * 1e3), "rms": (_rms(a.body) * 1e3, _rms(b.body) * 1e3),
                "peak_pct": improvement_pct(*body), "rms_pct": improvement_pct(_rms(a.body), _rms(b.body))}]
        for name in MEASURED:
            unit, factor = DISPLAY[name]
            out.append({
                "measure": name, "label": MEASURE_LABELS[name], "unit": unit,
                "peak": (a.peak[name] * factor, b.peak[name] * factor),
                "rms": (a.rms[name] * factor, b.rms[name] * factor),
                "peak_pct": improvement_pct(a.peak[name], b.peak[name]),
                "rms_pct": improvement_pct(a.rms[name], b.rms[name]),
            })
        return out

    def warnings(self) -> list[str]:
        """The runs' warnings: the road's (in both runs) once, a car's own (lift-off) with its name."""
        first, second = (car.sim.warnings for car in self.cars)
        out = [w for w in first if w in second]
        for car in self.cars:
            out += [f"{car.name}: {w}" for w in car.sim.warnings if w not in out]
        return out

    def title(self) -> str:
        """What the two cars drive over, in words (the classroom's headline)."""
        t = self.test
        road = {
            "bump": f"a {t.height * 100:g} cm × {t.length:g} m bump at {t.speed:g} m/s",
            "kerb": f"a {t.height * 100:g} cm kerb at {t.speed:g} m/s",
            "sine": f"a {t.height * 100:g} cm sine road at {t.freq:g} Hz",
            "sweep": f"a {t.height * 100:g} cm sweep from {t.freq:g} to {t.freq_end:g} Hz",
            "random": f"an ISO 8608 class {t.road_class} road at {t.speed:g} m/s",
        }[t.road]
        return f"{self.baseline.name} and {self.design.name} over {road}"

    def payload(self, mode: str = "lab") -> dict:
        """The animation's data for assets/road.js: decimated series as float32 typed arrays.

        ``dt`` is the step between the sent samples [s]; ``scale`` the drawing's vertical px per m;
        ``speed`` the road's drawn speed [m/s]; ``pitch`` the flywheel's screw lead [m/turn].
        """
        base = self.baseline.sim
        stride = max(1, math.ceil(base.t.size / MAX_POINTS))
        keep = slice(None, None, stride)
        largest = max(float(np.abs(s).max()) for car in self.cars for s in (car.sim.body, car.sim.wheel))
        largest = max(largest, float(np.abs(base.road).max()), 1e-6)
        speed = self.test.speed if self.test.road in ("bump", "kerb", "random") else DRAWN_SPEED
        cars = []
        for car, color in zip(self.cars, (COLOR_S1, COLOR_S2)):
            sim = car.sim
            cars.append({"id": car.id, "name": car.name, "inerter": car.has_inerter, "color": color,
                         "body": typed_array(sim.body[keep]), "wheel": typed_array(sim.wheel[keep]),
                         # Tyre force over the static load: above 1 the wheel has left the road.
                         "tyre": typed_array(sim.tyre_force[keep] / sim.static_load),
                         "lift_off_s": sim.lift_off_s, "peak_acc": round(sim.peak["body_acc"], 4)})
        return {"mode": mode, "title": self.title(), "dt": self.test.dt * stride, "n": base.t[keep].size,
                "duration": float(base.t[-1]), "road": typed_array(base.road[keep]), "speed": speed,
                "scale": DRAWN_MOTION_PX / largest, "pitch": SCREW_PITCH, "cars": cars}


def road_view(design_id: str, values: Mapping[str, object]) -> RoadView:
    """S1 and ``design_id`` over the road test of ``values`` (by parameter name; missing: defaults).

    Raises
    ------
    InerterLabError
        For a bad value (its ``field`` the parameter) or an unknown design.
    """
    test = RoadTest.from_dict(values)
    runs = []
    for preset_id in (BASELINE, design_id):
        polys, _, inerter = design(preset_id)
        runs.append(CarRun(preset_id, short_name(preset_id), inerter, simulate(polys, test)))
    return RoadView(test, *runs)


def page_values(values: Mapping[str, object]) -> dict:
    """The page's controls as a RoadTest's values: None for an empty box, the seed as typed."""
    return {name: values.get(name) for name in PAGE_PARAMS if values.get(name) not in (None, "")}


def to_query(design_id: str, test: RoadTest, classroom: bool = False) -> str:
    """``?design=s2&road=bump&height=0.05...``: the parameters the road uses (``classroom=1`` first)."""
    values = test.params()
    items = [("classroom", "1")] if classroom else []
    items.append(("design", design_id))
    for name in PAGE_PARAMS:
        param = ROAD_TEST_PARAMS[name]
        if param.applies(values):
            value = values[name]
            items.append((name, value if isinstance(value, str) else fmt.typed(value)))
    return "?" + urlencode(items)


def from_query(query: Mapping[str, str]) -> tuple[str, dict, bool, list[str]]:
    """The design, the road-test values, classroom mode and the problems of a URL's query.

    A value that does not parse or is out of range is left at its default, with a problem naming it.
    """
    problems = []
    design_id = str(query.get("design", DEFAULT_DESIGN))
    if design_id not in design_ids():
        problems.append(f"design {design_id!r} is not one of {', '.join(design_ids())}; showing S2")
        design_id = DEFAULT_DESIGN
    values: dict = {}
    for name in PAGE_PARAMS:
        if name not in query:
            continue
        param, text = ROAD_TEST_PARAMS[name], query[name]
        value: object = text
        if not param.is_choice:
            try:
                value = float(text)
            except ValueError:
                problems.append(f"{param.label}: {text!r} is not a number; using {param.default}")
                continue
        try:
            RoadTest.from_dict({**values, name: value})
        except InerterLabError as exc:
            problems.append(f"{param.label}: {exc}; using {param.default}")
            continue
        values[name] = value
    classroom = str(query.get("classroom", "")).lower() in ("1", "true", "yes")
    return design_id, values, classroom, problems
