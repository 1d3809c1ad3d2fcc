"""Every task the Celery workers run keeps the worker-loss promises (docs/production.md): the pages'
background callbacks and the catalogue's strut tasks alike are acknowledged late, are given back
to the queue when their worker process dies, and are JobTasks (beats, the job book)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from tests.production.conftest import ROOT

PROBE = """
import json, worker
from background._celery import JobTask
from background.catalogue_celery import TASK_NAME
app = worker.celery_app
tasks = {n: t for n, t in app.tasks.items() if not n.startswith("celery.")}
print(json.dumps({"catalogue": TASK_NAME in tasks, "prefetch": app.conf.worker_prefetch_multiplier,
                  "tasks": {n: [t.acks_late, t.reject_on_worker_lost, isinstance(t, JobTask)]
                            for n, t in tasks.items()}}))
"""


@pytest.mark.slow  # seconds on this machine: in the whole suite, not the quick part (README)
def test_every_worker_task_acks_late_and_is_given_back_when_its_process_dies():
    # Importing the worker module connects to nothing: a port no server listens on will do.
    env = {**os.environ, "REDIS_URL": "redis://127.0.0.1:1/0"}
    out = subprocess.run([sys.executable, "-c", PROBE], cwd=ROOT, env=env, capture_output=True, text=True,
                         timeout=120, check=True)
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    assert doc["catalogue"] and doc["prefetch"] == 1
    callbacks = [n for n in doc["tasks"] if n.startswith("background_callback_")]
    assert len(callbacks) >= 4  # Tab. 2, the sweep, the ride study, the catalogue page
    for name, (acks_late, reject_on_lost, job_task) in doc["tasks"].items():
        assert acks_late and reject_on_lost and job_task, name
