"""Uploaded files kept on the server, named by the SHA-256 of their bytes, never by the user's name.

An upload arrives as a data URL (:func:`bytes_from_data_url` decodes it: the engine reads bytes or
paths and knows nothing of browsers).

The browser keeps only the key (64 hex digits), so a refit does not send a 67 MB data URL back
with every picker change. Files live in ``<cache dir>/uploads`` (``$INERTERLAB_CACHE_DIR``), which
every worker process of one host shares; several hosts need that folder on shared storage.
"""

from __future__ import annotations

import base64
import binascii
import hashlib
import os
import re
import tempfile
import time
from pathlib import Path

from background import cache_dir
from core.errors import InerterLabError

#: Seconds an uploaded file is kept after it was last stored or read.
KEEP_S = 24 * 3600

_KEY = re.compile(r"[0-9a-f]{64}")


def bytes_from_data_url(contents: str) -> bytes:
    """The bytes of a browser upload given as a data URL (``data:...;base64,XXXX``).

    Parameters
    ----------
    contents : str
        What an upload widget hands over: ``"data:text/csv;base64,..."`` or bare base64.

    Returns
    -------
    bytes
        The decoded file content.
    """
    if not isinstance(contents, str):
        raise InerterLabError("the upload is not a file's content; upload the file again", field="file")
    payload = contents.split(",", 1)[1] if contents.startswith("data:") else contents
    try:
        return base64.b64decode(payload, validate=False)
    except (binascii.Error, ValueError) as exc:
        raise InerterLabError("the upload is not valid base64 data; upload the file again", field="file") from exc


def data_url(raw: bytes) -> str:
    """``raw`` as the data URL a browser upload delivers (for the shipped examples and tests)."""
    return "data:text/csv;base64," + base64.b64encode(raw).decode("ascii")


def upload_dir() -> Path:
    """The folder of the kept uploads (created on first use)."""
    folder = cache_dir() / "uploads"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def _path(key: object) -> Path:
    # The key comes back from the browser: only a well-formed digest may name a file.
    if not isinstance(key, str) or not _KEY.fullmatch(key):
        raise InerterLabError("this file's reference is not valid: upload the file again")
    return upload_dir() / f"{key}.bin"


def put(raw: bytes) -> str:
    """Keep ``raw`` and return its key (the SHA-256 hex digest); equal files are kept once."""
    key = hashlib.sha256(raw).hexdigest()
    path = _path(key)
    if path.exists():
        path.touch()
    else:
        # Written under a temporary name and renamed: a reader never sees half a file.
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".part")
        with os.fdopen(fd, "wb") as out:
            out.write(raw)
        os.replace(tmp, path)
    prune()
    return key


def get(key: object) -> bytes:
    """The bytes kept under ``key``; InerterLabError when they are gone (expired, another host)."""
    path = _path(key)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InerterLabError("this file is no longer kept on the server (uploads expire after a day): "
                              "upload it again") from None
    path.touch()
    return raw


def prune(now: float | None = None) -> int:
    """Delete kept files not used for :data:`KEEP_S`; returns how many went."""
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
