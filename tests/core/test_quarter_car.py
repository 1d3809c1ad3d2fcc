"""S1 and S2 as networks against the paper's closed forms Eq. (17) and Eq. (20)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from core.errors import InerterLabError
from core.quarter_car.model import (
    VEHICLE_PARAMS,
    QuarterCar, closed_form_transfer, dmf_closed_form, network, paper_eq15_tyre_force, quarter_car_band_peak,
    quarter_car_polynomials,
)
from core.rational.response import band_peak, frequency_response

F_HZ = np.linspace(0.0, 50.0, 1001)
S = 2j * np.pi * F_HZ[1:]


def printed_dmf(layout, car, s=S):
    """Eq. (17) or (20) as printed, in extended precision at the very s the network is solved at.

    In float64 the printed product minus a square loses ~1e-10 near a lightly damped resonance
    (hypothesis found c = 0, b = 657 kg); the reference must be finer than the bound it checks.
    """
    return np.abs(closed_form_transfer(layout, car, s.astype(np.clongdouble))).astype(float)

cars = st.builds(
    QuarterCar,
    m1=st.floats(1.0, 200.0), m2=st.floats(50.0, 2000.0), k1=st.floats(1e4, 1e6),
    k2=st.floats(1e3, 5e5), c=st.floats(0.0, 5e4), b=st.floats(0.0, 3000.0),
)


def assert_solve_matches(net, reference):
    """The nodal solve equals the reference to 1e-10, or to what float64 can promise at that s.

    A linear solve's relative error is bounded by eps times the condition number of K_ff(s); next
    to an undamped resonance (c = 0) that number passes 1e6 and no float64 solve meets 1e-10 there
    (hypothesis: c = 0, b = 732 kg gave 4.8e-9 at DMF 2.8e6). The bound follows the conditioning.
    """
    h = np.abs(net.solve(S))
    k = net.stiffness_matrix(S)
    free = [i - 1 for i in net.free_nodes]
    k_ff = k[:, free][:, :, free]
    # The 2-norm condition number (an SVD a frequency, most of this check's time) only where it can
    # pass 1e-10 / (64 eps): it is at most the Frobenius one, which an inverse gives, so elsewhere the
    # bound is 1e-10 whatever the SVD would say.
    cond = np.linalg.cond(k_ff, "fro")
    near = ~(cond <= 1e-10 / (64 * np.finfo(float).eps))
    cond[near] = np.linalg.cond(k_ff[near]) if near.any() else cond[near]
    rtol = np.maximum(1e-10, 64 * np.finfo(float).eps * cond)
    assert np.all(np.abs(h - reference) <= rtol * np.abs(reference)), np.max(np.abs(h - reference) / reference / rtol)


@settings(max_examples=200, deadline=None)
@given(cars)
def test_network_solve_equals_eq20(car):
    assert_solve_matches(network("S2", car), printed_dmf("S2", car))


@settings(max_examples=200, deadline=None)
@given(cars)
def test_network_solve_equals_eq17(car):
    car = QuarterCar(car.m1, car.m2, car.k1, car.k2, car.c, 0.0)
    assert_solve_matches(network("S1", car), printed_dmf("S1", car))


def test_the_solve_bound_is_tight_away_from_resonance():
    # Damped, far from any pole: the conditioning term stays below 1e-10, so the bound is the strict one.
    net = network("S2", QuarterCar(c=9019.0, b=214.2))
    k = net.stiffness_matrix(S)
    free = [i - 1 for i in net.free_nodes]
    assert np.max(64 * np.finfo(float).eps * np.linalg.cond(k[:, free][:, :, free])) < 1e-10
    assert_solve_matches(net, printed_dmf("S2", QuarterCar(c=9019.0, b=214.2)))


@settings(max_examples=100, deadline=None)
@given(cars)
def test_network_polynomials_equal_expanded_eq20(car):
    num, den = network("S2", car).transfer_polynomials()
    e_num, e_den = quarter_car_polynomials(car.m1, car.m2, car.k1, car.k2, car.c, car.b)
    num = np.pad(num, (len(e_num) - len(num), 0))  # the network drops zero leading terms
    # Same polynomial up to a common factor; compare normalised by the constant terms.
    np.testing.assert_allclose(num / den[-1], e_num / e_den[-1], rtol=1e-12)
    np.testing.assert_allclose(den / den[-1], e_den / e_den[-1], rtol=1e-12)


def test_float64_closed_form_is_the_printed_formula():
    car = QuarterCar(c=9019.0, b=214.2)
    np.testing.assert_allclose(dmf_closed_form("S2", car, F_HZ[1:]), printed_dmf("S2", car), rtol=1e-12)
    car = QuarterCar(c=7967.0)
    np.testing.assert_allclose(dmf_closed_form("S1", car, F_HZ[1:]), printed_dmf("S1", car), rtol=1e-12)


def test_dmf_at_zero_frequency_is_one():
    for layout, car in (("S1", QuarterCar()), ("S2", QuarterCar(c=9019.0, b=214.2))):
        num, den = network(layout, car).transfer_polynomials()
        assert frequency_response(num, den, [0.0]).dmf[0] == pytest.approx(1.0, rel=1e-14)


def test_s2_with_zero_inertance_is_s1():
    car = QuarterCar(c=8000.0)
    s1 = network("S1", car)
    s2 = network("S2", car)
    np.testing.assert_allclose(np.abs(s2.solve(2j * np.pi * F_HZ)), np.abs(s1.solve(2j * np.pi * F_HZ)), rtol=1e-13)


def test_inerter_lowers_the_paper_peak():
    # Tab. 2 row 1: the printed S2 parameters beat the printed S1 ones (Fig. 9).
    s1 = band_peak(*network("S1", QuarterCar(k2=50e3, c=7967.0)).transfer_polynomials(), 0, 50)
    s2 = band_peak(*network("S2", QuarterCar(k2=50e3, c=9019.0, b=214.2)).transfer_polynomials(), 0, 50)
    assert s2.J < 0.85 * s1.J


def test_fast_s2_peak_equals_general_method():
    rng = np.random.default_rng(7)
    for _ in range(500):
        m1, m2 = rng.uniform(5, 100), rng.uniform(100, 1000)
        k1, k2 = rng.uniform(5e4, 5e5), rng.uniform(1e4, 2e5)
        c, b = 10 ** rng.uniform(1, 5), rng.choice([0.0, rng.uniform(0, 2000)])
        fmin = rng.choice([0.0, rng.uniform(0, 5)])
        fmax = fmin + rng.uniform(0.5, 60)
        J, f = quarter_car_band_peak(m1, m2, k1, k2, c, b, fmin, fmax)
        peak = band_peak(*quarter_car_polynomials(m1, m2, k1, k2, c, b), fmin, fmax)
        assert J == pytest.approx(peak.J, rel=1e-10)


def test_eq15_as_printed_is_not_a_force():
    # k1 times a velocity: the printed Eq. (15) term scales with velocity, a spring force does not.
    assert paper_eq15_tyre_force(230e3, 0.2, 0.1) == pytest.approx(230e3 * 0.1)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"m1": 0.0}, "m1"), ({"m2": -350.0}, "m2"), ({"k1": 0.0}, "k1"), ({"k2": -1.0}, "k2"),
        ({"c": -5.0}, "c (the suspension damping) must be >= 0"), ({"b": -1.0}, "b (the inertance"),
        ({"m1": float("nan")}, "finite"), ({"k2": float("inf")}, "finite"), ({"c": "abc"}, "number"),
        ({"k2": 1e30}, "k2 (the suspension stiffness) must be > 1 and <= 1e+07"),
    ],
)
def test_invalid_parameters_are_named(kwargs, words):
    with pytest.raises(InerterLabError, match=None) as info:
        QuarterCar(**kwargs)
    assert words in str(info.value)
    assert info.value.field == next(iter(kwargs))


@pytest.mark.parametrize("name", list(VEHICLE_PARAMS))
def test_each_vehicle_parameter_is_accepted_at_its_range_ends_and_refused_beyond(name):
    p = VEHICLE_PARAMS[name]
    base = {"b": 0.0}
    top = p.maximum
    QuarterCar(**{**base, name: top})
    with pytest.raises(InerterLabError) as info:
        QuarterCar(**{**base, name: top * 1.01})
    assert info.value.field == name and f"<= {top:g}" in str(info.value)
    bottom = p.minimum * 1.01 if p.positive else p.minimum
    QuarterCar(**{**base, name: bottom})
    with pytest.raises(InerterLabError):
        QuarterCar(**{**base, name: p.minimum if p.positive else -1e-9})


def test_s1_refuses_an_inerter():
    with pytest.raises(InerterLabError, match="S2"):
        network("S1", QuarterCar(b=10.0))
    with pytest.raises(InerterLabError, match="unknown layout"):
        network("S3", QuarterCar())
