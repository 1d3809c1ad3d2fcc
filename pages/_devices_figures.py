"""The device designer's figure: which (r, p) of a ball screw make the paper's prototype (Fig. 5b).

A ``core`` result in, a ``go.Figure`` in the one template (``pages._theme``) out. No callbacks here.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from core.devices import DeviceDesign, prototype_pitch, prototype_ratio
from pages import _format as fmt
from pages import _theme as theme
from pages._theme import COLOR_S1, COLOR_S2

#: Flywheel radii of the prototype figure [m].
PROTOTYPE_RADII = (0.005, 0.06)
#: The marker of the design on the page.
COLOR_DESIGN = "#e74c3c"


def prototype_figure(current: DeviceDesign | None = None) -> go.Figure:
    """The (r, p) of the paper's prototype: 28.5 kg from a 0.219 kg flywheel (Fig. 5b, Eq. (5)-(6)).

    Parameters
    ----------
    current : DeviceDesign, optional
        A ball-screw design to mark at its (r, p) [mm] with its m_i [kg]; None marks nothing.
    """
    radii = np.linspace(*PROTOTYPE_RADII, 60)
    fig = go.Figure()
    for shape, color, dash_style in (("ring", COLOR_S2, "solid"), ("disc", COLOR_S1, "dash")):
        curve = prototype_pitch(radii, shape=shape)
        ratio = prototype_ratio(shape)
        fig.add_trace(go.Scatter(
            x=1e3 * curve.radius, y=1e3 * curve.pitch, mode="lines", name=f"{shape}: 2πr/p = {ratio:.2f}",
            line={"color": color, "dash": dash_style, "width": 2.5},
            hovertemplate=f"{shape}: r = %{{x:.1f}} mm, p = %{{y:.2f}} mm<extra></extra>",
        ))
    if current is not None and current.device == "ballscrew":
        params = dict(current.params)
        fig.add_trace(go.Scatter(
            x=[1e3 * params["radius"]], y=[1e3 * params["pitch"]], mode="markers+text",
            name="this design", text=[f"m_i = {fmt.quantity(current.inertance, 'kg', digits=3)}"],
            textposition="top center",
            marker={"color": COLOR_DESIGN, "size": 11, "symbol": "x"},
            hovertemplate="this design: r = %{x:.1f} mm, p = %{y:.2f} mm<extra></extra>",
        ))
    return theme.apply(
        fig, margin={"l": 55, "r": 10, "t": 30, "b": 45},  # the toolbar sits above the plot
        xaxis={"title": {"text": "flywheel radius r [mm]"}, "range": [0, 1e3 * PROTOTYPE_RADII[1]]},
        yaxis={"title": {"text": "screw pitch p [mm]"}, "rangemode": "tozero"},
        legend={"x": 0.02, "y": 0.98},
        uirevision="prototype",
    )
