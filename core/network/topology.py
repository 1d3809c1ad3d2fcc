"""Node-branch (incidence) matrices of networks: the paper's Eq. (1) for S1 and Eq. (13) for S2.

Rows are nodes in ascending order (0, the ground of the inertial space, first), columns are branches
in the network's order; an entry is 1 where the branch touches the node. A mass's column always marks
row 0 (its second terminal is the ground); an inerter's does not -- the paper's point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.network import Network


@dataclass(frozen=True)
class Topology:
    """The node-branch matrix of a network and what each column is.

    Attributes
    ----------
    nodes : tuple of int
        Row labels, ascending.
    branches : tuple of dict
        Column labels: ``{"name", "element", "symbol", "nodes"}`` in the network's order.
    matrix : ndarray of int, shape (len(nodes), len(branches))
    """

    nodes: tuple[int, ...]
    branches: tuple[dict, ...]
    matrix: np.ndarray

    def grounded_columns(self) -> list[str]:
        """Names of the branches whose column marks row 0 (one terminal on the ground)."""
        row0 = self.matrix[self.nodes.index(0)] if 0 in self.nodes else np.zeros(len(self.branches))
        return [b["name"] for b, mark in zip(self.branches, row0) if mark]

    def to_dict(self) -> dict:
        """The CLI's ``topology`` document: ``{"nodes", "branches", "matrix"}``."""
        return {"nodes": list(self.nodes), "branches": [dict(b) for b in self.branches],
                "matrix": self.matrix.tolist()}


def incidence(network: Network) -> Topology:
    """The node-branch matrix of ``network`` (Eq. 1, Eq. 13).

    Parameters
    ----------
    network : Network

    Returns
    -------
    Topology
    """
    nodes = network.nodes
    row = {n: i for i, n in enumerate(nodes)}
    matrix = np.zeros((len(nodes), len(network.branches)), dtype=int)
    for j, branch in enumerate(network.branches):
        for node in branch.nodes:
            matrix[row[node], j] = 1
    labels = tuple(
        {"name": b.name, "element": b.element, "symbol": b.symbol, "nodes": list(b.nodes)}
        for b in network.branches
    )
    return Topology(nodes=nodes, branches=labels, matrix=matrix)
