"""Ride comfort, road holding and suspension travel under a random road (Smith & Wang 2004).

Outputs of a quarter car (S1, S2 or any network whose input drives a tyre spring), as transfer
functions from the road displacement x0 (all over one denominator D(s)):

=============  =================================  =====================
output         transfer function                  unit
=============  =================================  =====================
``body``       x2 / x0 (the DMF, Eq. 17, 20)       [-]
``wheel``      x1 / x0                            [-]
``body_acc``   s^2 x2 / x0                        [1/s^2]
``travel``     (x2 - x1) / x0                     [-]
``tyre_load``  k1 (x1 - x0) / x0                  [N/m]
=============  =================================  =====================

Under the road Psi(n) = kappa n^-2 (``core.road``) the road velocity is white, and the RMS of an
output is 2 pi sqrt(V kappa) ||H||_2 with H the transfer function from road *velocity* (the table's
entries divided by s). The H2 norm is exact: Åström's polynomial (Routh-table) algorithm on the
rational function, never a sampled sum. The measures (Smith & Wang's names):

- J1  RMS body acceleration [m/s^2];
- J1w the same through ISO 2631-1's Wk weighting filter [m/s^2] (:func:`wk_polynomials`);
- J3  RMS dynamic tyre load [N] (``J3_rel`` = J3 / ((m1 + m2) g), a share of the static wheel load);
- J5  RMS suspension travel [m].

An undamped design (a pole on the imaginary axis) has infinite RMS: ``RideMeasures.unbounded``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from core.errors import InerterLabError
from core.network import Network
from core.quarter_car import validate
from core.road import Road

#: Standard gravity [m/s^2] for the static wheel load (m1 + m2) g.
GRAVITY = 9.80665
OUTPUTS = ("body", "wheel", "body_acc", "travel", "tyre_load")
OUTPUT_UNITS = {"body": "-", "wheel": "-", "body_acc": "1/s²", "travel": "-", "tyre_load": "N/m"}
#: The ride measures, by Smith & Wang's names, and their units.
MEASURES = ("J1", "J1w", "J3", "J5")
MEASURE_UNITS = {"J1": "m/s²", "J1w": "m/s²", "J3": "N", "J5": "m"}
MEASURE_LABELS = {"J1": "RMS body acceleration", "J1w": "RMS Wk-weighted body acceleration",
                  "J3": "RMS dynamic tyre load", "J5": "RMS suspension travel"}
# A constant term this small beside the polynomials' own is rounding of an exact zero.
_ZERO_RTOL = 1e-9

# ----------------------------------------------------------------- polynomial helpers (plain floats)


def _pmul(p: Sequence[float], q: Sequence[float]) -> tuple[float, ...]:
    """Product of two polynomials (descending coefficients)."""
    out = [0.0] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, c in enumerate(q):
            out[i + j] += a * c
    return tuple(out)


def _psub(p: Sequence[float], q: Sequence[float]) -> list[float]:
    """p - q (descending coefficients, aligned at the constant term)."""
    n = max(len(p), len(q))
    p = [0.0] * (n - len(p)) + list(p)
    q = [0.0] * (n - len(q)) + list(q)
    return [a - c for a, c in zip(p, q)]


def _divide_by_s(p: Sequence[float], scale: float) -> list[float] | None:
    """p / s when p's constant term is zero to rounding (relative to ``scale``), else None."""
    if abs(p[-1]) > _ZERO_RTOL * scale:
        return None
    return list(p[:-1]) or [0.0]


# ISO 2631-1 Annex A, Wk: band limits f1, f2 (Butterworth, Q = 1/sqrt 2), a-v transition f3, f4, Q4,
# upward step f5, Q5, f6, Q6 [Hz]. The step is normalised to 1 at high frequency (its DC gain is
# (f5/f6)^2), which is what ISO 2631-1's Table 3 tabulates (|Wk| = 0.482 at 1 Hz, 1.054 at 6.3 Hz).
WK_CONSTANTS = {"f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "Q4": 0.63,
                "f5": 2.37, "Q5": 0.91, "f6": 3.35, "Q6": 0.91}


def wk_polynomials() -> tuple[tuple[float, ...], tuple[float, ...]]:
    """ISO 2631-1 Wk (vertical, seated) as one rational filter, descending powers of s [rad/s].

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
    num = _pmul(_pmul(_pmul((1.0, 0.0, 0.0), (w2 * w2,)), (w4 * w4 / w3, w4 * w4)), (1.0, w5 / q5, w5 * w5))
    den = _pmul(_pmul(_pmul((1.0, r2 * w1, w1 * w1), (1.0, r2 * w2, w2 * w2)),
                      (1.0, w4 / q4, w4 * w4)), (1.0, w6 / q6, w6 * w6))
    return num, den


_WK_NUM, _WK_DEN = wk_polynomials()


def wk_weighting(f_hz: np.ndarray) -> np.ndarray:
    """|Wk| of ISO 2631-1 at ``f_hz`` [Hz] [-]."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return np.abs(np.polyval(_WK_NUM, s) / np.polyval(_WK_DEN, s))


def h2_norm_squared(num: Sequence[float], den: Sequence[float]) -> float:
    """||N/D||_2^2 = (1/2 pi) integral |N(jw)/D(jw)|^2 dw, exactly (Åström's algorithm).

    Åström, *Introduction to Stochastic Control Theory* (1970), Ch. 5 Thm 2.2: the Routh table of D
    gives alpha_k, the same reduction of N gives beta_k, and the integral is sum beta_k^2 / (2 alpha_k).
    Frequencies are first scaled by w = (d_n / d_0)^(1/n) so the coefficients are of comparable size.

    Parameters
    ----------
    num, den : sequence of float
        Descending powers of s.

    Returns
    -------
    float
        The squared norm [unit^2 * rad/s]; ``inf`` when D is not Hurwitz (an undamped or unstable
        mode, e.g. c = 0) or N/D is not strictly proper; 0 for N = 0.
    """
    den = list(den)
    while den and den[0] == 0.0:
        den.pop(0)
    num = list(num)
    while num and num[0] == 0.0:
        num.pop(0)
    n = len(den) - 1
    if not num:
        return 0.0
    if n < 1 or len(num) > n:
        return math.inf
    lead = den[0]
    if den[-1] / lead <= 0.0:
        return math.inf
    w = (den[-1] / lead) ** (1.0 / n)
    inv = 1.0 / w
    # s = w sigma: the coefficient of s^(n-i) in D gains w^(n-i); of s^(n-1-j) in N, w^(n-1-j); / (lead w^n).
    a, f = [], 1.0 / lead
    for d in den:
        a.append(d * f)
        f *= inv
    off = n - len(num)  # N padded to n coefficients b_1 .. b_n
    b, f = [0.0] * off, inv ** (off + 1) / lead
    for c in num:
        b.append(c * f)
        f *= inv
    # The Routh table in two rows (even- and odd-indexed coefficients of D) and N split alike:
    # A_{k-1} = A_odd + (A_even - alpha s A_odd), B_{k-1} = B_k - beta A_odd.
    r0, r1, be, bo = a[0::2], a[1::2], b[0::2], b[1::2]
    total = 0.0
    for _ in range(n):
        a1 = r1[0]
        if not a1 > 0.0:  # Routh: D is not Hurwitz (an undamped or unstable mode)
            return math.inf
        alpha, beta = r0[0] / a1, be[0] / a1
        total += beta * be[0] / (2.0 * r0[0])
        tail = r1[1:]
        be, bo = bo, [x - beta * y for x, y in zip(be[1:], tail)]
        tail.append(0.0)
        r0, r1 = r1, [x - alpha * y for x, y in zip(r0[1:], tail)]
    return total * w


# ----------------------------------------------------------------- the quarter car's polynomials


@dataclass(frozen=True)
class RidePolynomials:
    """The body and wheel displacements over the road's, on one denominator (descending powers of s).

    Attributes
    ----------
    den : tuple of float
        D(s).
    body : tuple of float
        N2(s): x2 / x0 = N2 / D.
    wheel : tuple of float
        N1(s): x1 / x0 = N1 / D.
    k1 : float
        Tyre stiffness [N/m].
    mass : float
        Total supported mass (m1 + m2, every mass of a network) [kg], for the static wheel load.
    """

    den: tuple[float, ...]
    body: tuple[float, ...]
    wheel: tuple[float, ...]
    k1: float
    mass: float

    def to_dict(self) -> dict:
        """JSON-ready, lossless."""
        return {"den": list(self.den), "body": list(self.body), "wheel": list(self.wheel),
                "k1": self.k1, "mass": self.mass}

    def displacement_transfer(self, output: str) -> tuple[list[float], list[float]]:
        """Numerator and denominator of ``output`` over the road displacement x0 (see the module table)."""
        d = list(self.den)
        if output == "body":
            return list(self.body), d
        if output == "wheel":
            return list(self.wheel), d
        if output == "body_acc":
            return [*self.body, 0.0, 0.0], d
        if output == "travel":
            return _psub(self.body, self.wheel), d
        if output == "tyre_load":
            return [self.k1 * v for v in _psub(self.wheel, self.den)], d
        raise InerterLabError(f"unknown output {output!r}; use one of {', '.join(OUTPUTS)}", field="output")

    def velocity_transfer(self, output: str) -> tuple[list[float], list[float]] | None:
        """``output`` over the road *velocity* (the displacement transfer / s), or None when it has a
        pole at s = 0 (a displacement the road's infinite low-frequency content makes unbounded)."""
        num, den = self.displacement_transfer(output)
        parts = {"travel": (self.body, self.wheel), "tyre_load": (self.wheel, self.den)}.get(output, (num,))
        scale = max(abs(v) for part in parts for v in part) * (self.k1 if output == "tyre_load" else 1.0)
        reduced = _divide_by_s(num, scale)
        if reduced is None:
            if den[-1] == 0.0:  # s divides D too: cancel it
                return num, den[:-1]
            return None
        while len(reduced) > 1 and den[-1] == 0.0 and reduced[-1] == 0.0:
            reduced, den = reduced[:-1], den[:-1]
        return reduced, den


def quarter_car_ride_polynomials(m1: float, m2: float, k1: float, k2: float, c: float, b: float) -> RidePolynomials:
    """S2 (S1 when b = 0): D of Eq. (20), N2 = k1 (b s^2 + c s + k2), N1 = k1 ((m2 + b) s^2 + c s + k2).

    Parameters
    ----------
    m1, m2 : float
        Wheel and body masses [kg].
    k1, k2 : float
        Tyre and suspension stiffnesses [N/m].
    c : float
        Damping [N*s/m].
    b : float
        Inertance [kg].
    """
    mm = m1 + m2
    den = (m1 * m2 + b * mm, c * mm, k1 * m2 + k2 * mm + b * k1, c * k1, k1 * k2)
    return RidePolynomials(den, (k1 * b, k1 * c, k1 * k2), (k1 * (m2 + b), k1 * c, k1 * k2), float(k1), float(mm))


def wheel_node(network: Network) -> tuple[int, float]:
    """The wheel node (far end of the tyre spring from the input) and the tyre stiffness k1 [N/m].

    Raises
    ------
    InerterLabError
        When the input node is not joined to the rest by exactly one spring, or the wheel is the body.
    """
    at_input = [b for b in network.branches if b.element != "source" and network.input in b.nodes]
    if len(at_input) != 1 or at_input[0].element != "spring":
        found = ", ".join(f"{b.name} ({b.element})" for b in at_input) or "none"
        raise InerterLabError(
            f"the ride measures need a tyre spring: exactly one spring between the input node {network.input} "
            f"and the wheel; the input node has {found}", field="network")
    tyre = at_input[0]
    wheel = tyre.nodes[0] if tyre.nodes[1] == network.input else tyre.nodes[1]
    if wheel == 0 or wheel == network.output:
        raise InerterLabError(
            f"the tyre spring {tyre.name!r} joins the input to node {wheel}, which is "
            f"{'the ground' if wheel == 0 else 'the body (output)'}; the wheel must be a node of its own",
            field="network")
    return wheel, float(tyre.value)


def ride_polynomials(network: Network) -> RidePolynomials:
    """:class:`RidePolynomials` of any network: wheel = far end of the tyre spring, body = ``output``.

    Parameters
    ----------
    network : Network
        With a tyre spring at its input and a mass at its output node.
    """
    wheel, k1 = wheel_node(network)
    if not any(b.element == "mass" and network.output in b.nodes for b in network.branches):
        raise InerterLabError(
            f"the ride measures need a body mass: the output node {network.output} has no mass branch",
            field="network")
    mass = sum(b.value for b in network.branches if b.element == "mass")
    num2, den2 = network.transfer_polynomials()
    num1, den1 = dataclasses.replace(network, output=wheel).transfer_polynomials()
    # Both denominators are det K_ff; they differ only by the powers of s each cancelled.
    if len(den1) > len(den2):
        num2, den2 = np.append(num2, np.zeros(len(den1) - len(den2))), den1
    elif len(den2) > len(den1):
        num1 = np.append(num1, np.zeros(len(den2) - len(den1)))
    return RidePolynomials(tuple(map(float, den2)), tuple(map(float, num2)), tuple(map(float, num1)), k1, float(mass))


def polynomials_of(design: Network | RidePolynomials) -> RidePolynomials:
    """``design`` as :class:`RidePolynomials` (a network is converted)."""
    return design if isinstance(design, RidePolynomials) else ride_polynomials(design)


# ----------------------------------------------------------------- frequency responses


@dataclass(frozen=True)
class RideResponse:
    """The outputs' transfer functions from the road displacement x0 on a frequency grid.

    Attributes
    ----------
    f_hz : ndarray
        Frequencies [Hz].
    values : dict
        ``{output: complex ndarray}`` (units in :data:`OUTPUT_UNITS`).
    """

    f_hz: np.ndarray
    values: Mapping[str, np.ndarray]

    def magnitude(self, output: str) -> np.ndarray:
        """|H| of ``output`` [its unit]."""
        return np.abs(self.values[output])

    def phase_deg(self, output: str) -> np.ndarray:
        """Phase of ``output`` [deg], unwrapped along the grid."""
        return np.degrees(np.unwrap(np.angle(self.values[output])))

    def to_dict(self) -> dict:
        """``{"f_hz": [...], "<output>": {"magnitude": [...], "phase_deg": [...]}, ...}``."""
        out: dict = {"f_hz": self.f_hz.tolist()}
        for name in self.values:
            out[name] = {"magnitude": self.magnitude(name).tolist(), "phase_deg": self.phase_deg(name).tolist()}
        return out


def ride_response(design: Network | RidePolynomials, f_hz: np.ndarray,
                  outputs: Sequence[str] = OUTPUTS) -> RideResponse:
    """Magnitude and phase of each output over the road displacement at ``f_hz`` [Hz].

    Parameters
    ----------
    design : Network or RidePolynomials
    f_hz : array_like
        Frequencies [Hz].
    outputs : sequence of str
        Which of :data:`OUTPUTS`.
    """
    polys = polynomials_of(design)
    f_hz = np.asarray(f_hz, dtype=float)
    s = 2j * np.pi * f_hz
    d = np.polyval(polys.den, s)
    values = {}
    for name in outputs:
        num, _ = polys.displacement_transfer(name)
        values[name] = np.polyval(num, s) / d
    return RideResponse(f_hz, values)


# ----------------------------------------------------------------- the measures


@dataclass(frozen=True)
class RideMeasures:
    """Smith & Wang's ride measures of one design on one road.

    Attributes
    ----------
    J1 : float
        RMS body acceleration [m/s^2].
    J1w : float
        RMS ISO 2631-1 Wk-weighted body acceleration [m/s^2].
    J3 : float
        RMS dynamic tyre load [N].
    J3_rel : float
        J3 / ((m1 + m2) g): the share of the static wheel load [-].
    J5 : float
        RMS suspension travel [m].
    road : Road
        The road.
    static_load : float
        (m1 + m2) g [N].
    unbounded : bool
        True when some measure is infinite (an undamped mode); those values are ``inf``.
    """

    J1: float
    J1w: float
    J3: float
    J3_rel: float
    J5: float
    road: Road
    static_load: float
    unbounded: bool = False

    def value(self, measure: str) -> float:
        """The measure ``"J1"``, ``"J1w"``, ``"J3"``, ``"J5"`` (or ``"J3_rel"``)."""
        if measure not in (*MEASURES, "J3_rel"):
            raise InerterLabError(f"unknown ride measure {measure!r}; use one of {', '.join(MEASURES)}",
                                  field="objective")
        return getattr(self, measure)

    @property
    def unbounded_measures(self) -> tuple[str, ...]:
        """Names of the infinite measures."""
        return tuple(m for m in MEASURES if not math.isfinite(getattr(self, m)))

    def to_dict(self) -> dict:
        """``{"J1", "J1w", "J3", "J3_rel", "J5", "static_load", "unbounded", "kappa", "speed", "road"}``.

        Infinite values stay ``inf`` here (lossless); the CLI's JSON writes them as null.
        """
        return {"J1": self.J1, "J1w": self.J1w, "J3": self.J3, "J3_rel": self.J3_rel, "J5": self.J5,
                "static_load": self.static_load, "unbounded": self.unbounded, **self.road.to_dict()}

    @classmethod
    def from_dict(cls, data: Mapping) -> RideMeasures:
        """The inverse of :meth:`to_dict` (None read as inf)."""
        def num(key):
            return math.inf if data[key] is None else float(data[key])
        return cls(num("J1"), num("J1w"), num("J3"), num("J3_rel"), num("J5"), Road.from_dict(data),
                   float(data["static_load"]), bool(data["unbounded"]))


def _norm(polys: RidePolynomials, output: str, weight: tuple | None = None) -> float:
    tf = polys.velocity_transfer(output)
    if tf is None:
        return math.inf
    num, den = tf
    if weight is not None:
        num, den = _pmul(num, weight[0]), _pmul(den, weight[1])
    return math.sqrt(h2_norm_squared(num, den))


def measures_of(polys: RidePolynomials, road: Road) -> RideMeasures:
    """The four measures of ``polys`` on ``road`` (2 pi sqrt(V kappa) ||H||_2 each)."""
    gain = road.rms_factor
    j1 = gain * _norm(polys, "body_acc")
    j1w = gain * _norm(polys, "body_acc", (_WK_NUM, _WK_DEN)) if math.isfinite(j1) else math.inf
    j3 = gain * _norm(polys, "tyre_load")
    j5 = gain * _norm(polys, "travel")
    load = polys.mass * GRAVITY
    values = (j1, j1w, j3, j5)
    return RideMeasures(j1, j1w, j3, j3 / load, j5, road, load,
                        unbounded=not all(math.isfinite(v) for v in values))


def ride_measures(design: Network | RidePolynomials, road: Road) -> RideMeasures:
    """J1, J1w, J3 (and J3_rel), J5 of any network (or its :class:`RidePolynomials`) on ``road``.

    Parameters
    ----------
    design : Network or RidePolynomials
        A network with a tyre spring at its input and a body mass at its output.
    road : Road

    Returns
    -------
    RideMeasures
    """
    return measures_of(polynomials_of(design), road)


def _h2_quartic(b1: float, b2: float, b3: float, b4: float,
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


def quarter_car_measure(measure: str, m1: float, m2: float, k1: float, k2: float, c: float, b: float,
                        rms_factor: float) -> float:
    """One measure of S2 (S1 when b = 0), unchecked scalar arithmetic: the optimisers' inner loop.

    Parameters
    ----------
    measure : {"J1", "J1w", "J3", "J5"}
    m1, m2, k1, k2, c, b : float
        The quarter car [kg, kg, N/m, N/m, N*s/m, kg].
    rms_factor : float
        ``Road.rms_factor`` = 2 pi sqrt(V kappa).

    Returns
    -------
    float
        The measure [m/s^2, N or m]; ``inf`` for an undamped design.
    """
    mm = m1 + m2
    d4, d3, d2, d1, d0 = m1 * m2 + b * mm, c * mm, k1 * m2 + k2 * mm + b * k1, c * k1, k1 * k2
    # Over road velocity: s N2 / D, k1 (N1 - D) / (s D) = -k1 s (d4 s^2 + d3 s + k2 mm) / D, and
    # (N2 - N1) / (s D) = -k1 m2 s / D (the constant terms cancel exactly, Eq. 20's N and D).
    if measure == "J1":
        sq = _h2_quartic(k1 * b, k1 * c, k1 * k2, 0.0, d4, d3, d2, d1, d0)
    elif measure == "J3":
        sq = _h2_quartic(k1 * d4, k1 * d3, k1 * k2 * mm, 0.0, d4, d3, d2, d1, d0)
    elif measure == "J5":
        sq = _h2_quartic(0.0, 0.0, k1 * m2, 0.0, d4, d3, d2, d1, d0)
    elif measure == "J1w":
        if not (d3 > 0.0 and d1 > 0.0):
            return math.inf
        sq = h2_norm_squared(_pmul((k1 * b, k1 * c, k1 * k2, 0.0), _WK_NUM), _pmul((d4, d3, d2, d1, d0), _WK_DEN))
    else:
        raise InerterLabError(f"unknown ride measure {measure!r}; use one of {', '.join(MEASURES)}",
                              field="objective")
    return rms_factor * math.sqrt(sq)


def quarter_car_measures(m1: float, m2: float, k1: float, k2: float, c: float, b: float,
                         road: Road) -> RideMeasures:
    """The four measures of S2 (S1 when b = 0) with the paper's parameters, fast (scalar arithmetic).

    Parameters
    ----------
    m1, m2 : float
        Wheel and body masses [kg].
    k1, k2 : float
        Tyre and suspension stiffnesses [N/m].
    c : float
        Damping [N*s/m]; 0 gives unbounded measures.
    b : float
        Inertance [kg].
    road : Road

    Returns
    -------
    RideMeasures
    """
    validate(m1, m2, k1, k2, c, b)
    gain = road.rms_factor
    j1, j1w, j3, j5 = (quarter_car_measure(m, m1, m2, k1, k2, c, b, gain) for m in MEASURES)
    load = (m1 + m2) * GRAVITY
    return RideMeasures(j1, j1w, j3, j3 / load, j5, road, load,
                        unbounded=not all(math.isfinite(v) for v in (j1, j1w, j3, j5)))
