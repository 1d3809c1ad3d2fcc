"""The paper's identification: the amplitude ratio ``m_i = |F0| / (n1 n2^2)``, Eq. (7)-(12)."""

from __future__ import annotations

import math

import numpy as np

from core.fitting._linalg import wrap
from core.fitting.results import PaperFit, SineFit
from core.fitting.sine import Basis, fit_sine_basis
from core.recording import Recording


def paper_from_sines(force: np.ndarray, sine: SineFit, basis: Basis) -> PaperFit:
    """Eq. (10)-(12) from the displacement sinusoid ``sine`` (Eq. 7) and the force [N] on its basis."""
    fs, _ = fit_sine_basis(basis.sin, force, basis=basis)
    n3 = wrap(sine.phase, low=-2 * math.pi)
    # Eq. (12) writes F0 with a negative amplitude, as m_i xdd0 = -m_i n1 n2^2 sin(n2 t + n3) is.
    force_phase = wrap(fs.phase - math.pi)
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
        phase_force_vs_acceleration=wrap(force_phase - n3),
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
    sine, basis = fit_sine_basis(recording.t, recording.x)
    return paper_from_sines(recording.force, sine, basis)
