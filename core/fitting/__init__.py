"""Identifying inertance, damping and friction from rig recordings (Section 3, Eq. 7-12).

Two methods, side by side, each a ``fit_<method>`` function:

1. **The paper's method** (:func:`fit_paper`, Eq. 7-12): fit the sinusoid
   ``x0 = n1 sin(n2 t + n3) + n4`` to the displacement and a sinusoid of the same frequency to the force;
   the inertial mass is the amplitude ratio ``m_i = |F0| / (n1 n2^2)``. Whatever part of the force is
   not in phase with the acceleration (damping, friction) is counted as inertance. The
   :class:`PaperFit` it returns evaluates its own Eq. (9) and (12).
2. **Least squares on the physical model** (:func:`fit_least_squares`) of :mod:`core.fitting.model`,
   ``F = b xdd + c xd + f_c sgn(xd) + F0 (+ k x)``, with ``xd, xdd`` from the fitted displacement
   (analytic for sinusoids, a Savitzky-Golay differentiator otherwise). At one frequency ``k x`` and
   ``b xdd`` are the same signal up to a factor (``xdd = -w^2 x``): ``k`` is then reported as null and
   ``b`` is the apparent inertance ``b - k/w^2``. Two or more frequencies (a stepped sine, or several
   recordings) separate them and give ``b(f)``, ``c(f)`` and the dynamic mass against the ideal inerter.
   ``result.params()`` are exactly the keyword arguments of :func:`device_force`.

Δ1 and Δ2 (Eq. 8, 11) are sums of ``sqrt((x0 - x)^2) = |x0 - x|`` normalised by the interval: mean
*absolute* errors, although the paper calls them mean square errors. They are reported as such.

Modules: ``results`` (the frozen result objects), ``model`` (the force model), ``sine`` (Eq. 7),
``paper`` (the amplitude ratio, Eq. 10-12), ``kinematics`` (x, xd, xdd), ``least_squares``, ``export``
(curves for plots, the dynamic mass curve, the results CSV).
"""

from core.fitting.export import dynamic_mass_curve, fitted_curves, results_csv
from core.fitting.kinematics import split_by_frequency
from core.fitting.least_squares import fit_least_squares
from core.fitting.model import device_force, dynamic_mass, regressors
from core.fitting.paper import fit_paper
from core.fitting.results import (
    DELTA_NOTE,
    DynamicMassCurve,
    FitCurves,
    FitResult,
    FrequencyPoint,
    PaperFit,
    SineFit,
)
from core.fitting.sine import fit_sine

__all__ = [
    "DELTA_NOTE",
    "DynamicMassCurve",
    "FitCurves",
    "FitResult",
    "FrequencyPoint",
    "PaperFit",
    "SineFit",
    "device_force",
    "dynamic_mass",
    "dynamic_mass_curve",
    "fit_least_squares",
    "fit_paper",
    "fit_sine",
    "fitted_curves",
    "regressors",
    "results_csv",
    "split_by_frequency",
]
