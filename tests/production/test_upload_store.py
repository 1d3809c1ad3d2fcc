"""pages._upload_store: uploads on the server under the SHA-256 of their bytes."""

from __future__ import annotations

import base64
import hashlib
import os
import time

import pytest

from core.errors import InerterLabError


@pytest.fixture
def store(tmp_path, monkeypatch):
    monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path))
    from pages import _upload_store

    return _upload_store


def test_put_returns_the_digest_and_get_the_same_bytes(store, tmp_path):
    raw = b"t [s],x [m],F [N]\n0,0,1\n"
    key = store.put(raw)
    assert key == hashlib.sha256(raw).hexdigest()
    assert store.get(key) == raw
    assert store.put(raw) == key and len(list((tmp_path / "uploads").iterdir())) == 1


@pytest.mark.parametrize("key", ["../../etc/passwd", "a" * 63, "A" * 64, "a" * 64 + ".bin", None, 7, {"k": 1}])
def test_a_key_that_is_not_a_digest_is_refused(store, key):
    with pytest.raises(InerterLabError, match="not valid: upload the file again"):
        store.get(key)


def test_a_missing_file_says_upload_it_again(store):
    with pytest.raises(InerterLabError, match="upload it again"):
        store.get("0" * 64)


def test_files_unused_for_a_day_are_pruned(store):
    old, new = store.put(b"old"), store.put(b"new")
    path = store.upload_dir() / f"{old}.bin"
    stale = time.time() - store.KEEP_S - 10
    os.utime(path, (stale, stale))
    assert store.prune() == 1
    assert not path.exists() and store.get(new) == b"new"


def test_a_data_url_gives_back_the_bytes(store):
    raw = b"t,x,F\n1,2,3\n"
    assert store.bytes_from_data_url(store.data_url(raw)) == raw
    assert store.bytes_from_data_url("data:text/csv;base64," + base64.b64encode(raw).decode()) == raw
    assert store.bytes_from_data_url(base64.b64encode(raw).decode()) == raw  # bare base64


@pytest.mark.parametrize("contents", ["data:text/csv;base64,abc", None, 7])
def test_a_broken_data_url_says_upload_again(store, contents):
    with pytest.raises(InerterLabError, match="upload the file again"):
        store.bytes_from_data_url(contents)
