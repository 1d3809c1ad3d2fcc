"""Content-addressed blobs (the fitting page's uploads) that every web host can read.

A blob is named by the SHA-256 of its bytes, at most :data:`MAX_BLOB_BYTES`, and expires
:data:`KEEP_S` after it was last stored or read. It is always written to this host's disk
(``<cache dir>/uploads/<sha256>.bin``, shared by the host's worker processes), and, when
``REDIS_URL`` is set, to Redis too (``inerterlab:blob:<sha256>`` with that expiry), so a request
that another host serves finds it there and keeps a copy on its own disk. Redis holds at most
:data:`REDIS_BUDGET_BYTES` of blobs: beyond it the least recently used go first, so uploads never
crowd out the job queue that shares the Redis.

If Redis cannot be reached, a blob is still kept on this host's disk and the store says so in
the log; a host without the blob then answers that the shared store is unreachable, never a
wrong file. A blob read from Redis is checked against its name.
"""

from __future__ import annotations

import functools
import hashlib
import logging
import os
import re
import tempfile
import time
from pathlib import Path

from background.redis_client import redis_client
from background.settings import MAX_UPLOAD_BYTES, cache_dir, settings
from core.errors import InerterLabError

logger = logging.getLogger(__name__)

#: Seconds a blob is kept after it was last stored or read.
KEEP_S = 24 * 3600
#: Largest blob [bytes]: the fitting page's upload limit.
MAX_BLOB_BYTES = MAX_UPLOAD_BYTES
#: Bytes of blobs Redis keeps at most (``INERTERLAB_BLOB_BUDGET_MB``, default 512 MB).
REDIS_BUDGET_BYTES = settings().blob_budget_bytes

_KEY = re.compile(r"[0-9a-f]{64}")
_BLOB = "inerterlab:blob:"
_USED = "inerterlab:blobs:used"  # sorted set: key -> last use [s]
_SIZE = "inerterlab:blobs:size"  # hash: key -> bytes


def upload_dir() -> Path:
    """This host's folder of kept blobs (created on first use)."""
    folder = cache_dir() / "uploads"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def _checked(key: object) -> str:
    # The key comes back from the browser: only a well-formed digest may name a file or a Redis key.
    if not isinstance(key, str) or not _KEY.fullmatch(key):
        raise InerterLabError("this file's reference is not valid: upload the file again")
    return key


#: Seconds a blob's command may take: up to 50 MB cross the network in one.
BLOB_COMMAND_TIMEOUT_S = 20.0


@functools.lru_cache(maxsize=4)
def _redis_client(url: str):
    return redis_client(url, command_timeout_s=BLOB_COMMAND_TIMEOUT_S)


def _redis():
    url = settings().redis_url
    return _redis_client(url) if url else None


def _unreachable() -> tuple[type[BaseException], ...]:
    from redis.exceptions import RedisError

    return (RedisError, OSError)


# -- this host's disk ----------------------------------------------------------------------------
def _disk_put(key: str, raw: bytes) -> None:
    path = upload_dir() / f"{key}.bin"
    if path.exists():
        path.touch()
        return
    # Written under a temporary name and renamed: a reader never sees half a file.
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".part")
    with os.fdopen(fd, "wb") as out:
        out.write(raw)
    os.replace(tmp, path)


def _disk_get(key: str) -> bytes | None:
    path = upload_dir() / f"{key}.bin"
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return None
    path.touch()
    return raw


def prune(now: float | None = None) -> int:
    """Delete this host's blobs not used for :data:`KEEP_S`; returns how many went (Redis expires its own)."""
    now = time.time() if now is None else now
    gone = 0
    for path in upload_dir().glob("*"):
        try:
            if now - path.stat().st_mtime > KEEP_S:
                path.unlink()
                gone += 1
        except FileNotFoundError:  # another worker pruned it first
            continue
    return gone


# -- Redis ---------------------------------------------------------------------------------------
def _redis_put(client, key: str, raw: bytes) -> None:
    now = time.time()
    with client.pipeline() as pipe:
        pipe.set(_BLOB + key, raw, ex=KEEP_S)
        pipe.zadd(_USED, {key: now})
        pipe.hset(_SIZE, key, len(raw))
        pipe.execute()
    _redis_evict(client, keep=key, now=now)


def _redis_evict(client, keep: str, now: float) -> None:
    """Forget expired blobs' entries; then drop the least recently used beyond the budget."""
    expired = [k.decode() for k in client.zrangebyscore(_USED, "-inf", now - KEEP_S)]
    if expired:
        client.zrem(_USED, *expired)
        client.hdel(_SIZE, *expired)
    sizes = {k.decode(): int(v) for k, v in client.hgetall(_SIZE).items()}
    total = sum(sizes.values())
    for raw_key in client.zrange(_USED, 0, -1):  # least recently used first
        if total <= REDIS_BUDGET_BYTES:
            break
        old = raw_key.decode()
        if old == keep:
            continue
        client.delete(_BLOB + old)
        client.zrem(_USED, old)
        client.hdel(_SIZE, old)
        total -= sizes.get(old, 0)


def _redis_get(client, key: str) -> bytes | None:
    raw = client.get(_BLOB + key)
    if raw is None:
        return None
    if hashlib.sha256(raw).hexdigest() != key:
        logger.error("blob %s in Redis does not match its name; dropped", key)
        client.delete(_BLOB + key)
        return None
    client.expire(_BLOB + key, KEEP_S)
    client.zadd(_USED, {key: time.time()})
    return raw


# -- the store -----------------------------------------------------------------------------------
def put(raw: bytes) -> str:
    """Keep ``raw`` and return its key (the SHA-256 hex digest); equal files are kept once.

    Raises
    ------
    InerterLabError
        ``raw`` is larger than :data:`MAX_BLOB_BYTES`.
    """
    if len(raw) > MAX_BLOB_BYTES:
        raise InerterLabError(f"the file has {len(raw) / 1e6:.1f} MB, more than the {MAX_BLOB_BYTES / 1e6:.0f} MB "
                              "the server keeps: upload a smaller file", field="file")
    key = hashlib.sha256(raw).hexdigest()
    _disk_put(key, raw)
    client = _redis()
    if client is not None:
        try:
            _redis_put(client, key, raw)
        except _unreachable() as exc:
            logger.warning("upload %s kept on this host only: Redis unreachable (%r)", key, exc)
    prune()
    return key


def get(key: object) -> bytes:
    """The bytes kept under ``key``, from this host's disk or else the shared Redis.

    Raises
    ------
    InerterLabError
        The key is not a digest; the blob expired; or only Redis could have it and it is unreachable.
    """
    key = _checked(key)
    raw = _disk_get(key)
    client = _redis()
    if client is None:
        if raw is None:
            raise InerterLabError("this file is no longer kept on the server (uploads expire after a day): "
                                  "upload it again")
        return raw
    try:
        if raw is None:
            raw = _redis_get(client, key)
            if raw is not None:
                _disk_put(key, raw)
        elif not client.expire(_BLOB + key, KEEP_S):
            _redis_put(client, key, raw)  # Redis forgot it (restarted, evicted): the other hosts need it
        else:
            client.zadd(_USED, {key: time.time()})
    except _unreachable() as exc:
        if raw is None:
            raise InerterLabError("the shared store of uploaded files is not reachable right now (this file was "
                                  "uploaded through another server): try again in a minute") from exc
        logger.warning("upload %s read from this host's disk; Redis unreachable (%r)", key, exc)
    if raw is None:
        raise InerterLabError("this file is no longer kept on the server (uploads expire after a day): "
                              "upload it again")
    return raw
