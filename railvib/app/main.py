"""``python -m railvib COMMAND [options]``: the list of commands and the dispatch.

The job of this module is the entry point: :data:`HELP` (what
``python -m railvib --help`` prints) and :func:`main`, which passes the
options to the command's own ``main``. The scorecard's command line
(:mod:`railvib.app.scorecard_cli`) is light and imported at once; the
benchmark's (:mod:`railvib.app.benchmark_cli`) imports the models, and is
imported only when it runs, after the BLAS thread settings are made.
``railvib/__main__.py`` (``python -m railvib`` and the ``railvib`` script)
calls :func:`main`.
"""

import os
import sys

from . import scorecard_cli


def _benchmark(argv) -> int:
    # The benchmark's matrices are small (tens of states): BLAS threads only
    # add overhead there, the more so on a loaded machine
    # (benchmarks/bench_benchmark.py times both). One thread unless the
    # environment says otherwise; this must precede the first import of numpy.
    if "numpy" not in sys.modules:
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, "1")
    from .benchmark_cli import main
    return main(argv)


#: Each command's name and its ``main(argv)``, which returns the exit status.
COMMANDS = {"scorecard": scorecard_cli.main, "benchmark": _benchmark}

#: What ``python -m railvib --help`` prints.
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
    """``python -m railvib COMMAND [options]``: run the command named first.

    Parameters
    ----------
    argv : list of str, optional
        The command and its options; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        The command's exit status; 0 for ``--help``, 2 (with the help on
        standard error) for a missing or unknown command.
    """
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

