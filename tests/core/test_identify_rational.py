"""The passive rational model (core/identify/rational.py): known devices in, their Y out, always positive real."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from core.errors import InerterLabError
from core.identify import FrequencyResponse, identify, measure_frequency_response
from core.identify.fit import response_error_pct
from core.identify.rational import fit_rational
from core.recording import recording_from_arrays
from core.synthesis.admittance import Admittance
from core.synthesis.pr import pr_test
from core.synthesis.realise import realise

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

B, K, C = 25.0, 1e5, 200.0  # a spring in series with an inerter and its damping: k -- (b || c)


def _compliant(s):
    return 1 / (s / K + 1 / (B * s + C))


def _table(y_of_s, f, coherence=None):
    """An exact FRF of F/X = s Y at ``f`` [Hz], as a table gives one."""
    s = 2j * math.pi * f
    z = s * y_of_s(s)
    coh = np.ones_like(f) if coherence is None else coherence
    return FrequencyResponse(f, z, z, coh, np.full_like(f, np.nan), np.ones(f.size, bool), 1, "table")


def _random_motion(y_of_s, fs=500.0, n=40_000, sigma_x=1e-6, sigma_f=1.0, seed=4):
    """Random motion over 0.5-30 Hz through the device Y (F = s Y X bin by bin, exact), with noise."""
    rng = np.random.default_rng(seed)
    spectrum = np.fft.rfft(rng.normal(size=n))
    f = np.fft.rfftfreq(n, 1 / fs)
    spectrum[(f < 0.5) | (f > 30)] = 0
    spectrum[1:] /= 1 + f[1:]
    x = np.fft.irfft(spectrum, n) * 1e-2
    s = 2j * math.pi * f[1:]
    force = np.fft.irfft(np.fft.rfft(x) * np.r_[0, s * y_of_s(s)], n)
    return recording_from_arrays(np.arange(n) / fs, x + rng.normal(0, sigma_x, n), force + rng.normal(0, sigma_f, n))


def _y(fit, s):
    return Admittance(fit.num, fit.den)(s)


def test_exact_data_give_the_device_back():
    f = np.geomspace(0.5, 40, 60)
    fit = fit_rational(_table(_compliant, f), order=2, bootstrap=0)
    # Y = k (b s + c) / (b s^2 + c s + k), normalised: the closed form's coefficients.
    assert fit.num == pytest.approx([K * C / B, K], rel=1e-6, abs=1e-6)
    assert fit.den == pytest.approx([K / B, C / B, 1.0], rel=1e-6)
    assert fit.fit_error_pct < 1e-4
    assert sorted(p.imag for p in fit.poles) == pytest.approx(sorted(np.roots([B, C, K]).imag), rel=1e-6)


def test_the_inerters_proportional_term_is_fitted():
    # b || c || (k -- c2): Y = b s + c + k c2 / (c2 s + k), improper by one.
    b, c, k, c2 = 30.0, 150.0, 4e4, 900.0
    f = np.geomspace(0.5, 40, 50)
    fit = fit_rational(_table(lambda s: b * s + c + k * c2 / (c2 * s + k), f), order=1, bootstrap=0)
    assert fit.params == pytest.approx({"b": b, "c": c}, rel=1e-6)
    assert len(fit.num) == len(fit.den) + 1
    assert fit.poles[0].real == pytest.approx(-k / c2, rel=1e-6)


def test_a_noisy_compliant_device_within_tolerance_and_order_chosen():
    rec = _random_motion(_compliant)
    frf = measure_frequency_response([rec], resolution=0.25)
    fit = fit_rational(frf)
    assert fit.order == 2
    f = frf.f[frf.excited]
    s = 2j * math.pi * f
    rel = np.abs(_y(fit, s) - _compliant(s)) / np.abs(_compliant(s))
    # Over the excited band: median 1 %, everywhere within 5 % (measured 0.3 % and 2 %).
    assert np.median(rel) < 0.01 and np.max(rel) < 0.05
    assert pr_test(Admittance(fit.num, fit.den)).positive_real
    strut = realise(Admittance(fit.num, fit.den)).strut
    assert np.max(np.abs(strut.admittance_at(s) - _y(fit, s)) / np.abs(_y(fit, s))) < 1e-6
    # The bootstrap over the Welch segments: a spread of the right size for the poles.
    assert fit.uncertainty["replicates"] >= 15
    true_poles = np.sort_complex(np.roots([B, C, K]))
    spread = np.array(fit.uncertainty["poles_im"])
    assert np.all(spread > 0)
    assert np.all(np.abs(np.sort_complex(np.array(fit.poles)).imag - true_poles.imag) < 5 * spread + 0.01 * abs(true_poles))


def test_a_noisy_inerter_damper_is_order_0_with_b_and_c():
    b, c = 28.5, 600.0
    rec = _random_motion(lambda s: b * s + c, sigma_f=5.0)
    fit = fit_rational(measure_frequency_response([rec]))
    assert fit.order == 0
    assert fit.params == pytest.approx({"b": b, "c": c}, rel=0.02)
    assert fit.stderr["b"] > 0 and abs(fit.params["b"] - b) < 5 * fit.stderr["b"] + 1e-3 * b


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_always_positive_real_even_for_active_data(seed, order):
    rng = np.random.default_rng(seed)
    f = np.geomspace(0.5, 40, 80)
    s = 2j * math.pi * f
    # A device with negative damping in its middle (no passive Y fits it exactly), noise on top.
    y = 20 * s + 50 - 400 * s / (s * s + 2 * s * 30 + 30**2 * (1 + seed)) + rng.normal(0, 30, f.size) * (1 + 1j)
    fit = fit_rational(_table(lambda _: y, f, rng.uniform(0.6, 1.0, f.size)), order=order, bootstrap=3)
    assert pr_test(Admittance(fit.num, fit.den)).positive_real
    assert all(p.real < 0 for p in fit.poles)
    w = np.logspace(-3, 4, 4000)
    assert np.min(Admittance(fit.num, fit.den)(1j * w).real) >= -1e-9 * np.max(np.abs(y))


def test_the_error_is_the_tables_error_formula():
    rec = _random_motion(_compliant)
    frf = measure_frequency_response([rec], resolution=0.25)
    fit = fit_rational(frf, order=2, bootstrap=0)
    assert fit.fit_error_pct == pytest.approx(response_error_pct(fit.num, fit.den, frf), rel=1e-6)


def test_table_path_equals_time_path(tmp_path):
    rec = _random_motion(_compliant)
    path = tmp_path / "rec.csv"
    path.write_text("t [s],x [m],F [N]\n" + "\n".join(f"{t:.17g},{x:.17g},{f:.17g}" for t, x, f in
                                                       zip(rec.t, rec.x, rec.force)) + "\n")
    time_path = identify([path], model="rational", resolution=0.25)
    frf = time_path.frf
    e = frf.excited
    table = tmp_path / "table.csv"
    table.write_text("f [Hz],re [N/m],im [N/m],coherence\n" + "\n".join(
        f"{f:.17g},{h.real:.17g},{h.imag:.17g},{c:.17g}" for f, h, c in zip(frf.f[e], frf.h1[e], frf.coherence[e])))
    from_table = identify([table], model="rational")
    assert from_table.best.order == time_path.best.order == 2
    assert from_table.best.num == pytest.approx(time_path.best.num, rel=1e-6)
    assert from_table.best.den == pytest.approx(time_path.best.den, rel=1e-6)
    # The table has no averages: its uncertainty is a wild bootstrap of the residuals, of the same order.
    ratio = np.array(from_table.best.uncertainty["den"][:2]) / np.array(time_path.best.uncertainty["den"][:2])
    assert np.all((ratio[:2] > 0.1) & (ratio[:2] < 10))


def test_bad_orders_are_named():
    f = np.geomspace(1, 20, 5)
    frf = _table(_compliant, f)
    with pytest.raises(InerterLabError, match="more than 5 frequencies") as err:
        fit_rational(frf, order=4)
    assert err.value.field == "order"
    with pytest.raises(InerterLabError, match="0 to 7"):
        fit_rational(frf, order=9)
    with pytest.raises(InerterLabError, match="belongs to the rational model"):
        identify([EXAMPLES / "broadband" / "friction.csv"], model="friction", order=2)


def test_cli_rational_contract(cli):
    out = cli("identify", EXAMPLES / "broadband" / "friction.csv", "--model", "rational", "--json").json()
    assert list(out)[:11] == ["model", "num", "den", "positive_real", "band_hz", "fit_error_pct", "params",
                              "uncertainty", "strut", "frf", "models"]
    assert out["model"] == "rational" and out["positive_real"] is True and out["order"] == 0
    # Order 0 is b || c: the friction example's b = 28.5 kg within 3 % (its Coulomb friction adds to c).
    assert out["params"]["b"] == pytest.approx(28.5, rel=0.03)
    assert out["num"] == pytest.approx([out["params"]["c"], out["params"]["b"]]) and out["den"] == [1.0]
    assert out["uncertainty"]["replicates"] >= 15 and out["uncertainty"]["stderr"]["b"] > 0
    assert {b["element"] for b in out["strut"]["branches"]} == {"inerter", "damper"}
    two = cli("identify", EXAMPLES / "broadband" / "backlash.csv", "--order", "2", "--json").json()
    assert two["model"] == "rational" and two["order"] == 2 and len(two["den"]) == 3
    run = cli("identify", EXAMPLES / "broadband" / "friction.csv", "--order", "2", "--auto")
    assert run.code == 2 and "not both" in run.err
