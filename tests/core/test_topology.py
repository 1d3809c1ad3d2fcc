"""Node-branch matrices of S1 and S2 against the paper's Eq. (1) and Eq. (13), as printed."""

import numpy as np

from core.quarter_car.model import QuarterCar, network
from core.network.topology import incidence

EQ1 = [[0, 0, 1, 1, 0, 1],
       [0, 0, 0, 0, 1, 1],
       [1, 1, 0, 1, 1, 0],
       [1, 1, 1, 0, 0, 0]]
EQ13 = [[0, 0, 1, 1, 0, 1, 0],
        [0, 0, 0, 0, 1, 1, 0],
        [1, 1, 0, 1, 1, 0, 1],
        [1, 1, 1, 0, 0, 0, 1]]


def test_s1_matrix_is_eq1():
    topo = incidence(network("S1", QuarterCar()))
    assert topo.nodes == (0, 1, 2, 3)
    assert [b["name"] for b in topo.branches] == list("ABCDEF")
    np.testing.assert_array_equal(topo.matrix, EQ1)


def test_s2_matrix_is_eq13():
    topo = incidence(network("S2", QuarterCar(b=100.0)))
    assert [b["name"] for b in topo.branches] == list("ABCDEFG")
    assert [b["element"] for b in topo.branches] == [
        "spring", "damper", "mass", "mass", "spring", "source", "inerter"]
    assert [b["symbol"] for b in topo.branches] == ["k2", "c", "m2", "m1", "k1", "x0", "m_i"]
    np.testing.assert_array_equal(topo.matrix, EQ13)


def test_masses_mark_row_zero_and_the_inerter_does_not():
    topo = incidence(network("S2", QuarterCar(b=100.0)))
    grounded = topo.grounded_columns()
    assert {"C", "D"} <= set(grounded) and "G" not in grounded
    # Every column has exactly two marks: a branch has two terminals.
    assert (topo.matrix.sum(axis=0) == 2).all()
