"""Wall time of one RMS evaluation by each assessment method.

Run: OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_rms.py [--repeat N]
Prints the median and spread of N runs for each case, and the ratio of the
methods to the covariance evaluation, all measured in this one run.

On this 2-core machine the default multi-threaded BLAS makes the ~1 ms
covariance cases bimodal (1 ms or 8 ms, depending on the thread pool's
state); one BLAS thread gives steady numbers, so the script reports which
setting it ran with.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import control

from railvib import assess, model
from railvib.params import thesis_defaults


def closed_loop(p):
    """The flexible vehicle with a simple relative-velocity feedback closed by
    interconnect (a stand-in controller: the benchmark measures assessment,
    not design)."""
    g = model.vehicle(p)
    gain = control.ss([], [], [], [[-2e4, 0], [0, -2e4]], inputs=["defl_L", "defl_R"],
                      outputs=["u_L", "u_R"], name="k")
    return control.interconnect([g, gain], inputs=["w_front", "w_rear"],
                                outputs=["acc_L", "acc_C", "acc_R", "defl_L", "defl_R"])


def timed(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), max(times)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    p = thesis_defaults()
    flexible = model.vehicle(p)
    loop = closed_loop(p)
    cases = {
        "covariance, passive flexible (14 states)": lambda: assess.rms(flexible, p),
        "covariance, closed loop via interconnect": lambda: assess.rms(loop, p),
        "build + covariance, closed loop": lambda: assess.rms(closed_loop(p), p),
        "frequency domain, 400k points": lambda: assess.rms_frequency(flexible, p),
        "time domain, 1000 s at 1 kHz": lambda: assess.rms_time(flexible, p, duration=1000.0),
    }
    results = {}
    for name, fn in cases.items():
        fn()  # warm-up
        results[name] = timed(fn, args.repeat if "time domain" not in name else 3)
    print(f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}")
    base = results["covariance, passive flexible (14 states)"][0]
    print(f"{'case':45s} {'median':>10s} {'min':>10s} {'max':>10s} {'x covariance':>13s}")
    for name, (med, lo, hi) in results.items():
        print(f"{name:45s} {med * 1e3:8.2f}ms {lo * 1e3:8.2f}ms {hi * 1e3:8.2f}ms {med / base:12.1f}")


if __name__ == "__main__":
    main()
