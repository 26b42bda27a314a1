"""A small disk cache for the thesis layer's slow, deterministic results.

The calibrated constants (a root search over closed loops) and the
scorecard rows (every printed entry recomputed) depend only
on the package's source. They are stored as JSON, keyed by a SHA-256 of every
``.py`` and ``.json`` file of the package: any edit of the code invalidates
them, and so does another Python or numerical library version or BLAS thread
setting. The directory is ``$RAILVIB_CACHE`` if set, else ``~/.cache/railvib``;
``RAILVIB_CACHE=off`` disables the cache (everything is recomputed).

Each key has its own file, ``<name>-<key>.json``, and the :data:`KEEP` most
recently used keys of each name are kept: ``dev.py`` sets the BLAS thread
variables and a direct ``python -m railvib`` may not, so two keys of the
same sources are in use at once, and neither must evict the other.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from functools import lru_cache
from pathlib import Path

__all__ = ["KEEP", "directory", "source_key", "load", "store"]

_PACKAGE = Path(__file__).resolve().parents[1]

#: Keys kept per name, the most recently stored or read first (a few thread
#: settings and the last checkouts' sources).
KEEP = 4
_KEY_CHARS = 16     # of the key's hex digest in a file name (the file holds all of it)


def directory() -> Path | None:
    """The cache directory, or None when caching is off."""
    env = os.environ.get("RAILVIB_CACHE", "")
    if env.lower() in ("off", "0", "no", "false"):
        return None
    return Path(env) if env else Path.home() / ".cache" / "railvib"


_LIBRARIES = ("numpy", "scipy", "control", "slycot", "cvxpy", "clarabel")


@lru_cache(maxsize=None)
def source_key() -> str:
    """SHA-256 of the package's sources (paths and contents), the Python version,
    the versions of the numerical libraries the results come from and the BLAS
    thread settings."""
    import platform
    from importlib import metadata

    h = hashlib.sha256(platform.python_version().encode())
    # The BLAS thread count changes the reduction order, hence the last
    # digits of solver-limited results (the LMI of Table 8.4).
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        h.update(f"{var}={os.environ.get(var, '')}".encode())
    for lib in _LIBRARIES:
        try:
            h.update(f"{lib}=={metadata.version(lib)}".encode())
        except metadata.PackageNotFoundError:
            h.update(f"{lib} missing".encode())
    for path in sorted(_PACKAGE.rglob("*")):
        if path.suffix in (".py", ".json") and "__pycache__" not in path.parts:
            h.update(str(path.relative_to(_PACKAGE)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def _path(name: str) -> Path | None:
    d = directory()
    return None if d is None else d / f"{name}-{source_key()[:_KEY_CHARS]}.json"


def load(name: str):
    """The stored value of ``name`` for this source, or None."""
    path = _path(name)
    if path is None or not path.exists():
        return None
    try:
        stored = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(stored, dict) or stored.get("key") != source_key():
        return None
    try:
        os.utime(path)              # recently used: the last to be pruned
    except OSError:
        pass
    return stored.get("value")


def store(name: str, value) -> None:
    """Store ``value`` (JSON-serialisable, no NaN) for this source; failures are ignored
    (a read-only home only costs the recomputation)."""
    path = _path(name)
    if path is None:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        text = json.dumps({"key": source_key(), "value": value}, allow_nan=False)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        os.replace(tmp, path)       # atomic: concurrent processes never read half a file
        _prune(path.parent, name)
    except (OSError, ValueError, TypeError):
        return


def _prune(folder: Path, name: str) -> None:
    """Remove all but the :data:`KEEP` most recently used files of ``name``."""
    def used(p):
        try:
            return p.stat().st_mtime_ns
        except OSError:         # removed by a concurrent process
            return -1
    files = sorted(folder.glob(f"{name}-{'?' * _KEY_CHARS}.json"), key=used, reverse=True)
    for old in files[KEEP:]:
        old.unlink(missing_ok=True)
