"""One OpenBLAS thread a server process (background/threads.py): the app sets it, a job it forks keeps it,
INERTERLAB_BLAS_THREADS changes it, and a bad value is refused by name."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from background.settings import Settings

ROOT = Path(__file__).resolve().parents[2]

# Imports the app as gunicorn does, then reports the BLAS threads here and in a forked job process
# (the local jobs and the catalogue's pool fork from the server's process).
PROBE = """
import json, multiprocessing
import app  # noqa: F401
from background.threads import blas_threads

def child(queue):
    queue.put(blas_threads())

queue = multiprocessing.get_context("fork").Queue()
job = multiprocessing.get_context("fork").Process(target=child, args=(queue,))
job.start()
job.join(30)
print(json.dumps({"server": blas_threads(), "job": queue.get(timeout=5)}))
"""


def _probe(threads: str | None) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("INERTERLAB_BLAS_THREADS", "OPENBLAS_NUM_THREADS")}
    if threads is not None:
        env["INERTERLAB_BLAS_THREADS"] = threads
    done = subprocess.run([sys.executable, "-c", PROBE], cwd=ROOT, env=env, capture_output=True, text=True, check=False,
                          timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_the_app_and_its_jobs_use_one_blas_thread_unless_told_otherwise():
    assert _probe(None) == {"server": 1, "job": 1}
    assert _probe("2") == {"server": 2, "job": 2}


@pytest.mark.parametrize("text", ["-1", "two", "1.5"])
def test_a_bad_thread_count_is_refused_by_name(text):
    with pytest.raises(ValueError, match="INERTERLAB_BLAS_THREADS"):
        Settings.from_environ({"INERTERLAB_BLAS_THREADS": text})


def test_the_thread_count_is_read_with_its_default():
    assert Settings.from_environ({}).blas_threads == 1
    assert Settings.from_environ({"INERTERLAB_BLAS_THREADS": "0"}).blas_threads == 0
    assert Settings.from_environ({"INERTERLAB_BLAS_THREADS": " 3 "}).blas_threads == 3
