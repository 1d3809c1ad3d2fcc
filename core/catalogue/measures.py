"""The quarter car with any strut, in closed polynomial form, and its measures: fast enough to optimise.

With the strut's dynamic stiffness Z(s) = n(s)/d(s) (force over deflection; k, c s and b s^2 for
one element, combined in series and in parallel) the suspension's is P = k2 + Z = p/d with
p = k2 d + n. The two equations of motion (Eq. 14, 15 with the tyre a spring; Eq. 20 for S2)

    m2 s^2 x2 = -P (x2 - x1),    m1 s^2 x1 = P (x2 - x1) - k1 (x1 - x0)

give, over the common denominator D = (m1 s^2 + k1)(m2 s^2 d + p) + m2 s^2 p,

    x2 / x0 = k1 p / D,    x1 / x0 = k1 (m2 s^2 d + p) / D.

From road velocity v0 = s x0 (white under the road Psi(n) = kappa n^-2), the outputs are the body
acceleration s x2/x0 (J1), the dynamic tyre load k1 (x1 - x0) / (s x0) (J3) and the suspension
travel (x2 - x1) / (s x0) (J5); an RMS response is 2 pi sqrt(V kappa) ||H||_2.

The H2 norm is exact: Astrom's Routh-table algorithm on the polynomials (Introduction to Stochastic
Control Theory, 1970, ch. 5), O(n^2) scalar operations, never a sampled sum. The engine's own
measures are core.ride's on a Network; tests check that both agree.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from core.catalogue.structures import Strut, Tree

Poly = list  # ascending coefficients, plain floats: degree <= 12 here, so lists beat numpy


def _mul(a: Poly, b: Poly) -> Poly:
    out = [0.0] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        if x:
            for j, y in enumerate(b):
                out[i + j] += x * y
    return out


def _add(a: Poly, b: Poly) -> Poly:
    if len(a) < len(b):
        a, b = b, a
    out = list(a)
    for i, y in enumerate(b):
        out[i] += y
    return out


def _scale(a: Poly, k: float) -> Poly:
    return [k * x for x in a]


def _shift(a: Poly, power: int) -> Poly:
    """a(s) * s**power."""
    return [0.0] * power + list(a)


def _cancel_s(n: Poly, d: Poly) -> tuple[Poly, Poly]:
    """Divide out the powers of s common to n and d (exact: those coefficients are exactly 0)."""
    k = 0
    while k < len(n) - 1 and k < len(d) - 1 and n[k] == 0.0 and d[k] == 0.0:
        k += 1
    return n[k:], d[k:]


_LEAF = {"k": (0, ), "c": (1, ), "b": (2, )}


def strut_stiffness(tree: Tree, values: Sequence[float]) -> tuple[Poly, Poly]:
    """Dynamic stiffness Z(s) = n/d of a strut [N/m], ascending coefficients.

    Parameters
    ----------
    tree : str or tuple
        The strut's canonical tree (:class:`core.catalogue.structures.Strut`).
    values : sequence of float
        One value a leaf, in tree order (:attr:`Strut.leaves`): [N/m], [N*s/m] or [kg].
    """
    it = iter(values)

    def walk(t: Tree) -> tuple[Poly, Poly]:
        if isinstance(t, str):
            return _shift([float(next(it))], _LEAF[t][0]), [1.0]
        op, children = t
        n, d = walk(children[0])
        for child in children[1:]:
            n2, d2 = walk(child)
            if op == "p":
                n, d = _add(_mul(n, d2), _mul(n2, d)), _mul(d, d2)
            else:
                n, d = _mul(n, n2), _add(_mul(n, d2), _mul(n2, d))
            n, d = _cancel_s(n, d)
        return n, d

    return walk(tree)


def quarter_car_polys(strut: Strut, values: Sequence[float], m1: float, m2: float, k1: float,
                      k2: float) -> dict[str, Poly]:
    """The polynomials of the quarter car with ``strut`` in parallel with k2 (ascending).

    Returns
    -------
    dict
        ``den`` D; ``x2`` the numerator of x2/x0 (the DMF, Eq. 16); ``acc`` of body acceleration over
        road velocity; ``tyre`` of the dynamic tyre load over road velocity [N s/m]; ``travel`` of
        the suspension travel over road velocity [s].
    """
    n, d = strut_stiffness(strut.tree, values)
    p = _add(_scale(d, k2), n)
    m2s2d = _shift(_scale(d, m2), 2)
    wheel_side = _add(m2s2d, p)  # m2 s^2 d + p
    den = _add(_mul([k1, 0.0, m1], wheel_side), _shift(_scale(p, m2), 2))
    return {
        "den": den,
        "x2": _scale(p, k1),
        "acc": _shift(_scale(p, k1), 1),
        "tyre": _shift(_scale(_add(_scale(wheel_side, m1), _scale(p, m2)), -k1), 1),
        "travel": _shift(_scale(d, -k1 * m2), 1),
    }


def _trim(a: Poly) -> Poly:
    end = len(a)
    while end > 1 and a[end - 1] == 0.0:
        end -= 1
    return a[:end]


def h2_squared(num: Poly, den: Poly) -> float:
    """||H||_2^2 = (1/2 pi) integral of |H(j omega)|^2 d omega of H = num/den (ascending) [unit^2 / s].

    Astrom's algorithm: the Routh table of the denominator and the same reduction on the
    numerator; ||H||^2 = sum of beta_k^2 / (2 alpha_k). ``inf`` when the denominator is not Hurwitz
    (an alpha_k <= 0: a pole on or right of the imaginary axis) or H is not strictly proper.
    Frequency is scaled by the geometric mean of the poles first, so that the coefficients are
    of one size.
    """
    den = _trim(list(den))
    num = _trim(list(num))
    n = len(den) - 1
    if not any(num):
        return 0.0
    if len(num) > n or n < 1 or den[0] == 0.0:
        return math.inf
    w = (abs(den[0]) / abs(den[n])) ** (1.0 / n)  # s = w sigma
    a = [den[n - i] * w ** (n - i) for i in range(n + 1)]  # descending in sigma
    lead = a[0]
    if lead < 0:
        lead = -lead
        a = [-x for x in a]
        num = [-x for x in num]
    a = [x / lead for x in a]
    b = [0.0] * (n + 1)  # b[1..n]: descending coefficients of s^(n-1) ... s^0
    for power, coef in enumerate(num):
        b[n - power] = coef * w**power / lead
    total = 0.0
    for k in range(n, 0, -1):
        if a[1] <= 0.0:
            return math.inf
        alpha = a[0] / a[1]
        beta = b[1] / a[1]
        total += beta * beta / (2.0 * alpha)
        new_a = [a[i + 1] if i % 2 == 0 else a[i + 1] - alpha * (a[i + 2] if i + 2 <= k else 0.0)
                 for i in range(k)]
        new_b = [0.0] + [b[i + 1] - beta * a[i + 1] if i % 2 == 0 else b[i + 1] for i in range(1, k)]
        a, b = new_a, new_b
    return total * w


#: The ride measures the catalogue optimises and the polynomial each one's numerator is.
H2_OUTPUT = {"J1": "acc", "J3": "tyre", "J5": "travel"}


def road_gain(kappa: float, speed: float) -> float:
    """2 pi sqrt(V kappa): the RMS of a unit-H2-norm output under the road kappa n^-2 [m/s^(1/2)].

    Parameters
    ----------
    kappa : float
        Road roughness of Psi(n) = kappa n^-2, two-sided [m^3/cycle].
    speed : float
        Vehicle speed [m/s].
    """
    return 2.0 * math.pi * math.sqrt(speed * kappa)


def rms(polys: dict[str, Poly], measure: str, kappa: float, speed: float) -> float:
    """J1 [m/s^2], J3 [N] or J5 [m] of the quarter car's polynomials; ``inf`` if undamped."""
    sq = h2_squared(polys[H2_OUTPUT[measure]], polys["den"])
    return road_gain(kappa, speed) * math.sqrt(sq) if math.isfinite(sq) else math.inf
