"""A whole catalogue: the CLI contract, values through core.ride, the store, the pool, cancelling."""

from __future__ import annotations

import math

import pytest

from background.catalogue import DiskStore, run_catalogue
from core.catalogue.optimise import Question
from core.catalogue.store import MemoryStore
from core.improvement import improvement_pct
from core.network import Network
from core.rational.response import band_peak
from core.ride import ride_measures
from core.road.spectrum import Road

SW = ["--m1", "35", "--m2", "250", "--k1", "150e3", "--k2", "120e3", "--kappa", "5e-7", "--speed", "25"]
ENTRY_KEYS = {"id", "expression", "elements", "network", "params", "value", "improvement_pct", "on_bound", "worker",
              "degree", "bridge"}


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    """A private store folder for the CLI's default (disk) store."""
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("REDIS_URL", raising=False)
    return tmp_path


@pytest.fixture(scope="module")
def sw_catalogue():
    """N = 3 for J1 at Smith & Wang's vehicle, k2 = 120 kN/m (20 networks)."""
    q = Question(measure="J1", car={"m1": 35.0, "m2": 250.0, "k1": 150e3, "k2": 120e3}, road=Road(5e-7, 25.0))
    return run_catalogue(3, q, jobs=1, store=False)


def test_cli_document_is_the_contract(cli, cache_dir):
    doc = cli("catalogue", "--max-elements", "2", *SW, "--starts", "3", "--json").json()
    assert doc["count"] == len(doc["networks"]) == 6 and doc["bridges"] is False
    assert doc["best"] == doc["networks"][0]["id"] == "s(b,c)"
    for entry in doc["networks"]:
        assert ENTRY_KEYS <= set(entry)
        assert entry["worker"] is None
    values = [e["value"] for e in doc["networks"] if e["value"] is not None]
    assert values == sorted(values)
    tail = doc["networks"][len(values):]
    assert {e["id"] for e in tail} == {"b", "s(b,k)"} and all(e["network"] is None for e in tail)
    sid = doc["networks"][0]
    assert sid["expression"] == "k2 || (b -- c)" and sid["elements"] == 2 and set(sid["params"]) == {"b", "c"}
    assert sid["value"] <= 2.083 and sid["improvement_pct"] == pytest.approx(16.3, abs=0.1)


def test_an_entrys_network_json_gives_the_reported_value_through_core_ride(sw_catalogue):
    road = Road(5e-7, 25.0)
    doc = sw_catalogue.to_dict()
    checked = 0
    for entry in doc["networks"]:
        if entry["value"] is None:
            continue
        network = Network.from_dict(entry["network"])
        assert ride_measures(network, road).J1 == pytest.approx(entry["value"], rel=1e-9), entry["id"]
        by_symbol = {b.symbol: b.value for b in network.branches}
        assert all(by_symbol[k] == v for k, v in entry["params"].items())
        checked += 1
    assert checked == 16


def test_band_peak_entries_are_the_networks_own_peak():
    q = Question(measure="J", starts=2)
    doc = run_catalogue(2, q, jobs=1, store=False).to_dict()
    for entry in doc["networks"]:
        if entry["value"] is not None:
            num, den = Network.from_dict(entry["network"]).transfer_polynomials()
            assert band_peak(num, den, 0.0, 50.0).J == pytest.approx(entry["value"], rel=1e-10)


def test_improvements_are_over_the_optimised_s1(sw_catalogue):
    s1 = sw_catalogue.entry("c")
    assert sw_catalogue.reference == s1.optimum and s1.improvement_pct == 0.0
    assert s1.optimum.value == pytest.approx(2.489, abs=5e-4)
    for entry in sw_catalogue.entries:
        expected = improvement_pct(s1.optimum.value, entry.optimum.value)
        assert entry.improvement_pct == expected


def test_equivalent_networks_are_marked_not_merged(sw_catalogue):
    """b1 || (b2 -- c) and b1 -- (b2 || c) reach one optimum with one dynamic stiffness."""
    a, b = sw_catalogue.entry("p(b,s(b,c))"), sw_catalogue.entry("s(b,p(b,c))")
    assert a.same_as == ("s(b,p(b,c))",) and b.same_as == ("p(b,s(b,c))",)
    assert a.optimum.value == pytest.approx(b.optimum.value, rel=1e-9)
    assert sw_catalogue.entry("s(b,c)").same_as == ()


def test_the_store_answers_the_second_time(tmp_path):
    q = Question(measure="J5", starts=2)
    store = DiskStore(tmp_path / "store")
    first = run_catalogue(3, q, jobs=1, store=store)
    again = run_catalogue(3, q, jobs=1, store=DiskStore(tmp_path / "store"))  # another process's view
    assert (first.computed, first.stored) == (20, 0)
    assert (again.computed, again.stored) == (0, 20)
    assert [e.optimum for e in again.entries] == [e.optimum for e in first.entries]
    assert all(e.from_store for e in again.entries)
    other = run_catalogue(3, Question(measure="J5", starts=2, car={"k2": 60e3}), jobs=1, store=store)
    assert other.stored == 0  # another car is another question


def test_cli_reuses_its_default_store(cli, cache_dir):
    args = ("catalogue", "--max-elements", "2", "--objective", "J3", "--starts", "2", "--json")
    first, second = cli(*args).json(), cli(*args).json()
    assert (first["computed"], second["computed"], second["stored"]) == (6, 0, 6)
    assert [e["value"] for e in first["networks"]] == [e["value"] for e in second["networks"]]
    assert (cache_dir / "catalogue").is_dir()


def test_a_pool_of_two_gives_exactly_what_one_process_gives():
    q = Question(measure="J1", starts=2)
    one = run_catalogue(3, q, jobs=1, store=False)
    two = run_catalogue(3, q, jobs=2, store=False)
    strip = [(e.strut.id, e.optimum.params, e.optimum.value) for e in one.entries]
    assert strip == [(e.strut.id, e.optimum.params, e.optimum.value) for e in two.entries]
    assert two.workers == "local (2 jobs)"


def test_progress_and_cancel():
    seen = []
    stop_after = 5
    q = Question(measure="J1", starts=1)
    result = run_catalogue(3, q, jobs=1, store=MemoryStore(), progress=lambda d, t: seen.append((d, t)),
                           cancelled=lambda: len(seen) > stop_after)
    assert result.cancelled and 0 < len(result.entries) < 20
    assert seen[0] == (0, 20) and all(t == 20 for _, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    assert result.reference.strut_id == "c" and math.isfinite(result.reference.value)


@pytest.mark.parametrize("args, message", [
    (["--max-elements", "7"], "(--max-elements)"),
    ([], "(--max-elements)"),
    (["--max-elements", "2", "--road", "Z"], "argument --road: invalid choice"),
    (["--max-elements", "2", "--road", "C", "--kappa", "1e-6"], "not both"),
    (["--max-elements", "2", "--kappa", "-1"], "(--kappa)"),
    (["--max-elements", "2", "--bounds", "damper=0:10"], "(--bounds)"),
    (["--max-elements", "2", "--bounds", "damper"], "NAME=LOW:HIGH"),
    (["--max-elements", "2", "--m2", "0"], "(--m2)"),
    (["--max-elements", "2", "--objective", "J7"], "invalid choice"),
    (["--max-elements", "2", "--workers", "celery"], "REDIS_URL"),
])
def test_cli_errors(cli, cache_dir, args, message):
    run = cli("catalogue", *args, "--json")
    assert run.code == 2 and run.out == ""
    assert message in run.err and run.err.startswith("error: ")
