"""The force model of a device on the rig, written once:

    F = b xdd + c xd + f_c sgn(xd) + k x + F0

an inerter ``b`` [kg], a viscous damper ``c`` [N*s/m], Coulomb friction ``f_c`` [N], a spring ``k``
[N/m] and the load cell's offset ``F0`` [N] in parallel. The least squares regress the measured force
on :func:`regressors`, the plots and the example files evaluate :func:`device_force`, and the
dynamic mass plot draws :func:`dynamic_mass` of the same parameters.
"""

from __future__ import annotations

import numpy as np

#: The model's parameters in the order of :func:`regressors` (the offset ``F0`` is separate).
PARAMS = ("b", "c", "f_c", "k")


def regressors(x: np.ndarray, xd: np.ndarray, xdd: np.ndarray, names: tuple[str, ...] = PARAMS) -> list[np.ndarray]:
    """The signal each parameter multiplies, in the order of ``names``.

    Parameters
    ----------
    x, xd, xdd : numpy.ndarray
        Displacement [m], velocity [m/s] and acceleration [m/s^2].
    names : tuple of str
        A selection of :data:`PARAMS` (``("b", "c", "f_c")`` leaves the spring out).

    Returns
    -------
    list of numpy.ndarray
        ``xdd`` for b, ``xd`` for c, ``sgn(xd)`` for f_c, ``x`` for k (the arrays themselves, no copy).
    """
    signals = {"b": lambda: xdd, "c": lambda: xd, "f_c": lambda: np.sign(xd), "k": lambda: x}
    return [signals[name]() for name in names]


def device_force(x: np.ndarray, xd: np.ndarray, xdd: np.ndarray, b: float, c: float, f_c: float = 0.0,
                 k: float = 0.0, F0: float = 0.0) -> np.ndarray:  # noqa: N803 - the paper's symbol
    """``F = b xdd + c xd + f_c sgn(xd) + k x + F0`` [N].

    Parameters
    ----------
    x, xd, xdd : numpy.ndarray
        Displacement [m], velocity [m/s] and acceleration [m/s^2].
    b : float
        Inertance [kg].
    c : float
        Viscous damping [N*s/m].
    f_c : float
        Coulomb friction [N].
    k : float
        Stiffness [N/m].
    F0 : float
        Force offset [N].

    Returns
    -------
    numpy.ndarray
        The force [N]; ``FitResult.params()`` gives the fitted parameters as these keywords.
    """
    force = b * xdd
    for value, signal in zip((c, f_c, k), regressors(x, xd, xdd, PARAMS[1:])):
        force = force + value * signal
    return force + F0


def dynamic_mass(frequency: np.ndarray, b: float, c: float, k: float = 0.0) -> np.ndarray:
    """``F / xdd`` of the linear part at each frequency: ``b - k/w^2 - j c/w`` [kg] (complex).

    Friction is left out (its fundamental depends on the amplitude); ``abs()`` of this is the dynamic
    mass ``|F|/|xdd|`` that the paper's amplitude ratio measures at one frequency.

    Parameters
    ----------
    frequency : numpy.ndarray
        Frequency [Hz], > 0.
    b, c, k : float
        Inertance [kg], damping [N*s/m], stiffness [N/m].
    """
    w = 2 * np.pi * np.asarray(frequency, dtype=float)
    return b - k / w**2 - 1j * c / w


def model_text(stiffness: bool = True) -> str:
    """The model as plain text, with or without the spring term."""
    return "F = b*xdd + c*xd + f_c*sgn(xd) + F0" + (" + k*x" if stiffness else "")
