"""Pure figure builders: a result object (or its ``to_dict()``) in, a figure out. No callbacks here.

The explorer's figure is redrawn on every slider move, so it is a plain dict with float32 typed
arrays (``{"dtype": "f4", "bdata": ...}``, which plotly.js decodes): building a ``go.Figure`` would
validate every property on each call and cost more than the maths. The other figures are drawn
once per run and use ``go.Figure``.
"""

from __future__ import annotations

import base64
from collections.abc import Mapping, Sequence

import numpy as np
import plotly.graph_objects as go

from pages import _format as fmt
from pages import _theme as theme
from pages._explorer_model import ExplorerView
# Kept for the figure modules that still import the style from here (fitting, topology, devices).
from pages._theme import COLOR_S1, COLOR_S2, FONT, GRID  # noqa: F401

def graph_config(filename: str) -> dict:
    """dcc.Graph ``config``: the toolbar's camera saves ``<filename>.png`` (pages add an SVG button)."""
    return {
        "displaylogo": False,
        "toImageButtonOptions": {"format": "png", "scale": 2, "filename": filename},
        "modeBarButtonsToRemove": ["lasso2d", "select2d"],
    }


def typed_array(values: np.ndarray) -> dict:
    """``values`` as a plotly.js typed array of float32 (7 significant digits, 4 bytes a number)."""
    data = np.ascontiguousarray(values, dtype="<f4")
    return {"dtype": "f4", "bdata": base64.b64encode(data.tobytes()).decode("ascii")}


def _peak_label(name: str, peak) -> str:
    return f"{name} = {fmt.peak_of(peak, f_peak=True)}"


def explorer_figure(view: ExplorerView, log_x: bool = False, log_y: bool = False) -> dict:
    """DMF of S1 and S2 on one figure, the band peaks marked (Eq. 17, Eq. 20, Eq. 21).

    Parameters
    ----------
    view : ExplorerView
        Curves [Hz, -] and peaks.
    log_x, log_y : bool
        Logarithmic frequency / DMF axis.

    Returns
    -------
    dict
        A plotly figure as a dict (``data``, ``layout``).
    """
    data = [
        {"type": "scatter", "mode": "lines", "name": "S1: spring + damper", "x": typed_array(view.f_hz),
         "y": typed_array(view.dmf1), "line": {"color": COLOR_S1, "width": 2, "dash": "dash"},
         "hovertemplate": "S1<br>%{x:.3f} Hz<br>DMF %{y:.4f}<extra></extra>"},
        {"type": "scatter", "mode": "lines", "name": "S2: + two-terminal mass", "x": typed_array(view.f_hz),
         "y": typed_array(view.dmf2), "line": {"color": COLOR_S2, "width": 2.5},
         "hovertemplate": "S2<br>%{x:.3f} Hz<br>DMF %{y:.4f}<extra></extra>"},
    ]
    for name, peak, color in (("J1", view.peak1, COLOR_S1), ("J2", view.peak2, COLOR_S2)):
        if peak.unbounded:
            continue
        data.append({
            "type": "scatter", "mode": "markers", "name": _peak_label(name, peak),
            "x": [round(peak.f_peak_hz, 5)], "y": [round(peak.J, 6)],
            "marker": {"color": color, "size": 11, "symbol": "diamond", "line": {"color": "white", "width": 1.5}},
            "hovertemplate": f"band peak {name}<br>%{{x:.3f}} Hz<br>DMF %{{y:.4f}}<extra></extra>",
        })
    layout = {
        "template": theme.TEMPLATE_JSON,
        "margin": {"l": 60, "r": 20, "t": 30, "b": 55},
        "xaxis": theme.axis("frequency f [Hz]", log_x),
        "yaxis": theme.axis("DMF |x₂/x₀| [-]", log_y),
        # Inside, top right: the curves fall off there, and the toolbar keeps the top edge.
        "legend": {"x": 0.99, "xanchor": "right", "y": 0.98, "yanchor": "top", "borderwidth": 1},
        "hovermode": "closest",
        # Keeps a user's zoom while sliders move; a change of axis type resets it.
        "uirevision": f"{log_x}-{log_y}",
    }
    return {"data": data, "layout": layout}


def empty_figure(message: str) -> go.Figure:
    """A blank figure carrying ``message`` in its middle (before a run or a fit)."""
    fig = go.Figure()
    fig.add_annotation(text=message, showarrow=False, x=0.5, y=0.5, xref="paper", yref="paper",
                       font={"color": theme.MUTED, "size": 14})
    fig.update_xaxes(visible=False)
    fig.update_yaxes(visible=False)
    return theme.apply(fig, margin={"l": 10, "r": 10, "t": 10, "b": 10})


def _layout(fig: go.Figure, x_title: str, y_title: str, **extra) -> go.Figure:
    settings = {
        "legend": {"orientation": "h", "y": 1.02, "yanchor": "bottom", "x": 0},
        "xaxis_title": x_title, "yaxis_title": y_title,
    }
    return theme.apply(fig, **(settings | extra))


def fig9_figure(table: Mapping) -> go.Figure:
    """Fig. 9: the optimised J1 and J2 against k2, with J at the paper's printed parameters.

    Parameters
    ----------
    table : dict
        ``Table2Result.to_dict()``.
    """
    rows = table["rows"]
    k2 = [r["k2"] / 1e3 for r in rows]
    fig = go.Figure()
    fig.add_scatter(x=k2, y=[r["J1"] for r in rows], name="J1, S1 optimised", mode="lines+markers",
                    line={"color": COLOR_S1, "dash": "dash"}, marker={"size": 9})
    fig.add_scatter(x=k2, y=[r["J2"] for r in rows], name="J2, S2 optimised", mode="lines+markers",
                    line={"color": COLOR_S2}, marker={"size": 9})
    fig.add_scatter(x=k2, y=[r["paper"]["J1"] for r in rows], name="J1 at Tab. 2's c", mode="markers",
                    marker={"color": COLOR_S1, "symbol": "x-thin-open", "size": 12, "line": {"width": 2}})
    fig.add_scatter(x=k2, y=[r["paper"]["J2"] for r in rows], name="J2 at Tab. 2's c, m_i", mode="markers",
                    marker={"color": COLOR_S2, "symbol": "x-thin-open", "size": 12, "line": {"width": 2}})
    fig.update_traces(hovertemplate="k2 %{x:.0f} kN/m<br>J %{y:.4f}")
    return _layout(fig, "suspension stiffness k₂ [kN/m]", "J = max DMF over the band [-]",
                   legend={"x": 0.01, "y": 0.99, "yanchor": "top", "bgcolor": "rgba(255,255,255,0.85)"})


def fig10_figure(curves: Sequence[Mapping]) -> go.Figure:
    """Fig. 10: DMF of S1 (dashed) and S2 (solid) at each k2 of Tab. 2.

    Parameters
    ----------
    curves : sequence of dict
        ``{"k2" [N/m], "f_hz", "dmf1", "dmf2"}`` per row (see ``pages._optimizer_model``).
    """
    fig = go.Figure()
    n = max(len(curves) - 1, 1)
    for i, curve in enumerate(curves):
        # One hue a k2, light to dark as k2 grows; the dash tells S1 from S2.
        shade = 0.25 + 0.75 * i / n
        c1 = f"rgba(44,62,80,{shade:.2f})"
        c2 = f"rgba(24,188,156,{shade:.2f})"
        label = f"k₂ = {curve['k2'] / 1e3:.0f} kN/m"
        f_hz = np.asarray(curve["f_hz"])
        fig.add_scatter(x=f_hz, y=np.asarray(curve["dmf1"]), name=f"S1, {label}", legendgroup=label,
                        mode="lines", line={"color": c1, "dash": "dash", "width": 1.6})
        fig.add_scatter(x=f_hz, y=np.asarray(curve["dmf2"]), name=f"S2, {label}", legendgroup=label,
                        mode="lines", line={"color": c2, "width": 2})
    fig.update_traces(hovertemplate="%{fullData.name}<br>%{x:.3f} Hz<br>DMF %{y:.4f}<extra></extra>")
    return _layout(fig, "frequency f [Hz]", "DMF |x₂/x₀| [-]",
                   legend={"orientation": "v", "x": 1.01, "y": 1, "yanchor": "top"})


#: Axis titles of sweepable parameters: (title, divisor from SI).
SWEEP_AXES = {
    "k2": ("suspension stiffness k₂ [kN/m]", 1e3),
    "k1": ("tyre stiffness k₁ [kN/m]", 1e3),
    "m1": ("wheel mass m₁ [kg]", 1.0),
    "m2": ("body mass m₂ [kg]", 1.0),
}


def sweep_figure(result: Mapping) -> go.Figure:
    """J1 and J2 of the optima along a custom sweep (Fig. 9 over any vehicle parameter).

    Parameters
    ----------
    result : dict
        ``SweepResult.to_dict()``.
    """
    title, scale = SWEEP_AXES[result["param"]]
    x = [v / scale for v in result["values"]]
    fig = go.Figure()
    fig.add_scatter(x=x, y=[r["J"] for r in result["S1"]], name="J1, S1 optimised", mode="lines+markers",
                    line={"color": COLOR_S1, "dash": "dash"})
    fig.add_scatter(x=x, y=[r["J"] for r in result["S2"]], name="J2, S2 optimised", mode="lines+markers",
                    line={"color": COLOR_S2})
    return _layout(fig, title, "J = max DMF over the band [-]")
