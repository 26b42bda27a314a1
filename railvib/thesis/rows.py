"""The scorecard's rows as data: their classes, selection, headline and table.

Standard library only (no model is imported), so that the command line
(:mod:`railvib.app.scorecard_cli`) formats stored rows at once and the scorecard
(:mod:`railvib.thesis.scorecard`) computes them; both read this module.
"""

from __future__ import annotations

__all__ = ["CLASSES", "CAUSE_KINDS", "TIERS", "tier", "select", "sort", "SORTS", "headline",
           "format_headline", "format_summary", "format_table", "chapter_lines", "worst_lines",
           "over_allowance", "allowed_at"]


def tier(row: dict) -> str:
    """``"ok-forced"``, ``"ok-chosen"`` (within tolerance, resting on a chosen
    reading) or ``"miss"`` for a prediction; its class otherwise."""
    if row["class"] != "prediction":
        return row["class"]
    if row["status"] == "miss":
        return "miss"
    return "ok-chosen" if row["rests_on"] else "ok-forced"


#: The tiers of :func:`tier`, three for the predictions and then the other classes.
TIERS = ("ok-forced", "ok-chosen", "miss") + tuple(c for c in ("reprint", "echo", "derived",
                                                               "erratum", "fitted"))


def select(rows: list[dict], chapters=None, status=None, tiers=None, classes=None) -> list[dict]:
    """The rows of some chapters, statuses, tiers (:func:`tier`) and/or
    classes (all when None)."""
    for values, get in ((chapters, lambda r: r["chapter"]), (status, lambda r: r["status"]),
                        (tiers, tier), (classes, lambda r: r["class"])):
        if values is not None:
            values = set(values)
            rows = [r for r in rows if get(r) in values]
    return rows


def over_allowance(row: dict) -> float:
    """The absolute deviation over the allowed deviation (above 1 the entry misses)."""
    return abs(row["deviation"]) / row["allowed"] if row["allowed"] else float("inf")


#: The command line's sort keys, each name with its key function (None keeps thesis order).
SORTS = {"thesis": None, "deviation": lambda r: -abs(r["relative"] or 0.0),
         "over-allowance": lambda r: -over_allowance(r)}


def sort(rows: list[dict], by: str = "thesis") -> list[dict]:
    """The rows in thesis order, or by largest relative deviation, or by
    largest deviation over allowance (:data:`SORTS`)."""
    if by not in SORTS:
        raise ValueError(f"sort must be one of {list(SORTS)}, got {by!r}")
    return list(rows) if SORTS[by] is None else sorted(rows, key=SORTS[by])


def chapter_lines(rows: list[dict]) -> list[str]:
    """One line per chapter: its predictions by tier and its misses by cause."""
    out = []
    for ch in sorted({r["chapter"] for r in rows}):
        these = [r for r in rows if r["chapter"] == ch]
        h = headline(these)
        if not h["prediction"]:
            out.append(f"chapter {ch}: no predictions ({h['entries']} entries: "
                       + ", ".join(f"{h[c]} {c}" for c in CLASSES if h[c]) + ")")
            continue
        causes = ", ".join(f"{n} {k}" for k, n in sorted(h["causes"].items(), key=_cause_order))
        out.append(f"chapter {ch}: {h['ok']} of {h['prediction']} predictions within tolerance "
                   f"({h['ok_forced']} forced, {h['ok_chosen']} resting on chosen readings), "
                   f"{h['miss']} miss" + (f" ({causes})" if causes else ""))
    return out


def worst_lines(rows: list[dict], n: int = 5) -> list[str]:
    """The ``n`` missing predictions farthest outside their allowance, each with its cause."""
    missed = sort([r for r in rows if r["class"] == "prediction" and r["status"] == "miss"],
                  "over-allowance")[:n]
    out = []
    for r in missed:
        c = r.get("cause") or {}
        rel = "" if r["relative"] is None else f"{100 * r['relative']:+.1f} %, "
        out.append(f"  {r['key']}: printed {_fmt(r['thesis'])}, railvib {_fmt(r['reproduced'])} "
                   f"{r['unit']} ({rel}{over_allowance(r):.1f} x its allowance); "
                   f"{c.get('kind', '?')}" + (f" {c['record']}" if c.get("record") else "")
                   + f": {c.get('why', '')}")
    return out


def format_summary(rows: list[dict], all_rows: list[dict] | None = None) -> str:
    """A line per chapter, the five worst misses, the vocabulary in one line,
    and last the headline, which ends with the count of unexplained misses
    (the command line's ``--summary``)."""
    h = headline(rows)
    lines = [*chapter_lines(rows), ""]
    worst = worst_lines(rows)
    if worst:
        lines += ["the five misses farthest outside their allowance:", *worst, ""]
    lines.append("a prediction is a printed number the model computes that is not a reprint, "
                 "an echo of inputs, a derived percentage, an erratum or a fitted target; "
                 "'forced' and 'chosen' readings are how railvib reads an equation that "
                 "does not reproduce the tables as printed (chosen: picked because it "
                 "matches); a miss's cause is an input the thesis does not print, a lead "
                 "(a hypothesis that reproduces it) or unexplained")
    lines += ["", format_headline(h)]
    return "\n".join(lines)


#: The classes of a scorecard entry, each entry in exactly one (railvib.thesis.scorecard
#: module doc); here, in the standard-library module, so that both can read them.
CLASSES = ("prediction", "reprint", "echo", "derived", "erratum", "fitted")


def headline(rows: list[dict]) -> dict:
    """Counts behind the book's one headline.

    ``entries``; one count per class (``prediction``, ``reprint``, ``echo``,
    ``derived``, ``erratum``, ``fitted``; they add up to ``entries``);
    among the predictions ``ok`` and ``miss``, ``ok_forced`` (ok with no
    chosen reading), ``ok_chosen`` (ok only with chosen readings),
    ``by_reading`` (``{record: ok predictions resting on it}``, ``rests_on``:
    outside tolerance under another candidate of the reading) and
    ``beyond_strict`` (ok only through the propagated uncertainty);
    ``derived_ok`` (derived percentages within the strict rule); ``causes``
    (``{cause kind: missing predictions}``) and ``unexplained`` (missing
    predictions whose cause is ``unexplained``).
    """
    pred = [r for r in rows if r["class"] == "prediction"]
    ok = [r for r in pred if r["status"] == "ok"]
    by_reading: dict = {}
    for r in ok:
        for rid in r["rests_on"]:
            by_reading[rid] = by_reading.get(rid, 0) + 1
    missed = [r for r in pred if r["status"] == "miss"]
    kinds: dict = {}
    for r in missed:
        kind = (r.get("cause") or {}).get("kind", "none")
        kinds[kind] = kinds.get(kind, 0) + 1
    h = {"entries": len(rows), **{c: sum(r["class"] == c for r in rows) for c in CLASSES},
         "ok": len(ok), "miss": sum(r["status"] == "miss" for r in pred),
         "ok_forced": sum(not r["rests_on"] for r in ok),
         "ok_chosen": sum(bool(r["rests_on"]) for r in ok),
         "causes": kinds, "unexplained": kinds.get("unexplained", 0),
         "by_reading": dict(sorted(by_reading.items(), key=lambda kv: (-kv[1], kv[0]))),
         "beyond_strict": sum(r["beyond_strict"] for r in ok),
         "derived_ok": sum(r["class"] == "derived" and r["status"] == "ok" for r in rows)}
    return h


def format_headline(h: dict) -> str:
    """The headline sentence of the counts ``h`` (:func:`headline`)."""
    readings = ", ".join(f"{rid} {n}" for rid, n in h["by_reading"].items())
    beyond = str(h["beyond_strict"]) if h["beyond_strict"] else "none"
    causes = ", ".join(f"{n} {_CAUSE_WORDS.get(k, k)}"
                       for k, n in sorted(h["causes"].items(), key=_cause_order))
    return (f"{h['ok']} of {h['prediction']} predictions within tolerance: "
            f"{h['ok_forced']} on forced readings alone, {h['ok_chosen']} resting on chosen "
            f"readings" + (f" ({readings})" if readings else "") + f"; {beyond} of them only "
            f"through the propagated uncertainty of the calibrated constants. {h['miss']} miss"
            + (f" ({causes})" if causes else "") + f". Apart: {h['fitted']} fitted, "
            f"{h['reprint']} reprints, {h['erratum']} errata, {h['echo']} echoes of inputs, "
            f"{h['derived']} derived percentages ({h['derived_ok']} within the strict rule); "
            f"{h['entries']} entries in all. Unexplained misses: {h['unexplained']}")


_CAUSE_WORDS = {"unprinted": "on an unprinted input", "lead": "with a lead",
                "unexplained": "unexplained"}


#: Order of the cause kinds in the headline.
CAUSE_KINDS = ("unprinted", "lead", "unexplained")


def _cause_order(item):
    kind = item[0]
    return (CAUSE_KINDS.index(kind) if kind in CAUSE_KINDS else len(CAUSE_KINDS), kind)


def allowed_at(row: dict, value: float) -> float:
    """The row's allowed deviation at another value of the entry: the strict
    rule plus the propagated part, which is proportional to the value
    (railvib.thesis.scorecard module doc)."""
    propagated = sum(row["allowance"]["propagated"].values())
    scale = abs(value) / abs(row["reproduced"]) if row["reproduced"] else 0.0
    return row["allowance"]["strict"] + propagated * scale


def _fmt(value: float) -> str:
    if value == 0 or 1e-3 <= abs(value) < 1e5:
        return f"{value:.4g}"
    return f"{value:.3e}"


def _notes(r: dict) -> str:
    c = r.get("cause")
    cause = [c["kind"] + (f" {c['record']}" if c["record"] else "")] if c else []
    return ", ".join(cause + r["errata"] + [f"{n}*" for n in r["rests_on"]]
                     + [h for h in r["hypotheses"] if not c or h != c["record"]])


def format_table(rows: list[dict], footer: str | None = None) -> str:
    """Plain-text table of scorecard rows; ``footer`` (default: the headline
    of those rows) closes it."""
    head = ["table", "row", "column", "thesis", "reproduced", "unit", "dev %", "allowed %",
            "status", "class", "notes"]
    body = []
    for r in rows:
        rel = "" if r["relative"] is None else f"{100 * r['relative']:+.1f}"
        allowed = f"{100 * r['allowed'] / abs(r['thesis']):.1f}" if r["thesis"] else ""
        notes = _notes(r)
        body.append([r["table"], r["row"], r["column"], _fmt(r["thesis"]),
                     _fmt(r["reproduced"]), r["unit"], rel, allowed,
                     r["status"] + (" (beyond strict)" if r["beyond_strict"] else ""),
                     r["class"], notes])
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    line = lambda cells: "  ".join(str(c).ljust(w) for c, w in zip(cells, widths)).rstrip()
    out = [line(head), line(["-" * w for w in widths])] + [line(b) for b in body]
    out += ["", "notes: the entry's own cause if it misses (unprinted, lead or unexplained, "
            "with its record), the errata that concern it, and the chosen readings it "
            "rests on (marked *); the readings every entry shares are not repeated "
            "(--json lists them)", footer or format_headline(headline(rows))]
    return "\n".join(out)
