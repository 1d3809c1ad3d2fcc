"""The result objects of the fit: frozen dataclasses, each with one lossless ``to_dict()`` (SI units).

Keys carry their unit (``inertance_kg``, ``phase_force_vs_acceleration_rad``); a front end picks and
renames what it shows (the CLI's ``--json`` document is made from these in ``core/cli/fit.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from core.fitting.model import model_text
from core.recording import unit_factor

DELTA_NOTE = (
    "delta1 and delta2 are mean absolute errors (Eq. 8 and 11 sum |x0 - x| and |F0 - F|); "
    "the paper calls them mean square errors"
)


@dataclass(frozen=True)
class SineFit:
    """``y = amplitude sin(omega t + phase) + offset`` (the form of Eq. 7), fitted by least squares.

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
        """Every attribute, JSON-ready."""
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
        """Every attribute, JSON-ready (SI units), with the frequency, the units and the note on Δ."""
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
            "phase_force_vs_acceleration_rad": self.phase_force_vs_acceleration,
            "units": {"n1": "m", "n2": "rad/s", "n3": "rad", "n4": "m", "delta1": "m", "delta2": "N"},
            "note": DELTA_NOTE,
        }


@dataclass(frozen=True)
class FrequencyPoint:
    """The fit at one excitation frequency (one sinusoidal stretch of a recording).

    Attributes
    ----------
    recording : int
        Index of the recording in the list given to :func:`core.fitting.fit_least_squares`.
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
        """Every attribute, JSON-ready (SI units), the paper's method on the stretch included."""
        return {
            "recording": self.recording,
            "t_start_s": self.t_start,
            "t_end_s": self.t_end,
            "frequency_hz": self.frequency,
            "inertance_kg": self.inertance,
            "damping_Ns_per_m": self.damping,
            "friction_N": self.friction,
            "dynamic_mass_kg": self.dynamic_mass,
            "phase_force_vs_acceleration_rad": self.phase_force_vs_acceleration,
            "n_samples": self.n_samples,
            "paper_method": self.paper.to_dict(),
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

    def params(self, index: int = 0) -> dict[str, float]:
        """The keyword arguments of :func:`core.fitting.model.device_force` for recording ``index``.

        ``device_force(x, xd, xdd, **result.params())`` is the fitted force [N]; k is 0 when it was
        not identifiable (b is then the apparent inertance ``b - k/w^2``).
        """
        return {"b": self.inertance, "c": self.damping, "f_c": self.friction,
                "k": 0.0 if self.stiffness is None else self.stiffness, "F0": self.force_offset[index]}

    def to_dict(self) -> dict[str, Any]:
        """Every attribute, JSON-ready (SI units), with the model the numbers belong to."""
        return {
            "inertance_kg": self.inertance,
            "damping_Ns_per_m": self.damping,
            "friction_N": self.friction,
            "stiffness_N_per_m": self.stiffness,
            "frequency_hz": list(self.frequency) if isinstance(self.frequency, tuple) else self.frequency,
            "r2": self.r2,
            "paper_method": self.paper.to_dict() if self.paper is not None else None,
            "warnings": list(self.warnings),
            "force_offset_N": list(self.force_offset),
            "stderr": dict(self.stderr),
            "ci95": {k: (list(v) if v is not None else None) for k, v in self.ci95.items()},
            "residual_rms_N": self.residual_rms,
            "phase_force_vs_acceleration_rad": self.phase_force_vs_acceleration,
            "frequencies": [p.to_dict() for p in self.frequencies],
            "derivatives": list(self.derivatives),
            "savgol_window": list(self.savgol_window),
            "n_samples": self.n_samples,
            "model": model_text(self.stiffness is not None),
        }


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

