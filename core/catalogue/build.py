"""A catalogue strut as the quarter-car network JSON of the topology contract (docs/networks.md)."""

from __future__ import annotations

from collections.abc import Mapping

from core.catalogue.structures import Strut
from core.errors import InerterLabError
from core.network import Branch, Network

#: The quarter car around the strut, with the paper's letters (Fig. 2b): A k2, C m2, D m1, E k1, F source.
CAR_KEYS = ("m1", "m2", "k1", "k2")


def strut_network(strut: Strut, values: Mapping[str, float], car: Mapping[str, float]) -> Network:
    """The quarter car with ``strut`` in parallel with k2, as a :class:`core.network.Network`.

    Nodes 0 ground, 1 road, 2 wheel, 3 body (the output), 4 and up the strut's joints; branches
    sorted by name (A k2, B first damper, C m2, D m1, E k1, F source, G first inerter, H first
    spring, then I, J, ...), each with its symbol.

    Parameters
    ----------
    strut : Strut
        The strut.
    values : mapping
        ``{symbol: value}`` of every strut element ([N/m], [N*s/m], [kg]).
    car : mapping
        ``m1``, ``m2`` [kg], ``k1``, ``k2`` [N/m].
    """
    missing = [s for s in strut.symbols if s not in values]
    if missing:
        raise InerterLabError(f"strut {strut.id} needs values for {missing}", field="network")
    branches = [
        Branch("A", "spring", (2, 3), float(car["k2"]), "k2"),
        Branch("C", "mass", (0, 3), float(car["m2"]), "m2"),
        Branch("D", "mass", (0, 2), float(car["m1"]), "m1"),
        Branch("E", "spring", (1, 2), float(car["k1"]), "k1"),
        Branch("F", "source", (0, 1), 0.0, "x0"),
    ]
    branches += [Branch(leaf.name, leaf.element, leaf.nodes, float(values[leaf.symbol]), leaf.symbol)
                 for leaf in strut.leaves]
    branches.sort(key=lambda b: b.name)
    return Network(tuple(branches), output=3, name=strut.expression)
