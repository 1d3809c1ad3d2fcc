"""Pareto fronts (non-dominated, each point optimal for its limit) and the layout comparison."""

import math

import numpy as np
import pytest

from core.errors import InerterLabError
from core.optimise.layouts import compare_layouts, k2_grid
from core.optimise.paper import optimise
from core.optimise.pareto import END_RELAX, network_pareto, non_dominated, quarter_car_pareto
from core.presets import load_preset
from core.ride import quarter_car_measures, ride_measures
from core.ride.model import NetworkRideModel
from core.ride import ride_polynomials
from core.road.spectrum import Road

SW = {"m1": 35.0, "m2": 250.0, "k1": 150e3}
ROAD = Road()


def _assert_non_dominated(front):
    xs, ys = front.values(front.x), front.values(front.y)
    for i in range(len(xs)):
        for j in range(len(xs)):
            if i != j:
                assert not (xs[j] <= xs[i] and ys[j] <= ys[i]), (i, j)


@pytest.mark.parametrize("layout, k2", [("S1", 20e3), ("S2", 20e3), ("S2", 120e3)])
def test_quarter_car_fronts_are_non_dominated_and_optimal(layout, k2):
    front = quarter_car_pareto(layout, **SW, k2=k2, n=12, road=ROAD)
    assert len(front.points) >= 8
    _assert_non_dominated(front)
    xs, ys = front.values("J1"), front.values("J3")
    assert np.all(np.diff(xs) > 0) and np.all(np.diff(ys) < 0)
    # The ends are the single-measure optima.
    assert xs[0] == pytest.approx(optimise(layout, **SW, k2=k2, objective="J1", road=ROAD).value, rel=1e-9)
    least_j3 = optimise(layout, **SW, k2=k2, objective="J3", road=ROAD).value
    assert least_j3 * (1 - 1e-9) <= ys[-1] <= least_j3 * (1 + END_RELAX + 1e-9)
    for p in front.points:  # each point's measures are its parameters' measures
        again = quarter_car_measures(**SW, k2=k2, c=p.params["c"], b=p.params["b"], road=ROAD)
        assert p.measures == again
        if p.limit is not None:
            assert p.measures.J3 <= p.limit * (1 + 1e-7)


def test_s1_front_is_its_damping_curve_between_the_two_optima():
    # One parameter: every c between the two optima is Pareto-optimal, and nothing else is.
    front = quarter_car_pareto("S1", **SW, k2=20e3, n=10, road=ROAD)
    cs = [p.params["c"] for p in front.points]
    c_j1 = optimise("S1", **SW, k2=20e3, objective="J1").c
    c_j3 = optimise("S1", **SW, k2=20e3, objective="J3").c
    # J3 is flat at its optimum: the end point relaxes J3 by END_RELAX, which moves c by ~sqrt of it.
    assert cs[0] == pytest.approx(c_j1, rel=1e-5) and cs[-1] == pytest.approx(c_j3, rel=3e-3)
    assert all(min(c_j1, c_j3) * (1 - 1e-6) <= c <= max(c_j1, c_j3) * (1 + 1e-6) for c in cs)
    assert np.all(np.diff(cs) > 0)
    dense = [quarter_car_measures(**SW, k2=20e3, c=c, b=0.0, road=ROAD) for c in np.linspace(cs[0], cs[-1], 400)]
    for p in front.points:  # no design on the curve beats a front point in both measures
        assert not any(m.J1 < p.measures.J1 * (1 - 1e-9) and m.J3 < p.measures.J3 * (1 - 1e-9) for m in dense)


def test_s2_front_is_never_above_s1s():
    s1 = quarter_car_pareto("S1", **SW, k2=60e3, n=8, road=ROAD)
    s2 = quarter_car_pareto("S2", **SW, k2=60e3, n=8, road=ROAD)
    assert s2.values("J1")[0] <= s1.values("J1")[0] * (1 + 1e-12)
    assert s2.values("J3")[-1] <= s1.values("J3")[-1] * (1 + 1e-9)
    for p in s1.points:  # at S1's road holding, S2 is at least as comfortable
        r = optimise("S2", **SW, k2=60e3, objective="J1", road=ROAD, constraints={"J3": p.measures.J3})
        assert r.value <= p.measures.J1 * (1 + 1e-9)


def test_network_front_of_the_series_inerter_damper():
    preset = load_preset("series_inerter_damper")
    net = preset.network.with_values({"A": 60e3, "C": 250.0, "D": 35.0, "E": 150e3})
    front = network_pareto(net, ["B", "G"], n=8, road=ROAD, known_bounds=preset.free)
    _assert_non_dominated(front)
    for p in front.points:
        assert set(p.params) == {"B", "G"}
        assert p.measures == ride_measures(net.with_values(p.params), ROAD)
    s2 = optimise("S2", **SW, k2=60e3, objective="J1", road=ROAD)
    assert front.values("J1")[0] <= s2.value  # Smith & Wang: the series layout beats the parallel one here
    d = front.to_dict()
    assert set(d["points"][0]) >= {"J1", "J3", "params"}


def test_non_dominated_drops_dominated_points():
    class P:
        def __init__(self, x, y):
            self.measures = type("M", (), {"value": lambda _, n: {"J1": x, "J3": y}[n]})()

    pts = [P(1, 5), P(2, 4), P(2, 6), P(3, 4), P(4, 1), P(1, 5)]
    kept = non_dominated(pts, "J1", "J3")
    assert [(p.measures.value("J1"), p.measures.value("J3")) for p in kept] == [(1, 5), (2, 4), (4, 1)]


@pytest.mark.parametrize("kwargs, field", [({"x": "J3"}, "x"), ({"y": "J5"}, "y"), ({"n": 1}, "n"),
                                           ({"layout": "S4"}, "layout"), ({"k2": -1.0}, "k2")])
def test_bad_fronts(kwargs, field):
    args = {"layout": "S2", **kwargs}
    with pytest.raises(InerterLabError) as info:
        quarter_car_pareto(**args)
    assert info.value.field == field


def test_layout_comparison_reports_improvements_over_s1_and_reproduces_them():
    table = compare_layouts([20e3, 120e3], "J1", road=ROAD)
    assert table.layouts[:2] == ("S1", "S2") and "series_inerter_damper" in table.layouts
    for k2, row in zip(table.k2, table.rows):
        s1 = row[0]
        assert s1.value == pytest.approx(optimise("S1", **SW, k2=k2, objective="J1").value, rel=1e-12)
        for cell in row:
            assert cell.improvement_pct == pytest.approx(100 * (s1.value - cell.value) / s1.value, abs=1e-12)
            assert cell.value == cell.measures.J1
    series = table.rows[1][table.layouts.index("series_inerter_damper")]
    # Issue 14: at k2 = 120 kN/m the series inerter-damper reaches J1 <= 2.083 (S1: 2.489).
    assert table.rows[1][0].value == pytest.approx(2.489, abs=5e-4)
    assert series.value <= 2.083
    net = load_preset("series_inerter_damper").network.with_values(
        {"A": 120e3, "C": 250.0, "D": 35.0, "E": 150e3, **series.params})
    assert ride_measures(net, ROAD).J1 == pytest.approx(series.value, rel=1e-12)
    doc = table.to_dict()
    assert doc["rows"][1]["layouts"]["S2"]["improvement_pct"] > 0


def test_layout_comparison_errors():
    with pytest.raises(InerterLabError) as info:
        compare_layouts([50e3], "J", road=ROAD)
    assert info.value.field == "objective"
    with pytest.raises(InerterLabError) as info:
        compare_layouts([50e3], layouts=["nope"])
    assert info.value.field == "layouts"
    with pytest.raises(InerterLabError) as info:
        k2_grid(5e3, 1e3, 3)
    assert info.value.field == "k2_min"


def test_multi_affine_model_matches_the_network_everywhere():
    net = load_preset("damper_series_inerter_spring").network
    model = NetworkRideModel(net, ["B", "G", "H", "A"], {"B": (1e3, 2e3), "G": (50, 100), "H": (1e4, 5e4),
                                                          "A": (2e4, 6e4)})
    rng = np.random.default_rng(1)
    for _ in range(20):
        values = {"B": rng.uniform(10, 5e4), "G": rng.uniform(0.5, 3e3), "H": rng.uniform(1e3, 1e6),
                  "A": rng.uniform(5e3, 2e5)}
        exact = ride_polynomials(net.with_values(values))
        fast = model.polynomials(values)
        for p, q in ((exact.den, fast.den), (exact.body, fast.body), (exact.wheel, fast.wheel)):
            p = np.trim_zeros(np.asarray(p), "b")  # ascending: drop the highest-power zeros
            q = np.asarray(q)
            assert len(p) == len(q)
            assert np.max(np.abs(p - q)) <= 1e-9 * np.max(np.abs(p))
        assert math.isclose(ride_measures(fast, ROAD).J1, ride_measures(exact, ROAD).J1, rel_tol=1e-9)


def test_a_strut_whose_optimum_is_a_vanishing_inerter_stays_finite():
    # On the paper's car the parallel inerter-spring strut wants G -> 0, where its joint's mode runs off
    # to frequencies no double-precision norm resolves; the search keeps G > 0 and checks the model's
    # value against the network's own, so every reported optimum is a finite, achieved number.
    table = compare_layouts([80e3], "J1", m1=30.0, m2=350.0, k1=230e3, road=ROAD,
                            layouts=["damper_parallel_inerter_spring"])
    s1, strut = table.rows[0]
    assert math.isfinite(strut.value) and strut.value <= s1.value * (1 + 1e-4)
    net = load_preset("damper_parallel_inerter_spring").network.with_values(
        {"A": 80e3, "C": 350.0, "D": 30.0, "E": 230e3, **strut.params})
    assert ride_measures(net, ROAD).J1 == strut.value
