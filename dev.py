#!/usr/bin/env python3
"""Developer entry point: one command builds the book, one runs the tests.

    python dev.py book    # create .venv from requirements-lock.txt, execute
                          # the chapters and build _build/html/index.html
    python dev.py test    # same environment, then the whole test suite

Options: ``book --stored-outputs`` builds from the outputs saved in the
notebooks without executing them (what CI checks); ``test -- ARGS`` passes
ARGS to pytest. Needs only Python 3.11+ with venv and pip.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
LOCK = ROOT / "requirements-lock.txt"
STAMP = VENV / ".railvib-lock"


def venv_python() -> Path:
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def run(*cmd, **kw) -> None:
    print("+", " ".join(str(c) for c in cmd), flush=True)
    subprocess.run([str(c) for c in cmd], check=True, **kw)


def ensure_env() -> Path:
    """Create (or refresh) .venv with the locked versions and railvib itself."""
    py = venv_python()
    lock = LOCK.read_text()
    if py.exists() and STAMP.exists() and STAMP.read_text() == lock:
        return py
    if not py.exists():
        run(sys.executable, "-m", "venv", VENV)
    run(py, "-m", "pip", "install", "--quiet", "--upgrade", "pip")
    run(py, "-m", "pip", "install", "--quiet", "-r", LOCK)
    run(py, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation", "-e", ROOT)
    STAMP.write_text(lock)
    return py


def book(args: list[str]) -> None:
    py = ensure_env()
    jb = py.with_name("jupyter-book.exe" if os.name == "nt" else "jupyter-book")
    cmd = [jb, "build", ROOT, "-W", "-n", "--keep-going"]
    if "--stored-outputs" in args:
        # Same book, but from the outputs stored in the notebooks.
        config = (ROOT / "_config.yml").read_text().replace(
            "execute_notebooks: cache", "execute_notebooks: \"off\"")
        tmp = Path(tempfile.mkdtemp()) / "_config.yml"
        tmp.write_text(config)
        cmd += ["--config", tmp]
    run(*cmd, cwd=ROOT)
    print(f"book: {ROOT / '_build' / 'html' / 'index.html'}")


def test(args: list[str]) -> None:
    py = ensure_env()
    extra = args[1:] if args[:1] == ["--"] else args
    run(py, "-m", "pytest", *extra, cwd=ROOT)


def main() -> None:
    commands = {"book": book, "test": test}
    if len(sys.argv) < 2 or sys.argv[1] not in commands:
        print(__doc__)
        sys.exit(2)
    commands[sys.argv[1]](sys.argv[2:])


if __name__ == "__main__":
    main()
