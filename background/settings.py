"""The one place that reads the environment: every setting of the server, its jobs and its stores.

The engine (``core/``) reads none of these; the shell (app.py, worker.py, gunicorn.conf.py aside,
which gunicorn reads itself), the pages, the background jobs and the command line take them from
:func:`settings`. Each call takes one consistent snapshot of ``os.environ`` (a few dict look-ups),
so an operator's or a test's change is seen by the next job; modules that need a value at import
(the job book's timings) take it once there.

| variable | setting | default |
| --- | --- | --- |
| ``REDIS_URL`` | ``redis_url``: Celery, the job book, the stores shared by every host | unset: local |
| ``INERTERLAB_CACHE_DIR`` | ``cache_dir``: diskcache of jobs, catalogue answers, uploads | ``./cache`` |
| ``INERTERLAB_JOB_NICE`` | ``job_nice``: niceness of background jobs | 10 |
| ``INERTERLAB_JOB_BEAT_S`` | ``job_beat_s``: a running job's sign of life [s] | 5 |
| ``INERTERLAB_JOB_DEAD_S`` | ``job_dead_s``: no beat this long and the job is lost [s] | 30 |
| ``INERTERLAB_QUEUE_WAIT_S`` | ``queue_wait_s``: longest wait for a free worker [s] | 1800 |
| ``INERTERLAB_MAX_JOBS`` | ``max_jobs``: jobs the server runs at once | 16 |
| ``INERTERLAB_FIT_CACHE_MB`` | ``fit_cache_bytes``: the fitting page's cache of fits | 32 MB |
| ``INERTERLAB_BLOB_BUDGET_MB`` | ``blob_budget_bytes``: uploads Redis keeps at most | 512 MB |
| ``INERTERLAB_BLAS_THREADS`` | ``blas_threads``: OpenBLAS threads a process (0: its default; background/threads.py) | 1 |
| ``DASH_SECRET_KEY`` | ``secret_key``: signs job handles; one value on every host | random |
| ``HOST``, ``PORT``, ``DASH_DEBUG`` | the development server's address and debug mode | 127.0.0.1:8050 |
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

#: The repository's cache folder, the default of ``INERTERLAB_CACHE_DIR``.
DEFAULT_CACHE_DIR = Path(__file__).resolve().parent.parent / "cache"

#: Largest recording the fitting page reads [bytes] (50 MB).
MAX_UPLOAD_BYTES = 50_000_000
#: Largest request body the server reads [bytes]: one upload as base64 (4/3) plus the page's state.
MAX_REQUEST_BYTES = 72_000_000


@dataclass(frozen=True)
class Settings:
    """A snapshot of the environment's settings (see the module's table)."""

    redis_url: str | None
    cache_dir: Path
    job_nice: int
    job_beat_s: float
    job_dead_s: float
    queue_wait_s: float
    max_jobs: int
    fit_cache_bytes: int
    blob_budget_bytes: int
    blas_threads: int
    secret_key: str | None
    host: str
    port: int
    debug: bool

    @classmethod
    def from_environ(cls, environ: Mapping[str, str]) -> Settings:
        """Read the settings from ``environ`` (a mapping like ``os.environ``)."""
        def mb(name: str, default: float) -> int:
            return int(float(environ.get(name, default)) * 1e6)

        return cls(
            redis_url=environ.get("REDIS_URL") or None,
            cache_dir=Path(environ.get("INERTERLAB_CACHE_DIR", str(DEFAULT_CACHE_DIR))),
            job_nice=int(environ.get("INERTERLAB_JOB_NICE", "10")),
            job_beat_s=float(environ.get("INERTERLAB_JOB_BEAT_S", "5")),
            job_dead_s=float(environ.get("INERTERLAB_JOB_DEAD_S", "30")),
            queue_wait_s=float(environ.get("INERTERLAB_QUEUE_WAIT_S", 30 * 60)),
            max_jobs=int(environ.get("INERTERLAB_MAX_JOBS", "16")),
            fit_cache_bytes=mb("INERTERLAB_FIT_CACHE_MB", 32),
            blob_budget_bytes=mb("INERTERLAB_BLOB_BUDGET_MB", 512),
            blas_threads=_count(environ, "INERTERLAB_BLAS_THREADS", 1),
            secret_key=environ.get("DASH_SECRET_KEY") or None,
            host=environ.get("HOST", "127.0.0.1"),
            port=int(environ.get("PORT", "8050")),
            debug=environ.get("DASH_DEBUG") == "1",
        )


def _count(environ: Mapping[str, str], name: str, default: int) -> int:
    """A whole number >= 0 from ``environ[name]``; a ValueError that names the variable otherwise."""
    text = environ.get(name, str(default)).strip() or str(default)
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise ValueError(f"{name}={text!r}: give a whole number of threads, 1 or more (0: the library's default)")
    return value


def settings() -> Settings:
    """The settings now in force (the process's environment)."""
    return Settings.from_environ(os.environ)


def cache_dir() -> Path:
    """The app's local cache folder: ``$INERTERLAB_CACHE_DIR``, default ``./cache``."""
    return settings().cache_dir
