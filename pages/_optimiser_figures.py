"""The optimiser's figures: Fig. 9 (J against k2), Fig. 10 (DMF at each k2) and a custom sweep.

Drawn once per run, from the JSON documents of ``core.optimise.paper`` that the page's stores hold.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import plotly.graph_objects as go

from pages import _theme as theme
from pages._theme import COLOR_S1, COLOR_S2


def _layout(fig: go.Figure, x_title: str, y_title: str, **extra) -> go.Figure:
    settings = {
        "legend": {"orientation": "h", "y": 1.02, "yanchor": "bottom", "x": 0},
        "xaxis_title": x_title, "yaxis_title": y_title,
    }
    return theme.apply(fig, **(settings | extra))


def fig9_figure(table: Mapping) -> go.Figure:
    """Fig. 9: the optimised J of S1 and of S2 (the paper's J1, J2) against k2, with J at the paper's printed parameters.

    Parameters
    ----------
    table : dict
        ``Table2Result.to_dict()``.
    """
    rows = table["rows"]
    k2 = [r["k2"] / 1e3 for r in rows]
    fig = go.Figure()
    fig.add_scatter(x=k2, y=[r["J1"] for r in rows], name="S1 optimised", mode="lines+markers",
                    line={"color": COLOR_S1, "dash": "dash"}, marker={"size": 9})
    fig.add_scatter(x=k2, y=[r["J2"] for r in rows], name="S2 optimised", mode="lines+markers",
                    line={"color": COLOR_S2}, marker={"size": 9})
    fig.add_scatter(x=k2, y=[r["paper"]["J1"] for r in rows], name="S1 at Tab. 2's c", mode="markers",
                    marker={"color": COLOR_S1, "symbol": "x-thin-open", "size": 12, "line": {"width": 2}})
    fig.add_scatter(x=k2, y=[r["paper"]["J2"] for r in rows], name="S2 at Tab. 2's c, m_i", mode="markers",
                    marker={"color": COLOR_S2, "symbol": "x-thin-open", "size": 12, "line": {"width": 2}})
    fig.update_traces(hovertemplate="k2 %{x:.0f} kN/m<br>J %{y:.4f}")
    return _layout(fig, "suspension stiffness k₂ [kN/m]", "J = max DMF over the band [-]",
                   legend={"x": 0.01, "y": 0.99, "yanchor": "top", "bgcolor": "rgba(255,255,255,0.85)"})


def fig10_figure(curves: Sequence[Mapping]) -> go.Figure:
    """Fig. 10: DMF of S1 (dashed) and S2 (solid) at each k2 of Tab. 2.

    Parameters
    ----------
    curves : sequence of dict
        ``{"k2" [N/m], "f_hz", "dmf1", "dmf2"}`` per row (see ``pages._optimiser_model``).
    """
    fig = go.Figure()
    n = max(len(curves) - 1, 1)
    for i, curve in enumerate(curves):
        # One hue a k2, light to dark as k2 grows; the dash tells S1 from S2.
        shade = 0.25 + 0.75 * i / n
        c1 = f"rgba(44,62,80,{shade:.2f})"
        c2 = f"rgba(24,188,156,{shade:.2f})"
        label = f"k₂ = {curve['k2'] / 1e3:.0f} kN/m"
        # float32 (7 digits) halves what the browser downloads; a plot needs no more.
        f_hz = np.asarray(curve["f_hz"], dtype=np.float32)
        # One legend entry a k2 (S2's line; clicking it hides both): half the entries.
        fig.add_scatter(x=f_hz, y=np.asarray(curve["dmf1"], dtype=np.float32), name=f"S1, {label}", legendgroup=label,
                        mode="lines", line={"color": c1, "dash": "dash", "width": 1.6}, showlegend=False)
        fig.add_scatter(x=f_hz, y=np.asarray(curve["dmf2"], dtype=np.float32), name=f"S2, {label}", legendgroup=label,
                        mode="lines", line={"color": c2, "width": 2})
    fig.update_traces(hovertemplate="%{fullData.name}<br>%{x:.3f} Hz<br>DMF %{y:.4f}<extra></extra>")
    # The legend sits inside the plot's top right, over the band above the resonances where every
    # curve is near zero: above the plot it collided with the modebar on a desktop and squeezed the
    # plot to a strip on a phone.
    return _layout(fig, "frequency f [Hz]", "DMF |x₂/x₀| [-]",
                   legend={"x": 0.99, "xanchor": "right", "y": 0.99, "yanchor": "top", "orientation": "v",
                           "bgcolor": "rgba(255,255,255,0.85)", "title": {"text": "S2 (S1 dashed)"}})


#: Axis titles of sweepable parameters: (title, divisor from SI).
SWEEP_AXES = {
    "k2": ("suspension stiffness k₂ [kN/m]", 1e3),
    "k1": ("tyre stiffness k₁ [kN/m]", 1e3),
    "m1": ("wheel mass m₁ [kg]", 1.0),
    "m2": ("body mass m₂ [kg]", 1.0),
}


def sweep_figure(result: Mapping) -> go.Figure:
    """J of S1 and of S2 at the optima along a custom sweep (Fig. 9 over any vehicle parameter).

    Parameters
    ----------
    result : dict
        ``SweepResult.to_dict()``.
    """
    title, scale = SWEEP_AXES[result["param"]]
    x = [v / scale for v in result["values"]]
    fig = go.Figure()
    fig.add_scatter(x=x, y=[r["J"] for r in result["S1"]], name="S1 optimised", mode="lines+markers",
                    line={"color": COLOR_S1, "dash": "dash"})
    fig.add_scatter(x=x, y=[r["J"] for r in result["S2"]], name="S2 optimised", mode="lines+markers",
                    line={"color": COLOR_S2})
    return _layout(fig, title, "J = max DMF over the band [-]")
