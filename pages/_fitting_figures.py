"""Pure figure builders of the fitting page: a ``core.fitting`` result object in, a ``go.Figure`` out.

Units on the axes are the rig's (ms or s, mm, N), as Fig. 7 of the paper prints them; the objects
handed in are SI.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

from core.fitting import DynamicMassCurve, FitCurves, FitResult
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


def _style(fig: go.Figure, x_title: str, y_title: str, **extra) -> go.Figure:
    for trace in fig.data:
        # Long signals travel as float32 (7 digits, more than a plot shows): half the page's bytes.
        for axis in ("x", "y"):
            values = getattr(trace, axis)
            if isinstance(values, np.ndarray) and values.size > 100:
                setattr(trace, axis, values.astype(np.float32))
    settings = {
        # The legend goes under the x axis: the toolbar keeps the top edge, and a phone's width too.
        "margin": {"l": 60, "r": 15, "t": 30, "b": 40},
        "legend": {"orientation": "h", "y": -0.2, "yanchor": "top", "x": 0, "font": {"size": 12}},
        "xaxis_title": x_title, "yaxis_title": y_title, "hovermode": "closest",
    }
    return theme.apply(fig, **(settings | extra))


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
    fig = go.Figure()
    fig.add_scatter(x=t, y=curves.x * 1e3, name="measured x", mode="markers",
                    marker={"color": MEASURED, "size": 3})
    fig.add_scatter(x=t, y=curves.x_fit * 1e3, name="fitted x₀(t), Eq. (7)", mode="lines",
                    line={"color": LEAST_SQUARES, "width": 2})
    fig.update_traces(hovertemplate="%{fullData.name}<br>t %{x:.4g}<br>x %{y:.5g} mm<extra></extra>")
    return _style(fig, t_title, "displacement x [mm]", legend_title_text=title)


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
    fig = go.Figure()
    fig.add_scatter(x=t, y=curves.force, name="measured F", mode="markers", marker={"color": MEASURED, "size": 3})
    if curves.force_paper is not None:
        fig.add_scatter(x=t, y=curves.force_paper, name="paper: F₀(t) sinusoid, Eq. (12)", mode="lines",
                        line={"color": PAPER, "width": 2, "dash": "dash"})
    fig.add_scatter(x=t, y=_fitted_only(curves, curves.force_model), name="least squares: b ẍ + c ẋ + f_c sgn ẋ + F₀", mode="lines",
                    line={"color": LEAST_SQUARES, "width": 2})
    fig.update_traces(hovertemplate="%{fullData.name}<br>t %{x:.4g}<br>F %{y:.5g} N<extra></extra>")
    return _style(fig, t_title, "force F [N]", legend_title_text=title)


def residual_figure(curves: FitCurves) -> go.Figure:
    """The force residuals of both methods: measured F minus the model, against time.

    Parameters
    ----------
    curves : FitCurves
        From :func:`core.fitting.fitted_curves` [s, N].
    """
    t, t_title = _time_axis(curves.t)
    fig = go.Figure()
    if curves.force_paper is not None:
        fig.add_scatter(x=t, y=curves.force - curves.force_paper, name="F − F₀(t) (paper, Eq. 12)",
                        mode="lines", line={"color": PAPER, "width": 1})
    fig.add_scatter(x=t, y=_fitted_only(curves, curves.residual), name="F − least-squares model", mode="lines",
                    line={"color": LEAST_SQUARES, "width": 1.2})
    fig.update_traces(hovertemplate="%{fullData.name}<br>t %{x:.4g}<br>%{y:.4g} N<extra></extra>")
    return _style(fig, t_title, "force residual [N]")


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
    fig = go.Figure()
    fig.add_scatter(x=acc, y=force, name="measured F against ẍ", mode="markers",
                    marker={"color": MEASURED, "size": 3})
    fig.add_scatter(x=acc, y=model, name="least-squares model", mode="lines",
                    line={"color": LEAST_SQUARES, "width": 2})
    ends = np.array([acc.min(), acc.max()]) if acc.size else np.array([0.0, 0.0])
    fig.add_scatter(x=ends, y=result.inertance * ends + offset, name=f"ideal inerter b ẍ, b = {result.inertance:.4g} kg",
                    mode="lines", line={"color": INERTER, "width": 2})
    if result.paper is not None:
        fig.add_scatter(x=ends, y=result.paper.inertance * ends + offset,
                        name=f"paper's ratio m_i ẍ, m_i = {result.paper.inertance:.4g} kg", mode="lines",
                        line={"color": PAPER, "width": 2, "dash": "dash"})
    fig.update_traces(hovertemplate="%{fullData.name}<br>ẍ %{x:.4g} m/s²<br>F %{y:.5g} N<extra></extra>")
    return _style(fig, "acceleration ẍ [m/s²]", "force F [N]")


def frequency_figure(result: FitResult) -> go.Figure:
    """b(f) and c(f): the in-phase and the quadrature part of the force at each frequency.

    Parameters
    ----------
    result : FitResult
        A fit with per-frequency points (``result.frequencies``) [Hz, kg, N·s/m].
    """
    points = result.frequencies
    f = [p.frequency for p in points]
    fig = make_subplots(rows=1, cols=2, horizontal_spacing=0.14,
                        subplot_titles=("apparent inertance b − k/ω² [kg]", "damping c [N·s/m]"))
    fig.add_scatter(x=f, y=[p.inertance for p in points], name="b(f), per frequency", mode="markers+lines",
                    marker={"color": LEAST_SQUARES, "size": 9}, line={"color": LEAST_SQUARES, "width": 1},
                    row=1, col=1)
    fig.add_scatter(x=f, y=[p.damping for p in points], name="c(f), per frequency", mode="markers+lines",
                    marker={"color": PAPER, "size": 9}, line={"color": PAPER, "width": 1}, row=1, col=2)
    fig.add_hline(y=result.inertance, line={"color": INERTER, "dash": "dot"}, row=1, col=1,
                  annotation_text=f"joint fit b = {result.inertance:.4g} kg", annotation_position="bottom right")
    fig.add_hline(y=result.damping, line={"color": INERTER, "dash": "dot"}, row=1, col=2,
                  annotation_text=f"joint fit c = {result.damping:.4g}", annotation_position="bottom right")
    fig.update_traces(hovertemplate="%{x:.4g} Hz<br>%{y:.5g}<extra></extra>")
    fig = _style(fig, "", "", showlegend=False, margin={"l": 60, "r": 15, "t": 60, "b": 40})
    fig.update_xaxes(title_text="frequency f [Hz]")
    fig.update_annotations(font_size=12)
    return fig


def dynamic_mass_figure(curve: DynamicMassCurve) -> go.Figure:
    """Measured dynamic mass |F|/|ẍ| per frequency against the fitted model and the ideal inerter.

    Parameters
    ----------
    curve : DynamicMassCurve
        From :func:`core.fitting.dynamic_mass_curve` [Hz, kg].
    """
    fig = go.Figure()
    fig.add_scatter(x=curve.frequency, y=curve.dynamic_mass_model, name="model |b − k/ω² − j c/ω| (friction left out)",
                    mode="lines", line={"color": LEAST_SQUARES, "width": 2})
    fig.add_scatter(x=curve.frequency, y=np.full(curve.frequency.shape, curve.ideal_inerter),
                    name=f"ideal inerter b = {curve.ideal_inerter:.4g} kg", mode="lines",
                    line={"color": INERTER, "width": 2, "dash": "dot"})
    fig.add_scatter(x=curve.frequency_points, y=curve.dynamic_mass_points,
                    name="measured |F|/|ẍ| (the paper's m_i)", mode="markers",
                    marker={"color": PAPER, "size": 10, "symbol": "diamond"})
    fig.add_scatter(x=curve.frequency_points, y=curve.inertance_points, name="measured in-phase part",
                    mode="markers", marker={"color": LEAST_SQUARES, "size": 9, "symbol": "circle-open",
                                            "line": {"width": 2}})
    fig.update_traces(hovertemplate="%{fullData.name}<br>%{x:.4g} Hz<br>%{y:.5g} kg<extra></extra>")
    fig = _style(fig, "frequency f [Hz]", "mass [kg]")
    # The model curve spans half to one and a half times the measured band: log spreads it evenly.
    fig.update_xaxes(type="log")
    return fig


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
