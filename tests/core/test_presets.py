"""Presets as data: the node-branch matrix of each, S1/S2 equal to the paper's layouts, the loader."""

import json

import numpy as np
import pytest

from core.errors import InerterLabError
from core.presets import PRESET_DIR, Preset, load_preset, load_preset_file, preset_ids, presets
from core.quarter_car.model import QuarterCar, network
from core.rational.response import evaluate
from core.network.topology import incidence
from tests.core.test_topology import EQ1, EQ13  # the paper's Eq. (1) and (13) as printed

# The struts, written down from their descriptions: rows nodes 0-4, columns A B C D E F G (H).
STRUTS = {
    # B damper 4-3, G inerter 2-4
    "series_inerter_damper": [[0, 0, 1, 1, 0, 1, 0],
                              [0, 0, 0, 0, 1, 1, 0],
                              [1, 0, 0, 1, 1, 0, 1],
                              [1, 1, 1, 0, 0, 0, 0],
                              [0, 1, 0, 0, 0, 0, 1]],
    # B damper 4-3, G inerter 2-4, H spring 2-4
    "damper_series_inerter_spring": [[0, 0, 1, 1, 0, 1, 0, 0],
                                     [0, 0, 0, 0, 1, 1, 0, 0],
                                     [1, 0, 0, 1, 1, 0, 1, 1],
                                     [1, 1, 1, 0, 0, 0, 0, 0],
                                     [0, 1, 0, 0, 0, 0, 1, 1]],
    # B damper 4-3, G inerter 4-3, H spring 2-4
    "spring_series_inerter_damper": [[0, 0, 1, 1, 0, 1, 0, 0],
                                     [0, 0, 0, 0, 1, 1, 0, 0],
                                     [1, 0, 0, 1, 1, 0, 0, 1],
                                     [1, 1, 1, 0, 0, 0, 1, 0],
                                     [0, 1, 0, 0, 0, 0, 1, 1]],
    # B damper 2-3, G inerter 2-4, H spring 4-3
    "damper_parallel_inerter_spring": [[0, 0, 1, 1, 0, 1, 0, 0],
                                       [0, 0, 0, 0, 1, 1, 0, 0],
                                       [1, 1, 0, 1, 1, 0, 1, 0],
                                       [1, 1, 1, 0, 0, 0, 0, 1],
                                       [0, 0, 0, 0, 0, 0, 1, 1]],
}


def test_every_preset_file_is_listed_with_s1_s2_first():
    ids = preset_ids()
    assert ids[:2] == ("s1", "s2")
    assert set(ids) == {p.stem for p in PRESET_DIR.glob("*.json")} == {"s1", "s2", *STRUTS}


def test_s1_matrix_is_eq1():
    topo = incidence(load_preset("s1").network)
    assert topo.nodes == (0, 1, 2, 3)
    assert [b["name"] for b in topo.branches] == list("ABCDEF")
    np.testing.assert_array_equal(topo.matrix, EQ1)


def test_s2_matrix_is_eq13():
    topo = incidence(load_preset("s2").network)
    assert [b["name"] for b in topo.branches] == list("ABCDEFG")
    np.testing.assert_array_equal(topo.matrix, EQ13)
    assert "G" not in topo.grounded_columns() and {"C", "D"} <= set(topo.grounded_columns())


@pytest.mark.parametrize("preset_id", sorted(STRUTS))
def test_strut_matrices(preset_id):
    topo = incidence(load_preset(preset_id).network)
    assert topo.nodes == (0, 1, 2, 3, 4)
    np.testing.assert_array_equal(topo.matrix, STRUTS[preset_id])
    # Masses mark row 0; no strut element does.
    assert topo.grounded_columns() == ["C", "D", "F"]


@pytest.mark.parametrize("layout, values", [("S1", dict(c=7967.0)), ("S2", dict(c=9019.0, b=214.2))])
def test_s1_s2_presets_are_the_paper_layouts(layout, values):
    preset = load_preset(layout.lower())
    f = np.linspace(0, 50, 300)
    ours = evaluate(*preset.network.transfer_polynomials(), f)
    paper = evaluate(*network(layout, QuarterCar(**values)).transfer_polynomials(), f)
    np.testing.assert_allclose(ours, paper, rtol=1e-12)


@pytest.mark.parametrize("preset", presets(), ids=lambda p: p.id)
def test_free_parameters_are_branches_with_sane_bounds(preset):
    assert preset.free, "every preset offers something to optimise"
    assert preset.title and preset.reference
    for name, (low, high) in preset.free.items():
        branch = preset.network.branch(name)
        assert branch.element in ("spring", "damper", "inerter")
        assert 0 <= low <= branch.value <= high


@pytest.mark.parametrize("preset_id", preset_ids())
def test_preset_round_trips_through_its_dict(preset_id, tmp_path):
    preset = load_preset(preset_id)
    assert preset.to_dict() == json.loads((PRESET_DIR / f"{preset_id}.json").read_text())
    path = tmp_path / "copy.json"
    path.write_text(json.dumps(preset.to_dict()))
    again = load_preset_file(path)
    assert again.network == preset.network and again.free == preset.free


def test_unknown_preset():
    with pytest.raises(InerterLabError, match="unknown preset 'S9'.*s1, s2"):
        load_preset("S9")


def test_free_entry_naming_a_missing_branch():
    data = load_preset("s2").to_dict()
    data["free"]["Z"] = [0, 1]
    with pytest.raises(InerterLabError, match="'free' names branch 'Z'") as info:
        Preset.from_dict(data)
    assert info.value.field == "free.Z"


def test_free_bounds_out_of_order():
    data = load_preset("s2").to_dict()
    data["free"]["B"] = [10.0, 1.0]
    with pytest.raises(InerterLabError, match="0 <= low <= high") as info:
        Preset.from_dict(data)
    assert info.value.field == "free.B"


def test_a_bad_preset_file_names_the_file_and_keeps_the_field(tmp_path):
    data = load_preset("s2").to_dict()
    data["branches"][1]["value"] = -1.0  # B, the damper
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InerterLabError) as info:
        load_preset_file(path)
    assert str(info.value).startswith(f"{path}: branch 'B'") and info.value.field == "branches[1].value"


def test_plain_network_file_has_no_free_entry(tmp_path):
    path = tmp_path / "plain.json"
    path.write_text(json.dumps(network("S1", QuarterCar()).to_dict()))
    assert load_preset_file(path).free == {}
