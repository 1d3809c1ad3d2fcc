"""Two web hosts: two gunicorn instances on two ports with the same DASH_SECRET_KEY and REDIS_URL,
each with its own cache folder (its own disk), a real redis-server and a Celery worker.

A file uploaded through one host is fitted by a request the other serves (the upload lives in
Redis, content-addressed, with its expiry), and a sweep started through one host is polled to its
end through the other (the job handles are signed with the shared key).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
import requests

from pages import _fitting_model as fitting_model
from pages._jobs import Job
from tests.production import _dash_http as dash_http
from tests.production.conftest import app_env, start_gunicorn, start_worker
from tests.production.test_server import upload_body

pytestmark = pytest.mark.slow

SECRET = "test-secret-shared-by-every-host"
EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "paper_eq9_eq12.csv"


@pytest.fixture(scope="module")
def hosts(redis_server, tmp_path_factory):
    """(host a, host b, the worker): separate cache folders, one Redis, one key.

    One gunicorn worker a host (``GUNICORN_WORKERS``, which production's config reads): what crosses
    here is a host, each a process of its own; a worker costs 2-4 s of CPU to start and warm up, and
    three of them a host served the same two requests. Workers of one host sharing jobs are
    test_worker_loss.py's (three, as deployed)."""
    procs = []
    try:
        for name in ("a", "b"):
            tmp = tmp_path_factory.mktemp(f"host-{name}")
            env = app_env(tmp, REDIS_URL=redis_server.url, DASH_SECRET_KEY=SECRET, GUNICORN_WORKERS="1")
            procs.append(start_gunicorn(tmp, env, name=f"gunicorn-{name}"))
        tmp = tmp_path_factory.mktemp("worker")
        procs.append(start_worker(tmp, app_env(tmp, REDIS_URL=redis_server.url, DASH_SECRET_KEY=SECRET)))
        yield procs
    finally:
        for proc in procs:
            proc.stop(timeout=20)


def uploads_on_disk(host) -> list[str]:
    folder = host.log.parent / "cache" / "uploads"
    return sorted(p.name for p in folder.iterdir()) if folder.exists() else []


def fit_body(url: str, name: str, key: str, meta: dict) -> dict:
    dep = dash_http.find(dash_http.dependencies(url), "fitting-fit-alert.children")
    settings = {name: fitting_model.default_settings(meta["previews"][name])}
    values = {"fitting-settings.data": settings, "fitting-include.value": [name], "fitting-current.value": name,
              "fitting-files.data": {name: key}, "fitting-result.data": None}
    return dash_http.body(dep, values, "fitting-include.value")


def test_a_file_uploaded_through_one_host_is_fitted_by_the_other(hosts, redis_server, tmp_path, monkeypatch):
    a, b, _worker = hosts
    # A trailing blank line: the same recording, but bytes that no page has stored already (the
    # fitting page opens on the shipped example, fitted, so every host keeps that one).
    raw = EXAMPLE.read_bytes() + b"\n"
    uploaded = requests.post(f"{a.url}/_dash-update-component", json=upload_body(a.url, EXAMPLE.name, raw), timeout=60)
    assert uploaded.status_code == 200, uploaded.text
    out = uploaded.json()["response"]
    key = out["fitting-files"]["data"][EXAMPLE.name]
    meta = out["fitting-meta"]["data"]
    assert f"{key}.bin" in uploads_on_disk(a) and f"{key}.bin" not in uploads_on_disk(b)
    client = redis_server.client()
    assert client.get(f"inerterlab:blob:{key}") == raw and client.ttl(f"inerterlab:blob:{key}") > 23 * 3600

    fitted = requests.post(f"{b.url}/_dash-update-component", json=fit_body(b.url, EXAMPLE.name, key, meta), timeout=60)
    assert fitted.status_code == 200, fitted.text
    response = fitted.json()["response"]
    assert response["fitting-fit-alert"]["is_open"] is False
    served = json.loads(response["fitting-result"]["data"]["json"])

    # The same numbers as a fit of the same bytes in this process.
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("REDIS_URL", raising=False)
    from pages import _upload_store

    local = fitting_model.fit_files({EXAMPLE.name: _upload_store.put(raw)}, {EXAMPLE.name: fitting_model.default_settings(
        meta["previews"][EXAMPLE.name])}, [EXAMPLE.name], EXAMPLE.name).store()
    assert served == json.loads(local["json"])
    assert f"{key}.bin" in uploads_on_disk(b)  # b keeps a copy for its next request


SWEEP = Job("sweep")  # the stores of pages/optimiser.py's sweep


def end_id(html: str) -> str:
    config = html.split('<script id="_dash-config" type="application/json">')[1].split("</script>")[0]
    return json.loads(config)["end_id"]


def test_a_sweep_started_through_one_host_is_polled_to_its_end_through_the_other(hosts):
    a, b, _worker = hosts
    browser = requests.Session()  # one browser: its session cookie and page token go to both hosts
    token = end_id(browser.get(f"{a.url}/optimizer", timeout=10).text)
    deps = dash_http.dependencies(a.url)
    request_id = json.dumps(SWEEP.request, sort_keys=True, separators=(",", ":"))
    ask = dash_http.find(deps, f"{request_id}.data")
    values = {"optimizer-sweep-run.n_clicks": 1, "optimizer-sweep-param.value": "k2",
              "optimizer-sweep-start.value": 20000, "optimizer-sweep-stop.value": 100000,
              "optimizer-sweep-n.value": 8, "app-store.data": {}}
    asked = browser.post(f"{a.url}/_dash-update-component", params={"endId": token},
                         json=dash_http.body(ask, values, "optimizer-sweep-run.n_clicks"), timeout=30).json()
    request = asked["response"][request_id]["data"]
    ended_id = json.dumps(SWEEP.ended, sort_keys=True, separators=(",", ":"))
    dep = dash_http.find(deps, f"{ended_id}.data")
    body = dash_http.body(dep, {f"{request_id}.data": request}, f"{request_id}.data")
    started = browser.post(f"{a.url}/_dash-update-component", params={"endId": token}, json=body, timeout=30).json()
    assert "job" in started and "cacheKey" in started, started

    handles = {"endId": token, "cacheKey": started["cacheKey"], "job": started["job"]}
    end = time.monotonic() + 60
    while time.monotonic() < end:
        polled = browser.post(f"{b.url}/_dash-update-component", params=handles, json=body, timeout=30)
        assert polled.status_code == 200, polled.text
        if "sideUpdate" in polled.json() and "response" in polled.json():
            break
        time.sleep(0.5)
    # The job ends by writing its outcome and its result into the app shell's stores.
    out = polled.json()["sideUpdate"]
    outcome = out[json.dumps(SWEEP.outcome, sort_keys=True, separators=(",", ":"))]["data"]
    assert outcome["status"].startswith("Done: 8 points of k2 from 20000 to 100000 N/m")
    assert outcome["run"] == request["run"] and polled.json()["response"][ended_id]["data"] == request["run"]
    assert len(out[json.dumps(SWEEP.result, sort_keys=True, separators=(",", ":"))]["data"]["values"]) == 8
