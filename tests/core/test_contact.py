"""Non-linear contact (issue 19): a tyre that never pulls and bump stops, against an independent solve.

The reference integrates S2's two equations of motion written out by hand (the inerter in the mass
matrix), with the cosine bump as a formula, by scipy's adaptive DOP853 with terminal events at each
lift-off, landing and stop contact; the engine steps the network's state space exactly between
contact changes on the sampled road.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from core.car.contact import simulate_contact
from core.car.runs import quarter_contact_car, simulate_quarter
from core.presets import load_preset
from core.quarter_car.model import QuarterCar, network
from core.ride import GRAVITY
from core.road.profiles import RoadTest
from core.road.simulate import simulate

M1, M2, K1, K2, C, B = 30.0, 350.0, 230e3, 50e3, 9019.0, 214.2  # the paper's S2, Tab. 2 row 1


def _reference(test: RoadTest, free=None, k_stop=1e6):
    """x2, x1 at the samples, the time in the air and the stops' peak force, by an event-driven DOP853."""
    v, h, length = test.speed, test.height, test.length
    load = (M1 + M2) * GRAVITY
    mass = np.array([[M2 + B, -B], [-B, M1 + B]])
    inv = np.linalg.inv(mass)

    def road(t):
        return 0.5 * h * (1 - math.cos(2 * math.pi * v * t / length)) if 0 <= t <= length / v else 0.0

    def rhs(t, y, contact, stop):
        x2, x1, v2, v1 = y
        s = x2 - x1
        f_susp = K2 * s + C * (v2 - v1)  # pulls body and wheel together when extended
        tyre = K1 * (road(t) - x1) if contact else -load
        p = -k_stop * (s - free) if stop > 0 else (k_stop * (-free - s) if stop < 0 else 0.0)
        a2, a1 = inv @ np.array([-f_susp + p, f_susp + tyre - p])
        return [v2, v1, a2, a1]

    t_end = test.duration
    y = np.zeros(4)
    t0, contact, stop = 0.0, True, 0
    pieces, air, peak = [], 0.0, 0.0
    while t0 < t_end:
        events = [lambda t, y, *_: load + K1 * (road(t) - y[1])]
        events[0].terminal, events[0].direction = True, (-1 if contact else 1)
        if free is not None:
            over = lambda t, y, *_: y[0] - y[1] - free  # noqa: E731
            under = lambda t, y, *_: y[0] - y[1] + free  # noqa: E731
            over.terminal = under.terminal = True
            over.direction = -1 if stop > 0 else 1
            under.direction = 1 if stop < 0 else -1
            events += [over, under]
        breaks = [b for b in (length / v,) if b > t0 + 1e-12]
        stop_at = min([t_end, *breaks])
        sol = solve_ivp(rhs, (t0, stop_at), y, method="DOP853", rtol=1e-11, atol=1e-13, events=events,
                        args=(contact, stop), dense_output=True, max_step=2e-3)
        pieces.append((t0, sol.t[-1], sol.sol, contact, stop))
        if not contact:
            air += sol.t[-1] - t0
        if free is not None and stop:
            s = sol.y[0] - sol.y[1]
            peak = max(peak, float(np.max(k_stop * (np.abs(s) - free))))
        y, t0 = sol.y[:, -1], sol.t[-1]
        if sol.status == 1:
            fired = [i for i, e in enumerate(sol.t_events) if e.size]
            if fired[0] == 0:
                contact = not contact
            elif fired[0] == 1:
                stop = 0 if stop > 0 else 1
            else:
                stop = 0 if stop < 0 else -1
    t = test.time()
    x = np.zeros((2, t.size))
    for a, b, dense, _, _ in pieces:
        inside = (t >= a) & (t <= b)
        x[:, inside] = dense(t[inside])[:2]
    return x, air, peak


@pytest.mark.parametrize("free", [None, 0.02])
def test_lift_off_landing_and_stops_against_an_event_driven_solve(free):
    test = RoadTest(duration=1.5, dt=1e-4)  # the default bump, sampled finely (the engine's road is linear between samples)
    net = network("S2", QuarterCar(m1=M1, m2=M2, k1=K1, k2=K2, c=C, b=B))
    run = simulate_quarter(net, test, free_travel=free)
    x, air, peak = _reference(test, free)
    assert run.airborne_s > 0.1 and run.airborne_s == pytest.approx(air, rel=1e-4)
    np.testing.assert_allclose(run.simulation.body, x[0], atol=2e-7)
    np.testing.assert_allclose(run.simulation.wheel, x[1], atol=2e-7)
    if free is None:
        assert run.bump_stop_peak_n is None
    else:
        assert peak > 1000.0 and run.bump_stop_peak_n == pytest.approx(peak, rel=1e-3)
        assert np.max(np.abs(run.simulation.travel)) > free


def test_in_the_air_the_tyre_force_is_the_static_load_and_otherwise_the_linear_run():
    net = network("S2", QuarterCar(c=9019.0, b=214.2))
    run = simulate_quarter(net)  # the default 5 cm x 2 m bump at 10 m/s lifts the wheel
    sim, lin = run.simulation, run.linear
    load = sim.static_load
    assert np.max(sim.tyre_force) == pytest.approx(load, rel=1e-12)  # never more than unloaded: never pulls
    assert np.max(lin.tyre_force) > 1.5 * load  # the linear tyre pulls
    before = sim.t < sim.lift_off_s
    np.testing.assert_allclose(sim.body_acc[before], lin.body_acc[before], atol=1e-9)
    assert sim.lift_off_s == pytest.approx(lin.lift_off_s, abs=1e-3)  # the linear one is sampled


def test_a_small_bump_is_the_linear_run():
    test = RoadTest(height=0.01, length=4.0)
    net = load_preset("series_inerter_damper").network
    run = simulate_quarter(net, test, free_travel=0.1)
    assert run.airborne_s == 0.0 and run.bump_stop_peak_n == 0.0 and run.simulation.lift_off_s is None
    np.testing.assert_allclose(run.simulation.body_acc, simulate(net, test).body_acc, atol=1e-9)


def test_a_random_road_starts_in_the_linear_steady_state():
    test = RoadTest(road="random", road_class="A", speed=20.0, duration=2.0, dt=5e-4)
    net = network("S1", QuarterCar(c=3000.0))
    run = simulate_quarter(net, test)
    assert run.airborne_s == 0.0
    np.testing.assert_allclose(run.simulation.tyre_force, run.linear.tyre_force, atol=1e-6 * run.linear.peak["tyre_force"])


def test_a_bad_free_travel_names_its_field():
    from core.errors import InerterLabError
    car = quarter_contact_car(network("S2", QuarterCar()))
    assert car.static_load[0] == pytest.approx((30.0 + 350.0) * GRAVITY)
    with pytest.raises(InerterLabError) as err:
        simulate_contact(car, np.linspace(0, 1, 11), np.zeros((1, 11)), free_travel=-1.0)
    assert err.value.field == "free_travel"
