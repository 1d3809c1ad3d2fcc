"""The quarter car's outputs over the road: body and wheel polynomials of S1, S2 or any network.

See :mod:`core.ride` for the table of outputs.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError
from core.network import Network
from core.quarter_car.model import quarter_car_coefficients
from core.rational.poly import divide_by_s, list_sub

OUTPUTS = ("body", "wheel", "body_acc", "travel", "tyre_load")
OUTPUT_UNITS = {"body": "-", "wheel": "-", "body_acc": "1/s²", "travel": "-", "tyre_load": "N/m"}


@dataclass(frozen=True)
class RidePolynomials:
    """The body and wheel displacements over the road's, on one denominator (ascending powers of s).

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
            return [0.0, 0.0, *self.body], d
        if output == "travel":
            return list_sub(self.body, self.wheel), d
        if output == "tyre_load":
            return [self.k1 * v for v in list_sub(self.wheel, self.den)], d
        raise InerterLabError(f"unknown output {output!r}; use one of {', '.join(OUTPUTS)}", field="output")

    def velocity_transfer(self, output: str) -> tuple[list[float], list[float]] | None:
        """``output`` over the road *velocity* (the displacement transfer / s), or None when it has a
        pole at s = 0 (a displacement the road's infinite low-frequency content makes unbounded)."""
        num, den = self.displacement_transfer(output)
        parts = {"travel": (self.body, self.wheel), "tyre_load": (self.wheel, self.den)}.get(output, (num,))
        scale = max(abs(v) for part in parts for v in part) * (self.k1 if output == "tyre_load" else 1.0)
        reduced = divide_by_s(num, scale)
        if reduced is None:
            if den[0] == 0.0:  # s divides D too: cancel it
                return num, den[1:]
            return None
        while len(reduced) > 1 and den[0] == 0.0 and reduced[0] == 0.0:
            reduced, den = reduced[1:], den[1:]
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
    body, den = quarter_car_coefficients(m1, m2, k1, k2, c, b)  # Eq. (20)'s, highest power first
    return RidePolynomials(tuple(den[::-1]), tuple(body[::-1]), (k1 * k2, k1 * c, k1 * (m2 + b)), float(k1),
                           float(m1 + m2))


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
    nodes = network.node_transfers()  # x1 and x2 over one denominator, np.polyval's order: reversed
    return RidePolynomials(tuple(nodes.denominator[::-1].tolist()),
                           tuple(nodes.numerator(network.output)[::-1].tolist()),
                           tuple(nodes.numerator(wheel)[::-1].tolist()), k1, float(mass))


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
    d = P.polyval(s, polys.den)
    values = {}
    for name in outputs:
        num, _ = polys.displacement_transfer(name)
        values[name] = P.polyval(s, num) / d
    return RideResponse(f_hz, values)


