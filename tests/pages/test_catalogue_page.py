"""/catalogue: its model, figures and callbacks called directly."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from urllib.parse import parse_qs, urlparse

import dash
import numpy as np
import pytest

from core.catalogue.structures import struts
from core.errors import InerterLabError
from core.network import Network
from core.quarter_car.model import QuarterCar, dmf_closed_form
from pages import _catalogue_model as model
from pages._catalogue_figures import strut_image, strut_svg
from pages._ids import CatalogueIds as Ids
from dash._utils import stringify_id

from pages import _jobs as jobs
from tests.pages.conftest import in_callback, run_with_trigger

TEXT_IDS = [{"type": Ids.TEXT, "param": name} for name in model.PARAMS]


def page():
    from pages import catalogue  # registered by app.py

    return catalogue


def texts(**given) -> list[str]:
    base = {name: str(p.default) for name, p in model.PARAMS.items()}
    return [str(given.get(name, base[name])) for name in model.PARAMS]


@pytest.fixture(scope="module")
def doc(tmp_path_factory):
    """The page's own run: N = 2 for J1 at the paper's vehicle (a private store folder)."""
    mp = pytest.MonkeyPatch()
    mp.setenv("INERTERLAB_CACHE_DIR", str(tmp_path_factory.mktemp("store")))
    mp.delenv("REDIS_URL", raising=False)
    try:
        request, _ = in_callback(page().ask, 1, texts(), TEXT_IDS, "kappa", "J1", "2", prop_id=f"{Ids.RUN}.n_clicks")
        steps = []
        _, written = in_callback(page().run, steps.append, request)
    finally:
        mp.undo()
    job = page().JOB
    outcome = written[stringify_id(job.outcome)]["data"]
    assert outcome["status"].startswith("Done: 6 networks ranked by J1")
    assert outcome["run"] == request["run"] and outcome["question"]["n"] == 2
    # The bar's steps carry the run and its question; the last one is the whole catalogue.
    assert {s["run"] for s in steps} == {request["run"]} and steps[-1]["done"] == steps[-1]["total"] == 6
    return written[stringify_id(job.result)]["data"]


def test_layout_takes_the_query_and_reports_bad_values():
    tree = page().layout(m2="250", k2="120e3", road="C", objective="J3", n="4")
    text = str(tree)
    assert "'250'" in text and "'120000'" in text and "value='C'" in text and "value='J3'" in text
    assert "value='4'" in text
    bad = page().layout(m2="heavy")
    assert "link: m₂ body mass [kg] must be a number" in str(bad)


def test_run_ranks_and_adds_s2(doc):
    assert doc["count"] == 6 and doc["best"] == "s(b,c)"
    s2 = model.entry_of(doc, "p(b,c)")
    assert doc["s2"] == {"params": s2["params"], "value": s2["value"]}


def test_run_refuses_bad_input_and_keeps_the_last_result():
    request, written = in_callback(page().ask, 1, texts(m2="heavy", speed="-3"), TEXT_IDS, "Q", "J1", "2",
                                   prop_id=f"{Ids.RUN}.n_clicks")
    assert request is dash.no_update  # no run starts; the kept result and its outcome are not touched
    assert set(written) == {stringify_id(page().JOB.progress)}
    text = written[stringify_id(page().JOB.progress)]["data"]["notice"]
    assert "m₂ body mass [kg] must be a number" in text and "V speed" in text and "road must be one of" in text


def test_s2_is_optimised_when_n_is_one():
    from background.catalogue import run_catalogue

    q = model.question_of(model.default_state())
    one = model.with_s2(run_catalogue(1, q, jobs=1, store=False).to_dict())
    two = model.with_s2(run_catalogue(2, q, jobs=1, store=False).to_dict())
    assert one["s2"]["value"] == pytest.approx(two["s2"]["value"], rel=1e-9)


def test_rows_sort_and_filter(doc):
    ranked = model.rows(doc)
    assert [r["rank"] for r in ranked] == list(range(1, 7)) and ranked[0]["id"] == "s(b,c)"
    assert [r["expression"] for r in model.rows(doc, "expression")] == sorted(r["expression"] for r in ranked)
    assert [r["elements"] for r in model.rows(doc, "elements")] == sorted(r["elements"] for r in ranked)
    assert model.rows(doc, descending=True)[0]["rank"] == 6
    assert {r["id"] for r in model.rows(doc, hide_unbounded=True)} == {"s(b,c)", "p(b,c)", "c", "s(c,k)"}
    assert "s(c,k)" not in {r["id"] for r in model.rows(doc, hide_on_bound=True)}
    assert "(on a bound)" in next(r for r in ranked if r["id"] == "s(c,k)")["params"]
    with pytest.raises(InerterLabError):
        model.rows(doc, "colour")


def test_table_draws_every_row_with_its_network(doc):
    children = page().show_table("r1", "rank", [], [], {"run": "r1", "strut": "s(b,c)"}, None, doc)
    buttons = children[1:]
    assert len(buttons) == 6
    assert buttons[0].id == {"type": Ids.ROW, "strut": "s(b,c)"} and "active" in buttons[0].className
    image = buttons[0].children[1]
    assert image.src == strut_image("s(b,c)")


def test_pick_takes_the_best_then_the_clicked_row(doc):
    pick = page().pick
    assert run_with_trigger(f"{Ids.SHOWN}.data", pick, "r1", [], None, doc) == {"run": "r1", "strut": "s(b,c)"}
    # The same run shown again (the page opened again) keeps its pick; no run shown, no pick.
    assert run_with_trigger(f"{Ids.SHOWN}.data", pick, "r1", [], {"run": "r1", "strut": "c"}, doc) is dash.no_update
    assert run_with_trigger(f"{Ids.SHOWN}.data", pick, None, [], {"run": "r1", "strut": "c"}, doc) is None
    row = json.dumps({"strut": "c", "type": Ids.ROW}, separators=(",", ":"))

    def clicked():
        from contextvars import copy_context

        from dash._callback_context import context_value
        from dash._utils import AttributeDict

        def call():
            context_value.set(AttributeDict(triggered_inputs=[{"prop_id": f"{row}.n_clicks", "value": 1}]))
            return pick("r1", [0, 1], {"run": "r1", "strut": "s(b,c)"}, doc)
        return copy_context().run(call)

    assert clicked() == {"run": "r1", "strut": "c"}


def test_picked_network_has_links_that_carry_its_json(doc):
    detail, figure, download_disabled = page().show_picked({"run": "r1", "strut": "s(b,c)"}, doc)
    assert download_disabled is False
    anchors = [c for c in detail[-1].children if getattr(c, "href", None)]
    assert [a.children for a in anchors] == ["Open in the topology builder", "ride measures", "road test"]
    entry = model.entry_of(doc, "s(b,c)")
    for anchor in anchors:
        query = parse_qs(urlparse(anchor.href).query)
        assert model.decode_network(query["network"][0]) == json.loads(json.dumps(entry["network"], sort_keys=True))
    ride = parse_qs(urlparse(anchors[1].href).query)
    assert ride["objective"] == ["J1"] and ride["k2"] == ["50000"] and ride["road"] == ["kappa"]
    assert parse_qs(urlparse(anchors[2].href).query)["tuning"] == ["comfort"]  # S1 tuned as J1 tunes it
    assert [t.name.split(":")[0] for t in figure.data] == ["k2 || (b -- c)", "S1 (k2 || c)", "S2 (k2 || b || c)"]


def test_s1_curve_is_the_closed_form(doc):
    """S1's body acceleration over road displacement is (2 pi f)^2 times Eq. (17)'s DMF."""
    curves = model.curves(doc, "s(b,c)")
    s1 = next(line for line in curves["lines"] if line["role"] == "S1")
    car = QuarterCar(m1=30.0, m2=350.0, k1=230e3, k2=50e3, c=doc["s1"]["params"]["c"])
    f = curves["f_hz"]
    assert s1["magnitude"] == pytest.approx((2 * np.pi * f) ** 2 * dmf_closed_form("S1", car, f), rel=1e-9)
    assert curves["log"] and curves["y_title"].startswith("|s²x₂/x₀|")


def test_an_undamped_pick_says_so(doc):
    detail, _, download_disabled = page().show_picked({"run": "r1", "strut": "s(b,k)"}, doc)
    assert "Undamped" in str(detail) and download_disabled


def test_download_is_the_entrys_network(doc):
    sent = page().download(1, {"run": "r1", "strut": "s(b,c)"}, doc)
    assert json.loads(sent["content"]) == model.entry_of(doc, "s(b,c)")["network"]
    assert Network.from_dict(json.loads(sent["content"])).output == 3


def test_network_query_parameter_round_trips_and_refuses_garbage(doc):
    network = model.entry_of(doc, "s(b,c)")["network"]
    text = model.encode_network(network)
    assert "=" not in text and "+" not in text and "/" not in text
    assert Network.from_dict(model.decode_network(text)) == Network.from_dict(network)
    for bad in ("%%%", model.encode_network({"input": 1})):
        with pytest.raises(InerterLabError):
            model.decode_network(bad)


def test_query_presets_the_question_and_reports_bad_values():
    state, problems = model.from_query({"m2": "250", "k2": "120e3", "road": "C", "objective": "J3", "n": "4"})
    assert (state["m2"], state["k2"], state["road"], state["measure"], state["n"]) == (250.0, 120e3, "C", "J3", 4)
    assert problems == []
    state, problems = model.from_query({"m2": "-1", "n": "7", "objective": "J9"})
    assert (state["m2"], state["n"], state["measure"]) == (350.0, 3, "J1") and len(problems) == 3
    link = {k: v[0] for k, v in parse_qs(model.to_query({**state, "road": "B", "n": 5})[1:]).items()}
    assert model.from_query(link) == ({**state, "road": "B", "n": 5}, [])


@pytest.mark.parametrize("n", ["٤", "4.5", "1_0", "4,000"])
def test_a_link_number_of_elements_is_read_by_the_one_number_rule(n):
    # int() read "٤" as 4 (a browser does not); 4,000 could be 4 or 4000.
    state, problems = model.from_query({"n": n})
    assert state["n"] == model.default_state()["n"] and len(problems) == 1 and "number of elements" in problems[0]


def test_question_of_a_class_road():
    q = model.question_of({**model.default_state(), "road": "C", "speed": 20.0})
    assert q.road.road_class == "C" and q.road.speed == 20.0 and math.isclose(q.road.kappa, 256e-6 * 0.01 / 2)


def test_every_drawing_is_svg_with_one_label_an_element():
    for strut in struts(5):
        root = ET.fromstring(strut_svg(strut.id))
        labels = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")]
        assert sorted(labels) == sorted(("k2", *strut.symbols)), strut.id
        assert float(root.get("width")) <= 300 and float(root.get("height")) <= 200


@pytest.fixture(scope="module")
def ceilings(doc, tmp_path_factory):
    """The page's own job: the ceilings of degree 1 and 2 of the doc's question (a private store)."""
    mp = pytest.MonkeyPatch()
    mp.setenv("INERTERLAB_CACHE_DIR", str(tmp_path_factory.mktemp("ceilings")))
    mp.delenv("REDIS_URL", raising=False)
    try:
        data, status = page().draw_ceilings(1, doc)
        again, _ = page().draw_ceilings(2, doc)  # from the store: the same document
    finally:
        mp.undo()
    assert again == data and status.startswith("Ceilings: degree 1 ")
    return data


def ceiling_lines(children):
    return [(i, c.id["degree"], c.children) for i, c in enumerate(children[1:])
            if isinstance(getattr(c, "id", None), dict) and c.id.get("type") == Ids.CEILING_LINE]


def test_the_ceilings_are_lines_over_the_ranking_that_no_strut_of_their_degree_crosses(doc, ceilings):
    picked = {"run": "r1", "strut": "s(b,c)"}  # the shown run "r1" and its pick (pages/_jobs.py)
    children = page().show_table("r1", "rank", [], [], picked, ceilings, doc)
    lines = ceiling_lines(children)
    assert [d for _, d, _ in lines] == [2, 1]  # the degree-2 ceiling is the lower (better) one
    entries = {e["id"]: e for e in doc["networks"]}
    items = children[1:]
    for index, degree, text in lines:
        top = ceilings["ceilings"][str(degree)]["value"]
        assert f"ceiling of degree {degree}" in text
        for i, item in enumerate(items):
            if not isinstance(item.id, dict) or item.id.get("type") != Ids.ROW:
                continue
            entry = entries[item.id["strut"]]
            if i < index:  # above the line: better than the ceiling, so of a higher degree
                assert entry["value"] < top and entry["degree"] > degree
            elif entry["value"] is not None:
                assert entry["value"] >= top * (1 - 1e-9)
    row = next(i for i in items if isinstance(i.id, dict) and i.id.get("strut") == "s(b,c)")
    assert "from its degree's ceiling" in str(row.children)
    # other orders and other questions draw no line
    assert ceiling_lines(page().show_table("r1", "expression", [], [], None, ceilings, doc)) == []
    other = {**ceilings, "question": {**ceilings["question"], "measure": "J3"}}
    assert ceiling_lines(page().show_table("r1", "rank", [], [], None, other, doc)) == []
    reversed_lines = ceiling_lines(page().show_table("r1", "rank", ["yes"], [], None, ceilings, doc))
    assert [d for _, d, _ in reversed_lines] == [1, 2]


def test_the_ceilings_ask_for_a_run_first():
    data, status = page().draw_ceilings(1, None)
    assert data is dash.no_update and "Run the catalogue first" in status.children
