import json

import pytest

from railvib.thesis import report, scorecard


def _row(row, column, thesis, reproduced, allowed, status, errata=(), readings=(),
         chosen=(), depends_on=(), duplicate_of=None, derived=False, cause=None):
    deviation = reproduced - thesis
    klass = ("fitted" if status == "fitted" else "erratum" if status == "erratum" else
             "reprint" if duplicate_of else "derived" if derived else "prediction")
    propagated = {d: 0.0 for d in depends_on}
    return {"key": f"T | {row} | {column}", "chapter": 4, "table": "T", "row": row,
            "column": column, "thesis": thesis, "reproduced": reproduced, "unit": "-",
            "deviation": deviation, "relative": deviation / thesis if thesis else None,
            "allowed": allowed, "allowance": {"strict": allowed, "propagated": propagated},
            "beyond_strict": False, "tolerance": "propagated" if depends_on else "strict",
            "depends_on": list(depends_on), "elasticities": dict(propagated), "status": status,
            "class": klass, "readings": list(readings), "chosen_readings": list(chosen),
            "hypotheses": [], "errata": list(errata), "duplicate_of": duplicate_of,
            "identical_to": None, "echo_of": None, "derived": derived,
            "counted": klass == "prediction", "rests_on": list(chosen),
            "counterfactual": {c: {} for c in chosen}, "cause": cause}


ROWS = [
    _row("a", "x", 1.0, 1.01, 0.02, "ok", readings=["E4"]),
    _row("b", "x", 2.0, 3.0, 0.04, "miss", errata=["E1"],
         cause={"kind": "unexplained", "record": None, "why": "test"}),
    _row("a", "y", 5.0, 5.0, 0.1, "ok", duplicate_of="T | a | x"),
    _row("c", "y", 0.0, 1e-9, 1e-3, "fitted", depends_on=["gain_product"]),
    _row("d", "y", 4.0, 4.05, 0.08, "ok", readings=["E4", "E5.2"], chosen=["E5.2"]),
]


def test_side_by_side_puts_each_value_under_its_row_and_column():
    df = report.side_by_side(ROWS, "T")
    assert list(df.index) == ["a", "b", "c", "d"]
    assert df.loc["a", ("x", "thesis")] == 1.0 and df.loc["a", ("x", "railvib")] == 1.01
    assert df.loc["b", ("x", "railvib")] == 3.0
    assert df[("y", "thesis")].tolist() == [5.0, "", 0.0, 4.0]   # b has no y: blank, not NaN
    assert not df.isna().any().any()
    with pytest.raises(KeyError):
        report.side_by_side(ROWS, "missing")


def test_side_by_side_transposed_has_the_printed_columns_as_rows():
    df = report.side_by_side(ROWS, "T", transpose=True)
    assert list(df.index) == ["x", "y"]
    assert list(df.columns) == [(r, s) for r in "abcd" for s in ("thesis", "railvib")]
    assert df.loc["x", ("a", "railvib")] == 1.01 and df.loc["y", ("d", "thesis")] == 4.0
    assert df.loc["y", ("b", "thesis")] == ""                  # b has no y: blank
    assert df.loc["x", ("c", "railvib")] == ""                 # c has no x


def test_scorecard_frame_and_counts():
    df = report.scorecard_frame(ROWS)
    assert df["dev %"].tolist()[:3] == pytest.approx([1.0, 50.0, 0.0])
    assert df["dev %"].isna().tolist() == [False, False, False, True, False]   # printed zero
    assert df["allowed %"].tolist()[:3] == pytest.approx([2.0, 2.0, 2.0])
    assert df["status"].tolist() == ["ok", "miss", "ok", "fitted", "ok"]
    assert df["notes"].tolist() == ["E4", "unexplained, E1", "", "", "E4, E5.2*"]   # cause first, chosen marked
    assert df["tier"].tolist() == ["ok (forced)", "miss", "reprint", "fitted", "ok (chosen)"]
    assert df["depends on"].tolist() == ["", "", "", "gain_product", ""]
    counts = report.status_counts(ROWS)
    assert list(counts.columns) == ["ok", "miss", "fitted", "erratum"]
    assert counts.loc[4].tolist() == [2, 1, 1, 0]        # the reprint is not counted
    tiers = report.tier_counts(ROWS)
    assert tiers.loc["all", "entries"] == len(ROWS)
    assert tiers.loc[4, ["ok (forced)", "ok (chosen)", "miss", "reprint", "fitted"]].tolist() \
        == [1, 1, 1, 1, 1]


def test_folded_tables_summarise_each_table():
    html = report.folded_tables(ROWS)
    assert html.count("<details>") == 1 and "<b>T</b>: 1 ok (forced), 1 ok (chosen), 1 miss" in html
    assert html.count("<tr") == len(ROWS) + 1


def test_frame_of_the_real_scorecard():
    rows = scorecard.entries()
    df = report.scorecard_frame(rows)
    assert len(df) == len(rows)
    counts = report.status_counts(rows)
    h = scorecard.headline(rows)
    assert counts["ok"].sum() == h["ok"] and counts["miss"].sum() == h["miss"]
    assert counts["fitted"].sum() == h["fitted"] and counts["erratum"].sum() == h["erratum"]
    tiers = report.tier_counts(rows)
    assert tiers.loc["all", "ok (forced)"] == h["ok_forced"]
    assert tiers.loc["all", "ok (chosen)"] == h["ok_chosen"]
    assert tiers.loc["all", "entries"] == h["entries"]
    chosen = report.chosen_readings_frame(rows)
    assert set(chosen.index) >= set(h["by_reading"])
    assert chosen["ok resting on it"].to_dict() == {
        k: h["by_reading"].get(k, 0) for k in chosen.index}
    counter = report.counterfactual_frame(rows)
    for rid in chosen.index:
        used = counter.loc[rid]
        assert used.index[0].endswith("(used)") and len(used) == len(
            __import__("railvib.thesis.errata", fromlist=["get"]).get(rid).candidates)
        # the book's candidate keeps the ok predictions it concerns
        assert used["within tolerance"].iloc[0] >= chosen.loc[rid, "ok resting on it"]
    misses = report.misses_frame(rows)
    assert len(misses) == h["miss"] and misses["cause"].iloc[0] == "unexplained"
    assert (misses["cause"] == "unexplained").sum() == h["unexplained"]
    json.dumps(rows, allow_nan=False)


def test_print_comparison(capsys):
    report.print_comparison(ROWS, "T")
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 5
    assert lines[1].split()[-3:] == ["2.00", "3.00", "miss"]
