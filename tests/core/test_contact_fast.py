"""The contact stepping's fast paths (benchmarks/bench_car.py) against its general one.

The general path steps every sample by the mode's exact e^{M dt} and finds each contact change by
Brent's method on e^{M tau} (``_Modes.advance``). The fast paths: a step's exact solution as its
Taylor series (``_Modes.series``: the root searches and the steps of other lengths), and a mode's
run of samples in one go (``_Modes.block``: the recursion written out, or Phi's eigenvectors).
"""

import numpy as np
import pytest

from core.car import contact, load_car
from core.car.contact import simulate_contact
from core.car.runs import car_contact, simulate_car, simulate_car_pair, time_step
from core.errors import InerterLabError
from core.road.profiles import RoadTest
from tests.core.test_car_runs import FULL, HALF

DT = 1e-3
# The half car's modes: every tyre on the road; the front wheel in the air (the body free to turn
# about the rear axle: a defective A); both in the air; a bump stop and a rebound stop acting.
MODES = [((True, True), (0, 0)), ((False, True), (0, 0)), ((False, False), (0, 0)),
         ((True, True), (-1, 0)), ((True, False), (0, 1))]


@pytest.fixture(scope="module")
def modes():
    out = contact._Modes(car_contact(load_car(HALF)), 0.05, 1e6)
    out.dt = DT
    return out


def _start(seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.normal(scale=0.02, size=8), rng.normal(scale=0.03, size=2), rng.normal(scale=0.03, size=2)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("h", [DT, 0.37 * DT, 2e-6])
def test_the_series_is_the_exact_step(modes, mode, h):
    x, r0, r1 = _start(len(mode[0]) + int(h * 1e6))
    series = modes.series(mode, x, r0, r1, h)
    assert series is not None
    for sigma in (0.0, 0.3, 0.81, 1.0):
        rt = r0 + (r1 - r0) * sigma
        exact = modes.advance(mode, x, r0, rt, sigma * h)
        np.testing.assert_allclose(series.state(sigma), exact, rtol=0, atol=1e-13 * np.abs(exact).max())
        g = modes.guards(mode, exact, rt)
        assert [series.guard(i, sigma) for i in range(g.size)] == pytest.approx(g, rel=1e-12, abs=1e-12)


def test_a_mode_too_fast_for_the_series_is_left_to_the_exact_step(modes):
    x, r0, r1 = _start(1)
    assert modes.series(MODES[0], x, r0, r1, 2.0) is None  # 2 s: thousands of the fastest mode's rate


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("samples", [2, 40, 200])
def test_a_block_is_the_sampled_recursion(modes, mode, samples):
    x, _, _ = _start(samples)
    roads = np.cumsum(np.random.default_rng(samples).normal(scale=1e-3, size=(2, samples)), axis=1)
    run = modes.block(mode, x, roads)
    assert run.shape == (8, samples)
    state, scale = x, 1e-11 * np.abs(run).max()
    for k in range(samples - 1):
        state = modes.advance(mode, state, roads[:, k], roads[:, k + 1], DT)
        np.testing.assert_allclose(run[:, k + 1], state, rtol=0, atol=scale)


def _general(monkeypatch):
    """Make simulate_contact take its general path only: a block of one column, no series."""
    monkeypatch.setattr(contact._Modes, "block", lambda self, mode, x, roads: x[:, None])
    monkeypatch.setattr(contact._Modes, "series", lambda self, *args: None)


@pytest.mark.parametrize(("path", "stiffness"), [(HALF, 1e6), (FULL, 1e6), (HALF, 1e8)])
def test_a_run_with_lift_off_and_stops_is_the_general_stepping(monkeypatch, path, stiffness):
    car, test = load_car(path), RoadTest(height=0.08, length=1.0, duration=1.0)
    used = []
    series = contact._Modes.series
    monkeypatch.setattr(contact._Modes, "series", lambda self, *a: used.append(series(self, *a)) or used[-1])
    fast = simulate_car(car, test, free_travel=0.05, stop_stiffness=stiffness).run
    assert fast.events > 5 and any(s is not None for s in used)  # the fast path ran
    if stiffness > 1e7:  # a stop's mode too fast for the series: those steps by e^{Mh}
        assert any(s is None for s in used)
    assert fast.airborne_s["rear" if path == HALF else "rear_left"] >= 0.0
    assert max(fast.airborne_s.values()) > 0.02 and max(fast.bump_stop_peak_n.values()) > 1000.0
    _general(monkeypatch)
    slow = simulate_car(car, test, free_travel=0.05, stop_stiffness=stiffness).run
    assert slow.events == fast.events
    for name, series in slow.outputs.items():
        np.testing.assert_allclose(fast.outputs[name], series, rtol=0, atol=1e-10 * np.abs(series).max() + 1e-300)
    for w in slow.airborne_s:
        assert fast.airborne_s[w] == pytest.approx(slow.airborne_s[w], abs=1e-12)
        assert fast.bump_stop_peak_n[w] == pytest.approx(slow.bump_stop_peak_n[w], rel=1e-9, abs=1e-9)


def test_the_linear_run_in_one_block_is_the_general_stepping(monkeypatch):
    car = load_car(HALF)
    t = np.arange(0.0, 1.0, DT)
    roads = np.vstack([0.04 * np.sin(7.0 * t), 0.04 * np.sin(7.0 * t - 1.0)])
    fast = simulate_contact(car_contact(car), t, roads, unilateral=False)
    _general(monkeypatch)
    slow = simulate_contact(car_contact(car), t, roads, unilateral=False)
    for name, series in slow.outputs.items():
        np.testing.assert_allclose(fast.outputs[name], series, rtol=0, atol=1e-10 * np.abs(series).max() + 1e-300)


def test_the_pair_is_both_runs_and_fits_the_step():
    car = load_car(HALF)
    test = RoadTest(height=0.08, length=1.0, duration=1.0)
    run, linear = simulate_car_pair(car, test, free_travel=0.05)
    for got, want in ((run, simulate_car(car, test, free_travel=0.05)), (linear, simulate_car(car, test, linear=True))):
        assert (got.contact, got.free_travel, got.test) == (want.contact, want.free_travel, want.test)
        for name, series in want.run.outputs.items():
            np.testing.assert_array_equal(got.run.outputs[name], series)
    coarse = RoadTest(dt=0.02, duration=1.0)  # longer than a tenth of the wheel hop's period
    with pytest.raises(InerterLabError) as err:
        simulate_car_pair(car, coarse)
    assert err.value.field == "dt"
    run, linear = simulate_car_pair(car, coarse, fit_step=True)
    assert run.test.dt == linear.test.dt == time_step(car, coarse.dt) < coarse.dt
