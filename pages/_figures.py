"""Figure pieces every page shares: the graph toolbar's config, float32 typed arrays, the empty figure.

Page figures live beside their page (``pages/_<page>_figures.py``); the look is ``pages/_theme.py``'s.
"""

from __future__ import annotations

import base64

import numpy as np
import plotly.graph_objects as go

from pages import _theme as theme


def graph_config(filename: str) -> dict:
    """dcc.Graph ``config``: the toolbar's camera saves ``<filename>.png`` (pages add an SVG button)."""
    return {
        "displaylogo": False,
        "toImageButtonOptions": {"format": "png", "scale": 2, "filename": filename},
        "modeBarButtonsToRemove": ["lasso2d", "select2d"],
    }


def typed_array(values: np.ndarray) -> dict:
    """``values`` as a plotly.js typed array of float32 (7 significant digits, 4 bytes a number)."""
    return _typed(np.ascontiguousarray(values, dtype="<f4").tobytes())


def typed_rows(values: np.ndarray) -> list[dict]:
    """:func:`typed_array` of each row of a 2-D ``values``, converted in one go (an animation's frames)."""
    data = np.ascontiguousarray(values, dtype="<f4")
    raw, width = data.tobytes(), data.shape[1] * 4
    return [_typed(raw[i * width:(i + 1) * width]) for i in range(data.shape[0])]


def _typed(raw: bytes) -> dict:
    """float32 bytes as plotly.js's typed-array JSON."""
    return {"dtype": "f4", "bdata": base64.b64encode(raw).decode("ascii")}


def empty_figure(message: str) -> go.Figure:
    """A blank figure carrying ``message`` in its middle (before a run or a fit)."""
    # From one dict, validated once: the same figure built step by step took 16 ms of CPU, 2 ms
    # this way (a page layout draws up to four of them).
    return theme.figure([], {
        "annotations": [{"text": message, "showarrow": False, "x": 0.5, "y": 0.5, "xref": "paper", "yref": "paper",
                         "font": {"color": theme.MUTED, "size": 14}}],
        "xaxis": {"visible": False}, "yaxis": {"visible": False}, "margin": {"l": 10, "r": 10, "t": 10, "b": 10},
    })
