"""/ride's model and callbacks, called directly with their inputs, against core."""

import json

import dash
from plotly.io.json import to_json_plotly
import pytest

from core.optimise.paper import optimise
from core.ride import quarter_car_measures, ride_measures
from core.presets import load_preset
from core.road.spectrum import Road
from pages import _format as fmt
from pages import _ride_model as model


def _text(component) -> str:
    """The component tree as readable JSON text (unicode and < > unescaped)."""
    return json.dumps(json.loads(to_json_plotly(component)), ensure_ascii=False)


def page():
    from pages import ride  # registered by app.py

    return ride


def texts(state):
    return [fmt.typed(state[n]) for n in page().SLIDERS]


def _update(state, study=None, kappa=None):
    return page().update(texts(state), fmt.typed(state["kappa"]) if kappa is None else kappa, state["road"],
                         state["preset"] or None, state["objective"], study)


def test_layout_takes_the_query_and_reports_a_bad_link():
    lay = page().layout(road="C", k2="60000", speed="abc")
    text = _text(lay)
    assert "ride-measures" in text and "ride-pareto" in text and "ride-comparison" in text
    state, problems = model.from_query({"road": "C", "k2": "60000", "speed": "abc"})
    assert state["road"] == "C" and state["k2"] == 60000.0 and state["speed"] == 25.0
    assert len(problems) == 1 and "speed" in problems[0].lower() or "V speed" in problems[0]


def test_a_link_speed_read_two_ways_is_refused_with_both_readings():
    state, problems = model.from_query({"road": "C", "speed": "1,000"})  # float() of "1.000": 1 m/s
    assert state["speed"] == model.default_state()["speed"] and len(problems) == 1
    assert "reads as 1 (decimal comma) or 1000 (thousands separator)" in problems[0]


def test_query_round_trips():
    state = {**model.default_state(), "road": "D", "speed": 18.0, "preset": "series_inerter_damper",
             "objective": "J1w", "b": 300.0}
    from urllib.parse import parse_qsl

    again, problems = model.from_query(dict(parse_qsl(model.to_query(state)[1:])))
    assert problems == [] and again == state


def test_update_shows_cores_measures():
    state = {**model.default_state(), "road": "C", "speed": 20.0}
    out = _update(state)
    measures, transfer, pareto, comparison, stale, query, alert, is_open, invalid, bad_kappa, disabled = out
    road = Road.from_class("C", 20.0)
    s1 = quarter_car_measures(30.0, 350.0, 230e3, 50e3, state["c1"], 0.0, road)
    table = _text(measures[0])
    assert fmt.quantity(s1.J1, "m/s²") in table and fmt.quantity(s1.J3, "N") in table
    assert is_open is False and not any(invalid) and bad_kappa is False
    assert disabled is True  # a class is chosen: kappa is the class's
    assert "road=C" in query and "speed=20" in query
    assert len(transfer["data"]) == 6 and transfer["layout"]["yaxis"]["type"] == "log"
    assert "Update" in stale


def test_preset_design_uses_the_car_and_the_study_optimum():
    state = {**model.default_state(), "preset": "series_inerter_damper"}
    view = model.compute(state)
    assert [d.key for d in view.designs] == ["S1", "S2", "series_inerter_damper"]
    net = model.preset_network("series_inerter_damper", state)
    assert net.branch("A").value == state["k2"] and net.branch("D").value == state["m1"]
    assert view.designs[2].measures == ride_measures(net, Road())
    study = {"preset": "series_inerter_damper", "car": model.car_of(state), "objective": "J1",
             "preset_values": {"B": 2000.0, "G": 300.0}}
    tuned = model.compute(state, study)
    assert tuned.preset_note == "optimised for J1"
    assert tuned.designs[2].measures == ride_measures(net.with_values({"B": 2000.0, "G": 300.0}), Road())
    pct = tuned.improvements["series_inerter_damper"]["J1"]
    assert pct == pytest.approx(100 * (view.designs[0].measures.J1 - tuned.designs[2].measures.J1)
                                / view.designs[0].measures.J1)


@pytest.mark.parametrize("change, words", [
    ({"k2": "abc"}, "must be a number"), ({"speed": "0"}, "greater than 0"), ({"m2": "-5"}, "greater than 0"),
    ({"c1": ""}, "is empty"), ({"b": "1e9"}, "<= 100000"),
])
def test_bad_input_names_the_problem_and_keeps_the_last_figures(change, words):
    state = model.default_state()
    boxes = texts(state)
    for name, typed in change.items():
        boxes[page().SLIDERS.index(name)] = typed
    out = page().update(boxes, "5e-07", "kappa", None, "J1", None)
    assert all(o is dash.no_update for o in out[:6])
    assert out[7] is True and words in _text(out[6][0])
    assert out[8][page().SLIDERS.index(next(iter(change)))] is True


def test_bad_kappa_is_marked():
    out = _update(model.default_state(), kappa="-1")
    assert out[7] is True and out[9] is True and out[10] is False  # custom road: the box stays enabled


def test_optimise_sets_the_optima_of_the_chosen_measure():
    state = model.default_state()
    boxes, status = page().optimise(1, texts(state), "5e-07", "kappa", None, "J3")
    values = dict(zip(page().SLIDERS, boxes))
    s1 = optimise("S1", m1=30.0, m2=350.0, k1=230e3, k2=50e3, objective="J3")
    s2 = optimise("S2", m1=30.0, m2=350.0, k1=230e3, k2=50e3, objective="J3")
    assert float(values["c1"]) == pytest.approx(s1.c, rel=1e-5)
    assert float(values["c2"]) == pytest.approx(s2.c, rel=1e-5) and float(values["b"]) == pytest.approx(s2.b, abs=1e-3)
    assert "J3" in status
    bad = list(texts(state))
    bad[0] = "x"
    # No box changes: a list of no_update a box (Dash refuses a bare one for an ALL output: a 500).
    assert page().optimise(1, bad, "5e-07", "kappa", None, "J1")[0] == [dash.no_update] * len(bad)


STUDIED = {"k2": 60e3, "m1": 35.0, "m2": 250.0, "k1": 150e3}


@pytest.fixture(scope="module")
def studied():
    """One car's studies (Pareto fronts and the layout comparison: seconds), shared by this module's tests."""
    state = {**model.default_state(), **STUDIED}
    return state, model.studies(state)


def test_studies_draw_fronts_marks_and_the_table_rescaled_to_the_road(studied):
    state, study = studied
    assert json.loads(json.dumps(study)) == study  # JSON-ready for a dcc.Store
    s2_front = study["fronts"]["S2"]
    assert s2_front[0]["J1"] <= study["fronts"]["S1"][0]["J1"]
    out = _update(state, study)
    pareto = out[2]
    names = [t["name"] for t in pareto["data"]]
    assert names[:2] == ["S1: Pareto front", "S2: Pareto front"] and "S2: this design" in names
    assert out[4] == ""  # the study matches the settings
    # Another road: the same optima, every measure scaled by sqrt(V kappa).
    rough = {**state, "road": "D"}
    out_rough = _update(rough, study)
    scale = Road.from_class("D").rms_factor / Road().rms_factor
    assert out_rough[2]["data"][0]["x"][0] == pytest.approx(study["fronts"]["S1"][0]["J1"] * scale)
    table = _text(out_rough[3])
    row = study["comparison"]["rows"][0]
    assert fmt.quantity(row["S1"]["value"] * scale, "m/s²") in table
    moved = _update({**state, "k2": 70e3}, study)
    assert "another car" in moved[4]


def test_the_measures_do_not_wait_for_the_fronts_and_the_fronts_arrive_on_their_own(studied):
    # The study is a State of update (Dash holds back a callback whose input a running background
    # job will write): the measures come at once; show_study draws the fronts when they arrive.
    from dash._callback import GLOBAL_CALLBACK_MAP

    from app import app

    state, study = studied
    ride = page()
    # Dash moves the callbacks into the app's map once it serves (the browser tests in this process).
    wiring = next(c for key, c in {**GLOBAL_CALLBACK_MAP, **app.callback_map}.items()
                  if key.startswith("..ride-measures.children"))
    assert ride.Ids.STUDY in [i["id"] for i in wiring["state"]]
    assert ride.Ids.STUDY not in [i["id"] for i in wiring["inputs"]]
    figure, table, stale = ride.show_study(study, texts(state), state["kappa"], state["road"], state["preset"],
                                           state["objective"])
    assert [t["name"] for t in figure["data"]][:2] == ["S1: Pareto front", "S2: Pareto front"]
    assert stale == "" and _update(state, study)[2] == figure
    bad = texts(state)
    bad[0] = "heavy"
    with pytest.raises(dash.exceptions.PreventUpdate):
        ride.show_study(study, bad, state["kappa"], state["road"], state["preset"], state["objective"])


def test_run_studies_returns_a_study_or_says_what_to_fix():
    state = model.default_state()
    fn = getattr(page().run_studies, "__wrapped__", page().run_studies)
    bad = list(texts(state))
    bad[0] = ""
    result = fn(1, bad, "5e-07", "kappa", None, "J1")
    assert result[0] is dash.no_update and "red" in result[1]


def test_comparison_rows_write_a_missing_optimum_as_a_dash():
    from pages._ride_figures import comparison_rows

    study = {"objective": "J1", "comparison": {"layouts": ["S1", "x"], "titles": {"S1": "S1", "x": "x"},
                                               "rows": [{"k2": 5e4, "S1": {"value": 1.0, "improvement_pct": 0.0},
                                                         "x": {"value": None, "improvement_pct": None}}]}}
    header, rows = comparison_rows(study, 2.0)
    assert header == ["k2 [kN/m]", "S1", "x"]
    assert rows == [["50", "2 m/s²", f"{fmt.MISSING} ({fmt.MISSING})"]]


def test_a_network_linked_from_the_catalogue_is_a_design_of_its_own():
    from pages._catalogue_model import encode_network

    net = load_preset("series_inerter_damper").network.with_values({"B": 3000.0, "G": 250.0})
    link = encode_network(net.to_dict())
    state, problems = model.from_query({"network": link, "road": "B"})
    assert problems == [] and state["network"] == link
    assert "network=" in model.to_query(state)
    out = page().update(texts(state), "5e-07", "B", None, "J1", None, link)
    table = _text(out[0][0])
    assert fmt.quantity(ride_measures(net, Road.from_class("B")).J1, "m/s²") in table
    assert "network vs S1" in table
    assert [t["name"] for t in out[1]["data"][:3]] == ["S1: damper", "S2: damper + inerter",
                                                      "linked network (its own car)"]
    bad = page().update(texts(state), "5e-07", "B", None, "J1", None, "not-a-network")
    assert bad[7] is True and "linked network" in _text(bad[6][0])
