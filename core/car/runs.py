"""Runs in time: the quarter car and the half and full car over a road test, non-linear or linear.

The roads come from ``core.road.profiles`` (bump, kerb, sine, sweep, ISO 8608 random); a car's rear
wheels meet the front's road tau = (lf + lr) / V later. A full car's right track is the left's
(``identical``), or for ``independent`` tracks another random road (the next seed) or, for an
obstacle, a flat road (the bump or kerb under the left wheels only); under a coherence model
(``isotropic``) the random road's right track has that coherence with the left
(``core.road.profiles.random_track_pair``) and an obstacle spans both tracks. The contact is
``core.car.contact``'s: unilateral tyres and bump stops, or the linear car.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from core.car.contact import CONTACT_PARAMS, ContactCar, ContactRun, simulate_contact, steady_start
from core.car.linear import Mechanics, body_outputs, car_frame, impedance
from core.car.model import Car
from core.errors import InerterLabError
from core.network import Network
from core.ride import GRAVITY, ride_polynomials, wheel_node
from core.rational import poly
from core.road.coherence import COHERENCE_MODELS, coherence
from core.road.profiles import MAX_DURATION, SAMPLES_PER_PERIOD, RoadTest, longest_step, random_track_pair, step_within
from core.road.simulate import Simulation, simulate

#: A car run's series of the body, and the series of a wheel and of the body it reports peak and RMS of.
BODY_SERIES = ("heave", "pitch", "roll", "seat", "heave_acc", "pitch_acc", "roll_acc", "seat_acc")
MEASURED_WHEEL = ("body_acc", "travel", "tyre_force")
MEASURED_BODY = ("heave_acc", "pitch_acc", "roll_acc", "seat_acc")


# A coefficient this small beside a polynomial's largest is rounding of an exact zero [-].
_ROUNDING = 1e-12


def quarter_contact_car(network: Network) -> ContactCar:
    """The quarter car of ``network`` (S1, S2 or a network file) as a :class:`ContactCar`.

    Its suspension P(s) between wheel and body is read from the ride polynomials
    (x2/x0 = N2/D, x1/x0 = N1/D give P = m2 s^2 N2 / (N1 - N2)), so any strut works; the car must
    have exactly two masses, the wheel and the body.

    Outputs: ``wheel_wheel``, ``travel_wheel``, ``body``, ``body_acc``.
    """
    wheel, k1 = wheel_node(network)
    polys = ride_polynomials(network)
    masses = {node: sum(b.value for b in network.branches if b.element == "mass" and node in b.nodes)
              for node in (wheel, network.output)}
    m1, m2 = masses[wheel], masses[network.output]
    if not (m1 > 0 and math.isclose(m1 + m2, polys.mass, rel_tol=1e-12)):
        raise InerterLabError("non-linear contact needs a quarter car whose only masses are the wheel and the "
                              "body (a mass at another node, or none at the wheel); run it linear", field="network")
    diff = poly.sub(polys.wheel, polys.body)  # k1 m2 s^2 d g: divide the s^2 out
    scale = np.abs(diff).max()
    if np.any(np.abs(diff[:2]) > 1e-9 * scale):
        raise InerterLabError("the network's suspension is not a two-terminal element between wheel and body; "
                              "run it linear", field="network")
    pd = poly.trim(diff[2:], _ROUNDING)
    pn = poly.trim(m2 * np.array(polys.body), _ROUNDING)
    k2 = pn[0] / pd[0]
    zn = poly.sub(pn, k2 * pd)
    zn[0] = 0.0  # Z(0) = P(0) - k2 = 0
    zn = poly.trim(zn, _ROUNDING)
    mech = Mechanics((m2, m1))
    e = np.array([1.0, -1.0])
    mech.spring(e, k2)
    mech.element(e, impedance(zn.tolist(), pd.tolist()))
    outputs = {"wheel_wheel": ("pos", np.array([0.0, 1.0])), "travel_wheel": ("pos", e),
               "body": ("pos", np.array([1.0, 0.0])), "body_acc": ("acc", np.array([1.0, 0.0]))}
    system = mech.state_space(outputs, ("tyre_wheel", "stop_wheel"), forces=(np.array([0.0, 1.0]), e))
    return ContactCar(system, ("wheel",), (k1,), ((m1 + m2) * GRAVITY,))


@dataclass(frozen=True)
class QuarterContact:
    """A quarter car's non-linear run beside its linear one.

    Attributes
    ----------
    simulation : Simulation
        The non-linear run in ``core.road.simulate``'s form (``tyre_force`` is F_s in the air; ``lift_off_s``
        the first take-off).
    linear : Simulation
        The linear run (tyre always on the road, no stops), ``core.road.simulate.simulate``.
    airborne_s : float
        Total time the tyre was off the road [s].
    bump_stop_peak_n : float or None
        The largest bump-stop force [N]; None without stops.
    free_travel : float or None
        [m].
    """

    simulation: Simulation
    linear: Simulation
    airborne_s: float
    bump_stop_peak_n: float | None
    free_travel: float | None

    def to_dict(self) -> dict:
        """The non-linear run's ``to_dict()`` with ``contact``, ``airborne_s``, ``bump_stop_peak_n``,
        ``free_travel`` and ``linear`` (the linear run's)."""
        return {**self.simulation.to_dict(), "contact": "unilateral", "airborne_s": self.airborne_s,
                "bump_stop_peak_n": self.bump_stop_peak_n, "free_travel": self.free_travel,
                "linear": self.linear.to_dict()}


def simulate_quarter(network: Network, test=None, free_travel: float | None = None,
                     stop_stiffness: float = CONTACT_PARAMS["stop_stiffness"].default) -> QuarterContact:
    """The quarter car of ``network`` over a road test with a unilateral tyre (and bump stops).

    Parameters
    ----------
    network : Network
        S1, S2 or a two-mass network file.
    test : RoadTest, optional
        Default :class:`core.road.profiles.RoadTest` (a 5 cm x 2 m bump at 10 m/s).
    free_travel : float, optional
        Bump stops beyond this travel either way [m]; None: none.
    stop_stiffness : float
        [N/m].

    Returns
    -------
    QuarterContact
    """
    test = test or RoadTest()
    profile = test.profile()
    linear = simulate(network, profile)  # checks dt against the fastest mode
    car = quarter_contact_car(network)
    start = steady_start(car, *profile.components) if profile.components is not None else None
    run = simulate_contact(car, profile.t, profile.x0[None, :], start, free_travel, stop_stiffness)
    out = run.outputs
    lift = run.lift_off_s["wheel"]
    warnings = [w for w in linear.warnings if not w.startswith("tyre lift-off")]
    sim = Simulation(profile.t, profile.x0, out["body"], out["wheel_wheel"], out["body_acc"], out["travel_wheel"],
                     out["tyre_force_wheel"], car.static_load[0], lift, tuple(warnings), test)
    return QuarterContact(sim, linear, run.airborne_s["wheel"],
                          run.bump_stop_peak_n["wheel"] if free_travel is not None else None, free_travel)


def car_contact(car: Car) -> ContactCar:
    """The half or full car as a :class:`ContactCar`: its frame without tyres, driven by each wheel's
    tyre force and each corner's bump-stop force.

    Outputs: per wheel ``wheel_<w>``, ``travel_<w>``, ``body_<w>`` (the body corner) and
    ``body_acc_<w>``; for the body ``heave``, ``pitch`` (``roll``), ``seat`` and their ``_acc``.
    """
    mech, corners, body = car_frame(car, tyres=False)
    n = len(corners) + body
    unit = np.eye(n)
    outputs = {}
    for i, (w, e) in enumerate(corners.items()):
        outputs[f"wheel_{w}"] = ("pos", unit[body + i])
        outputs[f"travel_{w}"] = ("pos", e)
        outputs[f"body_{w}"] = ("pos", e + unit[body + i])
        outputs[f"body_acc_{w}"] = ("acc", e + unit[body + i])
    outputs.update(body_outputs(car, body, "pos"))
    outputs.update(body_outputs(car, body, "acc"))
    forces = tuple(unit[body + i] for i in range(len(corners))) + tuple(corners.values())
    system = mech.state_space(outputs, tuple(f"tyre_{w}" for w in corners) + tuple(f"stop_{w}" for w in corners),
                              forces=forces)
    loads = car.static_loads(GRAVITY)
    wheels = tuple(corners)
    return ContactCar(system, wheels,
                      tuple((car.front if w.startswith("front") else car.rear).tyre for w in wheels),
                      tuple(loads["front" if w.startswith("front") else "rear"] for w in wheels))


def wheel_roads(car: Car, test: RoadTest) -> tuple[np.ndarray, np.ndarray, tuple | None, tuple[str, ...]]:
    """The road under each wheel of ``car`` over ``test``: t, roads (wheels x samples), the random
    roads' sinusoids per wheel (omega, amplitudes) or None, and warnings.

    The front wheels meet the road test at t = 0 and the rear ones tau = L / V later (V the test's
    speed; a sine or sweep is then a wave of length V / f along the road).
    """
    tau = car.delay(test.speed)
    t = test.time()
    if test.road != "random":
        profile = test.profile()
        x = profile.x0
        rear = np.interp(t - tau, t, x, left=0.0)
        left = (x, rear)
        right = (np.zeros_like(x), np.zeros_like(x)) if car.tracks == "independent" else left
        components = None
        warnings = profile.warnings
    else:  # start tau into the road, so that the rear wheels' road before t = 0 is known
        if test.duration + tau > MAX_DURATION:
            raise InerterLabError(f"the run and the wheelbase delay exceed {MAX_DURATION:g} s; shorten the run",
                                  field="duration")
        longer = replace(test, duration=test.duration + tau)
        other_seed = test.seed + 1 if test.seed < 2**32 - 1 else test.seed - 1
        if car.full and car.tracks in COHERENCE_MODELS:
            params = car.coherence_params
            tracks = list(random_track_pair(longer, lambda n: coherence(car.tracks, n, params), other_seed))
        else:
            tracks = [longer.profile()]
        if car.full and car.tracks == "independent":
            tracks.append(replace(longer, seed=other_seed).profile())
        warnings = tracks[0].warnings
        sides, amps = [], []
        for prof in tracks:
            omega, amp = prof.components
            sides.append((np.interp(t + tau, prof.t, prof.x0), prof.x0[:t.size]))
            amps.append((amp * np.exp(1j * omega * tau), amp))
        if len(sides) == 1:
            sides, amps = sides * 2, amps * 2
        left, right = sides
        components = (omega, amps)
    if not car.full:
        roads = np.vstack(left)
        amplitudes = None if components is None else np.vstack(components[1][0])
    else:
        roads = np.vstack([left[0], right[0], left[1], right[1]])
        amplitudes = None if components is None else np.vstack(
            [components[1][0][0], components[1][1][0], components[1][0][1], components[1][1][1]])
    return t, roads, (None if components is None else (components[0], amplitudes)), tuple(warnings)


@dataclass(frozen=True)
class CarRun:
    """A half or full car over a road test.

    Attributes
    ----------
    car : Car
    test : RoadTest
    run : ContactRun
        Every series (``core.car.contact``).
    roads : ndarray
        The road under each wheel [m].
    contact : {"unilateral", "linear"}
    free_travel : float or None
    warnings : tuple of str
    """

    car: Car
    test: RoadTest
    run: ContactRun
    roads: np.ndarray
    contact: str
    free_travel: float | None
    warnings: tuple[str, ...]

    def to_dict(self) -> dict:
        """``{"car", "t", "contact", "delay_s", "wheels": {w: the quarter car's series, peak, rms,
        lift_off_s, airborne_s}, "body": {series, peak, rms}, "airborne_s": {w}, "bump_stop_peak_n": {w}
        (with stops), "warnings"}``."""
        out = self.run.outputs
        wheels = {}
        for i, w in enumerate(self.run.airborne_s):
            series = {"road": self.roads[i], "body": out[f"body_{w}"], "wheel": out[f"wheel_{w}"],
                      "body_acc": out[f"body_acc_{w}"], "travel": out[f"travel_{w}"],
                      "tyre_force": out[f"tyre_force_{w}"]}
            wheels[w] = {**{k: v.tolist() for k, v in series.items()},
                         "peak": {k: float(np.max(np.abs(series[k]))) for k in MEASURED_WHEEL},
                         "rms": {k: float(np.sqrt(np.mean(series[k] ** 2))) for k in MEASURED_WHEEL},
                         "lift_off_s": self.run.lift_off_s[w], "airborne_s": self.run.airborne_s[w]}
        names = [n for n in BODY_SERIES if n in out]
        body = {n: out[n].tolist() for n in names}
        measured = [n for n in MEASURED_BODY if n in out]
        body["peak"] = {n: float(np.max(np.abs(out[n]))) for n in measured}
        body["rms"] = {n: float(np.sqrt(np.mean(out[n] ** 2))) for n in measured}
        doc = {"car": self.car.kind, "t": self.run.t.tolist(), "contact": self.contact,
               "delay_s": self.car.delay(self.test.speed), "wheels": wheels, "body": body,
               "airborne_s": dict(self.run.airborne_s)}
        if self.free_travel is not None:
            doc["bump_stop_peak_n"] = dict(self.run.bump_stop_peak_n)
        if self.car.full:
            doc["tracks"] = self.car.tracks
        doc["warnings"] = list(self.warnings)
        return doc


def _longest_step(contact: ContactCar) -> float:
    """A tenth of the period of the fastest mode of the car on its wheels [s] (inf without a mode)."""
    a_cl, _ = contact.closed_loop()
    return longest_step(float(np.max(np.abs(np.linalg.eigvals(a_cl)))) if a_cl.size else 0.0)


def time_step(car: Car, dt: float) -> float:
    """``dt`` [s] if :func:`simulate_car` takes it for ``car``, else the largest 1, 2 or 5 x 10^k s it takes.

    A stiff element (a spring of 1e7 N/m in series, a catalogue optimum on its bound) gives the car a
    mode of kilohertz; a page that has no time-step control runs it at this step instead of refusing.
    """
    return step_within(dt, _longest_step(car_contact(car)))


def simulate_car(car: Car, test: RoadTest | None = None, free_travel: float | None = None,
                 stop_stiffness: float = CONTACT_PARAMS["stop_stiffness"].default, linear: bool = False) -> CarRun:
    """A half or full car over ``test``: unilateral tyres (and bump stops), or the linear car.

    Parameters
    ----------
    car : Car
    test : RoadTest, optional
        Default the 5 cm x 2 m bump at 10 m/s.
    free_travel : float, optional
        Bump stops beyond this travel either way [m].
    stop_stiffness : float
        [N/m].
    linear : bool
        True: every tyre stays on the road (and pulls when it must), no stops.

    Returns
    -------
    CarRun
    """
    return _runs(car, test or RoadTest(), free_travel, stop_stiffness, (linear,), fit_step=False)[0]


def simulate_car_pair(car: Car, test: RoadTest | None = None, free_travel: float | None = None,
                      stop_stiffness: float = CONTACT_PARAMS["stop_stiffness"].default,
                      fit_step: bool = False) -> tuple[CarRun, CarRun]:
    """The non-linear run of :func:`simulate_car` and the linear one beside it, the car's contact form,
    its time-step check and its roads built once for both.

    Parameters
    ----------
    car, test, free_travel, stop_stiffness
        As :func:`simulate_car`'s.
    fit_step : bool
        True: a test whose dt the car does not take runs at :func:`time_step`'s step (the runs' ``test``
        says which) instead of raising.

    Returns
    -------
    tuple of CarRun
        The non-linear run, the linear run.
    """
    return _runs(car, test or RoadTest(), free_travel, stop_stiffness, (False, True), fit_step)


def _runs(car: Car, test: RoadTest, free_travel: float | None, stop_stiffness: float, linear: tuple[bool, ...],
          fit_step: bool) -> list[CarRun]:
    contact = car_contact(car)
    longest = _longest_step(contact)
    if fit_step and test.dt > longest:
        test = replace(test, dt=step_within(test.dt, longest))
    if test.dt > longest:
        raise InerterLabError(
            f"dt = {test.dt:g} s is longer than a tenth of the fastest mode's period "
            f"({1.0 / (SAMPLES_PER_PERIOD * longest):.4g} Hz); use dt <= {longest:.3g} s",
            field="dt")
    t, roads, components, warnings = wheel_roads(car, test)
    start = steady_start(contact, *components) if components is not None else None
    out = []
    for lin in linear:
        run = simulate_contact(contact, t, roads, start, None if lin else free_travel, stop_stiffness,
                               unilateral=not lin)
        out.append(CarRun(car, test, run, roads, "linear" if lin else "unilateral", None if lin else free_travel,
                          warnings))
    return out
