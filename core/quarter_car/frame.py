"""The quarter car's frame around its strut (Fig. 2b, 8b): the one builder and its inverse.

Nodes: 0 ground, 1 road, 2 wheel, 3 body (the output), 4 and up the strut's own joints. Branches
with the paper's letters: A k2 (2-3), C m2 (0-3), D m1 (0-2), E k1 (1-2), F the road source (0-1);
the strut's branches join nodes 2 and 3 (B the damper and G the inerter of S1 and S2). Every page,
the catalogue and the presets build the car here, and read a car back from a network with
:func:`car_of`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from core.network import Branch, Network

#: The car's four parameters, as the branches' symbols name them [kg, kg, N/m, N/m].
CAR_SYMBOLS = ("m1", "m2", "k1", "k2")
#: The frame's nodes.
GROUND, ROAD, WHEEL, BODY = 0, 1, 2, 3


def quarter_car_network(car: Mapping[str, float], strut: Iterable[Branch], name: str) -> Network:
    """The quarter car with ``strut`` in parallel with k2, branches sorted by name.

    Parameters
    ----------
    car : mapping
        ``m1``, ``m2`` [kg], ``k1``, ``k2`` [N/m].
    strut : iterable of Branch
        The strut's branches, between the wheel (2) and the body (3), through joints 4 and up.
    name : str
        The network's name.
    """
    branches = [
        Branch("A", "spring", (WHEEL, BODY), float(car["k2"]), "k2"),
        Branch("C", "mass", (GROUND, BODY), float(car["m2"]), "m2"),
        Branch("D", "mass", (GROUND, WHEEL), float(car["m1"]), "m1"),
        Branch("E", "spring", (ROAD, WHEEL), float(car["k1"]), "k1"),
        Branch("F", "source", (GROUND, ROAD), 0.0, "x0"),
        *strut,
    ]
    branches.sort(key=lambda b: b.name)
    return Network(tuple(branches), output=BODY, name=name)


def car_of(network: Network) -> dict[str, float] | None:
    """The car ``{m1, m2, k1, k2}`` [kg, kg, N/m, N/m] a network names by its branches' symbols, or
    None when it does not name each exactly once (the inverse of :func:`quarter_car_network`)."""
    values: dict[str, list[float]] = {}
    for branch in network.branches:
        if branch.symbol in CAR_SYMBOLS:
            values.setdefault(branch.symbol, []).append(branch.value)
    if any(len(values.get(symbol, ())) != 1 for symbol in CAR_SYMBOLS):
        return None
    return {symbol: values[symbol][0] for symbol in CAR_SYMBOLS}
