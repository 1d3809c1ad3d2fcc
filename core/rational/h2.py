"""Exact H2 norms of rational transfer functions, and ISO 2631-1's Wk weighting as one.

||H||_2^2 = (1/2 pi) integral |H(j w)|^2 dw by Åström's polynomial (Routh-table) algorithm: exact
arithmetic on the coefficients, never a sampled sum. Plain Python floats: a quarter car's norm is a
few microseconds, the optimisers' inner loop.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.polynomial import polynomial as P

from core.rational.poly import list_mul


# ISO 2631-1 Annex A, Wk: band limits f1, f2 (Butterworth, Q = 1/sqrt 2), a-v transition f3, f4, Q4,
# upward step f5, Q5, f6, Q6 [Hz]. The step is normalised to 1 at high frequency (its DC gain is
# (f5/f6)^2), which is what ISO 2631-1's Table 3 tabulates (|Wk| = 0.482 at 1 Hz, 1.054 at 6.3 Hz).
WK_CONSTANTS = {"f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "Q4": 0.63,
                "f5": 2.37, "Q5": 0.91, "f6": 3.35, "Q6": 0.91}


def wk_polynomials() -> tuple[tuple[float, ...], tuple[float, ...]]:
    """ISO 2631-1 Wk (vertical, seated) as one rational filter, ascending powers of s [rad/s].

    Wk = Hh Hl Ht Hs: high-pass s^2/(s^2 + sqrt2 w1 s + w1^2), low-pass w2^2/(s^2 + sqrt2 w2 s + w2^2),
    a-v transition (1 + s/w3)/(1 + s/(Q4 w4) + s^2/w4^2) and upward step
    (s^2 + w5 s/Q5 + w5^2)/(s^2 + w6 s/Q6 + w6^2), w = 2 pi f.

    Returns
    -------
    num, den : tuple of float
        Degree 5 over degree 8.
    """
    w = {k: 2.0 * math.pi * v for k, v in WK_CONSTANTS.items() if k.startswith("f")}
    q4, q5, q6 = WK_CONSTANTS["Q4"], WK_CONSTANTS["Q5"], WK_CONSTANTS["Q6"]
    r2 = math.sqrt(2.0)
    w1, w2, w3, w4, w5, w6 = (w[f"f{i}"] for i in range(1, 7))
    num = list_mul(list_mul(list_mul([0.0, 0.0, 1.0], [w2 * w2]), [w4 * w4, w4 * w4 / w3]),
                   [w5 * w5, w5 / q5, 1.0])
    den = list_mul(list_mul(list_mul([w1 * w1, r2 * w1, 1.0], [w2 * w2, r2 * w2, 1.0]),
                            [w4 * w4, w4 / q4, 1.0]), [w6 * w6, w6 / q6, 1.0])
    return tuple(num), tuple(den)


#: Wk's numerator and denominator, ascending powers of s.
WK_NUM, WK_DEN = wk_polynomials()


def wk_weighting(f_hz: np.ndarray) -> np.ndarray:
    """|Wk| of ISO 2631-1 at ``f_hz`` [Hz] [-]."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return np.abs(P.polyval(s, WK_NUM) / P.polyval(s, WK_DEN))


def h2_norm_squared(num: Sequence[float], den: Sequence[float]) -> float:
    """||N/D||_2^2 = (1/2 pi) integral |N(jw)/D(jw)|^2 dw, exactly (Åström's algorithm).

    Åström, *Introduction to Stochastic Control Theory* (1970), Ch. 5 Thm 2.2: the Routh table of D
    gives alpha_k, the same reduction of N gives beta_k, and the integral is sum beta_k^2 / (2 alpha_k).
    Where the coefficients span more than doubles' exponent range allows, frequencies are first
    scaled by w = (d_n / d_0)^(1/n) (the steps are homogeneous in s, so nothing else changes).

    Parameters
    ----------
    num, den : sequence of float
        Ascending powers of s, as everywhere in the engine (Åström's table runs from the highest
        power, so they are reversed on entry).

    Returns
    -------
    float
        The squared norm [unit^2 * rad/s]; ``inf`` when D is not Hurwitz (an undamped or unstable
        mode, e.g. c = 0) or N/D is not strictly proper; 0 for N = 0.
    """
    den = list(den)[::-1]
    while den and den[0] == 0.0:
        den.pop(0)
    num = list(num)[::-1]
    while num and num[0] == 0.0:
        num.pop(0)
    n = len(den) - 1
    if not num:
        return 0.0
    if n < 1 or len(num) > n:
        return math.inf
    lead = den[0]
    ratio = den[-1] / lead
    if ratio <= 0.0:
        return math.inf
    if 1e-60 < ratio < 1e60 and 1e-100 < abs(lead) < 1e100:
        # The Routh steps are homogeneous in s: scaling changes nothing but the exponent range.
        w = 1.0
        a = [*den, 0.0, 0.0]
        b = [0.0] * (n - len(num)) + num
        b.append(0.0)
        if lead < 0.0:
            a = [-x for x in a]
    else:
        # s = w sigma: the coefficient of s^(n-i) in D gains w^(n-i), of s^(n-1-j) in N w^(n-1-j),
        # all / (lead w^n), so that no power overflows.
        w = ratio ** (1.0 / n)
        inv = 1.0 / w
        a, f = [], 1.0 / lead
        for d in den:
            a.append(d * f)
            f *= inv
        a += (0.0, 0.0)
        off = n - len(num)  # N padded to n coefficients b_1 .. b_n
        b, f = [0.0] * off, inv ** (off + 1) / lead
        for c in num:
            b.append(c * f)
            f *= inv
        b.append(0.0)
    # The Routh table in place: A_{k-1} = A_odd + (A_even - alpha s A_odd) and B_{k-1} = B_k - beta A_odd,
    # i.e. a_i <- a_{i+1} (- alpha a_{i+2} for odd i) and b_i <- b_{i+1} (- beta a_{i+2} for odd i).
    total = 0.0
    for k in range(n, 0, -1):
        a0, a1 = a[0], a[1]
        if not a1 > 0.0:  # Routh: D is not Hurwitz (an undamped or unstable mode)
            return math.inf
        alpha = a0 / a1
        b0 = b[0]
        beta = b0 / a1
        total += beta * b0 / (2.0 * a0)
        for i in range(k - 1):
            b[i] = b[i + 1] - beta * a[i + 2] if i & 1 else b[i + 1]
        for i in range(k):
            a[i] = a[i + 1] - alpha * a[i + 2] if i & 1 else a[i + 1]
        a[k] = 0.0
    return total * w



def h2_quartic(b1: float, b2: float, b3: float, b4: float,
                a0: float, a1: float, a2: float, a3: float, a4: float) -> float:
    """:func:`h2_norm_squared` of (b1 s^3 + b2 s^2 + b3 s + b4) / (a0 s^4 + ... + a4), unrolled.

    The same Routh-table steps in scalar arithmetic (a0 > 0 assumed): the optimisers' inner loop.
    """
    if not (a1 > 0.0 and a4 > 0.0):
        return math.inf
    alpha = a0 / a1
    beta = b1 / a1
    total = beta * b1 / (2.0 * a0)
    b3 -= beta * a3
    c1 = a2 - alpha * a3
    if not c1 > 0.0:
        return math.inf
    alpha = a1 / c1
    beta = b2 / c1
    total += beta * b2 / (2.0 * a1)
    b4 -= beta * a4
    c2 = a3 - alpha * a4
    if not c2 > 0.0:
        return math.inf
    beta = b3 / c2
    total += beta * b3 / (2.0 * c1)
    beta = b4 / a4
    return total + beta * b4 / (2.0 * c2)


