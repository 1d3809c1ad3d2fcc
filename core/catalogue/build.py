"""A catalogue strut as the quarter-car network JSON of the topology contract (docs/networks.md)."""

from __future__ import annotations

from collections.abc import Mapping

from core.catalogue.structures import Strut
from core.errors import InerterLabError
from core.network import Branch, Network
from core.quarter_car.frame import CAR_SYMBOLS, quarter_car_network

#: The quarter car around the strut (core.quarter_car.frame).
CAR_KEYS = CAR_SYMBOLS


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
    return quarter_car_network(car, (Branch(leaf.name, leaf.element, leaf.nodes, float(values[leaf.symbol]), leaf.symbol)
                                     for leaf in strut.leaves), strut.expression)
