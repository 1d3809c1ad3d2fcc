"""Uploaded files kept on the server, named by the SHA-256 of their bytes, never by the user's name.

An upload arrives as a data URL (:func:`bytes_from_data_url` decodes it: the engine reads bytes or
paths and knows nothing of browsers).

The browser keeps only the key (64 hex digits), so a refit does not send a 67 MB data URL back
with every picker change. The bytes are kept by pages/_blob_store.py: on this host's disk, and in
Redis when ``REDIS_URL`` is set, so a request that another web host serves finds them too.
"""

from __future__ import annotations

import base64
import binascii

from core.errors import InerterLabError
from pages._blob_store import KEEP_S, get, prune, put, upload_dir  # noqa: F401  (the store's API)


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
