"""The half and full car's exact ride measures (issue 19), against independent references.

- with Iy = m lf lr the half car splits into two quarter cars (front body mass m lr / L): core.ride's
  and the catalogue's quarter-car measures;
- quadrature of the delayed spectra, |H_f + H_r e^{-j w tau}|^2 Phi / w^2, with H from the car's
  dynamic-stiffness matrix solved at each frequency (no state space, no strut realisation);
- a symmetric full car on identical tracks is the half car with each axle's values doubled; on
  independent tracks its heave and pitch are 1/sqrt(2) of that;
- a long random road simulated by scipy's lsim against the exact RMS.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.signal import lsim

from core.car import car_from_dict, car_measures, example_half_car
from core.car.linear import car_system
from core.car.model import Axle
from core.catalogue.measures import quarter_car_polys, ride_value, strut_stiffness
from core.catalogue.structures import Strut
from core.ride import quarter_car_measures, wk_weighting
from core.road.spectrum import Road, kappa_of_class
from core.road.profiles import RoadTest, random_road

HALF = {"car": "half", "body": {"mass": 1150, "pitch_inertia": 1850, "lf": 1.2, "lr": 1.5},
        "front": {"unsprung": 40, "tyre": 190000, "k2": 30000, "strut": "p(b,c)", "values": {"b": 80, "c": 1800}},
        "rear": {"unsprung": 35, "tyre": 190000, "k2": 25000, "strut": "s(b,c)", "values": {"b": 300, "c": 2500}},
        "seat": {"x": 0.3}}


def _half(**changes):
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in HALF.items()}
    for path, value in changes.items():
        *head, last = path.split("__")
        node = data
        for key in head:
            node = node[key]
        node[last] = value
    return car_from_dict(data)


# ------------------------------------------------------------------ the split into two quarter cars

def test_with_iy_m_lf_lr_the_half_car_is_two_quarter_cars():
    car = _half()
    car = dataclasses.replace(car, pitch_inertia=car.mass * car.lf * car.lr)
    road = Road.from_class("C", 20.0)
    m_front, m_rear = car.mass * car.lr / car.wheelbase, car.mass * car.lf / car.wheelbase
    q_front = quarter_car_measures(40.0, m_front, 190e3, 30e3, 1800.0, 80.0, road)  # p(b,c) is S2
    rear_polys = quarter_car_polys(Strut.parse("s(b,c)"), (300.0, 2500.0), 35.0, m_rear, 190e3, 25e3)
    q_rear = {m: ride_value(rear_polys, m, road) for m in ("J1", "J1w", "J3", "J5")}
    for x, wheel, ref in ((car.lf, "front", q_front.to_dict()), (-car.lr, "rear", q_rear)):
        m = car_measures(dataclasses.replace(car, seat_x=x), road)  # the seat over the axle is its body
        assert m.seat_acc == pytest.approx(ref["J1"], rel=1e-9)
        assert m.seat_acc_w == pytest.approx(ref["J1w"], rel=1e-9)
        assert m.tyre_load[wheel] == pytest.approx(ref["J3"], rel=1e-9)
        assert m.travel[wheel] == pytest.approx(ref["J5"], rel=1e-9)
    # the static loads follow the lever rule
    loads = car_measures(car, road).static_load
    assert loads["front"] == pytest.approx((m_front + 40.0) * 9.80665)
    assert loads["rear"] == pytest.approx((m_rear + 35.0) * 9.80665)


def test_the_split_does_not_hold_for_another_inertia():
    car = _half()
    road = Road()
    q = quarter_car_measures(40.0, car.mass * car.lr / car.wheelbase, 190e3, 30e3, 1800.0, 80.0, road)
    m = car_measures(dataclasses.replace(car, seat_x=car.lf), road)
    assert abs(m.seat_acc / q.J1 - 1.0) > 0.01


# ------------------------------------------------------------------ quadrature of the delayed spectra

def _dynamic_response(car, omega):
    """H from the roads under the wheels to every output, by solving the half car's dynamic stiffness
    matrix at each frequency with the struts' Z(j w) from their trees: no state space."""
    s = 1j * omega
    k = -(omega**2)[:, None, None] * np.diag([car.mass, car.pitch_inertia, car.front.unsprung,
                                              car.rear.unsprung]).astype(complex)
    e = {"front": np.array([1.0, car.lf, -1.0, 0.0]), "rear": np.array([1.0, -car.lr, 0.0, -1.0])}
    for name, axle, dof in (("front", car.front, 2), ("rear", car.rear, 3)):
        n, d = strut_stiffness(axle.strut.strut.tree, axle.strut.values)
        z = np.polyval(n[::-1], s) / np.polyval(d[::-1], s)
        k += (axle.k2 + z)[:, None, None] * np.outer(e[name], e[name])
        k[:, dof, dof] += axle.tyre
    force = np.zeros((4, 2), dtype=complex)
    force[2, 0], force[3, 1] = car.front.tyre, car.rear.tyre
    q = np.linalg.solve(k, np.broadcast_to(force, (omega.size, 4, 2)))  # columns: road under front, rear
    acc = -(omega**2)[:, None, None] * q
    heave, pitch = acc[:, 0], acc[:, 1]
    seat = heave + car.seat_x * pitch
    return {"heave_acc": heave, "pitch_acc": pitch, "seat_acc": seat,
            "seat_acc_w": seat * wk_weighting(omega / (2 * np.pi))[:, None],
            "tyre_load_front": car.front.tyre * (np.array([1.0, 0.0]) - q[:, 2]),
            "tyre_load_rear": car.rear.tyre * (np.array([0.0, 1.0]) - q[:, 3]),
            "travel_front": np.einsum("i,kij->kj", e["front"], q), "travel_rear": np.einsum("i,kij->kj", e["rear"], q)}


def test_the_closed_form_is_the_quadrature_of_the_delayed_spectra():
    car = _half()
    road = Road(1e-6, 15.0)
    tau = car.delay(road.speed)
    # log grid past both resonances, then the delay's ripple resolved (w tau changes 0.02 a step)
    omega = np.concatenate([np.geomspace(1e-3, 50.0, 4000)[:-1], np.arange(50.0, 2e4, 0.02 / tau)])
    h = _dynamic_response(car, omega)
    m = car_measures(car, road)
    last = omega > omega[-1] - 20 * np.pi / tau  # ten ripples: their mean is |H_f|^2 + |H_r|^2
    for name, value in (("heave_acc", m.heave_acc), ("pitch_acc", m.pitch_acc), ("seat_acc", m.seat_acc),
                        ("seat_acc_w", m.seat_acc_w), ("tyre_load_front", m.tyre_load["front"]),
                        ("tyre_load_rear", m.tyre_load["rear"]), ("travel_front", m.travel["front"]),
                        ("travel_rear", m.travel["rear"])):
        g = (h[name][:, 0] + h[name][:, 1] * np.exp(-1j * omega * tau)) / (1j * omega)
        power = np.abs(g) ** 2
        tail = np.mean(power[last] * omega[last] ** 2) / omega[-1]  # beyond the grid |G|^2 ~ C / w^2 at most
        var = road.velocity_psd / np.pi * (np.trapezoid(power, omega) + tail)
        assert math.sqrt(var) == pytest.approx(value, rel=1e-5), name


def test_the_delay_matters():
    car = _half()
    slow, fast = car_measures(car, Road(5e-7, 5.0)), car_measures(car, Road(5e-7 * 5, 1.0))  # same V kappa
    assert abs(slow.pitch_acc / fast.pitch_acc - 1.0) > 0.05  # only tau differs


# ------------------------------------------------------------------ the full car

def _full(tracks="identical", track_rear=1.5, anti_roll=(12000.0, 4000.0), seat_y=0.0):
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in HALF.items()}
    data["car"] = "full"
    data["body"] = {**HALF["body"], "roll_inertia": 450, "track_front": 1.5, "track_rear": track_rear}
    data["front"] = {**HALF["front"], "anti_roll": anti_roll[0]}
    data["rear"] = {**HALF["rear"], "anti_roll": anti_roll[1]}
    data["tracks"] = tracks
    data["seat"] = {"x": 0.3, "y": seat_y}
    return car_from_dict(data)


def _doubled(axle: Axle) -> Axle:
    return Axle(2 * axle.unsprung, 2 * axle.tyre, 2 * axle.k2, axle.strut.scaled(2.0))


def test_a_symmetric_full_car_on_identical_tracks_is_the_doubled_half_car():
    full = _full()
    half = _half()
    half = half.with_axles(_doubled(full.front), _doubled(full.rear))
    road = Road.from_class("B", 30.0)
    f, h = car_measures(full, road), car_measures(half, road)
    for name in ("heave_acc", "pitch_acc", "seat_acc", "seat_acc_w"):
        assert getattr(f, name) == pytest.approx(getattr(h, name), rel=1e-9)
    # Zero roll is a variance that cancels: rounding leaves ~eps of the body's variance, so the RMS
    # floor is sqrt(eps) ~ 1.5e-8 of the heave (at 10 m/s the engine before issue 19's speed-up
    # gave 1.2e-8; 1e-9 held only where rounding made the variance negative, clamped to 0).
    assert f.roll_acc == pytest.approx(0.0, abs=1e-7 * f.heave_acc)
    for wheel in ("front_left", "front_right", "rear_left", "rear_right"):
        axle = wheel.split("_")[0]
        assert f.tyre_load[wheel] == pytest.approx(h.tyre_load[axle] / 2, rel=1e-9)
        assert f.travel[wheel] == pytest.approx(h.travel[axle], rel=1e-9)
        assert f.tyre_load_rel[wheel] == pytest.approx(h.tyre_load_rel[axle], rel=1e-9)


def test_on_independent_tracks_heave_and_pitch_are_one_over_root_two():
    road = Road()
    same, apart = car_measures(_full("identical"), road), car_measures(_full("independent"), road)
    assert apart.heave_acc == pytest.approx(same.heave_acc / math.sqrt(2), rel=1e-9)
    assert apart.pitch_acc == pytest.approx(same.pitch_acc / math.sqrt(2), rel=1e-9)
    assert apart.roll_acc > 0.1 * apart.heave_acc  # now the body rolls
    # the seat beside the axis sees heave, pitch and roll: independent parts add in variance
    seat = car_measures(_full("independent", seat_y=0.4), road)
    assert seat.seat_acc > apart.seat_acc
    # equal tracks: the warp input is the difference of each track's rise over a wheelbase, stationary
    assert not apart.unbounded


def test_independent_tracks_of_different_widths_warp_without_bound():
    m = car_measures(_full("independent", track_rear=1.4), Road())
    assert set(m.unbounded) == {f"{q}.{w}" for q in ("tyre_load", "travel")
                                for w in ("front_left", "front_right", "rear_left", "rear_right")}
    assert math.isfinite(m.heave_acc) and math.isfinite(m.roll_acc) and math.isfinite(m.seat_acc_w)
    assert not car_measures(_full("identical", track_rear=1.4), Road()).unbounded


def test_the_anti_roll_bar_acts_in_roll_only():
    road = Road()
    stiff, soft = _full("independent", anti_roll=(40e3, 20e3)), _full("independent", anti_roll=(0.0, 0.0))
    a, b = car_measures(stiff, road), car_measures(soft, road)
    assert a.heave_acc == pytest.approx(b.heave_acc, rel=1e-9) and a.roll_acc != pytest.approx(b.roll_acc, rel=1e-2)


# ------------------------------------------------------------------ a long random road

@pytest.mark.slow
def test_a_long_random_road_has_the_exact_rms():
    car = _half()
    speed = 25.0
    tau = car.delay(speed)  # 0.108 s: 108 samples of 1 ms
    lag = int(round(tau / 1e-3))
    duration = 400.0
    profile = random_road(RoadTest(road="random", road_class="C", speed=speed, duration=duration + tau, dt=1e-3))
    w = profile.x0
    t = profile.t[: w.size - lag]
    inputs = np.column_stack([w[lag:], w[:-lag]])  # the front meets at t + tau what the rear meets at t
    system = car_system(car)
    _, y, _ = lsim((system.a, system.b, system.c, system.d), inputs, t)
    keep = t > 20.0  # past the start-up transient
    sim = dict(zip(system.outputs, np.sqrt(np.mean(y[keep] ** 2, axis=0))))
    road = Road(kappa_of_class("C"), speed)
    exact = car_measures(car, road)
    # The sampled road holds only ISO 8608's band 0.011..2.83 cycle/m of the white-velocity road, and
    # the tyre loads reach far up in frequency: the reference is the delayed spectra's quadrature over
    # that band (the test above holds the quadrature over all frequencies to the closed form).
    omega = np.linspace(2 * np.pi * 0.011 * speed, 2 * np.pi * 2.83 * speed, 400_000)
    h = _dynamic_response(car, omega)
    for name, value in (("heave_acc", exact.heave_acc), ("pitch_acc", exact.pitch_acc),
                        ("seat_acc", exact.seat_acc), ("travel_front", exact.travel["front"]),
                        ("travel_rear", exact.travel["rear"]), ("tyre_load_front", exact.tyre_load["front"]),
                        ("tyre_load_rear", exact.tyre_load["rear"])):
        g = (h[name][:, 0] + h[name][:, 1] * np.exp(-1j * omega * tau)) / (1j * omega)
        in_band = math.sqrt(road.velocity_psd / np.pi * np.trapezoid(np.abs(g) ** 2, omega))
        assert in_band <= value * (1 + 1e-9) and in_band == pytest.approx(value, rel=0.05), name
        assert sim[name] == pytest.approx(in_band, rel=0.02), name  # a 380 s estimate of the band's RMS


# ------------------------------------------------------------------ the car file

@pytest.mark.parametrize("changes, field, words", [
    ({"body__lf": 0}, "body.lf", "must be > 0"),
    ({"body__lr": -1.0}, "body.lr", "must be > 0"),
    ({"body__pitch_inertia": 0}, "body.pitch_inertia", "must be > 0"),
    ({"front__strut": "q(b)"}, "front.strut", "front.strut"),
    ({"front__strut": "k"}, "front.strut", "static stiffness"),
    ({"rear__values": {"c": 1700}}, "rear.values.b", "needs a value"),
    ({"rear__values": {"b": 1, "c": 1700, "k": 5}}, "rear.values.k", "not a symbol"),
    ({"front__values": {"b": -1, "c": 1}}, "front.values.b", "> 0"),
    ({"front__colour": "red"}, "front.colour", "unknown key"),
    ({"body__roll_inertia": 5}, "body.roll_inertia", "unknown key"),
    ({"seat__x": 1.3}, "seat.x", "outside the wheelbase"),
    ({"seat__x": -1.51}, "seat.x", "outside the wheelbase"),
    ({"car": "quarter"}, "car", "half, full"),
    ({"front__tyre": "stiff"}, "front.tyre", "must be a number"),
])
def test_bad_car_files_name_the_field(changes, field, words):
    with pytest.raises(Exception) as err:
        _half(**changes)
    assert getattr(err.value, "field", None) == field and words in str(err.value)


def test_full_car_file_errors():
    from core.errors import InerterLabError
    with pytest.raises(InerterLabError, match="tracks must be one of") as err:
        _full(tracks="coherent")
    assert err.value.field == "tracks"
    with pytest.raises(InerterLabError) as err:
        _full(seat_y=0.9)
    assert err.value.field == "seat.y"


def test_the_car_file_round_trips():
    for car in (_half(), _full("independent"), example_half_car()):
        assert car_from_dict(car.to_dict()) == car


def test_an_undamped_car_is_unbounded():
    car = _half(front__strut="b", front__values={"b": 50}, rear__strut="b", rear__values={"b": 50})
    m = car_measures(car, Road())
    assert math.isinf(m.heave_acc) and math.isinf(m.tyre_load["front"])


def test_every_damped_strut_of_three_elements_gives_finite_measures():
    # the static-gain check must not call a stationary output unbounded (rounding in D - C A^-1 B)
    from core.catalogue.structures import struts
    values = {"k": 2e4, "c": 1500.0, "b": 60.0}
    for strut in struts(3):
        if not strut.damped:
            continue
        spec = {leaf.symbol: values[leaf.letter] for leaf in strut.leaves}
        car = _half(front__strut=strut.id, front__values=spec, rear__strut=strut.id, rear__values=spec)
        m = car_measures(car, Road())
        assert not m.unbounded, (strut.id, m.unbounded)
        full = car_measures(_full("independent").with_axles(
            dataclasses.replace(_full().front, strut=car.front.strut),
            dataclasses.replace(_full().rear, strut=car.rear.strut)), Road())
        assert not full.unbounded, (strut.id, full.unbounded)


@pytest.mark.parametrize("seed", range(6))
def test_the_struts_controllable_form_is_scipys_tf2ss(seed):
    """core/car/linear.controllable_form is a fast twin of scipy.signal.tf2ss (a car is built thousands
    of times in a search): the same A, B, C for any strictly proper num / den with a monic den."""
    from scipy.signal import tf2ss

    from core.car.linear import controllable_form

    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 6))
    den = np.concatenate([[1.0], rng.normal(size=k) * 10.0 ** rng.uniform(-2, 4, size=k)])
    num = rng.normal(size=int(rng.integers(1, k + 1))) * 10.0 ** rng.uniform(-2, 4)
    a, b, c = controllable_form(num, den)
    a_ref, b_ref, c_ref, d_ref = tf2ss(num, den)
    np.testing.assert_array_equal(a, a_ref)
    np.testing.assert_array_equal(b, b_ref)
    np.testing.assert_allclose(c, c_ref, rtol=1e-15, atol=0.0)
    assert not d_ref.any()
