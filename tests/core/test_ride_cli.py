"""``ride``, ``pareto``, ``compare-layouts``, ``optimize --objective``, ``optimize-network --objective``:
the JSON contracts of issue 11 and every error path, through the in-process ``cli`` fixture."""

import math

import pytest

from core.presets import PRESET_DIR
from core.ride import quarter_car_measures, ride_measures
from core.network import load_network
from core.road.spectrum import Road, kappa_of_class

SID = str(PRESET_DIR / "series_inerter_damper.json")


def test_ride_contract_and_defaults(cli):
    doc = cli("ride", "--json").json()
    assert set(doc) >= {"J1", "J1w", "J3", "J5", "kappa", "speed", "road"}
    assert (doc["kappa"], doc["speed"], doc["road"]) == (5e-7, 25.0, None)
    m = quarter_car_measures(30.0, 350.0, 230e3, 50e3, 9019.0, 214.2, Road())  # the paper's S2, Tab. 2 row 1
    assert doc["J1"] == m.J1 and doc["J3"] == m.J3 and doc["J5"] == m.J5 and doc["J1w"] == m.J1w


def test_ride_road_class_layout_and_network(cli):
    doc = cli("ride", "--layout", "S1", "--c", "3000", "--road", "C", "--speed", "20", "--json").json()
    assert doc["road"] == "C" and doc["kappa"] == pytest.approx(kappa_of_class("C")) and doc["speed"] == 20.0
    assert doc["J1"] == quarter_car_measures(30.0, 350.0, 230e3, 50e3, 3000.0, 0.0, Road.from_class("C", 20.0)).J1
    net = cli("ride", "--network", SID, "--kappa", "1e-6", "--json").json()
    assert net["J3"] == pytest.approx(ride_measures(load_network(SID), Road(1e-6, 25.0)).J3, rel=1e-12)
    assert net["road"] is None


def test_ride_readable(cli):
    run = cli("ride", "--road", "B")
    assert run.code == 0 and "J1w" in run.out and "class B" in run.out


@pytest.mark.parametrize("args, words", [
    (["ride", "--road", "Q"], "unknown ISO 8608 road class 'Q'"),
    (["ride", "--road", "C", "--kappa", "1e-6"], "not allowed"),
    (["ride", "--kappa", "0"], "--kappa"),
    (["ride", "--kappa=-1e-7"], "> 0"),
    (["ride", "--speed", "0"], "--speed"),
    (["ride", "--speed", "-3"], "--speed"),
    (["ride", "--c", "0"], "unbounded"),
    (["ride", "--layout", "S1", "--b", "5"], "S2"),
    (["ride", "--network", SID, "--k2", "1"], "--layout only"),
    (["ride", "--network", "missing.json"], "does not exist"),
    (["ride", "--network", str(PRESET_DIR / "__init__.py")], "not valid JSON"),
    (["optimize", "--objective", "J9"], "invalid choice"),
    (["optimize", "--objective", "J1", "--j3-max", "10"], "--j3-max"),
    (["optimize", "--objective", "J1", "--j5-max", "-1"], "--j5-max"),
    (["optimize", "--j3-max", "600"], "ride objective"),
    (["optimize", "--objective", "J1", "--road", "Z"], "--road"),
    (["optimize-network", "--network", SID, "--free", "B,G", "--objective", "J7"], "invalid choice"),
    (["optimize-network", "--network", SID, "--free", "B,G", "--objective", "J1", "--j3-max", "1"], "--j3-max"),
    (["optimize-network", "--network", SID, "--free", "B,G", "--objective", "J1", "--speed", "-1"], "--speed"),
    (["optimize-network", "--network", SID, "--free", "Q", "--objective", "J1"], "'Q' is not a branch"),
    (["pareto", "--x", "J3"], "invalid choice"),
    (["pareto", "--y", "J1"], "invalid choice"),
    (["pareto", "--n", "1"], "--n"),
    (["pareto", "--network", SID], "--free"),
    (["pareto", "--layout", "S2", "--free", "B"], "--network only"),
    (["pareto", "--network", SID, "--free", "B,G", "--k2", "5"], "--layout only"),
    (["pareto", "--layout", "S5"], "unknown layout"),
    (["pareto", "--road", "I"], "--road"),
    (["compare-layouts", "--objective", "J"], "invalid choice"),
    (["compare-layouts", "--n", "0"], "--n"),
    (["compare-layouts", "--k2-min", "5e4", "--k2-max", "1e4"], "--k2-min"),
    (["compare-layouts", "--m1", "-2"], "--m1"),
    (["compare-layouts", "--n", "1", "--j3-max", "1"], "--j3-max"),
])
def test_every_error_exits_2_with_one_line(cli, args, words):
    run = cli(*args, "--json")
    assert run.code == 2 and run.out == ""
    lines = run.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and words in lines[0], run.err


def test_optimise_objective_contract(cli):
    plain = cli("optimize", "--layout", "S1", "--json").json()
    assert set(plain) == {"c", "b", "J", "f_peak_hz", "evaluations", "elapsed_s"}
    j = cli("optimize", "--layout", "S1", "--objective", "J", "--json").json()
    assert set(j) == set(plain) | {"objective", "value"} and j["value"] == j["J"] and j["c"] == plain["c"]
    doc = cli("optimize", "--layout", "S1", "--m1", "35", "--m2", "250", "--k1", "150e3", "--k2", "20e3",
              "--objective", "J1", "--json").json()
    assert doc["objective"] == "J1"
    assert doc["c"] == pytest.approx(20e3 * math.sqrt(285 / 150e3), rel=1e-5)  # Smith & Wang's optimum
    assert doc["value"] == quarter_car_measures(35, 250, 150e3, 20e3, doc["c"], 0.0, Road()).J1
    limited = cli("optimize", "--objective", "J1", "--j5-max", "0.003", "--road", "B", "--json").json()
    assert limited["measures"]["J5"] <= 0.003 * (1 + 1e-7) and limited["road"]["road"] == "B"


def test_optimise_network_objective(cli):
    doc = cli("optimize-network", "--network", SID, "--free", "B,G", "--objective", "J3", "--json").json()
    assert doc["objective"] == "J3"
    net = load_network(SID).with_values(doc["values"])
    assert doc["value"] == pytest.approx(ride_measures(net, Road()).J3, rel=1e-12)
    assert doc["value"] <= doc["value_start"]
    plain = cli("optimize-network", "--network", SID, "--free", "B", "--fmax", "20", "--json").json()
    assert "objective" not in plain and "value" not in plain


def test_pareto_contract(cli):
    doc = cli("pareto", "--layout", "S2", "--n", "5", "--json").json()
    assert len(doc["points"]) >= 4
    for p in doc["points"]:
        assert set(p) >= {"J1", "J3", "params"} and set(p["params"]) == {"c", "b"}
    weighted = cli("pareto", "--layout", "S1", "--x", "J1w", "--n", "3", "--json").json()
    assert set(weighted["points"][0]) >= {"J1w", "J3"} and weighted["points"][0]["params"]["b"] == 0.0
    net = cli("pareto", "--network", SID, "--free", "B,G", "--n", "3", "--json").json()
    assert set(net["points"][0]["params"]) == {"B", "G"}


def test_compare_layouts_contract(cli):
    doc = cli("compare-layouts", "--k2-min", "20e3", "--k2-max", "120e3", "--n", "2", "--objective", "J1",
              "--json").json()
    assert [r["k2"] for r in doc["rows"]] == [20e3, 120e3]
    row = doc["rows"][1]["layouts"]
    assert row["S1"]["improvement_pct"] == 0.0
    assert row["series_inerter_damper"]["value"] <= 2.083 and row["series_inerter_damper"]["improvement_pct"] > 15
    assert set(doc["layouts"]) >= {"S1", "S2", "series_inerter_damper"}
    text = cli("compare-layouts", "--n", "1")
    assert text.code == 0 and "S2" in text.out


def test_an_undamped_network_is_unbounded_not_a_number(cli, tmp_path):
    import json

    net = {"input": 1, "output": 3, "branches": [
        {"name": "A", "element": "spring", "value": 20000.0, "nodes": [2, 3]},
        {"name": "C", "element": "mass", "value": 250.0, "nodes": [0, 3]},
        {"name": "D", "element": "mass", "value": 35.0, "nodes": [0, 2]},
        {"name": "E", "element": "spring", "value": 150000.0, "nodes": [1, 2]},
        {"name": "F", "element": "source", "nodes": [0, 1]}]}
    path = tmp_path / "undamped.json"
    path.write_text(json.dumps(net))
    run = cli("ride", "--network", path, "--json")
    assert run.code == 2 and run.out == "" and "unbounded" in run.err and "(--network)" in run.err
    no_tyre = {**net, "branches": [b for b in net["branches"] if b["name"] != "E"]
               + [{"name": "E", "element": "damper", "value": 1e3, "nodes": [1, 2]}]}
    path.write_text(json.dumps(no_tyre))
    run = cli("ride", "--network", path, "--json")
    assert run.code == 2 and "tyre spring" in run.err
