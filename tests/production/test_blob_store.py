"""pages._blob_store: content-addressed uploads on this host's disk and in a real Redis, as two web
hosts (two cache folders) see them."""

from __future__ import annotations

import hashlib

import pytest

from core.errors import InerterLabError
from pages import _blob_store as blobs
from tests.conftest import free_port

RAW = b"t [s],x [m],F [N]\n0,0,1\n0.001,0.0001,2\n"


@pytest.fixture
def host(tmp_path, monkeypatch):
    """``host("a")`` makes the store act as web host "a": its own cache folder on disk."""

    def use(name: str):
        monkeypatch.setenv("INERTERLAB_CACHE_DIR", str(tmp_path / name))
        return blobs.upload_dir()

    return use


@pytest.fixture
def redis(redis_server, monkeypatch):
    monkeypatch.setenv("REDIS_URL", redis_server.url)
    client = redis_server.client()
    client.flushdb()
    yield client
    client.close()


def test_without_redis_the_blob_is_on_this_hosts_disk(host, monkeypatch):
    monkeypatch.delenv("REDIS_URL", raising=False)
    folder = host("a")
    key = blobs.put(RAW)
    assert key == hashlib.sha256(RAW).hexdigest()
    assert (folder / f"{key}.bin").read_bytes() == RAW and blobs.get(key) == RAW
    host("b")
    with pytest.raises(InerterLabError, match="upload it again"):
        blobs.get(key)


def test_a_blob_put_through_one_host_is_read_through_another(host, redis):
    host("a")
    key = blobs.put(RAW)
    assert redis.get(f"inerterlab:blob:{key}") == RAW
    assert blobs.KEEP_S - 5 <= redis.ttl(f"inerterlab:blob:{key}") <= blobs.KEEP_S
    b = host("b")
    assert not (b / f"{key}.bin").exists()
    assert blobs.get(key) == RAW
    assert (b / f"{key}.bin").read_bytes() == RAW  # kept on b's disk for its next request


def test_a_blob_redis_forgot_is_given_back_by_the_host_that_has_it(host, redis):
    host("a")
    key = blobs.put(RAW)
    redis.flushdb()  # a Redis restarted without persistence
    assert blobs.get(key) == RAW  # from a's disk, and pushed to Redis again
    host("b")
    assert blobs.get(key) == RAW


def test_a_blob_over_the_size_cap_is_refused(host, redis, monkeypatch):
    host("a")
    monkeypatch.setattr(blobs, "MAX_BLOB_BYTES", 10)
    with pytest.raises(InerterLabError, match="more than the 0 MB"):
        blobs.put(b"x" * 11)
    assert redis.keys("inerterlab:blob:*") == []


def test_redis_keeps_at_most_its_budget_least_recently_used_first(host, redis, monkeypatch):
    host("a")
    monkeypatch.setattr(blobs, "REDIS_BUDGET_BYTES", 250)
    keys = [blobs.put(bytes([i]) * 100) for i in range(2)]
    blobs.get(keys[0])  # used last: the older one is keys[1]
    host("c")  # a host with neither on disk reads through Redis
    assert blobs.get(keys[0]) == bytes([0]) * 100
    newest = blobs.put(b"\x07" * 100)
    stored = {k.decode().rsplit(":", 1)[1] for k in redis.keys("inerterlab:blob:*")}
    assert stored == {keys[0], newest}
    assert int(redis.hget("inerterlab:blobs:size", newest)) == 100


def test_a_blob_that_does_not_match_its_name_is_never_returned(host, redis):
    key = hashlib.sha256(RAW).hexdigest()
    redis.set(f"inerterlab:blob:{key}", b"something else")
    host("b")
    with pytest.raises(InerterLabError, match="upload it again"):
        blobs.get(key)
    assert redis.get(f"inerterlab:blob:{key}") is None


@pytest.mark.parametrize("key", ["../../etc/passwd", "a" * 63, "A" * 64, "a" * 64 + ".bin", None, 7, {"k": 1}])
def test_a_key_that_is_not_a_digest_names_nothing(host, key):
    host("a")
    with pytest.raises(InerterLabError, match="not valid: upload the file again"):
        blobs.get(key)


def test_with_redis_unreachable_uploads_stay_on_this_host_and_another_host_says_so(host, monkeypatch, caplog):
    monkeypatch.setenv("REDIS_URL", f"redis://127.0.0.1:{free_port()}/0")  # nobody listens there
    host("a")
    key = blobs.put(RAW)
    assert "this host only" in caplog.text
    assert blobs.get(key) == RAW
    host("b")
    with pytest.raises(InerterLabError, match="not reachable right now"):
        blobs.get(key)
