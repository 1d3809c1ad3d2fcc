"""The exact band peak against brute force, narrow peaks, undamped resonances and the grid API."""

import math

import numpy as np
import pytest

from core.cli.response import peak_document
from core.serialize import json_ready
from hypothesis import example, given, settings
from hypothesis import strategies as st

from core.errors import InerterLabError
from core.quarter_car.model import QuarterCar, network, quarter_car_polynomials
from core.rational.response import (
    band_peak, band_peak_batch, evaluate, frequency_grid, frequency_response, local_maxima,
    transfer_function,
)
from tests.core.conftest import brute_force_peak


@settings(max_examples=60, deadline=None)
@given(
    m1=st.floats(10, 100), m2=st.floats(100, 1000), k1=st.floats(5e4, 5e5), k2=st.floats(1e4, 2e5),
    c=st.floats(300, 3e4), b=st.floats(0, 1500), fmin=st.floats(0, 3), width=st.floats(1, 50),
)
@example(m1=10.0, m2=100.0, k1=410667.0, k2=15062.0, c=431.0, b=1339.0, fmin=3.0, width=8.0)
def test_peak_equals_dense_brute_force(m1, m2, k1, k2, c, b, fmin, width):
    num, den = quarter_car_polynomials(m1, m2, k1, k2, c, b)
    peak = band_peak(num, den, fmin, fmin + width)
    ref, f_ref = brute_force_peak(num, den, fmin, fmin + width)
    # J is attained at its frequency and no lower than the brute force, whose bounded refinement can
    # stop a hair below a flat maximum (1.2e-9 below in the example; 50-digit arithmetic agrees with J).
    assert abs(evaluate(num, den, np.array([peak.f_peak_hz]))[0]) == pytest.approx(peak.J, rel=1e-12)
    assert ref * (1 - 1e-12) <= peak.J <= ref * (1 + 1e-8)
    assert not peak.unbounded
    assert fmin <= peak.f_peak_hz <= fmin + width


def test_narrow_lightly_damped_peak_that_a_grid_steps_over():
    # c = 1 N*s/m: the body resonance is ~1e-4 Hz wide; a 4,001-point grid misses most of it.
    num, den = quarter_car_polynomials(30, 350, 230e3, 50e3, 1.0, 0.0)
    peak = band_peak(num, den, 0.0, 50.0)
    grid = np.abs(evaluate(num, den, np.linspace(0, 50, 4001))).max()
    assert grid < 0.5 * peak.J
    # Reference: refine around the undamped natural frequency, from the eigenvalues of M^-1 K.
    m = np.diag([30.0, 350.0])
    k = np.array([[230e3 + 50e3, -50e3], [-50e3, 50e3]])
    f_n = np.sqrt(np.linalg.eigvals(np.linalg.solve(m, k)).real) / (2 * np.pi)
    f_body = f_n.min()
    f = np.linspace(f_body * (1 - 1e-4), f_body * (1 + 1e-4), 200001)
    ref = np.abs(evaluate(num, den, f)).max()
    assert peak.J == pytest.approx(ref, rel=1e-8)
    assert peak.f_peak_hz == pytest.approx(f_body, rel=1e-5)


def test_undamped_resonance_in_band_is_reported_unbounded():
    num, den = quarter_car_polynomials(30, 350, 230e3, 50e3, 0.0, 0.0)
    peak = band_peak(num, den, 0.0, 50.0)
    assert peak.unbounded and math.isinf(peak.J)
    m = np.diag([30.0, 350.0])
    k = np.array([[280e3, -50e3], [-50e3, 50e3]])
    f_n = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(m, k)).real) / (2 * np.pi))
    assert peak.f_peak_hz == pytest.approx(f_n[0], rel=1e-9) or peak.f_peak_hz == pytest.approx(f_n[1], rel=1e-9)
    assert json_ready(peak.to_dict()) == {"J": None, "f_peak_hz": peak.f_peak_hz, "unbounded": True}
    assert peak_document(peak) == {"J": None, "f_peak_hz": peak.f_peak_hz, "unbounded": True}
    # Below the first resonance the same network has a finite peak at the band's top edge.
    below = band_peak(num, den, 0.0, 0.9 * f_n[0])
    assert not below.unbounded
    assert below.f_peak_hz == pytest.approx(0.9 * f_n[0])
    assert below.J == pytest.approx(abs(evaluate(num, den, [0.9 * f_n[0]])[0]), rel=1e-12)


@pytest.mark.parametrize("b", [1e-65, 1e-20, 1e-9])
def test_rounding_level_inertance_is_s1(b):
    # A leading coefficient at rounding level must not wreck the root finding (found by hypothesis).
    s1 = band_peak(*quarter_car_polynomials(10, 100, 5e4, 1e4, 300, 0.0), 0.0, 2.0)
    tiny = band_peak(*quarter_car_polynomials(10, 100, 5e4, 1e4, 300, b), 0.0, 2.0)
    batch = band_peak_batch(*map(np.atleast_2d, quarter_car_polynomials(10, 100, 5e4, 1e4, 300, b)), 0.0, 2.0)[0][0]
    assert tiny.J == pytest.approx(s1.J, rel=1e-9) and batch == pytest.approx(s1.J, rel=1e-9)
    assert s1.J == pytest.approx(brute_force_peak(*quarter_car_polynomials(10, 100, 5e4, 1e4, 300, 0.0), 0.0, 2.0)[0], rel=1e-9)


def test_batch_equals_scalar_peaks():
    rng = np.random.default_rng(3)
    rows = [quarter_car_polynomials(30, 350, 230e3, 60e3, 10 ** rng.uniform(0, 5), b)
            for b in np.concatenate([np.zeros(20), rng.uniform(0, 1000, 200)])]
    num, den = map(np.array, zip(*rows))
    J, f = band_peak_batch(num, den, 0.5, 40.0)
    for i in range(len(rows)):
        peak = band_peak(num[i], den[i], 0.5, 40.0)
        assert J[i] == pytest.approx(peak.J, rel=1e-9)
        assert f[i] == pytest.approx(peak.f_peak_hz, rel=1e-6)


def test_local_maxima_of_the_paper_s2_are_two():
    num, den = quarter_car_polynomials(30, 350, 230e3, 50e3, 9019.0, 214.2)
    peaks = local_maxima(num, den, 0.0, 50.0)
    assert len(peaks) == 2
    for f, g in peaks:
        assert g == pytest.approx(brute_force_peak(num, den, f * 0.8, f * 1.2)[0], rel=1e-9)


def test_response_object_and_transfer_function():
    car = QuarterCar(c=9019.0, b=214.2)
    num, den = network("S2", car).transfer_polynomials()
    f = frequency_grid(0.0, 50.0, 2000)
    resp = frequency_response(num, den, f)
    assert resp.f_hz.shape == resp.dmf.shape == resp.phase_deg.shape == (2000,)
    assert resp.f_hz[0] == 0.0 and resp.f_hz[-1] == 50.0
    tf = transfer_function(num, den)
    mag = np.abs(tf(2j * np.pi * f[1:]))
    np.testing.assert_allclose(mag, resp.dmf[1:], rtol=1e-12)
    assert resp.phase_deg[0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize(
    "fmin, fmax, n, words",
    [(5.0, 1.0, 10, "below fmax"), (-1.0, 5.0, 10, ">= 0"), (0.0, float("nan"), 10, "finite"),
     (0.0, 5.0, 1, "n must be"), (0.0, 5.0, 2.5, "n must be"), (2.0, 2.0, 10, "below fmax")],
)
def test_bad_band_and_grid(fmin, fmax, n, words):
    with pytest.raises(InerterLabError) as info:
        frequency_grid(fmin, fmax, n)
    assert words in str(info.value)
