"""/ride's figures and tables: transfer functions, Pareto fronts with the designs marked, the tables.

Figures are plain dicts with float32 typed arrays (redrawn on every slider move, like the explorer's);
tables are lists of rows of strings, which the page wraps in components.
"""

from __future__ import annotations

from collections.abc import Mapping

from core.ride import MEASURE_LABELS, MEASURE_UNITS, MEASURES
from pages import _format as fmt
from pages import _theme as theme
from pages._figures import typed_array
from pages._ride_model import DRAWN, RideView

#: Each design's colour and line: S1 dashed dark, S2 the inerter's green, a preset blue.
STYLE = {"S1": (theme.COLOR_S1, "dash"), "S2": (theme.COLOR_S2, "solid")}
PRESET_STYLE = ("#3498db", "dot")
NETWORK_STYLE = ("#e67e22", "dashdot")
TITLES = {"body_acc": ("body acceleration |s²x₂/x₀|", "1/s²"),
          "tyre_load": ("dynamic tyre load |k₁(x₁ − x₀)/x₀|", "N/m"),
          "travel": ("suspension travel |(x₂ − x₁)/x₀|", "-")}


def _style(key: str) -> tuple[str, str]:
    return STYLE.get(key, NETWORK_STYLE if key == "network" else PRESET_STYLE)


def transfer_figure(view: RideView) -> dict:
    """The three transfer functions' magnitudes from the road displacement, log-log, stacked.

    Parameters
    ----------
    view : RideView
        The designs' responses on one grid [Hz].
    """
    data = []
    n = len(DRAWN)
    gap = 0.06
    height = (1.0 - gap * (n - 1)) / n
    layout = {"template": theme.TEMPLATE_JSON, "margin": {"l": 70, "r": 15, "t": 30, "b": 50},
              "hovermode": "x unified", "uirevision": "ride-transfer",
              "legend": {"orientation": "h", "x": 0, "y": 1.0, "yanchor": "bottom"}}
    for i, output in enumerate(DRAWN):
        suffix = "" if i == 0 else str(i + 1)
        title, unit = TITLES[output]
        top = 1.0 - i * (height + gap)
        layout[f"yaxis{suffix}"] = theme.axis(f"[{unit}]", log=True, domain=[top - height, top])
        extra = {"anchor": f"y{suffix}", "showticklabels": i == n - 1, **({"matches": "x"} if i else {})}
        layout[f"xaxis{suffix}"] = theme.axis("frequency f [Hz]" if i == n - 1 else "", log=True, **extra)
        layout.setdefault("annotations", []).append(
            {"text": title, "xref": "paper", "yref": "paper", "x": 0.01, "y": top, "xanchor": "left",
             "yanchor": "top", "showarrow": False, "font": {"size": 12, "color": theme.MUTED}})
        for design in view.designs:
            color, dash = _style(design.key)
            data.append({
                "type": "scatter", "mode": "lines", "name": design.label, "legendgroup": design.key,
                "showlegend": i == 0, "xaxis": f"x{suffix}", "yaxis": f"y{suffix}",
                "x": typed_array(design.response.f_hz), "y": typed_array(design.response.magnitude(output)),
                "line": {"color": color, "dash": dash, "width": 2},
                "hovertemplate": f"{design.key} %{{y:.4g}} {unit}<extra></extra>",
            })
    return {"data": data, "layout": layout}


def pareto_figure(study: Mapping | None, scale: float, view: RideView, x: str) -> dict:
    """S1's and S2's fronts of comfort against road holding, and the page's designs marked on them.

    Parameters
    ----------
    study : mapping or None
        ``pages._ride_model.studies()``; None draws the designs alone.
    scale : float
        Factor from the study's road to the page's (every RMS measure scales alike).
    view : RideView
        The designs to mark.
    x : {"J1", "J1w"}
        The comfort measure.
    """
    data = []
    if study:
        x = study["x"]
        for key, points in study["fronts"].items():
            color, dash = _style(key)
            data.append({
                "type": "scatter", "mode": "lines+markers", "name": f"{key}: Pareto front",
                "x": [p[x] * scale for p in points], "y": [p["J3"] * scale for p in points],
                "line": {"color": color, "dash": dash, "width": 1.5}, "marker": {"color": color, "size": 5},
                "customdata": [[p["c"], p["b"]] for p in points],
                "hovertemplate": f"{key} front<br>{x} %{{x:.4g}} m/s²<br>J3 %{{y:.4g}} N<br>"
                                 "c %{customdata[0]:.0f} N·s/m, m_i %{customdata[1]:.1f} kg<extra></extra>",
            })
    for design in view.designs:
        color, _ = _style(design.key)
        data.append({
            "type": "scatter", "mode": "markers", "name": f"{design.key}: this design",
            "x": [design.measures.value(x)], "y": [design.measures.J3],
            "marker": {"color": color, "size": 13, "symbol": "star", "line": {"color": "white", "width": 1}},
            "hovertemplate": f"{design.label}<br>{x} %{{x:.4g}} m/s²<br>J3 %{{y:.4g}} N<extra></extra>",
        })
    layout = {"template": theme.TEMPLATE_JSON, "margin": {"l": 70, "r": 15, "t": 60, "b": 55},
              "xaxis": theme.axis(f"{x}: {MEASURE_LABELS[x]} [m/s²]"),
              "yaxis": theme.axis(f"J3: {MEASURE_LABELS['J3']} [N]"),
              # Above the plot: the designs' stars can sit anywhere inside it.
              "legend": {"orientation": "h", "x": 0, "y": 1.02, "yanchor": "bottom"},
              "hovermode": "closest", "uirevision": "ride-pareto"}
    return {"data": data, "layout": layout}


def _percent(value: float | None) -> str:
    """An improvement to 0.1 %, without the "-0.0" of a difference at rounding level."""
    return fmt.percent(None if value is None else round(value, 1) + 0.0, 1)


def _measure_text(value: float, measure: str) -> str:
    return fmt.quantity(value, MEASURE_UNITS[measure]) if value != float("inf") else "∞ (undamped)"


def measure_rows(view: RideView) -> tuple[list[str], list[list[str]]]:
    """The measures table: a header and one row a measure (each design's value, then % over S1)."""
    others = view.designs[1:]
    def short(d):
        return d.key if d.key in STYLE or d.key == "network" else "preset"

    header = ["measure", *(d.key if d.key in STYLE else d.label for d in view.designs),
              *(f"{short(d)} vs S1" for d in others)]
    rows = []
    for m in MEASURES:
        cells = [f"{m} {MEASURE_LABELS[m]}"]
        cells += [_measure_text(d.measures.value(m), m) for d in view.designs]
        cells += [_percent(view.improvements[d.key][m]) for d in others]
        rows.append(cells)
    rows.append(["J3 / static wheel load", *(fmt.percent(100 * d.measures.J3_rel, 1) for d in view.designs),
                 *("" for _ in others)])
    return header, rows


def comparison_rows(study: Mapping, scale: float) -> tuple[list[str], list[list[str]]]:
    """The layout table: per k2, each layout's optimum of the study's measure and % over S1."""
    table = study["comparison"]
    ids = table["layouts"]
    unit = MEASURE_UNITS[study["objective"]]
    header = ["k2 [kN/m]", *(table["titles"].get(i, i) for i in ids)]
    rows = []
    for row in table["rows"]:
        cells = [fmt.fixed(row["k2"] / 1e3, 0)]
        for i in ids:
            cell = row[i]
            # An unbounded optimum arrives as null (JSON has no infinity).
            value = fmt.quantity(None if cell["value"] is None else cell["value"] * scale, unit)
            cells.append(value if i == "S1" else f"{value} ({_percent(cell['improvement_pct'])})")
        rows.append(cells)
    return header, rows
