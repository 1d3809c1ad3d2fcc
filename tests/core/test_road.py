"""ISO 8608 roads in Smith & Wang's convention: class values, kappa, validation."""

import math

import pytest

from core.errors import InerterLabError
from core.road.spectrum import ISO8608_GD, N0, ROAD_PARAMS, Road, kappa_of_class, road_from


def test_class_means_are_iso8608s_and_quadruple_class_by_class():
    assert ISO8608_GD["A"] == pytest.approx(16e-6)
    assert ISO8608_GD["H"] == pytest.approx(262144e-6)
    values = list(ISO8608_GD.values())
    assert list(ISO8608_GD) == list("ABCDEFGH")
    assert all(b == pytest.approx(4 * a) for a, b in zip(values, values[1:]))
    assert N0 == 0.1


def test_kappa_is_half_the_one_sided_psd_times_n0_squared():
    # Psi(n) = kappa n^-2 two-sided; Gd(n) = Gd(n0) (n/n0)^-2 one-sided: Gd = 2 Psi at every n.
    for name, gd in ISO8608_GD.items():
        kappa = kappa_of_class(name)
        for n in (0.011, 0.1, 1.0, 2.83):
            assert 2 * kappa * n**-2 == pytest.approx(gd * (n / N0) ** -2, rel=1e-14)
    assert kappa_of_class("A") == pytest.approx(8e-8)
    assert kappa_of_class("c") == pytest.approx(1.28e-6)  # lower case accepted


def test_road_from_class_round_trips_and_reports_gd():
    road = Road.from_class("D", 20.0)
    assert road.road_class == "D" and road.speed == 20.0
    assert road.gd_n0 == pytest.approx(ISO8608_GD["D"])
    assert Road.from_dict(road.to_dict()) == road
    assert road.to_dict() == {"kappa": road.kappa, "speed": 20.0, "road": "D"}
    assert road.rms_factor == pytest.approx(2 * math.pi * math.sqrt(20.0 * road.kappa))
    assert road.velocity_psd == pytest.approx(road.rms_factor**2)


def test_default_road_is_smith_and_wangs():
    road = Road()
    assert (road.kappa, road.speed, road.road_class) == (5e-7, 25.0, None)
    assert road_from() == road
    assert road_from("B", speed=10.0) == Road.from_class("B", 10.0)


@pytest.mark.parametrize("make, field", [
    (lambda: Road.from_class("Z"), "road"),
    (lambda: kappa_of_class(""), "road"),
    (lambda: Road(0.0, 25.0), "kappa"),
    (lambda: Road(-1e-7, 25.0), "kappa"),
    (lambda: Road(5e-7, 0.0), "speed"),
    (lambda: Road(5e-7, -3.0), "speed"),
    (lambda: Road(math.nan, 25.0), "kappa"),
    (lambda: Road(1e-6, 25.0, "C"), "kappa"),
    (lambda: road_from("C", kappa=1e-6), "kappa"),
])
def test_bad_roads_name_their_field(make, field):
    with pytest.raises(InerterLabError) as info:
        make()
    assert info.value.field == field
    assert "--" not in str(info.value)  # the engine never names a CLI flag


def test_param_table_drives_validation():
    assert set(ROAD_PARAMS) == {"road", "kappa", "speed"}
    assert ROAD_PARAMS["road"].choices == tuple("ABCDEFGH")
    assert ROAD_PARAMS["speed"].default == 25.0 and ROAD_PARAMS["kappa"].default == 5e-7
