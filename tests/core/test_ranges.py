"""Never a wrong number silently: every parameter table states a finite physical range and refuses
values outside it with the range in its message; inside it, at its ends and between, the band peak
and the optimum are either right (checked against an independent evaluation) or refused.

The reference DMF is the quarter car's equations of motion solved at each frequency in 50-digit
arithmetic (mpmath), never the expanded polynomials the engine uses:
x2/x0 = k1 Z / ((m1 s^2 + k1)(m2 s^2 + Z) + Z m2 s^2) with Z = k2 + c s + b s^2 (Fig. 8).
A reported J must be the DMF at the reported frequency (it is attained) and no smaller than the
DMF anywhere on a grid of the band (it is the maximum); ``unbounded`` only for a network without
damping, or one whose DMF at the reported frequency is beyond 1e8 (a mode no damper reaches).
"""

from __future__ import annotations

import math
import os
import warnings

import mpmath as mp
import numpy as np
import pytest
from hypothesis import HealthCheck, event, example, given, settings
from hypothesis import strategies as st

from core.devices.registry import DEVICES
from core.errors import InerterLabError
from core.network.polynomials import transfer_error_bounds
from core.optimise.paper import optimise
from core.params import Param
from core.quarter_car.model import VEHICLE_PARAMS, network, QuarterCar, quarter_car_polynomials
from core.rational.response import BAND_PARAMS, REPORTED_RTOL, band_peak
from core.road.spectrum import ROAD_PARAMS
from core.road.profiles import ROAD_TEST_PARAMS

PROPERTY = settings(max_examples=int(os.environ.get("INERTERLAB_PROPERTY_EXAMPLES", "60")), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

TABLES = {
    "vehicle": VEHICLE_PARAMS,
    "band": BAND_PARAMS,
    "road": ROAD_PARAMS,
    "road test": ROAD_TEST_PARAMS,
    **{f"device {device.id}": {p.name: p for p in device.params} for device in DEVICES.values()},
}
NUMBERS = [(table, p) for table, params in TABLES.items() for p in params.values() if not p.is_choice]

CAR = ("m1", "m2", "k1", "k2", "c", "b")
mp.mp.dps = 50


# ------------------------------------------------------------------------- every table, every number

@pytest.mark.parametrize("table, param", NUMBERS, ids=[f"{t}.{p.name}" for t, p in NUMBERS])
def test_every_number_has_a_finite_physical_range_refused_outside_with_the_range_named(table, param: Param):
    assert math.isfinite(param.maximum) and param.maximum > param.minimum
    assert param.check(param.maximum) == param.maximum
    inside_low = param.minimum if not param.positive else param.minimum + max(abs(param.minimum), 1e-300) * 1e-9
    assert param.check(inside_low) >= param.minimum
    if param.slider:
        assert param.minimum <= param.slider[0] and param.slider[1] <= param.maximum, "a slider beyond the range"
    for outside in (param.maximum * (1 + 1e-9) + 1e-300, param.minimum - max(abs(param.minimum), 1.0),
                    *([param.minimum] if param.positive else [])):
        with pytest.raises(InerterLabError) as refused:
            param.check(outside)
        assert param.range_text in str(refused.value) and refused.value.field == param.name


def test_the_issue_example_is_refused_with_the_range(cli):
    run = cli("optimize", "--layout", "S2", "--k2", "1e30", "--json")
    assert run.code == 2 and run.out == ""
    assert "k2" in run.err and "<= 1e+07" in run.err and "(--k2)" in run.err and "Traceback" not in run.err


@pytest.mark.parametrize("command", ["dmf", "peak", "optimize"])
def test_a_band_beyond_its_table_range_is_refused_by_every_command_that_takes_one(cli, command):
    top = BAND_PARAMS["fmax"].maximum
    run = cli(command, "--fmax", f"{top * 1.5:g}")
    assert run.code == 2 and run.out == "" and "(--fmax)" in run.err and BAND_PARAMS["fmax"].range_text in run.err
    assert f"{top:g}" in run.err
    assert cli(command, "--fmax", f"{top:g}", *(["--n", "5"] if command == "dmf" else [])).code == 0
    with pytest.raises(InerterLabError) as refused:
        band_peak(np.array([1.0]), np.array([1.0, 1.0]), 0.0, top * 1.5)
    assert refused.value.field == "fmax"


# ------------------------------------------------------------------------- the reference

def reference_dmfs(car: dict):
    """``f_hz -> |x2/x0|`` from the equations of motion in 50 digits, the car's numbers converted once."""
    m1, m2, k1, k2, c, b = (mp.mpf(car[k]) for k in CAR)
    two_pi_j = 2j * mp.pi

    def dmf(f_hz: float) -> mp.mpf:
        s = two_pi_j * mp.mpf(f_hz)
        s2 = s**2
        z = k2 + c * s + b * s2
        return abs(k1 * z / ((m1 * s2 + k1) * (m2 * s2 + z) + z * m2 * s2))

    return dmf


def reference_dmf(car: dict, f_hz: float) -> mp.mpf:
    """|x2/x0| at ``f_hz`` from the equations of motion in 50 digits."""
    return reference_dmfs(car)(f_hz)


def reference_grid_max(car: dict, fmin: float, fmax: float, n: int = 400) -> float:
    """The largest reference DMF on a grid (linear and geometric) of the band: a lower bound of J."""
    f = np.unique(np.concatenate((np.linspace(fmin, fmax, n), np.geomspace(max(fmin, fmax * 1e-5), fmax, n))))
    dmf = reference_dmfs(car)
    return max(float(dmf(x)) for x in f)


def check_peak(car: dict, J: float, f_peak: float, fmin: float, fmax: float, unbounded: bool) -> None:
    """The reported peak is right, or an explicit unbounded verdict that is true."""
    event("unbounded" if unbounded else "a number, checked")
    at = float(reference_dmf(car, f_peak))
    if unbounded:
        assert car["c"] == 0 or at > 1e8, f"unbounded reported, but the DMF there is {at:g}"
        return
    assert math.isfinite(J) and fmin <= f_peak <= fmax
    assert J == pytest.approx(at, rel=10 * REPORTED_RTOL), "J is not the DMF at its own frequency"
    lower = reference_grid_max(car, fmin, fmax)
    assert J >= lower * (1 - 10 * REPORTED_RTOL), f"the DMF reaches {lower:g} in the band, J says {J:g}"


# ------------------------------------------------------------------------- values at the range ends

def ends(name: str) -> st.SearchStrategy[float]:
    """The parameter's range ends, its default, and log-uniform values between (0 where allowed)."""
    p = VEHICLE_PARAMS[name]
    low = p.minimum * (1 + 1e-9) if p.positive else p.minimum
    inner_low = low if low > 0 else 1e-3
    inner = st.floats(math.log10(inner_low), math.log10(p.maximum)).map(lambda e: 10.0**e)
    return st.one_of(st.sampled_from([low, p.maximum, float(p.default)]), inner)


cars = st.fixed_dictionaries({name: ends(name) for name in CAR})
bands = st.sampled_from([(0.0, 50.0), (0.0, 1e4), (1e-3, 0.5), (10.0, 20.0), (0.0, BAND_PARAMS["fmax"].maximum)])


def peak_or_refusal(car: dict, fmin: float, fmax: float, via_network: bool = False):
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            if via_network:
                net = network("S2", QuarterCar(**car))
                num, den = net.transfer_polynomials()
                return band_peak(num, den, fmin, fmax, coef_error=transfer_error_bounds(net))
            num, den = quarter_car_polynomials(*(car[k] for k in CAR))
            return band_peak(num, den, fmin, fmax)
    except InerterLabError as exc:
        assert str(exc).strip()
        event("refused")
        return None


@pytest.mark.slow  # seconds on this machine: in the whole suite, not the quick part (README)
@PROPERTY
@given(cars, bands)
@example({"m1": 0.1, "m2": 1.0, "k1": 1e8, "k2": 5e4, "c": 0.0159, "b": 1e5}, (0.0, 50.0))  # gave J = 1.001, not 44.6
@example({"m1": 0.1, "m2": 1e5, "k1": 100.0, "k2": 5e4, "c": 0.0482, "b": 0.0}, (0.0, 50.0))  # 4.9e7, not 1.6e10
@example({"m1": 30.0, "m2": 1e5, "k1": 100.0, "k2": 1e7, "c": 0.992, "b": 0.0}, (0.0, 50.0))  # 5.9e7, not 3.2e13
def test_the_band_peak_at_any_values_in_range_is_right_or_refused(car, band):
    peak = peak_or_refusal(car, *band)
    if peak is not None:
        check_peak(car, peak.J, peak.f_peak_hz, *band, peak.unbounded)


@settings(PROPERTY, max_examples=max(10, PROPERTY.max_examples // 3))
@given(cars)
@example({"m1": 30.0, "m2": 1.000000001, "k1": 100.0000001, "k2": 5e4, "c": 1e6, "b": 0.0})  # J off by 1.6e-5
def test_the_network_path_is_right_or_refused_too(car):
    peak = peak_or_refusal(car, 0.0, 50.0, via_network=True)
    if peak is not None:
        check_peak(car, peak.J, peak.f_peak_hz, 0.0, 50.0, peak.unbounded)


@pytest.mark.slow  # seconds on this machine: in the whole suite, not the quick part (README)
@settings(PROPERTY, max_examples=max(10, PROPERTY.max_examples // 3))
@given(st.fixed_dictionaries({name: ends(name) for name in ("m1", "m2", "k1", "k2")}), st.sampled_from(["S1", "S2"]))
@example({"m1": 30.0, "m2": 350.0, "k1": 200e3, "k2": 1e7}, "S2")  # the issue's rigid suspension, at the range end
def test_an_optimum_at_any_car_in_range_is_right_at_its_values_or_refused(vehicle, layout):
    try:
        result = optimise(layout, **vehicle)
    except InerterLabError as exc:
        assert str(exc).strip()
        event("refused")
        return
    car = {**vehicle, "c": result.c, "b": result.b}
    assert result.f_peak_hz, "an optimum without a peak frequency"
    check_peak(car, result.J, result.f_peak_hz[0], 0.0, 50.0, unbounded=False)
