"""Fuzz every page's ``layout(**query)`` (hypothesis; issue 22): any link a browser can send -- any
key, values of any content and length, a key repeated (Dash passes a list), a ``network`` of any
base64 or JSON -- gives a layout the server can send, with the refusal in it, never an exception
(an exception there is an HTTP 500 and a blank page)."""

import base64
import json
import os

import dash
import pytest
from dash.development.base_component import Component
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from plotly.io.json import to_json_plotly

from app import app  # noqa: F401  (registers the pages)
from core.road.profiles import ROAD_TEST_PARAMS
from pages import _catalogue_model, _explorer_model, _ride_model
from pages._links import encode_network

FUZZ = settings(max_examples=int(os.environ.get("INERTERLAB_PROPERTY_EXAMPLES", "40")), deadline=None,
                suppress_health_check=[HealthCheck.too_slow])

#: The keys each page reads (its links' words), to which the fuzzer adds keys of its own.
PAGE_KEYS = {
    "/": (), "/optimizer": (), "/devices": ("device",), "/fitting": ("example",),
    "/topology": ("preset", "network"),
    "/explorer": (*_explorer_model.NAMES, "preset", "measure", "road", "speed"),
    "/ride": (*_ride_model.NAMES, "road", "preset", "objective", "network"),
    "/road": (*ROAD_TEST_PARAMS, "design", "network", "tuning", "classroom"),
    "/catalogue": (*_catalogue_model.PARAMS, "road", "objective", "measure", "n"),
    "/synthesis": (*_catalogue_model.PARAMS, "road", "objective", "num", "den", "strut", "values", "network", "degree"),
}
#: Values at the edges of every reader: numbers past any range, words, separators, other scripts.
EDGES = ["0", "-0", "-1", "1.5", "1e-320", "1e300", "1e308", "1e309", "nan", "inf", "-inf", "", " ", "1,000",
         "1_000", "٣", "0x10", "S3", "s2", "random", "kerb", "J1", "C", "ballscrew", "stepped_sine.tsv", "true",
         "None", "[]", "{}", "\x00", "%", "'\"<script>", "4294967296", "80"]

json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=20)
networks = st.one_of(
    json_values.map(lambda data: encode_network(data) if isinstance(data, dict) else
                    base64.urlsafe_b64encode(json.dumps(data).encode()).decode()),
    st.fixed_dictionaries({"input": json_values, "output": json_values, "branches": json_values}).map(encode_network),
    st.integers(1, 14_000).map(lambda depth: base64.urlsafe_b64encode(b"[" * depth).decode()),
    st.integers(0, 300_000).map(lambda n: "A" * n),
)
words = st.one_of(st.sampled_from(EDGES), st.text(max_size=30), st.text(min_size=100, max_size=2000),
                  st.floats().map(repr), st.integers().map(str))
values = st.one_of(words, networks)


def once_or_repeated(strategy):
    """A value given once, or a key repeated (Dash's list)."""
    return st.one_of(strategy, st.lists(strategy, min_size=2, max_size=3))


def queries(keys: tuple[str, ...]):
    """Links of up to four keys, mostly the page's own; a ``network`` mostly one of :data:`networks`."""
    own = [k for k in keys if k != "network"]
    pairs = [st.tuples(st.text(max_size=12), once_or_repeated(values))]
    if own:
        pairs.append(st.tuples(st.sampled_from(own), once_or_repeated(values)))
    if "network" in keys:
        pairs.append(st.tuples(st.just("network"), once_or_repeated(networks)))
    return st.lists(st.one_of(pairs), max_size=4).map(dict)


#: base64 of 12,000 '[': json's decoder recursed past Python's limit at 3,000 (hypothesis raises the
#: limit by 2,000 while it runs a test, so the fuzzer's own are deeper).
DEEP = base64.urlsafe_b64encode(b"[" * 12_000).decode()
PAGES = sorted(page["path"] for page in dash.page_registry.values())


def test_every_page_is_fuzzed_with_its_own_keys():
    assert set(PAGE_KEYS) == set(PAGES)  # a new page joins the fuzzing with the keys it reads


@pytest.mark.parametrize("path", PAGES)
def test_every_page_answers_any_link_with_a_layout(path):
    layout = next(p["layout"] for p in dash.page_registry.values() if p["path"] == path)

    @FUZZ
    @given(query=queries(PAGE_KEYS[path]))
    def check(query):
        tree = layout(**query)
        assert isinstance(tree, Component)
        # What Dash sends: the layout must encode, whatever the link carried.
        assert len(to_json_plotly(tree)) > 100

    # Always tried besides the random links: each key of the page repeated, and issue 22's networks.
    for key in PAGE_KEYS[path]:
        check = example(query={key: ["0.05", "0.1"]})(check)
    if "network" in PAGE_KEYS[path]:
        for network in (DEEP, base64.urlsafe_b64encode(b'{"a":' * 3000).decode(), "A" * 200_000):
            check = example(query={"network": network})(check)
    check()
