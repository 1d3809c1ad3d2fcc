"""Kinematics: x, xd, xdd from the fitted displacement, not from differentiating noise.

Analytic from the Eq. (7) sinusoid when x(t) is one; from each step's sinusoid for a stepped sine; a
Savitzky-Golay differentiator otherwise (scipy.signal is imported only then: it costs half a second
of start-up that a sinusoid does not need).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import fft as sfft

from core.defaults import DEFAULTS
from core.fitting.results import SineFit
from core.fitting.sine import Basis, fit_sine_basis
from core.recording import Recording


@dataclass(frozen=True)
class Kinematics:
    """x [m], xd [m/s], xdd [m/s^2] of one recording, and how they were obtained.

    ``used`` marks the samples that enter the least squares (stepped-sine transitions do not);
    ``method`` is ``"sine"``, ``"stepped-sine"``, ``"savgol"`` or ``"savgol-nonuniform"``; ``window``
    the Savitzky-Golay window [samples] (0 if not used); ``segments`` the sinusoidal stretches.
    """

    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    used: np.ndarray
    method: str
    window: int
    segments: tuple[tuple[slice, SineFit, Basis], ...]  # sinusoidal stretches


def _sine_kinematics(sine: SineFit, basis: Basis) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x0, xd0, xdd0 of Eq. (7), analytic, from the shared basis (no new sin/cos)."""
    phase_c = sine.phase + sine.omega * basis.t_mid
    s, c, w = sine.amplitude * math.cos(phase_c), sine.amplitude * math.sin(phase_c), sine.omega
    wave = s * basis.sin + c * basis.cos
    return wave + sine.offset, w * (s * basis.cos - c * basis.sin), -w * w * wave


def split_by_frequency(recording: Recording) -> list[tuple[slice, SineFit]]:
    """Split a stepped-sine recording into its constant-frequency steps.

    Cycles are found from the upward crossings of the mean displacement (with hysteresis against
    noise); consecutive cycles whose frequencies agree within ``DEFAULTS['fitting.step_rel_tol']``
    form a step; the first and last cycle of each step (the transitions) are left out and each step
    needs ``DEFAULTS['fitting.min_cycles']`` cycles and an Eq. (7) fit with
    ``R2 >= DEFAULTS['fitting.sine_r2_min']``.

    Parameters
    ----------
    recording : Recording
        A recording (SI units).

    Returns
    -------
    list of (slice, SineFit)
        Sample range of each step and its displacement sinusoid; empty if none is found.
    """
    return [(sl, sine) for sl, sine, _ in _steps(recording)]


def _steps(recording: Recording) -> list[tuple[slice, SineFit, Basis]]:
    from scipy import signal

    t, x = recording.t, recording.x
    n = x.size
    window = max(5, (n // 2000) | 1)
    smooth = signal.savgol_filter(x, min(window, n - (1 - n % 2)), 2) if n > window else x
    centred = smooth - np.median(smooth)
    level = 0.1 * 0.5 * (np.percentile(centred, 99) - np.percentile(centred, 1))
    below = centred < -level
    events = np.flatnonzero(below | (centred > 0))
    kind = below[events]
    # Schmitt trigger: an upward crossing counts only right after the signal was clearly below.
    ups_arr = events[1:][kind[:-1] & ~kind[1:]]
    if ups_arr.size < 3:
        return []
    freq = 1.0 / np.diff(t[ups_arr])  # one frequency per cycle
    tol = DEFAULTS["fitting.step_rel_tol"]
    groups: list[list[int]] = [[0]]
    for i in range(1, freq.size):
        ref = np.median(freq[groups[-1]])
        if abs(freq[i] - ref) <= tol * ref:
            groups[-1].append(i)
        else:
            groups.append([i])
    min_cycles = DEFAULTS["fitting.min_cycles"]
    out: list[tuple[slice, SineFit, Basis]] = []
    for cycles in groups:
        inner = cycles[1:-1] if len(cycles) >= min_cycles + 2 else cycles
        if len(inner) < min_cycles:
            continue
        sl = slice(int(ups_arr[inner[0]]), int(ups_arr[inner[-1] + 1]))
        sine, basis = fit_sine_basis(t[sl], x[sl])
        if sine.r2 >= DEFAULTS["fitting.sine_r2_min"]:
            out.append((sl, sine, basis))
    return out


def _savgol_kinematics(recording: Recording, omega: float) -> Kinematics:
    from scipy import signal

    t, x = recording.t, recording.x
    dt = float(np.median(np.diff(t)))
    uneven = np.ptp(np.diff(t)) > 0.01 * dt
    # A tenth of the period of the fastest tone that matters (99.5 % of the displacement power):
    # smooth enough to differentiate twice, short enough to follow that tone within about 1 %.
    power = np.abs(sfft.rfft(x - x.mean())) ** 2
    cumulative = np.cumsum(power) / max(float(power.sum()), 1e-300)
    f_high = max(float(np.searchsorted(cumulative, 0.995)) / (x.size * dt), omega / (2 * math.pi))
    window = int(round(0.1 / f_high / dt)) | 1
    window = max(7, min(window, (x.size // 4) | 1))
    xs = signal.savgol_filter(x, window, 3)
    v = signal.savgol_filter(x, window, 3, deriv=1, delta=dt)
    a = signal.savgol_filter(x, window, 3, deriv=2, delta=dt)
    used = np.ones(x.size, dtype=bool)
    return Kinematics(xs, v, a, used, "savgol-nonuniform" if uneven else "savgol", window, ())


def kinematics(recording: Recording) -> Kinematics:
    """x, xd, xdd of ``recording``: from one sinusoid, from each step of a stepped sine, or smoothed.

    Parameters
    ----------
    recording : Recording
        Time [s], displacement [m], force [N].

    Returns
    -------
    Kinematics
        Arrays in [m], [m/s], [m/s^2] and the method used.
    """
    t = recording.t
    sine, basis = fit_sine_basis(t, recording.x)
    if sine.r2 >= DEFAULTS["fitting.sine_r2_min"]:
        x, v, a = _sine_kinematics(sine, basis)
        return Kinematics(x, v, a, np.ones(t.size, dtype=bool), "sine", 0,
                           ((slice(0, t.size), sine, basis),))
    steps = _steps(recording)
    if len(steps) >= 2:
        x = np.array(recording.x, dtype=float)
        v = np.zeros_like(x)
        a = np.zeros_like(x)
        used = np.zeros(t.size, dtype=bool)
        for sl, step, step_basis in steps:
            x[sl], v[sl], a[sl] = _sine_kinematics(step, step_basis)
            used[sl] = True
        return Kinematics(x, v, a, used, "stepped-sine", 0, tuple(steps))
    return _savgol_kinematics(recording, sine.omega)
