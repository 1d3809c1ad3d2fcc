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

The H2 norm is core.ride's (exact: Astrom's Routh-table algorithm, never a sampled sum); what this
module adds is the strut's polynomials straight from its tree, without assembling a Network and
its determinants (about 20 times faster, for the optimiser's inner loop). Tests check that both
give the same transfer functions and the same measures as core.ride on the Network.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from core.catalogue.structures import Strut, Tree
from core.rational.h2 import WK_DEN, WK_NUM, h2_norm_squared
from core.rational.poly import list_add, list_mul, list_scale, list_shift
from core.road.spectrum import Road

Poly = list  # ascending coefficients, plain floats: degree <= 12 here, so lists beat numpy (core.rational.poly)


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
            return list_shift([float(next(it))], _LEAF[t][0]), [1.0]
        op, children = t
        if op == "w":
            return _bridge(*(walk(c) for c in children))
        n, d = walk(children[0])
        for child in children[1:]:
            n2, d2 = walk(child)
            if op == "p":
                n, d = list_add(list_mul(n, d2), list_mul(n2, d)), list_mul(d, d2)
            else:
                n, d = list_mul(n, n2), list_add(list_mul(n, d2), list_mul(n2, d))
            n, d = _cancel_s(n, d)
        return n, d

    return walk(tree)


def _bridge(*arms: tuple[Poly, Poly]) -> tuple[Poly, Poly]:
    """Z = n/d of a Wheatstone bridge of arms AP, AQ, PB, QB, PQ, each Z_i = n_i/d_i.

    From the nodal equations of P and Q (A moved, B at rest):
    Z = [Z1 Z3 (Z2 + Z4) + Z2 Z4 (Z1 + Z3) + Z5 (Z1 + Z2)(Z3 + Z4)] / [(Z1 + Z3)(Z2 + Z4) + Z5 (Z1 + Z2 + Z3 + Z4)],
    here over the product of the d_i (Z5 = 0: two series pairs in parallel; Z5 -> inf: P and Q one node).
    """
    (n1, d1), (n2, d2), (n3, d3), (n4, d4), (n5, d5) = arms
    s13, s24 = list_add(list_mul(n1, d3), list_mul(n3, d1)), list_add(list_mul(n2, d4), list_mul(n4, d2))  # (Z1 + Z3) d1 d3, ...
    s12, s34 = list_add(list_mul(n1, d2), list_mul(n2, d1)), list_add(list_mul(n3, d4), list_mul(n4, d3))
    num = list_add(list_mul(list_add(list_mul(list_mul(n1, n3), s24), list_mul(list_mul(n2, n4), s13)), d5), list_mul(n5, list_mul(s12, s34)))
    den = list_add(list_mul(list_mul(s13, s24), d5), list_mul(n5, list_add(list_mul(s12, list_mul(d3, d4)), list_mul(s34, list_mul(d1, d2)))))
    return _cancel_s(num, den)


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
    return stiffness_polys(n, d, m1, m2, k1, k2)


def stiffness_polys(n: Poly, d: Poly, m1: float, m2: float, k1: float, k2: float) -> dict[str, Poly]:
    """:func:`quarter_car_polys` of any strut given by its dynamic stiffness Z = n/d [N/m] (ascending)."""
    p = list_add(list_scale(d, k2), n)
    m2s2d = list_shift(list_scale(d, m2), 2)
    wheel_side = list_add(m2s2d, p)  # m2 s^2 d + p
    den = list_add(list_mul([k1, 0.0, m1], wheel_side), list_shift(list_scale(p, m2), 2))
    return {
        "den": den,
        "x2": list_scale(p, k1),
        "acc": list_shift(list_scale(p, k1), 1),
        "tyre": list_shift(list_scale(list_add(list_scale(wheel_side, m1), list_scale(p, m2)), -k1), 1),
        "travel": list_shift(list_scale(d, -k1 * m2), 1),
    }


#: The polynomial whose ratio to D is each ride measure's transfer function from road velocity.
H2_OUTPUT = {"J1": "acc", "J1w": "acc", "J3": "tyre", "J5": "travel"}


def ride_value(polys: dict[str, Poly], measure: str, road: Road) -> float:
    """J1 [m/s^2], J1w [m/s^2], J3 [N] or J5 [m] of the quarter car's polynomials on ``road``.

    2 pi sqrt(V kappa) ||H||_2 with the exact norm of :func:`core.ride.h2_norm_squared` (Wk of
    ISO 2631-1 multiplied in for J1w); ``inf`` when a mode is undamped.
    """
    num, den = polys[H2_OUTPUT[measure]], polys["den"]
    if measure == "J1w":
        num, den = list_mul(num, WK_NUM), list_mul(den, WK_DEN)
    sq = h2_norm_squared(num, den)
    return road.rms_factor * math.sqrt(sq) if math.isfinite(sq) else math.inf
