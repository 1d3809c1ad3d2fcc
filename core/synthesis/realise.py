"""A strut of springs, dampers and inerters whose admittance is a given positive-real Y(s).

The steps (docs/synthesis.md), on F = Y or on its reciprocal 1/Y (the impedance: "the dual"),
whichever has what the step removes; every step leaves a PR remainder of lower degree:

1. a pole of F at infinity, at 0 or at +-jw0 is removed whole (Foster): in Y an inerter, a spring
   or a spring in series with an inerter, in parallel with the rest; in 1/Y the same elements in
   series (a spring, an inerter, a spring in parallel with an inerter);
2. a zero of F on the axis is a pole of 1/F: step 1 on the dual (so alternating steps are Cauer's
   ladders);
3. the least Re F(jw) over all w, when > 0, is a damper removed whole (in parallel in Y, in
   series in 1/Y);
4. what is left is a minimum function: Re F(jw0) = 0 at some w0 > 0 with F(jw0) = jX. Bott and
   Duffin's step (via Richards' theorem) writes F as two branches in series (in Y; in parallel for
   the dual), each one element plus a PR function of the same degree with a pole or zero at jw0,
   which step 1 removes: degree n becomes two functions of degree n - 2.
   With ``bott_duffin="pantell"`` (Pantell 1954) the step's bridge, balanced, is rebuilt with one
   reactive element fewer: 5 instead of 6 (docs/synthesis.md, "Element count").

The element values come from a frequency- and magnitude-scaled copy of Y (s = Omega sigma, Y = M
Y~, both from Y's own coefficients) so that the polynomial roots are found at unit scale.
On request :func:`core.synthesis.search.smaller_equivalent` looks for a series-parallel strut of fewer elements with
the same admittance (docs/synthesis.md: the search and what it covers).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError
from core.rational.response import companion_roots
from core.synthesis.admittance import Admittance, normalise, trim
from core.synthesis.pr import even_part, pr_test
from core.synthesis.strut import SYMBOL, Strut, StrutBranch

#: Roots within this distance of the imaginary axis (relative to their size) are on it, in realisation;
#: tried in turn until the network matches (a lightly damped pole, |Re| ~ 1e-10 |r|, is not lossless).
AXIS_TOLS = (1e-6, 1e-9, 1e-12)
#: A minimum of Re F below this share of max |F| on the axis is zero: a minimum function.
MIN_TOL = 1e-9
#: The realisation's admittance must match the input's to this relative error at every check frequency.
MATCH_TOL = 1e-6

Tree = tuple  # (element, value) for a leaf, ("s" | "p", (child, ...)) for a series or parallel join,
# ("w", (AP, AQ, PB, QB, PQ)) for a bridge of five arms between terminals A, B and joints P, Q
#: Bott-Duffin's step as published, or with Pantell's reduction (one reactive element fewer a step).
BOTT_DUFFIN = ("plain", "pantell")


@dataclass
class _Scale:
    """The scaling of one realisation and the steps it took (internal, one a call)."""

    omega: float  # frequency scale [rad/s]: s = omega * sigma
    mag: float  # Y = mag * Y~
    axis_tol: float = AXIS_TOLS[0]
    bott_duffin_steps: int = 0
    pantell: bool = False
    pantell_steps: int = 0


def _leaf(kind: str, coef: float, dual: bool, scale: _Scale) -> Tree:
    """The element whose F-domain term is ``coef`` s (kind 's'), ``coef`` / s ('i') or ``coef`` ('c')."""
    coef *= {"s": 1.0 / scale.omega, "i": scale.omega, "c": 1.0}[kind]
    if not dual:  # F = Y / M: inerter b s, spring k / s, damper c
        coef *= scale.mag
        return ({"s": "inerter", "i": "spring", "c": "damper"}[kind], coef)
    coef /= scale.mag  # F = M Z: spring s / k, inerter 1 / (b s), damper 1 / c
    return ({"s": "spring", "i": "inerter", "c": "damper"}[kind], 1.0 / coef)


def _join(add: bool, dual: bool, *parts: Tree | None) -> Tree | None:
    """Sum (``add``) or reciprocal sum of F-domain parts: parallel or series, swapped in the dual."""
    parts = [p for p in parts if p is not None]
    if len(parts) == 1:
        return parts[0]
    return ("p" if add != dual else "s", tuple(parts))


def _bridge(dual: bool, ap: Tree, aq: Tree, pb: Tree, qb: Tree, pq: Tree) -> Tree:
    """The bridge whose F-domain arms add as impedances do: as it stands in 1 / Y; in Y the planar
    dual, again a bridge, with arms AQ and PB exchanged."""
    return ("w", (ap, aq, pb, qb, pq) if dual else (ap, pb, aq, qb, pq))


def _sub(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a - b, padded to the longer length and never trimmed (numpy's polysub drops zero high terms);
    a difference within rounding of its terms (1e-11 of |a_i| + |b_i|) is the exact 0 it stands for."""
    out, size = np.zeros(max(len(a), len(b))), np.zeros(max(len(a), len(b)))
    out[: len(a)] += a
    out[: len(b)] -= b
    size[: len(a)] += np.abs(a)
    size[: len(b)] += np.abs(b)
    out[np.abs(out) <= 1e-11 * size] = 0.0
    return out


def _axis_roots(p: np.ndarray, tol: float) -> np.ndarray:
    """Roots of ``p`` on the imaginary axis with Im > 0: |Re r| <= ``tol`` |r|."""
    if len(p) < 3:
        return np.empty(0)
    r = companion_roots(p)
    return r[(np.abs(r.real) <= tol * np.abs(r)) & (r.imag > tol * np.abs(r))]


def _min_real_part(n: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    """(min over w >= 0 of Re F(jw), the x = w^2 where it is; inf for w -> infinity), exactly:
    the stationary points of E(x) / D(x) from the real roots of E' D - E D'."""
    e, _ = even_part(n, d)
    dd, _ = even_part(d, d)
    stationary = P.polysub(P.polymul(P.polyder(e), dd), P.polymul(e, P.polyder(dd))) if len(e) > 1 or len(dd) > 1 \
        else np.zeros(1)
    xs = [0.0]
    if len(stationary) > 1 and np.any(stationary):
        nz = np.flatnonzero(stationary)
        r = companion_roots(stationary[: nz[-1] + 1])
        xs += [float(x.real) for x in r if x.real > 0 and abs(x.imag) <= 1e-7 * abs(x)]
    values = [P.polyval(x, e) / P.polyval(x, dd) for x in xs]
    best = int(np.argmin(values))
    at_inf = n[-1] / d[-1] if len(n) == len(d) else (0.0 if len(n) < len(d) else math.inf)
    if at_inf < values[best]:
        return float(at_inf), math.inf
    return float(values[best]), xs[best]


def _realise(n: np.ndarray, d: np.ndarray, dual: bool, scale: _Scale, depth: int = 0) -> Tree | None:
    """A tree of F = n / d (Y when not ``dual``, 1 / Y when ``dual``); None for F = 0."""
    if depth > 60:
        raise InerterLabError("the realisation did not converge; the admittance may be PR only to rounding",
                              field="num")
    n, d = normalise(n, d, tol=1e-9)
    if not np.any(n):
        return None
    again = lambda nn, dd, du=dual: _realise(nn, dd, du, scale, depth + 1)  # noqa: E731
    if len(n) == len(d) + 1:  # pole at infinity: F = a s + rest
        a = n[-1] / d[-1]
        rest = _sub(n, a * P.polymulx(d))[:-1]
        return _join(True, dual, _leaf("s", a, dual, scale), again(rest, d))
    if d[0] == 0.0:  # pole at 0: F = a / s + rest
        q = d[1:]
        a = n[0] / q[0]
        r = _sub(n, a * q)
        return _join(True, dual, _leaf("i", a, dual, scale), again(r[1:] if len(r) > 1 else np.zeros(1), q))
    for p in _axis_roots(d, scale.axis_tol):  # poles at +-jw: F = 2 r s / (s^2 + w^2) + rest
        w = p.imag
        residue = float((P.polyval(1j * w, n) / P.polyval(1j * w, P.polyder(d))).real)
        quad = np.array([w * w, 0.0, 1.0])
        q, _ = P.polydiv(d, quad)
        rest, _ = P.polydiv(_sub(n, 2 * residue * P.polymulx(q)), quad)
        pair = _join(False, dual, _leaf("i", 2 * residue, dual, scale), _leaf("s", 2 * residue / (w * w), dual, scale))
        return _join(True, dual, pair, again(rest, q))
    if len(d) == len(n) + 1 or n[0] == 0.0 or _axis_roots(n, scale.axis_tol).size:  # a zero on the axis: a pole of 1 / F
        return again(d, n, not dual)
    if len(n) == 1 and len(d) == 1:
        return _leaf("c", n[0] / d[0], dual, scale)
    m, x0 = _min_real_part(n, d)
    size = max(abs(P.polyval(1j * w, n) / P.polyval(1j * w, d)) for w in (0.0, 1.0, 1e3))
    if m > MIN_TOL * size:
        rest = _sub(n, m * d)
        if x0 == 0.0:
            rest[0] = 0.0  # the minimum is at w = 0: F - m vanishes there exactly
        elif x0 == math.inf:
            rest = rest[:-1]
        return _join(True, dual, _leaf("c", m, dual, scale), again(rest, d))
    if x0 == 0.0 or x0 == math.inf:  # Re F = 0 at w = 0 or infinity: F itself is 0 there to rounding
        n = n.copy()
        if x0 == 0.0:
            n[0] = 0.0
        else:
            n = n[:-1]
        return again(n, d)
    return _bott_duffin(n, d, dual, scale, math.sqrt(x0), depth)


def _bott_duffin(n: np.ndarray, d: np.ndarray, dual: bool, scale: _Scale, w0: float, depth: int) -> Tree:
    """Bott-Duffin's step on a minimum function F with Re F(jw0) = 0 (module docstring, step 4)."""
    x = complex(P.polyval(1j * w0, n) / P.polyval(1j * w0, d)).imag
    scale.bott_duffin_steps += x >= 0
    if x < 0:  # capacitive at w0: the dual is inductive there
        return _bott_duffin(d, n, not dual, scale, w0, depth)
    inductance = x / w0  # F(jw0) = j w0 L
    # k > 0 with F(k) = L k (F(s)/s falls from +inf to 0 on the positive reals, so one exists)
    roots = companion_roots(trim(_sub(n, inductance * P.polymulx(d))))
    real = [r.real for r in roots if r.real > 0 and abs(r.imag) <= 1e-8 * abs(r)]
    if not real:
        raise InerterLabError("Bott-Duffin's step found no k > 0 with F(k) = k L; Y is not PR to rounding",
                              field="num")
    k = real[0]
    fk = inductance * k
    # Richards: R = (k F - s F(k)) / (k F(k) - s F), PR, with the factor (s - k) common to both parts
    rn = _sub(k * n, fk * P.polymulx(d))
    rd = _sub(k * fk * d, P.polymulx(n))
    rn, _ = P.polydiv(rn, np.array([-k, 1.0]))
    rd, _ = P.polydiv(rd, np.array([-k, 1.0]))
    if scale.pantell:
        pantell = _pantell(rn, rd, dual, scale, w0, inductance, k, fk, depth)
        if pantell is not None:
            return pantell
    # F = 1 / (1 / (L s + F(k) R) + 1 / (F(k) k / s + F(k) / R))
    one = _join(True, dual, _leaf("s", inductance, dual, scale), _realise(fk * rn, rd, dual, scale, depth + 1))
    two = _join(True, dual, _leaf("i", fk * k, dual, scale), _realise(fk * rd, rn, dual, scale, depth + 1))
    return _join(False, dual, one, two)


def _pantell(rn: np.ndarray, rd: np.ndarray, dual: bool, scale: _Scale, w0: float, inductance: float, k: float,
             fk: float, depth: int) -> Tree | None:
    """Pantell's (1954) reduction of Bott-Duffin's step; None when the remainder vanishes.

    Bott-Duffin's network is the bridge A-L-P-Z1-B, A-Z2-Q-C-B with Z1 = F(k) R, Z2 = F(k) / R,
    1 / (C s) = F(k) k / s: balanced (L / C = Z1 Z2 = F(k)^2), so P and Q move together. 1 / Z1 =
    1 / (L1 s + 1 / (C1 s)) + y (the pole at +-jw0) and Z2 = F(k)^2 / Z1. The bridge with arms
    AP = L s, PB = 1 / y, QB = 1 / (C' s), PQ = Lx s and AQ = F(k)^2 y in series with the tank
    1 / (C2 s + 1 / (L2 s)) has F's impedance for every y when (solved symbolically)
    C' = C + C1, Lx = L1 C1 / C', C2 = L L1 C' / (F(k)^2 (C1 L1 + L C')),
    L2 = C1 F(k)^2 (C1 L1 + L C') / (L C'): L1, C1 and C become Lx and C', one element fewer.
    (The arrangement was found by search, the values solved; docs/synthesis.md says how.)
    """
    roots = companion_roots(trim(rn))
    if not roots.size:
        return None
    w0 = float(abs(roots[np.argmin(np.abs(roots - 1j * w0))]))  # the zero itself, as step 1 would find it
    quad = np.array([w0 * w0, 0.0, 1.0])
    q, _ = P.polydiv(rn, quad)  # rn = (s^2 + w0^2) q: Z1 = F(k) R is zero at +-jw0
    residue = float((P.polyval(1j * w0, rd) / P.polyval(1j * w0, fk * P.polyder(rn))).real)
    if not residue > 0:
        return None
    # 1 / Z1 = rd / (F(k) rn) = 2 r s / (s^2 + w0^2) + rest / (F(k) q)
    rest, _ = P.polydiv(_sub(rd, 2 * residue * fk * P.polymulx(q)), quad)
    rest = trim(rest)
    if not np.any(rest):
        return None
    l1, c1 = 1.0 / (2 * residue), 2 * residue / (w0 * w0)
    c = 1.0 / (fk * k)
    c_new = c + c1
    lx = l1 * c1 / c_new
    c2 = inductance * l1 * c_new / (fk * fk * (c1 * l1 + inductance * c_new))
    l2 = c1 * fk * fk * (c1 * l1 + inductance * c_new) / (inductance * c_new)
    scale.pantell_steps += 1
    again = lambda nn, dd: _realise(nn, dd, dual, scale, depth + 1)  # noqa: E731
    tank = _join(False, dual, _leaf("i", 1.0 / c2, dual, scale), _leaf("s", l2, dual, scale))
    return _bridge(dual,
                   _leaf("s", inductance, dual, scale),
                   _join(True, dual, again(fk * rest, q), tank),  # F(k)^2 y
                   again(fk * q, rest),  # 1 / y
                   _leaf("i", 1.0 / c_new, dual, scale),
                   _leaf("s", lx, dual, scale))


def _scale_of(y: Admittance) -> _Scale:
    """Omega from the geometric mean of the roots of n and d, M from |Y(j Omega)|."""
    n, d = np.array(y.num), np.array(y.den)
    rts = np.abs(np.concatenate([companion_roots(p[np.flatnonzero(p)[0]:]) for p in (n, d)]))
    rts = rts[(rts > 0) & np.isfinite(rts)]
    omega = float(np.exp(np.mean(np.log(rts)))) if rts.size else 1.0
    mag = float(abs(y(1j * omega)))
    return _Scale(omega, mag if mag > 0 else 1.0)


def _flatten(tree: Tree) -> Tree:
    """Like joins merged (``s(a, s(b, c))`` is ``s(a, b, c)``)."""
    if tree[0] == "w":
        return "w", tuple(map(_flatten, tree[1]))
    if tree[0] not in ("s", "p"):
        return tree
    op, children = tree
    flat = []
    for child in map(_flatten, children):
        flat.extend(child[1] if child[0] == op else [child])
    return op, tuple(flat)


def tree_strut(tree: Tree, terminals: tuple[int, int] = (2, 3)) -> Strut:
    """The strut graph of a tree: series chains and bridges through joints 4, 5, ...; with its expression
    (None when the tree holds a bridge)."""
    tree = _flatten(tree)
    branches: list[StrutBranch] = []
    joint = [max(terminals) + 1]
    counts: dict[str, int] = {}

    def place(t: Tree, a: int, b: int, top: bool) -> str | None:
        if t[0] == "w":  # a bridge: joints P and Q, no series-parallel text
            p, q = joint[0], joint[0] + 1
            joint[0] += 2
            for arm, ends in zip(t[1], ((a, p), (a, q), (p, b), (q, b), (p, q))):
                place(arm, *ends, False)
            return None
        if t[0] not in ("s", "p"):
            branches.append(StrutBranch(t[0], (a, b), float(t[1])))
            counts[t[0]] = counts.get(t[0], 0) + 1
            return f"{SYMBOL[t[0]]}{counts[t[0]]}"
        op, children = t
        texts = []
        here = a
        for i, child in enumerate(children):
            if op == "p":
                texts.append(place(child, a, b, False))
                continue
            there = b if i == len(children) - 1 else joint[0]
            joint[0] += there != b
            texts.append(place(child, here, there, False))
            here = there
        if None in texts:
            return None
        body = (" -- " if op == "s" else " || ").join(texts)
        return body if top else f"({body})"

    expression = place(tree, *terminals, True)
    return Strut(terminals, tuple(branches), expression)


@dataclass(frozen=True)
class Realisation:
    """A strut realising an admittance.

    Attributes
    ----------
    strut : Strut
        Springs [N/m], dampers [N*s/m], inerters [kg] between terminals 2 and 3.
    method : str
        ``"foster-cauer"`` (steps 1-3 only), ``"bott-duffin"`` (step 4 was needed),
        ``"bott-duffin-pantell"`` (step 4 with Pantell's reduction),
        ``"catalogue:<id>"`` or ``"bridge:<id>"`` (a smaller strut found by the search).
    admittance : Admittance
        The input.
    max_error : float
        Largest relative difference of the strut's admittance (a numerical nodal solve) from the
        input's over the check frequencies [-].
    """

    strut: Strut
    method: str
    admittance: Admittance
    max_error: float

    @property
    def elements(self) -> int:
        """Number of elements."""
        return self.strut.elements

    def to_dict(self) -> dict:
        """The ``realise`` document: ``{"strut", "elements", "method", "expression"}``."""
        return {"strut": self.strut.to_dict(), "elements": self.elements, "method": self.method,
                "expression": self.strut.expression}


def check_frequencies(y: Admittance, count: int = 60) -> np.ndarray:
    """Points s [rad/s] over six decades about Y's own scale, where realisations are checked.

    On the ray 10 degrees off the imaginary axis: on the axis itself a lossless Y's relative error
    near each pole measures only how well the pole sits, not the network.
    """
    omega = _scale_of(y).omega
    return omega * np.logspace(-3, 3, count) * np.exp(1j * np.radians(80.0))


def match_error(strut: Strut, y: Admittance, s: np.ndarray | None = None) -> float:
    """Largest relative difference |Y_strut - Y| / |Y| at ``s`` (default :func:`check_frequencies`)."""
    s = check_frequencies(y) if s is None else s
    target = y(s)
    got = strut.admittance_at(s)
    return float(np.max(np.abs(got - target) / np.maximum(np.abs(target), 1e-300)))


def realise(y: Admittance, search: bool = False, bott_duffin: str = "plain") -> Realisation:
    """A strut of springs, dampers and inerters whose admittance is ``y``.

    Parameters
    ----------
    y : Admittance
        Positive real, force per relative velocity [N*s/m].
    search : bool
        Also look for a series-parallel strut of fewer elements (:func:`core.synthesis.search.smaller_equivalent`;
        seconds of CPU, so off by default).
    bott_duffin : {"plain", "pantell"}
        Bott-Duffin's step as published (6 reactive elements a step) or with Pantell's reduction
        (5 a step, a bridge; :data:`BOTT_DUFFIN`).

    Returns
    -------
    Realisation
        Checked: the strut's admittance, by a numerical nodal solve, equals ``y`` to
        :data:`MATCH_TOL` (relative) at 60 points over six decades (:func:`check_frequencies`).

    Raises
    ------
    InerterLabError
        When ``y`` is not PR (with the reason) or is zero (no strut).
    """
    if bott_duffin not in BOTT_DUFFIN:
        raise InerterLabError(f"bott_duffin must be one of {', '.join(BOTT_DUFFIN)}, not {bott_duffin!r}",
                              field="bott_duffin")
    verdict = pr_test(y)
    if not verdict.positive_real:
        raise InerterLabError(f"Y is not positive real, so no passive strut realises it: {verdict.reason}",
                              field="num")
    if y.is_zero:
        raise InerterLabError("Y = 0 is no strut: the terminals are not joined", field="num")
    result = None
    for tol in AXIS_TOLS:
        scale = _scale_of(y)
        scale.axis_tol = tol
        scale.pantell = bott_duffin == "pantell"
        n = np.array(y.num) * scale.omega ** np.arange(len(y.num)) / scale.mag
        d = np.array(y.den) * scale.omega ** np.arange(len(y.den))
        try:
            strut = tree_strut(_realise(n, d, False, scale))
        except InerterLabError:
            if tol == AXIS_TOLS[-1] and result is None:
                raise
            continue
        method = ("bott-duffin-pantell" if scale.pantell_steps else "bott-duffin") if scale.bott_duffin_steps \
            else "foster-cauer"
        candidate = Realisation(strut, method, y, match_error(strut, y))
        if result is None or candidate.max_error < result.max_error:
            result = candidate
        if result.max_error <= MATCH_TOL:
            break
    if bott_duffin == "pantell" and result.method == "bott-duffin-pantell":
        # the reduced step's remainders are realised from 1 / y, not from F(k) R: nested steps can then
        # differ, and the plain form is kept on the rare inputs where it ends smaller
        plain = realise(y, bott_duffin="plain")
        if plain.elements < result.elements:
            result = plain
    if search:
        from core.synthesis.search import smaller_equivalent

        found = smaller_equivalent(y, result.elements - 1)
        if found is not None:
            result = found
    if result.max_error > MATCH_TOL:
        raise InerterLabError(f"the realisation's admittance differs from Y by {result.max_error:.2g} (relative); "
                              "the coefficients may be too ill-conditioned", field="num")
    return result
