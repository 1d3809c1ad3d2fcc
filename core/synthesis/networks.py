"""Every two-terminal network of up to five springs, dampers and inerters, bridges included.

Counting rule. A network is what remains after every element that could be merged is merged: no
two like elements directly in series or directly in parallel (the catalogue's rule). Two networks
are the same when one is the other with the parts of a series or a parallel join reordered
(which includes swapping the terminals), as the catalogue counts; there is **no** static-stiffness
rule here (a path of springs alone between the terminals is allowed; the catalogue applies its
rule on top, ``core.catalogue.structures.has_spring_path``).

- Series-parallel networks are the catalogue's canonical trees (``core.catalogue.structures``)
  that are not reducible.
- A network that is not series-parallel contains a bridge; with five elements or fewer the only
  one is the Wheatstone bridge of five single elements (a two-terminal graph G is series-parallel
  unless G plus an edge joining its terminals has a K4 minor, and K4 has six edges). Its arms are
  A-P, A-Q, P-B, Q-B and the bridge P-Q; no two of them are in series or parallel, so every
  labelling by the three kinds is reduced, and two labellings are the same under the bridge's
  symmetries (P <-> Q, A <-> B, both): 81 bridges by Burnside's lemma, (3^5 + 3 * 3^3) / 4.
  Its id is ``w(AP,AQ,PB,QB,PQ)`` with letters, the least of its four images.

Reactive elements are springs and inerters (``max_reactive`` filters on them).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from core.catalogue.structures import BRIDGE_SYMMETRIES, LEAVES, _trees, is_reducible, text
from core.errors import InerterLabError

#: Most elements enumerated.
MAX_NETWORK_ELEMENTS = 5


@dataclass(frozen=True)
class TwoTerminalNetwork:
    """One network of the enumeration: its ``id``, number of ``elements``, whether a ``bridge``."""

    id: str
    elements: int
    bridge: bool

    @property
    def reactive(self) -> int:
        """Springs and inerters."""
        return sum(ch in "kb" for ch in self.id)

    def to_dict(self) -> dict:
        """``{"id", "elements", "bridge"}`` (an entry of the ``networks`` document)."""
        return {"id": self.id, "elements": self.elements, "bridge": self.bridge}


def bridges() -> tuple[str, ...]:
    """The ids of the 81 five-element bridges, sorted."""
    out = set()
    for arms in itertools.product(LEAVES, repeat=5):
        least = min(tuple(arms[i] for i in sym) for sym in BRIDGE_SYMMETRIES)
        out.add(f"w({','.join(least)})")
    return tuple(sorted(out))


def bridge_has_spring_path(bridge_id: str) -> bool:
    """Whether springs alone join the terminals of a bridge (the catalogue's static-stiffness rule)."""
    ap, aq, pb, qb, pq = bridge_id[2:-1].split(",")
    paths = ((ap, pb), (aq, qb), (ap, pq, qb), (aq, pq, pb))
    return any(all(e == "k" for e in path) for path in paths)


def enumerate_networks(max_elements: int, max_reactive: int | None = None,
                       include_bridges: bool = False) -> tuple[TwoTerminalNetwork, ...]:
    """Every network of 1 to ``max_elements`` elements (see the module docstring for the rule).

    Parameters
    ----------
    max_elements : int
        1 to :data:`MAX_NETWORK_ELEMENTS`.
    max_reactive : int, optional
        Most springs + inerters; None for no limit.
    include_bridges : bool
        Also the non-series-parallel networks (bridges).

    Returns
    -------
    tuple of TwoTerminalNetwork
        By number of elements, series-parallel first, then id.
    """
    if isinstance(max_elements, bool) or not isinstance(max_elements, int) \
            or not 1 <= max_elements <= MAX_NETWORK_ELEMENTS:
        raise InerterLabError(f"the number of elements must be an integer from 1 to {MAX_NETWORK_ELEMENTS}, "
                              f"got {max_elements!r}", field="max_elements")
    if max_reactive is not None and (isinstance(max_reactive, bool) or not isinstance(max_reactive, int)
                                     or max_reactive < 0):
        raise InerterLabError(f"the number of reactive elements must be an integer >= 0, got {max_reactive!r}",
                              field="max_reactive")
    out = []
    for size in range(1, max_elements + 1):
        out += [TwoTerminalNetwork(text(t), size, False) for t in _trees(size, "") if not is_reducible(t)]
        if include_bridges and size == 5:
            out += [TwoTerminalNetwork(b, 5, True) for b in bridges()]
    if max_reactive is not None:
        out = [n for n in out if n.reactive <= max_reactive]
    return tuple(out)


def counts(networks: tuple[TwoTerminalNetwork, ...], max_elements: int) -> dict[str, int]:
    """How many networks of exactly each number of elements: ``{"1": ..., "2": ...}``."""
    return {str(n): sum(net.elements == n for net in networks) for n in range(1, max_elements + 1)}

