"""/road's figure: body acceleration, suspension travel and tyre force of S1 and a design over time.

A plain dict with float32 typed arrays (as the explorer's): rebuilt on every control change. The
three panels share one time axis so that the animation's cursor (assets/road.js) is one line over
all of them. Classroom mode draws the body acceleration alone, in large type.
"""

from __future__ import annotations

import math

from pages import _theme as theme
from pages._figures import typed_array
from pages._road_model import DISPLAY, MEASURE_LABELS, RoadView
from pages._theme import COLOR_S1, COLOR_S2

#: Most points a trace draws (the numbers use every sample).
MAX_PLOT_POINTS = 2000
# Top to bottom: each panel's measure and its share of the height.
_PANELS = (("body_acc", (0.70, 1.0)), ("travel", (0.36, 0.64)), ("tyre_force", (0.0, 0.30)))


def _traces(view: RoadView, name: str, axis: str, legend: bool, width: float) -> list[dict]:
    unit, factor = DISPLAY[name]
    base = view.baseline.sim
    stride = max(1, math.ceil(base.t.size / MAX_PLOT_POINTS))
    dt = float(base.t[1] - base.t[0]) * stride if base.t.size > 1 else 1.0
    out = []
    for car, color, dash in zip(view.cars, (COLOR_S1, COLOR_S2), ("dash", "solid")):
        out.append({
            "type": "scatter", "mode": "lines", "name": car.name, "legendgroup": car.id, "showlegend": legend,
            "x0": 0.0, "dx": dt, "y": typed_array(getattr(car.sim, name)[::stride] * factor),
            "xaxis": axis.replace("y", "x"), "yaxis": axis,
            "line": {"color": color, "width": width, "dash": dash},
            "hovertemplate": f"{car.name}<br>t %{{x:.3f}} s<br>%{{y:.4g}} {unit}<extra></extra>",
        })
        if car.linear is not None:  # the linear car beside the non-linear one, thin and dotted
            out.append({
                "type": "scatter", "mode": "lines", "name": f"{car.name} linear", "legendgroup": f"{car.id}-linear",
                "showlegend": legend, "x0": 0.0, "dx": dt, "y": typed_array(getattr(car.linear, name)[::stride] * factor),
                "xaxis": axis.replace("y", "x"), "yaxis": axis, "opacity": 0.7,
                "line": {"color": color, "width": max(1.0, width / 2), "dash": "dot"},
                "hovertemplate": f"{car.name} linear<br>t %{{x:.3f}} s<br>%{{y:.4g}} {unit}<extra></extra>",
            })
    return out


def _lift_off_marks(view: RoadView, xref: str = "x", yref: str = "paper") -> list[dict]:
    shapes = []
    for car, color in zip(view.cars, (COLOR_S1, COLOR_S2)):
        if car.sim.lift_off_s is not None:
            shapes.append({"type": "line", "xref": xref, "yref": yref, "x0": car.sim.lift_off_s,
                           "x1": car.sim.lift_off_s, "y0": 0, "y1": 1,
                           "line": {"color": color, "width": 1.5, "dash": "dot"}})
    return shapes


def road_figure(view: RoadView) -> dict:
    """Three panels over time: body acceleration [m/s²], travel [mm], dynamic tyre force [N].

    The tyre panel marks the static wheel load (m1 + m2) g: above it the tyre has left the road
    (a dotted vertical line at each design's lift-off).
    """
    data, layout = [], {
        "template": theme.TEMPLATE_JSON,
        "margin": {"l": 64, "r": 16, "t": 28, "b": 48},
        "legend": {"orientation": "h", "x": 0.0, "y": 1.0, "yanchor": "bottom"},
        "hovermode": "closest",
        "uirevision": "road",
    }
    notes = []
    for i, (name, domain) in enumerate(_PANELS, start=1):
        suffix = "" if i == 1 else str(i)
        unit, _ = DISPLAY[name]
        data += _traces(view, name, f"y{suffix}", legend=i == 1, width=2.0)
        # The panel's name inside its top left corner; the axis title is the unit (a long rotated title
        # would run past a panel this short).
        layout[f"yaxis{suffix}"] = theme.axis(unit, domain=list(domain), anchor=f"x{suffix}")
        notes.append({"xref": f"x{suffix} domain", "yref": f"y{suffix} domain", "x": 0.01, "y": 1.0,
                      "xanchor": "left", "yanchor": "top", "showarrow": False, "text": MEASURE_LABELS[name],
                      "font": {"size": 12, "color": theme.MUTED}, "bgcolor": "rgba(255,255,255,0.8)"})
        shared = {} if i == 1 else {"matches": "x"}
        layout[f"xaxis{suffix}"] = theme.axis("time t [s]" if i == len(_PANELS) else "", anchor=f"y{suffix}",
                                             showticklabels=i == len(_PANELS),
                                             range=[0.0, float(view.baseline.sim.t[-1])], **shared)
    load = view.baseline.sim.static_load
    layout["shapes"] = [
        {"type": "line", "xref": "x3 domain", "yref": "y3", "x0": 0, "x1": 1, "y0": load, "y1": load,
         "line": {"color": theme.MUTED, "width": 1, "dash": "dash"}},
        *_lift_off_marks(view),
    ]
    layout["annotations"] = notes + [
        {"xref": "x3 domain", "yref": "y3", "x": 1, "y": load, "xanchor": "right", "yanchor": "bottom",
         "text": "static wheel load (m₁ + m₂) g: above it the tyre lifts off", "bgcolor": "rgba(255,255,255,0.8)", "showarrow": False,
         "font": {"size": 10, "color": theme.MUTED}},
    ]
    return {"data": data, "layout": layout}


def classroom_figure(view: RoadView) -> dict:
    """Body acceleration of both designs over time, in large type (the classroom's one plot)."""
    data = _traces(view, "body_acc", "y", legend=True, width=3.5)
    layout = {
        "template": theme.TEMPLATE_JSON,
        "font": {**theme.FONT, "size": 22},
        "margin": {"l": 90, "r": 24, "t": 20, "b": 70},
        "xaxis": theme.axis("time t [s]", range=[0.0, float(view.baseline.sim.t[-1])]),
        "yaxis": theme.axis("body acceleration [m/s²]"),
        "legend": {"orientation": "h", "x": 0.0, "y": 1.02, "yanchor": "bottom", "font": {"size": 22}},
        "hovermode": "closest",
        "shapes": _lift_off_marks(view),
        "uirevision": "road-classroom",
    }
    return {"data": data, "layout": layout}
