"""The polynomial toolkit (core.rational.poly) against numpy.polynomial, an independent implementation."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import polynomial as P

from core.rational import poly


@pytest.mark.parametrize("seed", range(20))
def test_sum_difference_product_and_derivative_are_numpy_polynomials(seed):
    rng = np.random.default_rng(seed)
    p, q = rng.normal(size=rng.integers(1, 8)), rng.normal(size=rng.integers(1, 8))
    np.testing.assert_allclose(poly.add(p, q), P.polyadd(p, q))
    np.testing.assert_allclose(poly.sub(p, q), P.polysub(p, q))
    np.testing.assert_allclose(poly.mul(p, q), P.polymul(p, q))
    np.testing.assert_allclose(poly.derivative(p), P.polyder(p) if len(p) > 1 else [0.0])


@pytest.mark.parametrize("seed", range(20))
def test_trim_drops_only_the_highest_powers_at_rounding_size(seed):
    rng = np.random.default_rng(seed)
    p = np.concatenate((rng.normal(size=4) + 3.0, rng.normal(size=3) * 1e-15, np.zeros(2)))
    np.testing.assert_array_equal(poly.trim(p), p[:7])  # exact zeros only by default
    rtol = 1e-12
    np.testing.assert_array_equal(poly.trim(p, rtol), P.polytrim(p, rtol * np.abs(p).max()))
    assert len(poly.trim(p, rtol)) == 4


def test_trim_of_zero_and_lowest_power():
    np.testing.assert_array_equal(poly.trim([0.0, 0.0]), [0.0])
    assert poly.lowest_power([0.0, 0.0, 3.0, 1.0]) == 2
    assert poly.lowest_power([0.0, 0.0]) == 2
    assert poly.lowest_power([1.0]) == 0


@pytest.mark.parametrize("seed", range(20))
def test_the_list_fast_path_equals_the_numpy_toolkit(seed):
    rng = np.random.default_rng(seed)
    p, q = (rng.normal(size=rng.integers(1, 8)).tolist() for _ in range(2))
    p[rng.integers(len(p))] = 0.0  # list_mul skips zero coefficients: they must still count
    np.testing.assert_allclose(poly.list_mul(p, q), poly.mul(p, q))
    np.testing.assert_allclose(poly.list_add(p, q), poly.add(p, q))
    np.testing.assert_allclose(poly.list_sub(p, q), poly.sub(p, q))
    np.testing.assert_allclose(poly.list_scale(p, 2.5), 2.5 * np.asarray(p))
    np.testing.assert_allclose(poly.list_shift(p, 3), poly.mul(p, [0.0, 0.0, 0.0, 1.0]))
    assert all(type(v) is float for v in poly.list_mul(p, q))


def test_divide_by_s_only_when_the_constant_term_is_rounding():
    assert poly.divide_by_s([1e-12, 2.0, 3.0], scale=3.0) == [2.0, 3.0]
    assert poly.divide_by_s([1e-6, 2.0, 3.0], scale=3.0) is None
    assert poly.divide_by_s([0.0], scale=1.0) == [0.0]
