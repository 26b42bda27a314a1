"""Tables and figures for the book: scorecard rows and thesis-vs-railvib comparisons.

Thin pandas and matplotlib helpers, so that the chapters show real tables
without re-implementing the layout in every notebook.
"""

from __future__ import annotations

import math

import pandas as pd

from .rows import CLASSES

__all__ = ["scorecard_frame", "side_by_side", "status_counts", "print_comparison",
           "scorecard_figure", "calibration_frame", "TIERS", "TIER_STYLE",
           "tier", "tier_counts", "chosen_readings_frame", "counterfactual_frame", "misses_frame",
           "propagated_frame", "folded_tables"]


#: The three tiers of a prediction, then the classes shown apart
#: (railvib.thesis.scorecard.CLASSES), in the order the page shows them.
TIERS = ("ok (forced)", "ok (chosen)", "miss") + CLASSES[1:]


def tier(row: dict) -> str:
    """``"ok (forced)"``, ``"ok (chosen)"`` (within tolerance only with a
    chosen reading) or ``"miss"`` for a prediction; the class otherwise."""
    if row["class"] != "prediction":
        return row["class"]
    if row["status"] == "miss":
        return "miss"
    return "ok (chosen)" if row["rests_on"] else "ok (forced)"


def _notes(r: dict) -> str:
    marked = [f"{n}*" if n in r["rests_on"] else n for n in r["readings"]]
    cause = r.get("cause")
    why = [f"{cause['kind']}" + (f" {cause['record']}" if cause["record"] else "")] if cause else []
    return ", ".join(why + r["errata"] + marked + r["hypotheses"])


def scorecard_frame(rows: list[dict]) -> pd.DataFrame:
    """Scorecard rows as a DataFrame: deviation and allowance in per cent (the
    allowance split into its strict and propagated parts), status, tier, and
    notes (a chosen reading marked ``*``)."""
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    df["dev %"] = [None if r is None else 100 * r for r in df["relative"]]
    pct = lambda a, t: 100 * a / abs(t) if t else None
    df["allowed %"] = [pct(a, t) for a, t in zip(df["allowed"], df["thesis"])]
    df["of which propagated %"] = [pct(sum(a["propagated"].values()), t) if a["propagated"]
                                   else None for a, t in zip(df["allowance"], df["thesis"])]
    df["tier"] = [tier(r) for r in rows]
    df["notes"] = [_notes(r) for r in rows]
    df["depends on"] = [", ".join(d) for d in df["depends_on"]]
    return df[["chapter", "table", "row", "column", "thesis", "reproduced", "unit",
               "dev %", "allowed %", "of which propagated %", "status", "tier",
               "depends on", "notes"]]


def tier_counts(rows: list[dict]) -> pd.DataFrame:
    """Entries per chapter and tier (:data:`TIERS`), with a total row and column;
    the tiers add up to the entries."""
    df = pd.DataFrame({"chapter": [r["chapter"] for r in rows], "tier": [tier(r) for r in rows]})
    out = (df.groupby(["chapter", "tier"]).size().unstack(fill_value=0)
             .reindex(columns=list(TIERS), fill_value=0))
    out.loc["all"] = out.sum()
    out["entries"] = out.sum(axis=1)
    return out


def chosen_readings_frame(rows: list[dict]) -> pd.DataFrame:
    """The readings chosen because they reproduce the entries: what each one
    is, what it was chosen among, the predictions it concerns and those
    within tolerance that rest on it (outside it under another candidate)."""
    from . import errata
    out = []
    for rec in errata.by_kind("reading"):
        if rec.basis != "chosen":
            continue
        used = [r for r in rows if rec.id in r["chosen_readings"] and r["class"] == "prediction"]
        out.append({"reading": rec.id, "what": rec.title, "chosen among": rec.anchor,
                    "used": rec.used, "predictions concerned": len(used),
                    "ok resting on it": sum(rec.id in r["rests_on"] and r["status"] == "ok"
                                            for r in used)})
    return pd.DataFrame(out).set_index("reading")


def counterfactual_frame(rows: list[dict]) -> pd.DataFrame:
    """Per chosen reading and candidate, how many of the predictions it
    concerns each candidate keeps within tolerance (the book's candidate
    first; a candidate whose calibration cannot be fitted keeps none).

    Each value is judged with its entry's own allowance at that value
    (:func:`railvib.thesis.rows.allowed_at`)."""
    from . import errata
    from .rows import allowed_at
    out = []
    for rec in errata.by_kind("reading"):
        if rec.basis != "chosen":
            continue
        used = [r for r in rows if rec.id in r["chosen_readings"] and r["class"] == "prediction"]
        for i, cand in enumerate(rec.candidates):
            if i == 0:
                kept = sum(r["status"] == "ok" for r in used)
            else:
                vals = [(r, r["counterfactual"][rec.id].get(cand)) for r in used]
                kept = sum(v is not None and abs(v - r["thesis"]) <= allowed_at(r, v)
                           for r, v in vals)
            out.append({"reading": rec.id, "candidate": cand + (" (used)" if i == 0 else ""),
                        "predictions concerned": len(used), "within tolerance": kept})
    return pd.DataFrame(out).set_index(["reading", "candidate"])


def misses_frame(rows: list[dict]) -> pd.DataFrame:
    """Every missing prediction with its cause, the unexplained first (then
    the leads, then the unprinted inputs), each group by deviation over
    allowance, largest first."""
    order = ("unexplained", "lead", "unprinted")
    out = []
    for r in rows:
        if r["class"] != "prediction" or r["status"] != "miss":
            continue
        c = r["cause"]
        out.append({"entry": r["key"], "thesis": r["thesis"], "reproduced": r["reproduced"],
                    "unit": r["unit"],
                    "dev %": None if r["relative"] is None else 100 * r["relative"],
                    "over allowance": abs(r["deviation"]) / r["allowed"],
                    "cause": c["kind"], "record": c["record"] or "", "why": c["why"]})
    df = pd.DataFrame(out)
    if df.empty:
        return df
    df["_k"] = [order.index(k) for k in df["cause"]]
    df = df.sort_values(["_k", "over allowance"], ascending=[True, False]).drop(columns="_k")
    return df.set_index("entry")


def propagated_frame(rows: list[dict]) -> pd.DataFrame:
    """The ok predictions that lie beyond the strict rule, with the parts of
    their allowance (per cent of the printed value)."""
    out = []
    for r in rows:
        if r["counted"] and r["beyond_strict"]:
            scale = 100 / abs(r["thesis"])
            out.append({"entry": r["key"], "dev %": 100 * r["relative"],
                        "strict %": scale * r["allowance"]["strict"],
                        **{f"{c} %": scale * v for c, v in r["allowance"]["propagated"].items()}})
    return pd.DataFrame(out).set_index("entry") if out else pd.DataFrame()


def folded_tables(rows: list[dict], decimals: int = 4) -> str:
    """HTML: one ``<details>`` block per printed table, its summary line the
    table's tier counts, inside it the table's rows (:func:`scorecard_frame`).
    Display with ``IPython.display.HTML``; closed blocks keep the page short."""
    import html as _html
    blocks = []
    for table in dict.fromkeys(r["table"] for r in rows):
        sel = [r for r in rows if r["table"] == table]
        counts = {t: sum(tier(r) == t for r in sel) for t in TIERS}
        summary = ", ".join(f"{n} {t}" for t, n in counts.items() if n)
        frame = scorecard_frame(sel).drop(columns=["chapter", "table"])
        frame = frame.round({"thesis": decimals, "reproduced": decimals, "dev %": 2,
                             "allowed %": 2, "of which propagated %": 2})
        body = frame.to_html(index=False, na_rep="", border=0, classes="scorecard-table")
        blocks.append(f"<details><summary><b>{_html.escape(table)}</b>: {summary}</summary>"
                      f"{body}</details>")
    return "\n".join(blocks)


def side_by_side(rows: list[dict], table: str, decimals: int | None = 4,
                 transpose: bool = False) -> pd.DataFrame:
    """One published table with the thesis value and ours in adjacent columns.

    Index: the table's rows; columns: (printed column label, "thesis" |
    "railvib"), in the printed order. With ``transpose`` the other way
    round: index the printed columns, columns (printed row label, "thesis" |
    "railvib"); a table of few rows and many columns then fits a page.
    Values are rounded to ``decimals`` places, or left as they are with
    ``decimals=None``. A cell the thesis does not print is an empty string
    (not NaN), so rendered tables show a blank; the frame then has object
    columns.
    """
    sel = [r for r in rows if r["table"] == table]
    if not sel:
        raise KeyError(f"no scorecard rows for {table!r}")
    columns = list(dict.fromkeys(r["column"] for r in sel))
    index = list(dict.fromkeys(r["row"] for r in sel))
    if transpose:
        index, columns = columns, index
    data = {}
    for col in columns:
        for source, key in (("thesis", "thesis"), ("railvib", "reproduced")):
            data[(col, source)] = [next((r[key] for r in sel
                                         if (r["column"], r["row"]) == ((i, col) if transpose else (col, i))),
                                        float("nan")) for i in index]
    df = pd.DataFrame(data, index=index)
    df.columns = pd.MultiIndex.from_tuples(df.columns)
    if decimals is not None:
        df = df.round(decimals)
    return df.astype(object).where(df.notna(), "") if df.isna().any().any() else df


def status_counts(rows: list[dict]) -> pd.DataFrame:
    """Counted predictions per chapter and status (ok, miss), with the fitted
    and erratum entries beside them."""
    df = pd.DataFrame([r for r in rows if r["counted"] or r["status"] in ("fitted", "erratum")])
    return (df.groupby(["chapter", "status"]).size().unstack(fill_value=0)
              .reindex(columns=["ok", "miss", "fitted", "erratum"], fill_value=0))


def print_comparison(rows: list[dict], table: str, *, row_width: int = 20,
                     column_width: int = 22, number_width: int = 8, digits: int = 2) -> None:
    """Print one table's entries as fixed-width text: row, column, thesis value,
    reproduced value, status. Stable across machines, for checked notebook cells."""
    for r in rows:
        if r["table"] == table:
            print(f"{r['row'][:row_width]:{row_width}s} {r['column'][:column_width]:{column_width}s} "
                  f"{r['thesis']:{number_width}.{digits}f} {r['reproduced']:{number_width}.{digits}f}  "
                  f"{r['status']}")


#: Marker and colour of each tier in :func:`scorecard_figure`.
TIER_STYLE = {
    "ok (forced)": {"marker": "o", "color": "tab:green"},
    "ok (chosen)": {"marker": "o", "color": "tab:orange"},
    "miss": {"marker": "s", "color": "tab:red"},
    "apart": {"marker": "o", "color": "0.6"},
}


def scorecard_figure(rows: list[dict], ncols: int = 2, clip: tuple = (1e-3, 1e3),
                     panel_size: tuple = (4.6, 2.6)):
    """One panel per thesis chapter: each entry's deviation against its allowance,
    coloured by tier.

    The x-axis of a panel runs over the chapter's entries in printed order
    (thin vertical lines separate its tables); the y-axis (logarithmic,
    shared) is ``|deviation| / allowed``, so the dashed line at 1 is the
    tolerance. Predictions are filled markers by tier (:data:`TIER_STYLE`: ok
    on forced readings, ok only with a chosen reading, miss); entries shown
    apart (reprints, echoes, derived, errata, fitted) are small hollow grey
    markers. Ratios outside ``clip`` are drawn on its bounds. Each panel's
    title counts its tiers; the misses are listed by name in the folded
    tables below the figure on the scorecard page, not on the figure.

    Parameters
    ----------
    rows : list of dict
        Scorecard rows (:func:`railvib.thesis.scorecard.entries`).
    ncols : int
        Panels per row of the grid.
    clip : tuple of float
        ``(low, high)`` bounds of the ratio drawn.
    panel_size : tuple of float
        Width and height of one panel, inches.

    Returns
    -------
    matplotlib.figure.Figure
        Not attached to pyplot (nothing is shown or kept open by the call).
    """
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    if not rows:
        raise ValueError("no scorecard rows to draw")
    lo, hi = clip
    if not 0 < lo < 1 < hi:
        raise ValueError(f"clip must satisfy 0 < low < 1 < high, got {clip!r}")
    chapters = sorted(dict.fromkeys(r["chapter"] for r in rows))
    ncols = max(1, min(ncols, len(chapters)))
    nrows = math.ceil(len(chapters) / ncols)
    fig = Figure(figsize=(panel_size[0] * ncols, panel_size[1] * nrows + 0.7),
                 layout="constrained")
    axes = fig.subplots(nrows, ncols, sharey=True, squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= len(chapters):
            ax.set_visible(False)
            continue
        sel = [r for r in rows if r["chapter"] == chapters[k]]
        ax.set_yscale("log")
        ax.set_ylim(lo / 2, hi * 2)
        ax.set_xlim(-1, len(sel))
        ax.axhspan(1.0, hi * 2, color="tab:red", alpha=0.05, lw=0)
        ax.axhline(1.0, color="k", lw=0.7, ls="--")
        previous = None
        for i, r in enumerate(sel):
            if previous is not None and r["table"] != previous:
                ax.axvline(i - 0.5, color="0.85", lw=0.5)
            previous = r["table"]
            y = min(max(abs(r["deviation"]) / r["allowed"], lo), hi)
            t = tier(r)
            if t in ("ok (forced)", "ok (chosen)", "miss"):
                st = TIER_STYLE[t]
                ax.plot([i], [y], linestyle="none", marker=st["marker"], markersize=4,
                        color=st["color"])
            else:
                ax.plot([i], [y], linestyle="none", marker="o", markersize=3,
                        markeredgewidth=0.6, color=TIER_STYLE["apart"]["color"],
                        markerfacecolor="none")
        counts = {t: sum(tier(r) == t for r in sel) for t in ("ok (forced)", "ok (chosen)",
                                                              "miss")}
        apart = len(sel) - sum(counts.values())
        parts = [f"{n} {t}" for t, n in counts.items() if n] + ([f"{apart} apart"] if apart else [])
        ax.set_title(f"chapter {chapters[k]}: " + ", ".join(parts), fontsize=9)
        ax.set_xticks([])
        ax.tick_params(axis="y", labelsize=8)
        ax.grid(True, axis="y", which="major", alpha=0.25, lw=0.5)
    handles = [Line2D([], [], linestyle="none", marker=st["marker"], color=st["color"],
                      markerfacecolor=st["color"] if name != "apart" else "none",
                      label=name if name != "apart" else "shown apart (not counted)")
               for name, st in TIER_STYLE.items()]
    handles.append(Line2D([], [], color="k", lw=0.7, ls="--", label="allowance"))
    fig.legend(handles=handles, loc="outside upper center", ncols=len(handles), fontsize=9,
               frameon=False)
    fig.supylabel("|deviation| / allowed deviation (-)", fontsize=10)
    fig.supxlabel("entries of each chapter in printed order (tables separated by thin lines)",
                  fontsize=10)
    return fig


_UNITS = {"gain_product": "N m", "centre_spacing": "m", "lever_arm": "m",
          "hinf_level C_1": "-", "hinf_level C_2": "-"}


def calibration_frame(cal=None, rows: list[dict] | None = None) -> pd.DataFrame:
    """The calibrated constants with the printed entry each was fitted to.

    One row per constant of :data:`railvib.thesis.calibrations.CONSTANTS`:
    its value (SI), unit, the entry it was fitted to
    (:data:`railvib.thesis.calibrations.FITTED`), that entry's printed
    and reproduced values, and the constant's relative uncertainty implied
    by that entry's printed precision
    (:func:`railvib.thesis.scorecard.constant_uncertainties`, per cent). ``cal`` defaults to
    :func:`railvib.thesis.calibrations.thesis`, ``rows`` to
    :func:`railvib.thesis.scorecard.entries`.
    """
    from . import calibrations, scorecard
    cal = calibrations.thesis() if cal is None else cal
    rows = scorecard.entries() if rows is None else rows
    by_key = {r["key"]: r for r in rows}
    u = scorecard.constant_uncertainties(scorecard.stored_dependencies())
    out = []
    for name in calibrations.CONSTANTS:
        key = calibrations.FITTED[name]
        r = by_key.get(key)
        out.append({"constant": name, "value": cal.value(name),
                    "unit": _UNITS.get(name, "m/s^2"), "fitted to": key,
                    "thesis": None if r is None else r["thesis"],
                    "reproduced": None if r is None else r["reproduced"],
                    "entry unit": None if r is None else r["unit"],
                    "uncertainty %": 100 * u[name]})
    return pd.DataFrame(out).set_index("constant")
