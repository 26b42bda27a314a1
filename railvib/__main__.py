"""Command line: ``python -m railvib COMMAND [options]`` (``--help`` lists them)."""

import os
import sys

from .thesis import cli


def _benchmark(argv) -> int:
    # The benchmark's matrices are small (tens of states): BLAS threads only
    # add overhead there, the more so on a loaded machine
    # (benchmarks/bench_benchmark.py times both). One thread unless the
    # environment says otherwise; this must precede the first import of numpy.
    if "numpy" not in sys.modules:
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, "1")
    from .thesis.benchmark import main
    return main(argv)


COMMANDS = {"scorecard": cli.main, "benchmark": _benchmark}

HELP = """\
usage: python -m railvib COMMAND [options]

The executable companion of the thesis "Active vibration control of flexible
bodied railway vehicles via smart structures".

commands:
  scorecard   every printed number of the thesis that railvib computes, judged
              against its tolerance (ok / miss / fitted / erratum), headline last.
                --summary            the headline only
                --json               strict JSON, one object per entry
                --chapter N          only chapter N (repeatable; 4-9 have entries)
                --status S           only status S: ok, miss, erratum, fitted (repeatable)
                --update-dependencies  recompute which entries depend on a calibrated
                                     constant (about a minute)
              `python -m railvib scorecard --help` gives the details.
  benchmark   the thesis's controllers and yours on the thesis's vehicle or yours:
              RMS, comfort, limits, speed sweep, Monte Carlo robustness, spillover.
                --controller FILE.py a file defining controller(setup) (repeatable)
                --vehicle FILE.toml  VehicleParams fields in SI units
                --designs NAMES      the thesis's designs to include (default all; none)
                --draws N --seed S   Monte Carlo vehicles per design and their seed
                --json               strict JSON, SI units
                --out DIR            an HTML report with its figures, and the JSON
              `python -m railvib benchmark --help` gives the details.

Rerunning a chapter with your own parameters, the book and the tests are
commands of dev.py in the repository:
  python3 dev.py run 3 -p speed_kmh 250   # executed notebook + HTML under _build/runs/
  python3 dev.py book                     # the book, _build/html/index.html
  python3 dev.py test                     # the test suite
"""


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] in (["-h"], ["--help"], ["help"]):
        print(HELP, end="")
        return 0
    if not argv or argv[0] not in COMMANDS:
        if argv:
            print(f"python -m railvib: unknown command {argv[0]!r}\n", file=sys.stderr)
        print(HELP, end="", file=sys.stderr)
        return 2
    return COMMANDS[argv[0]](argv[1:])


if __name__ == "__main__":
    raise SystemExit(main())
