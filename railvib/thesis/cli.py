"""``python -m railvib scorecard``: the command line, light enough to start at once.

The scorecard rows at the thesis's conditions are cached on disk
(:mod:`railvib.thesis.cache`); this module reads them and formats them with
the standard library only, so that a table or headline prints without
importing the models. Only on a cache miss (first run after a code change)
or ``--update-dependencies`` does it import :mod:`railvib.thesis.scorecard`
and compute.
"""

from __future__ import annotations

import json

from . import cache

__all__ = ["CLASSES", "select", "headline", "format_headline", "format_table", "main"]


def select(rows: list[dict], chapters=None, status=None) -> list[dict]:
    """The rows of some chapters and/or statuses (all when None)."""
    if chapters is not None:
        chapters = set(chapters)
        rows = [r for r in rows if r["chapter"] in chapters]
    if status is not None:
        status = set(status)
        rows = [r for r in rows if r["status"] in status]
    return rows


def _all_rows() -> list[dict]:
    stored = cache.load("scorecard-rows")
    if isinstance(stored, list) and stored:
        return stored
    import sys
    print("scorecard: no stored result for this version of the code: fitting the calibrated "
          "constants and recomputing every entry (about half a minute)...", file=sys.stderr,
          flush=True)
    from . import scorecard

    return scorecard.entries()


#: The classes of a scorecard entry, each entry in exactly one (railvib.thesis.scorecard
#: module doc); here, in the standard-library module, so that both can read them.
CLASSES = ("prediction", "reprint", "echo", "derived", "erratum", "fitted")


def headline(rows: list[dict] | None = None) -> dict:
    """Counts behind the book's one headline.

    ``entries``; one count per class (``prediction``, ``reprint``, ``echo``,
    ``derived``, ``erratum``, ``fitted``; they add up to ``entries``);
    among the predictions ``ok`` and ``miss``, ``ok_forced`` (ok with no
    chosen reading), ``ok_chosen`` (ok only with chosen readings),
    ``by_reading`` (``{record: ok predictions relying on it}``) and
    ``beyond_strict`` (ok only through the propagated uncertainty);
    ``derived_ok`` (derived percentages within the strict rule).
    """
    rows = _all_rows() if rows is None else rows
    pred = [r for r in rows if r["class"] == "prediction"]
    ok = [r for r in pred if r["status"] == "ok"]
    by_reading: dict = {}
    for r in ok:
        for rid in r["chosen_readings"]:
            by_reading[rid] = by_reading.get(rid, 0) + 1
    h = {"entries": len(rows), **{c: sum(r["class"] == c for r in rows) for c in CLASSES},
         "ok": len(ok), "miss": sum(r["status"] == "miss" for r in pred),
         "ok_forced": sum(not r["chosen_readings"] for r in ok),
         "ok_chosen": sum(bool(r["chosen_readings"]) for r in ok),
         "by_reading": dict(sorted(by_reading.items(), key=lambda kv: (-kv[1], kv[0]))),
         "beyond_strict": sum(r["beyond_strict"] for r in ok),
         "derived_ok": sum(r["class"] == "derived" and r["status"] == "ok" for r in rows)}
    return h


def format_headline(h: dict | None = None) -> str:
    """The headline sentence."""
    h = headline() if h is None else h
    readings = ", ".join(f"{rid} {n}" for rid, n in h["by_reading"].items())
    beyond = (f"{h['beyond_strict']} of them" if h["beyond_strict"] else "none")
    return (f"{h['ok']} of {h['prediction']} predictions within tolerance: "
            f"{h['ok_forced']} on forced readings alone, {h['ok_chosen']} resting on chosen "
            f"readings" + (f" ({readings})" if readings else "") + f"; {h['miss']} miss; "
            f"{beyond} within tolerance only through the propagated uncertainty of the "
            f"calibrated constants. Apart: {h['fitted']} fitted, {h['reprint']} reprints, "
            f"{h['erratum']} errata, {h['echo']} echoes of inputs, {h['derived']} derived "
            f"percentages ({h['derived_ok']} within the strict rule); {h['entries']} entries "
            "in all")


def _fmt(value: float) -> str:
    if value == 0 or 1e-3 <= abs(value) < 1e5:
        return f"{value:.4g}"
    return f"{value:.3e}"


def format_table(rows: list[dict], footer: str | None = None) -> str:
    """Plain-text table of scorecard rows; ``footer`` (default: the headline
    of those rows) closes it."""
    head = ["table", "row", "column", "thesis", "reproduced", "unit", "dev %", "allowed %",
            "status", "class", "notes"]
    body = []
    for r in rows:
        rel = "" if r["relative"] is None else f"{100 * r['relative']:+.1f}"
        allowed = f"{100 * r['allowed'] / abs(r['thesis']):.1f}" if r["thesis"] else ""
        notes = r["errata"] + [f"{n}*" if n in r["chosen_readings"] else n
                               for n in r["readings"]] + r["hypotheses"]
        body.append([r["table"], r["row"], r["column"], _fmt(r["thesis"]),
                     _fmt(r["reproduced"]), r["unit"], rel, allowed,
                     r["status"] + (" (beyond strict)" if r["beyond_strict"] else ""),
                     r["class"], ",".join(notes)])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    line = lambda cells: "  ".join(str(c).ljust(w) for c, w in zip(cells, widths)).rstrip()
    out = [line(head), line(["-" * w for w in widths])] + [line(b) for b in body]
    out += ["", "notes: * marks a chosen reading", footer or format_headline(headline(rows))]
    return "\n".join(out)


def main(argv=None) -> int:
    import argparse
    parser = argparse.ArgumentParser(prog="python -m railvib scorecard",
                                     description="Every printed number of the thesis that "
                                     "railvib computes, judged against its tolerance.")
    parser.add_argument("--json", action="store_true", help="emit strict JSON")
    parser.add_argument("--chapter", type=int, action="append",
                        help="only this chapter (repeatable)")
    parser.add_argument("--status", choices=("ok", "miss", "erratum", "fitted"),
                        action="append", help="only entries with this status (repeatable)")
    parser.add_argument("--summary", action="store_true", help="print the headline only")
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
        from . import scorecard

        scorecard.write_dependencies(scorecard.dependencies(progress=True))
        print(f"wrote {scorecard.DEPENDENCIES_FILE}")
        return 0
    all_rows = _all_rows()
    rows = select(all_rows, args.chapter, args.status)
    if not rows and not args.json:
        print(why_empty(args.chapter, args.status))
        return 0
    filters = "; ".join(f"{name} {', '.join(map(str, sorted(set(v))))}"
                        for name, v in (("chapter", args.chapter), ("status", args.status)) if v)
    if args.summary:
        print(format_headline(headline(rows)) if not filters else
              f"{filters}: " + format_headline(headline(rows)))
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
