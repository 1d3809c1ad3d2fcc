"""Admittances of struts: Y(s) = n(s) / d(s), force per relative velocity, ascending coefficients.

A passive mechanical one-port is described by its admittance (Smith 2002), the force through it
over the relative velocity of its terminals. Per element, Y is ``k / s`` for a spring k [N/m],
``c`` for a damper c [N*s/m] and ``b s`` for an inerter b [kg]; parallel admittances add, series
ones add as reciprocals (force-current analogy: a spring is an inductor, an inerter a capacitor).
The dynamic stiffness of docs/networks.md is Z(s) = s Y(s).

Every admittance here is *normalised*: the common factors of n and d are cancelled (powers of s
exactly; other common roots when they agree to :data:`CANCEL_TOL`, relative), and the denominator's
highest coefficient is 1. Coefficients are ascending: ``num = (n0, n1, ...)`` is n0 + n1 s + ...
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError
from core.rational.response import companion_roots

#: Highest degree of a numerator or denominator the engine accepts.
MAX_DEGREE = 8
#: Largest ratio of the sizes of two non-zero coefficients of one admittance: beyond it, dividing by
#: the leading coefficient (normalising, finding roots) overflows double precision.
MAX_SPREAD = 1e200
#: Two roots of n and d closer than this (relative to their size) are one common factor, cancelled
#: (a simple root common to both comes out of the eigenvalue solver alike to about 1e-13).
CANCEL_TOL = 1e-10


def trim(p: Sequence[float]) -> np.ndarray:
    """Ascending coefficients without exactly-zero highest terms (``[0.0]`` for the zero polynomial)."""
    p = np.asarray(p, dtype=float)
    nz = np.flatnonzero(p)
    return p[: nz[-1] + 1].copy() if nz.size else np.zeros(1)


def lowest_power(p: np.ndarray) -> int:
    """The power of s that divides ``p`` exactly (its first non-zero ascending coefficient)."""
    nz = np.flatnonzero(p)
    return int(nz[0]) if nz.size else len(p)


def parse_coefficients(value: str | Sequence[float], field: str) -> np.ndarray:
    """Ascending coefficients from ``"n0,n1,..."`` or a sequence of numbers, checked.

    Parameters
    ----------
    value : str or sequence of float
        The coefficients, lowest power first.
    field : str
        ``"num"`` or ``"den"``: named in errors.

    Raises
    ------
    InerterLabError
        Empty, non-numeric or non-finite coefficients, or a degree above :data:`MAX_DEGREE`.
    """
    what = "numerator" if field == "num" else "denominator"
    items = [x.strip() for x in value.split(",")] if isinstance(value, str) else list(value)
    if isinstance(value, str) and items == [""]:
        items = []
    if not items:
        raise InerterLabError(f"the {what} has no coefficients; give them lowest power first, e.g. 1,2 for 1 + 2 s",
                              field=field)
    out = []
    for i, item in enumerate(items):
        try:
            if isinstance(item, bool):
                raise ValueError
            x = float(item)
        except (TypeError, ValueError):
            raise InerterLabError(f"{what} coefficient #{i + 1} ({item!r}) is not a number", field=field) from None
        if not math.isfinite(x):
            raise InerterLabError(f"{what} coefficient #{i + 1} is {x}; coefficients must be finite", field=field)
        out.append(x)
    p = trim(out)
    if len(p) - 1 > MAX_DEGREE:
        raise InerterLabError(f"the {what} has degree {len(p) - 1}; at most {MAX_DEGREE} is supported", field=field)
    return p


def _cancel_roots(n: np.ndarray, d: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """n, d with their common roots (within ``tol``, relative) divided out; unchanged when none."""
    if len(n) < 2 or len(d) < 2:
        return n, d
    rd = companion_roots(d)
    # A common root makes n small there; only then are n's roots worth finding (the common case is none).
    if np.all(np.abs(P.polyval(rd, n)) > 1e-4 * P.polyval(np.abs(rd), np.abs(n))):
        return n, d
    rn, rd = list(companion_roots(n)), list(rd)
    kept_n, common = [], 0
    for r in rn:
        dist = [abs(r - q) for q in rd]
        j = int(np.argmin(dist)) if dist else -1
        if j >= 0 and dist[j] <= tol * max(abs(r), abs(rd[j])):
            rd.pop(j)
            common += 1
        else:
            kept_n.append(r)
    if not common:
        return n, d
    # np.poly is descending and monic; conjugate pairs were cancelled in pairs, so it is real.
    return (n[-1] * np.real(np.poly(kept_n))[::-1] if kept_n else n[-1:].copy(),
            d[-1] * np.real(np.poly(rd))[::-1] if rd else d[-1:].copy())


def normalise(num: Sequence[float], den: Sequence[float], tol: float = CANCEL_TOL) -> tuple[np.ndarray, np.ndarray]:
    """``num / den`` in lowest terms with the denominator's highest coefficient 1 (ascending).

    Powers of s common to both are cancelled exactly (those coefficients are exactly 0); other
    common roots when they agree to ``tol`` relative to their size.

    Parameters
    ----------
    num, den : sequence of float
        Ascending coefficients; ``den`` not identically zero.
    tol : float
        Relative distance under which a root of ``num`` and one of ``den`` are one factor [-].
    """
    n, d = trim(num), trim(den)
    if not np.any(d):
        raise InerterLabError("the denominator is zero; an admittance needs a non-zero denominator", field="den")
    if not np.any(n):
        return np.zeros(1), np.ones(1)
    common = min(lowest_power(n), lowest_power(d))
    n, d = n[common:], d[common:]
    n, d = _cancel_roots(n, d, tol)
    lead = d[-1]
    return n / lead, d / lead


@dataclass(frozen=True)
class Admittance:
    """A strut's admittance Y(s) = n(s) / d(s) [N*s/m], normalised (see :func:`normalise`).

    Attributes
    ----------
    num : tuple of float
        n(s), ascending powers of s.
    den : tuple of float
        d(s), ascending; its highest coefficient is 1.
    """

    num: tuple[float, ...]
    den: tuple[float, ...]

    def __post_init__(self) -> None:
        n, d = normalise(self.num, self.den)
        object.__setattr__(self, "num", tuple(float(x) for x in n))
        object.__setattr__(self, "den", tuple(float(x) for x in d))

    @classmethod
    def parse(cls, num: str | Sequence[float], den: str | Sequence[float]) -> Admittance:
        """An admittance from user input (``"n0,n1,..."`` text or numbers), checked as :func:`parse_coefficients`."""
        n, d = parse_coefficients(num, "num"), parse_coefficients(den, "den")
        if not np.any(d):
            raise InerterLabError("the denominator is zero; an admittance needs a non-zero denominator",
                                  field="den")
        sizes = {field: np.abs(p[p != 0]) for field, p in (("num", n), ("den", d))}
        every = np.concatenate(list(sizes.values()))
        if np.log10(every.max()) - np.log10(every.min()) > math.log10(MAX_SPREAD):
            field = next(f for f, v in sizes.items() if v.size and (v.min() == every.min() or v.max() == every.max()))
            raise InerterLabError(f"the coefficients range from {every.min():.3g} to {every.max():.3g}, more than "
                                  f"{MAX_SPREAD:.0e} apart: no root of them can be found in double precision; "
                                  "rescale Y (or s)", field=field)
        return cls(tuple(n), tuple(d))

    @property
    def is_zero(self) -> bool:
        """Whether Y is identically 0 (no strut: the terminals are free of each other)."""
        return not any(self.num)

    @property
    def degree(self) -> int:
        """McMillan degree: the larger of the degrees of n and d in lowest terms."""
        return 0 if self.is_zero else max(len(self.num), len(self.den)) - 1

    @property
    def pole_order_at_zero(self) -> int:
        """Order of the pole at s = 0 (0 when there is none; negative for a zero there)."""
        if self.is_zero:
            return 0
        return lowest_power(np.array(self.den)) - lowest_power(np.array(self.num))

    @property
    def pole_order_at_infinity(self) -> int:
        """deg n - deg d: the order of the pole at infinity (negative for a zero there)."""
        return 0 if self.is_zero else len(self.num) - len(self.den)

    def __call__(self, s: np.ndarray | complex) -> np.ndarray:
        """Y at complex frequencies ``s`` [rad/s] -> [N*s/m]."""
        s = np.asarray(s, dtype=complex)
        return P.polyval(s, self.num) / P.polyval(s, self.den)

    def inverse(self) -> Admittance:
        """1 / Y, the impedance, as the same kind of ratio (for dual steps)."""
        if self.is_zero:
            raise InerterLabError("the admittance is zero; it has no inverse", field="num")
        return Admittance(self.den, self.num)

    def __add__(self, other: Admittance) -> Admittance:
        """Parallel combination: admittances add."""
        n = P.polyadd(P.polymul(self.num, other.den), P.polymul(other.num, self.den))
        return Admittance(tuple(n), tuple(P.polymul(self.den, other.den)))

    def series(self, other: Admittance) -> Admittance:
        """Series combination: 1 / (1/Y1 + 1/Y2) = n1 n2 / (n1 d2 + n2 d1)."""
        if self.is_zero or other.is_zero:
            return Admittance((0.0,), (1.0,))
        d = P.polyadd(P.polymul(self.num, other.den), P.polymul(other.num, self.den))
        return Admittance(tuple(P.polymul(self.num, other.num)), tuple(d))

    def stiffness(self) -> tuple[np.ndarray, np.ndarray]:
        """Dynamic stiffness Z(s) = s Y(s) [N/m] as (num, den), ascending (docs/networks.md's Z)."""
        return normalise(P.polymulx(np.array(self.num)), self.den)

    def to_dict(self) -> dict:
        """``{"num": [...], "den": [...], "degree": n}``, ascending coefficients."""
        return {"num": list(self.num), "den": list(self.den), "degree": self.degree}


#: The admittance of one element per unit value: spring k/s, damper c, inerter b s.
ELEMENT_ADMITTANCE = {"spring": ((1.0,), (0.0, 1.0)), "damper": ((1.0,), (1.0,)), "inerter": ((0.0, 1.0), (1.0,))}


def element_admittance(element: str, value: float) -> Admittance:
    """Y of one spring [N/m], damper [N*s/m] or inerter [kg] of ``value``."""
    num, den = ELEMENT_ADMITTANCE[element]
    return Admittance(tuple(value * x for x in num), den)


def catalogue_admittance(strut, values: Sequence[float]) -> Admittance:
    """Y of a catalogue strut (:class:`core.catalogue.structures.Strut`) with ``values`` in its leaf order.

    Exact: the series and parallel rules of :func:`core.catalogue.measures.strut_stiffness` give its
    Z = n/d, and Y = Z / s.
    """
    from core.catalogue.measures import strut_stiffness

    n, d = strut_stiffness(strut.tree, values)
    return Admittance(tuple(n), tuple(P.polymulx(np.array(d, dtype=float))))
