"""Wall time of ``python -m railvib scorecard`` with and without the disk cache.

Run: .venv/bin/python benchmarks/bench_cli.py [--repeat N]
Each run is a fresh process (what a user types). "cold" sets
RAILVIB_CACHE=off (the calibration is fitted and every entry recomputed);
"warm" uses a cache directory filled by one run before the timing. Prints the
median of N runs of each and their ratio; the goal for the warm table is 2 s.

"alternating" runs ``--summary`` four times in a fresh cache directory,
with the BLAS thread variables set to 1 (as ``dev.py`` sets them) and unset
(a direct call), in turn: the first run of each setting computes, the later
ones must print from the cache (each key has its own entry; one setting
evicting the other would recompute every time).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def timed(env, args, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "railvib", "scorecard", *args], env=env,
                       check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def alternating(rounds=2):
    """[(setting, seconds)] of ``--summary`` alternating the thread settings."""
    out = []
    with tempfile.TemporaryDirectory() as cache:
        base = {k: v for k, v in os.environ.items() if k not in THREADS}
        envs = {"threads=1": dict(base, RAILVIB_CACHE=cache, **{v: "1" for v in THREADS}),
                "threads unset": dict(base, RAILVIB_CACHE=cache)}
        for _ in range(rounds):
            for name, env in envs.items():
                out.append((name, timed(env, ["--summary"], 1)))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    n = ap.parse_args(argv).repeat
    with tempfile.TemporaryDirectory() as cache:
        warm_env = dict(os.environ, RAILVIB_CACHE=cache)
        cold_env = dict(os.environ, RAILVIB_CACHE="off")
        subprocess.run([sys.executable, "-m", "railvib", "scorecard", "--summary"], env=warm_env,
                       check=True, capture_output=True)          # fills the cache
        cold = timed(cold_env, ["--summary"], 1)
        warm = {args[0] if args else "table": timed(warm_env, args, n)
                for args in ([], ["--summary"], ["--json"])}
    print(f"cold (no cache, 1 run): {cold:.1f} s")
    for name, t in warm.items():
        print(f"warm {name:9s} (median of {n}): {t:.2f} s")
    print(f"scorecard CLI: warm table {warm['table']:.2f} s, cold {cold:.1f} s, "
          f"speed-up {cold / warm['table']:.0f}x (goal: warm <= 2 s)")
    runs = alternating()
    print("alternating thread settings, --summary: "
          + ", ".join(f"{name} {t:.2f} s" for name, t in runs))
    later = [t for _, t in runs[2:]]
    verdict = "from the cache" if max(later) < cold / 3 else "RECOMPUTED (cache thrash)"
    print(f"alternating: runs after the first of each setting {verdict} "
          f"(slowest {max(later):.2f} s, cold {cold:.1f} s)")


if __name__ == "__main__":
    main()
