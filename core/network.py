"""Mechanical networks of springs, dampers, inerters and masses driven by a displacement source.

A network is nodes (0 is the ground of the inertial space) and branches between two of them. Each
branch has a dynamic stiffness Z(s) (force over relative displacement in the Laplace domain):

====================  ==================  ==========================================
element               Z(s)                note
====================  ==================  ==========================================
``spring`` k [N/m]    k
``damper`` c [N*s/m]  c s
``inerter`` b [kg]    b s^2               two free terminals, F = b (a2 - a1)
``mass`` m [kg]       m s^2               one genuine terminal; the other is node 0
``source``            --                  prescribes the displacement of its node
====================  ==================  ==========================================

The nodal dynamic-stiffness matrix K(s) = sum over branches of Z(s) e e^T (e the branch's
incidence vector) is assembled over the nodes other than 0; the source's node is prescribed and
K_ff X_f = -K_fi x_in gives the rest. The same assembly with polynomial entries gives the transfer
function x_out / x_in as a ratio of polynomials in s (Cramer's rule).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError

#: Polynomial (coefficients in ascending powers of s) of each element's dynamic stiffness per unit value.
ELEMENT_STIFFNESS = {
    "spring": (1.0,),
    "damper": (0.0, 1.0),
    "inerter": (0.0, 0.0, 1.0),
    "mass": (0.0, 0.0, 1.0),
}
ELEMENTS = (*ELEMENT_STIFFNESS, "source")
#: Units of each element's value, for messages and pages.
ELEMENT_UNITS = {"spring": "N/m", "damper": "N*s/m", "inerter": "kg", "mass": "kg", "source": ""}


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
        """The branch as in the network JSON description."""
        out: dict = {"name": self.name, "element": self.element}
        if self.element != "source":
            out["value"] = float(self.value)
        out["nodes"] = [int(n) for n in self.nodes]
        if self.symbol:
            out["symbol"] = self.symbol
        return out


def _check_branch(branch: Branch) -> None:
    where = f"branch {branch.name!r}"
    if branch.element not in ELEMENTS:
        raise InerterLabError(
            f"{where}: unknown element {branch.element!r}; use one of {', '.join(ELEMENTS)}"
        )
    if len(branch.nodes) != 2 or any(
        isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0 for n in branch.nodes
    ):
        raise InerterLabError(f"{where}: nodes must be two non-negative integers, got {branch.nodes!r}")
    a, b = branch.nodes
    if a == b:
        raise InerterLabError(f"{where}: both terminals are node {a}; a branch joins two different nodes")
    if branch.element == "mass" and 0 not in branch.nodes:
        raise InerterLabError(
            f"{where}: a mass has one genuine terminal; its other node must be 0 (the ground of the "
            f"inertial space), got nodes {list(branch.nodes)}. Use an 'inerter' between two free nodes."
        )
    if branch.element == "source":
        return
    value = branch.value
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InerterLabError(f"{where}: value must be a number, got {value!r}")
    if not math.isfinite(value):
        raise InerterLabError(f"{where}: value must be finite, got {value}")
    if value < 0:
        unit = ELEMENT_UNITS[branch.element]
        raise InerterLabError(f"{where}: {branch.element} value must be >= 0 [{unit}], got {value}")
    if branch.element == "mass" and value == 0:
        raise InerterLabError(f"{where}: a mass must be > 0 [kg]; remove the branch instead of zeroing it")


@dataclass(frozen=True)
class Network:
    """A mechanical network driven by a displacement source.

    Parameters
    ----------
    branches : tuple of Branch
        Exactly one of them is a ``source`` between node 0 and the input node.
    output : int
        The node whose displacement is the response (node 3, the body, in S1 and S2).
    """

    branches: tuple[Branch, ...]
    output: int
    name: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "branches", tuple(self.branches))
        for branch in self.branches:
            _check_branch(branch)
        names = [b.name for b in self.branches]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise InerterLabError(f"duplicate branch names {dupes}; every branch needs its own name")
        sources = [b for b in self.branches if b.element == "source"]
        if len(sources) != 1:
            raise InerterLabError(
                f"a network needs exactly one 'source' branch (the road input), found {len(sources)}"
            )
        if 0 not in sources[0].nodes:
            raise InerterLabError(
                f"the source {sources[0].name!r} must join node 0 and the input node, got "
                f"{list(sources[0].nodes)}"
            )
        if self.output not in self.nodes or self.output == 0:
            raise InerterLabError(
                f"output node {self.output} is not a free node of the network; choose one of "
                f"{[n for n in self.nodes if n != 0]}"
            )
        if self.output == self.input:
            raise InerterLabError("the output node is the input node: choose the node of the body")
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
                "branch or remove them"
            )

    def _check_nonsingular(self) -> None:
        # K_ff(s) must be invertible for generic s; test at a point off every axis. With every node
        # joined to the input this fails only where the joining branches have zero values.
        s = 0.731 + 1.173j
        k_ff = self.stiffness_matrix(np.array([s]))[0][np.ix_(self._free_idx, self._free_idx)]
        if not k_ff.size:
            return
        scale = np.abs(k_ff).max()
        if scale == 0 or abs(np.linalg.det(k_ff / scale)) < 1e-12:
            floating = self._floating_nodes(k_ff / (scale or 1.0))
            raise InerterLabError(
                f"the network is singular: node(s) {floating} float -- no branch with a non-zero "
                "value holds them to the input or to ground (node 0), so their motion is undetermined; "
                "give a spring, damper, inerter or mass there a value > 0, or remove the node(s)"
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

    @classmethod
    def from_dict(cls, data: Mapping, name: str = "") -> Network:
        """A network from its JSON description (the contract other tools read and write).

        ``{"input": 1, "output": 3, "branches": [{"name": "A", "element": "spring", "value": 50000,
        "nodes": [2, 3]}, {"name": "F", "element": "source", "nodes": [0, 1]}, ...]}``; values in
        [N/m] (spring), [N*s/m] (damper), [kg] (inerter, mass). Keys other than these (a preset's
        ``title``, ``free`` ...) are ignored.

        Parameters
        ----------
        data : mapping
            The decoded JSON document.
        name : str
            A name for messages and legends; defaults to ``data["name"]`` when present.

        Returns
        -------
        Network

        Raises
        ------
        InerterLabError
            For anything the description gets wrong, naming the branch or key and the fix.
        """
        if not isinstance(data, Mapping):
            raise InerterLabError(
                f"a network description must be a JSON object with 'input', 'output' and 'branches', "
                f"got {type(data).__name__}"
            )
        missing = [key for key in ("input", "output", "branches") if key not in data]
        if missing:
            raise InerterLabError(
                f"the network description lacks {missing}; it needs 'input' (the source's node), "
                "'output' (the response node) and 'branches'"
            )
        for key in ("input", "output"):
            value = data[key]
            if isinstance(value, bool) or not isinstance(value, int):
                raise InerterLabError(f"'{key}' must be a node number (an integer), got {value!r}")
        branches = data["branches"]
        if not isinstance(branches, list) or not branches:
            raise InerterLabError("'branches' must be a non-empty list of branch objects")
        label = name or str(data.get("name", ""))
        network = network_from_branches(branches, data["output"], label)
        if data["input"] != network.input:
            source = next(b for b in network.branches if b.element == "source")
            raise InerterLabError(
                f"'input' is node {data['input']} but the source {source.name!r} drives node "
                f"{network.input} (nodes {list(source.nodes)}); make them agree"
            )
        return network

    def to_dict(self) -> dict:
        """The network's JSON description, branches in order (see :meth:`from_dict`)."""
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

    # ----------------------------------------------------------------- numerics

    def stiffness_matrix(self, s: np.ndarray) -> np.ndarray:
        """Nodal dynamic-stiffness matrices K(s) over the nodes other than 0.

        Parameters
        ----------
        s : ndarray of complex, shape (n,)
            Laplace variable [rad/s].

        Returns
        -------
        ndarray, shape (n, N, N)
            ``K[i]`` at ``s[i]``; rows and columns follow the ascending nodes 1..N.
        """
        s = np.asarray(s, dtype=complex)
        size = len(self.nodes) - 1
        k = np.zeros((s.size, size, size), dtype=complex)
        for branch in self.branches:
            if branch.element == "source":
                continue
            z = branch.value * P.polyval(s, ELEMENT_STIFFNESS[branch.element])
            idx = [self._index[n] for n in branch.nodes if n != 0]
            for i in idx:
                k[:, i, i] += z
            if len(idx) == 2:
                i, j = idx
                k[:, i, j] -= z
                k[:, j, i] -= z
        return k

    def solve(self, s: np.ndarray) -> np.ndarray:
        """Output over input displacement x_out / x_in at each ``s``, by a nodal solve.

        Parameters
        ----------
        s : ndarray of complex, shape (n,)
            Laplace variable [rad/s].

        Returns
        -------
        ndarray of complex, shape (n,)
        """
        k = self.stiffness_matrix(s)
        free = self._free_idx
        k_ff = k[:, free][:, :, free]
        k_fi = k[:, free, self._index[self.input]]
        x_f = np.linalg.solve(k_ff, -k_fi[..., None])[..., 0]
        return x_f[:, self.free_nodes.index(self.output)]

    def transfer_polynomials(self) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator of x_out / x_in(s), coefficients in descending powers of s.

        Cramer's rule on K_ff X_f = -K_fi x_in: the denominator is det K_ff(s), the numerator the
        determinant with the output's column replaced by -K_fi(s). Entries are polynomials of degree
        at most 2, so the determinants are exact polynomial arithmetic, not a fit. Powers of s common
        to both (from massless joints held only by dampers and inerters) are cancelled.

        Returns
        -------
        num, den : ndarray
            ``np.polyval`` order (highest power first), trailing-zero leading terms removed.
        """
        free = self.free_nodes
        pos = {n: i for i, n in enumerate(free)}
        n = len(free)
        zero = np.zeros(1)
        k_ff = [[zero for _ in range(n)] for _ in range(n)]
        rhs = [zero for _ in range(n)]
        for branch in self.branches:
            if branch.element == "source":
                continue
            z = branch.value * np.asarray(ELEMENT_STIFFNESS[branch.element])
            a, b = branch.nodes
            for here, there in ((a, b), (b, a)):
                if here in pos:
                    i = pos[here]
                    k_ff[i][i] = P.polyadd(k_ff[i][i], z)
                    if there in pos:
                        k_ff[i][pos[there]] = P.polyadd(k_ff[i][pos[there]], -z)
                    elif there == self.input:
                        rhs[i] = P.polyadd(rhs[i], z)  # -K_fi = +Z for a branch to the input
        den = _poly_det(k_ff)
        out = pos[self.output]
        k_num = [row[:out] + [rhs[i]] + row[out + 1 :] for i, row in enumerate(k_ff)]
        num = _poly_det(k_num)
        # A massless joint held only by dampers and inerters puts a factor s in both determinants;
        # left in, it reads as a pole at f = 0. Cancel the common powers of s (exact).
        common = min(_lowest_power(num), _lowest_power(den))
        if np.any(num) and common:
            num, den = num[common:], den[common:]
        return _trim(num[::-1]), _trim(den[::-1])


def _poly_det(matrix: Sequence[Sequence[np.ndarray]]) -> np.ndarray:
    """Determinant of a matrix of polynomials (ascending coefficients), Laplace expansion with memo."""
    n = len(matrix)
    if n == 0:
        return np.ones(1)
    memo: dict[int, np.ndarray] = {}

    def minor(row: int, cols: int) -> np.ndarray:
        # det of rows row..n-1 over the column set ``cols`` (a bitmask).
        if row == n:
            return np.ones(1)
        if cols in memo:
            return memo[cols]
        total = np.zeros(1)
        sign = 1.0
        for col in range(n):
            if cols >> col & 1:
                entry = matrix[row][col]
                if np.any(entry):
                    term = P.polymul(entry, minor(row + 1, cols & ~(1 << col)))
                    total = P.polyadd(total, sign * term)
                sign = -sign
        memo[cols] = total
        return total

    return minor(0, (1 << n) - 1)


def _lowest_power(p: np.ndarray) -> int:
    """Index of the first non-zero ascending coefficient (the power of s that divides p)."""
    nz = np.flatnonzero(p)
    return int(nz[0]) if nz.size else len(p)


def _trim(p: np.ndarray) -> np.ndarray:
    """Drop exactly-zero leading coefficients (highest powers first)."""
    nz = np.flatnonzero(p)
    return p[nz[0] :] if nz.size else np.zeros(1)


def network_from_branches(branches: Iterable[Mapping], output: int, name: str = "") -> Network:
    """A network from JSON-like branch dicts (``name``, ``element``, ``nodes``, ``value``).

    Parameters
    ----------
    branches : iterable of mapping
        One dict a branch; ``value`` in [N/m], [N*s/m] or [kg], omitted for the source.
    output : int
        The response node.
    name : str
        A name for messages and legends.
    """
    built = []
    for i, item in enumerate(branches):
        if not isinstance(item, Mapping):
            raise InerterLabError(f"branch #{i + 1} must be an object with name, element, nodes")
        missing = [key for key in ("name", "element", "nodes") if key not in item]
        if missing:
            raise InerterLabError(f"branch #{i + 1} lacks {missing}")
        label = item["name"]
        if not isinstance(label, str) or not label.strip():
            raise InerterLabError(f"branch #{i + 1}: 'name' must be a non-empty string, got {label!r}")
        if item["element"] not in ELEMENTS:
            raise InerterLabError(
                f"branch {label!r}: unknown element {item['element']!r}; use one of {', '.join(ELEMENTS)}"
            )
        if item["element"] != "source" and "value" not in item:
            unit = ELEMENT_UNITS[item["element"]]
            raise InerterLabError(f"branch {label!r} lacks a 'value' [{unit}]")
        nodes = item["nodes"]
        if not isinstance(nodes, (list, tuple)) or len(nodes) != 2:
            raise InerterLabError(f"branch {label!r}: 'nodes' must be a list of two integers, got {nodes!r}")
        built.append(
            Branch(
                name=label,
                element=item["element"],
                nodes=(nodes[0], nodes[1]),
                value=item.get("value", 0.0) if item["element"] != "source" else 0.0,
                symbol=str(item.get("symbol", "")),
            )
        )
    return Network(tuple(built), output, name)


def parse_json(text: str | bytes, source: str = "the network JSON") -> object:
    """Decode JSON text, or raise InerterLabError naming ``source``, the line and the column.

    Parameters
    ----------
    text : str or bytes
        The document (bytes must be UTF-8).
    source : str
        What the text is (a file name), for messages.
    """
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise InerterLabError(f"{source} is not UTF-8 text ({exc.reason}); save it as UTF-8 JSON") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InerterLabError(
            f"{source} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}; "
            "fix the syntax (a network is an object with 'input', 'output' and 'branches')"
        ) from None


def read_json(path: str | os.PathLike) -> object:
    """The decoded JSON document in the file ``path`` (messages name the file).

    Parameters
    ----------
    path : str or path-like
        The file.
    """
    path = Path(path)
    try:
        text = path.read_bytes()
    except FileNotFoundError:
        raise InerterLabError(f"network file {str(path)!r} does not exist; check the path") from None
    except OSError as exc:
        raise InerterLabError(f"cannot read network file {str(path)!r}: {exc.strerror}") from None
    return parse_json(text, source=str(path))


def network_from_json(text: str | bytes, source: str = "the network JSON") -> Network:
    """A network from JSON text (see :meth:`Network.from_dict`).

    Parameters
    ----------
    text : str or bytes
        The JSON document.
    source : str
        What the text is (a file name), for messages.

    Raises
    ------
    InerterLabError
        When the text is not JSON (with line and column) or not a valid network.
    """
    data = parse_json(text, source)
    try:
        return Network.from_dict(data)
    except InerterLabError as exc:
        raise InerterLabError(f"{source}: {exc}") from None


def load_network(path: str | os.PathLike) -> Network:
    """A network from a JSON file (see :meth:`Network.from_dict`).

    Parameters
    ----------
    path : str or path-like
        The file.
    """
    data = read_json(path)
    try:
        return Network.from_dict(data)
    except InerterLabError as exc:
        raise InerterLabError(f"{path}: {exc}") from None
