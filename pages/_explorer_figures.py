"""The explorer's figure: DMF of S1 and S2 with their band peaks (Eq. 17, 20, 21), or for a ride
measure the output it is the RMS of (:data:`MEASURE_CURVES`).

The explorer draws it in the browser: ``assets/explorer.js`` evaluates the two curves from the
parameters on every slider move and fills :func:`explorer_frame` (the look, decided here in the one
template) with them and with the band peaks' markers, which it computes too (``00-math.js``
``peakMarkers``, held word for word to :func:`peak_markers` by tests/assets). The home page draws
the same figure on the server with :func:`explorer_figure`, which fills the same frame in Python,
so both pages look alike.
"""

from __future__ import annotations

from collections.abc import Mapping

from core.rational.h2 import WK_DEN, WK_NUM
from core.defaults import DEFAULTS
from core.rational.response import LEADING_RTOL
from pages import _format as fmt
from pages import _theme as theme
from pages._explorer_model import N_POINTS, PARAMS, ExplorerPeaks, ExplorerView
from pages._figures import typed_array
from pages._theme import COLOR_S1, COLOR_S2

#: The curves' traces, S1 then S2 (``x`` and ``y`` are filled in).
CURVES = (
    {"type": "scatter", "mode": "lines", "name": "S1: spring + damper",
     "line": {"color": COLOR_S1, "width": 2, "dash": "dash"},
     "hovertemplate": "S1<br>%{x:.3f} Hz<br>DMF %{y:.4f}<extra></extra>"},
    {"type": "scatter", "mode": "lines", "name": "S2: + two-terminal mass",
     "line": {"color": COLOR_S2, "width": 2.5},
     "hovertemplate": "S2<br>%{x:.3f} Hz<br>DMF %{y:.4f}<extra></extra>"},
)


#: What the curves are for each measure J the explorer shows (``assets/explorer.js`` evaluates them):
#: the paper's DMF for J, else the output the ride measure is the RMS of, over the road's
#: displacement, as /ride plots them. ``y``: the axis title; ``hover``: the value's name.
MEASURE_CURVES = {
    "J": {"y": "DMF |x₂/x₀| [-]", "hover": "DMF"},
    "J1": {"y": "body acceleration |s²x₂/x₀| [1/s²]", "hover": "|s²x₂/x₀|"},
    "J1w": {"y": "Wk-weighted body acceleration |Wk s²x₂/x₀| [1/s²]", "hover": "|Wk s²x₂/x₀|"},
    "J3": {"y": "dynamic tyre load |k₁(x₁−x₀)/x₀| [N/m]", "hover": "|k₁(x₁−x₀)/x₀|"},
    "J5": {"y": "suspension travel |(x₂−x₁)/x₀| [-]", "hover": "|(x₂−x₁)/x₀|"},
}


#: The band peaks J1 and J2 as one trace (positions, colours and hover text from :func:`peak_markers`).
#: Not in the legend: the numbers beside the figure say what they are, and a legend entry a peak
#: costs a fifth of each redraw.
MARKERS = {"type": "scatter", "mode": "markers", "showlegend": False,
           "marker": {"size": 11, "symbol": "diamond", "line": {"color": "white", "width": 1.5}},
           "hovertemplate": "%{text}<br>%{x:.3f} Hz<extra></extra>"}

_LAYOUT = {
    "template": theme.TEMPLATE_JSON,
    "margin": {"l": 60, "r": 20, "t": 30, "b": 55},
    # Redrawn on every slider move: labels that may overflow the figure are drawn rather than each
    # measured in the page to hide it (plotly.js's "hide past div" default), and the frequency
    # labels stay level rather than being measured for overlap: the axes' labels were most of a redraw.
    "xaxis": theme.axis("frequency f [Hz]", ticklabeloverflow="allow", tickangle=0),
    "yaxis": theme.axis("DMF |x₂/x₀| [-]", ticklabeloverflow="allow"),
    # Inside, top right: the curves fall off there, and the toolbar keeps the top edge.
    "legend": {"x": 0.99, "xanchor": "right", "y": 0.98, "yanchor": "top", "borderwidth": 1},
    "hovermode": "closest",
}

#: On a phone the margins shrink so the curves keep most of the width, and the legend goes above the
#: axes in one row: inside them it lay over the peaks and their markers (on log axes most of all).
_NARROW = {"margin": {"l": 45, "r": 8, "t": 24, "b": 40},
           "legend": {"orientation": "h", "x": 0.0, "xanchor": "left", "y": 1.0, "yanchor": "bottom",
                      "borderwidth": 0, "font": {"size": 10}}}

#: Below this width [CSS px] the figure takes :data:`_NARROW`.
NARROW_PX = 576

#: Points a curve while a slider is dragged (``assets/explorer.js`` draws the whole figure, of
#: ``N_POINTS``, when it is let go): a quarter, so plotly.js's path drawing keeps up with the hand.
N_DRAG_POINTS = N_POINTS // 4


def explorer_frame() -> dict:
    """Everything of the explorer's figure but the numbers, for ``assets/explorer.js``.

    Returns
    -------
    dict
        ``names`` (parameter order of the text boxes), ``params`` (``{name: [minimum, maximum,
        positive]}``, the physical ranges a typed value must meet), ``sliders`` (``{name: [min,
        max, step]}``), ``n`` (points a curve), ``drag_n`` (points a curve in a drag),
        ``curves`` (two trace styles) and ``markers`` (one), ``layout``, ``narrow`` (layout
        overrides for a screen narrower than ``narrow_px``), ``measures`` (:data:`MEASURE_CURVES`)
        and ``wk`` (the Wk filter's polynomials).
    """
    return {
        "names": list(PARAMS),
        "params": {name: [p.minimum, p.maximum, p.positive] for name, p in PARAMS.items()},
        "sliders": {name: list(p.slider) for name, p in PARAMS.items()},
        "n": N_POINTS,
        "drag_n": N_DRAG_POINTS,
        "curves": list(CURVES),
        "markers": MARKERS,
        "layout": _LAYOUT,
        "narrow": _NARROW,
        "narrow_px": NARROW_PX,
        "measures": MEASURE_CURVES,
        # The band peaks' markers (00-math.js peakMarkers, as peak_markers below): S1's and S2's colour
        # and core.rational.response's thresholds: a leading coefficient that is rounding, a mode the
        # dampers do not reach.
        "peak_colors": [COLOR_S1, COLOR_S2],
        "peak_rtol": {"leading": LEADING_RTOL, "undamped": DEFAULTS["peak.undamped_rtol"]},
        # ISO 2631-1's Wk as a rational filter (core.rational.h2's, ascending), highest power first for
        # 00-math.js's Horner loop.
        "wk": {"num": [float(v) for v in WK_NUM[::-1]], "den": [float(v) for v in WK_DEN[::-1]]},
    }


def peak_markers(peaks: ExplorerPeaks) -> dict:
    """The band peaks (J of S1 and of S2) as marker positions, colours and hover text; an unbounded one has none.

    Full precision: a marker sits exactly on the peak the numbers report.
    """
    out = {"x": [], "y": [], "text": [], "color": []}
    for name, peak, color in (("S1", peaks.peak1, COLOR_S1), ("S2", peaks.peak2, COLOR_S2)):
        if not peak.unbounded:
            out["x"].append(peak.f_peak_hz)
            out["y"].append(peak.J)
            out["text"].append(f"band peak J of {name} = {fmt.peak_of(peak, f_peak=True)}")
            out["color"].append(color)
    return out


def marker_trace(frame: Mapping, markers: Mapping) -> dict:
    """The peaks' trace from the frame's style and :func:`peak_markers` (as ``explorer.js`` builds it)."""
    style = frame["markers"]
    return {**style, "x": markers["x"], "y": markers["y"], "text": markers["text"],
            "marker": {**style["marker"], "color": markers["color"]}}


def fill(frame: Mapping, f_hz, dmf1, dmf2, markers: Mapping, log_x: bool, log_y: bool,
         as_array=typed_array) -> dict:
    """The figure: ``frame`` with the curves and markers put in (what ``explorer.js`` does in the browser)."""
    data = [{**frame["curves"][0], "x": as_array(f_hz), "y": as_array(dmf1)},
            {**frame["curves"][1], "x": as_array(f_hz), "y": as_array(dmf2)},
            marker_trace(frame, markers)]
    layout = dict(frame["layout"])
    layout["xaxis"] = {**layout["xaxis"], "type": "log" if log_x else "linear"}
    layout["yaxis"] = {**layout["yaxis"], "type": "log" if log_y else "linear"}
    # Keeps a user's zoom while sliders move; a change of axis type resets it.
    layout["uirevision"] = f"{'log' if log_x else 'linear'}-{'log' if log_y else 'linear'}"
    return {"data": data, "layout": layout}


def explorer_figure(view: ExplorerView, log_x: bool = False, log_y: bool = False) -> dict:
    """DMF of S1 and S2 on one figure, the band peaks marked (Eq. 17, Eq. 20, Eq. 21), drawn on the server.

    Parameters
    ----------
    view : ExplorerView
        Curves [Hz, -] and peaks.
    log_x, log_y : bool
        Logarithmic frequency / DMF axis.

    Returns
    -------
    dict
        A plotly figure as a dict (``data``, ``layout``), curves as float32 typed arrays.
    """
    return fill(explorer_frame(), view.f_hz, view.dmf1, view.dmf2, peak_markers(view), log_x, log_y)
