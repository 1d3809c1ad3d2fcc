"""The nodal equations of a network in polynomial form: K(s), and x_node / x_in as num / den.

K(s) = sum over branches of Z(s) e e^T over the nodes other than 0 (e the branch's incidence
vector); the source's node is prescribed, so the free nodes solve K_ff X_f = -K_fi x_in. With
polynomial entries (degree <= 2) Cramer's rule gives every x_node / x_in as a ratio of polynomials
over ONE denominator, det K_ff(s): exact polynomial arithmetic, not a fit.

This module knows the network only through its branches and nodes (``Network`` imports it, not the
other way round).
"""

from __future__ import annotations

import math

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.polynomial import polynomial as P

from core.errors import InerterLabError
from core.rational import poly
from core.rational.poly import list_add, list_mul

if TYPE_CHECKING:
    from core.network.model import Network

#: Polynomial (coefficients in ascending powers of s) of each element's dynamic stiffness per unit value.
ELEMENT_STIFFNESS = {
    "spring": (1.0,),
    "damper": (0.0, 1.0),
    "inerter": (0.0, 0.0, 1.0),
    "mass": (0.0, 0.0, 1.0),
}


def stiffness_matrix(network: Network, s: np.ndarray) -> np.ndarray:
    """Nodal dynamic-stiffness matrices K(s) over the nodes other than 0.

    Parameters
    ----------
    network : Network
    s : ndarray of complex, shape (n,)
        Laplace variable [rad/s].

    Returns
    -------
    ndarray, shape (n, N, N)
        ``K[i]`` at ``s[i]`` [N/m]; rows and columns follow the ascending nodes 1..N.
    """
    s = np.asarray(s, dtype=complex)
    index = {node: i for i, node in enumerate(n for n in network.nodes if n != 0)}
    k = np.zeros((s.size, len(index), len(index)), dtype=complex)
    for branch in network.branches:
        if branch.element == "source":
            continue
        z = branch.value * P.polyval(s, ELEMENT_STIFFNESS[branch.element])
        idx = [index[n] for n in branch.nodes if n != 0]
        for i in idx:
            k[:, i, i] += z
        if len(idx) == 2:
            i, j = idx
            k[:, i, j] -= z
            k[:, j, i] -= z
    return k


def nodal_polynomials(network: Network) -> tuple[list[list[np.ndarray]], list[np.ndarray]]:
    """K_ff(s) and -K_fi(s) over the free nodes, entries as ascending polynomial coefficients.

    Returns
    -------
    k_ff : list of lists of ndarray
        Rows and columns in ``network.free_nodes`` order [N/m].
    rhs : list of ndarray
        -K_fi(s): each free node's stiffness to the input node (x_in = 1) [N/m].
    """
    pos = {n: i for i, n in enumerate(network.free_nodes)}
    n = len(pos)
    zero = np.zeros(1)
    k_ff = [[zero for _ in range(n)] for _ in range(n)]
    rhs = [zero for _ in range(n)]
    for branch in network.branches:
        if branch.element == "source":
            continue
        z = branch.value * np.asarray(ELEMENT_STIFFNESS[branch.element])
        a, b = branch.nodes
        for here, there in ((a, b), (b, a)):
            if here in pos:
                i = pos[here]
                k_ff[i][i] = poly.add(k_ff[i][i], z)
                if there in pos:
                    k_ff[i][pos[there]] = poly.add(k_ff[i][pos[there]], -z)
                elif there == network.input:
                    rhs[i] = poly.add(rhs[i], z)  # -K_fi = +Z for a branch to the input
    return k_ff, rhs


def _numerator(k_ff: list[list[np.ndarray]], rhs: list[np.ndarray], column: int) -> np.ndarray:
    """Cramer's numerator: det K_ff with ``column`` replaced by -K_fi (ascending coefficients)."""
    return _poly_det([row[:column] + [rhs[i]] + row[column + 1 :] for i, row in enumerate(k_ff)])


def check_node(network: Network, node: int | None) -> int:
    """``node`` if x_node / x_in is defined (the input or a free node); None means the output."""
    if node is None:
        return network.output
    if isinstance(node, bool) or not isinstance(node, (int, np.integer)) or node not in network.nodes or node == 0:
        raise InerterLabError(
            f"node {node!r} is not a free node of the network; choose one of "
            f"{[n for n in network.nodes if n != 0]} (node 0 is the ground, it does not move)",
            field="node",
        )
    return int(node)


def transfer_polynomials(network: Network, node: int | None = None,
                         cancel: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Numerator and denominator of x_node / x_in(s), coefficients in descending powers of s.

    Parameters
    ----------
    network : Network
    node : int, optional
        A free node or the input node; default the network's output.
    cancel : bool
        True: powers of s common to this numerator and det K_ff are removed (a massless joint held
        only by dampers and inerters puts a factor s in both; left in, it reads as a pole at f = 0).
        False: the denominator is det K_ff(s) exactly, the same array for every node.

    Returns
    -------
    num, den : ndarray
        ``np.polyval`` order (highest power first), exactly-zero leading terms removed.
    """
    node = check_node(network, node)
    k_ff, rhs = nodal_polynomials(network)
    den = _poly_det(k_ff)
    num = den.copy() if node == network.input else _numerator(k_ff, rhs, network.free_nodes.index(node))
    if cancel and np.any(num):
        common = min(poly.lowest_power(num), poly.lowest_power(den))
        num, den = num[common:], den[common:]
    return poly.trim(num)[::-1], poly.trim(den)[::-1]


@dataclass(frozen=True)
class NodeTransfers:
    """Every node's displacement over the input's, x_node / x_in(s), over one denominator.

    One denominator lets the outputs share one state space (a time simulation) and makes
    differences exact polynomials (suspension travel x3 - x2 is ``numerator(3) - numerator(2)``
    over the same ``denominator``).

    Attributes
    ----------
    nodes : tuple of int
        The input node first, then the free nodes ascending (node 0, the ground, never moves).
    numerators : tuple of ndarray
        One per node, aligned with ``nodes``; descending powers of s, all padded with leading zeros
        to one length (the denominator's: x_node / x_in of a passive network is proper), so they
        add and subtract element-wise.
    denominator : ndarray
        det K_ff(s) divided by s**cancelled, descending powers.
    cancelled : int
        The power of s divided out of the denominator and every numerator (0 when ``cancel=False``
        or when nothing is common to all).
    """

    nodes: tuple[int, ...]
    numerators: tuple[np.ndarray, ...]
    denominator: np.ndarray
    cancelled: int

    def numerator(self, node: int) -> np.ndarray:
        """The numerator of x_node / x_in (descending powers, the denominator's length)."""
        if node not in self.nodes:
            raise InerterLabError(f"node {node!r} has no transfer function; choose one of {list(self.nodes)}",
                                  field="node")
        return self.numerators[self.nodes.index(node)]

    def to_dict(self) -> dict:
        """JSON-ready and lossless: ``{"nodes", "numerators": {node: coefficients}, "denominator", "cancelled"}``."""
        return {
            "nodes": list(self.nodes),
            "numerators": {str(n): num.tolist() for n, num in zip(self.nodes, self.numerators)},
            "denominator": self.denominator.tolist(),
            "cancelled": self.cancelled,
        }


def node_transfers(network: Network, cancel: bool = True) -> NodeTransfers:
    """x_node / x_in of the input and every free node over the one denominator det K_ff(s).

    Parameters
    ----------
    network : Network
    cancel : bool
        True: the power of s common to the denominator and *every* numerator is divided out, so
        the denominator stays shared. (:func:`transfer_polynomials` cancels per node; for
        the networks here that is the same power, but only this one guarantees it.)
        False: det K_ff(s) as assembled.

    Returns
    -------
    NodeTransfers
    """
    k_ff, rhs = nodal_polynomials(network)
    den = _poly_det(k_ff)
    nums = [den.copy()] + [_numerator(k_ff, rhs, i) for i in range(len(network.free_nodes))]
    common = 0
    if cancel:
        common = min(poly.lowest_power(p) for p in (den, *nums))
        common = 0 if common >= len(den) else common
        den, nums = den[common:], [p[common:] for p in nums]
    den_desc = poly.trim(den)[::-1]
    descs = [poly.trim(p)[::-1] for p in nums]
    width = max(len(den_desc), *(len(d) for d in descs))  # x_node/x_in is proper: the denominator's
    padded = [np.concatenate((np.zeros(width - len(d)), d)) for d in descs]
    return NodeTransfers((network.input, *network.free_nodes), tuple(padded), den_desc, common)


def transfer_error_bounds(network: Network, node: int | None = None,
                          cancel: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of the rounding errors of :func:`transfer_polynomials`' coefficients (same order, lengths).

    Cramer's determinants add products of K(s) entries with both signs; where they cancel (the
    quarter car's Z^2 terms, a large damper beside small masses) a coefficient keeps the rounding
    error of the terms, not its own size. The bound is the determinant's expansion with every term
    counted positive (a permanent of |K|), times the unit roundoff and the number of operations a
    term takes; ``core.rational.response.band_peak`` turns it into the error of J.

    Returns
    -------
    num_err, den_err : ndarray
        Non-negative, descending powers of s, aligned with ``transfer_polynomials(network, node, cancel)``.
    """
    node = check_node(network, node)
    k_ff, rhs = nodal_polynomials(network)
    size = len(k_ff)
    gamma = (math.factorial(size) + 2 * size + 2) * np.finfo(float).eps
    den = _poly_det(k_ff)
    absolute = [[np.abs(e) for e in row] for row in k_ff]
    den_b = _poly_det(absolute, positive=True)
    if node == network.input:
        num, num_b = den.copy(), den_b.copy()
    else:
        column = network.free_nodes.index(node)
        num = _numerator(k_ff, rhs, column)
        num_b = _poly_det([row[:column] + [np.abs(rhs[i])] + row[column + 1:] for i, row in enumerate(absolute)],
                          positive=True)
    common = min(poly.lowest_power(num), poly.lowest_power(den)) if cancel and np.any(num) else 0

    def like(p: np.ndarray, bound: np.ndarray) -> np.ndarray:
        # The same powers as transfer_polynomials keeps: the cancelled low ones out, the exactly-zero
        # high ones trimmed.
        bound = np.concatenate((bound, np.zeros(max(0, len(p) - len(bound)))))[: len(p)][common:]
        return gamma * bound[::-1][len(p) - common - len(poly.trim(p[common:])):]

    return like(num, num_b), like(den, den_b)


def _poly_det(matrix: Sequence[Sequence[np.ndarray]], positive: bool = False) -> np.ndarray:
    """Determinant of a matrix of polynomials (ascending coefficients), Laplace expansion with memo;
    ``positive``: every term added (the permanent), for error bounds.

    The arithmetic runs on plain lists (core.rational.poly's fast path): the entries have degree <= 2
    and the minors a few more, where numpy's per-call overhead was 4/5 of a network's solve.
    """
    n = len(matrix)
    if n == 0:
        return np.ones(1)
    entries = [[[float(v) for v in np.asarray(e).ravel()] for e in row] for row in matrix]
    memo: dict[int, list[float]] = {}

    def minor(row: int, cols: int) -> list[float]:
        # det of rows row..n-1 over the column set ``cols`` (a bitmask).
        if row == n:
            return [1.0]
        if cols in memo:
            return memo[cols]
        total = [0.0]
        sign = 1.0
        for col in range(n):
            if cols >> col & 1:
                entry = entries[row][col]
                if any(entry):
                    term = list_mul(entry, minor(row + 1, cols & ~(1 << col)))
                    total = list_add(total, term if positive or sign > 0 else [-v for v in term])
                sign = -sign
        memo[cols] = total
        return total

    return poly.trim(minor(0, (1 << n) - 1))
