"""Where catalogue answers are kept: one JSON document per (strut, question) key.

A store has ``get_many(keys) -> {key: document}``, ``put(key, document)`` and ``clear()``. Keys come
from :meth:`Question.key`: a SHA-256 of the strut, the car, the road, the measure, the bounds and the
search's settings, so a stored answer is returned only for exactly the same question. Entries never
expire: an answer does not go stale (a change to the search bumps ``SEARCH_VERSION``, which changes
every key). The engine keeps answers in a :class:`MemoryStore`; the app's shared stores on disk and
in Redis are background.catalogue's ``DiskStore`` and ``RedisStore``.
"""

from __future__ import annotations

import json
from collections.abc import Iterable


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
