"""Every server callback of every page, fuzzed as a browser could post it (issue 22, "the rule, everywhere").

For each callback that ``/_dash-dependencies`` declares (background callbacks start jobs and are
tested where their jobs are; clientside ones run in the browser), hypothesis draws a value for each
input and state: the page's own value half the time (so the values reach the engine), otherwise any
JSON a request can carry (numbers at the ends of the double range, odd strings, lists, objects,
null). The request goes through the Flask test client exactly as the renderer sends it; the answer
must be a result or a message (HTTP 200, or 204 for "nothing to update"), never a server error.
A built-in case shows that a callback which raises is caught.
"""

from __future__ import annotations

import json
import logging
import os

import dash
import pytest
from dash import Input, Output, dcc, html
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytestmark = pytest.mark.slow  # ~40 callbacks x the examples: the whole suite, not the quick part

FUZZ = settings(max_examples=int(os.environ.get("INERTERLAB_PROPERTY_EXAMPLES", "12")), deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

EDGE_TEXTS = ["", " ", "-", "-0", "0", "1", "-1", "1,000", "1,5", "1_000", "1e308", "-1e308", "1e-300", "nan",
              "inf", "١٠", "abc", "0x10", "{}", "[]", "null", "A", "Z", "?", "x" * 3000, "\u2028", "%00", "../../etc"]
JSON_LEAF = st.one_of(
    # Integers as a browser's JSON.stringify writes them: beyond 2**53 it writes 1e+30, a float.
    st.none(), st.booleans(), st.integers(-10**6, 10**6), st.sampled_from([0, -1, 2**53, -2**53, 1e30]),
    st.floats(allow_nan=False, allow_infinity=False), st.sampled_from(EDGE_TEXTS), st.text(max_size=20),
)
JSON_VALUE = st.recursive(JSON_LEAF, lambda inner: st.lists(inner, max_size=4)
                          | st.dictionaries(st.text(max_size=6), inner, max_size=3), max_leaves=8)


def _key(component_id) -> str:
    return json.dumps(component_id, sort_keys=True, separators=(",", ":")) if isinstance(component_id, dict) \
        else str(component_id)


def page_components(app: dash.Dash) -> dict[str, object]:
    """Every component with an id in the app's shell and each page's default layout, by id key."""
    roots = [app.layout() if callable(app.layout) else app.layout]
    roots += [page["layout"]() if callable(page["layout"]) else page["layout"] for page in dash.page_registry.values()]
    found = {}
    for root in roots:
        for component in [root, *root._traverse()]:
            component_id = getattr(component, "id", None)
            if component_id is not None:
                found.setdefault(_key(component_id), component)
    return found


def _matches(pattern: dict, concrete) -> dict | None:
    """The wildcard values of ``concrete`` if it matches ``pattern`` (ALL / MATCH as lists), else None."""
    if not isinstance(concrete, dict) or set(concrete) != set(pattern):
        return None
    wild = {}
    for key, want in pattern.items():
        if isinstance(want, list):
            wild[key] = (want[0], concrete[key])
        elif want != concrete[key]:
            return None
    return wild


def requests_of(dep: dict, components: dict[str, object]):
    """The (id, property) items of ``dep``'s outputs, inputs and states with concrete ids, as the renderer
    posts them; None when a MATCH callback has no component on any page to fire it."""
    concrete = [c.id for c in components.values()]
    match_values = None

    def resolve(raw: str, prop: str):
        nonlocal match_values
        if not raw.startswith("{"):
            return {"id": raw, "property": prop}
        pattern = json.loads(raw)
        if not any(isinstance(v, list) for v in pattern.values()):
            return {"id": pattern, "property": prop}  # a dict id without wildcards: one component
        hits = [(c, w) for c in concrete if (w := _matches(pattern, c)) is not None]
        if any(v == ["MATCH"] for v in pattern.values()):
            for c, w in hits:
                values = {k: v for k, (kind, v) in w.items() if kind == "MATCH"}
                if match_values is None or values == match_values:
                    match_values = values
                    return {"id": c, "property": prop}
            raise LookupError(raw)
        return [{"id": c, "property": prop} for c, _ in hits]

    try:
        outputs = [resolve(*part.rsplit(".", 1)) for part in dep["output"].strip(".").split("...") if part]
        inputs = [resolve(i["id"], i["property"]) for i in dep["inputs"]]
        state = [resolve(s["id"], s["property"]) for s in dep["state"]]
    except LookupError:
        return None
    return outputs, inputs, state


NUMBER = st.one_of(st.floats(allow_nan=False, allow_infinity=False), st.integers(-10**9, 10**9),
                   st.sampled_from([0, -0.0, 1e308, -1e308, 5e-324]))
TEXT = st.one_of(st.sampled_from(EDGE_TEXTS), st.text(max_size=12))


def _option_values(options) -> list:
    values = []
    for option in options or []:
        values.append(option.get("value") if isinstance(option, dict) else option)
    return values


def like(own, prop: str, component=None):
    """Values of the kind a control sends for ``prop`` whose page value is ``own``: one of its options
    (or none, cleared) for a choice, a value in its range for a slider, text for a text, a number or
    nothing for a number box, a count for a click, a list of the same kind for a list."""
    options = _option_values(getattr(component, "options", None)) if prop == "value" else []
    if options:
        if isinstance(own, list) or getattr(component, "multi", False):
            return st.lists(st.sampled_from(options), max_size=len(options), unique=True)
        # Only a dcc.Dropdown can be cleared (to None), and it can unless it says clearable=False.
        clearable = isinstance(component, dcc.Dropdown) and getattr(component, "clearable", True) is not False
        return st.sampled_from(options + ([None] if clearable else []))
    low, high = getattr(component, "min", None), getattr(component, "max", None)
    if prop == "value" and isinstance(low, (int, float)) and isinstance(high, (int, float)):
        value = st.floats(min_value=low, max_value=high)
        return st.lists(value, min_size=len(own), max_size=len(own)) if isinstance(own, list) else value
    if prop == "n_clicks" or prop.endswith("_timestamp"):
        return st.one_of(st.none(), st.integers(0, 10**6))
    if isinstance(own, bool):
        return st.booleans()
    if isinstance(own, (int, float)):
        return st.one_of(st.none(), NUMBER)
    if isinstance(own, str):
        return st.one_of(st.none(), TEXT) if prop == "value" else TEXT
    if isinstance(own, list):
        kinds = {type(v) for v in own}
        leaf = NUMBER if kinds <= {int, float} and kinds else (st.sampled_from(own) if own else TEXT)
        return st.lists(leaf, max_size=4)
    return st.just(own)


def _fill(items, components, draw, any_json: bool):
    """Each item with a value: the page's own (when it has one) half the time, otherwise any JSON
    (``any_json``) or one of the kind its control sends (:func:`like`). A store's data is only what the
    server writes there (its own value, or nothing yet): a browser holds it, a user does not type it."""
    def one(item):
        component = components.get(_key(item["id"]))
        own = getattr(component, item["property"], None) if component is not None else None
        if isinstance(component, dcc.Store) and item["property"] == "data":
            return {**item, "value": own if draw(st.booleans()) else None}
        if own is not None and draw(st.booleans()):
            return {**item, "value": own}
        return {**item, "value": draw(JSON_VALUE if any_json else like(own, item["property"], component))}
    return [[one(i) for i in item] if isinstance(item, list) else one(item) for item in items]


def post(client, dep, outputs, inputs, state):
    first = inputs[0] if inputs else None
    first = first[0] if isinstance(first, list) and first else first
    changed = [f"{_key(first['id'])}.{first['property']}"] if isinstance(first, dict) else []
    body = {"output": dep["output"],
            "outputs": outputs if len(outputs) != 1 or dep["output"].startswith("..") else outputs[0],
            "inputs": inputs, "state": state, "changedPropIds": changed}
    return client.post("/_dash-update-component", json=body)


def server_callbacks(app: dash.Dash) -> list[dict]:
    deps = app.server.test_client().get("/_dash-dependencies").get_json()
    return [d for d in deps if not d.get("clientside_function") and not d.get("background")]


def _app():
    from app import app
    return app


CALLBACKS = server_callbacks(_app())


@pytest.fixture(scope="module")
def served():
    app = _app()
    return app.server.test_client(), page_components(app)


def test_every_server_callback_is_fuzzed():
    assert len(CALLBACKS) >= 30  # the pages' server callbacks; a broken discovery would find none
    assert all(d["inputs"] for d in CALLBACKS)


def _fuzz(served, dep, any_json: bool, caplog):
    client, components = served
    shaped = requests_of(dep, components)
    if shaped is None:
        pytest.skip("no page has a component that fires this MATCH callback")
    outputs, inputs, state = shaped

    @FUZZ
    @given(st.data())
    def check(data):
        filled_inputs = _fill(inputs, components, data.draw, any_json)
        filled_state = _fill(state, components, data.draw, any_json)
        caplog.clear()
        response = post(client, dep, outputs, filled_inputs, filled_state)
        assert response.status_code in (200, 204), (response.status_code, response.get_data(as_text=True)[:500],
                                                    filled_inputs, filled_state)
        caught = [r for r in caplog.records if r.name == "inerterlab.callbacks"]
        if response.status_code == 200:
            answer = json.loads(response.get_data(as_text=True))  # a Dash answer, not an error page
            if caught:  # the net caught it: the page says so
                assert answer["sideUpdate"]["app-error"]["is_open"] is True
        if not any_json:  # what a page's own controls send is every callback's own business
            assert not caught, (caught[0].getMessage(), filled_inputs, filled_state)

    with caplog.at_level(logging.ERROR, logger="inerterlab.callbacks"):
        check()


@pytest.mark.parametrize("dep", CALLBACKS, ids=[d["output"].strip(".")[:70] for d in CALLBACKS])
def test_what_a_pages_controls_send_gets_the_callbacks_own_answer(served, dep, caplog):
    _fuzz(served, dep, False, caplog)


@pytest.mark.parametrize("dep", CALLBACKS, ids=[d["output"].strip(".")[:70] for d in CALLBACKS])
def test_any_json_gets_a_result_or_a_message_never_a_server_error(served, dep, caplog):
    _fuzz(served, dep, True, caplog)


#: The self-test's app, in a process of its own: a second Dash app in this process would change what
#: the first one's pages and inline scripts are (tests/production/test_harden.py saw its hashes go).
SELF_TEST = """
import json, logging
import dash
from dash import Input, Output, html
from pages._callback_errors import error_alert, on_callback_error
from tests.pages.test_fuzz_callbacks import _fill, post, requests_of, server_callbacks

seen = []
logging.getLogger("inerterlab.callbacks").addHandler(type("H", (logging.Handler,), {"emit": lambda self, r: seen.append(r)})())
out = {}
for name, net in (("bare", None), ("net", on_callback_error)):
    app = dash.Dash(name, on_error=net)
    app.layout = html.Div([html.Div(id="fz-in", children="1"), html.Div(id="fz-out"), error_alert()])

    @app.callback(Output("fz-out", "children"), Input("fz-in", "children"))
    def breaks(value):
        return 1 / (float(value) - 1)  # ZeroDivisionError on the page's own value

    components = {"fz-in": app.layout.children[0], "fz-out": app.layout.children[1]}
    dep = server_callbacks(app)[0]
    outputs, inputs, state = requests_of(dep, components)
    filled = _fill(inputs, components, lambda strategy: True, False)  # the page's own value
    response = post(app.server.test_client(), dep, outputs, filled, state)
    out[name] = {"status": response.status_code, "body": response.get_data(as_text=True), "logged": len(seen)}
print(json.dumps(out))
"""


def test_the_fuzz_catches_a_callback_that_raises():
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    done = subprocess.run([sys.executable, "-c", SELF_TEST], cwd=root, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    out = json.loads(done.stdout.strip().splitlines()[-1])
    assert out["bare"]["status"] == 500  # without the net: the server error the fuzz refuses
    # With the net: a 200 whose answer opens the shell's alert, and the log record the typed fuzz refuses.
    assert out["net"]["status"] == 200 and out["net"]["logged"] == 1
    assert json.loads(out["net"]["body"])["sideUpdate"]["app-error"]["is_open"] is True
