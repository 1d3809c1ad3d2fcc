"""optimize-car (issue 19): front and rear struts together, against a brute-force grid."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from core.car import car_from_dict, car_measures
from core.car.optimise import optimise_car
from core.errors import InerterLabError
from core.road.spectrum import Road

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
S1_S1 = {"car": "half", "body": {"mass": 1150, "pitch_inertia": 1850, "lf": 1.2, "lr": 1.5},
         "front": {"unsprung": 40, "tyre": 190000, "k2": 30000, "strut": "c", "values": {"c": 3000}},
         "rear": {"unsprung": 35, "tyre": 190000, "k2": 25000, "strut": "c", "values": {"c": 3000}},
         "seat": {"x": 0.3}}


def test_two_dampers_against_a_grid():
    car = car_from_dict(S1_S1)
    road = Road()
    result = optimise_car(car, "seat_acc_w", road=road, starts=2)
    grid = np.geomspace(300.0, 6000.0, 31)
    best = min(car_measures(car.with_axles(
        dataclasses.replace(car.front, strut=dataclasses.replace(car.front.strut, values=(cf,))),
        dataclasses.replace(car.rear, strut=dataclasses.replace(car.rear.strut, values=(cr,)))), road).seat_acc_w
        for cf in grid for cr in grid)
    assert result.feasible and result.value <= best * (1 + 1e-6) and result.value < result.start_value
    # what is reported is the reported car's exact measure
    assert result.value == car_measures(result.car, road).seat_acc_w


def test_limits_hold_and_bind():
    car = car_from_dict(S1_S1)
    free = optimise_car(car, "seat_acc_w", starts=1)
    limit = 0.9 * max(free.measures.travel.values())
    limited = optimise_car(car, "seat_acc_w", {"travel": limit}, starts=1)
    assert limited.feasible and max(limited.measures.travel.values()) <= limit * (1 + 1e-6)
    assert limited.value > free.value  # the limit costs comfort


def test_optimize_car_cli(cli):
    doc = cli("optimize-car", "--car", EXAMPLES / "half_car.json", "--objective", "pitch_acc",
              "--limit", "tyre_load=900", "--starts", "1", "--json").json()
    assert set(doc) == {"car", "objective", "value", "start_value", "feasible", "limits", "measures",
                        "evaluations", "elapsed_s"}
    assert doc["objective"] == "pitch_acc" and doc["value"] == doc["measures"]["pitch_acc"]
    assert doc["value"] <= doc["start_value"] and max(doc["measures"]["tyre_load"].values()) <= 900 * (1 + 1e-6)
    assert car_from_dict(doc["car"]).front.strut.id == "p(b,c)"  # the car file, values optimised
    for args, words in ((["--objective", "comfort"], "unknown car measure"),
                        (["--limit", "travel"], "MEASURE=VALUE"), (["--limit", "travel=-1"], "> 0")):
        run = cli("optimize-car", "--car", EXAMPLES / "half_car.json", *args, "--json")
        assert run.code == 2 and words in run.err, run.err


def test_a_split_car_optimised_is_its_axles_tuned_alone():
    # With Iy = m lf lr the front corner is a quarter car: the catalogue's J3 optimum of its strut alone
    # is the car optimiser's front tyre load optimum.
    from core.car.optimise import axles_alone
    data = json.loads(json.dumps(S1_S1))
    data["front"].update(strut="s(b,c)", values={"b": 200.0, "c": 3000.0})
    car = car_from_dict(data)
    car = dataclasses.replace(car, pitch_inertia=car.mass * car.lf * car.lr)
    alone = axles_alone(car, "tyre_load.front")
    both = optimise_car(car, "tyre_load.front", starts=4)
    assert alone.quarter_measure == "J3"
    assert both.value == pytest.approx(alone.value, rel=1e-4)
    assert alone.value < car_measures(car, Road()).tyre_load["front"]


def test_axles_alone_in_the_cli(cli):
    doc = cli("optimize-car", "--car", EXAMPLES / "half_car.json", "--starts", "0", "--axles-alone", "--json").json()
    alone = doc["axles_alone"]
    assert alone["quarter_measure"] == "J1w" and alone["front"]["strut"] == "p(b,c)"
    assert alone["value"] == alone["measures"]["seat_acc_w"]


@pytest.mark.parametrize("starts", [-1, 65, 180283, 2.5, True])
def test_a_count_of_starts_past_the_range_is_refused_not_run_for_ever(starts):
    # the CLI fuzz found --starts 180283 running for minutes: each start is a whole constrained search
    with pytest.raises(InerterLabError, match="starts must be a whole number from 0 to 64") as err:
        optimise_car(car_from_dict(json.loads((EXAMPLES / "half_car.json").read_text())), "seat_acc_w", starts=starts)
    assert err.value.field == "starts"
