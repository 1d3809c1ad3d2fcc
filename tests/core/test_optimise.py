"""The optimiser of Eq. (21) against brute force, the paper's Tab. 2, and the sweep contract."""

import math

import numpy as np
import pytest

from core import defaults
from core.errors import InerterLabError
from core.improvement import mean_improvement_pct
from core.optimise.paper import optimise, paper_J, sweep, table2
from core.quarter_car.model import quarter_car_band_peak, quarter_car_polynomials
from core.rational.response import band_peak


def _grid_min(m1, m2, k1, k2, fmin, fmax, cs, bs):
    best = (math.inf, None, None)
    for c in cs:
        for b in bs:
            J = quarter_car_band_peak(m1, m2, k1, k2, c, b, fmin, fmax)[0]
            best = min(best, (J, c, b))
    return best


def test_s1_optimum_beats_a_dense_brute_force():
    result = optimise("S1", k2=50e3)
    cs = np.linspace(1000, 30000, 2901)
    brute = min(quarter_car_band_peak(30, 350, 230e3, 50e3, c, 0.0, 0, 50)[0] for c in cs)
    assert result.J <= brute * (1 + 1e-12)
    assert result.J == pytest.approx(brute, rel=1e-4)
    assert result.b == 0.0


@pytest.mark.parametrize("k2, fmax", [(50e3, 50.0), (100e3, 50.0), (30e3, 10.0)])
def test_s2_optimum_beats_a_brute_force_grid(k2, fmax):
    result = optimise("S2", k2=k2, fmax=fmax)
    # Coarse global grid, then a fine grid around its best cell. These sizes land within 7e-4 of the
    # optimum in all three cases (60 x 81 and 61 x 61, four times the work, within 5e-4).
    J0, c0, b0 = _grid_min(30, 350, 230e3, k2, 0, fmax, np.geomspace(100, 1e5, 30), np.linspace(0, 2000, 41))
    fine = _grid_min(30, 350, 230e3, k2, 0, fmax, np.linspace(c0 * 0.8, c0 * 1.2, 31),
                     np.linspace(max(b0 - 50, 0), b0 + 50, 31))
    assert result.J <= fine[0] * (1 + 1e-12)
    assert result.J == pytest.approx(fine[0], rel=2e-3)


def test_reported_J_is_the_peak_at_the_reported_parameters():
    for layout in ("S1", "S2"):
        r = optimise(layout, k2=70e3)
        peak = band_peak(*quarter_car_polynomials(30, 350, 230e3, 70e3, r.c, r.b), 0, 50)
        assert r.J == pytest.approx(peak.J, rel=1e-12)
        assert r.evaluations > 0 and r.elapsed_s > 0


def test_s2_optimum_has_two_equal_peaks():
    r = optimise("S2", k2=60e3)
    assert len(r.f_peak_hz) == 2
    lo, hi = sorted(r.f_peak_hz)
    assert 1.0 < lo < 2.5 and 4.0 < hi < 5.5  # body and wheel-hop modes


def test_bounded_inertance_is_respected_and_costs_performance():
    free = optimise("S2", k2=50e3)
    limited = optimise("S2", k2=50e3, b_max=50.0)
    assert limited.b <= 50.0
    assert free.J < limited.J < optimise("S1", k2=50e3).J


def test_table2_never_loses_to_the_printed_parameters():
    result = table2()
    assert len(result.rows) == len(defaults.PAPER_TABLE2)
    for row, printed in zip(result.rows, defaults.PAPER_TABLE2):
        assert row["J1"] <= row["paper"]["J1"] * (1 + 1e-12)
        assert row["J2"] <= row["paper"]["J2"] * (1 + 1e-12)
        assert row["paper"]["J2"] == pytest.approx(paper_J("S2", printed["k2"], printed["c2"], printed["b2"]))
        # The print is close to the optimum: within 1 % in c and m_i.
        assert row["c1"] == pytest.approx(printed["c1"], rel=0.01)
        assert row["b2"] == pytest.approx(printed["b2"], rel=0.015)
    pct = result.improvement_pct
    # An independent reproduction: about 28.5 % and 22.0 %; the paper prints 28.89 %.
    assert pct["relative_to_J2"] == pytest.approx(28.5, abs=0.1)
    assert pct["relative_to_J1"] == pytest.approx(22.0, abs=0.1)


def test_improvement_definitions():
    pct = mean_improvement_pct([2.0, 3.0], [1.0, 2.0])
    assert pct["relative_to_J2"] == pytest.approx((100 + 50) / 2)
    assert pct["relative_to_J1"] == pytest.approx((50 + 100 / 3) / 2)


def test_sweep_calls_progress_each_point_and_matches_single_optimisations():
    calls = []
    result = sweep("k2", [40e3, 80e3, 120e3], progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 3), (2, 3), (3, 3)]
    assert not result.cancelled
    for value, s1, s2 in zip(result.values, result.s1, result.s2):
        assert s1.J == pytest.approx(optimise("S1", k2=value).J, rel=1e-12)
        assert s2.J < s1.J
    d = result.to_dict()
    assert d["param"] == "k2" and len(d["S1"]) == len(d["S2"]) == 3


def test_sweep_stops_promptly_when_cancelled():
    calls = []
    state = {"n": 0}

    def cancelled():
        state["n"] += 1
        return len(calls) >= 2

    result = sweep("m2", np.linspace(200, 600, 10), progress=lambda d, t: calls.append(d), cancelled=cancelled)
    assert result.cancelled
    assert len(result.values) == 2 and calls == [1, 2]


@pytest.mark.parametrize(
    "kwargs, words",
    [({"layout": "S3"}, "unknown layout"), ({"layout": "S2", "m1": -1.0}, "m1"),
     ({"layout": "S2", "b_max": 0.0}, "b_max"), ({"layout": "S2", "c_max": float("nan")}, "c_max"),
     ({"layout": "S1", "fmin": 10.0, "fmax": 5.0}, "fmin")],
)
def test_bad_input(kwargs, words):
    with pytest.raises(InerterLabError) as info:
        optimise(**kwargs)
    assert words in str(info.value)


def test_bad_sweep_parameter():
    with pytest.raises(InerterLabError, match="cannot sweep"):
        sweep("c", [1.0])
