"""The positive-real test: is Y(s) the admittance of a passive strut (Smith 2002)?

A real rational Y is positive real (PR) exactly when

1. Y has no pole in Re s > 0;
2. every pole on the imaginary axis, 0 and infinity included, is simple with a real positive
   residue (at s = jw0: n(jw0) / d'(jw0); at 0: n(0) / d'(0); at infinity: lim Y(s) / s);
3. Re Y(jw) >= 0 for every real w.

Condition 3 is decided exactly, not by sampling: Re Y(jw) = E(w^2) / |d(jw)|^2 with E the even
part of n(s) d(-s), a polynomial in x = w^2. E keeps one sign between consecutive real roots, so
E >= 0 on [0, inf) exactly when it is >= 0 at one point of each interval its positive real roots
cut: 0, the midpoints, and a point past the last root. A negative value there is the witness.

Floating point enters in two stated places: a root counts as on the imaginary axis when
|Re r| <= :data:`AXIS_TOL` |r| (in E, a root is real when |Im x| <= AXIS_TOL |x|), a coefficient of E
and a value E(x) count as zero within :data:`SIGN_TOL` times their rounding scale (the same sums
with every product counted positive), so terms that cancel exactly (Re Y of b || (c -- k) is
constant over w^2 to first order) and a double root of E (Re Y touching 0) give no false violation.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError
from core.rational.response import companion_roots
from core.synthesis.admittance import Admittance

#: Relative distance of a root from the imaginary axis (or of a root of E from the real line) under which it is on it.
AXIS_TOL = 1e-9
#: Relative distance under which roots near the imaginary axis are one multiple root.
CLUSTER_TOL = 1e-5
#: Relative size under which a value of E(w^2) is zero, not negative.
SIGN_TOL = 1e-10


@dataclass(frozen=True)
class PRVerdict:
    """The answer of :func:`pr_test`.

    Attributes
    ----------
    positive_real : bool
    reason : str or None
        Why not, in words; None when PR.
    witness_hz : float or None
        A frequency [Hz] where Re Y(jw) < 0, when that is the reason; else None.
    """

    positive_real: bool
    reason: str | None = None
    witness_hz: float | None = None

    def to_dict(self) -> dict:
        """``{"positive_real", "reason", "witness_hz"}`` (the ``pr`` command's document)."""
        return {"positive_real": self.positive_real, "reason": self.reason, "witness_hz": self.witness_hz}


def check_infinity_and_zero(y: Admittance) -> None:
    """Refuse a multiple pole at s = 0 or at infinity: no such Y is an admittance one could test."""
    if y.pole_order_at_zero >= 2:
        raise InerterLabError(f"Y has a pole of order {y.pole_order_at_zero} at s = 0 (the denominator's "
                              "lowest coefficients vanish); a strut's pole at 0 is simple (a spring)", field="den")
    if y.pole_order_at_infinity >= 2:
        raise InerterLabError(f"Y has a pole of order {y.pole_order_at_infinity} at infinity (deg num - deg den "
                              f"= {y.pole_order_at_infinity}); a strut's pole at infinity is simple (an inerter)",
                              field="num")


def even_part(num: np.ndarray, den: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """E(x), ascending in x = w^2, with Re Y(jw) = E(w^2) / |d(jw)|^2, and its rounding scale.

    E is the even part of n(s) d(-s) at s = jw: the coefficient of s^{2i} times (-1)^i. The scale
    is the same sum of products with every term counted positive; a coefficient of E below
    :data:`SIGN_TOL` times its scale is rounding left from terms that cancel, and is set to 0.
    """
    flip = np.asarray(den, dtype=float) * (-1.0) ** np.arange(len(den))
    prod = P.polymul(num, flip)
    even = prod[::2] * (-1.0) ** np.arange(len(prod[::2]))
    scale = P.polymul(np.abs(num), np.abs(den))[::2]
    even[np.abs(even) <= SIGN_TOL * scale] = 0.0
    return even, scale


def _real_positive_roots(e: np.ndarray) -> np.ndarray:
    """The real roots x > 0 of E (ascending coefficients), sorted."""
    if len(e) < 2 or not np.any(e[1:]):
        return np.empty(0)
    nz = np.flatnonzero(e)
    e = e[: nz[-1] + 1]
    roots = companion_roots(e)
    real = roots[np.abs(roots.imag) <= AXIS_TOL * np.maximum(np.abs(roots), 1e-300)].real
    return np.sort(real[real > 0])


def negative_real_part(num: np.ndarray, den: np.ndarray) -> float | None:
    """An angular frequency w [rad/s] with Re Y(jw) < 0, or None when Re Y(jw) >= 0 for all w."""
    e, e_scale = even_part(num, den)
    roots = _real_positive_roots(e)
    points = [0.0]
    if roots.size:
        points += [0.5 * (a + b) for a, b in zip(np.concatenate(([0.0], roots[:-1])), roots)]
        points.append(2.0 * roots[-1] + 1.0)
    else:
        points.append(1.0)
    for x in points:
        value = P.polyval(x, e)
        scale = P.polyval(x, e_scale)
        if value < -SIGN_TOL * scale:
            return math.sqrt(x)
    return None


def negative_bands(num: np.ndarray, den: np.ndarray) -> tuple[tuple[float, float], ...]:
    """The frequency bands [Hz] where Re Y(jw) < 0, exactly: the intervals of x = w^2 between
    consecutive real roots of E (0 and infinity the ends) where E is negative (``()`` when none).

    Parameters
    ----------
    num, den : array_like
        Y's ascending coefficients.

    Returns
    -------
    tuple of (float, float)
        ``(f_low, f_high)`` [Hz] each, ``f_high`` ``inf`` for a band that runs on for ever.
    """
    e, e_scale = even_part(np.asarray(num, dtype=float), np.asarray(den, dtype=float))
    edges = [0.0, *_real_positive_roots(e), math.inf]
    bands = []
    for lo, hi in itertools.pairwise(edges):
        x = 0.5 * (lo + hi) if math.isfinite(hi) else 2.0 * lo + 1.0
        if P.polyval(x, e) < -SIGN_TOL * P.polyval(x, e_scale):
            if bands and bands[-1][1] == math.sqrt(lo) / (2 * math.pi):  # a double root of E inside a band
                bands[-1] = (bands[-1][0], math.sqrt(hi) / (2 * math.pi))
            else:
                bands.append((math.sqrt(lo) / (2 * math.pi), math.sqrt(hi) / (2 * math.pi)))
    return tuple(bands)


def axis_poles(den: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The roots of d: in Re s > 0; on the imaginary axis with Im >= 0 (see :data:`AXIS_TOL`); and
    those near the axis that come in clusters (a multiple root, which rounding splits by about
    eps^(1/m) of its size, :data:`CLUSTER_TOL`)."""
    if len(den) < 2:
        return (np.empty(0),) * 3
    roots = companion_roots(np.asarray(den, dtype=float))
    size = np.maximum(np.abs(roots), 1e-300)
    near = np.abs(roots.real) <= CLUSTER_TOL * size
    gaps = np.abs(roots[:, None] - roots[None, :]) <= CLUSTER_TOL * size[:, None]
    clustered = near & (gaps.sum(axis=1) > 1) & (np.abs(roots) > 0)
    on_axis = np.abs(roots.real) <= AXIS_TOL * size
    return (roots[(roots.real > 0) & ~on_axis & ~clustered], roots[on_axis & ~clustered & (roots.imag >= -AXIS_TOL * size)],
            roots[clustered])


def pr_test(y: Admittance) -> PRVerdict:
    """Whether ``y`` is positive real, exactly (see the module docstring for the conditions).

    Parameters
    ----------
    y : Admittance
        Force per relative velocity [N*s/m], normalised.

    Returns
    -------
    PRVerdict
        ``positive_real``, the ``reason`` when not, and ``witness_hz`` [Hz] for Re Y(jw) < 0.

    Raises
    ------
    InerterLabError
        For a pole of order 2 or more at s = 0 or at infinity.
    """
    check_infinity_and_zero(y)
    if y.is_zero:
        return PRVerdict(True)
    num, den = np.array(y.num), np.array(y.den)
    rhp, axis, multiple = axis_poles(den)
    if multiple.size:
        w = abs(multiple[0].imag)
        return PRVerdict(False, f"Y has a multiple pole on the imaginary axis at s = ±{w:.6g}j rad/s "
                                f"({w / (2 * math.pi):.6g} Hz)")
    if rhp.size:
        r = rhp[np.argmax(rhp.real)]
        return PRVerdict(False, f"Y has a pole in the right half-plane at s = {_fmt(r)} rad/s: unstable, not passive")
    dd = P.polyder(den)
    for p in axis:
        w = abs(p.imag)
        where = "s = 0" if w == 0 else f"s = ±{w:.6g}j rad/s ({w / (2 * math.pi):.6g} Hz)"
        p = 1j * p.imag
        slope = P.polyval(p, dd)
        if abs(slope) <= 1e-9 * P.polyval(abs(p), np.abs(dd)):
            return PRVerdict(False, f"Y has a multiple pole on the imaginary axis at {where}")
        residue = P.polyval(p, num) / slope
        if abs(residue.imag) > 1e-6 * abs(residue) or residue.real <= 0:
            return PRVerdict(False, f"the residue of Y at its pole {where} is {_fmt(residue)}, not real and positive")
    if y.pole_order_at_infinity == 1 and num[-1] / den[-1] <= 0:
        return PRVerdict(False, f"the residue of Y at its pole at infinity is {num[-1] / den[-1]:.6g}, not positive")
    w = negative_real_part(num, den)
    if w is not None:
        value = complex(y(1j * w)).real
        return PRVerdict(False, f"Re Y(jw) < 0 at w = {w:.6g} rad/s ({w / (2 * math.pi):.6g} Hz): "
                                f"Re Y = {value:.6g} N*s/m, the strut would give energy out there", w / (2 * math.pi))
    return PRVerdict(True)


def _fmt(z: complex) -> str:
    return f"{z.real:.6g}{z.imag:+.6g}j" if z.imag else f"{z.real:.6g}"
