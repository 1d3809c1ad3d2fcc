"""Pure figure builders of the fitting page: a ``core.fitting`` result object in, a ``go.Figure`` out.

Units on the axes are the rig's (ms or s, mm, N), as Fig. 7 of the paper prints them; the objects
handed in are SI.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from core.fitting import DynamicMassCurve, FitCurves, FitResult
from pages import _format as fmt
from pages import _theme as theme
from pages._figures import empty_figure

MEASURED = "#95a5a6"
LEAST_SQUARES = theme.COLOR_S2
PAPER = "#e67e22"
INERTER = theme.COLOR_S1

#: Recordings shorter than this are plotted in ms, like Fig. 7 [s].
_MS_BELOW = 5.0


def _time_axis(t: np.ndarray) -> tuple[np.ndarray, str]:
    """``t`` [s] in the unit a reader expects for its span, and the axis title."""
    span = float(t[-1] - t[0]) if t.size else 0.0
    if span < _MS_BELOW:
        return t * 1e3, "time t [ms]"
    return t, "time t [s]"


def _values(values) -> np.ndarray | list:
    """Long signals travel as float32 (7 digits, more than a plot shows): half the page's bytes."""
    if isinstance(values, np.ndarray) and values.size > 100:
        return values.astype(np.float32)
    return values


def _trace(x, y, name: str, mode: str, hover: str, **style) -> dict:
    return {"type": "scatter", "x": _values(x), "y": _values(y), "name": name, "mode": mode,
            "hovertemplate": hover, **style}


def _figure(traces: list[dict], x_title: str, y_title: str, legend_title: str = "", **layout) -> go.Figure:
    """A figure of the page: its traces, axis titles and the page's legend and margins."""
    settings = {
        # The legend goes under the x axis: the toolbar keeps the top edge, and a phone's width too.
        "margin": {"l": 60, "r": 15, "t": 30, "b": 40},
        "legend": {"orientation": "h", "y": -0.2, "yanchor": "top", "x": 0, "font": {"size": 12},
                   **({"title": {"text": legend_title}} if legend_title else {})},
        "xaxis": {"title": {"text": x_title}}, "yaxis": {"title": {"text": y_title}}, "hovermode": "closest",
    }
    return theme.figure(traces, settings | layout)


def _fitted_only(curves: FitCurves, values: np.ndarray) -> np.ndarray:
    """``values`` with gaps where the sample did not enter the fit (stepped-sine transitions)."""
    return np.where(curves.used, values, np.nan)


def displacement_figure(curves: FitCurves, title: str = "") -> go.Figure:
    """Fig. 7a: the measured displacement and the fitted x0(t) of Eq. (7), (9).

    Parameters
    ----------
    curves : FitCurves
        From :func:`core.fitting.fitted_curves` [s, m].
    title : str
        The legend's title (the file name).
    """
    t, t_title = _time_axis(curves.t)
    hover = "%{fullData.name}<br>t %{x:.4g}<br>x %{y:.5g} mm<extra></extra>"
    return _figure([
        _trace(t, curves.x * 1e3, "measured x", "markers", hover, marker={"color": MEASURED, "size": 3}),
        _trace(t, curves.x_fit * 1e3, "fitted x₀(t), Eq. (7)", "lines", hover,
               line={"color": LEAST_SQUARES, "width": 2}),
    ], t_title, "displacement x [mm]", legend_title=title)


def force_figure(curves: FitCurves, title: str = "") -> go.Figure:
    """Fig. 7b: the measured force, the least-squares model and the paper's F0(t) of Eq. (12).

    Parameters
    ----------
    curves : FitCurves
        From :func:`core.fitting.fitted_curves` [s, N].
    title : str
        The legend's title (the file name).
    """
    t, t_title = _time_axis(curves.t)
    hover = "%{fullData.name}<br>t %{x:.4g}<br>F %{y:.5g} N<extra></extra>"
    traces = [_trace(t, curves.force, "measured F", "markers", hover, marker={"color": MEASURED, "size": 3})]
    if curves.force_paper is not None:
        traces.append(_trace(t, curves.force_paper, "paper: F₀(t) sinusoid, Eq. (12)", "lines", hover,
                             line={"color": PAPER, "width": 2, "dash": "dash"}))
    traces.append(_trace(t, _fitted_only(curves, curves.force_model), "least squares: b ẍ + c ẋ + f_c sgn ẋ + F₀",
                         "lines", hover, line={"color": LEAST_SQUARES, "width": 2}))
    return _figure(traces, t_title, "force F [N]", legend_title=title)


def residual_figure(curves: FitCurves) -> go.Figure:
    """The force residuals of both methods: measured F minus the model, against time.

    Parameters
    ----------
    curves : FitCurves
        From :func:`core.fitting.fitted_curves` [s, N].
    """
    t, t_title = _time_axis(curves.t)
    hover = "%{fullData.name}<br>t %{x:.4g}<br>%{y:.4g} N<extra></extra>"
    traces = []
    if curves.force_paper is not None:
        traces.append(_trace(t, curves.force - curves.force_paper, "F − F₀(t) (paper, Eq. 12)", "lines", hover,
                             line={"color": PAPER, "width": 1}))
    traces.append(_trace(t, _fitted_only(curves, curves.residual), "F − least-squares model", "lines", hover,
                         line={"color": LEAST_SQUARES, "width": 1.2}))
    return _figure(traces, t_title, "force residual [N]")


def loop_figure(curves: FitCurves, result: FitResult, index: int = 0) -> go.Figure:
    """The force–acceleration loop: an ideal inerter is a line F = b ẍ, damping opens it into an ellipse.

    Parameters
    ----------
    curves : FitCurves
        From :func:`core.fitting.fitted_curves` [m/s², N].
    result : FitResult
        The fit (b [kg], F0 [N], and the paper's m_i [kg] when there is one).
    index : int
        Position of the plotted recording in the fit (selects its F0).
    """
    used = curves.used
    acc, force, model = curves.acceleration[used], curves.force[used], curves.force_model[used]
    offset = result.force_offset[index]
    hover = "%{fullData.name}<br>ẍ %{x:.4g} m/s²<br>F %{y:.5g} N<extra></extra>"
    ends = np.array([acc.min(), acc.max()]) if acc.size else np.array([0.0, 0.0])
    traces = [
        _trace(acc, force, "measured F against ẍ", "markers", hover, marker={"color": MEASURED, "size": 3}),
        _trace(acc, model, "least-squares model", "lines", hover, line={"color": LEAST_SQUARES, "width": 2}),
        _trace(ends, result.inertance * ends + offset,
               f"ideal inerter b ẍ, b = {fmt.quantity(result.inertance, 'kg')}", "lines", hover,
               line={"color": INERTER, "width": 2}),
    ]
    if result.paper is not None:
        traces.append(_trace(ends, result.paper.inertance * ends + offset,
                             f"paper's ratio m_i ẍ, m_i = {fmt.quantity(result.paper.inertance, 'kg')}", "lines",
                             hover, line={"color": PAPER, "width": 2, "dash": "dash"}))
    return _figure(traces, "acceleration ẍ [m/s²]", "force F [N]")


#: The two panels of :func:`frequency_figure` side by side (as make_subplots(1, 2, spacing 0.14) sets them).
_PANELS = ((0.0, 0.43), (0.57, 1.0))


def frequency_figure(result: FitResult) -> go.Figure:
    """b(f) and c(f): the in-phase and the quadrature part of the force at each frequency.

    Parameters
    ----------
    result : FitResult
        A fit with per-frequency points (``result.frequencies``) [Hz, kg, N·s/m].
    """
    points = result.frequencies
    f = [p.frequency for p in points]
    hover = "%{x:.4g} Hz<br>%{y:.5g}<extra></extra>"
    panels = (
        ("apparent inertance b − k/ω² [kg]", "b(f), per frequency", [p.inertance for p in points], LEAST_SQUARES,
         f"joint fit b = {fmt.quantity(result.inertance, 'kg')}", result.inertance),
        ("damping c [N·s/m]", "c(f), per frequency", [p.damping for p in points], PAPER,
         f"joint fit c = {fmt.quantity(result.damping)}", result.damping),
    )
    traces, shapes, annotations, layout = [], [], [], {}
    for k, ((lo, hi), (heading, name, values, color, joint, level)) in enumerate(zip(_PANELS, panels), start=1):
        x, y = ("x", "y") if k == 1 else (f"x{k}", f"y{k}")
        traces.append(_trace(f, values, name, "markers+lines", hover, marker={"color": color, "size": 9},
                             line={"color": color, "width": 1}, xaxis=x, yaxis=y))
        layout[f"xaxis{'' if k == 1 else k}"] = {"domain": [lo, hi], "anchor": y,
                                                 "title": {"text": "frequency f [Hz]"}}
        layout[f"yaxis{'' if k == 1 else k}"] = {"domain": [0.0, 1.0], "anchor": x}
        shapes.append({"type": "line", "xref": f"{x} domain", "x0": 0, "x1": 1, "yref": y, "y0": level, "y1": level,
                       "line": {"color": INERTER, "dash": "dot"}})
        annotations += [
            {"text": heading, "x": (lo + hi) / 2, "xref": "paper", "xanchor": "center", "y": 1.0, "yref": "paper",
             "yanchor": "bottom", "showarrow": False, "font": {"size": 12}},
            {"text": joint, "x": 1, "xref": f"{x} domain", "xanchor": "right", "y": level, "yref": y,
             "yanchor": "top", "showarrow": False, "font": {"size": 12}},
        ]
    return _figure(traces, "frequency f [Hz]", "", showlegend=False, margin={"l": 60, "r": 15, "t": 60, "b": 40},
                   shapes=shapes, annotations=annotations, **layout)


def dynamic_mass_figure(curve: DynamicMassCurve) -> go.Figure:
    """Measured dynamic mass |F|/|ẍ| per frequency against the fitted model and the ideal inerter.

    Parameters
    ----------
    curve : DynamicMassCurve
        From :func:`core.fitting.dynamic_mass_curve` [Hz, kg].
    """
    hover = "%{fullData.name}<br>%{x:.4g} Hz<br>%{y:.5g} kg<extra></extra>"
    return _figure([
        _trace(curve.frequency, curve.dynamic_mass_model, "model |b − k/ω² − j c/ω| (friction left out)", "lines",
               hover, line={"color": LEAST_SQUARES, "width": 2}),
        _trace(curve.frequency, np.full(curve.frequency.shape, curve.ideal_inerter),
               f"ideal inerter b = {fmt.quantity(curve.ideal_inerter, 'kg')}", "lines", hover,
               line={"color": INERTER, "width": 2, "dash": "dot"}),
        _trace(curve.frequency_points, curve.dynamic_mass_points, "measured |F|/|ẍ| (the paper's m_i)", "markers",
               hover, marker={"color": PAPER, "size": 10, "symbol": "diamond"}),
        _trace(curve.frequency_points, curve.inertance_points, "measured in-phase part", "markers", hover,
               marker={"color": LEAST_SQUARES, "size": 9, "symbol": "circle-open", "line": {"width": 2}}),
    ], "frequency f [Hz]", "mass [kg]",
        # The model curve spans half to one and a half times the measured band: log spreads it evenly.
        xaxis={"title": {"text": "frequency f [Hz]"}, "type": "log"})


#: The page's six figures, by the name :func:`fit_figures` gives them.
FIGURES = ("displacement", "force", "residual", "loop", "frequency", "dynamic_mass")


def fit_figures(outcome) -> dict[str, go.Figure]:
    """All six figures of a fit (a ``pages._fitting_model.FitOutcome``), by the names of :data:`FIGURES`."""
    curves, result = outcome.curves, outcome.result
    several = len(result.frequencies) > 1
    return {
        "displacement": displacement_figure(curves, outcome.title),
        "force": force_figure(curves, outcome.title),
        "residual": residual_figure(curves),
        "loop": loop_figure(curves, result, outcome.index),
        "frequency": frequency_figure(result) if several else empty_figure(
            "b(f) and c(f) need several frequencies:<br>a stepped sine, or several files ticked together"),
        "dynamic_mass": dynamic_mass_figure(outcome.dynamic),
    }


def empty_figures(message: str) -> dict[str, go.Figure]:
    """Six blank figures carrying ``message`` (once every file is removed)."""
    return {name: empty_figure(message) for name in FIGURES}
