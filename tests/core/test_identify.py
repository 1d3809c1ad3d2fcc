"""Identification of a real device (issue 21): FRF, physical models, the table path, the CLI contract.

References are independent of the code under test: closed-form admittances, scipy's lsim, forces
computed tone by tone from the exact dynamic stiffness, the generating parameters of the example
files (scripts/make_examples.py) and today's `fit` (core.fitting) on the paper's recordings.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from core.errors import InerterLabError
from core.fitting import fit_least_squares
from core.identify import (
    admittance,
    confidence_radius,
    dynamic_stiffness,
    fit_frequency_response,
    fit_time_domain,
    identify,
    measure_frequency_response,
    read_frf_table,
    strut_of,
)
from core.identify.models import series_spring_response
from core.recording import read_recording, recording_from_arrays

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def _make_examples():
    spec = importlib.util.spec_from_file_location("make_examples", ROOT / "scripts" / "make_examples.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


GEN = _make_examples()


def _tones_recording(z, fs=500.0, duration=40.0, sigma_x=0.0, sigma_f=0.0, seed=3, on_bins=False):
    """x(t) a random-phase multisine over 0.5-30 Hz, F tone by tone from the dynamic stiffness z(s)."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, 1.0 / fs)
    if on_bins:
        f = np.arange(1, 31) / duration * 20  # whole periods in the record
    else:
        f = np.sort(rng.uniform(0.5, 30.0, 300))
    phasor = 1e-3 / (1 + f) * np.exp(1j * rng.uniform(0, 2 * math.pi, f.size))
    x = np.zeros(t.size)
    force = np.zeros(t.size)
    for fi, ph in zip(f, phasor):
        e = ph * np.exp(2j * math.pi * fi * t)
        x += e.imag
        force += (z(2j * math.pi * fi) * e).imag
    return recording_from_arrays(t, x + rng.normal(0, sigma_x, t.size), force + rng.normal(0, sigma_f, t.size))


# ------------------------------------------------------------------------------------------ the models


@pytest.mark.parametrize("name, params, closed", [
    ("inerter", {"b": 20.0}, lambda s: 20.0 * s),
    ("inerter-spring", {"b": 20.0, "k": 3e4}, lambda s: 1 / (1 / (20.0 * s) + s / 3e4)),
    ("inerter-spring-damper", {"b": 20.0, "k": 3e4, "c": 150.0}, lambda s: 1 / (s / 3e4 + 1 / (20.0 * s + 150.0))),
    ("inerter-damper", {"b": 20.0, "c": 150.0}, lambda s: 20.0 * s + 150.0),
    ("friction", {"b": 20.0, "c": 150.0, "f_c": 9.0}, lambda s: 20.0 * s + 150.0),
])
def test_admittance_is_the_series_parallel_closed_form(name, params, closed):
    num, den = admittance(name, params)
    s = 2j * math.pi * np.array([0.3, 2.0, 7.0, 40.0])
    y = np.polyval(num[::-1], s) / np.polyval(den[::-1], s)
    assert y == pytest.approx(closed(s), rel=1e-12)
    assert dynamic_stiffness(name, params, s.imag / (2 * math.pi)) == pytest.approx(s * closed(s), rel=1e-12)


def test_the_issue_form_of_the_series_spring():
    num, den = admittance("inerter-spring", {"b": 2.0, "k": 5.0})
    assert num == [0.0, 10.0] and den == [5.0, 0.0, 2.0]  # Y = b k s / (b s^2 + k)


def test_struts_are_the_catalogues():
    assert strut_of("inerter", {"b": 3.0})["id"] == "b"
    strut = strut_of("inerter-spring", {"b": 3.0, "k": 7.0})
    assert strut["id"] == "s(b,k)"
    assert {br["element"]: br["value"] for br in strut["branches"]} == {"inerter": 3.0, "spring": 7.0}
    assert strut_of("friction", {"b": 3.0, "c": 2.0, "f_c": 1.0})["id"] == "p(b,c)"
    assert strut_of("inerter-spring-damper", {"b": 3.0, "k": 7.0, "c": 2.0})["id"] == "s(k,p(b,c))"


@pytest.mark.parametrize("omega_n, gamma", [(40.0, 0.0), (40.0, 8.0), (40.0, 120.0)])
def test_series_spring_integration_equals_lsim(omega_n, gamma):
    dt = 1e-3
    t = np.arange(4000) * dt
    x = np.sin(5 * t) + 0.2 * np.sin(33 * t + 1)
    w2 = omega_n**2
    _, ref, _ = signal.lsim(signal.lti([w2, w2 * gamma, 0], [1, gamma, w2]), x - x[0], t, interp=True)
    assert np.max(np.abs(series_spring_response(x, dt, omega_n, gamma) - ref)) < 1e-10 * np.max(np.abs(ref))


# ------------------------------------------------------------------------------------ frequency response


def test_welch_h1_h2_coherence_of_a_known_device():
    b, k, c = 25.0, 1e5, 200.0
    z = lambda s: 1 / (1 / k + 1 / (b * s * s + c * s))  # noqa: E731
    # Random motion band-limited to 0.5-30 Hz; F = Z X bin by bin (exact for the periodic record).
    rng = np.random.default_rng(4)
    fs, n = 500.0, 40_000
    spectrum = np.fft.rfft(rng.normal(size=n))
    f = np.fft.rfftfreq(n, 1 / fs)
    spectrum[(f < 0.5) | (f > 30)] = 0
    spectrum[1:] /= 1 + f[1:]
    x = np.fft.irfft(spectrum, n) * 1e-2
    force = np.fft.irfft(np.fft.rfft(x) * np.r_[0, z(2j * math.pi * f[1:])], n)
    rec = recording_from_arrays(np.arange(n) / fs, x + rng.normal(0, 1e-6, n), force + rng.normal(0, 1.0, n))
    frf = measure_frequency_response([rec], resolution=0.25)
    assert frf.method == "welch"
    lo, hi = frf.band
    assert 0.25 <= lo <= 1.0 and 29.0 <= hi <= 31.5
    good = frf.excited & (frf.coherence > 0.95) & (frf.f > 1) & (frf.f < 29)
    true = z(2j * math.pi * frf.f[good])
    error = np.abs(frf.h1[good] - true)
    # Median 2 % over the excited band; the 95 % confidence region holds the truth at >= 85 % of the
    # bins (the band's formula checked: overlapping segments make it a little optimistic).
    assert np.median(error / np.abs(true)) < 0.02
    assert np.mean(error <= frf.radius[good]) >= 0.85
    assert np.median(np.abs(frf.h2[good] / frf.h1[good] - 1)) < 0.01


def test_welch_is_scipys_welch_and_csd():
    rng = np.random.default_rng(7)
    n, fs = 20_000, 400.0
    x = signal.lfilter([1.0], [1.0, -0.9], rng.normal(size=n))
    force = signal.lfilter([2.0, 1.0], [1.0, -0.5], x) + rng.normal(size=n)
    frf = measure_frequency_response([recording_from_arrays(np.arange(n) / fs, x, force)], resolution=2.0)
    opts = {"fs": fs, "nperseg": 200, "window": "hann", "detrend": "constant"}
    f, gxx = signal.welch(x, **opts)
    _, gff = signal.welch(force, **opts)
    _, gxf = signal.csd(x, force, **opts)
    keep = (f > 0) & (f < fs / 2)
    lookup = np.searchsorted(frf.f, f[keep])
    assert frf.f[lookup] == pytest.approx(f[keep])
    assert frf.h1[lookup] == pytest.approx(gxf[keep] / gxx[keep], rel=1e-9)
    assert frf.h2[lookup] == pytest.approx(gff[keep] / np.conj(gxf[keep]), rel=1e-9)
    assert frf.coherence[lookup] == pytest.approx(np.abs(gxf[keep]) ** 2 / (gxx[keep] * gff[keep]), rel=1e-9)


def test_multisine_over_whole_periods_is_read_without_leakage():
    z = lambda s: 12.0 * s * s + 90.0 * s  # noqa: E731
    rec = _tones_recording(z, duration=20.0, on_bins=True)
    frf = measure_frequency_response([rec])
    assert frf.method == "multisine" and frf.n_averages >= 4
    assert frf.h1 == pytest.approx(z(2j * math.pi * frf.f), rel=1e-9)


def test_confidence_radius_formula():
    # n_d = 11 averages, coherence 0.8: r/|H| = sqrt(2/20 F(0.95; 2, 20) * 0.25); F(0.95; 2, 20) = 3.4928.
    r = confidence_radius(np.array([2.0]), np.array([0.8]), 11)
    assert r[0] / 2.0 == pytest.approx(math.sqrt(0.1 * 3.4928 * 0.25), rel=1e-4)
    assert np.isnan(confidence_radius(np.array([2.0]), np.array([0.8]), 1)[0])


@pytest.mark.parametrize("level, dof", [(0.95, 2), (0.95, 20), (0.99, 62), (0.5, 7)])
def test_f_quantile_closed_form_is_scipys(level, dof):
    from scipy.stats import f as f_dist

    from core.identify.frf import f_quantile_2

    assert f_quantile_2(level, dof) == pytest.approx(f_dist.ppf(level, 2, dof), rel=1e-12)


# ---------------------------------------------------------------------------------- recordings to models


def test_compliant_example_is_identified():
    result = identify([EXAMPLES / "broadband" / "compliant.csv"])
    assert result.chosen == "inerter-spring-damper"
    # Tolerance 2 %: noise, the five-point derivatives and the filter's ends.
    assert result.best.params == pytest.approx(GEN.COMPLIANT, rel=0.02)


def test_friction_example_is_identified():
    result = identify([EXAMPLES / "broadband" / "friction.csv"])
    assert result.chosen == "friction"
    assert result.best.params == pytest.approx(GEN.FRICTION, rel=0.03)
    errors = {f.model: f.fit_error_pct for f in result.fits}
    assert errors["friction"] < 0.5 * errors["inerter-damper"]


def test_backlash_example_is_identified():
    result = identify([EXAMPLES / "broadband" / "backlash.csv"], model="backlash")
    # Looser: the contact's timing follows a noisy acceleration (docs/identify.md).
    assert result.best.params["gap"] == pytest.approx(GEN.BACKLASH["gap"], rel=0.15)
    assert result.best.params["b"] == pytest.approx(GEN.BACKLASH["b"], rel=0.2)
    others = fit_time_domain("inerter-damper", [read_recording(EXAMPLES / "broadband" / "backlash.csv")], result.frf.band)
    assert result.best.fit_error_pct < 0.7 * others.fit_error_pct


def test_paper_recordings_give_todays_inertance():
    for name, model, rel in (("paper_eq9_eq12.csv", "inerter-damper", 1e-4), ("rig_realistic.csv", "friction", 2e-3)):
        today = fit_least_squares(read_recording(EXAMPLES / name))
        result = identify([EXAMPLES / name], model=model)
        assert result.best.params["b"] == pytest.approx(today.inertance, rel=rel)
        frf = result.frf
        assert frf.method == "sine"


def test_table_path_equals_time_path(tmp_path):
    rec_path = EXAMPLES / "broadband" / "compliant.csv"
    # 0.25 Hz resolution: the resonance (half-power width 1.3 Hz) is resolved by the table.
    time_path = identify([rec_path], model="inerter-spring-damper", resolution=0.25)
    frf = time_path.frf
    e = frf.excited
    stiffness = tmp_path / "stiffness.csv"
    rows = "\n".join(f"{f:.17g},{h.real:.17g},{h.imag:.17g},{c:.17g}"
                     for f, h, c in zip(frf.f[e], frf.h1[e], frf.coherence[e]))
    stiffness.write_text("f [Hz],re [N/m],im [N/m],coherence\n" + rows + "\n")
    from_table = identify([stiffness])
    assert from_table.best.model == "inerter-spring-damper"
    # The same device by the other road: within 3 %.
    assert from_table.best.params == pytest.approx(time_path.best.params, rel=0.03)
    assert from_table.best.params == pytest.approx(GEN.COMPLIANT, rel=0.03)
    # The admittance in magnitude and phase [deg] is the same table.
    y = frf.h1[e] / (2j * math.pi * frf.f[e])
    polar = tmp_path / "admittance.csv"
    polar.write_text("freq [Hz];mag [N*s/m];phase [deg]\n" + "\n".join(
        f"{f:.17g};{abs(v):.17g};{math.degrees(np.angle(v)):.17g}" for f, v in zip(frf.f[e], y)) + "\n")
    assert read_frf_table(polar).h1 == pytest.approx(read_frf_table(stiffness).h1, rel=1e-9)


def test_linear_fit_of_a_table_recovers_an_exact_device():
    f = np.geomspace(0.5, 40, 60)
    params = {"b": 30.0, "k": 2e5, "c": 400.0}
    z = dynamic_stiffness("inerter-spring-damper", params, f)
    from core.identify import FrequencyResponse

    frf = FrequencyResponse(f, z, z, np.ones_like(f), np.full_like(f, np.nan), np.ones(f.size, bool), 1, "table")
    fit = fit_frequency_response("inerter-spring-damper", frf)
    assert fit.params == pytest.approx(params, rel=1e-4)
    assert fit.fit_error_pct < 1e-3


# ----------------------------------------------------------------------------------------- bad input


def _sine_rec(n=4000, fs=1000.0, f=5.0, force=None):
    t = np.arange(n) / fs
    x = 1e-3 * np.sin(2 * math.pi * f * t)
    return recording_from_arrays(t, x, 30 * (2 * math.pi * f) ** 2 * x if force is None else force(t, x))


def test_bad_recordings_are_named():
    rng = np.random.default_rng(0)
    t = np.arange(600) / 1000.0
    x = rng.normal(size=600) * 1e-3
    with pytest.raises(InerterLabError, match="too short to average"):
        measure_frequency_response([recording_from_arrays(t, x, 5 * x)], resolution=1.0)
    with pytest.raises(InerterLabError, match="clipped") as err:
        measure_frequency_response([_sine_rec(force=lambda t, x: np.clip(3e4 * x, -20, 20))])
    assert err.value.field == "force_col"
    with pytest.raises(InerterLabError, match="force is constant"):
        measure_frequency_response([_sine_rec(force=lambda t, x: np.full_like(x, 3.0))])
    with pytest.raises(InerterLabError, match="Nyquist"):
        measure_frequency_response([_sine_rec()], band=(1.0, 800.0))
    with pytest.raises(InerterLabError, match="no excitation in \\[100"):
        measure_frequency_response([_sine_rec()], band=(100.0, 200.0))
    with pytest.raises(InerterLabError, match="two or more frequencies"):
        identify([EXAMPLES / "paper_eq9_eq12.csv"], model="inerter-spring")
    with pytest.raises(InerterLabError, match="more than 1 frequencies"):
        identify([EXAMPLES / "paper_eq9_eq12.csv"], model="rational", order=1)


def test_one_sinusoid_gives_the_rational_model_of_order_0():
    # One line: Y = d + e s exactly through it, e the inertance of the inerter-damper's fit.
    rational = identify([EXAMPLES / "paper_eq9_eq12.csv"], model="rational").best
    physical = identify([EXAMPLES / "paper_eq9_eq12.csv"], model="inerter-damper").best
    assert rational.order == 0
    assert rational.params["b"] == pytest.approx(physical.params["b"], rel=1e-3)


def test_bad_tables_are_named(tmp_path):
    bad = tmp_path / "t.csv"
    bad.write_text("f [Hz],re [N/m],im [N/m]\n1,2,3\n3,2,3\n2,2,3\n")
    with pytest.raises(InerterLabError, match="not increasing"):
        read_frf_table(bad)
    bad.write_text("f [Hz],re [N/m],other\n1,2,3\n2,2,3\n3,2,3\n")
    with pytest.raises(InerterLabError, match="no im column"):
        read_frf_table(bad)
    bad.write_text("f [Hz],re,im\n1,2,3\n2,2,3\n3,2,3\n")
    with pytest.raises(InerterLabError, match="does not say") as err:
        read_frf_table(bad)
    assert err.value.field == "quantity"
    assert read_frf_table(bad, quantity="admittance").h1[0] == pytest.approx((2 + 3j) * 2j * math.pi)
    with pytest.raises(InerterLabError, match="nonlinear"):
        identify([bad], model="friction", quantity="stiffness")


# ------------------------------------------------------------------------------------------------ CLI


def test_cli_json_contract(cli):
    out = cli("identify", EXAMPLES / "broadband" / "friction.csv", "--model", "friction", "--json").json()
    assert list(out)[:11] == ["model", "num", "den", "positive_real", "band_hz", "fit_error_pct", "params",
                              "uncertainty", "strut", "frf", "models"]
    assert out["model"] == "friction" and out["positive_real"] is True
    assert out["num"] == pytest.approx([out["params"]["c"], out["params"]["b"]]) and out["den"] == [1.0]
    assert set(out["frf"]) >= {"f_hz", "re", "im", "coherence"}
    f = np.array(out["frf"]["f_hz"])
    y = np.array(out["frf"]["re"]) + 1j * np.array(out["frf"]["im"])
    # The measured admittance's imaginary part over w is about the inertance (friction adds to Re only).
    mid = (f > 3) & (f < 20)
    assert np.median(y[mid].imag / (2 * math.pi * f[mid])) == pytest.approx(out["params"]["b"], rel=0.05)
    assert out["strut"]["id"] == "p(b,c)"


def test_cli_errors_exit_2(cli, tmp_path):
    run = cli("identify", EXAMPLES / "paper_eq9_eq12.csv", "--order", "3")
    assert run.code == 2 and run.err.startswith("error: ") and "more than 1 frequencies" in run.err
    run = cli("identify", tmp_path / "missing.csv")
    assert run.code == 2 and "no such file" in run.err
