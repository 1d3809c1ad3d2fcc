"""The catalogue on Celery: a real redis-server and two real Celery workers (worker.py, one process
each); a catalogue of 20 networks is split into one task per network, both workers take tasks, the
answers equal a local run's, and the second time the Redis store answers without any task."""

from __future__ import annotations

import sys

import pytest

from background.catalogue import RedisStore, run_catalogue
from core.catalogue.optimise import Question
from tests.production.conftest import app_env, start, wait_until

pytestmark = [pytest.mark.slow]

SECRET = "test-secret-shared-by-every-host"
ARGS = ("catalogue", "--max-elements", "3", "--objective", "J1", "--starts", "3", "--workers", "celery", "--json")


@pytest.fixture(scope="module")
def two_workers(redis_url, tmp_path_factory):
    """Two Celery workers, ``w1@host`` and ``w2@host``, one process each, sharing ``redis_url``."""
    tmp = tmp_path_factory.mktemp("catalogue-celery")
    env = app_env(tmp, REDIS_URL=redis_url, DASH_SECRET_KEY=SECRET)
    workers = []
    try:
        for name in ("w1", "w2"):
            workers.append(start([sys.executable, "-m", "celery", "-A", "worker", "worker", "-n", f"{name}@%h",
                                  "--loglevel", "info", "--concurrency", "1", "--pool", "prefork",
                                  "--without-mingle", "--without-gossip"], tmp / f"{name}.log", env))
        for worker in workers:
            wait_until(lambda w=worker: " ready." in w.log_text(), worker, "celery worker", timeout=120)
        yield workers
    finally:
        for worker in workers:
            worker.stop(timeout=20)


def test_both_workers_take_tasks_and_the_store_answers_the_second_time(cli, monkeypatch, redis_url, two_workers):
    monkeypatch.setenv("REDIS_URL", redis_url)
    RedisStore(redis_url).clear()
    doc = cli(*ARGS).json()
    assert doc["count"] == 20 and doc["workers"] == "celery"
    hosts = {entry["worker"] for entry in doc["networks"] if entry["id"] != "c"}  # S1 is solved by the caller
    assert None not in hosts
    assert {h.split("@")[0] for h in hosts} == {"w1", "w2"}, hosts
    for worker in two_workers:
        assert "inerterlab.catalogue.solve" in worker.log_text()

    # The same answers as a local run of the same question.
    local = run_catalogue(3, Question(measure="J1", starts=3), jobs=1, store=False).to_dict()
    assert [(e["id"], e["value"]) for e in doc["networks"]] == [(e["id"], e["value"]) for e in local["networks"]]

    again = cli(*ARGS).json()
    assert (again["computed"], again["stored"]) == (0, 20)
    assert [e["value"] for e in again["networks"]] == [e["value"] for e in doc["networks"]]


@pytest.fixture(scope="module")
def page_on_one_worker(redis_url, tmp_path_factory):
    """gunicorn and a single Celery worker of one process on Redis database 1 (apart from the others).

    The page's background callback is then the worker's only task while it runs the catalogue:
    it must solve its own struts instead of waiting for a slot it holds.
    """
    from tests.production.conftest import start_gunicorn

    tmp = tmp_path_factory.mktemp("catalogue-page")
    env = app_env(tmp, REDIS_URL=redis_url.rsplit("/", 1)[0] + "/1", DASH_SECRET_KEY=SECRET)
    worker = start([sys.executable, "-m", "celery", "-A", "worker", "worker", "-n", "solo@%h", "--loglevel", "info",
                    "--concurrency", "1", "--pool", "prefork", "--without-mingle", "--without-gossip"],
                   tmp / "solo.log", env)
    web = None
    try:
        wait_until(lambda: " ready." in worker.log_text(), worker, "celery worker", timeout=120)
        web = start_gunicorn(tmp, env)
        yield web, worker
    finally:
        if web is not None:
            web.stop()
        worker.stop(timeout=20)


@pytest.mark.browser
def test_the_page_runs_a_catalogue_on_a_single_one_process_worker(dash_duo, page_on_one_worker):
    from selenium.webdriver.support.ui import Select

    web, worker = page_on_one_worker
    dash_duo.driver.set_window_size(1400, 2600)
    dash_duo.wait_for_page(f"{web.url}/catalogue", timeout=20)
    dash_duo.wait_for_element("#catalogue-run", timeout=20)
    Select(dash_duo.find_element("#catalogue-n")).select_by_value("3")
    dash_duo.find_element("#catalogue-run").click()
    try:
        dash_duo.wait_for_contains_text("#catalogue-status", "Done: 20 networks", timeout=180)
    except Exception:  # say what the worker and the web server saw, then fail
        pytest.fail(f"no result after 180 s; progress {dash_duo.find_element('#catalogue-progress').text!r}, "
                    f"run button disabled: {dash_duo.find_element('#catalogue-run').get_attribute('disabled')}\n"
                    f"browser console: {dash_duo.get_logs()}\n"
                    f"worker log:\n{worker.log_text()[-6000:]}\nweb log:\n{web.log_text()[-4000:]}")
    assert "celery" in dash_duo.find_element("#catalogue-status").text
    assert len(dash_duo.find_elements(".catalogue-row")) == 20
    assert "background_callback" in worker.log_text()  # the page's callback ran on the worker


def test_no_worker_is_a_clear_error(cli, monkeypatch, redis_url):
    monkeypatch.setenv("REDIS_URL", redis_url.rsplit("/", 1)[0] + "/2")  # no worker listens on database 2
    run = cli("catalogue", "--max-elements", "2", "--workers", "celery", "--no-store", "--json")
    assert run.code == 2 and "no Celery worker answers" in run.err and "(--workers)" in run.err
