"""The enumeration of two-terminal networks (issue 20) against an independent brute force over graphs."""

import itertools
from collections import Counter

import pytest

from core.synthesis.networks import bridge_has_spring_path, counts, enumerate_networks

A, B = 0, 1  # the terminals


def every_edge_on_a_path(edges, nodes) -> bool:
    """Whether each edge lies on a simple path from A to B (no element hangs loose)."""
    def paths(here, seen, used):
        if here == B:
            yield used
            return
        for i, (u, v, _) in enumerate(edges):
            if i in used or here not in (u, v):
                continue
            there = v if u == here else u
            if there not in seen:
                yield from paths(there, seen | {there}, used | {i})

    on = set()
    for used in paths(A, {A}, frozenset()):
        on |= used
    return len(on) == len(edges) and {n for e in edges for n in e[:2]} == nodes


def canon(expr):
    """Flattened, sorted text of a series-parallel expression (written here, not the catalogue's)."""
    if isinstance(expr, str):
        return expr
    op = expr[0]

    def flat(e):
        if isinstance(e, str) or e[0] != op:
            return [e]
        return [x for part in e[1] for x in flat(part)]

    return f"{op}({','.join(sorted(canon(p) for p in flat(expr)))})"


def reducible(text: str) -> bool:
    """Two like leaves directly inside one join, anywhere in the text."""
    depth, leaves = 0, [Counter()]
    for ch in text:
        if ch == "(":
            leaves.append(Counter())
        elif ch == ")":
            if any(v > 1 for v in leaves.pop().values()):
                return True
        elif ch in "kcb":
            leaves[-1][ch] += 1
    return False


def reduce_graph(edges):
    """Series and parallel reductions until one edge is left (its expression) or none applies (None)."""
    edges = [(u, v, e) for u, v, e in edges]
    changed = True
    while changed and len(edges) > 1:
        changed = False
        for i, j in itertools.combinations(range(len(edges)), 2):
            if {edges[i][0], edges[i][1]} == {edges[j][0], edges[j][1]}:
                merged = (edges[i][0], edges[i][1], ("p", [edges[i][2], edges[j][2]]))
                edges = [e for k, e in enumerate(edges) if k not in (i, j)] + [merged]
                changed = True
                break
        if changed:
            continue
        degree = Counter(n for e in edges for n in e[:2])
        for node, d in degree.items():
            if node not in (A, B) and d == 2:
                i, j = [k for k, e in enumerate(edges) if node in e[:2]]
                ends = [n for k in (i, j) for n in edges[k][:2] if n != node]
                merged = (ends[0], ends[1], ("s", [edges[i][2], edges[j][2]]))
                edges = [e for k, e in enumerate(edges) if k not in (i, j)] + [merged]
                changed = True
                break
    return canon(edges[0][2]) if len(edges) == 1 else None


def graph_key(edges, internal):
    """Least sorted edge list over relabellings of the internal nodes and the terminal swap."""
    best = None
    for perm in itertools.permutations(internal):
        for swap in (False, True):
            label = {A: B if swap else A, B: A if swap else B, **dict(zip(internal, perm))}
            key = tuple(sorted((min(label[u], label[v]), max(label[u], label[v]), e) for u, v, e in edges))
            best = key if best is None or key < best else best
    return best


def spring_path(edges) -> bool:
    """Whether springs alone join A to B in the graph."""
    reached, frontier = {A}, [A]
    while frontier:
        here = frontier.pop()
        for u, v, kind in edges:
            if kind == "k" and here in (u, v):
                there = v if u == here else u
                if there not in reached:
                    reached.add(there)
                    frontier.append(there)
    return B in reached


def brute_force(size: int) -> tuple[set, set]:
    """(series-parallel texts, bridge keys) of every reduced network of exactly ``size`` elements."""
    sp, bridge = set(), set()
    for m in range(size):  # internal nodes
        nodes = list(range(2 + m))
        pairs = list(itertools.combinations(nodes, 2))
        for shape in itertools.combinations_with_replacement(pairs, size):
            if not every_edge_on_a_path([(u, v, "") for u, v in shape], set(nodes)):
                continue
            for kinds in itertools.product("kcb", repeat=size):
                edges = [(u, v, kind) for (u, v), kind in zip(shape, kinds)]
                text = reduce_graph(edges)
                if text is None:
                    bridge.add((graph_key(edges, nodes[2:]), spring_path(edges)))
                elif not reducible(text):
                    sp.add(text)
    return sp, bridge


@pytest.mark.parametrize("size", [1, 2, 3, 4, pytest.param(5, marks=pytest.mark.slow)])
def test_counts_against_a_brute_force_over_graphs(size):
    found = [n for n in enumerate_networks(size, include_bridges=True) if n.elements == size]
    sp, bridge = brute_force(size)
    assert {n.id for n in found if not n.bridge} == sp
    assert sum(n.bridge for n in found) == len(bridge) == (81 if size == 5 else 0)
    assert sum(bridge_has_spring_path(n.id) for n in found if n.bridge) == sum(path for _, path in bridge)


def test_counts_and_filters():
    assert counts(enumerate_networks(5, include_bridges=True), 5) == {"1": 3, "2": 6, "3": 20, "4": 90, "5": 513}
    few = enumerate_networks(5, max_reactive=2, include_bridges=True)
    assert all(n.reactive <= 2 for n in few) and sum(n.bridge for n in few) == 18
    # under the catalogue's static-stiffness rule the series-parallel ones are the catalogue's 388
    from core.catalogue.structures import has_spring_path, struts, _parse
    sp = [n for n in enumerate_networks(5) if not has_spring_path(_parse(n.id))]
    assert len(sp) == len(struts(5)) == 388


def test_networks_cli(cli):
    doc = cli("networks", "--max-elements", "5", "--bridges", "--json").json()
    assert set(doc) == {"counts", "networks"} and doc["counts"]["5"] == 513
    assert all(set(n) == {"id", "elements", "bridge"} for n in doc["networks"])
    run = cli("networks", "--max-elements", "6", "--json")
    assert run.code == 2 and "1 to 5" in run.err
