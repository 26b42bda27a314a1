"""``python -m railvib scorecard``: the command line, light enough to start at once.

The job of this module is the scorecard's command: its options, the
selection, sorting and format of the rows, and the messages of an empty
selection. The rows themselves belong to the thesis layer: at the thesis's
conditions they are cached on disk (:mod:`railvib.thesis.cache`); this
module reads them and formats them with :mod:`railvib.thesis.rows`
(standard library only), so that a table or headline prints without
importing the models. Only on a cache miss (first run after a code change)
or ``--update-dependencies`` does it import :mod:`railvib.thesis.scorecard`
and compute.

See Also
--------
railvib.app.main : the dispatcher of ``python -m railvib COMMAND``.
railvib.thesis.scorecard : the entries, their statuses and the headline.
"""

from __future__ import annotations

import json

from ..thesis import cache
from ..thesis.rows import (CLASSES, SORTS, TIERS, format_headline, format_summary, format_table,
                   headline, select, sort)

__all__ = ["main"]


def _all_rows() -> list[dict]:
    stored = cache.load("scorecard-rows")
    if isinstance(stored, list) and stored:
        return stored
    import sys
    print("scorecard: no stored result for this version of the code: fitting the calibrated "
          "constants and recomputing every entry (about half a minute)...", file=sys.stderr,
          flush=True)
    from ..thesis import scorecard

    return scorecard.entries()


def main(argv=None) -> int:
    """``python -m railvib scorecard``: print the selected rows; exit status 0.

    Parameters
    ----------
    argv : list of str, optional
        The options (``--help`` lists them); ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        The exit status (argparse exits with 2 on a bad option).
    """
    import argparse
    parser = argparse.ArgumentParser(prog="python -m railvib scorecard",
                                     description="Every printed number of the thesis that "
                                     "railvib computes, judged against its tolerance.")
    parser.add_argument("--json", action="store_true", help="emit strict JSON")
    parser.add_argument("--chapter", type=int, action="append",
                        help="only this chapter (repeatable)")
    parser.add_argument("--status", choices=("ok", "miss", "erratum", "fitted"),
                        action="append", help="only entries with this status (repeatable)")
    parser.add_argument("--tier", choices=TIERS, action="append",
                        help="only entries of this tier: a prediction ok on forced readings, "
                        "ok resting on a chosen reading, or missing; or one of the other "
                        "classes (repeatable)")
    parser.add_argument("--class", dest="classes", choices=CLASSES, action="append",
                        help="only entries of this class (repeatable)")
    parser.add_argument("--sort", choices=list(SORTS), default="thesis",
                        help="row order: thesis order (default), largest relative deviation "
                        "first, or farthest outside its allowance first")
    parser.add_argument("--summary", action="store_true",
                        help="print the headline, a line per chapter and the five worst misses")
    parser.add_argument("--update-dependencies", action="store_true",
                        help="recompute depends_on by perturbation and store it")
    args = parser.parse_args(argv)
    # Why a chapter prints no numbers of its own, shown instead of an empty table.
    no_entries = {
        3: "chapter 3 (assessment methods) prints no results of its own: its covariance, "
           "frequency-response and simulation methods are checked through the entries of "
           "chapters 4 and 6 (every RMS there is computed with them, e.g. Table 6.1's "
           "passive rows), and tests/test_assess.py keeps the three methods in agreement",
        10: "chapter 10 (beyond the thesis) goes past what the thesis printed, so there is "
            "nothing to compare it with",
    }

    def why_empty(chapters, status) -> str:
        present = {r["chapter"] for r in all_rows}
        lines = [no_entries.get(ch, f"chapter {ch} has no scorecard entries (chapters with "
                                    f"entries: {', '.join(map(str, sorted(present)))})")
                 for ch in sorted(set(chapters or ())) if ch not in present]
        return "\n".join(lines) or "no entries match: " + "; ".join(
            f"{name} {', '.join(map(str, sorted(set(v))))}"
            for name, v in (("chapter", chapters), ("status", status)) if v)

    if args.update_dependencies:
        from ..thesis import scorecard

        scorecard.write_dependencies(scorecard.dependencies(progress=True))
        print(f"wrote {scorecard.DEPENDENCIES_FILE}")
        return 0
    all_rows = _all_rows()
    rows = sort(select(all_rows, args.chapter, args.status, args.tier, args.classes), args.sort)
    if not rows and not args.json:
        print(why_empty(args.chapter, args.status))
        return 0
    filters = "; ".join(f"{name} {', '.join(map(str, sorted(set(v))))}"
                        for name, v in (("chapter", args.chapter), ("status", args.status),
                                        ("tier", args.tier), ("class", args.classes)) if v)
    if args.summary:
        print(format_summary(rows) if not filters else f"{filters}: " + format_summary(rows))
    elif args.json:
        print(json.dumps(rows, indent=1, ensure_ascii=False, allow_nan=False))
    elif filters:
        counts = {c: sum(r["class"] == c for r in rows) for c in CLASSES}
        shown = ", ".join(f"{n} {c}" for c, n in counts.items() if n)
        print(format_table(rows, footer=f"{len(rows)} of {len(all_rows)} entries shown "
                           f"({filters}): {shown}. The whole scorecard: "
                           + format_headline(headline(all_rows))))
    else:
        print(format_table(rows))
    return 0
