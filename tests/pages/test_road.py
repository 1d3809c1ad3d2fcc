"""/road's model, figures and callback called directly, against ``core.simulate``'s own numbers."""

import base64
from urllib.parse import parse_qsl, urlparse

import dash
import numpy as np
import pytest

from app import app  # noqa: F401  (registers the pages)
from core.presets import load_preset
from core.road_profiles import ROAD_TEST_PARAMS, RoadTest
from core.simulate import simulate
from pages import _road_model as model
from pages import road as page
from pages._ids import RoadIds as Ids
from pages._road_figures import classroom_figure, road_figure

DEFAULTS = {name: ROAD_TEST_PARAMS[name].default for name in model.PAGE_PARAMS}


def f4(series: dict) -> np.ndarray:
    """A float32 typed array as the browser decodes it."""
    assert series["dtype"] == "f4"
    return np.frombuffer(base64.b64decode(series["bdata"]), dtype="<f4")


def ids_of(name: str) -> list[dict]:
    return [{"type": Ids.CONTROL, "param": p} for p in model.PAGE_PARAMS]


def call(design="s2", mode="lab", **values):
    controls = {**DEFAULTS, **values}
    ids = ids_of("control")
    return page.recompute(design, [controls[i["param"]] for i in ids], ids, mode)


def test_the_callback_runs_s1_and_the_design_as_the_engine_does():
    run, figure, numbers, title, warnings, warnings_open, alert, alert_open, classroom, lab, styles = call()
    s1 = simulate(load_preset("s1").network, RoadTest())
    s2 = simulate(load_preset("s2").network, RoadTest())
    assert [car["id"] for car in run["cars"]] == ["s1", "s2"]
    assert run["cars"][1]["inerter"] and not run["cars"][0]["inerter"]
    stride = run["dt"] / 1e-3
    assert stride == int(stride) and run["n"] == len(range(0, s1.t.size, int(stride)))
    np.testing.assert_allclose(f4(run["cars"][1]["body"]), s2.body[::int(stride)], rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(f4(run["road"]), s1.road[::int(stride)], atol=1e-8)
    np.testing.assert_allclose(f4(run["cars"][0]["tyre"]), s1.tyre_force[::int(stride)] / s1.static_load,
                               rtol=1e-6, atol=1e-7)
    assert run["cars"][1]["lift_off_s"] == pytest.approx(s2.lift_off_s)
    assert run["duration"] == pytest.approx(3.0) and run["mode"] == "lab"
    # The largest drawn motion is DRAWN_MOTION_PX, whatever the road.
    largest = max(np.abs(s.body).max() for s in (s1, s2))
    assert run["scale"] * max(largest, np.abs(s1.wheel).max(), np.abs(s2.wheel).max(), 0.05) == pytest.approx(
        model.DRAWN_MOTION_PX)
    assert title == "S1 and S2 over a 5 cm × 2 m bump at 10 m/s"
    # The default bump lifts both wheels: both warnings, each named by its design.
    assert warnings_open and [w.children[:16] for w in warnings] == ["S1: tyre lift-of", "S2: tyre lift-of"]
    assert not alert_open
    # Only the bump's parameters are shown.
    shown = {i["param"] for i, style in zip(ids_of("row"), styles) if style == {}}
    assert shown == {"road", "height", "length", "speed", "duration"}
    assert dict(parse_qsl(urlparse(classroom).query)) == {
        "classroom": "1", "design": "s2", "road": "bump", "height": "0.05", "length": "2", "speed": "10",
        "duration": "3"}
    assert lab == "/road?design=s2&road=bump&height=0.05&length=2&speed=10&duration=3"


def test_the_numbers_are_the_runs_peaks_and_rms():
    view = model.road_view("series_inerter_damper", {"road": "sine", "freq": 1.5, "height": 0.02})
    a = simulate(load_preset("s1").network, RoadTest(road="sine", freq=1.5, height=0.02))
    b = simulate(load_preset("series_inerter_damper").network, RoadTest(road="sine", freq=1.5, height=0.02))
    rows = {r["measure"]: r for r in view.rows()}
    assert rows["body_acc"]["peak"] == pytest.approx((a.peak["body_acc"], b.peak["body_acc"]))
    assert rows["travel"]["rms"] == pytest.approx((a.rms["travel"] * 1e3, b.rms["travel"] * 1e3))
    assert rows["body"]["peak"] == pytest.approx((np.abs(a.body).max() * 1e3, np.abs(b.body).max() * 1e3))
    expected = 100 * (a.peak["tyre_force"] - b.peak["tyre_force"]) / a.peak["tyre_force"]
    assert rows["tyre_force"]["peak_pct"] == pytest.approx(expected)
    assert view.design.name == "Inerter in series with the damper"


def test_a_bad_seed_is_named_and_the_last_run_stays():
    out = call(road="random", seed=2.5)
    assert out[:6] == (dash.no_update,) * 6
    assert out[6] == "random seed: seed must be a whole number, got 2.5" and out[7] is True
    assert call(road="random", seed=None)[7] is False  # an empty box: the default seed


def test_every_road_and_design_renders():
    for road in ("bump", "kerb", "sine", "sweep", "random"):
        for design in model.design_ids():
            view = model.road_view(design, {"road": road, "duration": 1.0})
            fig = road_figure(view)
            assert len(fig["data"]) == 6 and fig["layout"]["xaxis2"]["matches"] == "x"
            assert classroom_figure(view)["layout"]["font"]["size"] >= 20
            assert view.payload("classroom")["mode"] == "classroom"


def test_the_figure_marks_the_static_load_and_each_lift_off():
    view = model.road_view("s2", {})
    fig = road_figure(view)
    load_line = fig["layout"]["shapes"][0]
    assert load_line["y0"] == pytest.approx(380 * 9.80665) and load_line["yref"] == "y3"
    lifts = sorted(s["x0"] for s in fig["layout"]["shapes"][1:])
    assert lifts == pytest.approx(sorted(car.sim.lift_off_s for car in view.cars))
    y = f4(fig["data"][1]["y"])
    assert np.abs(y).max() == pytest.approx(view.design.sim.peak["body_acc"], rel=1e-3)


def test_the_query_round_trips_and_bad_values_are_named():
    test = RoadTest(road="random", road_class="D", speed=20.0, seed=3, duration=5.0)
    query = model.to_query("series_inerter_damper", test, classroom=True)
    design, values, classroom, problems = model.from_query(dict(parse_qsl(query[1:])))
    assert (design, classroom, problems) == ("series_inerter_damper", True, [])
    assert RoadTest.from_dict(values) == test
    design, values, classroom, problems = model.from_query({"design": "nope", "height": "tall", "length": "-1"})
    assert design == "s2" and not classroom and values == {}
    assert len(problems) == 3 and "L bump length" in problems[2]


def test_classroom_layout_has_one_plot_one_stage_and_hidden_controls():
    tree = page.layout(classroom="1", road="kerb", height="0.03")
    found = {}

    def walk(component):
        cid = getattr(component, "id", None)
        if isinstance(cid, str):
            found[cid] = component
        children = getattr(component, "children", None)
        for child in children if isinstance(children, (list, tuple)) else [children]:
            if hasattr(child, "to_plotly_json"):
                walk(child)

    walk(tree)
    assert tree.className == "road-classroom"
    assert found[Ids.MODE].data == "classroom" and Ids.STAGE in found and Ids.GRAPH in found
    out = call(mode="classroom", road="kerb", height=0.03)
    assert len(out[1]["data"]) == 2 and out[1]["layout"]["yaxis"]["title"]["text"].startswith("body acceleration")
