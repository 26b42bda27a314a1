"""Wall time of a full book build (every chapter executed, empty cache).

Run: .venv/bin/python benchmarks/bench_book.py [--repeat N]
Each run copies the sources to a fresh temporary folder and builds there, so
the jupyter-cache starts empty; prints each run and the median.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def build_once() -> float:
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "book"
        shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
            ".venv", "_build", ".git", "__pycache__", ".pytest_cache"))
        jb = Path(sys.executable).with_name("jupyter-book")
        t0 = time.perf_counter()
        subprocess.run([str(jb), "build", str(src), "-q"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return time.perf_counter() - t0


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    times = []
    for i in range(args.repeat):
        times.append(build_once())
        print(f"run {i + 1}: {times[-1]:.1f} s", flush=True)
    print(f"median full build: {statistics.median(times):.1f} s "
          f"(min {min(times):.1f}, max {max(times):.1f}, {args.repeat} runs)")


if __name__ == "__main__":
    main()
