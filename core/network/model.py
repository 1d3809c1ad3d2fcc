"""Branch and Network: what a network is, and every rule a valid one keeps.

A network is nodes (0 is the ground of the inertial space) and branches between two of them; one
branch is the displacement source. Errors name the branch and the fix, and carry the offending
part of the description as ``field`` (``"branches[1].value"``, ``"output"``, ...), so a front end
can point at it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from core.errors import InerterLabError
from core.network import polynomials
from core.network.polynomials import ELEMENT_STIFFNESS, NodeTransfers

ELEMENTS = (*ELEMENT_STIFFNESS, "source")
#: Units of each element's value, for messages and pages.
ELEMENT_UNITS = {"spring": "N/m", "damper": "N*s/m", "inerter": "kg", "mass": "kg", "source": ""}


def branch_field(index: int, key: str) -> str:
    """The ``field`` of an error about one entry of branch number ``index`` (0-based, file order)."""
    return f"branches[{index}].{key}"


@dataclass(frozen=True)
class Branch:
    """One branch of a network.

    Parameters
    ----------
    name : str
        The branch's letter, as in the paper's Fig. 2b and Fig. 8b (``"A"`` ... ``"G"``).
    element : str
        One of ``spring``, ``damper``, ``inerter``, ``mass``, ``source``.
    nodes : tuple of int
        The two nodes it joins; a mass has node 0 as one of them.
    value : float
        Stiffness [N/m], damping [N*s/m], inertance [kg] or mass [kg]; unused for a source.
    symbol : str
        The paper's symbol of the value (``"k2"``, ``"c"``, ``"b"`` ...), for display.
    """

    name: str
    element: str
    nodes: tuple[int, int]
    value: float = 0.0
    symbol: str = ""

    def to_dict(self) -> dict:
        """The branch as in the network JSON description (docs/networks.md)."""
        out: dict = {"name": self.name, "element": self.element}
        if self.element != "source":
            out["value"] = float(self.value)
        out["nodes"] = [int(n) for n in self.nodes]
        if self.symbol:
            out["symbol"] = self.symbol
        return out


def check_branch(branch: Branch, index: int = 0) -> None:
    """Raise InerterLabError if ``branch`` (number ``index`` in its network) breaks a rule."""
    where = f"branch {branch.name!r}"
    if branch.element not in ELEMENTS:
        raise InerterLabError(
            f"{where}: unknown element {branch.element!r}; use one of {', '.join(ELEMENTS)}",
            field=branch_field(index, "element"),
        )
    if len(branch.nodes) != 2 or any(
        isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0 for n in branch.nodes
    ):
        raise InerterLabError(f"{where}: nodes must be two non-negative integers, got {branch.nodes!r}",
                              field=branch_field(index, "nodes"))
    a, b = branch.nodes
    if a == b:
        raise InerterLabError(f"{where}: both terminals are node {a}; a branch joins two different nodes",
                              field=branch_field(index, "nodes"))
    if branch.element == "mass" and 0 not in branch.nodes:
        raise InerterLabError(
            f"{where}: a mass has one genuine terminal; its other node must be 0 (the ground of the "
            f"inertial space), got nodes {list(branch.nodes)}. Use an 'inerter' between two free nodes.",
            field=branch_field(index, "nodes"),
        )
    if branch.element == "source":
        return
    value = branch.value
    at = branch_field(index, "value")
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InerterLabError(f"{where}: value must be a number, got {value!r}", field=at)
    if not math.isfinite(value):
        raise InerterLabError(f"{where}: value must be finite, got {value}", field=at)
    if value < 0:
        unit = ELEMENT_UNITS[branch.element]
        raise InerterLabError(f"{where}: {branch.element} value must be >= 0 [{unit}], got {value}", field=at)
    if branch.element == "mass" and value == 0:
        raise InerterLabError(f"{where}: a mass must be > 0 [kg]; remove the branch instead of zeroing it",
                              field=at)


@dataclass(frozen=True)
class Network:
    """A mechanical network driven by a displacement source.

    Parameters
    ----------
    branches : tuple of Branch
        Exactly one of them is a ``source`` between node 0 and the input node.
    output : int
        The node whose displacement is the response (node 3, the body, in S1 and S2).
    name : str
        For messages and legends; not part of equality.
    """

    branches: tuple[Branch, ...]
    output: int
    name: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "branches", tuple(self.branches))
        for i, branch in enumerate(self.branches):
            check_branch(branch, i)
        names = [b.name for b in self.branches]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            later = next(i for i, n in enumerate(names) if n in dupes and names.index(n) != i)
            raise InerterLabError(f"duplicate branch names {dupes}; every branch needs its own name",
                                  field=branch_field(later, "name"))
        sources = [i for i, b in enumerate(self.branches) if b.element == "source"]
        if len(sources) != 1:
            raise InerterLabError(
                f"a network needs exactly one 'source' branch (the road input), found {len(sources)}",
                field="branches",
            )
        source = self.branches[sources[0]]
        if 0 not in source.nodes:
            raise InerterLabError(
                f"the source {source.name!r} must join node 0 and the input node, got {list(source.nodes)}",
                field=branch_field(sources[0], "nodes"),
            )
        if self.output not in self.nodes or self.output == 0:
            raise InerterLabError(
                f"output node {self.output} is not a free node of the network; choose one of "
                f"{[n for n in self.nodes if n != 0]}",
                field="output",
            )
        if self.output == self.input:
            raise InerterLabError("the output node is the input node: choose the node of the body", field="output")
        self._check_connected()
        self._check_nonsingular()

    @property
    def input(self) -> int:
        """The node whose displacement the source prescribes (node 1 in S1 and S2)."""
        source = next(b for b in self.branches if b.element == "source")
        return source.nodes[1] if source.nodes[0] == 0 else source.nodes[0]

    @cached_property
    def nodes(self) -> tuple[int, ...]:
        """All nodes in ascending order, 0 included."""
        return tuple(sorted({0, *(n for b in self.branches for n in b.nodes)}))

    @cached_property
    def free_nodes(self) -> tuple[int, ...]:
        """Nodes whose displacement is unknown: all but 0 and the input."""
        return tuple(n for n in self.nodes if n not in (0, self.input))

    def _check_connected(self) -> None:
        # Nodes joined to the input through passive branches, not through ground.
        links = [b.nodes for b in self.branches if b.element != "source"]
        reached, frontier = {self.input}, [self.input]
        while frontier:
            node = frontier.pop()
            for a, b in links:
                for here, there in ((a, b), (b, a)):
                    if here == node and there != 0 and there not in reached:
                        reached.add(there)
                        frontier.append(there)
        stray = [n for n in self.free_nodes if n not in reached]
        if stray:
            raise InerterLabError(
                f"node(s) {stray} are not connected to the input node {self.input}; join them by a "
                "branch or remove them",
                field="branches",
            )

    def _check_nonsingular(self) -> None:
        # K_ff(s) must be invertible for generic s; test at a point off every axis. With every node
        # joined to the input this fails only where the joining branches have zero values.
        # Scaled by its diagonal (D^-1/2 K D^-1/2) first: values spread over decades (a 1e7 N/m
        # spring beside a 0.1 kg inerter) make det(K / max|K|) tiny for a network that is not singular.
        s = 0.731 + 1.173j
        k_ff = self.stiffness_matrix(np.array([s]))[0][np.ix_(self._free_idx, self._free_idx)]
        if not k_ff.size:
            return
        diag = np.sqrt(np.abs(np.diag(k_ff)))
        scaled = k_ff / np.outer(diag, diag) if np.all(diag > 0) else None
        if scaled is None or abs(np.linalg.det(scaled)) < 1e-12:
            scale = np.abs(k_ff).max()
            floating = self._floating_nodes(k_ff / (scale or 1.0))
            raise InerterLabError(
                f"the network is singular: node(s) {floating} float -- no branch with a non-zero "
                "value holds them to the input or to ground (node 0), so their motion is undetermined; "
                "give a spring, damper, inerter or mass there a value > 0, or remove the node(s)",
                field="branches",
            )

    def _floating_nodes(self, k_ff: np.ndarray) -> list[int]:
        """The free nodes that move in the null space of K_ff (what is left undetermined)."""
        *_, vh = np.linalg.svd(k_ff)
        null = np.abs(vh[-1])
        return [n for n, weight in zip(self.free_nodes, null) if weight > 1e-6 * null.max()]

    @cached_property
    def _index(self) -> dict[int, int]:
        return {node: i for i, node in enumerate(n for n in self.nodes if n != 0)}

    @cached_property
    def _free_idx(self) -> list[int]:
        return [self._index[n] for n in self.free_nodes]

    # ----------------------------------------------------------------- the description

    @classmethod
    def from_dict(cls, data: Mapping, name: str = "") -> Network:
        """A network from its JSON description: :func:`core.network.io.network_from_dict`."""
        from core.network.io import network_from_dict  # io builds on this module

        return network_from_dict(data, name)

    def to_dict(self) -> dict:
        """The network's JSON description, branches in order, lossless (see docs/networks.md)."""
        out = {"input": self.input, "output": self.output, "branches": [b.to_dict() for b in self.branches]}
        if self.name:
            out["name"] = self.name
        return out

    def branch(self, name: str) -> Branch:
        """The branch called ``name``."""
        for branch in self.branches:
            if branch.name == name:
                return branch
        raise InerterLabError(f"no branch named {name!r}; the network has {[b.name for b in self.branches]}")

    def with_values(self, values: Mapping[str, float]) -> Network:
        """A copy with the values of the named branches replaced (e.g. ``{"B": c, "G": b}``)."""
        unknown = set(values) - {b.name for b in self.branches}
        if unknown:
            raise InerterLabError(f"no branch named {sorted(unknown)} in this network")
        branches = tuple(
            Branch(b.name, b.element, b.nodes, float(values[b.name]), b.symbol) if b.name in values else b
            for b in self.branches
        )
        return Network(branches, self.output, self.name)

    # ----------------------------------------------------------------- the nodal equations

    def stiffness_matrix(self, s: np.ndarray) -> np.ndarray:
        """Nodal dynamic-stiffness matrices K(s) over the nodes other than 0 (shape (n, N, N)) [N/m].

        See :func:`core.network.polynomials.stiffness_matrix`.
        """
        return polynomials.stiffness_matrix(self, s)

    def solve(self, s: np.ndarray, node: int | None = None) -> np.ndarray:
        """x_node / x_in at each ``s`` by a nodal solve (numerically, not through polynomials).

        Parameters
        ----------
        s : ndarray of complex, shape (n,)
            Laplace variable [rad/s].
        node : int, optional
            A free node or the input node; default the output.

        Returns
        -------
        ndarray of complex, shape (n,)
        """
        node = polynomials.check_node(self, node)
        s = np.asarray(s, dtype=complex)
        if node == self.input:
            return np.ones(s.size, dtype=complex)
        k = self.stiffness_matrix(s)
        free = self._free_idx
        k_ff = k[:, free][:, :, free]
        k_fi = k[:, free, self._index[self.input]]
        x_f = np.linalg.solve(k_ff, -k_fi[..., None])[..., 0]
        return x_f[:, self.free_nodes.index(node)]

    def transfer_polynomials(self, node: int | None = None, cancel: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator of x_node / x_in(s), coefficients in descending powers of s.

        Cramer's rule on K_ff X_f = -K_fi x_in: the denominator is det K_ff(s), the numerator the
        determinant with the node's column replaced by -K_fi(s); exact polynomial arithmetic.

        Parameters
        ----------
        node : int, optional
            A free node or the input node; default the output (the DMF's x2 / x0, Eq. 16).
        cancel : bool
            True (default): powers of s common to this numerator and the denominator are cancelled,
            so a massless joint held only by dampers and inerters does not read as a pole at f = 0.
            False: the denominator is det K_ff(s) as assembled, the same array for every node; use
            it (or :meth:`node_transfers`) when several outputs must share one state space.

        Returns
        -------
        num, den : ndarray
            ``np.polyval`` order (highest power first), exactly-zero leading terms removed.
        """
        return polynomials.transfer_polynomials(self, node, cancel)

    def node_transfers(self, cancel: bool = True) -> NodeTransfers:
        """x_node / x_in of the input and every free node over one shared denominator.

        ``cancel=True`` divides out only the power of s common to the denominator and every
        numerator, so the denominator stays shared. See :class:`core.network.polynomials.NodeTransfers`.
        """
        return polynomials.node_transfers(self, cancel)
