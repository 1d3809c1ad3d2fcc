"""What the page plots and downloads: fitted curves, the dynamic mass against frequency, a results CSV."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from core.defaults import DEFAULTS
from core.fitting.kinematics import kinematics
from core.fitting.model import device_force, dynamic_mass
from core.fitting.results import DynamicMassCurve, FitCurves, FitResult
from core.recording import Recording


def fitted_curves(recording: Recording, result: FitResult, index: int = 0,
                  max_points: int | None = None) -> FitCurves:
    """Measured and fitted x(t), F(t), residuals and kinematics of one recording, for plots.

    Parameters
    ----------
    recording : Recording
        The recording that was fitted (number ``index`` in the list given to :func:`core.fitting.fit_least_squares`).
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
    kin = kinematics(recording)
    model = device_force(kin.x, kin.v, kin.a, **result.params(index))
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
    params = result.params()
    model = np.abs(dynamic_mass(f, params["b"], params["c"], params["k"]))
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
