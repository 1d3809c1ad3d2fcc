"""The ceiling: the least quarter-car measure over every PR strut admittance of McMillan degree <= n.

Beside k2, the strut's admittance Y runs over two families (docs/synthesis.md states why together
they cover every PR Y of degree <= n without a pole at s = 0, the static stiffness staying k2's):

A. Y = num/den proper, den monic Hurwitz of degree n, written as its factors s + c and
   s^2 + a s + b (a, b, c > 0, log-parameterised); and Re Y(jw) = E(w^2)/|den(jw)|^2 with
   E(x) = p(x)^2 + x q(x)^2, deg p <= n/2, deg q <= (n - 1)/2 (free real coefficients: Lukacs'
   theorem, every polynomial >= 0 on [0, inf) has this form). num (degree <= n) is the unique
   solution of the linear equations "even part of num(s) den(-s) = E" (unique as den(s) and
   den(-s) are coprime). Every such Y is PR; every PR Y of degree <= n with no pole on the
   extended imaginary axis is one; poles on the axis are limits of them.
B. Y = b s + Y0, b > 0, Y0 of family A with degree n - 1: a pole at infinity reached exactly.

The measure is the catalogue's (``core.catalogue.measures``: J1, J1w, J3, J5 by core.ride's exact
H2 norm, J by the exact band peak) on the quarter car with Z = s Y. The search: from seeded starts
(normal in the parameters about the car's own scales sqrt(k2 / m2) [rad/s] and sqrt(k2 m2)
[N*s/m]), a local search (BFGS for the H2 measures, Nelder-Mead for the min-max J); the best is
kept and realised (``core.synthesis.realise``). It is a local search from many starts, not a
certificate: the value is an upper bound on the true ceiling, and a catalogue strut's optimum of
the same degree can never be below the true ceiling (tested: nor below this one).
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from core.catalogue.measures import ride_value, stiffness_polys
from core.catalogue.optimise import Question
from core.errors import InerterLabError
from core.rational.response import band_peak
from core.synthesis.admittance import Admittance
from core.synthesis.realise import Realisation, realise

#: Degrees the ceiling is computed for.
MAX_CEILING_DEGREE = 4
PENALTY = 1e30
#: A coefficient of the optimum (in the car's scaled units) below this share of the largest is 0.
SNAP = 1e-9


def _sizes(degree: int) -> tuple[int, int, int, int]:
    """(linear factors, quadratic factors, coefficients of p, of q) of family A at ``degree``."""
    return degree % 2, degree // 2, degree // 2 + 1, (degree + 1) // 2


def parameter_count(degree: int, family: str) -> int:
    """Number of parameters of family ``"A"`` or ``"B"`` at ``degree``."""
    if family == "B":
        return 1 + (parameter_count(degree - 1, "A") if degree > 1 else 1)
    lin, quad, np_, nq = _sizes(degree)
    return lin + 2 * quad + np_ + nq


@functools.cache
def _even_part_basis(degree: int) -> tuple[np.ndarray, np.ndarray]:
    """(sign, index): column j of ``sign * den[index]`` is ``even_part(s^j, den)``'s E, for a den of
    ``degree``. E's coefficient i is (-1)^i times s^(2i)'s in s^j den(-s), (-1)^i (-1)^k den[k] with
    k = 2i - j (0 where k is outside den); family A solves with it at every step of its search."""
    i, j = np.indices((degree + 1, degree + 1))
    k = 2 * i - j
    sign = np.where((k >= 0) & (k <= degree), (-1.0) ** (i + k), 0.0)
    return sign, np.clip(k, 0, degree)


def family_a(theta: np.ndarray, degree: int) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) of family A at scaled parameters ``theta`` (s and Y in the car's units), ascending."""
    lin, quad, np_, nq = _sizes(degree)
    theta = np.asarray(theta, dtype=float)
    den = np.ones(1)
    for c in np.exp(theta[:lin]):
        den = np.convolve(den, [c, 1.0])
    for a, b in np.exp(theta[lin:lin + 2 * quad]).reshape(quad, 2):
        den = np.convolve(den, [b, a, 1.0])
    p, q = theta[lin + 2 * quad:lin + 2 * quad + np_], theta[lin + 2 * quad + np_:lin + 2 * quad + np_ + nq]
    e = np.zeros(degree + 1)
    pp = np.convolve(p, p)
    e[: len(pp)] += pp
    if nq:
        qq = np.convolve(q, q)
        e[1: 1 + len(qq)] += qq  # x q(x)^2
    sign, index = _even_part_basis(degree)
    basis = sign * den[index]
    return np.linalg.solve(basis, e), den


def admittance_of(theta: np.ndarray, degree: int, family: str) -> tuple[np.ndarray, np.ndarray]:
    """(num, den) of Y in the car's scaled units for the family's parameters."""
    if family == "A":
        return family_a(theta, degree)
    b = math.exp(theta[0])
    if degree == 1:
        c = math.exp(theta[1])  # Y0 a damper: family A of degree 0 is a constant
        return np.array([c, b]), np.ones(1)
    n0, d0 = family_a(theta[1:], degree - 1)
    return P.polyadd(n0, b * P.polymulx(d0)), d0


@dataclass(frozen=True)
class Ceiling:
    """The least measure found over PR admittances of degree <= ``degree`` beside k2.

    Attributes
    ----------
    value : float
        The measure there (J [-], J1 or J1w [m/s^2], J3 [N], J5 [m]).
    admittance : Admittance
        Its strut admittance [N*s/m], ascending coefficients.
    degree : int
    question : Question
        Measure, car and road (the catalogue's).
    realisation : Realisation or None
        A strut realising the admittance (``core.synthesis.realise``), None when it could not be checked.
    """

    value: float
    admittance: Admittance
    degree: int
    question: Question
    realisation: Realisation | None

    def to_dict(self) -> dict:
        """``{"value", "num", "den", "degree", "strut"}`` (the ``ceiling`` command's document).

        ``strut`` is the realised network itself, ``{"terminals", "branches"}`` (null when not realised);
        its method and element count are the ``realise`` command's to give.
        """
        strut = self.realisation.strut.to_dict() if self.realisation else None
        return {"value": self.value, "num": list(self.admittance.num), "den": list(self.admittance.den),
                "degree": self.degree, "strut": strut}


def _measure(num: np.ndarray, den: np.ndarray, question: Question, omega: float, mag: float) -> float:
    """The question's measure with Y = mag * num(s / omega) / den(s / omega)."""
    powers = omega ** -np.arange(max(len(num), len(den)))
    n = mag * num * powers[: len(num)]
    d = den * powers[: len(den)]
    z_num = P.polymulx(n)  # Z = s Y
    polys = stiffness_polys(list(z_num), list(d), **question.car)
    if question.measure == "J":
        return band_peak(np.array(polys["x2"][::-1]), np.array(polys["den"][::-1]), question.fmin, question.fmax,
                         verify=False).J
    return ride_value(polys, question.measure, question.road)


def ceiling(degree: int, question: Question | None = None, starts: int | None = None, seed: int = 0) -> Ceiling:
    """The least measure over PR strut admittances of McMillan degree <= ``degree`` beside k2.

    Parameters
    ----------
    degree : int
        1 to :data:`MAX_CEILING_DEGREE`.
    question : Question, optional
        Measure, car, road and band (``core.catalogue.optimise.Question``); default J1, the paper's car.
    starts : int, optional
        Local searches per family (default 6 + 3 per parameter).
    seed : int
        Seed of the starting points.

    Returns
    -------
    Ceiling
    """
    from scipy import optimize

    if isinstance(degree, bool) or not isinstance(degree, int) or not 1 <= degree <= MAX_CEILING_DEGREE:
        raise InerterLabError(f"the degree must be an integer from 1 to {MAX_CEILING_DEGREE}, got {degree!r}",
                              field="degree")
    if starts is not None and (isinstance(starts, bool) or not isinstance(starts, int) or not 1 <= starts <= 500):
        raise InerterLabError(f"starts must be an integer from 1 to 500, got {starts!r}", field="starts")
    question = question or Question()
    car = question.car
    omega, mag = math.sqrt(car["k2"] / car["m2"]), math.sqrt(car["k2"] * car["m2"])
    rng = np.random.default_rng(seed)
    best = (math.inf, None, None)
    for family in ("A", "B"):
        dim = parameter_count(degree, family)

        def objective(theta: np.ndarray, family: str = family) -> float:
            try:
                with np.errstate(all="ignore"):
                    value = _measure(*admittance_of(theta, degree, family), question, omega, mag)
            except (InerterLabError, np.linalg.LinAlgError, ValueError, OverflowError, ZeroDivisionError):
                return PENALTY
            return value if math.isfinite(value) else PENALTY

        for _ in range(starts or 6 + 3 * dim):
            theta0 = rng.normal(0.0, 1.0, dim)
            if question.measure == "J":
                res = optimize.minimize(objective, theta0, method="Nelder-Mead",
                                        options={"xatol": 1e-8, "fatol": 1e-10, "maxiter": 800 * dim, "adaptive": True})
            else:
                res = optimize.minimize(objective, theta0, method="BFGS", options={"gtol": 1e-9, "maxiter": 400})
            if res.fun < best[0]:
                best = (float(res.fun), res.x.copy(), family)
    value, theta, family = best
    if theta is None or value >= PENALTY:
        raise InerterLabError("no PR admittance gave a finite measure; check the car and the road", field="degree")
    num, den = admittance_of(theta, degree, family)
    # An optimum on the family's edge (Y(0) -> 0, a factor -> 0) ends a rounding away from it: a
    # scaled coefficient below SNAP of the largest is that edge, and is set to 0.
    num = np.where(np.abs(num) < SNAP * np.abs(num).max(), 0.0, num)
    den = np.where(np.abs(den) < SNAP * np.abs(den).max(), 0.0, den)
    powers = omega ** -np.arange(max(len(num), len(den)))
    y = Admittance(tuple(mag * num * powers[: len(num)]), tuple(den * powers[: len(den)]))
    polys = stiffness_polys(list(P.polymulx(np.array(y.num))), list(y.den), **car)
    if question.measure == "J":  # the reported peak verified, as the catalogue's
        value = band_peak(np.array(polys["x2"][::-1]), np.array(polys["den"][::-1]), question.fmin, question.fmax).J
    else:
        value = ride_value(polys, question.measure, question.road)
    try:
        realisation = realise(y)
    except InerterLabError:
        realisation = None
    return Ceiling(float(value), y, degree, question, realisation)


@dataclass(frozen=True)
class CeilingDistance:
    """How far a catalogue strut's optimum is from the ceiling of its admittance's degree.

    Attributes
    ----------
    strut_id : str
        The catalogue's id (``s(b,c)``).
    value : float or None
        Its optimised measure (None or inf: undamped, no value).
    degree : int
        McMillan degree of its admittance at the optimum.
    ceiling_degree : int
        The degree of the ceiling it is measured from: its own, or 1 for a degree-0 strut (a
        damper: the ceiling of degree <= 1 holds every degree-0 admittance too).
    ceiling : float or None
        That ceiling's value (None when it was not given).
    distance_pct : float or None
        100 (value - ceiling) / ceiling [%]: how much worse than the best any strut of that degree
        can do; >= 0 up to the ceiling search's tolerance. None without a value or a ceiling.
    """

    strut_id: str
    value: float | None
    degree: int
    ceiling_degree: int
    ceiling: float | None
    distance_pct: float | None

    def to_dict(self) -> dict:
        """``{"id", "value", "degree", "ceiling_degree", "ceiling", "distance_pct"}``."""
        return {"id": self.strut_id, "value": self.value, "degree": self.degree,
                "ceiling_degree": self.ceiling_degree, "ceiling": self.ceiling, "distance_pct": self.distance_pct}


def entry_degree(entry: Mapping) -> int:
    """The admittance degree of a catalogue entry: its ``degree``, else from its strut at its values."""
    if entry.get("degree") is not None:
        return int(entry["degree"])
    from core.catalogue.structures import Strut as CatalogueStrut
    from core.synthesis.admittance import catalogue_admittance

    strut = CatalogueStrut.parse(entry["id"])
    params = entry.get("params") or {}
    if len(params) != len(strut.leaves):
        raise InerterLabError(f"catalogue entry {entry['id']!r} has neither a degree nor its values",
                              field="degree")
    return catalogue_admittance(strut, [params[leaf.symbol] for leaf in strut.leaves]).degree


def ceiling_distances(entries: Iterable[Mapping], ceilings: Mapping[int, float | Ceiling]) -> tuple[CeilingDistance, ...]:
    """Each catalogue strut's distance from the ceiling of its admittance's degree, in % of the ceiling.

    Parameters
    ----------
    entries : iterable of mapping
        Catalogue results: ``id``, ``value`` (the optimised measure; None when undamped) and
        ``degree`` (or ``params``, from which the degree is computed) — the entries of
        :meth:`core.catalogue.run.Catalogue.to_dict`'s ``networks``.
    ceilings : mapping
        ``{degree: ceiling value or Ceiling}`` for the same measure, car and road.

    Returns
    -------
    tuple of CeilingDistance
        In the entries' order. A strut whose degree has no ceiling given gets None.
    """
    values = {int(d): float(c.value if isinstance(c, Ceiling) else c) for d, c in ceilings.items()}
    out = []
    for entry in entries:
        degree = entry_degree(entry)
        at = max(degree, 1)
        top = values.get(at)
        value = entry.get("value")
        finite = value is not None and math.isfinite(value)
        distance = 100.0 * (value - top) / top if finite and top else None
        out.append(CeilingDistance(str(entry["id"]), float(value) if finite else None, degree, at, top, distance))
    return tuple(out)


#: Raised when the ceiling's search changes, so that answers kept under the old one are not read.
CEILING_VERSION = 1


def ceiling_key(degree: int, question: Question, seed: int = 0) -> str:
    """The store key of the degree-``degree`` ceiling for ``question``: a SHA-256 of the degree, the
    seed, the search's version and what the measure depends on (car, road or band, measure).

    In the catalogue's key space (``inerterlab:catalogue:``), so clearing a catalogue store clears it.
    """
    doc = question.relevant()
    for name in ("bounds", "starts", "seed", "version"):  # the catalogue's search, not the ceiling's
        doc.pop(name, None)
    doc.update(degree=int(degree), seed=int(seed), ceiling=CEILING_VERSION)
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"))
    return "inerterlab:catalogue:ceiling:" + hashlib.sha256(text.encode()).hexdigest()


def stored_ceiling(degree: int, question: Question, store, seed: int = 0) -> dict:
    """The ceiling's document (:meth:`Ceiling.to_dict` with ``"objective"``), from ``store`` when it
    is kept there, else computed by :func:`ceiling` and kept.

    Parameters
    ----------
    degree : int
        1 to :data:`MAX_CEILING_DEGREE`.
    question : Question
        Measure, car, road and band.
    store : object
        Any catalogue store (``get_many(keys)``, ``put(key, document)``; ``core.catalogue.store``).
    seed : int
        Seed of the starting points.
    """
    key = ceiling_key(degree, question, seed)
    kept = store.get_many([key]).get(key)
    if kept is not None:
        return kept
    doc = {**ceiling(degree, question, seed=seed).to_dict(), "objective": question.measure}
    store.put(key, doc)
    return doc
