"""The paper's quarter-car suspensions S1 (Fig. 2) and S2 (Fig. 8) as networks, and their closed forms.

Nodes: 0 ground of the inertial space, 1 road (displacement x0, the source F), 2 the wheel m1,
3 the body m2. Branches, with the paper's letters: A spring k2 (2-3), B damper c (2-3), C mass m2
(0-3), D mass m1 (0-2), E tyre spring k1 (1-2), F the source (0-1) and, in S2 only, G the inerter
b = m_i (2-3).

The tyre is a spring: Eq. (15) prints k1 (x1' - x0'), a velocity, but Eq. (17) follows only from
k1 (x1 - x0). Everything here uses the spring; :func:`paper_eq15_tyre_force` keeps the printed
version for display beside it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from core import defaults
from core.errors import InerterLabError
from core.network import Branch, Network
from core.quarter_car.frame import BODY, WHEEL, quarter_car_network
from core.params import Param, table
from core.rational.response import LEADING_RTOL, band_peak, companion_roots

LAYOUTS = ("S1", "S2")


@dataclass(frozen=True)
class QuarterCar:
    """Parameters of S1/S2.

    Parameters
    ----------
    m1 : float
        Unsprung (wheel) mass [kg].
    m2 : float
        Sprung (body) mass [kg].
    k1 : float
        Tyre stiffness [N/m].
    k2 : float
        Suspension stiffness [N/m].
    c : float
        Suspension damping [N*s/m].
    b : float
        Inertance of the two-terminal mass m_i [kg]; 0 is S1.
    """

    m1: float = defaults.DEFAULTS["vehicle.m1"]
    m2: float = defaults.DEFAULTS["vehicle.m2"]
    k1: float = defaults.DEFAULTS["vehicle.k1"]
    k2: float = defaults.DEFAULTS["vehicle.k2"]
    c: float = defaults.DEFAULTS["vehicle.c"]
    b: float = 0.0

    def __post_init__(self) -> None:
        validate(self.m1, self.m2, self.k1, self.k2, self.c, self.b)

    def to_dict(self) -> dict[str, float]:
        """``{"m1", "m2", "k1", "k2", "c", "b"}`` in SI units."""
        return {k: float(getattr(self, k)) for k in ("m1", "m2", "k1", "k2", "c", "b")}


#: The quarter car's parameters (Fig. 2, Fig. 8): the one table that the CLI flags, the page sliders,
#: validation and the tests read. Defaults are the paper's vehicle at Tab. 2 row 1 (S1); the physical
#: range is where the model's numbers are trustworthy (outside it the polynomials' coefficients span
#: more than double precision can resolve), the slider range what a page offers by default.
VEHICLE_PARAMS: Mapping[str, Param] = table((
    Param("m1", "m₁ wheel mass", "kg", defaults.DEFAULTS["vehicle.m1"], minimum=0.1, maximum=1e4,
          slider=(5.0, 100.0, 0.5), help="the wheel (unsprung) mass"),
    Param("m2", "m₂ body mass", "kg", defaults.DEFAULTS["vehicle.m2"], minimum=1.0, maximum=1e5,
          slider=(100.0, 1000.0, 1.0), help="the body (sprung) mass"),
    Param("k1", "k₁ tyre stiffness", "N/m", defaults.DEFAULTS["vehicle.k1"], minimum=1e2, maximum=1e8,
          slider=(50e3, 500e3, 1e3), help="the tyre stiffness"),
    Param("k2", "k₂ suspension stiffness", "N/m", defaults.DEFAULTS["vehicle.k2"], minimum=1.0, maximum=1e7,
          slider=(10e3, 200e3, 1e3), help="the suspension stiffness"),
    Param("c", "c suspension damping", "N·s/m", defaults.DEFAULTS["vehicle.c"], minimum=0.0, positive=False,
          maximum=1e6, slider=(0.0, 30e3, 10.0), help="the suspension damping"),
    Param("b", "m_i inertance (two-terminal mass)", "kg", 0.0, minimum=0.0, positive=False, maximum=1e5,
          slider=(0.0, 1000.0, 0.5), help="the inertance m_i of the two-terminal mass"),
))


def validate(m1: float, m2: float, k1: float, k2: float, c: float, b: float = 0.0) -> None:
    """Raise InerterLabError (naming the field) unless every value lies in its physical range.

    Masses and stiffnesses must be > their lower bound, c and b >= 0, all finite and below the upper
    bound of :data:`VEHICLE_PARAMS`.

    Parameters
    ----------
    m1, m2 : float
        Masses [kg].
    k1, k2 : float
        Stiffnesses [N/m].
    c : float
        Damping [N*s/m].
    b : float
        Inertance [kg].
    """
    for name, value in zip(VEHICLE_PARAMS, (m1, m2, k1, k2, c, b)):
        VEHICLE_PARAMS[name].check(value)


def network(layout: str, car: QuarterCar) -> Network:
    """S1 (Fig. 2b) or S2 (Fig. 8b) as a network, branches in the paper's order A-F (G).

    Parameters
    ----------
    layout : {"S1", "S2"}
    car : QuarterCar
        For S1 ``car.b`` must be 0 (S1 has no inerter).
    """
    layout = check_layout(layout)
    strut = [Branch("B", "damper", (WHEEL, BODY), car.c, "c")]
    if layout == "S2":
        strut.append(Branch("G", "inerter", (WHEEL, BODY), car.b, "m_i"))
    elif car.b:
        raise InerterLabError("S1 has no inerter: b applies to S2 only", field="b")
    return quarter_car_network({"m1": car.m1, "m2": car.m2, "k1": car.k1, "k2": car.k2}, strut, layout)


def check_layout(layout: str) -> str:
    """The layout name, upper-cased, or InerterLabError."""
    name = str(layout).upper()
    if name not in LAYOUTS:
        raise InerterLabError(f"unknown layout {layout!r}; use S1 (Fig. 2) or S2 (Fig. 8)", field="layout")
    return name


def quarter_car_coefficients(m1, m2, k1, k2, c, b):
    """Coefficients of x2/x0 of S2 (S1 when b = 0), descending powers of s, as two tuples.

    Expanding Eq. (20): with P = b s^2 + c s + k2, D = m1 m2 s^4 + k1 m2 s^2 + P ((m1 + m2) s^2 + k1)
    and N = k1 P. The one place this expansion is written: plain arithmetic, so the arguments may be
    floats (the optimiser's scalar inner loop) or numpy arrays (its vectorised grid).

    Parameters
    ----------
    m1, m2 : float or ndarray
        Masses [kg].
    k1, k2 : float or ndarray
        Stiffnesses [N/m].
    c : float or ndarray
        Damping [N*s/m].
    b : float or ndarray
        Inertance [kg].

    Returns
    -------
    num : tuple
        ``(k1 b, k1 c, k1 k2)``.
    den : tuple
        ``(d4, d3, d2, d1, d0)``.
    """
    mm = m1 + m2
    num = (k1 * b, k1 * c, k1 * k2)
    den = (m1 * m2 + b * mm, c * mm, k1 * m2 + k2 * mm + b * k1, c * k1, k1 * k2)
    return num, den


def quarter_car_polynomials(m1: float, m2: float, k1: float, k2: float, c: float, b: float) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of x2/x0 of S2 (S1 when b = 0) as arrays, descending powers of s.

    With array arguments the coefficients lie on the last axis (one polynomial a row). Tests check
    them against the network's polynomials.

    Parameters
    ----------
    m1, m2 : float or ndarray
        Masses [kg].
    k1, k2 : float or ndarray
        Stiffnesses [N/m].
    c : float or ndarray
        Damping [N*s/m].
    b : float or ndarray
        Inertance [kg].
    """
    num, den = quarter_car_coefficients(m1, m2, k1, k2, c, b)
    return np.stack(np.broadcast_arrays(*num), axis=-1), np.stack(np.broadcast_arrays(*den), axis=-1)


def dmf_closed_form(layout: str, car: QuarterCar, f_hz: np.ndarray) -> np.ndarray:
    """DMF by the paper's printed closed forms, Eq. (17) for S1 and Eq. (20) for S2 [-].

    Kept literally as printed (a product minus a square), independent of the network assembly, so
    that tests can compare the two.
    """
    return np.abs(closed_form_transfer(layout, car, 2j * np.pi * np.asarray(f_hz, dtype=float)))


def closed_form_transfer(layout: str, car: QuarterCar, s: np.ndarray) -> np.ndarray:
    """x2/x0 at ``s`` [rad/s] by the printed Eq. (17) (S1) or Eq. (20) (S2), in the precision of ``s``.

    The product minus a square cancels near a lightly damped resonance (a relative error of ~1e-10
    in float64 there); the tests pass ``s`` as ``np.clongdouble`` to get a reference finer than that.
    """
    m1, m2, k1, k2, c = car.m1, car.m2, car.k1, car.k2, car.c
    if check_layout(layout) == "S1":
        return k1 * (k2 + c * s) / (
            (m1 * s**2 + k1 + k2 + c * s) * (m2 * s**2 + k2 + c * s) - (k2 + c * s) ** 2
        )
    mi = car.b
    return k1 * (k2 + c * s + mi * s**2) / (
        (m1 * s**2 + mi * s**2 + k1 + k2 + c * s) * (m2 * s**2 + mi * s**2 + k2 + c * s)
        - (k2 + c * s + mi * s**2) ** 2
    )


def paper_eq15_tyre_force(k1: float, x1_dot: float, x0_dot: float) -> float:
    """The tyre force as Eq. (15) prints it, k1 (x1' - x0') [N] -- dimensionally a slip.

    k1 [N/m] times a velocity [m/s] is not a force. Eq. (17) follows from the spring force
    k1 (x1 - x0); the project uses that. This function exists only to show the printed term.
    """
    return k1 * (x1_dot - x0_dot)


def quarter_car_band_peak(m1: float, m2: float, k1: float, k2: float, c: float, b: float,
                 fmin: float, fmax: float) -> tuple[float, float]:
    """Exact band peak of S2 (S1 when b = 0) in scalar arithmetic: the optimiser's inner loop.

    The method of :func:`core.rational.response.band_peak` written out for Eq. (20): with w = omega^2 scaled
    by W = sqrt(d0/d4), |N|^2 and |D|^2 become p(u) = 1 + (g - 2 beta) u + beta^2 u^2 and
    q(u) = (1 + e1 u + u^2)^2 + u (o0 + o1 u)^2, and DMF^2 = p/q exactly. Tests check it against the
    general method; an undamped network (c = 0) goes through the general one.

    Parameters
    ----------
    m1, m2 : float
        Masses [kg].
    k1, k2 : float
        Stiffnesses [N/m].
    c : float
        Damping [N*s/m].
    b : float
        Inertance [kg].
    fmin, fmax : float
        Band [Hz].

    Returns
    -------
    J : float
        max DMF over the band [-].
    f_peak_hz : float
        Where it is [Hz].
    """
    if c == 0:
        num, den = quarter_car_polynomials(m1, m2, k1, k2, c, b)
        peak = band_peak(num, den, fmin, fmax, verify=False)  # the optimiser verifies what it reports
        return peak.J, peak.f_peak_hz
    _, (d4, d3, d2, d1, d0) = quarter_car_coefficients(m1, m2, k1, k2, c, b)
    big_w = math.sqrt(d0 / d4)  # omega_ref^2 [rad^2/s^2]
    root_w = math.sqrt(big_w)
    e1 = -d2 * big_w / d0
    o0 = d1 * root_w / d0
    o1 = -d3 * big_w * root_w / d0
    beta = b * big_w / k2
    gamma = c * c * big_w / (k2 * k2)
    p = (1.0, gamma - 2.0 * beta, beta * beta)
    q = (1.0, 2.0 * e1 + o0 * o0, e1 * e1 + 2.0 + 2.0 * o0 * o1, 2.0 * e1 + o1 * o1, 1.0)
    dp = (p[1], 2.0 * p[2])
    dq = (q[1], 2.0 * q[2], 3.0 * q[3], 4.0)
    r = [0.0] * 6
    for i, a in enumerate(dp):
        for j, v in enumerate(q):
            r[i + j] += a * v
    for i, a in enumerate(p):
        for j, v in enumerate(dq):
            r[i + j] -= a * v
    size = max(abs(v) for v in r)
    while len(r) > 1 and abs(r[-1]) <= LEADING_RTOL * size:  # see core.rational.response: rounding-level b
        r.pop()
    two_pi = 2.0 * math.pi
    u_lo = (two_pi * fmin) ** 2 / big_w
    u_hi = (two_pi * fmax) ** 2 / big_w
    candidates = [u_lo, u_hi]
    if len(r) > 1:
        candidates += [z.real for z in companion_roots(r) if u_lo < z.real < u_hi]
    best_u, best_g = u_lo, -1.0
    for u in candidates:
        # |D|^2 as E^2 + u O^2 unexpanded: exact to rounding even at a sharp resonance where E ~ 0.
        e = 1.0 + u * (e1 + u)
        o = o0 + o1 * u
        g = (p[0] + u * (p[1] + u * p[2])) / (e * e + u * o * o)
        if g > best_g:
            best_u, best_g = u, g
    return math.sqrt(best_g), min(max(math.sqrt(best_u * big_w) / two_pi, fmin), fmax)
