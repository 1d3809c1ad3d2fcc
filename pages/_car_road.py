"""/road's half and full car, the pure part: the non-linear run (core.car.runs.simulate_car: tyres that
push but never pull, bump stops beyond a free travel) beside the linear one, and the numbers the page
shows of them. Nothing here imports dash or plotly (the drawings are pages._car_road_figures').
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from core.car.contact import CONTACT_PARAMS
from core.car.flat_ride import FlatRide, flat_ride_pair
from core.car.model import Car
from core.car.runs import CarRun, simulate_car_pair
from core.errors import InerterLabError
from core.numbers import read_number
from core.ride import GRAVITY
from core.road.profiles import RoadTest
from pages import _car_model as car_model
from pages import _format as fmt

#: The bump stops' box on /road, every car's (its field is not a car-file key; its link key is
#: pages._road_model.FREE_TRAVEL_KEY).
FREE_TRAVEL = "contact.free_travel"
FREE_TRAVEL_PARAM = CONTACT_PARAMS["free_travel"]


@dataclass(frozen=True)
class CarRoadView:
    """A half or full car over one road test: the non-linear run and the linear one beside it.

    Attributes
    ----------
    car : Car
    test : RoadTest
    run : CarRun
        Unilateral tyres and bump stops beyond ``free_travel``.
    linear : CarRun
        Every tyre on the road (pulling when it must), no stops.
    free_travel : float
        [m].
    asked_dt : float or None
        The test's time step [s] when the car needed a shorter one (``test.dt``); None when it took it.
    """

    car: Car
    test: RoadTest
    run: CarRun
    linear: CarRun
    free_travel: float
    asked_dt: float | None = None

    @property
    def wheels(self) -> tuple[str, ...]:
        """The car's wheels (``front``, ``rear`` or the four of a full car)."""
        return tuple(self.run.run.airborne_s)

    @property
    def side(self) -> tuple[str, str]:
        """The two wheels drawn from the side: the front and rear (of the left side for a full car)."""
        return ("front_left", "rear_left") if self.car.full else ("front", "rear")

    def static_load(self, wheel: str) -> float:
        """The wheel's static load [N] (the lever rule, core.car.model.Car.static_loads)."""
        return self.car.static_loads(GRAVITY)["front" if wheel.startswith("front") else "rear"]

    def airborne(self, wheel: str) -> np.ndarray:
        """Where the wheel is off the road in the non-linear run (its tyre force is the static load)."""
        force = self.run.run.outputs[f"tyre_force_{wheel}"]
        return force >= self.static_load(wheel) * (1.0 - 1e-9)

    def stopped(self, wheel: str) -> np.ndarray:
        """Where the wheel's bump stop acts in the non-linear run: its travel past the free travel either way."""
        return np.abs(self.run.run.outputs[f"travel_{wheel}"]) > self.free_travel

    def wheel_rows(self) -> list[dict]:
        """One row a wheel: time in the air [s], bump-stop peak [N], peak tyre force and travel of both runs."""
        out = []
        a, b = self.run.run, self.linear.run
        for w in self.wheels:
            out.append({"wheel": w, "airborne_s": a.airborne_s[w], "lift_off_s": a.lift_off_s[w],
                        "bump_stop_peak_n": a.bump_stop_peak_n[w],
                        "tyre_peak": (float(np.abs(a.outputs[f"tyre_force_{w}"]).max()),
                                      float(np.abs(b.outputs[f"tyre_force_{w}"]).max())),
                        "travel_peak": (float(np.abs(a.outputs[f"travel_{w}"]).max()),
                                        float(np.abs(b.outputs[f"travel_{w}"]).max()))})
        return out

    def body_rows(self) -> list[dict]:
        """Peak seat, heave and pitch accelerations of both runs."""
        a, b = self.run.run.outputs, self.linear.run.outputs
        return [{"measure": m, "peak": (float(np.abs(a[m]).max()), float(np.abs(b[m]).max()))}
                for m in ("seat_acc", "heave_acc", "pitch_acc", "roll_acc") if m in a]

    def title(self) -> str:
        """What the car drives over, with the wheelbase delay."""
        t = self.test
        road = {"bump": f"a {t.height * 100:g} cm × {t.length:g} m bump", "kerb": f"a {t.height * 100:g} cm kerb",
                "sine": f"a {t.height * 100:g} cm sine road at {t.freq:g} Hz",
                "sweep": f"a {t.height * 100:g} cm sweep from {t.freq:g} to {t.freq_end:g} Hz",
                "random": f"an ISO 8608 class {t.road_class} road"}[t.road]
        step = "" if self.asked_dt is None else (
            f" (run at dt = {t.dt:g} s, not {self.asked_dt:g} s: this car's fastest mode needs a tenth of its period)")
        return (f"The {car_model.KIND_LABELS[self.car.kind]} over {road} at {t.speed:g} m/s: the rear wheels meet "
                f"it τ = {self.car.delay(t.speed) * 1e3:.4g} ms after the front{step}")

    def tables(self) -> tuple[tuple[list[str], list[list[str]]], tuple[list[str], list[list[str]]]]:
        """The wheels' table (time in the air, first lift-off, bump-stop peak, peaks of both runs) and the
        body's (peak accelerations of both runs): headers and rows of text."""
        wheels = []
        for r in self.wheel_rows():
            lift = r["lift_off_s"]
            wheels.append([car_model.wheel_label(r["wheel"]), f"{r['airborne_s'] * 1e3:.4g} ms",
                           "never" if lift is None else f"{lift:.4g} s", fmt.quantity(r["bump_stop_peak_n"], "N"),
                           " / ".join(fmt.quantity(v, "N") for v in r["tyre_peak"]),
                           " / ".join(fmt.quantity(v * 1e3, "mm") for v in r["travel_peak"])])
        units = {"seat_acc": "m/s²", "heave_acc": "m/s²", "pitch_acc": "rad/s²", "roll_acc": "rad/s²"}
        names = {"seat_acc": "seat acceleration", "heave_acc": "heave acceleration", "pitch_acc": "pitch acceleration",
                 "roll_acc": "roll acceleration"}
        body = [[names[r["measure"]], *(fmt.quantity(v, units[r["measure"]]) for v in r["peak"])]
                for r in self.body_rows()]
        return ((["wheel", "time in the air", "first lift-off", "bump-stop peak", "peak tyre force (non-linear / linear)",
                  "peak travel (non-linear / linear)"], wheels),
                (["body (peak |value|)", "non-linear", "linear"], body))

    def summary(self) -> str:
        """Each wheel's time in the air and bump-stop peak, in one line."""
        parts = []
        for r in self.wheel_rows():
            parts.append(f"{car_model.wheel_label(r['wheel'])}: {r['airborne_s'] * 1e3:.4g} ms in the air, "
                         f"bump stop {fmt.quantity(r['bump_stop_peak_n'], 'N')}")
        return "; ".join(parts)


def read_free_travel(text: object) -> float:
    """The free-travel box as a number checked against its Param (field ``contact.free_travel``)."""
    param = CONTACT_PARAMS["free_travel"]
    named = f"{param.label} [{param.unit}]"
    try:
        value = read_number("" if text is None else str(text), named)
    except InerterLabError as exc:  # it names the box already
        raise InerterLabError(str(exc), field=FREE_TRAVEL) from None
    try:
        return float(param.check(value))
    except InerterLabError as exc:
        raise InerterLabError(f"{named}: {exc}", field=FREE_TRAVEL) from None


def free_travel_problems(text: object) -> list[str]:
    """The message of a bad free travel's box ([] for a good one)."""
    try:
        read_free_travel(text)
    except InerterLabError as exc:
        return [str(exc)]
    return []


def car_road_view(car: Car, test: RoadTest, free_travel: float) -> CarRoadView:
    """The non-linear run (unilateral tyres, bump stops beyond ``free_travel`` [m]) and the linear one.

    The page has no time-step control: a car whose fastest mode needs a shorter step than the test's
    (a stiff element, e.g. a catalogue optimum on its spring's bound) runs at the step it needs
    (:func:`core.car.runs.time_step`), and the title says so.
    """
    run, linear = simulate_car_pair(car, test, free_travel, fit_step=True)
    asked = test.dt if run.test.dt < test.dt else None
    return CarRoadView(car, run.test, run, linear, free_travel, asked)


def parse(kind: str, texts: Mapping[str, object], strut_ids: Mapping[str, object], tracks: object,
          road_values: Mapping[str, object]) -> tuple[CarRoadView | None, list[str], set[str]]:
    """The view of /road's car boxes over the road of its controls, or the messages and fields to mark."""
    texts = dict(texts)
    problems, bad = [], set()
    free = None
    try:
        free = read_free_travel(texts.pop(FREE_TRAVEL, None))
    except InerterLabError as exc:
        problems.append(str(exc))
        bad.add(FREE_TRAVEL)
    car, car_problems, car_bad = car_model.parse_car(kind, texts, strut_ids, tracks)
    problems += car_problems
    bad |= car_bad
    try:
        test = RoadTest.from_dict(road_values)
    except InerterLabError as exc:
        problems.append(str(exc))
        test = None
    if problems:
        return None, problems, bad
    try:
        return car_road_view(car, test, free), [], set()
    except InerterLabError as exc:
        return None, [str(exc)], {exc.field} if exc.field else set()


#: The flat-ride demonstration's bump stops: far enough not to act on its bump.
DEMO_FREE_TRAVEL = float(CONTACT_PARAMS["free_travel"].default)


@dataclass(frozen=True)
class FlatRideView:
    """The flat-ride demonstration: the example half car tuned front low / rear high, and swapped."""

    pair: FlatRide
    flat: CarRoadView
    swapped: CarRoadView

    @property
    def views(self) -> tuple[CarRoadView, CarRoadView]:
        return self.flat, self.swapped

    def labels(self) -> tuple[str, str]:
        """What each car is, with its two ride frequencies."""
        p = self.pair
        return (f"flat ride: front {p.low:g} Hz, rear {p.high:g} Hz", f"swapped: front {p.high:g} Hz, rear {p.low:g} Hz")

    def pitch(self, view: CarRoadView) -> dict:
        """Peak |pitch| over the run and its RMS once the rear wheel is past the obstacle [deg]."""
        theta = np.degrees(view.run.run.outputs["pitch"])
        t = view.run.run.t
        test = view.test
        past = view.car.delay(test.speed) + (test.length / test.speed if test.road == "bump" else 0.0)
        after = theta[t > past] if np.any(t > past) else theta
        return {"peak_deg": float(np.abs(theta).max()), "rms_after_deg": float(np.sqrt(np.mean(after ** 2))),
                "past_s": past}


def flat_ride_view(test: RoadTest | None = None) -> FlatRideView:
    """Both cars of :func:`core.car.flat_ride.flat_ride_pair` (the example half car) over ``test`` (default
    the road test's default bump), non-linear beside linear."""
    test = test or RoadTest()
    pair = flat_ride_pair(car_model.example("half"))
    return FlatRideView(pair, car_road_view(pair.flat, test, DEMO_FREE_TRAVEL),
                        car_road_view(pair.swapped, test, DEMO_FREE_TRAVEL))
