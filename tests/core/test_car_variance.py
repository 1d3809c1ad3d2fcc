"""The fast path of ``core.car.variance`` (one gees Schur form, one stacked solve, balanced Pade-13
e^{A tau}) against the same closed form written with scipy's general solvers, and its e^A against
scipy's."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.linalg import expm, solve_continuous_lyapunov, solve_sylvester

from core.car import load_car
from core.car.linear import car_system, weighted
from core.car.measures import track_inputs
from core.car.variance import delayed_variances, expm_balanced

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _cars():
    half, full = load_car(EXAMPLES / "half_car.json"), load_car(EXAMPLES / "full_car.json")
    return {"half": half, "full_independent": full, "full_identical": dataclasses.replace(full, tracks="identical")}


def _general(system, front, rear, tau):
    """Steps 2-4 of the module docstring with scipy's general solvers (no Schur form shared, scipy's
    expm, a solve a use), per unit intensity, for outputs of finite variance."""
    a, c = system.a, system.c
    bf, br = np.linalg.solve(a, system.b @ front), np.linalg.solve(a, system.b @ rear)
    static_f = system.d @ front - c @ bf
    static_f[list(system.outputs).index("seat_acc_w")] = 0.0  # Wk has no DC gain
    p_direct = solve_continuous_lyapunov(a, -(bf @ bf.T + br @ br.T))
    cross = solve_sylvester(a, a.T, -(bf @ br.T))
    shift = expm(a * tau)
    p = p_direct + shift @ cross + (shift @ cross).T
    window = c @ np.linalg.solve(a, (shift - np.eye(a.shape[0])) @ bf)
    return (np.einsum("ij,jk,ik->i", c, p, c) + 2.0 * np.sum(static_f * window, axis=1)
            + tau * np.sum(static_f**2, axis=1))


@pytest.mark.parametrize("name", ["half", "full_independent", "full_identical"])
@pytest.mark.parametrize("speed", [3.0, 25.0, 60.0])
def test_the_fast_path_is_the_general_closed_form(name, speed):
    car = _cars()[name]
    system = weighted(car_system(car), "seat_acc", "seat_acc_w")
    front, rear = track_inputs(car)
    tau = car.delay(speed)
    fast = delayed_variances(system, front, rear, tau, 2.5, ("seat_acc_w",))
    general = 2.5 * _general(system, front, rear, tau)
    body = max(fast[system.outputs.index("heave_acc")], 1.0)
    for out, f, g in zip(system.outputs, fast, general):
        assert math.isfinite(f), out
        if name == "full_identical" and out == "roll_acc":
            assert f == pytest.approx(0.0, abs=1e-12 * body)  # exactly zero: rounding of the body's variance
        else:
            assert f == pytest.approx(g, rel=1e-9), out


@pytest.mark.parametrize("name", ["half", "full_independent"])
@pytest.mark.parametrize("tau", [0.0, 1e-4, 0.108, 2.0])
def test_the_balanced_expm_is_scipys(name, tau):
    a = weighted(car_system(_cars()[name]), "seat_acc", "seat_acc_w").a * tau
    want = expm(a)
    assert np.abs(expm_balanced(a) - want).max() <= 1e-12 * max(np.abs(want).max(), 1.0)


def test_the_balanced_expm_of_known_generators():
    # a rotation and a Jordan block: e^{[[0, w], [-w, 0]] t} and e^{[[l, 1], [0, l]]}
    w = 7.0
    rot = expm_balanced(np.array([[0.0, w], [-w, 0.0]]))
    assert rot == pytest.approx(np.array([[math.cos(w), math.sin(w)], [-math.sin(w), math.cos(w)]]), abs=1e-13)
    lam = -3.0
    jordan = expm_balanced(np.array([[lam, 1e4], [0.0, lam]]))
    assert jordan == pytest.approx(math.exp(lam) * np.array([[1.0, 1e4], [0.0, 1.0]]), rel=1e-13)
