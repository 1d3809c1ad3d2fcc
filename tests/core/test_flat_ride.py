"""The flat-ride demonstration's cars (core.car.flat_ride): the springs give the stated ride frequencies,
and the rear faster than the front pitches less over a bump than the swap (Olley's rule)."""

import math

import numpy as np
import pytest

from core.car import example_half_car
from core.car.flat_ride import flat_ride_pair, ride_spring
from core.car.runs import simulate_car
from core.errors import InerterLabError
from core.road.profiles import RoadTest


def test_the_ride_spring_in_series_with_the_tyre_gives_the_frequency():
    k2 = ride_spring(600.0, 190e3, 1.1)
    rate = 1.0 / (1.0 / k2 + 1.0 / 190e3)  # two springs in series
    assert math.sqrt(rate / 600.0) / (2 * math.pi) == pytest.approx(1.1, rel=1e-12)


def test_the_pair_swaps_the_frequencies_and_keeps_the_body():
    car = example_half_car()
    pair = flat_ride_pair(car, 1.0, 1.3, 0.3)
    m_front, m_rear = car.mass * car.lr / car.wheelbase, car.mass * car.lf / car.wheelbase

    def hz(axle, sprung):
        rate = axle.k2 * axle.tyre / (axle.k2 + axle.tyre)
        return math.sqrt(rate / sprung) / (2 * math.pi), axle.strut.values[0] / (2 * math.sqrt(rate * sprung))

    assert hz(pair.flat.front, m_front) == pytest.approx((1.0, 0.3))
    assert hz(pair.flat.rear, m_rear) == pytest.approx((1.3, 0.3))
    assert hz(pair.swapped.front, m_front) == pytest.approx((1.3, 0.3))
    assert hz(pair.swapped.rear, m_rear) == pytest.approx((1.0, 0.3))
    assert pair.flat.mass == car.mass and pair.flat.pitch_inertia == car.pitch_inertia


@pytest.mark.parametrize("speed, height, length", [(10.0, 0.05, 2.0), (20.0, 0.05, 2.0), (15.0, 0.03, 0.5)])
def test_the_flat_ride_pitches_less_than_the_swap(speed, height, length):
    pair = flat_ride_pair(example_half_car())
    test = RoadTest(road="bump", height=height, length=length, speed=speed, duration=4.0)
    pitch = [np.abs(simulate_car(c, test, linear=True).run.outputs["pitch"]).max() for c in (pair.flat, pair.swapped)]
    assert pitch[0] < 0.9 * pitch[1]


@pytest.mark.parametrize("args, field", [((1.2, 1.0), "frequency"), ((0.0, 1.0), "frequency"),
                                         ((1.0, 1.2, 0.0), "damping_ratio"), ((1.0, 40.0), "frequency")])
def test_bad_demonstrations_name_the_field(args, field):
    with pytest.raises(InerterLabError) as err:
        flat_ride_pair(example_half_car(), *args)
    assert err.value.field == field
