"""Two-terminal networks of springs, dampers and inerters: the strut a realisation returns.

``{"terminals": [2, 3], "branches": [{"element": "spring", "nodes": [2, 4], "value": 5e4}, ...]}``:
the strut runs from the wheel (node 2) to the body (node 3), as the catalogue's struts do, through
joints numbered from 4 up; values [N/m], [N*s/m], [kg]. Bridges (non-series-parallel graphs) are
allowed. :func:`linked_network` puts a strut beside k2 in the quarter car of docs/networks.md, so any
page that takes a linked network can run it.

Two independent ways give a strut's admittance: :meth:`Strut.admittance` exactly, from the nodal
stiffness matrix with polynomial entries (Z = det K over the terminal A and the joints / det K over
the joints, terminal B the reference; Y = Z / s), and :meth:`Strut.admittance_at` numerically, by
a complex nodal solve at given frequencies (what tests check every realisation against).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError
from core.network.polynomials import ELEMENT_STIFFNESS, _poly_det
from core.synthesis.admittance import Admittance

STRUT_ELEMENTS = ("spring", "damper", "inerter")
#: Letters and symbols of the elements in expressions (as the catalogue's ``b -- c``).
SYMBOL = {"spring": "k", "damper": "c", "inerter": "b"}


@dataclass(frozen=True)
class StrutBranch:
    """One element of a strut: ``element`` between ``nodes`` with ``value`` [N/m, N*s/m or kg]."""

    element: str
    nodes: tuple[int, int]
    value: float

    def to_dict(self) -> dict:
        """``{"element", "nodes", "value"}`` as in the ``realise`` document."""
        return {"element": self.element, "nodes": [int(n) for n in self.nodes], "value": float(self.value)}


@dataclass(frozen=True)
class Strut:
    """A two-terminal network of springs, dampers and inerters.

    Attributes
    ----------
    terminals : tuple of int
        (A, B): the wheel side and the body side (2 and 3 by default).
    branches : tuple of StrutBranch
    expression : str or None
        The series-parallel text (``"b -- (c || k)"``), None for a bridge or an unknown structure.
    """

    terminals: tuple[int, int]
    branches: tuple[StrutBranch, ...]
    expression: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "terminals", tuple(int(t) for t in self.terminals))
        object.__setattr__(self, "branches", tuple(self.branches))
        a, b = self.terminals
        if a == b:
            raise InerterLabError("the two terminals of a strut must be different nodes", field="terminals")
        for i, br in enumerate(self.branches):
            where = f"branches[{i}]"
            if br.element not in STRUT_ELEMENTS:
                raise InerterLabError(f"{where}: element {br.element!r} is not one of {', '.join(STRUT_ELEMENTS)}",
                                      field=f"{where}.element")
            if len(br.nodes) != 2 or br.nodes[0] == br.nodes[1]:
                raise InerterLabError(f"{where}: nodes must be two different node numbers, got {br.nodes!r}",
                                      field=f"{where}.nodes")
            if not (isinstance(br.value, (int, float)) and math.isfinite(br.value) and br.value > 0):
                raise InerterLabError(f"{where}: value must be a finite number > 0, got {br.value!r}",
                                      field=f"{where}.value")
        reached, frontier = {a}, [a]
        while frontier:
            here = frontier.pop()
            for br in self.branches:
                if here in br.nodes:
                    there = br.nodes[1] if br.nodes[0] == here else br.nodes[0]
                    if there not in reached:
                        reached.add(there)
                        frontier.append(there)
        if b not in reached or reached != set(self.nodes):
            raise InerterLabError("every node of a strut must be joined to terminal A, and B reached from A",
                                  field="branches")

    @property
    def nodes(self) -> tuple[int, ...]:
        """Every node, ascending."""
        return tuple(sorted({*self.terminals, *(n for br in self.branches for n in br.nodes)}))

    @property
    def joints(self) -> tuple[int, ...]:
        """The nodes other than the terminals."""
        return tuple(n for n in self.nodes if n not in self.terminals)

    @property
    def elements(self) -> int:
        """Number of elements."""
        return len(self.branches)

    @classmethod
    def from_dict(cls, data: Mapping) -> Strut:
        """A strut from ``{"terminals": [A, B], "branches": [{"element", "nodes", "value"}, ...]}``."""
        if not isinstance(data, Mapping) or "terminals" not in data or "branches" not in data:
            raise InerterLabError("a strut is an object with 'terminals' and 'branches'", field="strut")
        try:
            branches = tuple(StrutBranch(str(b["element"]), tuple(int(n) for n in b["nodes"]), b["value"])
                             for b in data["branches"])
            terminals = tuple(int(t) for t in data["terminals"])
        except (KeyError, TypeError, ValueError):
            raise InerterLabError("each strut branch needs 'element', 'nodes' (two integers) and 'value'",
                                  field="branches") from None
        if len(terminals) != 2:
            raise InerterLabError("'terminals' must be two node numbers", field="terminals")
        return cls(terminals, branches, data.get("expression"))

    def to_dict(self) -> dict:
        """``{"terminals": [A, B], "branches": [...]}`` (the ``realise`` document's ``strut``)."""
        return {"terminals": list(self.terminals), "branches": [b.to_dict() for b in self.branches]}

    def _order(self) -> list[int]:
        """Terminal A, then the joints: the unknowns of the nodal equations (B is the reference)."""
        return [self.terminals[0], *self.joints]

    def admittance(self) -> Admittance:
        """Y(s) exactly: det K(A, joints) / (s det K(joints)), K the polynomial stiffness matrix."""
        order = self._order()
        pos = {n: i for i, n in enumerate(order)}
        size = len(order)
        k = [[np.zeros(1) for _ in range(size)] for _ in range(size)]
        for br in self.branches:
            z = br.value * np.asarray(ELEMENT_STIFFNESS[br.element])
            idx = [pos[n] for n in br.nodes if n in pos]
            for i in idx:
                k[i][i] = P.polyadd(k[i][i], z)
            if len(idx) == 2:
                i, j = idx
                k[i][j] = P.polysub(k[i][j], z)
                k[j][i] = P.polysub(k[j][i], z)
        num = _rounded_det(k)
        den = P.polymulx(_rounded_det([row[1:] for row in k[1:]]))
        return Admittance(tuple(num), tuple(den))

    def admittance_at(self, s: np.ndarray) -> np.ndarray:
        """Y at each complex ``s`` [rad/s] by a numerical nodal solve (unit velocity across A-B) [N*s/m]."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        order = self._order()
        pos = {n: i for i, n in enumerate(order)}
        y = np.zeros((s.size, len(order), len(order)), dtype=complex)
        for br in self.branches:
            num, den = {"spring": (br.value, s), "damper": (br.value, 1.0), "inerter": (br.value * s, 1.0)}[br.element]
            yb = np.broadcast_to(num / den, s.shape)
            idx = [pos[n] for n in br.nodes if n in pos]
            for i in idx:
                y[:, i, i] += yb
            if len(idx) == 2:
                i, j = idx
                y[:, i, j] -= yb
                y[:, j, i] -= yb
        if len(order) == 1:
            return y[:, 0, 0]
        # Velocity 1 at A, B at rest: the joints' velocities solve Y_jj v_j = -Y_jA; force = Y_AA + Y_Aj v_j.
        v = np.linalg.solve(y[:, 1:, 1:], -y[:, 1:, :1])
        return y[:, 0, 0] + (y[:, :1, 1:] @ v)[:, 0, 0]


def _rounded_det(matrix: list[list[np.ndarray]]) -> np.ndarray:
    """det of a polynomial matrix, coefficients that are rounding of cancelled terms set to 0.

    A coefficient below 1e-12 of the same expansion with every term counted positive (the
    permanent of |K|) is what is left of terms that cancel exactly, not a coefficient.
    """
    det = _poly_det(matrix)
    bound = _poly_det([[np.abs(e) for e in row] for row in matrix], positive=True)
    bound = np.concatenate((bound, np.zeros(max(0, len(det) - len(bound)))))[: len(det)]
    det[np.abs(det) <= 1e-12 * bound] = 0.0
    return det


def network_strut(network, terminals: tuple[int, int] = (2, 3), exclude: Sequence[str] = ("A",)) -> Strut:
    """The strut inside a quarter-car network (docs/networks.md): its springs, dampers and inerters
    between the terminals and the joints, without the branches named in ``exclude`` (k2 is ``A``).

    Parameters
    ----------
    network : core.network.Network
    terminals : tuple of int
        The wheel and body nodes [-].
    exclude : sequence of str
        Branch names left out (default k2, branch ``A``).
    """
    branches = tuple(StrutBranch(b.element, tuple(b.nodes), float(b.value)) for b in network.branches
                     if b.element in STRUT_ELEMENTS and b.name not in exclude and 0 not in b.nodes
                     and network.input not in b.nodes and b.value > 0)
    if not branches:
        raise InerterLabError("the network has no strut beside k2 between the wheel and the body", field="branches")
    return Strut(terminals, branches)


def linked_network(strut: Strut, car: Mapping[str, float] | None = None) -> dict:
    """The quarter-car network JSON (docs/networks.md) of ``strut`` beside k2, to link to any page.

    The paper's letters for the car (A k2, C m2, D m1, E k1, F the source); the strut's terminals
    become the wheel (2) and the body (3), its joints 4, 5, ...; its branches are named B, G, H
    (the first damper, inerter, spring, as the presets) then I, J, ...

    Parameters
    ----------
    strut : Strut
    car : mapping, optional
        ``m1`` [kg], ``m2`` [kg], ``k1`` [N/m], ``k2`` [N/m]; default the paper's vehicle.
    """
    from core.catalogue.structures import FIRST_NAME, SPARE_NAMES
    from core.defaults import DEFAULTS

    car = {name: float(DEFAULTS[f"vehicle.{name}"]) for name in ("m1", "m2", "k1", "k2")} | dict(car or {})
    a, b = strut.terminals
    renumber = {a: 2, b: 3, **{j: 4 + i for i, j in enumerate(strut.joints)}}
    branches = [
        {"name": "A", "element": "spring", "value": car["k2"], "nodes": [2, 3], "symbol": "k2"},
        {"name": "C", "element": "mass", "value": car["m2"], "nodes": [0, 3], "symbol": "m2"},
        {"name": "D", "element": "mass", "value": car["m1"], "nodes": [0, 2], "symbol": "m1"},
        {"name": "E", "element": "spring", "value": car["k1"], "nodes": [1, 2], "symbol": "k1"},
        {"name": "F", "element": "source", "nodes": [0, 1], "symbol": "x0"},
    ]
    first = {SYMBOL[e]: FIRST_NAME[{"spring": "k", "damper": "c", "inerter": "b"}[e]] for e in STRUT_ELEMENTS}
    spare = itertools.chain(SPARE_NAMES, (f"Z{i}" for i in itertools.count(1)))
    for br in strut.branches:
        letter = SYMBOL[br.element]
        name = first.pop(letter, None) or next(spare)
        branches.append({"name": name, "element": br.element, "value": br.value,
                         "nodes": [renumber[n] for n in br.nodes]})
    return {"input": 1, "output": 3, "branches": branches}
