"""The app under gunicorn with gunicorn.conf.py, over real HTTP: headers, limits, errors, debug off."""

from __future__ import annotations

import base64
import json
import re

import pytest
import requests

from background.settings import MAX_UPLOAD_BYTES
from pages import _explorer_model as model
from pages import _format as fmt
from security import MAX_REQUEST_BYTES, SECURITY_HEADERS
from tests.production import _dash_http as dash_http

pytestmark = pytest.mark.slow

TEXT_PATTERN = '{"param":["ALL"],"type":"explorer-text"}'
TEXT_IDS = [{"type": "explorer-text", "param": name} for name in model.NAMES]


def explorer_body(url: str, texts: dict[str, object], store: object = None) -> dict:
    """The explorer's slider callback request (the numbers; the browser draws the curves), with the
    text boxes holding ``texts``."""
    dep = dash_http.find(dash_http.dependencies(url), "explorer-numbers.data")
    values = {f"{json.dumps(i, sort_keys=True, separators=(',', ':'))}.value": texts[i["param"]] for i in TEXT_IDS}
    values.update({"explorer-xscale.value": "linear", "explorer-yscale.value": "linear", "app-store.data": store})
    changed = f"{json.dumps(TEXT_IDS[0], sort_keys=True, separators=(',', ':'))}.value"
    return dash_http.body(dep, values, changed, expand={TEXT_PATTERN: TEXT_IDS})


def post(url: str, payload: dict) -> requests.Response:
    return requests.post(f"{url}/_dash-update-component", json=payload, timeout=60)


def default_texts() -> dict[str, str]:
    return {name: fmt.typed(value) for name, value in model.default_values().items()}


@pytest.mark.parametrize("path", ["/", "/explorer", "/fitting", "/_dash-layout", "/_dash-dependencies",
                                  "/assets/style.css", "/no-such-page"])
def test_every_response_carries_the_security_headers(gunicorn_server, path):
    response = requests.get(gunicorn_server.url + path, timeout=10)
    assert response.status_code == 200  # unknown paths get Dash's 404 page content, status 200
    for name, value in SECURITY_HEADERS.items():
        assert response.headers.get(name) == value, name
    assert response.headers["X-Frame-Options"] == "DENY"
    policy = response.headers["Content-Security-Policy"]
    assert "frame-ancestors 'none'" in policy and "object-src 'none'" in policy
    script_src = policy.split("script-src ")[1].split(";")[0].split()
    assert script_src[0] == "'self'" and "'unsafe-inline'" not in script_src and "'unsafe-eval'" not in script_src
    assert len(script_src) > 1  # the hashes of Dash's inline scripts, computed by each gunicorn worker


def test_the_explorer_callback_answers_with_the_numbers(gunicorn_server):
    response = post(gunicorn_server.url, explorer_body(gunicorn_server.url, default_texts()))
    assert response.status_code == 200
    out = response.json()["response"]
    assert out["explorer-numbers"]["data"]["texts"][0] == "1.4845"  # Tab. 2 row 1, S1 (the explorer tests' value)
    for name in SECURITY_HEADERS:
        assert name in response.headers


def test_production_serves_without_debug_mode(gunicorn_server):
    html = requests.get(gunicorn_server.url + "/explorer", timeout=10).text
    config = json.loads(html.split('<script id="_dash-config" type="application/json">')[1].split("</script>")[0])
    assert config["ui"] is False and config["props_check"] is False  # no dev tools, no debug menu


def test_a_callback_that_raises_says_so_on_the_page_without_a_traceback_and_the_server_keeps_serving(gunicorn_server):
    # A store that is not a dict makes the explorer's callback raise TypeError inside the page code.
    # The shell's net (pages/_callback_errors) answers 200: no output changes, its alert opens.
    response = post(gunicorn_server.url, explorer_body(gunicorn_server.url, default_texts(), store="not a dict"))
    assert response.status_code == 200
    text = response.text
    for leak in ("Traceback", 'File "', "explorer.py", "site-packages", "/work"):
        assert leak not in text
    answer = response.json()
    assert answer["sideUpdate"]["app-error"]["is_open"] is True
    assert "could not be updated" in answer["sideUpdate"]["app-error"]["children"]
    assert "explorer-numbers" not in answer.get("response", {})  # what was shown stays, said to be stale
    assert set(SECURITY_HEADERS) <= set(response.headers)
    assert post(gunicorn_server.url, explorer_body(gunicorn_server.url, default_texts())).status_code == 200
    assert "TypeError" in gunicorn_server.log_text()  # the operator sees the traceback in the log


@pytest.mark.parametrize("texts, words", [
    ({"k2": ""}, "k2 (the suspension stiffness, N/m) is empty"),
    ({"m2": "-350"}, "must be greater than 0"),
    ({"c1": "NaN"}, "must be a finite number"),
    ({"k1": "1e308"}, "must be > 100 and <= 1e+08 [N/m]"),  # the physical range of VEHICLE_PARAMS
    ({"m1": "1e-300"}, "must be > 0.1 and <= 10000 [kg]"),
    ({"fmax": "abc"}, "must be a number"),
])
def test_a_bad_typed_value_shows_a_message_and_keeps_the_last_figure(gunicorn_server, texts, words):
    response = post(gunicorn_server.url, explorer_body(gunicorn_server.url, {**default_texts(), **texts}))
    assert response.status_code == 200
    out = response.json()["response"]
    assert "explorer-numbers" not in out  # no_update: the last good ones stay
    assert out["explorer-alert"]["is_open"] is True
    assert words in json.dumps(out["explorer-alert"]["children"], ensure_ascii=False)


def test_a_body_over_the_cap_gets_413_and_the_server_keeps_serving(gunicorn_server):
    big = b"x" * (MAX_REQUEST_BYTES + 1)
    response = requests.post(f"{gunicorn_server.url}/_dash-update-component", data=big,
                             headers={"Content-Type": "application/json"}, timeout=120)
    assert response.status_code == 413
    assert "at most 72 MB" in response.text and "Traceback" not in response.text
    assert requests.get(gunicorn_server.url + "/explorer", timeout=10).status_code == 200
    assert post(gunicorn_server.url, explorer_body(gunicorn_server.url, default_texts())).status_code == 200


def test_the_cap_admits_a_50_mb_upload_as_base64():
    # 4/3 expansion plus the JSON around it.
    assert MAX_REQUEST_BYTES > 4 / 3 * MAX_UPLOAD_BYTES + 1_000_000


def upload_body(url: str, name: str, raw: bytes) -> dict:
    dep = dash_http.find(dash_http.dependencies(url), "fitting-files.data")
    contents = "data:text/csv;base64," + base64.b64encode(raw).decode("ascii")
    values = {"fitting-upload.contents": [contents], "fitting-upload.filename": [name],
              "fitting-example.value": None, "fitting-files.data": {}, "fitting-meta.data": None}
    return dash_http.body(dep, values, "fitting-upload.contents")


def test_an_upload_over_50_mb_is_refused_with_a_message_and_the_server_stays_up(gunicorn_server):
    # 51 MB: under the body cap (so the page, not the server, answers), over the file limit.
    raw = b"t,x,F\n" + b"0,0,0\n" * ((MAX_UPLOAD_BYTES + 1_000_000) // 6)
    response = post(gunicorn_server.url, upload_body(gunicorn_server.url, "huge.csv", raw))
    assert response.status_code == 200
    out = response.json()["response"]
    message = json.dumps(out["fitting-upload-alert"]["children"], ensure_ascii=False)
    assert "huge.csv" in message and "50" in message and "MB" in message
    assert out["fitting-files"]["data"] == {}  # nothing kept
    assert requests.get(gunicorn_server.url + "/fitting", timeout=10).status_code == 200


def test_an_upload_is_kept_under_its_digest_never_under_the_users_name(gunicorn_server, tmp_path):
    import hashlib
    from pathlib import Path

    raw = (Path(__file__).resolve().parents[2] / "examples" / "paper_eq9_eq12.csv").read_bytes()
    name = "../../../tmp/evil name.csv"
    response = post(gunicorn_server.url, upload_body(gunicorn_server.url, name, raw))
    assert response.status_code == 200
    files = response.json()["response"]["fitting-files"]["data"]
    digest = hashlib.sha256(raw).hexdigest()
    assert files == {name: digest}  # the browser store holds the key, not the contents
    cache = Path(gunicorn_server.log.parent) / "cache" / "uploads"
    assert [p.name for p in cache.iterdir()] == [f"{digest}.bin"]
    assert (cache / f"{digest}.bin").read_bytes() == raw
    assert not Path("/tmp/evil name.csv").exists()


def test_gunicorn_opens_no_control_socket_in_home(gunicorn_server):
    # gunicorn >= 25 would create ~/.gunicorn/gunicorn.ctl; gunicorn.conf.py sets control_socket_disable.
    home = gunicorn_server.log.parent / "home"
    assert home.is_dir() and list(home.iterdir()) == []
    assert "control" not in gunicorn_server.log_text().lower()


def test_a_link_with_a_large_network_opens_under_gunicorn(gunicorn_server):
    """gunicorn's default request line (4,094 bytes) answered a link carrying a large realised network
    with a bare 400; gunicorn.conf.py takes 8,190, gunicorn's most."""
    value = "A" * 7000  # the page itself judges the value (pages._links); the server must let it through
    response = requests.get(f"{gunicorn_server.url}/ride?network={value}", timeout=30)
    assert response.status_code == 200 and "<title>" in response.text


def test_each_worker_sets_dash_up_before_its_first_visitor(gunicorn_server):
    """gunicorn.conf.py's post_worker_init: Dash's first-request setup (every layout built, Tab. 2) is
    paid by the worker before it serves, not by the first visitor of each of the three workers."""
    ready = re.findall(r"worker (\d+) ready: Dash's first-request setup ran before serving \(HTTP (\d+)",
                       gunicorn_server.log_text())
    assert len({pid for pid, _ in ready}) == 3 and {status for _, status in ready} == {"200"}
