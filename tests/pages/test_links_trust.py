"""Crafted links (issue 22 items 4, 6, 8): every page's ``layout(**query)`` turns a repeated key, a
deeply nested or huge ``network``, an out-of-range value or a bad seed into a message on the page,
and never clamps, rewrites or raises. The query is what Dash hands a layout: a key given once as a
string, a repeated key as a list (``dash._pages._parse_query_string``)."""

import base64
from urllib.parse import parse_qsl

import dash
import dash_bootstrap_components as dbc
import pytest
from dash._pages import _parse_query_string

from core.road.profiles import ROAD_TEST_PARAMS, RoadTest
from pages import _road_model as road_model
from pages._links import MAX_LINK_VALUE, MAX_NETWORK_DEPTH, decode_network, encode_network, link_query
from tests.browser.helpers import text_of, walk

#: base64 of 3,000 '[': json's decoder recursed past Python's limit (RecursionError, HTTP 500).
DEEP = base64.urlsafe_b64encode(b"[" * 3000).decode().rstrip("=")
#: 200,000 characters: more than any network a link carries.
HUGE = "A" * 200_000
NETWORK_PAGES = ("/ride", "/topology", "/road", "/synthesis")


def layout_of(path: str):
    return next(p["layout"] for p in dash.page_registry.values() if p["path"] == path)


def alerts(tree) -> str:
    """The text of every alert the page opens with."""
    return " | ".join(text_of(c) for c in walk(tree) if isinstance(c, dbc.Alert) and getattr(c, "is_open", False))


def component(tree, component_id):
    return next(c for c in walk(tree) if getattr(c, "id", None) == component_id)


def test_dash_hands_a_repeated_key_as_a_list():
    # What the layouts are given, so the rows below ask what a browser's link asks.
    assert _parse_query_string("?height=0.05&height=0.1&road=bump") == {"height": ["0.05", "0.1"], "road": "bump"}


@pytest.mark.parametrize(("path", "query", "named"), [
    ("/road", "?height=0.05&height=0.1", "'height' is given 2 times ('0.05', '0.1')"),
    ("/devices", "?device=ballscrew&device=rackpinion", "'device' is given 2 times ('ballscrew', 'rackpinion')"),
    ("/ride", "?speed=20&speed=30", "'speed' is given 2 times"),
    ("/explorer", "?k2=60000&k2=70000", "'k2' is given 2 times"),
    ("/topology", "?preset=s1&preset=s2", "'preset' is given 2 times"),
    ("/fitting", "?example=a&example=b", "'example' is given 2 times"),
    ("/catalogue", "?n=3&n=4", "'n' is given 2 times"),
])
def test_a_key_given_twice_is_refused_by_name_never_read_one_way(path, query, named):
    # Before: TypeError (float() of a list, a list as a dict key) and a blank page on /road, /devices, /fitting.
    tree = layout_of(path)(**_parse_query_string(query))
    assert named in alerts(tree) and "the default stands" in alerts(tree)


@pytest.mark.parametrize("path", NETWORK_PAGES)
@pytest.mark.parametrize(("network", "said"), [
    (DEEP, f"nests deeper than a network's JSON does ({MAX_NETWORK_DEPTH} levels"),
    (base64.urlsafe_b64encode(b'{"a":' * 3000).decode(), "nests deeper"),
    (encode_network({"input": 1, "output": 2, "branches": [[[[[[[[[[1]]]]]]]]]]}), "nests deeper"),
    (HUGE, f"200,000 characters long, more than the {MAX_LINK_VALUE:,}"),
])
def test_a_deep_or_huge_network_is_a_message_on_the_page(path, network, said):
    # Before: RecursionError (HTTP 500, a blank page) on /ride, /topology and /road.
    assert said in alerts(layout_of(path)(network=network))


def test_a_network_as_deep_as_its_own_json_still_decodes():
    from core.presets import load_preset

    data = load_preset("s2").network.to_dict()
    assert decode_network(encode_network(data)) == data


def test_link_query_cuts_what_it_quotes():
    values, problems = link_query({"k2": "9" * 500, "road": "C", "x" * 300: "1"})
    assert values == {"road": "C"} and len(problems) == 2
    assert "500 characters long, more than the 100" in problems[0] and len(problems[1]) < 300


@pytest.mark.parametrize(("name", "text"), [("speed", "80"), ("height", "0.5"), ("length", "20"),
                                            ("duration", "60"), ("freq", "30"), ("rounding", "2")])
def test_road_refuses_a_link_value_past_its_slider_naming_the_field_and_the_range(name, text):
    # Before: /road?speed=80 showed "at 40 m/s" (the slider clamped it) and rewrote the link to speed=40.
    param = ROAD_TEST_PARAMS[name]
    road = {"length": "bump", "rounding": "kerb", "freq": "sine"}.get(name, "bump")
    asked = road_model.from_query({"road": road, name: text})
    lo, hi, _ = param.slider
    assert asked.problems == [f"{param.label}: {text} {param.unit} is outside this page's range, "
                              f"{lo:g} to {hi:g} {param.unit}; using {param.default:g}"]
    assert name not in asked.values
    tree = layout_of("/road")(road=road, **{name: text})
    slider = component(tree, {"type": "road-control", "param": name})
    assert slider.value == param.default and param.label in alerts(tree)


@pytest.mark.parametrize("seed", ["-1", "1.5"])
def test_road_refuses_a_linked_seed_that_is_negative_or_not_whole(seed):
    asked = road_model.from_query({"road": "random", "seed": seed})
    assert "seed" not in asked.values and len(asked.problems) == 1 and "random seed" in asked.problems[0]


def test_the_seed_box_lets_the_browser_send_any_number_for_the_server_to_judge():
    # Before: min=0 and step=1 made the browser hold back -1 and 1.5 as invalid: no callback, no message.
    from pages import road as page

    box = component(layout_of("/road")(road="random"), {"type": "road-control", "param": "seed"})
    assert box.type == "number" and box.step == "any" and getattr(box, "min", None) is None
    ids = [{"type": "road-control", "param": name} for name in road_model.PAGE_PARAMS]
    values = {**RoadTest().params(), "road": "random"}
    for seed, said in ((-1, "must be >= 0 and <= 4294967295 [-], got -1"),
                       (1.5, "seed must be a whole number, got 1.5")):
        out = page.recompute("s2", "paper", [{**values, "seed": seed}[i["param"]] for i in ids], ids, "lab")
        assert out[7] is True and said in out[6] and page.STALE in out[6]


def test_a_seed_of_seven_digits_comes_back_from_the_link_unchanged():
    # Before: 6 significant digits wrote seed 1234567 as 1.23457e+06, a link to another road.
    test = RoadTest(road="random", seed=1234567)
    query = road_model.to_query("s2", test)
    assert "seed=1234567" in query
    assert RoadTest.from_dict(road_model.from_query(dict(parse_qsl(query[1:]))).values).seed == 1234567


@pytest.mark.parametrize(("path", "query", "said"), [
    ("/topology", {"preset": "nope"}, "link: no preset 'nope'"),
    ("/fitting", {"example": "nope.csv"}, "link: no example 'nope.csv'"),
    ("/devices", {"device": "x" * 90}, "link: unknown device 'xxxxxxxx"),
])
def test_an_unknown_choice_in_a_link_is_named_not_replaced_silently(path, query, said):
    shown = alerts(layout_of(path)(**query))
    assert said in shown and len(shown) < 400
