"""/road's half (or full) car from the side, animated, and its series over time: plain dict figures.

The side view is a Plotly animation (frames, a Play button and a time slider: plotly.js plays it in
the browser, no server round trip). The body pitches on the front and rear wheels (the left side of
a full car); the road scrolls under them at the test's speed, so the rear wheel meets the bump
tau = (lf + lr) / V after the front. Vertical motions are drawn enlarged (the figure says by how
much); a tyre is a spring from the rim to the road, red and off the road while the wheel flies; a
suspension is drawn orange while its bump stop acts (the travel past the free travel). The linear
car's body is the dotted outline beside the non-linear one.
"""

from __future__ import annotations

import math

import numpy as np

from pages import _theme as theme
from pages._car_model import wheel_label
from pages._car_road import CarRoadView
from pages._figures import typed_array, typed_rows

#: Frames of the side view (plotly.js plays them; more would weigh on the page, fewer would judder).
FRAMES = 90
#: The tallest drawn motion [m of the drawing]: vertical motions are enlarged to reach it.
DRAWN_MOTION = 0.25
RIM = 0.2  # rim radius [m, drawn]
TYRE = 0.25  # the tyre's drawn length at rest (static load on it) [m]
BODY_BOTTOM, BODY_TOP = 0.95, 1.4  # the body at rest [m, drawn]
OVERHANG = 0.6  # the body past each axle [m]
AIR = "#e74c3c"
STOP = "#e67e22"
#: A frame's line of a wheel (rim, tyre) in the air or on the road, and of a suspension on its stop or not.
_WHEEL_LINES = ({"color": AIR, "width": 3}, {"color": theme.COLOR_S1, "width": 3})
_STRUT_LINES = ({"color": STOP, "width": 3}, {"color": theme.MUTED, "width": 1.5})
MAX_PLOT_POINTS = 2000
_CIRCLE = np.linspace(0.0, 2.0 * math.pi, 21)


def _spring(x: float, y0: np.ndarray, y1: np.ndarray, coils: int = 5, width: float = 0.07) -> tuple[list, np.ndarray]:
    """Zigzags from (x, y0) to (x, y1), one row a frame."""
    u = np.linspace(0.0, 1.0, 2 * coils + 3)
    xs = np.full(u.size, x)
    xs[1:-1:2] += width
    xs[2:-1:2] -= width
    return np.round(xs, 4).tolist(), y0[:, None] + (y1 - y0)[:, None] * u[None, :]


class _Geometry:
    """Where everything is drawn at the frames' samples ``k``: one row of each array a frame."""

    def __init__(self, view: CarRoadView, k: np.ndarray):
        car = view.car
        self.view, self.k = view, k
        self.front, self.rear = view.side
        self.x_axle = {self.front: car.lf, self.rear: -car.lr}
        out, lin = view.run.run.outputs, view.linear.run.outputs
        self.roads = {w: view.run.roads[view.wheels.index(w)] for w in view.side}
        largest = max([float(np.abs(out[f"{n}_{w}"]).max()) for w in view.side for n in ("wheel", "body")]
                      + [float(np.abs(lin[f"body_{w}"]).max()) for w in view.side]
                      + [float(np.abs(r).max()) for r in self.roads.values()] + [1e-4])
        self.scale = float(min(max(DRAWN_MOTION / largest, 1.0), 50.0))
        self.t = view.run.run.t
        self.road_x = np.linspace(-car.lr - OVERHANG - 0.8, car.lf + OVERHANG + 0.8, 61)

    def road(self) -> np.ndarray:
        """The road along the car: the point x ahead of the front wheel is met by it at t + (x - lf)/V."""
        road = self.roads[self.front]
        t = self.t[self.k][:, None] + (self.road_x[None, :] - self.x_axle[self.front]) / self.view.test.speed
        return self.scale * np.interp(t, self.t, road, left=road[0], right=road[-1])

    def body(self, outputs) -> tuple[list, np.ndarray]:
        """The body outline through its two corners' motion (a rigid body: linear in x)."""
        zf, zr = outputs[f"body_{self.front}"][self.k], outputs[f"body_{self.rear}"][self.k]
        xf, xr = self.x_axle[self.front], self.x_axle[self.rear]
        xs = np.array([xr - OVERHANG, xf + OVERHANG, xf + OVERHANG, xr - OVERHANG, xr - OVERHANG])
        z = zr[:, None] + (xs[None, :] - xr) * ((zf - zr) / (xf - xr))[:, None]
        ys = np.array([BODY_BOTTOM, BODY_BOTTOM, BODY_TOP, BODY_TOP, BODY_BOTTOM])[None, :] + self.scale * z
        return np.round(xs, 4).tolist(), ys

    def wheel(self, w: str) -> dict:
        """The rim, the tyre spring and the suspension spring of wheel ``w``, and where it flies."""
        view, s, x = self.view, self.scale, self.x_axle[w]
        out = view.run.run.outputs
        centre = RIM + TYRE + s * out[f"wheel_{w}"][self.k]
        bottom = centre - RIM
        road = s * self.roads[w][self.k]
        static = view.static_load(w) / (view.car.front if w.startswith("front") else view.car.rear).tyre
        free_end = bottom - TYRE - s * static  # where the unloaded tyre would end
        tyre = _spring(x, bottom, np.maximum(road, free_end), coils=3, width=0.05)
        strut = _spring(x, centre + RIM, BODY_BOTTOM + s * out[f"body_{w}"][self.k])
        rim = (np.round(x + RIM * np.cos(_CIRCLE), 4).tolist(), centre[:, None] + RIM * np.sin(_CIRCLE)[None, :])
        return {"rim": rim, "tyre": tyre, "strut": strut, "air": view.airborne(w)[self.k],
                "stop": view.stopped(w)[self.k]}


def _frames_data(g: _Geometry, offset: float = 0.0) -> list[list[dict]]:
    """Every frame's trace data, in the traces' order (road, body, linear body, then each wheel's three),
    drawn ``offset`` [m] up (a second car under the first)."""
    view = g.view
    rows = [(np.round(g.road_x, 4).tolist(), np.round(g.road(), 4), None)]
    for outputs in (view.run.run.outputs, view.linear.run.outputs):
        xs, ys = g.body(outputs)
        rows.append((xs, np.round(ys, 4), None))
    for w in view.side:
        parts = g.wheel(w)
        for name in ("rim", "tyre", "strut"):
            xs, ys = parts[name]
            mask = (parts["stop"], _STRUT_LINES) if name == "strut" else (parts["air"], _WHEEL_LINES)
            rows.append((xs, np.round(ys, 4), mask))
    return _typed_frames(rows, g.k.size, offset)


def _typed_frames(rows: list, n: int, offset: float = 0.0) -> list[list[dict]]:
    """Frames from ``(xs, ys one row a frame, (mask, (line where True, line where False)) or None)`` rows,
    as float32 typed arrays (plotly.js decodes them): as lists of floats their JSON took longer to encode
    than the runs to compute. A wheel's rim and tyre are red while it flies, a suspension orange on its stop."""
    xs_typed = [typed_array(np.asarray(xs)) for xs, _, _ in rows]
    ys_typed = [typed_rows(np.asarray(ys)[:n] + offset) for _, ys, _ in rows]
    frames = []
    for i in range(n):
        data = []
        for (_, _, mask), x_typed, y_typed in zip(rows, xs_typed, ys_typed):
            d = {"x": x_typed, "y": y_typed[i]}
            if mask is not None:
                d["line"] = mask[1][0] if mask[0][i] else mask[1][1]
            data.append(d)
        frames.append(data)
    return frames


#: How far apart [m, drawn] two cars are stacked in one side view (the flat-ride demonstration).
STACK = BODY_TOP + 1.2


def _styles(view: CarRoadView, first: bool, label: str) -> list[dict]:
    """The traces' looks of one car, in :func:`_frames_data` order (the legend names the first car's)."""
    tag = f"{label}: " if label and not first else ""  # the legend names the first car's parts plainly
    styles = [
        {"name": f"{tag}road", "mode": "lines", "line": {"color": "#7f8c8d", "width": 3}},
        {"name": f"{tag}body (tyres can leave the road)", "mode": "lines", "fill": "toself",
         "fillcolor": "rgba(24,188,156,0.35)", "line": {"color": theme.COLOR_S2, "width": 2}},
        {"name": f"{tag}body, linear car", "mode": "lines",
         "line": {"color": theme.COLOR_S1, "width": 1.5, "dash": "dot"}},
    ]
    for style in styles:
        style["showlegend"] = first
    for w in view.side:
        name = f"{tag}{wheel_label(w)}"
        styles += [{"name": f"{name} wheel", "mode": "lines", "showlegend": False},
                   {"name": f"{name} tyre", "mode": "lines", "showlegend": False},
                   {"name": f"{name} suspension", "mode": "lines", "showlegend": False,
                    "line": {"color": theme.MUTED, "width": 1.5}}]
    return styles


def _rear_frames(g: _Geometry) -> tuple[list[dict], list[list[dict]]]:
    """A full car from behind, on the side view's scale and axes x2/y2: each axle's body section rolling
    on its two wheels over their own roads (the front axle faint behind the rear). The looks of the
    traces, and every frame's data in their order."""
    view, s, k = g.view, g.scale, g.k
    out = view.run.run.outputs
    styles, rows = [], []
    for axle, alpha in (("front", 0.35), ("rear", 1.0)):
        half = (view.car.track_front if axle == "front" else view.car.track_rear) / 2.0
        left, right = out[f"body_{axle}_left"][k], out[f"body_{axle}_right"][k]
        xs = np.array([-half - 0.25, half + 0.25, half + 0.25, -half - 0.25, -half - 0.25])
        z = left[:, None] + (xs[None, :] + half) * ((right - left) / (2.0 * half))[:, None]
        ys = np.array([BODY_BOTTOM, BODY_BOTTOM, BODY_TOP, BODY_TOP, BODY_BOTTOM])[None, :] + s * z
        styles.append({"name": f"{axle} axle from behind", "mode": "lines", "fill": "toself", "opacity": alpha,
                       "showlegend": False, "fillcolor": "rgba(24,188,156,0.35)", "line": {"color": theme.COLOR_S2}})
        rows.append((xs, ys, None))
        for side, x in (("left", -half), ("right", half)):  # seen from behind, the car's left is on the left
            w = f"{axle}_{side}"
            centre = RIM + TYRE + s * out[f"wheel_{w}"][k]
            road = s * view.run.roads[view.wheels.index(w)][k]
            static = view.static_load(w) / (view.car.front if axle == "front" else view.car.rear).tyre
            tyre = _spring(x, centre - RIM, np.maximum(road, centre - RIM - TYRE - s * static), coils=3, width=0.05)
            strut = _spring(x, centre + RIM, BODY_BOTTOM + s * out[f"body_{w}"][k])
            air = (view.airborne(w)[k], _WHEEL_LINES)
            rows += [(np.array([x - 0.3, x + 0.3]), np.column_stack([road, road]), None),
                     (x + RIM * np.cos(_CIRCLE), centre[:, None] + RIM * np.sin(_CIRCLE)[None, :], air),
                     (np.asarray(tyre[0]), tyre[1], air),
                     (np.asarray(strut[0]), strut[1], (view.stopped(w)[k], _STRUT_LINES))]
            styles += [{"name": f"{wheel_label(w)} road", "mode": "lines", "line": {"color": "#7f8c8d", "width": 3}},
                       {"name": f"{wheel_label(w)} wheel", "mode": "lines"},
                       {"name": f"{wheel_label(w)} tyre", "mode": "lines"},
                       {"name": f"{wheel_label(w)} suspension", "mode": "lines",
                        "line": {"color": theme.MUTED, "width": 1.5}}]
            for style in styles[-4:]:
                style.update(showlegend=False, opacity=alpha)
    for style in styles:
        style.update(xaxis="x2", yaxis="y2")
    return styles, _typed_frames(rows, k.size)


def side_view(view: CarRoadView, *others: CarRoadView, labels: tuple[str, ...] = ()) -> dict:
    """The car from the side over the run, as an animation of :data:`FRAMES` frames; ``others`` (over the
    same road) stacked under it, on the same scale, each named by its ``labels`` entry."""
    views = (view, *others)
    labels = labels or ("",) * len(views)
    n = view.run.run.t.size
    samples = np.unique(np.linspace(0, n - 1, min(FRAMES, n)).round().astype(int))
    geometries = [_Geometry(v, samples) for v in views]
    scale = min(g.scale for g in geometries)
    for g in geometries:
        g.scale = scale
    g = geometries[0]
    every = [sum(rows, []) for rows in zip(*(_frames_data(h, -i * STACK) for i, h in enumerate(geometries)))]
    styles = sum((_styles(v, i == 0, label) for i, (v, label) in enumerate(zip(views, labels))), [])
    behind = not others and view.car.full and not np.array_equal(view.run.roads[0], view.run.roads[1])
    if behind:  # the tracks differ: the roll shows from behind, beside the side view
        rear_styles, rear_frames = _rear_frames(g)
        styles += rear_styles
        every = [a + b for a, b in zip(every, rear_frames)]
    data = [{"type": "scatter", "hoverinfo": "skip", **style, **d} for style, d in zip(styles, every[0])]
    frames = [{"name": f"{g.t[k]:.3f}", "data": d} for k, d in zip(samples, every)]
    step_ms = float(g.t[-1]) / max(len(samples) - 1, 1) * 1e3

    def play(label: str, slow: float) -> dict:
        return {"label": label, "method": "animate",
                "args": [None, {"frame": {"duration": step_ms * slow, "redraw": False}, "fromcurrent": True,
                                "transition": {"duration": 0}, "mode": "immediate"}]}

    pause = {"label": "Pause", "method": "animate",
             "args": [[None], {"frame": {"duration": 0, "redraw": False}, "mode": "immediate"}]}
    car = view.car
    layout = {
        "template": theme.TEMPLATE_JSON, "margin": {"l": 20, "r": 20, "t": 30, "b": 90}, "showlegend": True,
        "legend": {"orientation": "h", "x": 0.0, "y": 1.0, "yanchor": "bottom"},
        "xaxis": {"range": [float(g.road_x[0]), float(g.road_x[-1])], "visible": False, "fixedrange": True,
                  "domain": [0.0, 0.66] if behind else [0.0, 1.0]},
        "yaxis": {"range": [-0.45 - (len(views) - 1) * STACK, BODY_TOP + 0.6], "visible": False, "scaleanchor": "x",
                  "fixedrange": True},
        "annotations": [{"xref": "paper", "yref": "paper", "x": 1.0, "y": 0.0, "xanchor": "right", "showarrow": False,
                         "font": {"size": 11, "color": theme.MUTED},
                         "text": f"vertical motions ×{g.scale:.3g}; front on the right, τ = "
                                 f"{car.delay(view.test.speed) * 1e3:.4g} ms<br>red: a wheel in the air; orange: a bump "
                                 "stop acting"}]
        + [{"xref": "x", "yref": "y", "x": float(g.road_x[0]), "y": BODY_TOP + 0.35 - i * STACK, "xanchor": "left",
            "showarrow": False, "text": label, "font": {"size": 16}} for i, label in enumerate(labels) if label],
        "updatemenus": [{"type": "buttons", "direction": "left", "x": 0.0, "y": -0.02, "xanchor": "left",
                         "yanchor": "top", "showactive": False, "pad": {"t": 4},
                         "buttons": [play("Play", 1.0), play("Slow ×¼", 4.0), pause]}],
        # The slider under the buttons, across the width: beside them it ran over them on a phone.
        "sliders": [{"x": 0.0, "len": 1.0, "y": -0.12, "yanchor": "top", "pad": {"t": 4},
                     "currentvalue": {"prefix": "t = ", "suffix": " s", "font": {"size": 12}, "xanchor": "right"},
                     "steps": [{"label": f"{g.t[k]:.2f}", "method": "animate",
                                "args": [[f"{g.t[k]:.3f}"], {"frame": {"duration": 0, "redraw": False},
                                                             "mode": "immediate", "transition": {"duration": 0}}]}
                               for k in samples]}],
        "uirevision": "road-car",
    }
    if behind:
        half = max(car.track_front, car.track_rear) / 2.0 + 0.5
        layout["xaxis2"] = {"range": [-half, half], "visible": False, "fixedrange": True, "domain": [0.7, 1.0]}
        layout["yaxis2"] = {**layout["yaxis"], "scaleanchor": "x2", "anchor": "x2"}
        layout["annotations"].append({"xref": "x2", "yref": "y2", "x": 0.0, "y": BODY_TOP + 0.35, "showarrow": False,
                                      "text": "from behind (front axle faint)",
                                      "font": {"size": 12}})
    return {"data": data, "layout": layout, "frames": frames}


_PANELS = (("seat_acc", "seat acceleration", "m/s²", 1.0, (0.70, 1.0)),
           ("tyre_force", "dynamic tyre force", "N", 1.0, (0.36, 0.64)),
           ("travel", "suspension travel", "mm", 1e3, (0.0, 0.30)))
_WHEEL_COLORS = ("#18bc9c", "#3498db", "#e67e22", "#8e44ad")


def series_figure(view: CarRoadView) -> dict:
    """Seat acceleration, each wheel's tyre force and travel over time: non-linear solid, linear dotted."""
    t = view.run.run.t
    stride = max(1, math.ceil(t.size / MAX_PLOT_POINTS))
    dt = float(t[1] - t[0]) * stride if t.size > 1 else 1.0
    data, layout = [], {"template": theme.TEMPLATE_JSON, "margin": {"l": 64, "r": 16, "t": 28, "b": 48},
                        "legend": {"orientation": "h", "x": 0.0, "y": 1.0, "yanchor": "bottom"},
                        "hovermode": "closest", "uirevision": "road-car-series", "annotations": [], "shapes": []}
    for i, (name, label, unit, factor, domain) in enumerate(_PANELS, start=1):
        suffix = "" if i == 1 else str(i)
        keys = [(name, "seat", theme.COLOR_S1)] if name == "seat_acc" else [
            (f"{name}_{w}", wheel_label(w), c) for w, c in zip(view.wheels, _WHEEL_COLORS)]
        for key, who, color in keys:
            for run, dash, tag in ((view.run, "solid", ""), (view.linear, "dot", " linear")):
                data.append({"type": "scatter", "mode": "lines", "name": f"{who}{tag}", "legendgroup": f"{who}{tag}",
                             "showlegend": i < 3, "x0": 0.0, "dx": dt,  # the travel panel's wheels are the tyres' above
                             "y": typed_array(run.run.outputs[key][::stride] * factor),
                             "xaxis": f"x{suffix}", "yaxis": f"y{suffix}",
                             "line": {"color": color, "width": 2 if not tag else 1.2, "dash": dash},
                             "hovertemplate": f"{who}{tag}<br>t %{{x:.3f}} s<br>%{{y:.4g}} {unit}<extra></extra>"})
        layout[f"yaxis{suffix}"] = theme.axis(unit, domain=list(domain), anchor=f"x{suffix}")
        layout[f"xaxis{suffix}"] = theme.axis("time t [s]" if i == len(_PANELS) else "", anchor=f"y{suffix}",
                                             showticklabels=i == len(_PANELS), range=[0.0, float(t[-1])],
                                             **({} if i == 1 else {"matches": "x"}))
        layout["annotations"].append({"xref": f"x{suffix} domain", "yref": f"y{suffix} domain", "x": 0.01, "y": 1.0,
                                      "xanchor": "left", "yanchor": "top", "showarrow": False, "text": label,
                                      "font": {"size": 12, "color": theme.MUTED}, "bgcolor": "rgba(255,255,255,0.8)"})
    for y in (view.free_travel * 1e3, -view.free_travel * 1e3):  # where the bump stops begin
        layout["shapes"].append({"type": "line", "xref": "x3 domain", "yref": "y3", "x0": 0, "x1": 1, "y0": y, "y1": y,
                                 "line": {"color": theme.MUTED, "width": 1, "dash": "dash"}})
    return {"data": data, "layout": layout}


def pitch_figure(views: tuple[CarRoadView, ...], labels: tuple[str, ...]) -> dict:
    """The body's pitch [deg] of each car over time, in large type (the flat-ride demonstration's plot)."""
    data = []
    for view, label, color in zip(views, labels, (theme.COLOR_S2, theme.COLOR_S1)):
        t = view.run.run.t
        stride = max(1, math.ceil(t.size / MAX_PLOT_POINTS))
        data.append({"type": "scatter", "mode": "lines", "name": label, "x0": 0.0, "dx": float(t[1] - t[0]) * stride,
                     "y": typed_array(np.degrees(view.run.run.outputs["pitch"][::stride])),
                     "line": {"color": color, "width": 3.5},
                     "hovertemplate": f"{label}<br>t %{{x:.3f}} s<br>%{{y:.3f}}°<extra></extra>"})
    tau = views[0].car.delay(views[0].test.speed)
    layout = {"template": theme.TEMPLATE_JSON, "font": {**theme.FONT, "size": 20},
              "margin": {"l": 90, "r": 24, "t": 20, "b": 70},
              "xaxis": theme.axis("time t [s]", range=[0.0, float(views[0].run.run.t[-1])]),
              "yaxis": theme.axis("pitch θ [°] (nose up)"),
              "legend": {"orientation": "h", "x": 0.0, "y": 1.02, "yanchor": "bottom", "font": {"size": 18}},
              "shapes": [{"type": "line", "xref": "x", "yref": "paper", "x0": tau, "x1": tau, "y0": 0, "y1": 1,
                          "line": {"color": theme.MUTED, "width": 1.5, "dash": "dot"}}],
              "annotations": [{"xref": "x", "yref": "paper", "x": tau, "y": 1.0, "xanchor": "left", "showarrow": False,
                               "text": " the rear wheel meets the bump", "font": {"size": 14, "color": theme.MUTED}}],
              "uirevision": "road-flat-ride"}
    return {"data": data, "layout": layout}
