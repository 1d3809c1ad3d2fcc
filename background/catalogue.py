"""The catalogue in the app: its shared stores and its workers (a local process pool or Celery).

The engine (:func:`core.catalogue.run.run_catalogue`) ranks a catalogue with the runner and the
store it is given; this module chooses them from the settings, as the page and the CLI need:

- stores: :class:`DiskStore` (diskcache in ``$INERTERLAB_CACHE_DIR/catalogue``, default
  ``./cache/catalogue``, the folder of the app's background callbacks) or, when ``REDIS_URL`` is set,
  :class:`RedisStore`, so that every Celery worker and web server shares one store;
- workers: ``local``, this process or a pool of processes on this machine's cores, or ``celery``,
  one task per strut on the Celery workers (background/catalogue_celery.py).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from background.redis_client import redis_client
from background.settings import settings
from core.catalogue.optimise import Question
from core.catalogue.run import Cancelled, Catalogue, InProcess, OnExecutor, Progress
from core.catalogue.run import run_catalogue as rank_catalogue
from core.catalogue.store import MemoryStore
from core.errors import InerterLabError

WORKER_KINDS = ("local", "celery")


class DiskStore:
    """A store in a diskcache folder (safe across processes on one machine)."""

    def __init__(self, directory: str | os.PathLike) -> None:
        import diskcache  # imported here: only this store needs it

        self.directory = Path(directory)
        self._cache = diskcache.Cache(str(self.directory))

    def get_many(self, keys: Iterable[str]) -> dict[str, dict]:
        """``{key: document}`` of the keys that are stored."""
        out = {}
        for key in keys:
            text = self._cache.get(key)
            if text is not None:
                out[key] = json.loads(text)
        return out

    def put(self, key: str, document: dict) -> None:
        """Keep ``document`` (JSON-ready) under ``key``."""
        self._cache.set(key, json.dumps(document))

    def clear(self) -> None:
        """Forget every catalogue answer in the folder."""
        self._cache.clear()

    def __repr__(self) -> str:
        return f"DiskStore({str(self.directory)!r})"


class RedisStore:
    """A store in Redis (shared by every worker and web server that has the URL)."""

    PREFIX = "inerterlab:catalogue:"

    def __init__(self, url: str) -> None:
        self.url = url
        self._client = redis_client(url)

    def get_many(self, keys: Iterable[str]) -> dict[str, dict]:
        """``{key: document}`` of the keys that are stored (one round trip)."""
        keys = list(keys)
        if not keys:
            return {}
        values = self._client.mget(keys)
        return {k: json.loads(v) for k, v in zip(keys, values) if v is not None}

    def put(self, key: str, document: dict) -> None:
        """Keep ``document`` (JSON-ready) under ``key``."""
        self._client.set(key, json.dumps(document))

    def clear(self) -> None:
        """Forget every catalogue answer in this Redis database."""
        for key in self._client.scan_iter(self.PREFIX + "*"):
            self._client.delete(key)

    def __repr__(self) -> str:
        return f"RedisStore({self.url!r})"


def default_store() -> DiskStore | RedisStore:
    """Redis at ``$REDIS_URL`` when it is set, else diskcache in ``$INERTERLAB_CACHE_DIR/catalogue``."""
    env = settings()
    return RedisStore(env.redis_url) if env.redis_url else DiskStore(env.cache_dir / "catalogue")


def local_jobs() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def run_catalogue(
    max_elements: int,
    question: Question,
    workers: str = "local",
    jobs: int | None = None,
    store=None,
    progress: Progress | None = None,
    cancelled: Cancelled | None = None,
    redis_url: str | None = None,
    bridges: bool = False,
) -> Catalogue:
    """Optimise every strut of up to ``max_elements`` elements for ``question`` and rank them.

    Parameters
    ----------
    max_elements : int
        1 to 6 (2, 6, 20, 83, 388, 1953 struts).
    question : Question
        Measure, car, road, bounds, starts, seed.
    workers : {"local", "celery"}
        ``local``: this process (``jobs = 1``) or a process pool of ``jobs`` (default: the cores);
        ``celery``: one task per strut on the Celery workers of ``redis_url`` (default ``$REDIS_URL``).
    jobs : int, optional
        Processes of the local pool.
    store : store, False or None
        Where answers are looked up and kept; None: :func:`default_store`; False: none (everything
        is computed, nothing kept).
    progress, cancelled : callable, optional
        As :func:`core.catalogue.run.run_catalogue`.
    bridges : bool
        Also the 60 five-element bridges (N >= 5), as :func:`core.catalogue.run.run_catalogue`.
    """
    if workers not in WORKER_KINDS:
        raise InerterLabError(f"workers must be one of {', '.join(WORKER_KINDS)}, got {workers!r}", field="workers")
    store = MemoryStore() if store is False else (default_store() if store is None else store)
    if workers == "celery":
        from background.catalogue_celery import OnCelery

        return rank_catalogue(max_elements, question, OnCelery(redis_url), store, progress, cancelled, bridges)
    jobs = local_jobs() if jobs is None else int(jobs)
    if jobs < 1:
        raise InerterLabError(f"jobs must be at least 1, got {jobs}", field="jobs")
    if jobs == 1:
        return rank_catalogue(max_elements, question, InProcess(), store, progress, cancelled, bridges)
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return rank_catalogue(max_elements, question, OnExecutor(pool, f"local ({jobs} jobs)"), store, progress,
                              cancelled, bridges)
