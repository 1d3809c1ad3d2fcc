"""The one look of every figure: colours, font and axis style as a registered Plotly template.

``import pages._theme`` registers ``pio.templates["inerterlab"]`` (our font, colours, grid, axis lines
and margins on plotly.js's own white defaults) and makes it Plotly's default, so every ``go.Figure``
starts in it; :func:`apply` adds the layout settings of a figure. A figure built as a plain dict
(the explorer's, redrawn on every slider move) carries the same template as :data:`TEMPLATE_JSON`.
It is a few hundred bytes: plotly_white's 10 kB are mostly defaults for trace types we never draw.
"""

from __future__ import annotations

import copy

import plotly.graph_objects as go
import plotly.io as pio

#: S1 is the conventional suspension, S2 the one with the two-terminal mass.
COLOR_S1 = "#2c3e50"
COLOR_S2 = "#18bc9c"
#: Light grid lines, the axis line, and the muted text of notes on a figure.
GRID = "#e5e8eb"
AXIS_LINE = "#b0b7bf"
MUTED = "#7b8a8b"
FONT = {"family": "system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif", "size": 13}

#: The template's name in ``plotly.io.templates``.
NAME = "inerterlab"

#: Every axis: light grid, a line along the axis, ticks outside, no zero line.
AXIS = {"gridcolor": GRID, "zeroline": False, "showline": True, "linecolor": AXIS_LINE, "ticks": "outside",
        "automargin": True}

_LAYOUT = {
    "font": FONT,
    "plot_bgcolor": "white",
    "paper_bgcolor": "white",
    "colorway": [COLOR_S1, COLOR_S2, "#3498db", "#e74c3c", "#f39c12", "#8e44ad", "#95a5a6"],
    "margin": {"l": 60, "r": 20, "t": 40, "b": 55},
    "xaxis": AXIS,
    "yaxis": AXIS,
    "legend": {"bgcolor": "rgba(255,255,255,0.85)", "bordercolor": GRID, "borderwidth": 0},
    "hoverlabel": {"font": {"family": FONT["family"]}},
}

#: Only our settings, for dict figures (plotly.js's defaults underneath are white already).
TEMPLATE_JSON: dict = {"layout": copy.deepcopy(_LAYOUT)}


def _register() -> go.layout.Template:
    # The same small template as the dict figures', not plotly_white with ours on top: one look for
    # every figure, and plotly_white's 7 kB of defaults for trace types we never draw (3-D, maps,
    # polar, carpets) no longer deep-copied and sent with each figure (60 of the 263 kB of a fit).
    template = go.layout.Template(copy.deepcopy(TEMPLATE_JSON))
    pio.templates[NAME] = template
    return template


TEMPLATE: go.layout.Template = _register()
# Every go.Figure made from now on starts in it. Plotly takes the default template without
# validating it again; naming it in update_layout validated it each time (13 ms a figure when it
# was plotly_white's 10 kB under ours: most of the cost of the fitting page's six figures).
pio.templates.default = NAME


def _ours(layout: dict) -> dict:
    """``layout``, naming the template only if the default was changed since the import."""
    return layout if pio.templates.default == NAME else {"template": NAME, **layout}


def apply(fig: go.Figure, **layout) -> go.Figure:
    """``fig`` in the InerterLab template, with ``layout`` settings on top; returns ``fig``."""
    fig.update_layout(**_ours(layout))
    return fig


def figure(data: list[dict], layout: dict) -> go.Figure:
    """A ``go.Figure`` in the template from whole trace and layout dicts, validated once: adding
    traces and updating the layout step by step validates each step (100 ms for the fitting
    page's six figures, 16 ms from dicts)."""
    return go.Figure({"data": data, "layout": _ours(layout)})


def axis(title: str, log: bool = False, **extra) -> dict:
    """An axis dict for a dict figure: ``title``, linear or log, and the template's style."""
    return {**AXIS, "title": {"text": title}, "type": "log" if log else "linear", **extra}
