"""The catalogue on Celery workers: one task per strut, a group, progress polled from its results.

The workers are the app's (``celery -A worker worker``; worker.py calls :func:`register_tasks`).
Each task optimises one strut, keeps the answer in the shared store (Redis: the workers have
``REDIS_URL``) and returns it with the worker's host name. The caller -- the CLI, or the catalogue
page's background callback, itself a Celery task -- sends the group by task name, so it needs no
task code, and polls the group's completed count for progress (no blocking ``get`` inside a task
until every result is ready; give the workers two or more processes in all, or the page's own task
would wait for a slot it holds).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence

from core.catalogue.optimise import Question
from core.errors import InerterLabError

#: The Celery task that optimises one strut: (strut id, question dict) -> StrutOptimum dict.
TASK_NAME = "inerterlab.catalogue.solve"
#: Seconds to wait for any worker to answer a ping before giving up.
PING_TIMEOUT_S = 2.0
POLL_S = 0.1


def register_tasks(celery_app) -> None:
    """Define the catalogue's task on ``celery_app`` (the app's Celery application, worker.py)."""

    @celery_app.task(name=TASK_NAME, bind=True)
    def solve_task(self, strut_id: str, question: dict) -> dict:
        from core.catalogue.optimise import Question as Q, optimise_strut
        from core.catalogue.store import default_store
        from core.catalogue.structures import Strut

        q = Q.from_dict(question)
        strut = Strut.parse(strut_id)
        doc = optimise_strut(strut, q, worker=self.request.hostname).to_dict()
        default_store().put(q.key(strut), doc)
        return doc


def client(redis_url: str):
    """A Celery application that only sends tasks and reads results through ``redis_url``."""
    from celery import Celery

    return Celery("inerterlab", broker=redis_url, backend=redis_url)


def run_on_celery(ids: Sequence[str], question: Question, on_done: Callable[[dict], None],
                  cancelled: Callable[[], bool] | None = None, redis_url: str | None = None) -> bool:
    """Solve ``ids`` as a Celery group; ``on_done(doc)`` for each finished one; False when cancelled.

    Raises
    ------
    InerterLabError
        Without a Redis URL, or when no worker answers.
    """
    url = redis_url or os.environ.get("REDIS_URL")
    if not url:
        raise InerterLabError("the Celery workers need REDIS_URL (e.g. redis://127.0.0.1:6379/0); without it "
                              "use the local workers", field="workers")
    if not ids:
        return True
    from celery import group

    app = client(url)
    if not app.control.ping(timeout=PING_TIMEOUT_S, limit=1):  # the first reply will do
        raise InerterLabError(f"no Celery worker answers at {url}; start one with 'celery -A worker worker' "
                              "(with REDIS_URL set) or use the local workers", field="workers")
    doc = question.to_dict()
    result = group(app.signature(TASK_NAME, args=(strut_id, doc)) for strut_id in ids).apply_async()
    seen: set[int] = set()
    try:
        while len(seen) < len(ids):
            for i, child in enumerate(result.results):
                if i not in seen and child.ready():
                    seen.add(i)
                    on_done(child.get(disable_sync_subtasks=False, propagate=True))
            if len(seen) < len(ids):
                if cancelled is not None and cancelled():
                    result.revoke(terminate=True)
                    return False
                time.sleep(POLL_S)
    finally:
        result.forget()
    return True
