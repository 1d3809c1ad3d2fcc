"""The explorer's figure: DMF of S1 and S2 with their band peaks (Eq. 17, 20, 21).

Redrawn on every slider move, so it is a plain dict with float32 typed arrays
(``{"dtype": "f4", "bdata": ...}``, which plotly.js decodes): building a ``go.Figure`` would
validate every property on each call and cost more than the maths.
"""

from __future__ import annotations

from pages import _format as fmt
from pages import _theme as theme
from pages._explorer_model import ExplorerView
from pages._figures import typed_array
from pages._theme import COLOR_S1, COLOR_S2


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
