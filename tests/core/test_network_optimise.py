"""The network optimiser against brute-force grids, fixed parameters and the paper's Tab. 2."""

import numpy as np
import pytest

from core.errors import InerterLabError
from core.network import Network
from core.optimise.network import band_peak_of, optimise_network, resolve_bounds
from core.presets import PRESET_DIR, load_preset


def grid_minimum(network, names, axes, fmin, fmax):
    """min of the exact band peak over the Cartesian grid ``axes`` (brute force)."""
    mesh = np.meshgrid(*axes, indexing="ij")
    best, where = np.inf, None
    for point in zip(*(m.ravel() for m in mesh)):
        j = band_peak_of(network.with_values(dict(zip(names, point))), fmin, fmax)
        if j < best:
            best, where = j, point
    return best, where


@pytest.mark.slow  # seconds on this machine: in the whole suite, not the quick part (README)
def test_one_parameter_matches_a_dense_grid():
    s1 = load_preset("s1").network
    axis = np.linspace(2000.0, 20000.0, 1801)  # 10 N*s/m steps
    j_grid, (c_grid,) = grid_minimum(s1, ["B"], [axis], 0.0, 20.0)
    result = optimise_network(s1, {"B": (2000.0, 20000.0)}, fmin=0.0, fmax=20.0)
    assert result.J <= j_grid * (1 + 1e-12)
    assert abs(result.values["B"] - c_grid) <= 10.0  # within one grid step of the grid's best


@pytest.mark.slow  # seconds on this machine: in the whole suite, not the quick part (README)
def test_two_parameters_beat_a_grid_on_the_series_inerter_damper():
    strut = load_preset("series_inerter_damper").network
    c_axis, b_axis = np.linspace(2000.0, 15000.0, 41), np.linspace(100.0, 3000.0, 41)
    j_grid, _ = grid_minimum(strut, ["B", "G"], [c_axis, b_axis], 0.0, 20.0)
    result = optimise_network(strut, {"B": (2000.0, 15000.0), "G": (100.0, 3000.0)}, fmin=0.0, fmax=20.0)
    assert result.J <= j_grid * (1 + 1e-12)
    assert result.J > 0.95 * j_grid  # the grid is not far off either: a wrong objective would be
    assert result.J == pytest.approx(band_peak_of(result.network, 0.0, 20.0), rel=1e-12)
    assert result.J <= result.J_start


def test_equal_bounds_fix_a_parameter_at_its_generating_value():
    s2 = load_preset("s2").network
    result = optimise_network(s2, {"B": (9019.0, 9019.0), "G": (0.0, 1000.0)})
    assert result.values["B"] == 9019.0
    assert result.network.branch("B").value == 9019.0
    assert 0.0 <= result.values["G"] <= 1000.0


@pytest.mark.slow  # seconds on this machine: in the whole suite, not the quick part (README)
def test_s2_reaches_the_paper_tab2_row1():
    # Tab. 2 row 1: c = 9019 N*s/m, m_i = 214.2 kg minimise the 0-50 Hz peak of S2 at k2 = 50 kN/m.
    preset = load_preset("s2")
    j_paper = band_peak_of(preset.network, 0.0, 50.0)
    result = optimise_network(preset.network, ["B", "G"], known_bounds=preset.free)
    assert result.J <= j_paper * (1 + 1e-12)
    assert result.J == pytest.approx(j_paper, rel=1e-3)
    assert result.values["G"] == pytest.approx(214.2, rel=0.05)
    # An optimum of a min-max sits where two resonance peaks are equal.
    (f1, d1), (f2, d2) = result.peaks[:2]
    assert d2 == pytest.approx(d1, rel=1e-5) and abs(f1 - f2) > 1.0


def test_bounds_come_from_the_call_then_the_preset_then_the_defaults():
    preset = load_preset("s2")
    bounds = resolve_bounds(preset.network, {"B": (1.0, 2.0), "G": None, "A": None}, {"G": (5.0, 6.0)})
    assert bounds == {"B": (1.0, 2.0), "G": (5.0, 6.0), "A": (1e3, 1e6)}


@pytest.mark.parametrize(
    "free, message",
    [
        (["Z"], "'Z' is not a branch"),
        (["F"], "is the source"),
        ([], "no free parameters"),
        ({"B": (5.0, 1.0)}, "0 <= low <= high"),
        ({"C": (0.0, 10.0)}, "mass 'C' must be > 0"),
        (["B", "B"], "named twice"),
    ],
)
def test_bad_free_parameters(free, message):
    with pytest.raises(InerterLabError, match=message):
        optimise_network(load_preset("s2").network, free)


def test_all_undamped_bounds_are_an_error():
    with pytest.raises(InerterLabError, match="undamped resonance"):
        optimise_network(load_preset("s1").network, {"B": (0.0, 0.0)})


def test_cli_optimise_network_json(cli):
    # In process: test_cli_core's smoke test runs the real entry point.
    payload = cli("optimize-network", "--network", PRESET_DIR / "s1.json", "--free", "B", "--bounds", "B=2000:20000",
                  "--fmax", "20", "--json").json()
    assert payload["bounds"] == {"B": [2000.0, 20000.0]}
    optimum = Network.from_dict(payload["network"])
    assert optimum.branch("B").value == payload["values"]["B"]
    assert band_peak_of(optimum, 0.0, 20.0) == pytest.approx(payload["J"], rel=1e-12)
    assert payload["J"] <= payload["J_start"]


@pytest.mark.parametrize(
    "args, message",
    [
        (["--free", "B,Q"], "'Q' is not a branch"),
        (["--free", "B", "--bounds", "B=1"], "not NAME=LOW:HIGH"),
        (["--free", "B", "--bounds", "G=0:1"], "not in --free"),
    ],
)
def test_cli_optimise_network_errors(cli, args, message):
    run = cli("optimize-network", "--network", str(PRESET_DIR / "s2.json"), *args)
    assert run.code == 2 and run.out == ""
    assert run.err.startswith("error: ") and message in run.err
    assert len(run.err.strip().splitlines()) == 1


def test_engine_errors_name_fields_not_flags():
    with pytest.raises(InerterLabError) as info:
        resolve_bounds(load_preset("s2").network, [])
    assert info.value.field == "free" and "--" not in str(info.value)
    with pytest.raises(InerterLabError) as info:
        resolve_bounds(load_preset("s2").network, {"B": (5.0, 1.0)})
    assert info.value.field == "bounds"


def test_ride_objective_beats_a_grid_and_is_achieved_by_the_values():
    from core.ride import ride_measures
    from core.road.spectrum import Road

    strut = load_preset("series_inerter_damper").network.with_values({"A": 120e3, "C": 250.0, "D": 35.0,
                                                                       "E": 150e3})
    result = optimise_network(strut, {"B": (100.0, 3e4), "G": (0.0, 3000.0)}, objective="J1")
    best = min(ride_measures(strut.with_values({"B": c, "G": b}), Road()).J1
               for c in np.geomspace(1e3, 3e4, 25) for b in np.linspace(0.0, 3000.0, 25))
    assert result.value <= best * (1 + 1e-9)
    assert result.value == ride_measures(result.network, Road()).J1
    assert result.value <= 2.083  # issue 14: about 16 % better than S1's 2.489 at this k2
    assert result.J == pytest.approx(band_peak_of(result.network, 0.0, 50.0), rel=1e-12)
    limited = optimise_network(strut, ["B", "G"], known_bounds={"B": (100.0, 3e4), "G": (0.0, 3000.0)},
                               objective="J1", constraints={"J5": 0.9 * result.measures.J5})
    assert limited.measures.J5 <= 0.9 * result.measures.J5 * (1 + 1e-7)
    assert limited.value >= result.value
    with pytest.raises(InerterLabError) as info:
        optimise_network(strut, ["B"], objective="J1", constraints={"J3": 1.0})
    assert info.value.field == "j3_max"
