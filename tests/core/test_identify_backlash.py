"""The backlash model and the time-domain check of every model (issue 21).

References: a sample-by-sample simulation of the contact written here (the engine skips engaged
phases), recordings simulated ten times finer than they are sampled from the analytic motion with
known inertance and play (as scripts/make_examples.py makes examples/broadband/backlash.csv), with
noise; the physical fits' own errors; and the rational path against a physical model's own Y.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from core.identify import fit_time_domain, identify
from core.identify.backlash import fine_motion, oversample, sampled_response
from core.identify.models import backlash_response
from core.identify.rational import RationalFit
from core.identify.timedomain import best_supported, check_in_time
from core.recording import read_recording, recording_from_arrays

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "broadband"
#: The generating device of examples/broadband/backlash.csv (scripts/make_examples.py: BACKLASH).
EXAMPLE = {"b": 28.5, "gap": 0.4e-3}
#: The tolerance the issue's brief asks of the dead band and the inertance.
TOLERANCE = 0.10


def stepwise_backlash(x, v, a, dt, gap):
    """The contact simulated one sample at a time (the engine's first version, kept as the reference, with
    its fix: a contact that parts right after an impact parts at once, not at a zero of xdd extrapolated)."""
    h = 0.5 * gap
    g = np.zeros(x.size)
    mode = 1 if a[0] >= 0 else -1
    u, w = x[0] - mode * h, v[0]
    g[0] = a[0]
    for i in range(1, x.size):
        if mode:
            if mode * a[i] >= 0.0:
                u, w, g[i] = x[i] - mode * h, v[i], a[i]
                continue
            beta = a[i - 1] / (a[i - 1] - a[i]) if mode * a[i - 1] > 0 else 0.0
            w = v[i - 1] + beta * (v[i] - v[i - 1])
            u = x[i - 1] + beta * (x[i] - x[i - 1]) - mode * h + w * (1.0 - beta) * dt
            mode = 0
            continue
        r_prev = x[i - 1] - u
        u += w * dt
        r = x[i] - u
        if r >= h or r <= -h:
            mode = 1 if r >= h else -1
            alpha = min(max((mode * h - r_prev) / (r - r_prev) if r != r_prev else 1.0, 0.0), 1.0)
            impulse = v[i - 1] + alpha * (v[i] - v[i - 1]) - w
            g[i - 1] += (1.0 - alpha) * impulse / dt
            g[i] = alpha * impulse / dt + (1.0 - alpha) * a[i]
            u, w = x[i] - mode * h, v[i]
    return g


def multisine(t, seed, fmax=25.0, tones=240, v_rms=0.1, block=250):
    """x, xd, xdd [m, m/s, m/s^2] of a random-phase multisine over 0.5-fmax Hz (equal velocity a tone), on
    the uniform grid ``t``."""
    rng = np.random.default_rng(seed)
    w = 2 * math.pi * np.sort(rng.uniform(0.5, fmax, tones))
    phasor = v_rms * math.sqrt(2.0 / tones) / w * np.exp(1j * rng.uniform(0, 2 * math.pi, tones))
    amplitudes = np.stack([phasor, 1j * w * phasor, -(w**2) * phasor])  # of x, xd, xdd, a tone each
    dt = t[1] - t[0]
    assert np.allclose(np.diff(t), dt, rtol=1e-9)
    # e^{iw(t_b + tau)} = e^{iw t_b} e^{iw tau}: the tones on one block's offsets tau, turned to each block's
    # start t_b. The same sums to 1e-12 as the whole (samples x tones) exponential, which took 5 s of CPU
    # for a recording simulated ten times finer.
    starts = t[0] + np.arange(0, t.size, block) * dt
    turned = np.exp(1j * np.outer(starts, w))[:, None, :] * amplitudes  # blocks x 3 x tones
    sums = np.einsum("jk,bmk->bjm", np.exp(1j * np.outer(np.arange(block) * dt, w)), turned)
    x, xd, xdd = sums.imag.reshape(-1, 3)[:t.size].T
    return x, xd, xdd


def backlash_recording(b, gap, fs, seed, duration=24.0, sigma_x=0.005e-3, sigma_f=2.0, fine=10):
    """x(t), F(t) through an inerter b behind a play ``gap``, simulated ``fine`` times finer, each sample
    the mean force over its interval; with noise."""
    n = int(duration * fs)
    t = np.arange(n) / fs
    tf = np.arange(n * fine) / (fs * fine) - 0.5 / fs + 0.5 / (fs * fine)
    force = b * backlash_response(*multisine(tf, seed), 1 / (fs * fine), gap).reshape(n, fine).mean(1)
    x = multisine(t, seed)[0]
    rng = np.random.default_rng(seed + 100)
    return recording_from_arrays(t, x + rng.normal(0, sigma_x, n), force + rng.normal(0, sigma_f, n))


def test_phase_skipping_equals_the_stepwise_contact():
    rng = np.random.default_rng(3)
    dt = 1e-3
    t = np.arange(20_000) * dt
    x, v, a = multisine(t, 4)
    a = a + rng.normal(0, 0.3, t.size)  # chattering signs of xdd too
    for gap in (1e-5, 2e-4, 1e-3, 2e-2):
        assert backlash_response(x, v, a, dt, gap) == pytest.approx(stepwise_backlash(x, v, a, dt, gap),
                                                                    rel=1e-12, abs=1e-9)


def test_the_fine_grid_reproduces_a_finely_simulated_force():
    # From the analytic motion at 250 Hz: the contact at the recording's rate misses the force made at
    # 2.5 kHz by a fifth or more of its RMS; simulated 8 times finer from splines it is within a few %.
    fs, fine = 250.0, 10
    t = np.arange(6000) / fs
    tf = np.arange(t.size * fine) / (fs * fine) - 0.5 / fs + 0.5 / (fs * fine)
    truth = backlash_response(*multisine(tf, 21), 1 / (fs * fine), 4e-4).reshape(t.size, fine).mean(1)
    x, v, a = multisine(t, 21)
    q = oversample(1 / fs, 25.0)
    coarse = backlash_response(x, v, a, 1 / fs, 4e-4)
    refined = sampled_response(fine_motion(x, v, a, 1 / fs, q), 1 / fs, q, 4e-4)

    def rms(y):
        return float(np.sqrt(np.mean(y[100:-100] ** 2)))

    assert q == 8
    assert rms(coarse - truth) > 0.15 * rms(truth)
    assert rms(refined - truth) < 0.06 * rms(truth)


def test_the_backlash_example_is_identified_within_ten_percent():
    result = identify([EXAMPLES / "backlash.csv"], check=True)
    fit = next(f for f in result.fits if f.model == "backlash")
    assert fit.params["gap"] == pytest.approx(EXAMPLE["gap"], rel=TOLERANCE)  # measured 0.6 % off
    assert fit.params["b"] == pytest.approx(EXAMPLE["b"], rel=TOLERANCE)  # measured 0.2 % off
    assert result.chosen == "backlash" and result.supported == "backlash"
    others = [e for m, e in result.check.errors.items() if m != "backlash"]
    assert result.check.errors["backlash"] < 0.25 * min(others)


@pytest.mark.parametrize("b, gap, fs, seed", [(20.0, 1.0e-3, 500.0, 1), (40.0, 0.2e-3, 250.0, 2)])
def test_a_simulated_backlash_with_noise_is_identified(b, gap, fs, seed):
    rec = backlash_recording(b, gap, fs, seed)
    fit = fit_time_domain("backlash", [rec], (0.5, 25.0))
    assert fit.params["gap"] == pytest.approx(gap, rel=TOLERANCE)
    assert fit.params["b"] == pytest.approx(b, rel=TOLERANCE)


def test_the_time_domain_check_is_each_fits_own_error_and_the_rational_path_agrees():
    rec = read_recording(EXAMPLES / "compliant.csv")
    result = identify([EXAMPLES / "compliant.csv"], check=True)
    for fit in result.fits:
        if fit.model != "rational":
            assert result.check.errors[fit.model] == pytest.approx(fit.fit_error_pct, rel=1e-9)
    # The inerter-spring-damper's own Y run through the rational model's path (polynomial part,
    # discretised rest, fitted initial state) gives the physical fit's own error.
    isd = next(f for f in result.fits if f.model == "inerter-spring-damper")
    num, den = isd.admittance
    as_rational = RationalFit("rational", {"b": 0.0, "c": 0.0}, {}, 0.0,
                              num=tuple(np.divide(num, den[-1])), den=tuple(np.divide(den, den[-1])))
    check = check_in_time([isd, as_rational], [rec], result.frf.band)
    assert check.errors["rational"] == pytest.approx(isd.fit_error_pct, rel=1e-6)
    assert check.residuals["rational"] == pytest.approx(check.residuals["inerter-spring-damper"], rel=1e-6)
    assert result.supported == "inerter-spring-damper"


def test_best_supported_is_the_simplest_within_ten_percent_of_the_least():
    errors = {"inerter": 40.0, "backlash": 5.4, "rational": 5.0, "friction": 5.1}
    assert best_supported(errors, {"inerter": 1, "backlash": 2, "rational": 6, "friction": 3}) == "backlash"
    assert best_supported(errors | {"backlash": 5.7}, {"inerter": 1, "backlash": 2, "rational": 6,
                                                      "friction": 3}) == "friction"


def test_the_play_search_at_a_bound_takes_the_bound_without_a_parabola_through_coinciding_trials():
    """A residual falling to the upper bound: the trials clipped there coincide, and no 0/0 vertex is
    tried (it warned 'invalid value' and asked for the residual at NaN; found by the CLI fuzz test)."""
    import warnings

    from core.identify.backlash import search_gap

    asked = []

    def rss(gap: float, q: int) -> float:
        asked.append(gap)
        return (gap - 1e-2) ** 2  # least beyond hi

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        best = search_gap(rss, (1e-4, 1e-3), q=4)
    assert best == pytest.approx(1e-3, rel=1e-12)
    assert all(np.isfinite(asked))
