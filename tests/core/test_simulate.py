"""Time responses (core.road.simulate) against independent solutions: Newton's equations integrated by
solve_ivp with the analytic road, scipy's lsim, closed-form step and steady-state responses."""

import math

import numpy as np
import pytest
from scipy import signal
from scipy.integrate import solve_ivp

from core.errors import InerterLabError
from core.presets import load_preset
from core.quarter_car.model import QuarterCar, dmf_closed_form, network
from core.ride import GRAVITY, ride_polynomials
from core.road.profiles import RoadTest
from core.road.simulate import SERIES, chain_form, chain_states, lift_off_time, simulate

S1_CAR = QuarterCar()  # the paper's vehicle, Tab. 2 row 1: c = 7967
S2_CAR = QuarterCar(c=9019.0, b=214.2)
CARS = {"S1": S1_CAR, "S2": S2_CAR}


def newton(car: QuarterCar, road, t_eval):
    """Wheel and body from Newton's second law (Fig. 8 free bodies), integrated to 1e-12 by DOP853.

    (m1 + b) x1'' - b x2'' = k2 (x2 - x1) + c (x2' - x1') - k1 (x1 - x0)
    (m2 + b) x2'' - b x1'' = -k2 (x2 - x1) - c (x2' - x1')
    """
    m = np.array([[car.m1 + car.b, -car.b], [-car.b, car.m2 + car.b]])
    (i11, i12), (i21, i22) = np.linalg.inv(m).tolist()  # plain floats: rhs runs ~10^4 times a solve

    def rhs(t, y):
        x1, x2, v1, v2 = y
        fs = car.k2 * (x2 - x1) + car.c * (v2 - v1)
        f1 = fs - car.k1 * (x1 - road(t))
        return [v1, v2, i11 * f1 - i12 * fs, i21 * f1 - i22 * fs]

    # max_step: a tenth of the tests' 0.2 s bump, so no step passes over it; 1 ms steps gave the same
    # response to 3e-11 of its peak with five times the right-hand side's calls.
    sol = solve_ivp(rhs, (t_eval[0], t_eval[-1]), [0.0, 0.0, 0.0, 0.0], t_eval=t_eval, method="DOP853",
                    rtol=1e-12, atol=1e-14, max_step=0.02)
    x1, x2, v1, v2 = sol.y
    acc = np.array([rhs(t, y)[3] for t, y in zip(t_eval, sol.y.T.tolist())])
    return x1, x2, acc


def bump(h, length, v):
    return lambda t: 0.5 * h * (1.0 - math.cos(2.0 * math.pi * v * t / length)) if t <= length / v else 0.0


@pytest.mark.parametrize("layout", ["S1", "S2"])
def test_bump_response_equals_newtons_equations_integrated(layout):
    car = CARS[layout]
    sim = simulate(network(layout, car), RoadTest(height=0.03, length=2.0, speed=10.0, duration=2.0, dt=5e-4))
    x1, x2, acc = newton(car, bump(0.03, 2.0, 10.0), sim.t)
    scale = np.abs(x2).max()
    # The only approximation is the road's linear interpolation between samples: O(dt^2).
    assert np.abs(sim.body - x2).max() < 2e-5 * scale
    assert np.abs(sim.wheel - x1).max() < 2e-5 * np.abs(x1).max()
    assert np.abs(sim.travel - (x2 - x1)).max() < 5e-5 * np.abs(x2 - x1).max()
    assert np.abs(sim.body_acc - acc).max() < 5e-5 * np.abs(acc).max()
    tyre = car.k1 * (x1 - sim.road)
    assert np.abs(sim.tyre_force - tyre).max() < 5e-5 * np.abs(tyre).max()


def test_the_error_falls_as_dt_squared():
    # Exact for a piecewise-linear road, so against the smooth bump the error is the interpolation's.
    errors = []
    for dt in (2e-3, 1e-3):
        sim = simulate(network("S2", S2_CAR), RoadTest(height=0.03, duration=1.0, dt=dt))
        _, x2, _ = newton(S2_CAR, bump(0.03, 2.0, 10.0), sim.t)
        errors.append(np.abs(sim.body - x2).max())
    assert 3.0 < errors[0] / errors[1] < 5.0


@pytest.mark.parametrize("preset", ["s2", "series_inerter_damper", "spring_series_inerter_damper"])
def test_every_output_equals_lsim_of_its_transfer_function_on_the_same_grid(preset):
    net = load_preset(preset).network
    polys = ride_polynomials(net)
    sim = simulate(net, RoadTest(road="sweep", freq=0.5, freq_end=12.0, height=0.02, duration=4.0, dt=5e-4))
    outputs = (("body", "body"), ("wheel", "wheel"), ("body_acc", "body_acc"), ("travel", "travel"),
               ("tyre_force", "tyre_load"))
    rows, feedthrough = [], []
    for _, ride_name in outputs:
        num, den = (p[::-1] for p in polys.displacement_transfer(ride_name))  # ascending: highest power first for np.polyval
        num = np.trim_zeros(np.asarray(num) / den[0], "f")
        den = np.asarray(den) / den[0]
        if len(num) == len(den):  # lsim wants a strictly proper system here
            d = num[0] / den[0]
            num = np.subtract(num[1:], np.multiply(d, den[1:]))
            while abs(num[0]) < 1e-12 * np.abs(num).max():  # cancelled to rounding (tyre force: -k1 + ...)
                num = num[1:]
        else:
            d = 0.0
        rows.append(np.pad(num, (len(den) - 1 - len(num), 0)))
        feedthrough.append(d)
    # The five share one denominator: one state-space run gives them all (lsim steps in Python; the
    # realisation, tf2ss's, is the one lsim makes of each alone).
    rows = np.array(rows)
    while not rows[:, 0].any():  # the padding's zero columns (tf2ss would warn of them)
        rows = rows[:, 1:]
    a, b, c, _ = signal.tf2ss(rows, den)
    _, refs, _ = signal.lsim((a, b, c, np.zeros((len(rows), 1))), sim.road, sim.t)
    for (name, _), ref, d in zip(outputs, refs.T, feedthrough):
        ref = ref + d * sim.road
        assert np.abs(getattr(sim, name) - ref).max() <= 1e-9 * np.abs(ref).max(), name


def test_a_kerb_gives_s2_an_instant_body_acceleration_and_s1_none():
    # A step of the road: the tyre force k1 H acts at once; the inerter shares the wheel's
    # acceleration with the body: a2(0+) = k1 H b / (m1 m2 + b (m1 + m2)). S1's body waits for the spring.
    h = 0.02
    for layout, car in CARS.items():
        sim = simulate(network(layout, car), RoadTest(road="kerb", height=h, duration=1.0))
        expected = car.k1 * h * car.b / (car.m1 * car.m2 + car.b * (car.m1 + car.m2))
        assert sim.body_acc[0] == pytest.approx(expected, rel=1e-12, abs=1e-12)
        assert sim.tyre_force[0] == pytest.approx(-car.k1 * h, rel=1e-12)
    final = simulate(network("S2", S2_CAR), RoadTest(road="kerb", height=h, rounding=0.3, duration=8.0))
    assert final.body[-1] == pytest.approx(h, rel=1e-4) and abs(final.tyre_force[-1]) < 1e-3


def test_a_sine_road_settles_to_the_dmf_of_eq20():
    f = 1.7
    sim = simulate(network("S2", S2_CAR), RoadTest(road="sine", freq=f, height=0.02, duration=20.0))
    last = sim.t > 20.0 - 2.0 / f  # two periods after the start-up transient has died away
    amplitude = 0.5 * (sim.body[last].max() - sim.body[last].min())
    assert amplitude == pytest.approx(0.01 * dmf_closed_form("S2", S2_CAR, np.array([f]))[0], rel=1e-4)


def test_a_random_road_starts_in_its_steady_state():
    # The exact response of the road's own sinusoids, sum_k Re(H(j w_k) a_k e^{j w_k t}), from t = 0.
    net = network("S1", S1_CAR)
    test = RoadTest(road="random", speed=20.0, duration=1.0, dt=2.5e-4, seed=3)
    sim = simulate(net, test)
    omega, amp = test.profile().components
    polys = ride_polynomials(net)
    phase = np.exp(1j * np.outer(sim.t, omega))
    for name, ride_name in (("body", "body"), ("tyre_force", "tyre_load")):
        num, den = (p[::-1] for p in polys.displacement_transfer(ride_name))  # ascending: highest power first for np.polyval
        h = np.polyval(num, 1j * omega) / np.polyval(den, 1j * omega)
        exact = (phase @ (h * amp)).real
        assert np.abs(getattr(sim, name) - exact).max() < 2e-3 * np.abs(exact).max(), name
    np.testing.assert_allclose(sim.road, (phase @ amp).real, atol=1e-12)


def test_the_random_road_has_its_classs_variance_over_the_band():
    test = RoadTest(road="random", speed=25.0, road_class="C", duration=10.0)
    omega, amp = test.profile().components
    n = omega / (2 * np.pi * 25.0)
    assert n.min() >= 0.011 - 1e-12 and n.max() <= 2.83 + 1e-12
    # Gd(n) = Gd(n0) (n/n0)^-2 integrated over 0.011 .. 2.83 cycle/m, Gd(n0) = 256e-6 m^3 for class C.
    exact = 256e-6 * 0.1**2 * (1 / 0.011 - 1 / 2.83)
    assert np.sum(np.abs(amp) ** 2) / 2 == pytest.approx(exact, rel=1e-12)
    again = RoadTest(road="random", speed=25.0, road_class="C", duration=10.0).profile()
    other = RoadTest(road="random", speed=25.0, road_class="C", duration=10.0, seed=1).profile()
    np.testing.assert_array_equal(again.x0, test.profile().x0)
    assert np.abs(other.x0 - again.x0).max() > 1e-3


def _band_rms(polys, ride_name, exact_rms, road_psd, lo, hi):
    """The H2 RMS less what lies outside the road's band lo..hi [Hz], by quadrature of |H|^2."""
    from scipy.integrate import quad

    num, den = (p[::-1] for p in polys.velocity_transfer(ride_name))  # ascending: highest power first for np.polyval

    def g(f):
        s = 2j * np.pi * f
        return abs(np.polyval(num, s) / np.polyval(den, s)) ** 2

    outside = quad(g, 0.0, lo, limit=200)[0] + quad(g, hi, np.inf, limit=200)[0]
    return math.sqrt(exact_rms**2 - 2.0 * road_psd * outside), outside


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["S1", "S2"])
def test_a_long_random_road_run_has_the_exact_h2_rms(layout):
    from core.ride import quarter_car_measures
    from core.road.spectrum import Road

    car, speed = CARS[layout], 25.0
    road = Road.from_class("C", speed)
    exact = quarter_car_measures(car.m1, car.m2, car.k1, car.k2, car.c, car.b, road)
    polys = ride_polynomials(network(layout, car))
    sim = simulate(polys, RoadTest(road="random", road_class="C", speed=speed, duration=600.0, dt=5e-4))
    for name, ride_name, measure in (("body_acc", "body_acc", exact.J1), ("tyre_force", "tyre_load", exact.J3),
                                     ("travel", "travel", exact.J5)):
        # The sampled road holds 0.011..2.83 cycle/m only; the H2 norm covers every frequency. The part
        # outside (up to 1.8 % of the RMS for the tyre force) is taken off by quadrature.
        band, _ = _band_rms(polys, ride_name, measure, road.velocity_psd, 0.011 * speed, 2.83 * speed)
        y = getattr(sim, name)
        batches = np.sqrt(np.mean(y[: y.size // 10 * 10].reshape(10, -1) ** 2, axis=1))
        stat = batches.std(ddof=1) / math.sqrt(batches.size)  # the run's statistical error (batch means)
        assert abs(sim.rms[name] - band) < 4.0 * stat + 1e-3 * band, (name, sim.rms[name], band, stat)
        assert abs(sim.rms[name] - measure) < 0.03 * measure


def test_coincident_poles_are_exact():
    # Partial fractions blow up at a double pole; the chain of lags does not. Critically damped
    # 25 / (s + 5)^2: the step response is 1 - e^{-5t} (1 + 5t).
    form = chain_form([25.0, 10.0, 1.0], {"y": [25.0]})  # ascending: 25 + 10 s + s^2
    t = np.arange(0.0, 3.0, 1e-3)
    q = chain_states(form, np.ones_like(t), 1e-3)
    y = (form.coefficients @ q).real[0]
    np.testing.assert_allclose(y, 1.0 - np.exp(-5.0 * t) * (1.0 + 5.0 * t), atol=1e-13)


def test_lift_off_on_a_big_fast_bump_and_not_on_a_small_slow_one():
    net = network("S2", S2_CAR)
    load = (S2_CAR.m1 + S2_CAR.m2) * GRAVITY
    big = simulate(net, RoadTest(height=0.1, length=1.0, speed=20.0, duration=2.0))
    assert big.lift_off_s is not None and 0.0 < big.lift_off_s < 0.2
    k = np.flatnonzero(big.tyre_force > load)[0]
    assert big.t[k - 1] <= big.lift_off_s <= big.t[k]
    assert big.static_load == pytest.approx(load)
    assert "lift-off" in big.warnings[0] and f"{big.lift_off_s:.4g}" in big.warnings[0]
    small = simulate(net, RoadTest(height=0.01, length=5.0, speed=2.0, duration=4.0))
    assert small.lift_off_s is None and small.warnings == ()
    assert small.tyre_force.max() < 0.2 * load


def test_lift_off_time_interpolates_between_samples():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    assert lift_off_time(t, np.array([0.0, 50.0, 150.0, 0.0]), 100.0) == pytest.approx(1.5)
    assert lift_off_time(t, np.array([0.0, 50.0, 99.0, 0.0]), 100.0) is None


def test_an_undamped_suspension_warns_and_still_runs():
    sim = simulate(network("S1", QuarterCar(c=0.0)), RoadTest(height=0.005, length=5.0, speed=5.0))
    assert any("undamped" in w for w in sim.warnings)
    assert np.isfinite(sim.body).all()


@pytest.mark.parametrize("kwargs, field, words", [
    ({"dt": 0.0}, "dt", "must be > 0"),
    ({"dt": -1e-3}, "dt", "must be > 0"),
    ({"duration": 601.0}, "duration", "<= 600"),
    ({"duration": 300.0, "dt": 1e-4}, "dt", "more than 2,000,000"),
    ({"height": 0.0}, "height", "> 0"),
    ({"length": -2.0}, "length", "> 0"),
    ({"road": "pothole"}, "road", "one of bump, kerb, sine, sweep, random"),
    ({"road_class": "Z"}, "class", "one of A, B"),
    ({"seed": 1.5}, "seed", "whole number"),
    ({"road": "sweep", "freq": 3.0, "freq_end": 3.0}, "freq_end", "end frequency"),
])
def test_bad_road_tests_name_their_field(kwargs, field, words):
    with pytest.raises(InerterLabError, match=words) as info:
        RoadTest(**kwargs)
    assert info.value.field == field


def test_a_time_step_over_a_tenth_of_the_fastest_period_is_refused_and_says_so():
    # S1 at Tab. 2 row 1 damps the wheel past critical: its fastest mode is a real pole at
    # -253.6 rad/s (40.4 Hz), so dt <= 2 pi / 253.6 / 10 = 2.48 ms.
    with pytest.raises(InerterLabError, match="fastest mode's period .* 253.6 rad/s") as info:
        simulate(network("S1", S1_CAR), RoadTest(dt=0.0025))
    assert info.value.field == "dt" and "dt <= 0.00248 s" in str(info.value)
    simulate(network("S1", S1_CAR), RoadTest(dt=0.00247))


def test_a_network_without_a_tyre_spring_is_refused():
    data = load_preset("s2").network.to_dict()
    for branch in data["branches"]:
        if branch["name"] == "E":
            branch["element"] = "damper"
    from core.network import Network

    with pytest.raises(InerterLabError, match="tyre spring") as info:
        simulate(Network.from_dict(data))
    assert info.value.field == "network"


def test_road_test_round_trips_and_to_dict_is_complete():
    test = RoadTest(road="random", road_class="e", speed=15.0, seed=7, duration=2.0)
    assert test.road_class == "E"
    assert RoadTest.from_dict(test.to_dict()) == test
    sim = simulate(network("S1", S1_CAR), test)
    doc = sim.to_dict()
    assert set(doc) >= {"t", *SERIES, "peak", "rms", "lift_off_s", "warnings", "static_load", "test"}
    assert doc["peak"]["body_acc"] == pytest.approx(np.abs(sim.body_acc).max())
    assert doc["rms"]["travel"] == pytest.approx(math.sqrt(np.mean(sim.travel**2)))
    with pytest.raises(InerterLabError, match="unknown road-test parameter") as info:
        RoadTest.from_dict({"hieght": 1.0})
    assert info.value.field == "hieght"
