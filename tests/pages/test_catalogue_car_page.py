"""/catalogue's half car: one axle's struts ranked, the other fixed, through the page's callbacks."""

from __future__ import annotations

from dataclasses import replace
from urllib.parse import parse_qs, urlparse

import dash
import numpy as np
import pytest
from dash._utils import stringify_id

from core.car import car_measures, example_half_car
from core.car.catalogue import AxleQuestion
from core.car.runs import simulate_car, time_step
from core.catalogue.structures import Strut
from core.errors import InerterLabError
from core.road.profiles import RoadTest
from core.road.spectrum import Road
from pages import _car_model as car_model
from pages import _catalogue_model as model
from pages._ids import CatalogueCarIds as CarIds
from pages._ids import CatalogueIds as Ids
from tests.pages.conftest import in_callback

TEXT_IDS = [{"type": Ids.TEXT, "param": name} for name in model.PARAMS]
QUARTER_TEXTS = [str(p.default) for p in model.PARAMS.values()]


def page():
    from pages import catalogue  # registered by app.py

    return catalogue


def half_boxes(**changed):
    """The half car's boxes as the page shows them (the example car), with ``changed`` typed in."""
    settings = car_model.default_settings("half")
    texts = {**settings["texts"], **changed}
    ids = [{"type": CarIds.TEXT, "param": f} for f in texts]
    struts = settings["struts"]
    return list(texts.values()), list(struts.values()), ids, [{"type": CarIds.STRUT, "axle": a} for a in struts]


def ask(axle="rear", measure="tyre_load.rear", n="1", **changed):
    texts, struts, text_ids, strut_ids = half_boxes(**changed)
    return in_callback(page().ask, 1, QUARTER_TEXTS, TEXT_IDS, "kappa", measure, n, False, "half", axle, texts, struts,
                       text_ids, strut_ids, prop_id=f"{Ids.RUN}.n_clicks")


def run_written(tmp_path_factory, **asked) -> dict:
    """What the page's run of ``ask(**asked)`` writes, in a store of its own."""
    mp = pytest.MonkeyPatch()
    mp.setenv("INERTERLAB_CACHE_DIR", str(tmp_path_factory.mktemp("store")))
    mp.delenv("REDIS_URL", raising=False)
    try:
        request, _ = ask(**asked)
        _, written = in_callback(page().run, lambda step: None, request)
    finally:
        mp.undo()
    return written


@pytest.fixture(scope="module")
def doc(tmp_path_factory):
    """The page's run: N = 1 (S1 and the inerter alone; S2 optimised beside them) on the rear axle of the example half car for the rear tyre load."""
    written = run_written(tmp_path_factory)
    outcome = written[stringify_id(page().JOB.outcome)]["data"]
    assert outcome["status"].startswith("Done: 2 networks ranked by tyre_load.rear")
    assert "on the rear axle of the half car (front axle fixed: k2 || b || c" in outcome["status"]
    assert outcome["question"]["car"] == "half" and outcome["question"]["axle"] == "rear"
    return written[stringify_id(page().JOB.result)]["data"]


def test_the_ranking_is_the_engines_for_the_boxes_car(doc):
    assert doc["car"] == "half" and doc["fixed"]["strut"] == "p(b,c)" and doc["unit"] == "N"
    question = AxleQuestion(example_half_car(), "rear", "tyre_load.rear")
    for entry in doc["networks"]:
        if entry["value"] is not None:
            strut = Strut.parse(entry["id"])
            car = question.with_strut(strut, [entry["params"][s] for s in strut.symbols])
            assert entry["value"] == pytest.approx(car_measures(car, Road()).tyre_load["rear"], rel=1e-9)
    s2 = doc["s2"]
    assert s2["value"] == pytest.approx(question.value(Strut.parse("p(b,c)"), [s2["params"]["b"], s2["params"]["c"]]))


def test_the_question_line_names_the_fixed_axles_strut():
    request, _ = ask(axle="front", measure="seat_acc_w", n="2", **{"rear.values.c": "2100"})
    words = model.describe(request["question"])
    assert words == ("N = 2 (6 networks) for seat_acc_w on the front axle of the half car, the rear fixed with "
                     "k2 || c (c = 2100 N·s/m)")


def test_table_and_picked_curves_and_links(doc):
    rows = page().show_table("r", "rank", [], [], {"strut": doc["best"]}, None, doc)
    assert "2 networks on the rear axle of the half car" in str(rows[0])
    detail, figure, disabled = page().show_picked({"strut": "c"}, doc)
    assert disabled is False and len(figure.data) == 3  # the picked, S1, S2
    assert "front axle fixed" not in str(detail) and "ride measures" in str(detail) and "road test" in str(detail)
    curves = model.curves(doc, "c")
    assert curves["log"] and "tyre load" in curves["y_title"]
    links = model.links(doc, "c")
    assert set(links) == {"topology", "ride", "road"}
    query = {k: v[0] for k, v in parse_qs(urlparse(links["ride"]).query).items()}
    assert query.pop("car") == "half"
    # what /ride reads from the link: the picked strut on the rear, the front as it was
    settings, problems = car_model.settings_from_query("half", {k: v for k, v in query.items() if car_model.is_car_key(k)})
    assert problems == [] and settings["struts"] == {"front": "p(b,c)", "rear": "c"}
    assert float(settings["texts"]["rear.values.c"]) == pytest.approx(doc["s1"]["params"]["c"], rel=1e-5)


def test_the_s1_curve_is_the_half_cars_own_response(doc):
    """|H| of the rear tyre load for S1 at its optimum against the dynamic-stiffness solve of the half car."""
    curves = model.curves(doc, "c")
    s1 = next(line for line in curves["lines"] if line["role"] == "S1")
    c = doc["s1"]["params"]["c"]
    car = replace(example_half_car(), rear=replace(example_half_car().rear, strut=replace(
        example_half_car().rear.strut, strut=Strut.parse("c"), values=(c,))))
    f = curves["f_hz"]
    w = 2 * np.pi * f
    L = car.lf + car.lr
    tau = L / 25.0
    fr, rr = car.front, car.rear
    zf = 80.0 * (1j * w) ** 2 + 1800.0 * 1j * w + fr.k2  # front: k2 || b || c, dynamic stiffness
    zr = c * 1j * w + rr.k2
    rows = []
    for k in range(len(w)):
        s = 1j * w[k]
        # q = (z, theta, x_front, x_rear); travel_f = z + lf theta - x_f, travel_r = z - lr theta - x_r
        ef, er = np.array([1, car.lf, -1, 0]), np.array([1, -car.lr, 0, -1])
        m = np.diag([car.mass * s**2, car.pitch_inertia * s**2, fr.unsprung * s**2 + fr.tyre, rr.unsprung * s**2 + rr.tyre])
        m = m + zf[k] * np.outer(ef, ef) + zr[k] * np.outer(er, er)
        rhs = np.array([0, 0, fr.tyre, rr.tyre * np.exp(-s * tau)])
        q = np.linalg.solve(m, rhs)
        rows.append(abs(rr.tyre * (np.exp(-s * tau) - q[3])))
    assert s1["magnitude"] == pytest.approx(np.array(rows), rel=1e-8)


def test_bad_half_car_boxes_are_named_and_no_run_starts():
    request, written = ask(**{"body.lf": "-1"})
    assert request is dash.no_update
    notice = written[stringify_id(page().JOB.progress)]["data"]["notice"]
    assert "lf CoM to front axle [m]" in notice


def test_the_kind_switches_boxes_measures_and_fills_a_half_car_from_the_last_run(doc):
    boxes, quarter, axle_box, options, measure = page().car_kind("half", "J1", None, None, None, None, None)
    assert quarter == {"display": "none"} and axle_box == {} and measure == "seat_acc_w"
    assert {o["value"] for o in options} >= {"tyre_load.rear", "travel.front", "pitch_acc"}
    asked = {**model.default_state(), "car": "half", "axle": "front", "measure": "pitch_acc",
             "half_car": {**example_half_car().to_dict(), "body": {**example_half_car().to_dict()["body"], "mass": 999}}}
    outcome = {"run": "r1", "question": asked, "status": "Done"}
    boxes, *_, measure = page().car_kind("half", "J1", {"run": "r1", "question": asked}, False, outcome, None, None)
    assert "999" in str(boxes) and measure == "pitch_acc"
    boxes, quarter, axle_box, options, measure = page().car_kind("quarter", "pitch_acc", None, None, None, None, None)
    assert boxes == [] and quarter == {} and measure == "J1" and {o["value"] for o in options} == set(model.MEASURES)


def test_the_ceilings_are_the_quarter_cars_only(doc):
    data, status = page().draw_ceilings(1, doc)
    assert data is dash.no_update and "not drawn for one axle of a half car" in status.children


@pytest.fixture(scope="module")
def front_doc(tmp_path_factory):
    """A run of N = 2 (6 networks, 4 damped) on the front axle of the example half car for the Wk seat acceleration."""
    written = run_written(tmp_path_factory, axle="front", measure="seat_acc_w", n="2")
    return written[stringify_id(page().JOB.result)]["data"]


def test_each_ranked_row_opens_road_with_the_half_car_and_its_strut_on_the_ranked_axle(front_doc):
    """/road opened from each row's link (its layout, then its car callback, as a browser would) runs the
    half car the run ranked: that strut and its optimum on the front, the rear as the boxes had it; its
    exact measure is the row's, and the engine's for the car built here from the run's question."""
    from tests.pages.test_road_car_links import Opened

    doc = front_doc
    question = AxleQuestion.from_dict(doc["question"])
    ranked = [row["id"] for row in model.rows(doc) if model.entry_of(doc, row["id"])["value"] is not None]
    assert len(ranked) == 4
    ran = 0
    for strut_id in ranked:
        entry = model.entry_of(doc, strut_id)
        link = urlparse(model.links(doc, strut_id)["road"])
        assert link.path == "/road"
        opened = Opened({k: v[0] for k, v in parse_qs(link.query).items()})
        assert opened.link_alert == "" and opened.kind == "half"
        assert opened.struts == {"front": strut_id, "rear": "c"}
        boxes = {f: t for f, t in opened.texts.items() if not f.startswith("contact.")}
        shown, problems, _bad = car_model.parse_car("half", boxes, opened.struts)
        strut = Strut.parse(strut_id)
        want = question.with_strut(strut, [entry["params"][s] for s in strut.symbols])
        # /road runs every row: an optimum on a bound (a 1e7 N/m spring in series) has a mode too fast
        # for the road test's 1 ms step, which the engine refuses; the page, which has no step control,
        # runs it at the step it needs and says so in its title.
        try:
            simulate_car(want, RoadTest())
            stiff = False
        except InerterLabError as exc:
            assert exc.field == "dt" and "is longer than a tenth of the fastest mode" in str(exc)
            stiff = True
        out, _ids = opened.update_car()
        assert out[4] is False, (strut_id, str(out[3]))
        step = time_step(want, RoadTest().dt)
        assert (step < RoadTest().dt) is stiff
        assert (f"run at dt = {step:g} s, not 0.001 s" in str(out)) is stiff
        if stiff:  # the engine takes the step the page chose (a non-stiff car ran at 1 ms above)
            simulate_car(want, RoadTest(dt=step))
        ran += not stiff
        assert not problems and shown.rear == want.rear and shown.mass == want.mass
        got = car_measures(shown, Road()).seat_acc_w
        assert got == pytest.approx(car_measures(want, Road()).seat_acc_w, rel=1e-5)
        assert got == pytest.approx(entry["value"], rel=1e-5)  # the row's own number
    assert ran >= 3
