"""A catalogue spread over two hosts' Celery workers (issue 20): a real redis-server and two workers
with their own cache folder and HOME (their own disks) and their own host names, as two machines
sharing one REDIS_URL would be. Both hosts take tasks, the Redis store keeps every answer (and no
host's disk does), and the answers are a local run's. Six-element struts and bridges, the struts of
N = 6 and ``--bridges``, go through the same runner (the whole N = 6 is timed in
benchmarks/bench_catalogue.py ``--six``, not run here)."""

from __future__ import annotations

import pytest

from background.catalogue import RedisStore, run_catalogue
from background.catalogue_celery import OnCelery
from core.catalogue.optimise import Question
from core.catalogue.run import solve
from core.catalogue.structures import Strut, canonical_trees, struts
from tests.production.conftest import app_env, start_worker

pytestmark = [pytest.mark.slow]

SECRET = "test-secret-shared-by-every-host"
HOSTS = ("host-a", "host-b")


@pytest.fixture(scope="module")
def two_hosts(redis_url, tmp_path_factory):
    """One Celery worker (one process) on each of two "hosts": ``cat@host-a`` and ``cat@host-b``."""
    workers = []
    try:
        for host in HOSTS:
            tmp = tmp_path_factory.mktemp(host)
            workers.append(start_worker(tmp, app_env(tmp, REDIS_URL=redis_url, DASH_SECRET_KEY=SECRET), "cat",
                                        host=host))
        yield workers
    finally:
        for worker in workers:
            worker.stop(timeout=20)


def test_a_catalogue_is_spread_over_both_hosts_and_redis_keeps_every_answer(cli, monkeypatch, redis_url, two_hosts):
    monkeypatch.setenv("REDIS_URL", redis_url)
    store = RedisStore(redis_url)
    store.clear()
    doc = cli("catalogue", "--max-elements", "3", "--starts", "2", "--workers", "celery", "--json").json()
    assert doc["count"] == 20 and doc["computed"] == 20
    hosts = {e["worker"].split("@")[1] for e in doc["networks"] if e["id"] != "c"}  # S1: the caller's
    assert hosts == set(HOSTS)

    question = Question(measure="J1", starts=2)
    kept = store.get_many(question.key(s) for s in struts(3))
    assert len(kept) == 20
    by_id = {d["strut_id"]: d for d in kept.values()}
    for entry in doc["networks"]:
        assert by_id[entry["id"]]["params"] == entry["params"] and by_id[entry["id"]]["value"] == entry["value"]
    for worker in two_hosts:  # the answers live in Redis, not on a host's disk
        assert not (worker.log.parent / "cache" / "catalogue").exists()

    local = run_catalogue(3, question, jobs=1, store=False).to_dict()
    assert [(e["id"], e["value"]) for e in local["networks"]] == [(e["id"], e["value"]) for e in doc["networks"]]


def test_six_element_struts_and_bridges_are_solved_on_both_hosts_as_locally(redis_url, two_hosts):
    six = [Strut(t).id for t in canonical_trees(6)]
    bridges = [s.id for s in struts(5, bridges=True) if s.bridge]
    ids = six[::300] + bridges[::15]  # 6 + 4, damped and undamped ones
    question = Question(measure="J1", starts=1)
    store = RedisStore(redis_url)
    store.clear()
    done: list[dict] = []
    assert OnCelery(redis_url)(ids, question, done.append, None) is True
    assert sorted(d["strut_id"] for d in done) == sorted(ids)
    assert {d["worker"].split("@")[1] for d in done} == set(HOSTS)
    kept = store.get_many(question.key(Strut.parse(i)) for i in ids)
    assert len(kept) == len(ids)
    for d in done:
        here = solve(d["strut_id"], question.to_dict())
        assert (here["params"], here["value"]) == (d["params"], d["value"]), d["strut_id"]
