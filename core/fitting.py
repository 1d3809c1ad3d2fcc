"""Identifying inertance, damping and friction from rig recordings (Section 3, Eq. 7-12).

Two methods, side by side:

1. **The paper's method** (:func:`fit_paper`, Eq. 7-12): fit the sinusoid
   ``x0 = n1 sin(n2 t + n3) + n4`` to the displacement and a sinusoid of the same frequency to the force;
   the inertial mass is the amplitude ratio ``m_i = |F0| / (n1 n2^2)``. Whatever part of the force is
   not in phase with the acceleration (damping, friction) is counted as inertance.
2. **Least squares on a physical model** (:func:`fit_recording`):
   ``F = b xdd + c xd + f_c sgn(xd) + F0 (+ k x)``, with ``xd, xdd`` from the fitted displacement
   (analytic for sinusoids, a Savitzky-Golay differentiator otherwise). At one frequency ``k x`` and
   ``b xdd`` are the same signal up to a factor (``xdd = -w^2 x``): ``k`` is then reported as null and
   ``b`` is the apparent inertance ``b - k/w^2``. Two or more frequencies (a stepped sine, or several
   recordings) separate them and give ``b(f)``, ``c(f)`` and the dynamic mass against the ideal inerter.

Δ1 and Δ2 (Eq. 8, 11) are sums of ``sqrt((x0 - x)^2) = |x0 - x|`` normalised by the interval: mean
*absolute* errors, although the paper calls them mean square errors. They are reported as such.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import fft as sfft
from scipy import signal, stats

from core.defaults import DEFAULTS
from core.errors import InerterLabError
from core.recording import Recording, unit_factor

DELTA_NOTE = (
    "delta1 and delta2 are mean absolute errors (Eq. 8 and 11 sum |x0 - x| and |F0 - F|); "
    "the paper calls them mean square errors"
)
_GRID_POINTS = 5_000  # samples enough to place the frequency on a grid
_REFINE_POINTS = 100_000  # samples enough to refine it


# --------------------------------------------------------------------------------------------------
# Result objects
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SineFit:
    """``y = amplitude sin(omega t + phase) + offset``, fitted by least squares.

    Attributes
    ----------
    amplitude : float
        Amplitude, >= 0 [unit of y].
    omega : float
        Angular frequency [rad/s].
    phase : float
        Phase at ``t = 0`` [rad], in (-pi, pi].
    offset : float
        Mean value [unit of y].
    r2 : float
        Coefficient of determination of the fit.
    mae : float
        Mean absolute residual [unit of y].
    """

    amplitude: float
    omega: float
    phase: float
    offset: float
    r2: float
    mae: float

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """The fitted sinusoid at times ``t`` [s]."""
        return self.amplitude * np.sin(self.omega * t + self.phase) + self.offset

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {"amplitude": self.amplitude, "omega_rad_s": self.omega, "phase_rad": self.phase,
                "offset": self.offset, "r2": self.r2, "mae": self.mae}


@dataclass(frozen=True)
class PaperFit:
    """The paper's identification, Eq. (7)-(12), in SI units.

    ``x0(t) = n1 sin(n2 t + n3) + n4`` (Eq. 7, 9) and ``F0(t) = force_amplitude sin(n2 t + force_phase)
    + force_offset`` (Eq. 12, written like the paper with a negative amplitude, as ``m_i xdd0`` is);
    ``m_i = |force_amplitude| / (n1 n2^2)`` (Eq. 10).

    Attributes
    ----------
    n1 : float
        Displacement amplitude [m] (the paper prints mm).
    n2 : float
        Angular frequency [rad/s] (the paper prints rad/ms).
    n3 : float
        Displacement phase [rad], in (-2 pi, 0] as the paper writes it.
    n4 : float
        Mean displacement [m].
    force_amplitude : float
        Force amplitude, <= 0 like Eq. (12) [N].
    force_phase : float
        Force phase [rad], in (-pi, pi].
    force_offset : float
        Mean force [N] (Eq. 12 has none; a load cell has one).
    delta1 : float
        Δ1, Eq. (8): mean absolute displacement residual [m].
    delta2 : float
        Δ2, Eq. (11): mean absolute force residual [N].
    inertance : float
        m_i, the amplitude ratio [kg].
    phase_force_vs_acceleration : float
        Phase of F0 against xdd0 [rad], in (-pi, pi]; 0 for a pure inerter, negative when F lags.
    """

    n1: float
    n2: float
    n3: float
    n4: float
    force_amplitude: float
    force_phase: float
    force_offset: float
    delta1: float
    delta2: float
    inertance: float
    phase_force_vs_acceleration: float

    @property
    def frequency(self) -> float:
        """Excitation frequency [Hz]."""
        return self.n2 / (2 * math.pi)

    def displacement(self, t: np.ndarray) -> np.ndarray:
        """x0(t), Eq. (9) [m], at times ``t`` [s]."""
        return self.n1 * np.sin(self.n2 * t + self.n3) + self.n4

    def force(self, t: np.ndarray) -> np.ndarray:
        """F0(t), Eq. (12) [N], at times ``t`` [s]."""
        return self.force_amplitude * np.sin(self.n2 * t + self.force_phase) + self.force_offset

    def in_units(self, time_unit: str = "ms", disp_unit: str = "mm") -> dict[str, float]:
        """n1, n2, n4 and Δ1 in the units the paper prints them in (default mm and rad/ms).

        Parameters
        ----------
        time_unit : str
            ``s``, ``ms`` or ``us``.
        disp_unit : str
            ``m``, ``mm`` or ``um``.

        Returns
        -------
        dict
            ``{"n1", "n2", "n3", "n4", "delta1"}`` in ``disp_unit``, rad/``time_unit``, rad.
        """
        ft, fx = unit_factor("time", time_unit), unit_factor("displacement", disp_unit)
        return {"n1": self.n1 / fx, "n2": self.n2 * ft, "n3": self.n3, "n4": self.n4 / fx,
                "delta1": self.delta1 / fx}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (SI units), with the note on Δ."""
        return {
            "inertance_kg": self.inertance,
            "n1": self.n1,
            "n2": self.n2,
            "n3": self.n3,
            "n4": self.n4,
            "delta1": self.delta1,
            "delta2": self.delta2,
            "force_amplitude_N": self.force_amplitude,
            "force_phase_rad": self.force_phase,
            "force_offset_N": self.force_offset,
            "frequency_hz": self.frequency,
            "phase_force_vs_acceleration_deg": math.degrees(self.phase_force_vs_acceleration),
            "units": {"n1": "m", "n2": "rad/s", "n3": "rad", "n4": "m", "delta1": "m", "delta2": "N"},
            "note": DELTA_NOTE,
        }


@dataclass(frozen=True)
class FrequencyPoint:
    """The fit at one excitation frequency (one sinusoidal stretch of a recording).

    Attributes
    ----------
    recording : int
        Index of the recording in the list given to :func:`fit_recordings`.
    t_start, t_end : float
        The stretch used [s].
    frequency : float
        Excitation frequency [Hz].
    inertance : float
        Apparent inertance ``b - k/w^2`` at this frequency, least squares [kg].
    damping : float
        Damping c at this frequency, least squares [N*s/m].
    friction : float
        Coulomb friction f_c at this frequency [N].
    dynamic_mass : float
        ``|F| / |xdd|`` at this frequency: the paper's m_i [kg].
    phase_force_vs_acceleration : float
        Phase of F against xdd [rad].
    n_samples : int
        Samples in the stretch.
    paper : PaperFit
        The paper's method on this stretch.
    """

    recording: int
    t_start: float
    t_end: float
    frequency: float
    inertance: float
    damping: float
    friction: float
    dynamic_mass: float
    phase_force_vs_acceleration: float
    n_samples: int
    paper: PaperFit

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        return {
            "recording": self.recording,
            "t_start_s": self.t_start,
            "t_end_s": self.t_end,
            "frequency_hz": self.frequency,
            "inertance_kg": self.inertance,
            "damping_Ns_per_m": self.damping,
            "friction_N": self.friction,
            "dynamic_mass_kg": self.dynamic_mass,
            "phase_force_vs_acceleration_deg": math.degrees(self.phase_force_vs_acceleration),
            "n_samples": self.n_samples,
        }


@dataclass(frozen=True)
class FitResult:
    """Least squares on ``F = b xdd + c xd + f_c sgn(xd) + F0 (+ k x)``, and the paper's method.

    Attributes
    ----------
    inertance : float
        b [kg]; at one frequency the apparent inertance ``b - k/w^2``.
    damping : float
        c [N*s/m].
    friction : float
        f_c, Coulomb friction [N].
    stiffness : float or None
        k [N/m]; None when the recording holds one frequency (not identifiable).
    force_offset : tuple of float
        F0 of each recording [N].
    stderr : dict
        Standard errors ``{"inertance", "damping", "friction", "stiffness"}`` (white-noise
        assumption; stiffness None when not fitted).
    ci95 : dict
        95 % intervals ``{name: (low, high)}``.
    r2 : float
        Coefficient of determination of the force model.
    residual_rms : float
        RMS of F minus the model [N].
    phase_force_vs_acceleration : float or None
        Phase of F against xdd at the excitation frequency [rad]; None for several frequencies.
    frequencies : tuple of FrequencyPoint
        One point per sinusoidal stretch; empty for a non-sinusoidal recording.
    paper : PaperFit or None
        The paper's method on the whole recording; None when it holds several frequencies.
    derivatives : tuple of str
        How xd, xdd were obtained for each recording: ``"sine"``, ``"stepped-sine"`` or ``"savgol"``.
    savgol_window : tuple of int
        Savitzky-Golay window of each recording [samples] (0 where not used).
    frequency : float or tuple of float
        Excitation frequency [Hz]; a tuple when there are several.
    n_samples : int
        Samples used in the least squares.
    warnings : tuple of str
        Everything the reader or the fit had to assume, drop or could not identify.
    """

    inertance: float
    damping: float
    friction: float
    stiffness: float | None
    force_offset: tuple[float, ...]
    stderr: dict
    ci95: dict
    r2: float
    residual_rms: float
    phase_force_vs_acceleration: float | None
    frequencies: tuple[FrequencyPoint, ...]
    paper: PaperFit | None
    derivatives: tuple[str, ...]
    savgol_window: tuple[int, ...]
    frequency: float | tuple[float, ...]
    n_samples: int
    warnings: tuple[str, ...]

    def cli_dict(self) -> dict[str, Any]:
        """The exact ``python -m core fit --json`` document (SI units; n1..n4 in m, rad/s, rad, m)."""
        paper_keys = ("inertance_kg", "n1", "n2", "n3", "n4", "delta1", "delta2")
        paper = self.paper.to_dict() if self.paper is not None else {}
        return {
            "inertance_kg": self.inertance,
            "damping_Ns_per_m": self.damping,
            "friction_N": self.friction,
            "stiffness_N_per_m": self.stiffness,
            "frequency_hz": list(self.frequency) if isinstance(self.frequency, tuple) else self.frequency,
            "r2": self.r2,
            "paper_method": {key: paper.get(key) for key in paper_keys},
            "warnings": list(self.warnings),
        }

    def to_dict(self) -> dict[str, Any]:
        """Everything, JSON-ready: the CLI document plus intervals, per-frequency points and notes."""
        out = self.cli_dict()
        out.update({
            "force_offset_N": list(self.force_offset),
            "stderr": dict(self.stderr),
            "ci95": {k: (list(v) if v is not None else None) for k, v in self.ci95.items()},
            "residual_rms_N": self.residual_rms,
            "phase_force_vs_acceleration_deg": (None if self.phase_force_vs_acceleration is None
                                                else math.degrees(self.phase_force_vs_acceleration)),
            "paper_method_full": self.paper.to_dict() if self.paper is not None else None,
            "frequencies": [p.to_dict() for p in self.frequencies],
            "derivatives": list(self.derivatives),
            "savgol_window": list(self.savgol_window),
            "n_samples": self.n_samples,
            "model": "F = b*xdd + c*xd + f_c*sgn(xd) + F0" + (" + k*x" if self.stiffness is not None else ""),
        })
        return out


@dataclass(frozen=True)
class FitCurves:
    """Measured and fitted signals of one recording, thinned for plotting (Fig. 7a, 7b).

    Attributes
    ----------
    t : numpy.ndarray
        Time [s].
    x, x_fit : numpy.ndarray
        Measured and fitted displacement [m].
    force : numpy.ndarray
        Measured force [N].
    force_model : numpy.ndarray
        Least-squares model of the force [N].
    force_paper : numpy.ndarray or None
        The paper's F0(t), Eq. (12) [N]; None for several frequencies.
    residual : numpy.ndarray
        ``force - force_model`` [N].
    velocity, acceleration : numpy.ndarray
        xd [m/s] and xdd [m/s^2] used in the fit (for the force-acceleration loop).
    used : numpy.ndarray
        True where the sample entered the least squares (stepped-sine transitions do not).
    """

    t: np.ndarray
    x: np.ndarray
    x_fit: np.ndarray
    force: np.ndarray
    force_model: np.ndarray
    force_paper: np.ndarray | None
    residual: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    used: np.ndarray

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of lists (already thinned)."""
        return {name: (None if getattr(self, name) is None else getattr(self, name).tolist())
                for name in self.__dataclass_fields__}


@dataclass(frozen=True)
class DynamicMassCurve:
    """Measured dynamic mass ``|F|/|xdd|`` per frequency, the fitted model and the ideal inerter.

    Attributes
    ----------
    frequency_points : numpy.ndarray
        Measured frequencies [Hz].
    dynamic_mass_points : numpy.ndarray
        Measured ``|F|/|xdd|`` (the paper's m_i at each frequency) [kg].
    inertance_points : numpy.ndarray
        Measured apparent inertance (in-phase part) [kg].
    frequency : numpy.ndarray
        Grid of the model curve [Hz].
    dynamic_mass_model : numpy.ndarray
        ``|b - k/w^2 - j c/w|`` of the fitted model (friction left out) [kg].
    ideal_inerter : float
        b of the fit: the flat line an ideal inerter would give [kg].
    """

    frequency_points: np.ndarray
    dynamic_mass_points: np.ndarray
    inertance_points: np.ndarray
    frequency: np.ndarray
    dynamic_mass_model: np.ndarray
    ideal_inerter: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict of lists."""
        return {name: (getattr(self, name).tolist() if isinstance(getattr(self, name), np.ndarray)
                       else getattr(self, name)) for name in self.__dataclass_fields__}


# --------------------------------------------------------------------------------------------------
# Sinusoid fitting, Eq. (7)
# --------------------------------------------------------------------------------------------------


def _wrap(angle: float, low: float = -math.pi) -> float:
    """``angle`` moved into ``(low, low + 2 pi]``."""
    return float(low + 2 * math.pi - ((low + 2 * math.pi - angle) % (2 * math.pi)))


def _solve_normal(columns: Sequence[np.ndarray], y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Least squares ``y ~ sum coef_i columns_i`` by column-scaled normal equations.

    Returns the coefficients, the residual and the inverse Gram matrix (for standard errors). The
    normal equations need only dot products: a million rows cost milliseconds, not a QR of the stack.
    """
    p = len(columns)
    gram = np.empty((p, p))
    for i in range(p):
        for j in range(i, p):
            gram[i, j] = gram[j, i] = float(columns[i] @ columns[j])
    rhs = np.array([float(col @ y) for col in columns])
    scale = np.sqrt(np.diag(gram))
    scale[scale == 0] = 1.0
    scaled = gram / np.outer(scale, scale)
    inv_scaled = np.linalg.pinv(scaled, rcond=1e-13, hermitian=True)
    coef = inv_scaled @ (rhs / scale) / scale
    resid = y.copy()
    for c, col in zip(coef, columns):
        resid -= c * col
    return coef, resid, inv_scaled / np.outer(scale, scale)


def _linear_sine(t: np.ndarray, y: np.ndarray, omega: float) -> tuple[np.ndarray, float]:
    """Coefficients ``(s, c, off)`` of ``s sin(w t) + c cos(w t) + off`` and the residual sum."""
    arg = omega * t
    coef, resid, _ = _solve_normal((np.sin(arg), np.cos(arg), np.ones_like(t)), y)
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
    return _fit_sine(np.asarray(t, dtype=float), np.asarray(y, dtype=float), omega)[0]


def _sine_basis(t: np.ndarray, omega: float) -> _Basis:
    t_mid = 0.5 * (t[0] + t[-1])
    arg = omega * (t - t_mid)  # centred time keeps the phase-frequency coupling small
    sin, cos = np.sin(arg), np.cos(arg)
    ones = np.ones_like(arg)
    gram = np.array([[sin @ sin, sin @ cos, sin.sum()],
                     [sin @ cos, cos @ cos, cos.sum()],
                     [sin.sum(), cos.sum(), float(arg.size)]])
    return _Basis(sin, cos, ones, np.linalg.pinv(gram, hermitian=True), float(t_mid), float(omega))


def _fit_sine(t: np.ndarray, y: np.ndarray, omega: float | None = None,
              basis: _Basis | None = None) -> tuple[SineFit, _Basis]:
    if basis is None:
        if omega is None:
            omega = _refine_omega(t - 0.5 * (t[0] + t[-1]), y, _initial_omega(t, y))
        basis = _sine_basis(t, omega)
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
        phase=_wrap(math.atan2(c, s) - basis.omega * basis.t_mid),
        offset=off,
        r2=1.0 - rss / tss if tss > 0 else 0.0,
        mae=float(np.mean(np.abs(resid))),
    )
    return sine, basis


@dataclass(frozen=True)
class _Basis:
    """``sin(w (t - t_mid))``, ``cos(w (t - t_mid))``: computed once, shared by x, F and derivatives."""

    sin: np.ndarray
    cos: np.ndarray
    ones: np.ndarray
    gram_inv: np.ndarray
    t_mid: float
    omega: float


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
        step, _, _ = _solve_normal((sin, cos, ones, tr * (s * cos - c * sin)),
                                   yr - (s * sin + c * cos + off))
        s, c, off, omega = s + step[0], c + step[1], off + step[2], omega + float(step[3])
        if abs(step[3]) < 1e-12 * omega:
            break
    return omega


def _paper_from_sines(force: np.ndarray, sine: SineFit, basis: _Basis) -> PaperFit:
    fs, _ = _fit_sine(basis.sin, force, basis=basis)
    n3 = _wrap(sine.phase, low=-2 * math.pi)
    # Eq. (12) writes F0 with a negative amplitude, as m_i xdd0 = -m_i n1 n2^2 sin(n2 t + n3) is.
    force_phase = _wrap(fs.phase - math.pi)
    accel_amplitude = sine.amplitude * sine.omega**2
    return PaperFit(
        n1=sine.amplitude,
        n2=sine.omega,
        n3=n3,
        n4=sine.offset,
        force_amplitude=-fs.amplitude,
        force_phase=force_phase,
        force_offset=fs.offset,
        delta1=sine.mae,
        delta2=fs.mae,
        inertance=fs.amplitude / accel_amplitude,
        phase_force_vs_acceleration=_wrap(force_phase - n3),
    )


def fit_paper(recording: Recording) -> PaperFit:
    """The paper's identification of the inertial mass, Eq. (7)-(12).

    Fits ``x0 = n1 sin(n2 t + n3) + n4`` (Eq. 7) and the force sinusoid at the same frequency
    (Eq. 12) by least squares, then ``m_i = |F0| / (n1 n2^2)`` from Eq. (10). Δ1, Δ2 (Eq. 8, 11) are
    the mean absolute residuals.

    Parameters
    ----------
    recording : Recording
        A recording of one sinusoidal excitation (SI units).

    Returns
    -------
    PaperFit
        n1 [m], n2 [rad/s], n3 [rad], n4 [m], Δ1 [m], Δ2 [N], m_i [kg].
    """
    sine, basis = _fit_sine(recording.t, recording.x)
    return _paper_from_sines(recording.force, sine, basis)


# --------------------------------------------------------------------------------------------------
# Kinematics: x, xd, xdd from the fitted displacement
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Kinematics:
    x: np.ndarray
    v: np.ndarray
    a: np.ndarray
    used: np.ndarray
    method: str
    window: int
    segments: tuple[tuple[slice, SineFit, _Basis], ...]  # sinusoidal stretches


def _sine_kinematics(sine: SineFit, basis: _Basis) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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


def _steps(recording: Recording) -> list[tuple[slice, SineFit, _Basis]]:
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
    out: list[tuple[slice, SineFit, _Basis]] = []
    for cycles in groups:
        inner = cycles[1:-1] if len(cycles) >= min_cycles + 2 else cycles
        if len(inner) < min_cycles:
            continue
        sl = slice(int(ups_arr[inner[0]]), int(ups_arr[inner[-1] + 1]))
        sine, basis = _fit_sine(t[sl], x[sl])
        if sine.r2 >= DEFAULTS["fitting.sine_r2_min"]:
            out.append((sl, sine, basis))
    return out


def _savgol_kinematics(recording: Recording, omega: float) -> _Kinematics:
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
    return _Kinematics(xs, v, a, used, "savgol-nonuniform" if uneven else "savgol", window, ())


def _kinematics(recording: Recording) -> _Kinematics:
    t = recording.t
    sine, basis = _fit_sine(t, recording.x)
    if sine.r2 >= DEFAULTS["fitting.sine_r2_min"]:
        x, v, a = _sine_kinematics(sine, basis)
        return _Kinematics(x, v, a, np.ones(t.size, dtype=bool), "sine", 0,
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
        return _Kinematics(x, v, a, used, "stepped-sine", 0, tuple(steps))
    return _savgol_kinematics(recording, sine.omega)


# --------------------------------------------------------------------------------------------------
# Least squares on the physical model
# --------------------------------------------------------------------------------------------------


def _lstsq(columns: list[np.ndarray], force: np.ndarray) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Coefficients, their standard errors, R2 and residual RMS of ``force ~ columns``."""
    coef, resid, gram_inv = _solve_normal(columns, force)
    rss = float(resid @ resid)
    dof = max(force.size - len(columns), 1)
    se = np.sqrt(np.clip(np.diag(gram_inv) * rss / dof, 0.0, None))
    centred = force - force.mean()
    tss = float(centred @ centred)
    r2 = 1.0 - rss / tss if tss > 0 else 0.0
    return coef, se, r2, math.sqrt(rss / force.size)


def _frequency_point(index: int, recording: Recording, sl: slice, sine: SineFit, basis: _Basis,
                     kin: _Kinematics, coef: np.ndarray | None = None) -> FrequencyPoint:
    t, force = recording.t[sl], recording.force[sl]
    if coef is None:
        v, a = kin.v[sl], kin.a[sl]
        coef, *_ = _lstsq([a, v, np.sign(v), basis.ones], force)
    paper = _paper_from_sines(force, sine, basis)
    return FrequencyPoint(
        recording=index,
        t_start=float(t[0]),
        t_end=float(t[-1]),
        frequency=sine.omega / (2 * math.pi),
        inertance=float(coef[0]),
        damping=float(coef[1]),
        friction=float(coef[2]),
        dynamic_mass=paper.inertance,
        phase_force_vs_acceleration=paper.phase_force_vs_acceleration,
        n_samples=int(t.size),
        paper=paper,
    )


def _distinct(values: Sequence[float], rel: float) -> list[float]:
    out: list[float] = []
    for v in sorted(values):
        if not out or v > out[-1] * (1 + rel):
            out.append(v)
    return out


def fit_recordings(recordings: Sequence[Recording]) -> FitResult:
    """Identify b, c, f_c (and k when possible) from one or several recordings.

    Least squares on ``F = b xdd + c xd + f_c sgn(xd) + F0 (+ k x)`` (one F0 per recording), with
    ``x, xd, xdd`` from the fitted displacement: the Eq. (7) sinusoid when x(t) is one, each step's
    sinusoid for a stepped sine, a Savitzky-Golay differentiator otherwise. k is fitted only when two or
    more frequencies are present (several steps or recordings, or a non-sinusoidal x(t) whose
    acceleration is not proportional to x); at one frequency k is None and b is ``b - k/w^2``.

    Parameters
    ----------
    recordings : sequence of Recording
        Recordings of the same device (SI units).

    Returns
    -------
    FitResult
        b [kg], c [N*s/m], f_c [N], k [N/m] or None, intervals, R2, residual RMS, per-frequency
        points, and the paper's method (Eq. 7-12) for a single one-frequency recording.
    """
    if not recordings:
        raise InerterLabError("no recording given; upload at least one file")
    warnings: list[str] = []
    multi = len(recordings) > 1
    for i, rec in enumerate(recordings):
        warnings.extend(f"{rec.name}: {w}" if multi else w for w in rec.warnings)
    kins = [_kinematics(rec) for rec in recordings]
    freqs = _distinct([sine.omega / (2 * math.pi) for kin in kins for _, sine, _ in kin.segments],
                      DEFAULTS["fitting.step_rel_tol"])
    general = [kin for kin in kins if kin.method.startswith("savgol")]
    separable = len(freqs) >= 2
    if general:
        for rec, kin in zip(recordings, kins):
            if kin.method.startswith("savgol"):
                warnings.append(
                    f"{rec.name + ': ' if multi else ''}the displacement is not one sinusoid; "
                    f"xd and xdd come from a Savitzky-Golay differentiator ({kin.window} samples)"
                )
                if kin.method == "savgol-nonuniform":
                    warnings.append("the sampling is not uniform; the differentiator assumes it is")
        xa = np.concatenate([kin.x[kin.used] - kin.x[kin.used].mean() for kin in kins])
        aa = np.concatenate([kin.a[kin.used] for kin in kins])
        rho = np.corrcoef(xa, aa)[0, 1] if np.std(aa) > 0 else 1.0
        separable = separable or (rho * rho < DEFAULTS["fitting.collinear_r2"])

    used = [kin.used for kin in kins]

    def stack(parts: list[np.ndarray]) -> np.ndarray:
        if len(parts) == 1 and used[0].all():
            return parts[0]  # one whole recording: no copy of a million samples
        return np.concatenate([part[u] for part, u in zip(parts, used)])

    force = stack([rec.force for rec in recordings])
    v = stack([kin.v for kin in kins])
    columns = [stack([kin.a for kin in kins]), v, np.sign(v)]
    names = ["inertance", "damping", "friction"]
    if separable:
        columns.append(stack([kin.x for kin in kins]))
        names.append("stiffness")
    else:
        f_txt = f"{freqs[0]:.4g} Hz" if freqs else "one frequency"
        warnings.append(
            f"one frequency ({f_txt}): stiffness k and inertance b cannot be told apart (k x = -k/w^2 xdd); "
            "k is not reported and b is the apparent inertance b - k/w^2; record two or more frequencies"
        )
    sizes = [int(np.count_nonzero(u)) for u in used]
    offsets = np.cumsum([0] + sizes)
    for i in range(len(recordings)):
        col = np.zeros(force.size)
        col[offsets[i]:offsets[i + 1]] = 1.0
        columns.append(col)
    coef, se, r2, rms = _lstsq(columns, force)
    single = len(recordings) == 1 and kins[0].method == "sine"
    points = [
        # One sinusoid in one recording: the per-frequency regression is the joint one, not redone.
        _frequency_point(i, rec, sl, sine, basis, kin, coef[:3] if single else None)
        for i, (rec, kin) in enumerate(zip(recordings, kins))
        for sl, sine, basis in kin.segments
    ]
    dof = max(force.size - len(columns), 1)
    tq = float(stats.t.ppf(0.975, dof))
    values = dict(zip(names, (float(c) for c in coef)))
    stderr = {name: float(s) for name, s in zip(names, se)}
    stderr.setdefault("stiffness", None)
    ci95 = {name: (values[name] - tq * stderr[name], values[name] + tq * stderr[name]) for name in names}
    ci95.setdefault("stiffness", None)

    paper: PaperFit | None = None
    phase: float | None = None
    if single:
        paper = points[0].paper
        phase = paper.phase_force_vs_acceleration
        frequency: float | tuple[float, ...] = points[0].frequency
        _compare_with_paper(paper, values, warnings)
    elif len(recordings) == 1 and kins[0].method.startswith("savgol"):
        sine, basis = _fit_sine(recordings[0].t, recordings[0].x)
        paper = _paper_from_sines(recordings[0].force, sine, basis)
        frequency = paper.frequency
        warnings.append(
            f"the paper's method (Eq. 7-12) assumes one sinusoid; the fit of Eq. (7) has "
            f"R2 = {sine.r2:.3f}, so its m_i is only indicative"
        )
    else:
        frequency = tuple(p.frequency for p in points)
        warnings.append(
            "several frequencies: the paper's method needs one sinusoid, so it is applied per frequency "
            "(dynamic mass in the per-frequency results), not to the whole data"
        )
    if values["inertance"] < 0:
        warnings.append("the fitted inertance is negative: check the sign of the force or displacement")
    return FitResult(
        inertance=values["inertance"],
        damping=values["damping"],
        friction=values["friction"],
        stiffness=values.get("stiffness"),
        force_offset=tuple(float(c) for c in coef[len(names):]),
        stderr=stderr,
        ci95=ci95,
        r2=r2,
        residual_rms=rms,
        phase_force_vs_acceleration=phase,
        frequencies=tuple(points),
        paper=paper,
        derivatives=tuple(kin.method for kin in kins),
        savgol_window=tuple(kin.window for kin in kins),
        frequency=frequency,
        n_samples=int(force.size),
        warnings=tuple(warnings),
    )


def _compare_with_paper(paper: PaperFit, values: dict[str, float], warnings: list[str]) -> None:
    """Say plainly when the amplitude ratio counted damping as inertance."""
    if paper.inertance > 0 and abs(values["inertance"] - paper.inertance) > 0.05 * paper.inertance:
        warnings.append(
            f"the paper's amplitude ratio gives m_i = {paper.inertance:.4g} kg but the in-phase part is "
            f"b = {values['inertance']:.4g} kg: F lags xdd by {-math.degrees(paper.phase_force_vs_acceleration):.1f} deg, "
            f"and the damping c = {values['damping']:.4g} N*s/m is counted as inertance by the ratio"
        )


def fit_recording(recording: Recording) -> FitResult:
    """Identify b, c, f_c (k when two or more frequencies) and the paper's m_i from one recording.

    See :func:`fit_recordings`; this is the one-file case.

    Parameters
    ----------
    recording : Recording
        Time [s], displacement [m], force [N].

    Returns
    -------
    FitResult
    """
    return fit_recordings([recording])


# --------------------------------------------------------------------------------------------------
# Plots and downloads
# --------------------------------------------------------------------------------------------------


def fitted_curves(recording: Recording, result: FitResult, index: int = 0,
                  max_points: int | None = None) -> FitCurves:
    """Measured and fitted x(t), F(t), residuals and kinematics of one recording, for plots.

    Parameters
    ----------
    recording : Recording
        The recording that was fitted (number ``index`` in the list given to :func:`fit_recordings`).
    result : FitResult
        The result of the fit.
    index : int
        Position of ``recording`` in the fitted list (selects its force offset).
    max_points : int, optional
        At most this many samples, evenly thinned; default ``DEFAULTS['fitting.plot_points']``.

    Returns
    -------
    FitCurves
        Arrays in SI units [s, m, N, m/s, m/s^2].
    """
    kin = _kinematics(recording)
    model = (result.inertance * kin.a + result.damping * kin.v + result.friction * np.sign(kin.v)
             + result.force_offset[index])
    if result.stiffness is not None:
        model = model + result.stiffness * kin.x
    paper = result.paper.force(recording.t) if result.paper is not None else None
    limit = DEFAULTS["fitting.plot_points"] if max_points is None else int(max_points)
    stride = max(1, math.ceil(recording.t.size / max(limit, 1)))
    pick = slice(None, None, stride)
    return FitCurves(
        t=recording.t[pick],
        x=recording.x[pick],
        x_fit=kin.x[pick],
        force=recording.force[pick],
        force_model=model[pick],
        force_paper=None if paper is None else paper[pick],
        residual=(recording.force - model)[pick],
        velocity=kin.v[pick],
        acceleration=kin.a[pick],
        used=kin.used[pick],
    )


def dynamic_mass_curve(result: FitResult, n: int = 200) -> DynamicMassCurve:
    """Measured dynamic mass per frequency against the fitted model and the ideal inerter.

    Parameters
    ----------
    result : FitResult
        A fit with at least one frequency point.
    n : int
        Points of the model curve.

    Returns
    -------
    DynamicMassCurve
        Points [Hz, kg], the model ``|b - k/w^2 - j c/w|`` on a grid [Hz, kg] and the ideal b [kg].
    """
    f_pts = np.array([p.frequency for p in result.frequencies])
    if f_pts.size:
        lo, hi = 0.5 * f_pts.min(), 1.5 * f_pts.max()
    else:
        lo, hi = 0.1, 10.0
    f = np.geomspace(lo, hi, n)
    w = 2 * math.pi * f
    k = result.stiffness or 0.0
    model = np.abs(result.inertance - k / w**2 - 1j * result.damping / w)
    return DynamicMassCurve(
        frequency_points=f_pts,
        dynamic_mass_points=np.array([p.dynamic_mass for p in result.frequencies]),
        inertance_points=np.array([p.inertance for p in result.frequencies]),
        frequency=f,
        dynamic_mass_model=model,
        ideal_inerter=result.inertance,
    )


def results_csv(result: FitResult) -> str:
    """The results of both methods as CSV text (for a download).

    Parameters
    ----------
    result : FitResult

    Returns
    -------
    str
        ``method,quantity,value,stderr,ci95_low,ci95_high,unit`` rows, then one row per frequency.
    """
    rows = ["method,quantity,value,stderr,ci95_low,ci95_high,unit"]

    def fmt(v: Any) -> str:
        return "" if v is None else f"{v:.10g}"

    for name, unit, value in (("inertance", "kg", result.inertance), ("damping", "N*s/m", result.damping),
                              ("friction", "N", result.friction), ("stiffness", "N/m", result.stiffness)):
        ci = result.ci95.get(name) or (None, None)
        rows.append(f"least_squares,{name},{fmt(value)},{fmt(result.stderr.get(name))},"
                    f"{fmt(ci[0])},{fmt(ci[1])},{unit}")
    rows.append(f"least_squares,r2,{fmt(result.r2)},,,,")
    rows.append(f"least_squares,residual_rms,{fmt(result.residual_rms)},,,,N")
    if result.paper is not None:
        p = result.paper
        for name, unit, value in (("inertance", "kg", p.inertance), ("n1", "m", p.n1), ("n2", "rad/s", p.n2),
                                  ("n3", "rad", p.n3), ("n4", "m", p.n4), ("delta1_mean_abs_error", "m", p.delta1),
                                  ("delta2_mean_abs_error", "N", p.delta2)):
            rows.append(f"paper_eq7_12,{name},{fmt(value)},,,,{unit}")
    for pt in result.frequencies:
        tag = f"frequency_{pt.frequency:.6g}_Hz"
        for name, unit, value in (("inertance", "kg", pt.inertance), ("damping", "N*s/m", pt.damping),
                                  ("friction", "N", pt.friction), ("dynamic_mass", "kg", pt.dynamic_mass)):
            rows.append(f"{tag},{name},{fmt(value)},,,,{unit}")
    return "\n".join(rows) + "\n"
