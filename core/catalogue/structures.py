"""Every series-parallel strut of springs, dampers and inerters, up to the order of its parts.

A strut is a two-terminal network between the wheel (node 2) and the body (node 3), placed in
parallel with the car's static spring k2. It is a tree: a leaf is one element -- ``k`` a spring
[N/m], ``c`` a damper [N*s/m], ``b`` an inerter [kg] -- and an inner node joins two or more
sub-struts in series (``s``) or in parallel (``p``).

Canonical form (one tree per network):

- associativity: a series node has no series child and a parallel node no parallel child
  (``s(a, s(b, c))`` is ``s(a, b, c)``);
- commutativity: the children are sorted by their own canonical text, so ``s(c, b)`` is ``s(b, c)``;
- no reducible pair: a series or parallel node has at most one leaf of each element among its
  children (two springs, dampers or inerters directly in series or in parallel are one element);
- no path of springs alone between the terminals (the strut would change the static stiffness
  k2): a spring leaf has one, a series node has one when all its children do, a parallel node when
  any child does.

The canonical text is the strut's id, e.g. ``s(b,c)`` for an inerter in series with a damper
(Smith & Wang's layout); :attr:`Strut.expression` writes the whole suspension as
``"k2 || (b -- c)"``. Counted this way there are 2, 4, 14, 63, 305 and 1565 struts of exactly 1,
2, 3, 4, 5 and 6 elements. No two of them are merged for having the same admittance family: the
catalogue is structural (see docs/catalogue.md for why).

Bridges. The one two-terminal network of at most five elements that is not series-parallel is the
Wheatstone bridge (core.synthesis.networks): a tree ``("w", (AP, AQ, PB, QB, PQ))`` of five leaves,
its arms from terminal A (the wheel, node 2) to the joints P (4) and Q (5), from them to B (the
body, node 3), and the bridge arm P-Q; canonical as the least of its four symmetric images, id
``w(b,c,k,c,b)``. A bridge is a whole strut, never a part of a series or parallel join; its arms
are single elements, so it is never reducible, and it has a spring path when springs alone join A
to B along one of its four paths. ``struts(N, bridges=True)`` adds the 60 of them without one.
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property, lru_cache

from core.errors import InerterLabError

#: Element letters of a strut and their network elements.
ELEMENT_OF = {"k": "spring", "c": "damper", "b": "inerter"}
LEAVES = ("b", "c", "k")
#: Most elements a catalogue enumerates (1565 struts of six, 1953 of up to six).
MAX_ELEMENTS = 6
#: The op of a bridge's tree.
BRIDGE = "w"
#: The nodes of a bridge's arms AP, AQ, PB, QB, PQ: A the wheel (2), B the body (3), P 4, Q 5.
BRIDGE_NODES = ((2, 4), (2, 5), (4, 3), (5, 3), (4, 5))
#: The bridge's symmetries as permutations of its arms (P <-> Q, A <-> B, both).
BRIDGE_SYMMETRIES = ((0, 1, 2, 3, 4), (1, 0, 3, 2, 4), (2, 3, 0, 1, 4), (3, 2, 1, 0, 4))
#: Names of a bridge's arms, in the order of its id.
BRIDGE_ARMS = ("AP", "AQ", "PB", "QB", "PQ")
#: Base symbol of each element in expressions and params (the presets' ``c``, ``b``, ``kb``).
SYMBOL_BASE = {"c": "c", "b": "b", "k": "kb"}
#: Branch names of the first damper, inerter and spring (as in the presets), then the rest in order.
FIRST_NAME = {"c": "B", "b": "G", "k": "H"}
SPARE_NAMES = "IJKLMNOPQRSTUVWXYZ"

Tree = str | tuple  # a leaf letter, or (op, (child, ...)) with op "s", "p" or "w" (a bridge)


def text(tree: Tree) -> str:
    """Compact canonical text of a tree: ``b``, ``s(b,c)``, ``p(c,s(b,k))`` (the strut's id)."""
    if isinstance(tree, str):
        return tree
    op, children = tree
    return f"{op}({','.join(text(c) for c in children)})"


def canonical(tree: Tree) -> Tree:
    """The canonical form of any series-parallel tree: flattened and sorted (see module docstring).

    Parameters
    ----------
    tree : str or tuple
        A leaf letter or ``(op, children)``; children may be in any order and nested like ops.
    """
    if isinstance(tree, str):
        if tree not in ELEMENT_OF:
            raise InerterLabError(f"unknown strut element {tree!r}; use k (spring), c (damper) or b (inerter)",
                                  field="network")
        return tree
    op, children = tree
    if op == BRIDGE:
        return bridge_tree(children)
    flat = []
    for child in (canonical(c) for c in children):
        if not isinstance(child, str) and child[0] == BRIDGE:
            raise InerterLabError("a bridge w(...) is a whole strut; it cannot be part of a series or parallel "
                                  "join", field="network")
        if not isinstance(child, str) and child[0] == op:
            flat.extend(child[1])
        else:
            flat.append(child)
    if len(flat) == 1:
        return flat[0]
    return op, tuple(sorted(flat, key=text))


def bridge_tree(arms) -> Tree:
    """The canonical bridge of five arm letters (AP, AQ, PB, QB, PQ): the least of its four images."""
    arms = tuple(arms)
    if len(arms) != 5 or any(not isinstance(a, str) or a not in ELEMENT_OF for a in arms):
        raise InerterLabError(f"a bridge w(AP,AQ,PB,QB,PQ) has five arms, each k, c or b; got {arms!r}",
                              field="network")
    return BRIDGE, min(tuple(arms[i] for i in sym) for sym in BRIDGE_SYMMETRIES)


def is_reducible(tree: Tree) -> bool:
    """Whether two like elements sit directly in series or in parallel somewhere in the tree."""
    if isinstance(tree, str) or tree[0] == BRIDGE:  # a bridge's arms are in neither
        return False
    leaves = [c for c in tree[1] if isinstance(c, str)]
    return len(leaves) != len(set(leaves)) or any(is_reducible(c) for c in tree[1])


def has_spring_path(tree: Tree) -> bool:
    """Whether springs alone join the two terminals (the strut then has a static stiffness)."""
    if isinstance(tree, str):
        return tree == "k"
    op, children = tree
    if op == BRIDGE:
        from core.synthesis.networks import bridge_has_spring_path  # its rule, written once

        return bridge_has_spring_path(text(tree))
    paths = (has_spring_path(c) for c in children)
    return all(paths) if op == "s" else any(paths)


def admissible(tree: Tree) -> bool:
    """A catalogue strut: canonical trees only, neither reducible nor with a spring path."""
    return not is_reducible(tree) and not has_spring_path(tree)


def leaf_count(tree: Tree) -> int:
    """Number of elements of a tree."""
    return 1 if isinstance(tree, str) else sum(leaf_count(c) for c in tree[1])


def _partitions(n: int, largest: int | None = None) -> Iterator[tuple[int, ...]]:
    """Partitions of n into parts of at most ``largest``, non-increasing."""
    largest = n if largest is None else largest
    if n == 0:
        yield ()
        return
    for part in range(min(n, largest), 0, -1):
        for rest in _partitions(n - part, part):
            yield (part, *rest)


@lru_cache(maxsize=None)
def _trees(n: int, not_op: str) -> tuple[Tree, ...]:
    """Canonical trees of n leaves whose root is not the op ``not_op`` ('' for any root), sorted.

    A root of op ``o`` has >= 2 children, each a canonical tree whose root is not ``o``; a multiset
    of children is taken once (combinations with replacement within equal part sizes).
    """
    if n == 1:
        return LEAVES
    out: set[Tree] = set()
    for op in ("s", "p"):
        if op == not_op:
            continue
        for parts in _partitions(n):
            if len(parts) < 2:
                continue
            groups = [(size, len(list(g))) for size, g in itertools.groupby(parts)]
            choices = [itertools.combinations_with_replacement(_trees(size, op), count) for size, count in groups]
            for combo in itertools.product(*(list(c) for c in choices)):
                children = tuple(sorted((t for group in combo for t in group), key=text))
                out.add((op, children))
    return tuple(sorted(out, key=text))


@lru_cache(maxsize=None)
def canonical_trees(n: int) -> tuple[Tree, ...]:
    """Every admissible canonical strut tree of exactly ``n`` elements, sorted by text (kept: the N
    selector's counts, the car's strut choices and every catalogue run ask again; six takes a second)."""
    return tuple(t for t in _trees(n, "") if admissible(t))


def bridge_trees() -> tuple[Tree, ...]:
    """The 60 admissible bridges (of the 81, those without a spring path), sorted by text."""
    from core.synthesis.networks import bridges

    return tuple(t for t in (canonical(_parse(b)) for b in bridges()) if admissible(t))


@dataclass(frozen=True)
class Leaf:
    """One element of a strut: its letter, network element, symbol, branch name and nodes."""

    letter: str
    element: str
    symbol: str
    name: str
    nodes: tuple[int, int]


@dataclass(frozen=True)
class Strut:
    """One series-parallel strut in parallel with k2.

    Attributes
    ----------
    tree : str or tuple
        Its canonical tree.
    """

    tree: Tree

    @classmethod
    def parse(cls, strut_id: str) -> Strut:
        """The strut of a canonical text (``"s(b,c)"``); the text need not be canonical.

        Raises
        ------
        InerterLabError
            For text that is not a tree of k, c, b, or a strut that is not in the catalogue.
        """
        tree = canonical(_parse(strut_id))
        if is_reducible(tree):
            raise InerterLabError(f"strut {strut_id!r} has two like elements directly in series or in "
                                  "parallel; merge them into one", field="network")
        if has_spring_path(tree):
            raise InerterLabError(f"strut {strut_id!r} has a path of springs alone between its terminals; "
                                  "it would change the static stiffness k2", field="network")
        if leaf_count(tree) > MAX_ELEMENTS:
            raise InerterLabError(f"strut {strut_id!r} has more than {MAX_ELEMENTS} elements", field="network")
        return cls(tree)

    @cached_property
    def id(self) -> str:
        """The canonical text, e.g. ``"s(b,c)"``, ``"w(b,c,c,k,b)"`` for a bridge."""
        return text(self.tree)

    @property
    def bridge(self) -> bool:
        """Whether the strut is a bridge (not series-parallel)."""
        return not isinstance(self.tree, str) and self.tree[0] == BRIDGE

    @cached_property
    def elements(self) -> int:
        """Number of elements of the strut (k2 not counted)."""
        return leaf_count(self.tree)

    @cached_property
    def leaves(self) -> tuple[Leaf, ...]:
        """The elements in tree order (depth first, children in canonical order) with their nodes.

        Symbols: ``c``, ``b``, ``kb`` for a single one of a kind, ``c1``, ``c2`` ... for several.
        Branch names: the first damper ``B``, inerter ``G``, spring ``H`` (as in the presets), the
        others ``I``, ``J``, ... Nodes: a series chain runs from the wheel side (node 2) to the
        body side (node 3) through joints numbered from 4 up.
        """
        placed: list[tuple[str, tuple[int, int]]] = []
        next_node = [4]

        def place(tree: Tree, a: int, b: int) -> None:
            if isinstance(tree, str):
                placed.append((tree, (a, b)))
                return
            op, children = tree
            if op == BRIDGE:  # a whole strut: a = 2, b = 3
                placed.extend(zip(children, BRIDGE_NODES))
                next_node[0] = 6
                return
            if op == "p":
                for child in children:
                    place(child, a, b)
                return
            here = a
            for i, child in enumerate(children):
                there = b if i == len(children) - 1 else next_node[0]
                if there != b:
                    next_node[0] += 1
                place(child, here, there)
                here = there

        place(self.tree, 2, 3)
        totals = Counter(letter for letter, _ in placed)
        seen: Counter = Counter()
        spare = iter(SPARE_NAMES)
        out = []
        for letter, nodes in placed:
            seen[letter] += 1
            base = SYMBOL_BASE[letter]
            symbol = base if totals[letter] == 1 else f"{base}{seen[letter]}"
            name = FIRST_NAME[letter] if seen[letter] == 1 else next(spare)
            out.append(Leaf(letter, ELEMENT_OF[letter], symbol, name, nodes))
        return tuple(out)

    @cached_property
    def symbols(self) -> tuple[str, ...]:
        """The free values' symbols in tree order (``("b", "c")`` for ``s(b,c)``)."""
        return tuple(leaf.symbol for leaf in self.leaves)

    @property
    def damped(self) -> bool:
        """Whether the strut has a damper (without one the suspension is lossless: unbounded)."""
        return any(leaf.letter == "c" for leaf in self.leaves)

    @cached_property
    def strut_expression(self) -> str:
        """The strut alone, e.g. ``"b -- c"`` (series ``--``, parallel ``||``); a bridge's arms by
        name, ``"bridge(AP b1, AQ c, PB kb, QB b2, PQ c2)"``."""
        symbols = iter(self.symbols)
        if self.bridge:
            return f"bridge({', '.join(f'{arm} {next(symbols)}' for arm in BRIDGE_ARMS)})"

        def render(tree: Tree, top: bool) -> str:
            if isinstance(tree, str):
                return next(symbols)
            op, children = tree
            body = (" -- " if op == "s" else " || ").join(render(c, False) for c in children)
            return body if top else f"({body})"

        return render(self.tree, True)

    @cached_property
    def expression(self) -> str:
        """The whole suspension, e.g. ``"k2 || (b -- c)"``, ``"k2 || b || c"`` (S2), ``"k2 || c"`` (S1)."""
        inner = self.strut_expression
        if not isinstance(self.tree, str) and self.tree[0] == "s":
            inner = f"({inner})"
        return f"k2 || {inner}"


def _parse(source: str) -> Tree:
    """A tree from text like ``s(b,p(c,k))`` (spaces allowed), not yet canonical."""
    s = "".join(str(source).split())
    pos = 0

    def fail(why: str) -> InerterLabError:
        return InerterLabError(f"strut {source!r} is not a tree of k, c, b joined by s(...) and p(...): {why}",
                               field="network")

    def node() -> Tree:
        nonlocal pos
        if pos >= len(s):
            raise fail("it ends too early")
        ch = s[pos]
        if ch in ("s", "p", BRIDGE) and pos + 1 < len(s) and s[pos + 1] == "(":
            pos += 2
            children = [node()]
            while pos < len(s) and s[pos] == ",":
                pos += 1
                children.append(node())
            if pos >= len(s) or s[pos] != ")":
                raise fail(f"')' expected at character {pos + 1}")
            pos += 1
            if len(children) < 2:
                raise fail(f"{ch}(...) needs two or more parts")
            return ch, tuple(children)
        if ch in ELEMENT_OF:
            pos += 1
            return ch
        raise fail(f"unexpected {ch!r} at character {pos + 1}")

    tree = node()
    if pos != len(s):
        raise fail(f"unexpected {s[pos]!r} at character {pos + 1}")
    return tree


def struts(max_elements: int, bridges: bool = False) -> tuple[Strut, ...]:
    """Every catalogue strut of 1 to ``max_elements`` elements, by size then id (bridges after the
    series-parallel struts of five).

    Parameters
    ----------
    max_elements : int
        1 to 6.
    bridges : bool
        Also the 60 bridges (five elements, so only when ``max_elements`` >= 5).

    Returns
    -------
    tuple of Strut
        2, 6, 20, 83, 388, 1953 struts for N = 1 ... 6; with bridges 448 for N = 5, 2013 for N = 6.
    """
    if isinstance(max_elements, bool) or not isinstance(max_elements, int) or not 1 <= max_elements <= MAX_ELEMENTS:
        raise InerterLabError(f"max_elements must be an integer from 1 to {MAX_ELEMENTS}, got {max_elements!r}",
                              field="max_elements")
    return _struts(max_elements, bool(bridges))


@lru_cache(maxsize=None)
def _struts(max_elements: int, bridges: bool) -> tuple[Strut, ...]:
    # The same (immutable) struts each time: their cached properties (Z, symbols, damped) are kept too.
    out = []
    for n in range(1, max_elements + 1):
        out += [Strut(t) for t in canonical_trees(n)]
        if bridges and n == 5:
            out += [Strut(t) for t in bridge_trees()]
    return tuple(out)
