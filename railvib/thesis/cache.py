"""A small disk cache for the thesis layer's slow, deterministic results.

The calibrated constants (a root search over closed loops) and the
scorecard rows (every printed entry recomputed) depend only
on the package's source. They are stored as JSON, keyed by a SHA-256 of every
``.py`` and ``.json`` file of the package: any edit of the code invalidates
them, and so does another Python or numerical library version or BLAS thread
setting. The directory is ``$RAILVIB_CACHE`` if set, else ``~/.cache/railvib``;
``RAILVIB_CACHE=off`` disables the cache (everything is recomputed).
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from functools import lru_cache
from pathlib import Path

__all__ = ["directory", "source_key", "load", "store"]

_PACKAGE = Path(__file__).resolve().parents[1]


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
    return None if d is None else d / f"{name}-{source_key()[:16]}.json"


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
        for old in path.parent.glob(f"{name}-*.json"):
            if old != path:         # results of older sources are never read again
                old.unlink(missing_ok=True)
    except (OSError, ValueError, TypeError):
        return
