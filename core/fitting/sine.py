"""Fitting a sinusoid ``y = A sin(omega t + phase) + offset`` (the form of Eq. 7) by least squares."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import fft as sfft

from core.fitting._linalg import solve_normal, wrap
from core.fitting.results import SineFit

_GRID_POINTS = 5_000  # samples enough to place the frequency on a grid
_REFINE_POINTS = 100_000  # samples enough to refine it


@dataclass(frozen=True)
class Basis:
    """``sin(w (t - t_mid))``, ``cos(w (t - t_mid))``: computed once, shared by x, F and derivatives."""

    sin: np.ndarray
    cos: np.ndarray
    ones: np.ndarray
    gram_inv: np.ndarray
    t_mid: float
    omega: float


def _linear_sine(t: np.ndarray, y: np.ndarray, omega: float) -> tuple[np.ndarray, float]:
    """Coefficients ``(s, c, off)`` of ``s sin(w t) + c cos(w t) + off`` and the residual sum."""
    arg = omega * t
    coef, resid, _ = solve_normal((np.sin(arg), np.cos(arg), np.ones_like(t)), y)
    return coef, float(resid @ resid)


def _initial_omega(t: np.ndarray, y: np.ndarray) -> float:
    """The spectral peak of y, as a first guess of the angular frequency [rad/s]."""
    dt = float(np.median(np.diff(t)))
    n = y.size
    nfft = sfft.next_fast_len(4 * n if n < 65536 else n)  # zero padding: finer bins for short records
    spectrum = np.abs(sfft.rfft(y - y.mean(), nfft))
    spectrum[0] = 0.0
    k = int(np.argmax(spectrum))
    if 0 < k < spectrum.size - 1:  # parabolic interpolation between bins
        a, b, c = spectrum[k - 1], spectrum[k], spectrum[k + 1]
        denom = a - 2 * b + c
        k = k + (0.5 * (a - c) / denom if denom != 0 else 0.0)
    return 2 * math.pi * max(k, 0.5) / (nfft * dt)


def fit_sine(t: np.ndarray, y: np.ndarray, omega: float | None = None) -> SineFit:
    """Least-squares sinusoid ``y = A sin(omega t + phase) + offset`` (the form of Eq. 7).

    The frequency starts at the spectral peak, is placed on a grid (at most 5 000 samples) and
    refined by Gauss-Newton (at most 100 000 evenly spread samples: the frequency is then known far
    better than anything downstream needs); amplitude, phase and offset are fitted on all samples.

    Parameters
    ----------
    t : numpy.ndarray
        Time [s].
    y : numpy.ndarray
        Signal [any unit].
    omega : float, optional
        Angular frequency to hold fixed [rad/s] (then the fit is linear); default: fitted.

    Returns
    -------
    SineFit
    """
    return fit_sine_basis(np.asarray(t, dtype=float), np.asarray(y, dtype=float), omega)[0]


def sine_basis(t: np.ndarray, omega: float) -> Basis:
    """The sinusoid basis at ``omega`` [rad/s] over times ``t`` [s], with its inverse Gram matrix."""
    t_mid = 0.5 * (t[0] + t[-1])
    arg = omega * (t - t_mid)  # centred time keeps the phase-frequency coupling small
    sin, cos = np.sin(arg), np.cos(arg)
    ones = np.ones_like(arg)
    gram = np.array([[sin @ sin, sin @ cos, sin.sum()],
                     [sin @ cos, cos @ cos, cos.sum()],
                     [sin.sum(), cos.sum(), float(arg.size)]])
    return Basis(sin, cos, ones, np.linalg.pinv(gram, hermitian=True), float(t_mid), float(omega))


def fit_sine_basis(t: np.ndarray, y: np.ndarray, omega: float | None = None,
                   basis: Basis | None = None) -> tuple[SineFit, Basis]:
    """:func:`fit_sine`, and the basis it used (reused for the force and the derivatives)."""
    if basis is None:
        if omega is None:
            omega = _refine_omega(t - 0.5 * (t[0] + t[-1]), y, _initial_omega(t, y))
        basis = sine_basis(t, omega)
    # The basis and its Gram matrix are shared: fitting x and then F costs three dot products each.
    coef = basis.gram_inv @ np.array([basis.sin @ y, basis.cos @ y, y.sum()])
    s, c, off = (float(v) for v in coef)
    resid = y - off
    resid -= s * basis.sin
    resid -= c * basis.cos
    rss = float(resid @ resid)
    centred = y - y.mean()
    tss = float(centred @ centred)
    sine = SineFit(
        amplitude=math.hypot(s, c),
        omega=basis.omega,
        phase=wrap(math.atan2(c, s) - basis.omega * basis.t_mid),
        offset=off,
        r2=1.0 - rss / tss if tss > 0 else 0.0,
        mae=float(np.mean(np.abs(resid))),
    )
    return sine, basis


def _refine_omega(tc: np.ndarray, y: np.ndarray, omega0: float) -> float:
    span = float(tc[-1] - tc[0])
    stride = max(1, tc.size // _GRID_POINTS)
    ts, ys = tc[::stride], y[::stride]
    bin_width = 2 * math.pi / span
    grid = omega0 + bin_width * np.linspace(-1.0, 1.0, 11)
    grid = grid[grid > 0]
    omega = float(grid[int(np.argmin([_linear_sine(ts, ys, w)[1] for w in grid]))])
    stride = max(1, tc.size // _REFINE_POINTS)
    tr, yr = tc[::stride], y[::stride]
    coef, _ = _linear_sine(tr, yr, omega)
    s, c, off = (float(v) for v in coef)
    ones = np.ones_like(tr)
    for _ in range(20):  # Gauss-Newton on (s, c, off, omega)
        arg = omega * tr
        sin, cos = np.sin(arg), np.cos(arg)
        step, _, _ = solve_normal((sin, cos, ones, tr * (s * cos - c * sin)),
                                   yr - (s * sin + c * cos + off))
        s, c, off, omega = s + step[0], c + step[1], off + step[2], omega + float(step[3])
        if abs(step[3]) < 1e-12 * omega:
            break
    return omega

