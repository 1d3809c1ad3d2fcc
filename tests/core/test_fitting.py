"""Identification from rig recordings: the paper's method (Eq. 7-12) and least squares (issue 5).

Round trips generate recordings from known b, c, f_c, k, offsets, noise and units, write them as CSV
text, read and fit them, and compare with the generating values. Tolerances are five standard errors
from the closed forms for white force noise of sigma over N samples of whole cycles:

    SE(b)   = sigma / (A_a sqrt(N/2))                   (xdd is orthogonal to xd, sgn xd and 1)
    SE(c)   = sigma / (A_v sqrt(N/2)) * sqrt(VIF)       VIF = 1 / (1 - 8/pi^2): xd and sgn(xd)
    SE(f_c) = sigma / sqrt(N) * sqrt(VIF)               correlate with rho = 2 sqrt(2) / pi
"""

from __future__ import annotations

import csv
import importlib.util
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from background.settings import MAX_UPLOAD_BYTES
from core.errors import InerterLabError
from core.fitting import (
    DELTA_NOTE,
    device_force,
    dynamic_mass,
    dynamic_mass_curve,
    fit_least_squares,
    fit_paper,
    fit_sine,
    fitted_curves,
    results_csv,
    split_by_frequency,
)
from core.recording import read_recording, recording_from_arrays
from core.serialize import dumps

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
VIF = 1.0 / (1.0 - 8.0 / math.pi**2)

# The paper's printed numbers, Eq. (9) and (12), t in ms, x in mm, F in N.
N1, N2, N3, N4 = 0.9152, 0.0999, -5.5103, 14.3425
FA, FPHI = -311.6868, -0.5505
PAPER_MI = 34.1249
# Closed forms of the least squares on the paper's signals: F/xdd = |M| e^{j phi} = b - j c / w.
PHI = (FPHI - N3) - 2 * math.pi
W = N2 * 1e3  # [rad/s]
B_PAPER = PAPER_MI * math.cos(PHI)
C_PAPER = -W * PAPER_MI * math.sin(PHI)


def csv_text(t, x, force, header=("t [s]", "x [m]", "F [N]"), scale=(1.0, 1.0, 1.0), sep=","):
    """A recording as CSV text, columns scaled into the header's units."""
    rows = [sep.join(header)]
    rows += [sep.join(f"{v:.10g}" for v in row)
             for row in zip(t * scale[0], x * scale[1], force * scale[2])]
    return "\n".join(rows) + "\n"


def sine_recording(b, c, f_c=0.0, k=0.0, f=4.0, amp=5e-3, x0=0.0, f0=0.0, sigma_f=0.0, sigma_x=0.0,
                   cycles=10, fs=2000.0, seed=0, t0=0.0):
    """One-frequency recording: arrays in SI from F = b xdd + c xd + f_c sgn(xd) + k x + F0 + noise."""
    rng = np.random.default_rng(seed)
    w = 2 * math.pi * f
    t = t0 + np.arange(int(round(cycles * fs / f))) / fs
    x = amp * np.sin(w * t + 0.3)
    v = amp * w * np.cos(w * t + 0.3)
    a = -amp * w * w * np.sin(w * t + 0.3)
    force = b * a + c * v + f_c * np.sign(v) + k * x + f0 + rng.normal(0, sigma_f, t.size)  # written out: the
    return t, x + x0 + rng.normal(0, sigma_x, t.size), force  # model under test is not its own reference


def se_closed_form(sigma, n, amp, w):
    return {
        "inertance": sigma / (amp * w * w * math.sqrt(n / 2)),
        "damping": sigma / (amp * w * math.sqrt(n / 2)) * math.sqrt(VIF),
        "friction": sigma / math.sqrt(n) * math.sqrt(VIF),
    }


# ------------------------------------------------------------------------------ the paper's signals


@pytest.fixture(scope="module")
def paper_result():
    return fit_least_squares(read_recording(EXAMPLES / "paper_eq9_eq12.csv"))


def test_paper_method_gives_the_printed_inertance(paper_result):
    paper = paper_result.paper
    assert paper.inertance == pytest.approx(PAPER_MI, rel=1e-5)
    assert round(paper.inertance, 2) == 34.12
    printed = paper.in_units("ms", "mm")
    assert printed["n1"] == pytest.approx(N1, rel=1e-6)
    assert printed["n2"] == pytest.approx(N2, rel=1e-6)
    assert printed["n3"] == pytest.approx(N3, abs=1e-6)
    assert printed["n4"] == pytest.approx(N4, rel=1e-6)
    assert paper.force_amplitude == pytest.approx(FA, rel=1e-6)
    assert paper.force_phase == pytest.approx(FPHI, abs=1e-6)
    # SI: n1 in m, n2 in rad/s, so that m_i = |F| / (n1 n2^2) is in kg.
    assert paper.n1 == pytest.approx(N1 * 1e-3, rel=1e-6)
    assert paper.n2 == pytest.approx(N2 * 1e3, rel=1e-6)


def test_least_squares_on_the_paper_signals_separates_damping(paper_result):
    assert B_PAPER == pytest.approx(8.357, abs=1e-3)  # the closed form itself
    assert C_PAPER == pytest.approx(3305.3, abs=0.1)
    assert paper_result.inertance == pytest.approx(B_PAPER, rel=1e-6)
    assert paper_result.damping == pytest.approx(C_PAPER, rel=1e-6)
    assert paper_result.friction == pytest.approx(0.0, abs=1e-3)
    assert paper_result.stiffness is None
    assert paper_result.r2 == pytest.approx(1.0, abs=1e-9)
    assert math.degrees(paper_result.phase_force_vs_acceleration) == pytest.approx(math.degrees(PHI), abs=1e-4)
    assert any("k is not reported" in w for w in paper_result.warnings)
    assert any("counted as inertance" in w for w in paper_result.warnings)


def test_paper_delta_are_mean_absolute_errors():
    """The noisy example was made with noise sized so that mean |e| equals the paper's Δ1, Δ2."""
    result = fit_least_squares(read_recording(EXAMPLES / "paper_eq9_eq12_noisy.csv"))
    paper = result.paper
    # Mean |e| of N = 6290 Gaussian samples scatters by sqrt(pi/2 - 1)/sqrt(N) = 0.95 %: 4 % is > 4 sigma.
    assert paper.in_units("ms", "mm")["delta1"] == pytest.approx(0.0358, rel=0.04)
    assert paper.delta2 == pytest.approx(41.5706, rel=0.04)
    assert paper.inertance == pytest.approx(PAPER_MI, rel=0.02)
    assert result.inertance == pytest.approx(B_PAPER, rel=0.05)
    assert result.damping == pytest.approx(C_PAPER, rel=0.03)
    assert "mean absolute" in paper.to_dict()["note"] and "mean absolute" in DELTA_NOTE


def test_paper_method_on_arrays_independent_of_the_time_origin():
    t, x, force = sine_recording(30.0, 0.0, f=10.0, t0=7.3)
    paper = fit_paper(recording_from_arrays(t, x, force))
    assert paper.inertance == pytest.approx(30.0, rel=1e-8)
    assert paper.phase_force_vs_acceleration == pytest.approx(0.0, abs=1e-8)
    assert -2 * math.pi < paper.n3 <= 0


# ------------------------------------------------------------------------------------ round trips


@pytest.mark.parametrize(
    ("header", "scale", "sep"),
    [
        (("t [s]", "x [m]", "F [N]"), (1.0, 1.0, 1.0), ","),
        (("t [ms]", "x (mm)", "Force (kN)"), (1e3, 1e3, 1e-3), ";"),
        (("time (us)", "position [um]", "load [N]"), (1e6, 1e6, 1.0), "\t"),
    ],
)
def test_round_trip_one_frequency(header, scale, sep):
    b, c, f_c, f0, x0 = 28.5, 1200.0, 35.0, 12.0, 14.3e-3
    sigma, amp, f, cycles, fs = 3.0, 5e-3, 4.0, 10, 2000.0
    t, x, force = sine_recording(b, c, f_c, f=f, amp=amp, x0=x0, f0=f0, sigma_f=sigma, sigma_x=2e-6,
                                 cycles=cycles, fs=fs, seed=1)
    rec = read_recording(csv_text(t, x, force, header, scale, sep))
    result = fit_least_squares(rec)
    se = se_closed_form(sigma, t.size, amp, 2 * math.pi * f)
    assert result.inertance == pytest.approx(b, abs=5 * se["inertance"])
    assert result.damping == pytest.approx(c, abs=5 * se["damping"])
    assert result.friction == pytest.approx(f_c, abs=5 * se["friction"])
    assert result.force_offset[0] == pytest.approx(f0, abs=5 * sigma / math.sqrt(t.size) * 2)
    assert result.stiffness is None
    assert result.frequency == pytest.approx(f, rel=1e-4)
    for name in ("inertance", "damping", "friction"):  # the reported errors match the closed forms
        assert result.stderr[name] == pytest.approx(se[name], rel=0.15)
        low, high = result.ci95[name]
        assert low < getattr(result, name) < high
    assert result.residual_rms == pytest.approx(sigma, rel=0.05)
    # The amplitude ratio: |b - j (c + 4 f_c/(pi A_v)) / w| for the fundamental of the friction.
    w = 2 * math.pi * f
    c_eq = c + 4 * f_c / (math.pi * amp * w)
    assert result.paper.inertance == pytest.approx(math.hypot(b, c_eq / w), rel=0.01)


def test_stiffness_is_absorbed_at_one_frequency():
    b, k, f = 30.0, 20e3, 5.0
    t, x, force = sine_recording(b, 500.0, k=k, f=f)
    result = fit_least_squares(recording_from_arrays(t, x, force))
    assert result.stiffness is None
    assert result.inertance == pytest.approx(b - k / (2 * math.pi * f) ** 2, rel=1e-8)


def test_several_recordings_give_b_c_k_and_b_of_f():
    b, c, k, f_c = 30.0, 800.0, 20e3, 10.0
    recs = []
    for i, f in enumerate((2.0, 5.0, 12.0)):
        t, x, force = sine_recording(b, c, f_c, k=k, f=f, amp=0.1 / (2 * math.pi * f), f0=3.0 * i,
                                     x0=1e-3 * i, sigma_f=1.0, cycles=6, seed=i)
        recs.append(recording_from_arrays(t, x, force, name=f"f{f}"))
    result = fit_least_squares(recs)
    assert result.stiffness == pytest.approx(k, rel=0.01)
    assert result.inertance == pytest.approx(b, rel=0.01)
    assert result.damping == pytest.approx(c, rel=0.01)
    assert result.friction == pytest.approx(f_c, abs=1.0)
    assert result.force_offset == pytest.approx((0.0 - k * 0.0, 3.0 - k * 1e-3, 6.0 - k * 2e-3), abs=0.5)
    assert result.paper is None and result.phase_force_vs_acceleration is None
    assert len(result.frequencies) == 3
    for point in result.frequencies:
        w = 2 * math.pi * point.frequency
        assert point.inertance == pytest.approx(b - k / w**2, abs=0.5)
        assert point.damping == pytest.approx(c, rel=0.05)
        c_eq = c + 4 * f_c / (math.pi * 0.1)
        assert point.dynamic_mass == pytest.approx(abs(b - k / w**2 - 1j * c_eq / w), rel=0.01)


def test_stepped_sine_example_gives_its_parameters():
    rec = read_recording(EXAMPLES / "stepped_sine.tsv")
    result = fit_least_squares(rec)
    # 5 steps, sigma_F = 2 N over ~1500 used samples: SE(b) ~ 0.01 kg, SE(k) ~ 10 N/m.
    assert result.inertance == pytest.approx(30.0, rel=0.005)
    assert result.damping == pytest.approx(800.0, rel=0.01)
    assert result.stiffness == pytest.approx(20e3, rel=0.005)
    assert result.friction == pytest.approx(0.0, abs=1.0)
    assert result.derivatives == ("stepped-sine",)
    assert [round(p.frequency, 2) for p in result.frequencies] == [2.0, 3.0, 5.0, 8.0, 12.0]
    steps = split_by_frequency(rec)
    assert len(steps) == 5
    curve = dynamic_mass_curve(result)
    w = 2 * math.pi * curve.frequency_points
    np.testing.assert_allclose(curve.dynamic_mass_points, np.abs(30 - 20e3 / w**2 - 1j * 800 / w), rtol=0.01)
    np.testing.assert_allclose(curve.inertance_points, 30 - 20e3 / w**2, atol=0.5)
    wg = 2 * math.pi * curve.frequency
    np.testing.assert_allclose(
        curve.dynamic_mass_model,
        np.abs(result.inertance - result.stiffness / wg**2 - 1j * result.damping / wg), rtol=1e-12)
    assert curve.ideal_inerter == result.inertance


def test_rig_example_gives_its_parameters():
    result = fit_least_squares(read_recording(EXAMPLES / "rig_realistic.csv"))
    se = se_closed_form(3.0, 1998, 0.123 / (8 * math.pi), 8 * math.pi)
    assert result.inertance == pytest.approx(28.5, abs=5 * se["inertance"])
    assert result.damping == pytest.approx(1200.0, abs=5 * se["damping"])
    assert result.friction == pytest.approx(35.0, abs=5 * se["friction"])
    assert any("dropped 2 of 2000 rows" in w for w in result.warnings)


def test_non_sinusoidal_displacement_uses_the_smoothing_differentiator():
    """Two tones at once: Savitzky-Golay derivatives, and k becomes identifiable."""
    b, c, k, fs = 25.0, 600.0, 15e3, 5000.0
    t = np.arange(0, 2.0, 1 / fs)
    w1, w2 = 2 * math.pi * 2.0, 2 * math.pi * 9.0
    x = 4e-3 * np.sin(w1 * t) + 1e-3 * np.sin(w2 * t + 1.0)
    v = 4e-3 * w1 * np.cos(w1 * t) + 1e-3 * w2 * np.cos(w2 * t + 1.0)
    a = -4e-3 * w1**2 * np.sin(w1 * t) - 1e-3 * w2**2 * np.sin(w2 * t + 1.0)
    force = b * a + c * v + k * x + np.random.default_rng(3).normal(0, 0.5, t.size)
    result = fit_least_squares(recording_from_arrays(t, x, force))
    assert result.derivatives == ("savgol",)
    # A cubic Savitzky-Golay over a tenth of the period differentiates these tones to < 1 %.
    assert result.inertance == pytest.approx(b, rel=0.03)
    assert result.damping == pytest.approx(c, rel=0.03)
    assert result.stiffness == pytest.approx(k, rel=0.01)
    assert any("Savitzky-Golay" in w for w in result.warnings)
    assert any("only indicative" in w for w in result.warnings)


def test_fit_sine_recovers_a_short_record():
    t = np.linspace(0, 1.5 / 3.0, 300)  # one and a half cycles
    y = 2.0 * np.sin(2 * math.pi * 3.0 * t - 1.0) + 0.5
    sine = fit_sine(t, y)
    assert (sine.amplitude, sine.omega, sine.phase, sine.offset) == pytest.approx(
        (2.0, 2 * math.pi * 3.0, -1.0, 0.5), rel=1e-8, abs=1e-8)
    assert sine.r2 == pytest.approx(1.0)


# ------------------------------------------------------------------------------- plots, downloads


def test_fitted_curves_for_plots():
    t, x, force = sine_recording(28.5, 1200.0, 35.0, f0=5.0, sigma_f=2.0, cycles=40, fs=5000.0)
    rec = recording_from_arrays(t, x, force)
    result = fit_least_squares(rec)
    curves = fitted_curves(rec, result, max_points=1000)
    assert 500 < curves.t.size <= 1000
    assert np.std(curves.residual) == pytest.approx(2.0, rel=0.1)
    np.testing.assert_allclose(curves.x_fit, curves.x, atol=1e-9)
    assert np.max(np.abs(curves.force_paper - result.paper.force(curves.t))) < 1e-9
    assert curves.used.all()
    json.dumps(curves.to_dict())


def test_results_as_json_and_csv(paper_result):
    text = dumps(paper_result.to_dict())
    full = json.loads(text)
    assert full["paper_method"]["inertance_kg"] == pytest.approx(PAPER_MI, rel=1e-5)
    assert full["ci95"]["stiffness"] is None
    rows = list(csv.DictReader(io.StringIO(results_csv(paper_result))))
    by = {(r["method"], r["quantity"]): r for r in rows}
    assert float(by[("least_squares", "inertance")]["value"]) == pytest.approx(B_PAPER, rel=1e-6)
    assert float(by[("paper_eq7_12", "inertance")]["value"]) == pytest.approx(PAPER_MI, rel=1e-5)
    assert by[("least_squares", "stiffness")]["value"] == ""


def test_fit_least_squares_returns_the_parameters_the_model_takes():
    """pvlib's pattern: data from known parameters through the model, fit, the same parameters back."""
    truth = {"b": 30.0, "c": 800.0, "f_c": 12.0, "k": 2e4, "F0": -5.0}
    recordings = []
    for f in (2.0, 7.0):
        w = 2 * math.pi * f
        t = np.arange(0.0, 6.0 / f, 1 / 2000.0)
        arg = w * t + 0.3  # no sample at xd = 0, where sgn(xd) of the fitted and the true xd may differ
        x, v, a = 0.01 / w * np.sin(arg), 0.01 * np.cos(arg), -0.01 * w * np.sin(arg)
        recordings.append(recording_from_arrays(t, x, device_force(x, v, a, **truth), name=f"{f} Hz"))
    result = fit_least_squares(recordings)
    for index in (0, 1):
        assert result.params(index) == pytest.approx(truth, rel=1e-6, abs=1e-6)


def test_device_force_is_the_written_model():
    rng = np.random.default_rng(2)
    x, v, a = rng.normal(size=(3, 50))
    expected = 2.0 * a + 3.0 * v + 4.0 * np.sign(v) + 5.0 * x + 6.0
    np.testing.assert_allclose(device_force(x, v, a, b=2.0, c=3.0, f_c=4.0, k=5.0, F0=6.0), expected, rtol=1e-14)
    np.testing.assert_allclose(device_force(x, v, a, b=2.0, c=3.0), 2.0 * a + 3.0 * v, rtol=1e-14)


@pytest.mark.parametrize("f", [1.5, 4.0, 20.0])
def test_dynamic_mass_is_what_the_amplitude_ratio_measures(f):
    b, c, k = 25.0, 900.0, 3e4
    t, x, force = sine_recording(b, c, k=k, f=f, cycles=8, fs=200 * f)
    assert abs(dynamic_mass(f, b, c, k)) == pytest.approx(fit_paper(recording_from_arrays(t, x, force)).inertance,
                                                          rel=1e-8)


def test_to_dict_holds_every_attribute(paper_result):
    full = paper_result.to_dict()
    keys = {"inertance": "inertance_kg", "damping": "damping_Ns_per_m", "friction": "friction_N",
            "stiffness": "stiffness_N_per_m", "force_offset": "force_offset_N", "stderr": "stderr", "ci95": "ci95",
            "r2": "r2", "residual_rms": "residual_rms_N", "frequency": "frequency_hz", "n_samples": "n_samples",
            "phase_force_vs_acceleration": "phase_force_vs_acceleration_rad", "derivatives": "derivatives",
            "savgol_window": "savgol_window", "warnings": "warnings", "frequencies": "frequencies",
            "paper": "paper_method"}
    assert set(keys) == set(type(paper_result).__dataclass_fields__)
    for name, key in keys.items():
        value = getattr(paper_result, name)
        if name == "paper":
            value = value.to_dict()
        elif name == "frequencies":
            value = [p.to_dict() for p in value]
        elif name == "ci95":
            value = {k: None if v is None else list(v) for k, v in value.items()}
        elif isinstance(value, tuple):
            value = list(value)
        assert full[key] == value, name
    paper = paper_result.paper
    assert full["paper_method"]["force_phase_rad"] == paper.force_phase
    assert full["frequencies"][0]["paper_method"] == paper.to_dict()
    assert full["model"] == "F = b*xdd + c*xd + f_c*sgn(xd) + F0"


def test_no_recordings():
    with pytest.raises(InerterLabError, match="no recording"):
        fit_least_squares([])


# ------------------------------------------------------------------------------------------ examples


def test_examples_are_regenerated_byte_for_byte(tmp_path):
    spec = importlib.util.spec_from_file_location("make_examples", ROOT / "scripts" / "make_examples.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main(["--out", str(tmp_path)])
    written = sorted(p for p in tmp_path.rglob("*") if p.is_file())
    assert len(written) >= 7  # the four sinusoid files and the three broadband ones (examples/broadband/)
    for path in written:
        name = path.relative_to(tmp_path)
        assert path.read_bytes() == (EXAMPLES / name).read_bytes(), str(name)
        assert path.stat().st_size < 200_000


# ------------------------------------------------------------------------------------------------ CLI


def fit_cli(cli, *args):
    return cli("fit", *args)


def test_cli_json_contract(cli):
    run = fit_cli(cli, EXAMPLES / "paper_eq9_eq12.csv", "--json")
    out = run.json()
    assert list(out) == ["inertance_kg", "damping_Ns_per_m", "friction_N", "stiffness_N_per_m",
                         "frequency_hz", "r2", "paper_method", "warnings"]
    assert list(out["paper_method"]) == ["inertance_kg", "n1", "n2", "n3", "n4", "delta1", "delta2"]
    assert out["paper_method"]["inertance_kg"] == pytest.approx(PAPER_MI, rel=1e-5)
    assert out["inertance_kg"] == pytest.approx(B_PAPER, rel=1e-6)
    assert out["damping_Ns_per_m"] == pytest.approx(C_PAPER, rel=1e-6)
    assert out["stiffness_N_per_m"] is None
    assert out["frequency_hz"] == pytest.approx(99.9 / (2 * math.pi), rel=1e-6)
    assert run.err == ""


def test_cli_document_is_picked_from_the_lossless_dict(paper_result):
    from core.cli.fit import document

    full = json.loads(dumps(paper_result.to_dict()))
    doc = document(full, per_frequency=True)
    assert {k: doc[k] for k in ("inertance_kg", "r2", "frequency_hz")} == {k: full[k] for k in
                                                                          ("inertance_kg", "r2", "frequency_hz")}
    assert doc["paper_method"] == {k: full["paper_method"][k] for k in doc["paper_method"]}
    (point,) = doc["per_frequency"]
    assert point["phase_force_vs_acceleration_deg"] == pytest.approx(math.degrees(PHI), abs=1e-4)
    assert "paper_method" not in point and "phase_force_vs_acceleration_rad" not in point


def test_cli_overrides_and_stepped_sine(cli, tmp_path):
    t, x, force = sine_recording(28.5, 1200.0, 35.0, f=4.0, sigma_f=1.0)
    path = tmp_path / "odd.csv"
    path.write_text(csv_text(t, x, force, ("a", "b", "c"), (1e3, 1e3, 1e-3)))
    run = fit_cli(cli, path, "--time-col", "a", "--disp-col", "b", "--force-col", "c", "--time-unit", "ms",
                  "--disp-unit", "mm", "--force-unit", "kN", "--json")
    assert run.json()["inertance_kg"] == pytest.approx(28.5, rel=0.01)
    out = fit_cli(cli, EXAMPLES / "stepped_sine.tsv", "--json", "--per-frequency").json()
    assert out["stiffness_N_per_m"] == pytest.approx(20e3, rel=0.005)
    assert len(out["frequency_hz"]) == len(out["per_frequency"]) == 5
    assert out["paper_method"]["inertance_kg"] is None


def test_cli_warnings_go_to_stderr_without_json(cli):
    run = fit_cli(cli, EXAMPLES / "rig_realistic.csv")
    assert run.code == 0
    assert "inertance_kg" in run.out and "warning" not in run.out
    assert "warning: dropped 2 of 2000 rows" in run.err


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "empty"),
        (b"t,x,F\n", "no data rows"),
        (b"\x00\x01\x02PK\x03\x04" * 50, "not text"),
        (b"t,x,velocity\n" + b"1,2,3\n" * 30, "no force column"),
        (b"t,height,F\n" + b"1,2,3\n" * 30, "no displacement column"),
        (b"t,x,F\n" + b"".join(f"{i},{i % 3},1\n".encode() for i in range(10)), "only 10 usable samples"),
        (b"t,x,F\n" + b"".join(f"{i},5,{i}\n".encode() for i in range(30)), "displacement is constant"),
        (b"t,x,F\n" + b"".join(f"{30 - i},{i % 3},1\n".encode() for i in range(30)), "time is not increasing"),
    ],
)
def test_cli_bad_files_exit_2_with_one_line(cli, tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_bytes(content)
    run = fit_cli(cli, path, "--json")
    assert run.code == 2
    assert run.out == ""
    lines = run.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0]
    assert "Traceback" not in run.err


@pytest.mark.parametrize(("content", "flag"), [
    (b"t,x,velocity\n" + b"1,2,3\n" * 30, "(--force-col)"),
    (b"t,x,F\n" + b"".join(f"{30 - i},{i % 3},1\n".encode() for i in range(30)), "(--time-col)"),
    (b"t [h],x,F\n" + b"".join(f"{i},{i % 3},1\n".encode() for i in range(30)), "(--time-unit)"),
    (b"".join(f"{i},{i % 3},1\n".encode() for i in range(30)), "(--time-col)"),  # no header
])
def test_cli_names_the_flag_of_the_field_at_fault(cli, tmp_path, content, flag):
    """The engine names the field; the CLI adds its flag (and the engine's words never hold one)."""
    path = tmp_path / "bad.csv"
    path.write_bytes(content)
    run = fit_cli(cli, path, "--json")
    assert run.code == 2 and run.err.rstrip().endswith(flag)
    assert run.err.count("--") == 1


def test_cli_missing_file_and_bad_unit(cli, tmp_path):
    run = fit_cli(cli, tmp_path / "nope.csv", "--json")
    assert run.code == 2 and run.err.startswith("error: no such file")
    run = fit_cli(cli, EXAMPLES / "paper_eq9_eq12.csv", "--force-unit", "lbf", "--json")
    assert run.code == 2 and "unknown force unit 'lbf'" in run.err and run.err.rstrip().endswith("(--force-unit)")


def test_cli_reads_a_local_file_above_the_upload_limit(cli, tmp_path):
    """The 50 MB limit is the web page's: a local file of any size is read (a comment pads it past 50 MB)."""
    limit = MAX_UPLOAD_BYTES
    path = tmp_path / "big.csv"
    with path.open("wb") as out:
        out.write((EXAMPLES / "paper_eq9_eq12.csv").read_bytes())
        out.write(b"# " + b"." * limit + b"\n")
    assert path.stat().st_size > limit
    assert fit_cli(cli, path, "--json").json()["paper_method"]["inertance_kg"] == pytest.approx(PAPER_MI, rel=1e-5)
    with pytest.raises(InerterLabError, match="above the limit of 50 MB"):  # an upload keeps its limit
        read_recording(path, max_bytes=limit)


def test_cli_fits_a_headerless_file_by_column_index(cli, tmp_path):
    b, c, f_c = 28.5, 1200.0, 35.0
    t, x, force = sine_recording(b, c, f_c, f=4.0, sigma_f=1.0, seed=4)
    path = tmp_path / "raw.csv"
    path.write_text(csv_text(t, x, force, scale=(1e3, 1e3, 1e-3)).split("\n", 1)[1])  # t ms, x mm, F kN
    run = fit_cli(cli, path, "--json")
    assert run.code == 2 and "no header row" in run.err and "by its 0-based index" in run.err
    out = fit_cli(cli, path, "--time-col", "0", "--disp-col", "1", "--force-col", "2", "--time-unit", "ms",
                  "--disp-unit", "mm", "--force-unit", "kN", "--json").json()
    assert out["inertance_kg"] == pytest.approx(b, rel=0.01) and out["damping_Ns_per_m"] == pytest.approx(c, rel=0.01)
    assert out["friction_N"] == pytest.approx(f_c, rel=0.05)


def test_the_fit_command_fits_the_paper_file_and_exits_2_on_a_bad_one(cli, tmp_path):
    # In process: test_cli_core's smoke test runs the real entry point (two processes here cost 2 s of CPU).
    run = fit_cli(cli, EXAMPLES / "paper_eq9_eq12.csv", "--json")
    assert run.code == 0 and run.err == ""
    assert json.loads(run.out)["paper_method"]["inertance_kg"] == pytest.approx(PAPER_MI, rel=1e-5)
    (tmp_path / "bad.csv").write_bytes(b"t,x,F\n")
    run = fit_cli(cli, tmp_path / "bad.csv")
    assert run.code == 2 and run.out == "" and run.err.startswith("error: ")


@pytest.mark.parametrize("scale", [1e300, 1e160])
def test_samples_too_large_to_fit_raise_the_project_error_not_linalg(scale):
    # Arrays made by hand skip read_recording's magnitude check; before, numpy's eigensolver failed
    # (LinAlgError: Eigenvalues did not converge) and the page answered HTTP 500.
    t = np.arange(0, 1, 1e-3)
    rec = recording_from_arrays(t, scale * np.sin(2 * math.pi * 5 * t), scale * np.cos(2 * math.pi * 5 * t))
    with pytest.raises(InerterLabError, match="too large or too small to fit") as info:
        fit_least_squares(rec)
    assert info.value.field == "file"
