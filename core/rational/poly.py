"""The engine's polynomial toolkit: ascending coefficients (p[k] is the coefficient of s**k), as
numpy.polynomial and the admittance contracts (``pr``, ``realise``, ``identify``) write them.

One trim, one sum, one derivative for every module, and one order: the ride polynomials
(:mod:`core.ride`), the H2 norm and Wk (:mod:`core.rational.h2`), the chain of lags
(:mod:`core.road.simulate`), the catalogue's closed forms and every admittance are ascending.
Descending coefficients remain only where a library or the paper fixes them, and are reversed at
that edge: python-control's and ``np.polyval``'s transfer functions (:mod:`core.rational.response`,
``Network.node_transfers``, Eq. (20)'s coefficients in ``core.quarter_car.model``) and the
browser's Horner loop (``assets/00-math.js``, fed by ``pages/_explorer_figures``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

ArrayLike = Sequence[float] | np.ndarray


def add(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """p + q for polynomials of any lengths."""
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    if len(p) < len(q):
        p, q = q, p
    out = p.copy()
    out[: len(q)] += q
    return out


def sub(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """p - q for polynomials of any lengths."""
    return add(p, -np.asarray(q, dtype=float))


def mul(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """p q."""
    return np.convolve(np.asarray(p, dtype=float), np.asarray(q, dtype=float))


def derivative(p: ArrayLike) -> np.ndarray:
    """dp/ds ([0] for a constant)."""
    p = np.asarray(p, dtype=float)
    return p[1:] * np.arange(1, len(p)) if len(p) > 1 else np.zeros(1)


def trim(p: ArrayLike, rtol: float = 0.0) -> np.ndarray:
    """p without its highest-power coefficients of size at most ``rtol`` times the largest (exact
    zeros with the default); the zero polynomial is ``[0.0]``.

    Parameters
    ----------
    p : array_like
        Ascending coefficients.
    rtol : float
        Relative size [-] below which a leading coefficient is rounding noise (0: exact zeros only).
    """
    # Plain floats: these polynomials have a few coefficients, where numpy's calls cost more than the work.
    values = np.asarray(p, dtype=float).ravel().tolist()
    size = max(map(abs, values), default=0.0)
    if not size > 0.0:
        return np.zeros(1)
    limit = rtol * size
    end = len(values)
    while end > 1 and not abs(values[end - 1]) > limit:
        end -= 1
    return np.array(values[:end])


def lowest_power(p: ArrayLike) -> int:
    """The power of s that divides p: the index of its first non-zero coefficient (len(p) for 0)."""
    nz = np.flatnonzero(np.asarray(p))
    return int(nz[0]) if nz.size else len(p)


# Plain lists, for the optimisers' inner loops: a quarter car's polynomials have degree <= 12, where
# list arithmetic beats numpy's call overhead about tenfold (benchmarks/bench_catalogue.py). The same
# operations as above, ascending too; tests/core/test_poly.py holds each equal to its numpy twin.

def list_mul(p: Sequence[float], q: Sequence[float]) -> list[float]:
    """p q, as a list."""
    out = [0.0] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        if x:
            for j, y in enumerate(q):
                out[i + j] += x * y
    return out


def list_add(p: Sequence[float], q: Sequence[float]) -> list[float]:
    """p + q, as a list."""
    if len(p) < len(q):
        p, q = q, p
    out = list(p)
    for i, y in enumerate(q):
        out[i] += y
    return out


def list_sub(p: Sequence[float], q: Sequence[float]) -> list[float]:
    """p - q, as a list."""
    return list_add(p, [-y for y in q])


def list_scale(p: Sequence[float], k: float) -> list[float]:
    """k p, as a list."""
    return [k * x for x in p]


def list_shift(p: Sequence[float], power: int) -> list[float]:
    """p(s) s**power, as a list."""
    return [0.0] * power + list(p)


# A constant term this small beside the polynomial's own size is rounding of an exact zero.
ZERO_RTOL = 1e-9


def divide_by_s(p: Sequence[float], scale: float) -> list[float] | None:
    """p / s when p's constant term is zero to rounding (at most ``ZERO_RTOL * scale``), else None."""
    if abs(p[0]) > ZERO_RTOL * scale:
        return None
    return list(p[1:]) or [0.0]
