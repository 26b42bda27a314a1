"""The scorecard's rows as data: their classes, selection, headline and table.

Standard library only (no model is imported), so that the command line
(:mod:`railvib.thesis.cli`) formats stored rows at once and the scorecard
(:mod:`railvib.thesis.scorecard`) computes them; both read this module.
"""

from __future__ import annotations

__all__ = ["CLASSES", "CAUSE_KINDS", "select", "headline", "format_headline", "format_table",
           "allowed_at"]


def select(rows: list[dict], chapters=None, status=None) -> list[dict]:
    """The rows of some chapters and/or statuses (all when None)."""
    if chapters is not None:
        chapters = set(chapters)
        rows = [r for r in rows if r["chapter"] in chapters]
    if status is not None:
        status = set(status)
        rows = [r for r in rows if r["status"] in status]
    return rows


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
    beyond = (f"{h['beyond_strict']} of them" if h["beyond_strict"] else "none")
    return (f"{h['ok']} of {h['prediction']} predictions within tolerance: "
            f"{h['ok_forced']} on forced readings alone, {h['ok_chosen']} resting on chosen "
            f"readings" + (f" ({readings})" if readings else "") + f"; {h['miss']} miss ("
            + ", ".join(f"{n} {k}" for k, n in sorted(h["causes"].items(), key=_cause_order))
            + f"); {beyond} within tolerance only through the propagated uncertainty of the "
            f"calibrated constants. Apart: {h['fitted']} fitted, {h['reprint']} reprints, "
            f"{h['erratum']} errata, {h['echo']} echoes of inputs, {h['derived']} derived "
            f"percentages ({h['derived_ok']} within the strict rule); {h['entries']} entries "
            f"in all. Unexplained misses: {h['unexplained']}")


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
