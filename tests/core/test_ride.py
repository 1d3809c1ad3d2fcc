"""Ride measures: closed forms for S1, quadrature of |H|^2 for S2 and networks, ISO 2631-1 Wk."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from core.errors import InerterLabError
from core.network import Branch, Network
from core.presets import load_preset
from core.quarter_car.model import QuarterCar, network
from core.ride import (
    MEASURES, RideMeasures, h2_norm_squared, quarter_car_measure, quarter_car_measures,
    quarter_car_ride_polynomials, ride_measures, ride_polynomials, ride_response, wk_weighting,
)
from core.road.spectrum import Road

SW = {"m1": 35.0, "m2": 250.0, "k1": 150e3}  # Smith & Wang's vehicle
ROAD = Road(5e-7, 25.0)
EDGES = (0.0, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 1000.0, np.inf)


def _quadrature_rms(polys, output, road, weight=None):
    """RMS by adaptive quadrature of the road-velocity PSD through |H|^2 (two-sided: 2 x 0..inf)."""
    num, den = (p[::-1] for p in polys.displacement_transfer(output))  # ascending: highest power first for np.polyval

    def g(f):
        s = 2j * np.pi * f
        h = np.polyval(num, s) / np.polyval(den, s) / s  # over road velocity
        if weight is not None:
            h *= weight(f)
        return abs(h) ** 2

    total = sum(quad(g, a, b, limit=400, epsabs=0, epsrel=1e-11)[0] for a, b in zip(EDGES, EDGES[1:]))
    return math.sqrt(road.velocity_psd * 2 * total)


@pytest.mark.parametrize("k2, c", [(20e3, 872.0), (20e3, 3000.0), (80e3, 1500.0), (150e3, 400.0)])
def test_s1_matches_smith_and_wangs_closed_forms(k2, c):
    m1, m2, k1 = SW["m1"], SW["m2"], SW["k1"]
    m = quarter_car_measures(m1, m2, k1, k2, c, 0.0, ROAD)
    scale = (2 * math.pi) ** 2 * ROAD.speed * ROAD.kappa
    assert m.J1**2 == pytest.approx((k1 * c**2 + (m1 + m2) * k2**2) / (2 * c * m2**2) * scale, rel=1e-12)
    assert m.J5**2 == pytest.approx((m1 + m2) / (2 * c) * scale, rel=1e-12)
    assert not m.unbounded


@pytest.mark.parametrize("car", [
    dict(m1=30, m2=350, k1=230e3, k2=50e3, c=9019, b=214.2),
    dict(m1=35, m2=250, k1=150e3, k2=20e3, c=1200, b=50),
    dict(m1=60, m2=600, k1=300e3, k2=120e3, c=400, b=900),
])
def test_s2_measures_match_quadrature(car):
    m = quarter_car_measures(**car, road=ROAD)
    polys = quarter_car_ride_polynomials(**car)
    assert m.J1 == pytest.approx(_quadrature_rms(polys, "body_acc", ROAD), rel=1e-8)
    assert m.J1w == pytest.approx(_quadrature_rms(polys, "body_acc", ROAD, wk_weighting), rel=1e-8)
    assert m.J3 == pytest.approx(_quadrature_rms(polys, "tyre_load", ROAD), rel=1e-8)
    assert m.J5 == pytest.approx(_quadrature_rms(polys, "travel", ROAD), rel=1e-8)
    assert m.J3_rel == pytest.approx(m.J3 / ((car["m1"] + car["m2"]) * 9.80665))


def test_series_inerter_damper_network_matches_quadrature():
    net = load_preset("series_inerter_damper").network
    m = ride_measures(net, ROAD)
    polys = ride_polynomials(net)
    for name, output, weight in (("J1", "body_acc", None), ("J1w", "body_acc", wk_weighting),
                                 ("J3", "tyre_load", None), ("J5", "travel", None)):
        assert m.value(name) == pytest.approx(_quadrature_rms(polys, output, ROAD, weight), rel=1e-8), name
    # Independent of the polynomials: the nodal solve at a few frequencies.
    f = np.array([0.7, 1.3, 4.0, 11.0])
    body = ride_response(net, f).values["body"]
    assert body == pytest.approx(net.solve(2j * np.pi * f), rel=1e-10)


def test_network_of_s1_and_s2_equals_the_fast_path():
    for layout, car in (("S1", QuarterCar(c=3000.0)), ("S2", QuarterCar(c=9019.0, b=214.2))):
        fast = quarter_car_measures(car.m1, car.m2, car.k1, car.k2, car.c, car.b, ROAD)
        slow = ride_measures(network(layout, car), ROAD)
        for name in (*MEASURES, "J3_rel"):
            assert slow.value(name) == pytest.approx(fast.value(name), rel=1e-10)
        assert slow.static_load == pytest.approx(fast.static_load)


def test_measures_scale_with_the_square_root_of_speed_times_kappa():
    a = quarter_car_measures(**SW, k2=20e3, c=1000.0, b=30.0, road=Road(5e-7, 25.0))
    b = quarter_car_measures(**SW, k2=20e3, c=1000.0, b=30.0, road=Road(2e-6, 100.0))
    for name in MEASURES:
        assert b.value(name) == pytest.approx(4 * a.value(name), rel=1e-12)


@pytest.mark.parametrize("f, table", [(0.5, 0.418), (1.0, 0.482), (2.0, 0.531), (4.0, 0.967),
                                      (6.3, 1.054), (16.0, 0.769), (31.5, 0.405)])
def test_wk_matches_iso_2631_table(f, table):
    assert wk_weighting(f) == pytest.approx(table, abs=6e-4)


def test_transfer_functions_on_a_grid():
    car = dict(m1=30, m2=350, k1=230e3, k2=50e3, c=9019, b=214.2)
    f = np.array([1e-4, 1.0, 10.0])
    resp = ride_response(quarter_car_ride_polynomials(**car), f)
    s = 2j * np.pi * f
    body, wheel = resp.values["body"], resp.values["wheel"]
    assert resp.values["body_acc"] == pytest.approx(s**2 * body)
    assert resp.values["travel"] == pytest.approx(body - wheel)
    assert resp.values["tyre_load"] == pytest.approx(car["k1"] * (wheel - 1.0))
    assert abs(body[0]) == pytest.approx(1.0, rel=1e-6)  # DMF(0) = 1
    d = resp.to_dict()
    assert set(d) == {"f_hz", "body", "wheel", "body_acc", "travel", "tyre_load"}
    assert d["body"]["magnitude"] == pytest.approx(np.abs(body).tolist())


def test_undamped_design_is_unbounded_not_a_number():
    m = quarter_car_measures(**SW, k2=20e3, c=0.0, b=100.0, road=ROAD)
    assert m.unbounded and set(m.unbounded_measures) == set(MEASURES)
    assert all(math.isinf(m.value(n)) for n in MEASURES)
    assert math.isinf(quarter_car_measure("J1", **SW, k2=20e3, c=0.0, b=0.0, rms_factor=1.0))
    slow = ride_measures(network("S1", QuarterCar(c=0.0)), ROAD)
    assert slow.unbounded


def test_h2_norm_small_cases():
    # Ascending coefficients (p[k] of s**k).
    assert h2_norm_squared([1.0], [2.0, 1.0]) == pytest.approx(1 / 4)  # 1/(s+2): 1/(2*2)
    assert h2_norm_squared([0.0, 3.0], [5.0, 2.0, 1.0]) == pytest.approx(9 / 4)  # b^2/(2 a1)
    assert h2_norm_squared([1.0], [-1.0, 1.0]) == math.inf  # unstable
    assert h2_norm_squared([0.0, 1.0], [1.0, 0.0, 1.0]) == math.inf  # undamped
    assert h2_norm_squared([1.0, 1.0], [1.0, 1.0]) == math.inf  # not strictly proper
    assert h2_norm_squared([0.0], [1.0, 1.0]) == 0.0


def test_round_trip_to_dict():
    m = quarter_car_measures(**SW, k2=20e3, c=1000.0, b=30.0, road=Road.from_class("C", 20.0))
    assert RideMeasures.from_dict(m.to_dict()) == m
    d = m.to_dict()
    assert {"J1", "J1w", "J3", "J3_rel", "J5", "kappa", "speed", "road", "unbounded"} <= set(d)
    assert d["road"] == "C"


def _net(branches, output=3):
    return Network(tuple(branches), output)


def test_networks_without_a_tyre_spring_or_body_mass_are_refused():
    base = [Branch("A", "spring", (2, 3), 20e3), Branch("B", "damper", (2, 3), 1e3),
            Branch("C", "mass", (0, 3), 250.0), Branch("D", "mass", (0, 2), 35.0),
            Branch("F", "source", (0, 1))]
    tyre_damper = _net([*base, Branch("E", "damper", (1, 2), 150e3)])
    with pytest.raises(InerterLabError, match="tyre spring") as info:
        ride_measures(tyre_damper, ROAD)
    assert info.value.field == "network"
    two = _net([*base, Branch("E", "spring", (1, 2), 150e3), Branch("H", "damper", (1, 2), 10.0)])
    with pytest.raises(InerterLabError, match="tyre spring"):
        ride_measures(two, ROAD)
    no_body = _net([Branch("A", "spring", (2, 3), 20e3), Branch("B", "damper", (2, 3), 1e3),
                    Branch("D", "mass", (0, 2), 35.0), Branch("E", "spring", (1, 2), 150e3),
                    Branch("F", "source", (0, 1))])
    with pytest.raises(InerterLabError, match="body mass"):
        ride_measures(no_body, ROAD)
    tyre_to_body = _net([Branch("E", "spring", (1, 3), 150e3), Branch("C", "mass", (0, 3), 250.0),
                         Branch("F", "source", (0, 1))])
    with pytest.raises(InerterLabError, match="wheel"):
        ride_measures(tyre_to_body, ROAD)


def test_quarter_car_values_are_checked():
    with pytest.raises(InerterLabError) as info:
        quarter_car_measures(-1.0, 250.0, 150e3, 20e3, 1e3, 0.0, ROAD)
    assert info.value.field == "m1"
    with pytest.raises(InerterLabError) as info:
        quarter_car_measure("J9", 35, 250, 150e3, 20e3, 1e3, 0.0, 1.0)
    assert info.value.field == "objective"
