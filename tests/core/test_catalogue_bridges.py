"""The catalogue's bridges and N = 6 (issue 20): an optimised bridge's value through its own network
and core.ride, the entries' degrees against the exact nodal determinant, struts at the corners of
their bounds as networks, the CLI's --bridges."""

from __future__ import annotations

import numpy as np
import pytest

from core.catalogue.build import strut_network
from core.catalogue.optimise import Question, optimise_strut
from core.catalogue.run import CatalogueEntry
from core.catalogue.structures import Strut, canonical_trees, struts
from core.network import Network
from core.ride import ride_measures
from core.synthesis.search import structural_degree
from core.synthesis.strut import network_strut


def exact_degree(network: Network) -> int:
    """McMillan degree of the strut inside a network, from its polynomial nodal determinants."""
    return network_strut(network).admittance().degree


@pytest.mark.parametrize("bridge", ["w(b,c,k,c,b)", "w(c,b,b,c,k)"])
def test_an_optimised_bridge_gives_its_value_through_its_network_and_core_ride(bridge):
    q = Question(measure="J1", starts=2)
    strut = Strut.parse(bridge)
    optimum = optimise_strut(strut, q)
    assert not optimum.unbounded and set(optimum.params) == set(strut.symbols)
    network = strut_network(strut, optimum.params, q.car)
    assert ride_measures(network, q.road).J1 == pytest.approx(optimum.value, rel=1e-9)
    entry = CatalogueEntry(strut, optimum, 0.0).to_dict(q.car)
    assert entry["bridge"] is True and entry["degree"] == exact_degree(network)


def test_degrees_of_six_element_struts_and_bridges_are_the_nodal_determinants():
    rng = np.random.default_rng(11)
    car = Question().car
    six = [Strut(t) for t in canonical_trees(6)]
    sample = [six[i] for i in rng.choice(len(six), 40, replace=False)]
    sample += [s for s in struts(5, bridges=True) if s.bridge][::6]
    seen = set()
    for s in sample:
        values = {sym: float(v) for sym, v in zip(s.symbols, 10 ** rng.uniform(2.5, 3.5, s.elements))}
        degree = structural_degree(s.tree)
        assert degree == exact_degree(strut_network(s, values, car)), s.id
        seen.add(degree)
    assert len(seen) >= 3  # the sample is not all of one degree


@pytest.mark.slow
def test_cli_bridges_rank_all_448_networks_of_up_to_five_elements(cli, tmp_path, monkeypatch):
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("REDIS_URL", raising=False)
    doc = cli("catalogue", "--max-elements", "5", "--bridges", "--starts", "1", "--jobs", "2", "--json").json()
    assert doc["count"] == 448 and doc["bridges"] is True
    bridges = [e for e in doc["networks"] if e["bridge"]]
    assert len(bridges) == 60 and {e["elements"] for e in bridges} == {5}
    checked = 0
    for e in bridges:
        assert e["expression"].startswith("k2 || bridge(")
        if e["value"] is None:
            assert e["network"] is None
            continue
        network = Network.from_dict(e["network"])
        assert ride_measures(network, Question().road).J1 == pytest.approx(e["value"], rel=1e-9), e["id"]
        reactive = sum(letter in "kb" for letter in e["id"][2:-1].split(","))
        assert e["degree"] <= reactive and (e["degree"] > 0) == (reactive > 0), e["id"]  # a state per k or b at most
        checked += 1
    assert checked > 30
    values = [e["value"] for e in doc["networks"] if e["value"] is not None]
    assert values == sorted(values)
    plain = cli("catalogue", "--max-elements", "5", "--starts", "1", "--json").json()  # the store answers
    assert plain["count"] == 388 and plain["stored"] == 388 and plain["bridges"] is False
    assert not any(e["bridge"] for e in plain["networks"])


def test_struts_at_the_corners_of_their_bounds_are_networks_of_their_own_stiffness():
    """Values spread over the whole search box (a 1e7 N/m spring beside a 0.1 kg inerter) once made
    Network's singularity check refuse 6 % of such struts of five and six elements, and so a whole
    catalogue's document; each is a valid network, whose strut has the tree's Z(j omega) by a nodal solve."""
    from core.catalogue.measures import strut_stiffness
    from core.catalogue.optimise import DEFAULT_BOUNDS

    rng = np.random.default_rng(2)
    car = Question().car
    s_axis = np.logspace(-1, 3, 9) * np.exp(0.44j * np.pi)  # 10 degrees off the axis: clear of lossless poles
    big = [s for s in struts(6, bridges=True) if s.elements >= 5]
    for s in (big[i] for i in rng.choice(len(big), 300, replace=False)):
        values = [DEFAULT_BOUNDS[leaf.element][rng.integers(2)] for leaf in s.leaves]
        network = strut_network(s, dict(zip(s.symbols, values)), car)
        n, d = strut_stiffness(s.tree, values)
        z = np.polyval(n[::-1], s_axis) / np.polyval(d[::-1], s_axis)
        np.testing.assert_allclose(s_axis * network_strut(network).admittance_at(s_axis), z, rtol=1e-7,
                                   atol=1e-12 * np.abs(z).max(), err_msg=s.id)
