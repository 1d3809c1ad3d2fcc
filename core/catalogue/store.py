"""Where catalogue answers are kept: one JSON document per (strut, question) key.

On disk by default (diskcache, in ``$INERTERLAB_CACHE_DIR/catalogue``, default ``./cache/catalogue``,
the folder the app's background callbacks use), in Redis when ``REDIS_URL`` is set, so that every
Celery worker and web server shares one store. Keys come from :meth:`Question.key`: a SHA-256 of
the strut, the car, the road, the measure, the bounds and the search's settings, so a stored answer
is returned only for exactly the same question. Entries never expire: an answer does not go stale
(a change to the search bumps ``SEARCH_VERSION``, which changes every key).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from pathlib import Path

#: The repository's cache folder, as background.cache_dir() reads it (core cannot import the app).
DEFAULT_CACHE_DIR = Path(__file__).resolve().parents[2] / "cache"


class MemoryStore:
    """A store in a dict (tests, one-off runs)."""

    def __init__(self) -> None:
        self._data: dict[str, str] = {}

    def get_many(self, keys: Iterable[str]) -> dict[str, dict]:
        """``{key: document}`` of the keys that are stored."""
        return {k: json.loads(self._data[k]) for k in keys if k in self._data}

    def put(self, key: str, document: dict) -> None:
        """Keep ``document`` (JSON-ready) under ``key``."""
        self._data[key] = json.dumps(document)

    def clear(self) -> None:
        """Forget every answer."""
        self._data.clear()

    def __repr__(self) -> str:
        return f"MemoryStore({len(self._data)} answers)"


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
        import redis  # imported here: only this store needs it

        self.url = url
        self._client = redis.Redis.from_url(url, socket_timeout=10)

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
    url = os.environ.get("REDIS_URL")
    if url:
        return RedisStore(url)
    return DiskStore(Path(os.environ.get("INERTERLAB_CACHE_DIR", str(DEFAULT_CACHE_DIR))) / "catalogue")
