"""The one quarter-car frame and its inverse (core.quarter_car.frame)."""

from __future__ import annotations

import numpy as np
import pytest

from core.catalogue.build import strut_network
from core.catalogue.structures import Strut
from core.network import Branch, Network
from core.quarter_car.frame import car_of, quarter_car_network
from core.quarter_car.model import QuarterCar, network

# Fig. 8b of the paper, read off the figure: branch, element, nodes.
FIG_8B = [("A", "spring", (2, 3)), ("B", "damper", (2, 3)), ("C", "mass", (0, 3)), ("D", "mass", (0, 2)),
          ("E", "spring", (1, 2)), ("F", "source", (0, 1)), ("G", "inerter", (2, 3))]


def test_s2_is_the_papers_fig_8b():
    net = network("S2", QuarterCar(30.0, 350.0, 230e3, 50e3, 9019.0, 214.2))
    assert [(b.name, b.element, tuple(b.nodes)) for b in net.branches] == FIG_8B
    assert net.output == 3


@pytest.mark.parametrize("seed", range(5))
def test_car_of_inverts_the_builder(seed):
    rng = np.random.default_rng(seed)
    car = dict(zip(("m1", "m2", "k1", "k2"), rng.uniform(1, 1e5, 4)))
    strut = [Branch("B", "damper", (2, 4), 1e3, "c"), Branch("G", "inerter", (4, 3), 50.0, "b")]
    assert car_of(quarter_car_network(car, strut, "x")) == pytest.approx(car)


def test_a_catalogue_strut_reads_back_its_car():
    car = {"m1": 40.0, "m2": 300.0, "k1": 2e5, "k2": 3e4}
    net = strut_network(Strut.parse("s(b,c)"), {"b": 100.0, "c": 2e3}, car)
    assert car_of(net) == car


def test_car_of_refuses_a_network_that_names_a_car_parameter_twice_or_not_at_all():
    car = {"m1": 40.0, "m2": 300.0, "k1": 2e5, "k2": 3e4}
    twice = quarter_car_network(car, [Branch("H", "spring", (2, 3), 1e3, "k2")], "twice")
    assert car_of(twice) is None
    missing = Network(tuple(b for b in quarter_car_network(car, [], "m").branches if b.symbol != "m1")
                      + (Branch("D", "mass", (0, 2), 40.0, "mw"),), output=3)
    assert car_of(missing) is None
