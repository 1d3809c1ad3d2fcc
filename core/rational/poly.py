"""The engine's polynomial toolkit: ascending coefficients (p[k] is the coefficient of s**k), as
numpy.polynomial and the admittance contracts (``pr``, ``realise``, ``identify``) write them.

One trim, one sum, one derivative for every module; a caller that holds descending coefficients
(python-control's order, which the transfer-function API of :mod:`core.rational.response` keeps)
reverses at its edge.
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
    p = np.asarray(p, dtype=float)
    if not np.any(p):
        return np.zeros(1)
    kept = np.flatnonzero(np.abs(p) > rtol * np.abs(p).max())
    return p[: kept[-1] + 1]


def lowest_power(p: ArrayLike) -> int:
    """The power of s that divides p: the index of its first non-zero coefficient (len(p) for 0)."""
    nz = np.flatnonzero(np.asarray(p))
    return int(nz[0]) if nz.size else len(p)
