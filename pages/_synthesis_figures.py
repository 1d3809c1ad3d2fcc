"""Pure builders of /synthesis: Re Y(jw) over frequency with the bands where it is negative shaded and
the PR test's witness marked. The realised strut is drawn by /topology's :func:`network_figure`."""

from __future__ import annotations

import math

import plotly.graph_objects as go

from pages import _theme as theme
from pages._figures import typed_array

COLOR_VIOLATION = "#e74c3c"


def real_part_figure(view: dict) -> go.Figure:
    """Re Y(j 2 pi f) [N*s/m] against f [Hz] (log), from ``_synthesis_model.pr_view``.

    The bands where Re Y < 0 (exact, from the PR test's polynomial) are shaded red, the witness
    frequency is a dotted line, and Re Y = 0 a thin line.
    """
    f = view["f_hz"]
    fig = go.Figure(go.Scatter(x=typed_array(f), y=typed_array(view["re_y"]), mode="lines", name="Re Y(jω)",
                               line={"color": theme.COLOR_S1, "width": 2}))
    for lo, hi in view["bands"]:
        fig.add_vrect(x0=max(lo, f[0]), x1=min(hi, f[-1]) if math.isfinite(hi) else f[-1], fillcolor=COLOR_VIOLATION,
                      opacity=0.15, line_width=0, layer="below")
    if view["bands"]:  # a legend entry for the shading
        fig.add_trace(go.Scatter(x=[None], y=[None], mode="markers", name="Re Y < 0: not passive",
                                 marker={"symbol": "square", "size": 12, "color": COLOR_VIOLATION, "opacity": 0.3}))
    if view["witness_hz"]:
        fig.add_vline(x=view["witness_hz"], line={"color": COLOR_VIOLATION, "dash": "dot", "width": 2})
        fig.add_trace(go.Scatter(x=[None], y=[None], mode="lines", name=f"witness {view['witness_hz']:.4g} Hz",
                                 line={"color": COLOR_VIOLATION, "dash": "dot", "width": 2}))
    fig.add_hline(y=0, line={"color": theme.AXIS_LINE, "width": 1})
    return theme.apply(
        fig, height=320, margin={"l": 60, "r": 10, "t": 10, "b": 50},
        legend={"orientation": "h", "y": -0.3, "x": 0},
        xaxis={"title": {"text": "f [Hz]"}, "type": "log"},
        yaxis={"title": {"text": "Re Y(jω) [N·s/m]"}},
    )
