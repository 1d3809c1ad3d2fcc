"""The catalogue's struts against an independent brute force: every binary series/parallel tree
with labelled leaves, canonicalised by other code, deduplicated, filtered."""

from __future__ import annotations

import itertools
from functools import lru_cache

import numpy as np
import pytest

from core.catalogue.build import strut_network
from core.catalogue.measures import strut_stiffness
from core.catalogue.structures import Strut, canonical_trees, struts
from core.errors import InerterLabError

ISSUE_COUNTS = {1: 2, 2: 4, 3: 14, 4: 63}


@lru_cache(maxsize=None)
def binary_trees(n: int) -> tuple:
    """All binary trees of n leaves from {k, c, b}, each inner node 'S' or 'P' (as nested tuples)."""
    if n == 1:
        return ("k", "c", "b")
    out = []
    for left in range(1, n):
        for op in ("S", "P"):
            out += [(op, a, b) for a in binary_trees(left) for b in binary_trees(n - left)]
    return tuple(out)


def brute_canonical(tree) -> str:
    """A canonical string by flattening like operators and sorting the parts (independent code)."""
    if isinstance(tree, str):
        return tree
    return tree[0] + "[" + " ".join(sorted(brute_canonical(p) for p in _parts(tree))) + "]"


def _parts(tree) -> list:
    """The direct parts of the like-operator group at a binary tree's root (nesting undone)."""
    parts, stack = [], list(tree[1:])
    while stack:
        t = stack.pop()
        if not isinstance(t, str) and t[0] == tree[0]:
            stack.extend(t[1:])
        else:
            parts.append(t)
    return parts


def brute_force_count(n: int) -> int:
    """Distinct canonical networks of n elements with no spring path and no like pair."""
    keep = set()
    for tree in binary_trees(n):
        key = brute_canonical(tree)
        if not _like_pair(tree) and not _spring_path(tree):
            keep.add(key)
    return len(keep)


def _groups(tree):
    """(op, direct parts) of every maximal like-operator group in a binary tree."""
    if isinstance(tree, str):
        return
    parts = _parts(tree)
    yield tree[0], parts
    for p in parts:
        yield from _groups(p)


def _like_pair(tree) -> bool:
    return any(len([p for p in parts if p == leaf]) > 1 for _, parts in _groups(tree) for leaf in "kcb")


def _spring_path(tree) -> bool:
    if isinstance(tree, str):
        return tree == "k"
    join = all if tree[0] == "S" else any
    return join(_spring_path(t) for t in tree[1:])


@lru_cache(maxsize=None)
def joined_forms(n: int) -> frozenset:
    """The canonical forms of every binary tree of n leaves, joined from those of its two subtrees.

    A tree's form (like operators flattened, parts sorted) is its root's operator over the parts of its
    two subtrees' forms, so the set of forms of n leaves is built from the sets of fewer leaves without
    listing the 979,776 labelled trees of six (88 s); held equal to the listing itself up to five below.
    """
    if n == 1:
        return frozenset("kcb")
    out = set()
    for left in range(1, n):
        for a, b in itertools.product(joined_forms(left), joined_forms(n - left)):
            for op in "SP":
                parts = [p for x in (a, b) for p in (x[1] if not isinstance(x, str) and x[0] == op else (x,))]
                out.add((op, tuple(sorted(parts, key=repr))))
    return frozenset(out)


def _form_groups(form):
    if isinstance(form, str):
        return
    yield form
    for part in form[1]:
        yield from _form_groups(part)


def joined_count(n: int) -> int:
    """:func:`brute_force_count` from :func:`joined_forms`: no like pair in a group, no spring path."""
    def spring_path(form) -> bool:
        if isinstance(form, str):
            return form == "k"
        return (all if form[0] == "S" else any)(spring_path(p) for p in form[1])

    def like_pair(form) -> bool:
        return any(group[1].count(leaf) > 1 for group in _form_groups(form) for leaf in "kcb")

    return sum(1 for f in joined_forms(n) if not like_pair(f) and not spring_path(f))


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_counts_match_an_independent_brute_force(n):
    assert len(canonical_trees(n)) == brute_force_count(n) == joined_count(n)
    assert len(joined_forms(n)) == len({brute_canonical(t) for t in binary_trees(n)})


def test_six_element_counts_match_the_forms_joined_from_smaller_trees():
    assert len(canonical_trees(6)) == joined_count(6) == 1565


def test_counts_are_the_issues_and_305_of_five_elements():
    assert {n: len(canonical_trees(n)) for n in ISSUE_COUNTS} == ISSUE_COUNTS
    assert len(struts(4)) == 83
    assert len(canonical_trees(5)) == 305
    assert len(struts(5)) == 388
    assert len(canonical_trees(6)) == 1565  # the forms joined from smaller trees (test below)
    assert len(struts(6)) == 1953
    assert len(struts(5, bridges=True)) == 448 and len(struts(6, bridges=True)) == 2013
    assert len(struts(4, bridges=True)) == 83  # bridges have five elements


def test_small_catalogues_by_hand():
    assert [s.expression for s in struts(1)] == ["k2 || b", "k2 || c"]
    assert sorted(s.expression for s in canonical_struts(2)) == sorted(
        ["k2 || b || c", "k2 || (b -- c)", "k2 || (b -- kb)", "k2 || (c -- kb)"])


def canonical_struts(n):
    return [Strut(t) for t in canonical_trees(n)]


def test_ids_round_trip_and_are_unique():
    every = struts(5)
    assert len({s.id for s in every}) == len(every)
    assert len({s.expression for s in every}) == len(every)
    for s in every:
        assert Strut.parse(s.id) == s
    assert Strut.parse("s(c, b)").id == "s(b,c)"  # order of parts does not matter
    assert Strut.parse("s(b,s(c,p(k,b)))").id == "s(b,c,p(b,k))"  # nor nesting of like joins


@pytest.mark.parametrize("text, why", [
    ("s(c,c)", "two like elements"), ("p(b,p(b,c))", "two like elements"), ("k", "springs alone"),
    ("p(c,k)", "springs alone"), ("s(b,x)", "not a tree"), ("s(b)", "two or more"), ("s(b,c", "expected"),
    ("p(b,c,s(b,c,p(b,c,s(b,k))))", "more than 6"), ("s(c,w(b,c,k,c,b))", "whole strut"),
    ("w(b,c,k)", "five arms"), ("w(b,c,s(b,c),c,b)", "five arms"), ("w(k,c,k,c,b)", "springs alone"),
])
def test_parse_refuses_what_is_not_a_catalogue_strut(text, why):
    with pytest.raises(InerterLabError, match=why):
        Strut.parse(text)


def test_no_strut_changes_the_static_stiffness_and_a_spring_path_would():
    """Z(0) = 0 for every strut (k2 alone holds the car up); Z(0) > 0 for one with a spring path."""
    rng = np.random.default_rng(3)
    for s in struts(5):
        n, d = strut_stiffness(s.tree, rng.uniform(1e2, 1e4, s.elements))
        assert n[0] == 0.0 and d[0] != 0.0, s.id
    n, d = strut_stiffness(("p", ("c", ("s", ("k", "k")))), [300.0, 1e4, 3e4])
    assert n[0] / d[0] == pytest.approx(1 / (1 / 1e4 + 1 / 3e4))


def test_every_strut_is_a_valid_quarter_car_network():
    car = {"m1": 30.0, "m2": 350.0, "k1": 230e3, "k2": 50e3}
    for s in struts(5):
        net = strut_network(s, {sym: 1000.0 for sym in s.symbols}, car)
        strut_branches = [b for b in net.branches if b.name not in "ACDEF"]
        assert sorted(b.symbol for b in strut_branches) == sorted(s.symbols)
        assert net.output == 3 and net.input == 1
        assert max(net.nodes) == 3 + sum(1 for _ in range(_joints(s.tree)))


def _joints(tree) -> int:
    """Internal nodes a tree needs: a series join of m parts adds m - 1."""
    if isinstance(tree, str):
        return 0
    op, children = tree
    return (len(children) - 1 if op == "s" else 0) + sum(_joints(c) for c in children)


def test_series_inerter_damper_is_the_presets_layout():
    s = Strut.parse("s(b,c)")
    assert s.expression == "k2 || (b -- c)"
    assert [(leaf.name, leaf.element, leaf.nodes) for leaf in s.leaves] == [
        ("G", "inerter", (2, 4)), ("B", "damper", (4, 3))]
    assert Strut.parse("s(c,p(b,k))").expression == "k2 || (c -- (b || kb))"
    assert Strut.parse("p(b,s(b,c))").symbols == ("b1", "b2", "c")
    assert not Strut.parse("s(b,k)").damped and Strut.parse("s(b,k,c)").damped


def test_max_elements_is_checked():
    for bad in (0, 7, 2.0, True):
        with pytest.raises(InerterLabError, match="max_elements"):
            struts(bad)


def bridge_edges(arms) -> list:
    """The bridge's arms AP, AQ, PB, QB, PQ as graph edges, A = 0, B = 1, P = 2, Q = 3 (as the graph test)."""
    return [(u, v, kind) for (u, v), kind in zip(((0, 2), (0, 3), (2, 1), (3, 1), (2, 3)), arms)]


def test_the_catalogues_bridges_are_every_labelled_bridge_without_a_spring_path():
    """Against the graph brute force's keys (tests/core/test_synthesis_networks.py): every labelling
    of the bridge's five edges, keyed by the least edge list over node relabellings, kept when no path
    of springs joins the terminals (a graph search) -- none of the catalogue's symmetry tables."""
    from tests.core.test_synthesis_networks import graph_key, spring_path

    brute = {graph_key(edges, [2, 3]) for arms in itertools.product("kcb", repeat=5)
             if not spring_path(edges := bridge_edges(arms))}
    ours = [s for s in struts(5, bridges=True) if s.bridge]
    assert len(ours) == len(brute) == 60
    assert {graph_key(bridge_edges(s.tree[1]), [2, 3]) for s in ours} == brute
    for s in ours:
        assert Strut.parse(s.id) == s and s.elements == 5 and s.expression.startswith("k2 || bridge(AP ")
        for image in ((1, 0, 3, 2, 4), (2, 3, 0, 1, 4)):  # P <-> Q, A <-> B: the same bridge
            assert Strut.parse(f"w({','.join(s.tree[1][i] for i in image)})") == s


def test_a_bridges_stiffness_is_its_nodal_solve_and_its_network_has_its_joints():
    """Z = n/d of the bridge formula against an independent complex nodal solve of the strut."""
    from core.synthesis.strut import Strut as Graph, StrutBranch

    rng = np.random.default_rng(5)
    car = {"m1": 30.0, "m2": 350.0, "k1": 230e3, "k2": 50e3}
    s_axis = 1j * np.logspace(-1, 3, 40)
    for s in (s for s in struts(5, bridges=True) if s.bridge):
        values = 10 ** rng.uniform(2, 4, 5)
        n, d = strut_stiffness(s.tree, values)
        z = np.polyval(n[::-1], s_axis) / np.polyval(d[::-1], s_axis)
        net = strut_network(s, dict(zip(s.symbols, values)), car)
        graph = Graph((2, 3), tuple(StrutBranch(b.element, b.nodes, b.value) for b in net.branches
                                    if b.name not in "ACDEF"))
        assert graph.joints == (4, 5)
        np.testing.assert_allclose(z, s_axis * graph.admittance_at(s_axis), rtol=1e-8)
