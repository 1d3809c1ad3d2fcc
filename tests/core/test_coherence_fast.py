"""The coherent tracks' fast closed form (``core.car.variance.highpassed_variances``) against the route
it replaced, written here with scipy's general solvers: the car with every Lorentzian's first-order
filter put in front of it as states of one larger system (up to 62 states), its Lyapunov,
cross-Gramian and e^{A tau} taken whole. And ``expm_coupled`` against scipy's expm of the whole
block matrix, where a car pole and a filter's corner coincide (the case a Sylvester solve cannot take).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import expm, solve_continuous_lyapunov, solve_sylvester

from core.car import car_from_dict, car_measures, example_full_car
from core.car.linear import StateSpace, car_system, weighted
from core.car.model import StrutSpec
from core.car.variance import expm_coupled, highpassed_variances, scaled_schur
from core.catalogue.structures import Strut
from core.road.coherence import lorentzians
from core.road.spectrum import Road

SYM = (np.array([1.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, 1.0]))
ANTI = (np.array([1.0, -1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0, -1.0]))


def _car(track_rear=1.5, separation=1.5, rear_strut=None):
    data = example_full_car().to_dict()
    data["tracks"] = "isotropic"
    data["body"]["track_rear"] = track_rear
    data["coherence"] = {"separation": separation}
    car = car_from_dict(data)
    if rear_strut is not None:
        car = dataclasses.replace(car, rear=dataclasses.replace(car.rear, strut=rear_strut))
    return car


def _filtered_big(system: StateSpace, columns) -> tuple[StateSpace, int]:
    """The car with a first-order filter per column in front of it, one state now and one tau later:
    column j is its own road, ``(front, rear, kind, omega)`` with kind ``none``, ``low`` 1 / (1 + s / w)
    or ``high`` (s / w) / (1 + s / w). Inputs: the columns' roads now, then tau later."""
    a, b, c, d = system.a, system.b, system.c, system.d
    n, count = a.shape[0], len(columns)
    filtered = [j for j, col in enumerate(columns) if col[2] != "none"]
    nz = 2 * len(filtered)
    mix = np.zeros((b.shape[1], 2 * count))  # car inputs = mix (c_z z + d_z v)
    az, bz, cz, dz = np.zeros((nz, nz)), np.zeros((nz, 2 * count)), np.zeros((2 * count, nz)), np.eye(2 * count)
    for j, (front, rear, _, _) in enumerate(columns):
        mix[:, j], mix[:, count + j] = front, rear
    for i, j in enumerate(filtered):
        kind, omega = columns[j][2], columns[j][3]
        for state, inp in ((2 * i, j), (2 * i + 1, count + j)):
            az[state, state], bz[state, inp] = -omega, omega  # z' = omega (v - z): z is the low-pass
            cz[inp, state] = 1.0 if kind == "low" else -1.0  # the high-pass: v - z
            dz[inp, inp] = 0.0 if kind == "low" else 1.0
    big = StateSpace(np.block([[a, b @ mix @ cz], [np.zeros((nz, n)), az]]), np.vstack([b @ mix @ dz, bz]),
                     np.hstack([c, d @ mix @ cz]), d @ mix @ dz, tuple(f"road_{k}" for k in range(2 * count)),
                     system.outputs)
    return big, count


def _big_route(system: StateSpace, columns, weights, tau, static_zero=("seat_acc_w",)) -> np.ndarray:
    """sum_j weight_j Var_j per unit Phi: the delayed closed form (docs/car.md, steps 1-4) on the big
    system with scipy's general Lyapunov, Sylvester and expm, each column an independent road."""
    big, count = _filtered_big(system, columns)
    scale = np.sqrt(np.abs(weights))
    front = np.vstack([np.diag(scale), np.zeros((count, count))])
    rear = np.vstack([np.zeros((count, count)), np.diag(scale)])
    a, c = big.a, big.c
    bf, br = np.linalg.solve(a, big.b @ front), np.linalg.solve(a, big.b @ rear)
    static_f = big.d @ front - c @ bf
    static_f[[big.outputs.index(name) for name in static_zero]] = 0.0
    sign = np.sign(weights)
    p_direct = solve_continuous_lyapunov(a, -(bf * sign) @ bf.T - (br * sign) @ br.T)
    cross = solve_sylvester(a, a.T, -(bf * sign) @ br.T)
    shift = expm(a * tau)
    p = p_direct + shift @ cross + (shift @ cross).T
    window = c @ np.linalg.solve(a, (shift - np.eye(a.shape[0])) @ bf)
    return (np.einsum("ij,jk,ik->i", c, p, c) + 2.0 * np.sum(sign * static_f * window, axis=1)
            + tau * np.sum(sign * static_f**2, axis=1))


def _isotropic_columns(car, speed):
    """The route's columns and weights for the isotropic road:
    1/2 [V_sym + sum r_k V_sym(low k) + sum r_k V_anti(high k)]."""
    fit = lorentzians(car.tracks, car.coherence_params)
    omega = 2 * np.pi * speed * fit.corners
    columns, weights = [(*SYM, "none", 0.0)], [0.5]
    for r, w in zip(fit.weights, omega):
        columns += [(*SYM, "low", w), (*ANTI, "high", w)]
        weights += [r / 2, r / 2]
    return columns, np.array(weights)


@pytest.mark.parametrize("track_rear, separation, speed", [
    (1.5, 1.5, 25.0), (1.4, 1.45, 12.0), (1.3, 0.3, 3.0), (1.5, 20.0, 60.0), (1.6, 300.0, 8.0), (1.5, 1e4, 2.0)])
def test_the_measures_are_the_big_systems(track_rear, separation, speed):
    car, road = _car(track_rear, separation), Road(5e-7, speed)
    system = weighted(car_system(car), "seat_acc", "seat_acc_w")
    columns, weights = _isotropic_columns(car, speed)
    want = road.velocity_psd * _big_route(system, columns, weights, car.delay(speed))
    got = car_measures(car, road)
    rms = dict(zip(system.outputs, np.sqrt(want)))
    for out in system.outputs:
        name = out.replace("tyre_load_", "tyre_load.").replace("travel_", "travel.")
        assert got.value(name) == pytest.approx(rms[out], rel=1e-9), out


def test_each_corner_alone_in_either_form_is_the_big_systems():
    # one high-passed column a call, corners from far below the car's modes (taken in the
    # quasi-static-free state) to far above (taken in the car's): both forms of the closed form
    car = _car(track_rear=1.4)
    system = weighted(car_system(car), "seat_acc", "seat_acc_w")
    scaled, schur = scaled_schur(system)
    tau = car.delay(20.0)
    modes = np.median(np.abs(schur[2]))
    for omega in (1e-4, 0.03, 1.0, 0.5 * modes, 2.0 * modes, 300.0, 3e4):
        for column in (SYM, ANTI):
            got = highpassed_variances(scaled, SYM, [column], np.array([omega]), np.array([[1.0]]), tau, 1.0,
                                       ("seat_acc_w",), schur=schur)
            want = (_big_route(system, [(*SYM, "none", 0.0)], np.array([1.0]), tau)
                    + _big_route(system, [(*column, "high", omega)], np.array([1.0]), tau))
            # (the roll under SYM alone is exactly zero: both are its rounding, ~1e-13 of the heave's)
            assert got == pytest.approx(want, rel=1e-9, abs=1e-11 * want.max()), omega


def test_a_corner_on_a_car_pole_stays_exact():
    # the rear strut s(b,c) (its inerter and damper in series) gives the car a real pole; put the
    # isotropic road's Lorentzian corner nearest to it exactly there (by the speed): (A + omega) is
    # singular for that corner
    strut = StrutSpec(Strut.parse("s(b,c)"), (200.0, 1500.0))
    car = _car(rear_strut=strut)
    system = weighted(car_system(car), "seat_acc", "seat_acc_w")
    poles = np.linalg.eigvals(system.a)
    real = poles[np.abs(poles.imag) < 1e-9].real
    pole = real[np.argmin(np.abs(real + 1500.0 / 200.0))]
    assert -20.0 < pole < -5.0  # the strut's, moved by the car (-9.36)
    fit = lorentzians(car.tracks, car.coherence_params)
    k = int(np.argmin(np.abs(np.log(2 * np.pi * fit.corners / -pole))))
    speed = -pole / (2 * np.pi * fit.corners[k])  # omega_k = 2 pi V n_k = -pole
    columns, weights = _isotropic_columns(car, speed)
    want = Road(5e-7, speed).velocity_psd * _big_route(system, columns, weights, car.delay(speed))
    got = car_measures(car, Road(5e-7, speed))
    rms = dict(zip(system.outputs, np.sqrt(want)))
    assert got.uncomputable == ()
    for out in ("heave_acc", "pitch_acc", "roll_acc", "seat_acc_w", "travel_rear_left", "tyre_load_rear_right"):
        name = out.replace("tyre_load_", "tyre_load.").replace("travel_", "travel.")
        assert got.value(name) == pytest.approx(rms[out], rel=1e-9), out


def test_the_coupled_exponential_is_scipys_where_a_pole_meets_a_corner():
    rng = np.random.default_rng(7)
    a = np.diag([-2.0, -30.0, -0.5]) + np.triu(rng.standard_normal((3, 3)), 1) * 5
    w = rng.standard_normal((3, 4))
    z = np.array([-2.0, -30.0, -0.5 - 1e-13, -400.0])  # on A's poles (the Sylvester form singular), and apart
    for tau in (0.1, 1.0):
        m = np.block([[a * tau, w * tau], [np.zeros((4, 3)), np.diag(z * tau)]])
        want = expm(m)
        got_e, got_f = expm_coupled(a * tau, w * tau, z * tau)
        assert np.abs(got_e - want[:3, :3]).max() <= 1e-13 * np.abs(want[:3, :3]).max()
        assert np.abs(got_f - want[:3, 3:]).max() <= 1e-13 * np.abs(want[:3, 3:]).max()
    # the diagonal pole on A's: the window integral is tau e^{-p tau} W there, not (e^A - e^z) / 0
    got_e, got_f = expm_coupled(np.array([[-2.0]]), np.array([[1.0]]), np.array([-2.0]))
    assert got_f[0, 0] == pytest.approx(math.exp(-2.0), rel=1e-14)
