"""Figure builders: traces, axes and the numbers they carry, checked against core."""

import base64
import json

import numpy as np
import pytest

from core.quarter_car.model import QuarterCar, dmf_closed_form
from pages import _explorer_model as model
from pages._explorer_figures import explorer_figure
from pages._figures import typed_array, typed_rows
from pages._optimiser_figures import fig9_figure, fig10_figure, sweep_figure


def decode(array) -> np.ndarray:
    """A plotly typed array (or a list) back to numbers."""
    if isinstance(array, dict):
        return np.frombuffer(base64.b64decode(array["bdata"]), dtype=np.dtype(array["dtype"]).newbyteorder("<"))
    return np.asarray(array, dtype=float)


def test_typed_array_round_trips_to_float32():
    values = np.array([0.0, 1.5, 1e5, 3.14159265])
    assert decode(typed_array(values)) == pytest.approx(values, rel=1e-7)


def test_typed_rows_are_each_rows_typed_array():
    values = np.random.default_rng(3).normal(size=(5, 7)) * 10.0 ** np.arange(7)
    rows = typed_rows(values)
    assert rows == [typed_array(r) for r in values]
    assert decode(rows[2]) == pytest.approx(values[2], rel=1e-7)


def test_explorer_figure_carries_eq17_and_eq20_curves_and_the_exact_peaks():
    values = model.default_values()
    view = model.explore(values)
    figure = explorer_figure(view)
    lines = [t for t in figure["data"] if t["mode"] == "lines"]
    assert [t["name"][:2] for t in lines] == ["S1", "S2"]
    f_hz = decode(lines[0]["x"])
    assert len(f_hz) == model.N_POINTS + 2  # the even grid and both peaks' frequencies
    car = dict(m1=values["m1"], m2=values["m2"], k1=values["k1"], k2=values["k2"])
    # The paper's printed closed forms, independent of the network assembly of core.
    expected1 = dmf_closed_form("S1", QuarterCar(**car, c=values["c1"]), f_hz)
    expected2 = dmf_closed_form("S2", QuarterCar(**car, c=values["c2"], b=values["b"]), f_hz)
    assert decode(lines[0]["y"]) == pytest.approx(expected1, rel=1e-6)
    assert decode(lines[1]["y"]) == pytest.approx(expected2, rel=1e-6)
    (markers,) = [t for t in figure["data"] if t["mode"] == "markers"]
    assert len(markers["y"]) == 2 and markers["y"] == [view.peak1.J, view.peak2.J]
    # The marked peak is the band maximum: no grid point lies above it, and it is on the curve.
    for peak_y, curve in zip(markers["y"], (expected1, expected2)):
        assert peak_y >= curve.max() * (1 - 1e-6)
        assert peak_y == pytest.approx(curve.max(), rel=1e-3)
    assert figure["layout"]["xaxis"]["type"] == "linear"


@pytest.mark.parametrize("fmax", [50.0, 1e3, 1e4])
def test_each_drawn_curve_reaches_the_band_peak_the_numbers_report(fmax):
    # Issue 22: with fmax = 1e4 Hz the 2,000-point grid stepped over S1's resonance at 2.24 Hz and the
    # drawn S1 curve peaked at 1.0 beside a reported band peak of 1.4845.
    view = model.explore({**model.default_values(), "fmax": fmax})
    lines = [t for t in explorer_figure(view)["data"] if t["mode"] == "lines"]
    for line, peak in zip(lines, (view.peak1, view.peak2)):
        assert decode(line["y"]).max() == pytest.approx(peak.J, rel=1e-6)  # float32 on the wire
        assert peak.f_peak_hz in view.f_hz
    assert np.all(np.diff(view.f_hz) > 0)


def test_with_frequencies_inserts_each_frequency_once_inside_the_span():
    from core.rational.response import with_frequencies

    grid = np.linspace(0.0, 10.0, 11)
    assert list(with_frequencies(grid, [2.5, 3.0, None, float("nan"), 11.0, -1.0, 2.5])) == [
        0.0, 1.0, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]
    assert with_frequencies(grid, []) is not None and len(with_frequencies(grid, [])) == 11


def test_topology_curves_reach_their_band_peaks():
    from core.presets import load_preset
    from pages import _topology_model as topology

    for name in ("s1", "s2", "series_inerter_damper"):
        curve = topology.curve(name, load_preset(name).network)
        assert curve.dmf.max() == pytest.approx(curve.peak.J, rel=1e-9)


def test_explorer_figure_fills_the_frame_the_browser_fills():
    # The server's figure and explorer.js start from the same frame: same traces, same layout.
    from pages._explorer_figures import explorer_frame

    frame = explorer_frame()
    figure = explorer_figure(model.explore(model.default_values()))
    for trace, style in zip(figure["data"], frame["curves"] + [frame["markers"]]):
        assert {k: v for k, v in trace.items() if k not in ("x", "y", "text", "marker")} == {
            k: v for k, v in style.items() if k != "marker"}
    assert {k: v for k, v in figure["layout"].items() if k not in ("xaxis", "yaxis", "uirevision")} == {
        k: v for k, v in frame["layout"].items() if k not in ("xaxis", "yaxis")}


def test_explorer_figure_is_small_json():
    figure = explorer_figure(model.explore(model.default_values()))
    assert len(json.dumps(figure)) < 120_000


def test_log_axes_and_a_log_spaced_grid():
    values = model.default_values()
    view = model.explore(values, log_x=True)
    figure = explorer_figure(view, log_x=True, log_y=True)
    assert figure["layout"]["xaxis"]["type"] == "log" and figure["layout"]["yaxis"]["type"] == "log"
    f_hz = decode(figure["data"][0]["x"])
    peaks = [view.peak1.f_peak_hz, view.peak2.f_peak_hz]
    f_hz = f_hz[~np.isin(f_hz, np.float32(peaks))]  # the even grid, without the peaks drawn through
    assert f_hz[0] == pytest.approx(values["fmax"] * 1e-3, rel=1e-6)
    ratios = f_hz[1:] / f_hz[:-1]
    assert ratios == pytest.approx(np.full(ratios.size, ratios[0]), rel=1e-4)


def test_an_undamped_s1_has_no_peak_marker():
    values = {**model.default_values(), "c1": 0.0}
    view = model.explore(values)
    assert view.peak1.unbounded
    figure = explorer_figure(view)
    (markers,) = [t for t in figure["data"] if t["mode"] == "markers"]
    assert markers["y"] == [view.peak2.J] and markers["text"][0].startswith("band peak J of S2")


TABLE = {
    "rows": [
        {"k2": 50e3, "c1": 7969.0, "J1": 1.48, "c2": 9050.0, "b2": 213.3, "J2": 1.245,
         "paper": {"c1": 7967.0, "c2": 9019.0, "b2": 214.2, "J1": 1.481, "J2": 1.246}},
        {"k2": 60e3, "c1": 8366.0, "J1": 1.53, "c2": 9388.0, "b2": 229.6, "J2": 1.27,
         "paper": {"c1": 8366.0, "c2": 9388.0, "b2": 229.6, "J1": 1.531, "J2": 1.271}},
    ],
    "improvement_pct": {"relative_to_J2": 20.0, "relative_to_J1": 16.0},
    "elapsed_s": 0.5,
}


def test_fig9_plots_j_against_k2_in_kn_per_m():
    figure = fig9_figure(TABLE)
    assert [t.name for t in figure.data] == ["S1 optimised", "S2 optimised", "S1 at Tab. 2's c",
                                             "S2 at Tab. 2's c, m_i"]
    assert list(figure.data[0].x) == [50, 60]
    assert list(figure.data[1].y) == [1.245, 1.27]
    assert list(figure.data[3].y) == [1.246, 1.271]


def test_fig10_has_an_s1_and_an_s2_curve_per_k2():
    f_hz = np.linspace(0, 50, 5)
    curves = [{"k2": k2, "f_hz": f_hz, "dmf1": f_hz + i, "dmf2": f_hz - i} for i, k2 in enumerate((50e3, 60e3))]
    figure = fig10_figure(curves)
    assert [t.name for t in figure.data] == ["S1, k₂ = 50 kN/m", "S2, k₂ = 50 kN/m", "S1, k₂ = 60 kN/m",
                                             "S2, k₂ = 60 kN/m"]
    assert list(figure.data[2].y) == list(f_hz + 1)
    assert figure.data[0].line.dash == "dash" and figure.data[1].line.dash is None


def test_sweep_figure_scales_stiffness_to_kn_per_m():
    result = {"param": "k1", "values": [100e3, 200e3], "S1": [{"J": 1.5}, {"J": 1.6}],
              "S2": [{"J": 1.2}, {"J": 1.3}]}
    figure = sweep_figure(result)
    assert list(figure.data[0].x) == [100, 200]
    assert list(figure.data[1].y) == [1.2, 1.3]
    assert "k₁" in figure.layout.xaxis.title.text
