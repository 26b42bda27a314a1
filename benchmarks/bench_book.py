"""Wall time of ``python3 dev.py book`` from clean, chapter by chapter.

Run: .venv/bin/python benchmarks/bench_book.py [--repeat N] [--jobs 2]

Each run copies the sources to a fresh temporary folder (no ``_build``, so
nothing is reused) with an empty ``RAILVIB_CACHE``, executes every notebook
with the book's executor (``tools/notebooks.py``, ``--jobs`` at a time) and
builds the HTML from those outputs, as ``dev.py book`` does. Prints each
chapter's execution time (median over the runs), the sum of the chapters
(one worker's worth), the execution wall time, the HTML build and the total.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def build_once(jobs: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "book"
        shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
            ".venv", "_build", ".git", "__pycache__", ".pytest_cache"))
        env = dict(os.environ, RAILVIB_CACHE=str(Path(tmp) / "cache"))
        t0 = time.perf_counter()
        subprocess.run([sys.executable, str(src / "tools" / "notebooks.py"), "execute",
                        "--jobs", str(jobs)], cwd=src, env=env, check=True,
                       stdout=subprocess.DEVNULL)
        t1 = time.perf_counter()
        records = {p.stem: json.loads(p.read_text())["seconds"]
                   for p in (src / "_build" / "executed").glob("*.json")}
        # dev.py's staging and build, run with this interpreter's environment
        spec = __import__("importlib.util").util.spec_from_file_location("dev", src / "dev.py")
        dev = __import__("importlib.util").util.module_from_spec(spec)
        spec.loader.exec_module(dev)
        stage = dev.stage_book(src / "_build" / "executed", src / "_build" / "source")
        jb = Path(sys.executable).with_name("jupyter-book")
        subprocess.run([str(jb), "build", str(stage), "--path-output", str(src), "-q"],
                       check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        t2 = time.perf_counter()
        return {"chapters": records, "execute": t1 - t0, "html": t2 - t1, "total": t2 - t0}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    runs = []
    for i in range(args.repeat):
        runs.append(build_once(args.jobs))
        print(f"run {i + 1}: execute {runs[-1]['execute']:.0f} s, html {runs[-1]['html']:.0f} s, "
              f"total {runs[-1]['total']:.0f} s", flush=True)
    med = lambda xs: statistics.median(xs)
    names = sorted(runs[0]["chapters"], key=lambda n: -runs[0]["chapters"][n])
    for name in names:
        print(f"  {name:24s} {med([r['chapters'][name] for r in runs]):7.1f} s")
    serial = med([sum(r["chapters"].values()) for r in runs])
    print(f"chapters summed: {serial:.0f} s; executed with {args.jobs} workers in "
          f"{med([r['execute'] for r in runs]):.0f} s; HTML {med([r['html'] for r in runs]):.0f} s; "
          f"dev.py book from clean {med([r['total'] for r in runs]):.0f} s "
          f"(median of {args.repeat}, venv excluded)")


if __name__ == "__main__":
    main()
