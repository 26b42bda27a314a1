"""The disk cache keeps several keys per name (issue 29): dev.py sets the
BLAS thread variables and a direct command may not, and alternating the two
must not recompute each time."""

import os

import pytest

from railvib.thesis import cache

THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("RAILVIB_CACHE", str(tmp_path))
    real = cache.source_key
    yield tmp_path
    real.cache_clear()                  # the key of this process's real environment again


def _threads(monkeypatch, value):
    for var in THREADS:
        if value is None:
            monkeypatch.delenv(var, raising=False)
        else:
            monkeypatch.setenv(var, value)
    cache.source_key.cache_clear()


def test_two_thread_settings_coexist(folder, monkeypatch):
    _threads(monkeypatch, "1")
    one = cache.source_key()
    cache.store("demo", {"threads": "1"})
    _threads(monkeypatch, None)
    assert cache.source_key() != one
    assert cache.load("demo") is None
    cache.store("demo", {"threads": "default"})
    assert len(list(folder.glob("demo-*.json"))) == 2
    for _ in range(2):                  # alternating reads both, stores nothing
        _threads(monkeypatch, "1")
        assert cache.load("demo") == {"threads": "1"}
        _threads(monkeypatch, None)
        assert cache.load("demo") == {"threads": "default"}


def test_only_the_most_recently_used_keys_are_kept(folder, monkeypatch):
    monkeypatch.setattr(cache, "source_key", lambda: "e" * 64)
    cache.store("demo-rows", 1)         # another name, never pruned with this one
    keys = [f"{k:x}" * 64 for k in range(cache.KEEP + 2)]
    for key in keys:
        monkeypatch.setattr(cache, "source_key", lambda key=key: key)
        cache.store("demo", key)
        os.utime(cache._path("demo"), ns=(0, 10 ** 18 + 10 ** 9 * keys.index(key)))
    # reading the oldest survivor makes it the most recent
    oldest = keys[2]
    monkeypatch.setattr(cache, "source_key", lambda: oldest)
    assert cache.load("demo") == oldest
    monkeypatch.setattr(cache, "source_key", lambda: "f" * 64)
    cache.store("demo", "newest")
    kept = {p.name for p in folder.glob("demo-" + "?" * 16 + ".json")}
    assert len(kept) == cache.KEEP
    assert f"demo-{oldest[:16]}.json" in kept and f"demo-{keys[3][:16]}.json" not in kept
    assert len(list(folder.glob("demo-rows-*.json"))) == 1
