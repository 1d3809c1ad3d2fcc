"""Optimising the ride measures: Smith & Wang's S1 optimum, brute force for S2, constraints."""

import math

import numpy as np
import pytest

from core.errors import InerterLabError
from core.optimise.paper import optimise
from core.ride import quarter_car_measure, quarter_car_measures
from core.road.spectrum import Road

SW = {"m1": 35.0, "m2": 250.0, "k1": 150e3}  # Smith & Wang's vehicle
ROAD = Road(5e-7, 25.0)
G = ROAD.rms_factor


def test_s1_optimum_for_comfort_is_smith_and_wangs_closed_form():
    r = optimise("S1", **SW, k2=20e3, objective="J1", road=ROAD)
    c_star = 20e3 * math.sqrt((35.0 + 250.0) / 150e3)
    assert c_star == pytest.approx(872.0, abs=0.5)
    assert r.c == pytest.approx(c_star, rel=1e-5)
    assert r.b == 0.0 and r.objective == "J1"
    assert r.value == quarter_car_measure("J1", **SW, k2=20e3, c=r.c, b=0.0, rms_factor=G)
    assert r.measures.J1 == r.value


def _brute(objective, car, limits=None):
    """Least objective over a log-c x b grid, then a fine grid about its best point (feasible only)."""
    def best_on(cs, bs):
        best = (math.inf, None, None)
        for c in cs:
            for b in bs:
                if limits and any(quarter_car_measure(m, **car, c=c, b=b, rms_factor=G) > lim for m, lim in limits.items()):
                    continue
                best = min(best, (quarter_car_measure(objective, **car, c=c, b=b, rms_factor=G), c, b))
        return best
    v, c0, b0 = best_on(np.geomspace(50, 1e5, 90), np.concatenate([[0.0], np.geomspace(1, 5000, 90)]))
    fine = best_on(np.linspace(0.9 * c0, 1.1 * c0, 31), np.linspace(max(0.85 * b0 - 1, 0), 1.15 * b0 + 1, 31))
    return min((v, c0, b0), fine)


@pytest.mark.parametrize("objective, k2", [("J1", 120e3), ("J1", 20e3), ("J3", 60e3), ("J1w", 120e3)])
def test_s2_optimum_beats_a_brute_force_grid(objective, k2):
    car = {**SW, "k2": k2}
    r = optimise("S2", **car, objective=objective, road=ROAD)
    brute, _, _ = _brute(objective, car)
    assert r.value <= brute * (1 + 1e-9)
    assert r.value == pytest.approx(brute, rel=1e-4)
    assert r.value == pytest.approx(quarter_car_measure(objective, **car, c=r.c, b=r.b, rms_factor=G), rel=1e-15)
    s1 = optimise("S1", **car, objective=objective, road=ROAD)
    assert r.value <= s1.value * (1 + 1e-12)  # S2 with b = 0 is S1


def test_s1_travel_limit_binds_where_the_closed_form_says():
    # J5^2 = (m1 + m2)/(2c) (2 pi)^2 V kappa: J5 <= L  <=>  c >= (m1 + m2) G^2 / (2 L^2). With L below
    # J5 at the comfort optimum the limit binds: the optimum is that c.
    car = {**SW, "k2": 20e3}
    free = optimise("S1", **car, objective="J1", road=ROAD)
    limit = 0.8 * free.measures.J5
    r = optimise("S1", **car, objective="J1", road=ROAD, constraints={"J5": limit})
    assert r.c == pytest.approx((35.0 + 250.0) * G**2 / (2 * limit**2), rel=1e-6)
    assert r.measures.J5 <= limit * (1 + 1e-7)
    assert r.value > free.value


def test_s2_constrained_comfort_beats_the_feasible_grid():
    car = {**SW, "k2": 120e3}
    free = optimise("S2", **car, objective="J1", road=ROAD)
    least_j3 = optimise("S2", **car, objective="J3", road=ROAD).value
    limits = {"J3": (least_j3 + free.measures.J3) / 2, "J5": 1.05 * free.measures.J5}
    r = optimise("S2", **car, objective="J1", road=ROAD, constraints=limits)
    assert r.measures.J3 <= limits["J3"] * (1 + 1e-7) and r.measures.J5 <= limits["J5"] * (1 + 1e-7)
    brute, _, _ = _brute("J1", car, limits)
    assert r.value <= brute * (1 + 1e-7)
    assert r.value >= free.value * (1 - 1e-12)
    assert r.constraints == limits


def test_unreachable_limit_names_it():
    with pytest.raises(InerterLabError, match="J3") as info:
        optimise("S2", **SW, k2=120e3, objective="J1", road=ROAD, constraints={"J3": 100.0})
    assert info.value.field == "j3_max"
    assert "--" not in str(info.value)


@pytest.mark.parametrize("kwargs, field", [
    ({"objective": "J7"}, "objective"),
    ({"objective": "J", "constraints": {"J3": 500.0}}, "objective"),
    ({"objective": "J1", "constraints": {"J3": -1.0}}, "j3_max"),
    ({"objective": "J1", "constraints": {"J2": 1.0}}, "constraints"),
    ({"objective": "J1", "c_max": -5.0}, "c_max"),
])
def test_bad_objectives_and_limits(kwargs, field):
    with pytest.raises(InerterLabError) as info:
        optimise("S2", **kwargs)
    assert info.value.field == field


def test_objective_j_keeps_its_meaning_and_reports_its_value():
    r = optimise("S2", k2=80e3)
    assert r.objective == "J" and r.value == r.J and r.road is None and r.measures is None
    d = r.to_dict()
    assert {"c", "b", "J", "f_peak_hz", "evaluations", "elapsed_s", "objective", "value"} <= set(d)
    ride = optimise("S2", k2=80e3, objective="J1").to_dict()
    assert ride["road"] == ROAD.to_dict() and ride["measures"]["J1"] == ride["value"]


def test_every_reported_measure_is_achieved_by_the_reported_parameters():
    for objective in ("J1", "J1w", "J3", "J5"):
        r = optimise("S2", **SW, k2=50e3, objective=objective, road=Road.from_class("C", 20.0))
        again = quarter_car_measures(**SW, k2=50e3, c=r.c, b=r.b, road=Road.from_class("C", 20.0))
        assert r.measures == again
        assert r.value == again.value(objective)
