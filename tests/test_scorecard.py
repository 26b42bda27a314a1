"""The reproduction scorecard (railvib.thesis.scorecard): its rows, its rules,
its CLI, and the dependencies it stores against a fresh perturbation run."""

import json
import math
import subprocess
import sys

import pytest

from railvib.thesis import calibrations, ch9, errata, scorecard
from railvib.thesis.printed import Published, decimals_of

#: The fields of a row (API_CHANGES.md, scorecard.entries).
FIELDS = {"key", "chapter", "table", "row", "column", "thesis", "reproduced", "unit",
          "deviation", "relative", "allowed", "allowance", "beyond_strict", "tolerance",
          "depends_on", "elasticities", "status", "class", "readings", "chosen_readings",
          "hypotheses", "errata", "duplicate_of", "identical_to", "echo_of", "derived",
          "counted", "rests_on", "counterfactual", "cause", "reading_bases"}
STATUSES = {"ok", "miss", "erratum", "fitted"}


@pytest.fixture(scope="module")
def rows():
    return scorecard.entries()


@pytest.fixture(scope="module")
def published():
    return {e.key: e for e in scorecard.published()}


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "railvib", "scorecard", *args],
                          capture_output=True, text=True, check=True).stdout


def _strict_loads(text):
    def refuse(token):
        raise ValueError(f"non-standard JSON token {token!r}")
    return json.loads(text, parse_constant=refuse)


# --- rows -------------------------------------------------------------------

def test_every_published_entry_has_one_row_with_every_field(rows, published):
    assert [r["key"] for r in rows] == list(published)          # thesis order, unique
    for r in rows:
        assert set(r) == FIELDS, r["key"]
        e = published[r["key"]]
        assert (r["table"], r["row"], r["column"], r["chapter"], r["unit"]) == \
            (e.table, e.row, e.column, e.chapter, e.unit)
        assert r["thesis"] == e.thesis and r["derived"] == e.derived
        assert r["status"] in STATUSES
        assert r["tolerance"] in ("strict", "propagated")
        assert r["class"] in scorecard.CLASSES
        for field in ("depends_on", "readings", "chosen_readings", "hypotheses", "errata"):
            assert isinstance(r[field], list), (r["key"], field)
        assert set(r["depends_on"]) <= set(calibrations.CONSTANTS)
        assert isinstance(r["counted"], bool) and isinstance(r["derived"], bool)
        assert math.isfinite(r["reproduced"]) and math.isfinite(r["allowed"])


def test_rows_are_fresh_copies_and_filters_work(rows):
    a = scorecard.entries()
    a[0]["status"] = "tampered"
    assert scorecard.entries()[0]["status"] != "tampered"
    ch5 = scorecard.entries(chapters=[5])
    assert ch5 == [r for r in rows if r["chapter"] == 5] and ch5
    miss = scorecard.entries(status=["miss"])
    assert miss == [r for r in rows if r["status"] == "miss"] and miss
    both = scorecard.entries(chapters=[4, 7], status=["erratum", "fitted"])
    assert both == [r for r in rows if r["chapter"] in (4, 7)
                    and r["status"] in ("erratum", "fitted")]


def test_row_lists_are_fresh_copies():
    a = scorecard.entries()
    a[0]["readings"].append("tampered")
    try:
        assert "tampered" not in scorecard.entries()[0]["readings"]
    finally:
        a[0]["readings"].remove("tampered")        # leave the cache as it was


def test_deviation_and_relative(rows):
    for r in rows:
        assert r["deviation"] == pytest.approx(r["reproduced"] - r["thesis"], rel=1e-12, abs=0)
        if r["thesis"] == 0:
            assert r["relative"] is None
        else:
            assert r["relative"] == pytest.approx(r["deviation"] / r["thesis"], rel=1e-12)


def test_rows_are_strict_json(rows):
    text = json.dumps(rows, allow_nan=False)
    assert _strict_loads(text) == rows


def test_cli_json_is_strict_and_complete(rows):
    out = _cli("--json")
    assert "NaN" not in out and "Infinity" not in out
    parsed = _strict_loads(out)
    assert [r["key"] for r in parsed] == [r["key"] for r in rows]
    assert all(set(r) == FIELDS for r in parsed)
    assert [r["status"] for r in parsed] == [r["status"] for r in rows]


def test_cli_filters_by_chapter_and_status():
    parsed = _strict_loads(_cli("--json", "--chapter", "4", "--status", "erratum"))
    assert parsed and all(r["chapter"] == 4 and r["status"] == "erratum" for r in parsed)
    assert parsed == scorecard.entries(chapters=[4], status=["erratum"])


def test_cli_summary_and_table(rows):
    from railvib.thesis import rows as scorecard_rows
    summary = _cli("--summary").strip().splitlines()
    h = scorecard.headline(rows)
    assert summary[-1] == scorecard.format_headline(h)
    assert summary[-1].endswith(f"Unexplained misses: {h['unexplained']}")
    chapters = sorted({r["chapter"] for r in rows})
    assert [l.split(":")[0] for l in summary if l.startswith("chapter ")] == \
        [f"chapter {c}" for c in chapters]
    worst = [l for l in summary if l.startswith("  ")]
    assert len(worst) == 5
    farthest = max((r for r in rows if r["class"] == "prediction" and r["status"] == "miss"),
                   key=scorecard_rows.over_allowance)
    assert worst[0].startswith(f"  {farthest['key']}:") and farthest["cause"]["kind"] in worst[0]
    table = scorecard.format_table(rows)
    assert table.splitlines()[-1] == scorecard.format_headline(scorecard.headline(rows))
    assert len(table.splitlines()) == len(rows) + 5


def test_cli_tier_class_and_sort(rows):
    out = _strict_loads(_cli("--json", "--tier", "ok-chosen"))
    assert out and all(r["class"] == "prediction" and r["status"] == "ok" and r["rests_on"]
                       for r in out)
    assert len(out) == scorecard.headline(rows)["ok_chosen"]
    out = _strict_loads(_cli("--json", "--class", "erratum", "--chapter", "7"))
    assert out and all(r["class"] == "erratum" and r["chapter"] == 7 for r in out)
    out = _strict_loads(_cli("--json", "--tier", "miss", "--sort", "over-allowance"))
    ratios = [abs(r["deviation"]) / r["allowed"] for r in out]
    assert ratios == sorted(ratios, reverse=True) and min(ratios) > 1
    table = _cli("--status", "miss", "--chapter", "8").splitlines()
    # the notes name each miss's own cause, not the readings every entry shares
    body = [l for l in table if l.startswith("Table 8.")]
    assert body and all(("unprinted" in l) or ("unexplained" in l) or ("lead" in l) for l in body)
    assert not any("E6,E7,E8,E9" in l for l in body)


def test_cli_filtered_footer_says_what_is_shown_and_the_whole_headline(rows):
    out = _cli("--chapter", "7", "--status", "miss").strip().splitlines()[-1]
    n = sum(r["chapter"] == 7 and r["status"] == "miss" for r in rows)
    assert n and out.startswith(f"{n} of {len(rows)} entries shown (chapter 7; status miss)")
    assert out.endswith(scorecard.format_headline(scorecard.headline(rows)))


def test_cli_without_a_command_prints_usage():
    res = subprocess.run([sys.executable, "-m", "railvib"], capture_output=True, text=True)
    assert res.returncode == 2 and "usage" in res.stderr


# --- the rules ----------------------------------------------------------------

def test_strict_rule():
    e = Published("T", "r", "c", 150.0, "rad/s", 0, ("delay",), 4)
    assert scorecard.strict_allowance(e) == pytest.approx(3.0)        # 2 %
    e = Published("T", "r", "c", 0.2, "-", 1, ("delay",), 4)
    assert scorecard.strict_allowance(e) == pytest.approx(0.1)        # one unit
    e = Published("T", "r", "c", 2e-9, "V/V", decimals_of("2e-9"), ("delay",), 5)
    assert e.decimals == 9
    assert scorecard.strict_allowance(e) == pytest.approx(1e-9)
    assert decimals_of("1.25e-13") == 15 and decimals_of("150") == 0 and decimals_of("0.2500") == 4


def test_allowances_recomputed_from_the_stored_elasticities(rows, published):
    """allowed = strict + |value| sum_i |eps_i| u_i, with u_i from the printed
    precision of constant i's own entry (scorecard module doc), by hand here."""
    stored = scorecard.stored_dependencies()
    u = {}
    for name, key in calibrations.FITTED.items():
        fit = published[key]
        u[name] = 0.5 * 10.0 ** -fit.decimals / abs(fit.thesis) / abs(stored[key][name])
    assert u == pytest.approx(scorecard.constant_uncertainties(stored), rel=1e-12)
    for r in rows:
        e = published[r["key"]]
        strict = max(0.02 * abs(e.thesis), 10.0 ** -e.decimals)
        assert r["elasticities"] == stored[r["key"]]
        parts = {} if e.derived else {n: abs(r["reproduced"]) * abs(eps) * u[n]
                                      for n, eps in stored[r["key"]].items()}
        assert r["allowance"]["strict"] == pytest.approx(strict, rel=1e-12)
        assert r["allowance"]["propagated"] == pytest.approx(parts, rel=1e-12), r["key"]
        assert r["allowed"] == pytest.approx(strict + sum(parts.values()), rel=1e-12), r["key"]
        assert r["tolerance"] == ("propagated" if parts else "strict")
        assert r["beyond_strict"] == (r["status"] == "ok" and abs(r["deviation"]) > strict)


def test_derived_percentages_are_judged_by_the_strict_rule(rows):
    for r in rows:
        if r["derived"]:
            assert r["allowance"]["propagated"] == {} and not r["beyond_strict"], r["key"]


def test_few_predictions_pass_only_through_the_propagated_part(rows):
    """The propagated uncertainty stands for the printed precision of the fitted
    entries, not a band: only a handful of counted ok entries need it."""
    beyond = [r for r in rows if r["counted"] and r["beyond_strict"]]
    assert len(beyond) <= 6, [r["key"] for r in beyond]


def test_statuses_follow_deviation_for_judged_rows(rows):
    judged = [r for r in rows if r["status"] in ("ok", "miss")]
    assert judged
    for r in judged:
        assert (r["status"] == "ok") == (abs(r["deviation"]) <= r["allowed"]), r["key"]


def test_fitted_entries_are_exactly_the_calibrations_targets(rows, published):
    targets = set(calibrations.FITTED.values())
    assert len(targets) == len(calibrations.CONSTANTS) and targets <= set(published)
    assert {r["key"] for r in rows if r["status"] == "fitted"} == targets
    assert {r["key"] for r in rows if r["class"] == "fitted"} == targets
    assert set(calibrations.FITTED) == set(calibrations.CONSTANTS)
    by_key = {r["key"]: r for r in rows}
    for name, key in calibrations.FITTED.items():
        assert name in by_key[key]["depends_on"], (name, key)   # it moves with its constant
        assert not by_key[key]["counted"]


def test_erratum_status(rows, published):
    groups = {}
    for e in published.values():
        groups.setdefault(e.quantity, []).append(e)
    contradicted = {e.key for g in groups.values() if len({x.thesis for x in g}) > 1 for e in g}
    fitted = set(calibrations.FITTED.values())
    for r in rows:
        e = published[r["key"]]
        expected = r["key"] not in fitted and (e.erratum is not None or r["key"] in contradicted)
        assert (r["status"] == "erratum") == expected, r["key"]
        if r["status"] == "erratum":
            assert r["errata"], r["key"]
            assert not r["counted"]
        if e.erratum is not None:
            assert e.erratum in r["errata"]


def test_every_note_names_a_known_record_of_its_kind(rows, published):
    for e in published.values():
        for rid in e.notes:
            errata.get(rid)
        if e.erratum is not None:
            assert errata.get(e.erratum).kind in ("erratum", "property")
    for r in rows:
        for field, kinds in (("errata", ("erratum", "property")), ("readings", ("reading",)),
                             ("hypotheses", ("hypothesis",))):
            assert all(errata.get(rid).kind in kinds for rid in r[field]), (r["key"], field)
    with pytest.raises(KeyError):
        errata.get("E0")


def test_duplicates_point_to_an_earlier_printing_of_the_same_quantity(rows, published):
    position = {r["key"]: i for i, r in enumerate(rows)}
    first = {}
    for e in published.values():
        first.setdefault(e.quantity, e.key)
    dups = [r for r in rows if r["duplicate_of"] is not None]
    assert dups
    for r in rows:
        q = published[r["key"]].quantity
        if r["duplicate_of"] is None:
            assert first[q] == r["key"], r["key"]
            continue
        target = r["duplicate_of"]
        assert published[target].quantity == q, r["key"]
        assert position[target] < position[r["key"]], r["key"]
        assert rows[position[target]]["duplicate_of"] is None
        assert not r["counted"]


def test_chapter_9_is_derived_and_not_counted(rows):
    ch9_rows = [r for r in rows if r["chapter"] == 9]
    assert len(ch9_rows) == len(ch9.PUBLISHED) == 18
    assert all(r["derived"] and not r["counted"] and r["class"] == "derived" for r in ch9_rows)
    assert not any(r["derived"] for r in rows if r["chapter"] != 9)


def test_one_class_per_entry_and_counted_means_prediction(rows, published):
    for r in rows:
        e = published[r["key"]]
        expected = ("fitted" if r["status"] == "fitted" else "erratum" if r["status"] == "erratum"
                    else "reprint" if r["duplicate_of"] or r["identical_to"]
                    else "echo" if e.echo else "derived" if e.derived else "prediction")
        assert r["class"] == expected, r["key"]
        assert r["counted"] == (r["class"] == "prediction")
        assert r["echo_of"] == e.echo


def test_identical_reprints_are_model_identical_to_an_earlier_prediction(rows, published):
    by_key = {r["key"]: r for r in rows}
    position = {r["key"]: i for i, r in enumerate(rows)}
    identical = [r for r in rows if r["identical_to"]]
    assert identical
    for r in identical:
        t = by_key[r["identical_to"]]
        assert t["class"] == "prediction" and position[t["key"]] < position[r["key"]]
        assert published[t["key"]].quantity[-1] == published[r["key"]].quantity[-1]
        share = abs(t["reproduced"] - r["reproduced"]) / min(
            scorecard.strict_allowance(published[t["key"]]),
            scorecard.strict_allowance(published[r["key"]]))
        assert share <= scorecard.IDENTICAL_SHARE


def test_echoes_follow_from_the_inputs_alone(p, published):
    """An entry is an echo exactly when the inputs alone (no model) give its
    printed value within the strict rule (ch4.input_only_value)."""
    from railvib.thesis import ch4
    candidates = [e for e in published.values() if e.chapter == 4
                  and ch4.input_only_value(p, e.quantity) is not None]
    assert len(candidates) >= 9
    for e in candidates:
        within = abs(ch4.input_only_value(p, e.quantity) - e.thesis) <= scorecard.strict_allowance(e)
        assert within == (e.echo is not None), e.key
    assert all(e.chapter == 4 for e in published.values() if e.echo)


def test_chosen_readings_are_readings_with_a_chosen_basis(rows):
    for r in rows:
        assert set(r["chosen_readings"]) <= set(r["readings"])
        for rid in r["readings"]:
            assert (rid in r["chosen_readings"]) == (errata.get(rid).basis == "chosen")
        assert set(r["reading_bases"]) == set(r["readings"])
        for rid, basis in r["reading_bases"].items():
            rec = errata.get(rid)
            assert basis.split()[0] == rec.basis and (("proof" in basis) == bool(rec.proof))
    every = {rid for r in rows for rid in r["chosen_readings"]}
    assert {"E5.2", "E6.4"} <= every
    # E7.1 and E8.3 are forced (tests/test_proofs.py holds E7.1's proof)
    assert not every & {"E7.1", "E8.3"}


def test_a_reading_follows_the_constants_fitted_under_it(rows):
    """An entry depending on a constant fitted under a reading lists that reading."""
    for r in rows:
        for rid in calibrations.fitted_under(r["depends_on"]):
            assert rid in r["readings"], (r["key"], rid)
    volts = [r for r in rows if r["table"] == "Table 8.1" and r["column"].startswith("Piezo")]
    assert volts and all("E7.1" in r["readings"] and "E5.2" in r["chosen_readings"]
                         for r in volts)


def test_rests_on_is_the_counterfactual(rows, published):
    """An ok entry rests on a chosen reading exactly when some other candidate of
    the reading puts it outside its allowance; only an ok entry rests on anything."""
    for r in rows:
        assert set(r["rests_on"]) <= set(r["chosen_readings"])
        assert set(r["counterfactual"]) == set(r["chosen_readings"])
        if r["status"] != "ok":
            assert r["rests_on"] == []
            continue
        e = published[r["key"]]
        for rid, alts in r["counterfactual"].items():
            outside = [v is None or abs(v - e.thesis) > scorecard.allowed_deviation(e, v)
                       for v in alts.values()]
            assert (rid in r["rests_on"]) == any(outside), (r["key"], rid, alts)
    # both outcomes occur: the counterfactual is not all-or-nothing
    chosen_ok = [r for r in rows if r["status"] == "ok" and r["chosen_readings"]]
    assert any(r["rests_on"] for r in chosen_ok) and any(not r["rests_on"] for r in chosen_ok)


def text_end(text):
    return text.rsplit(". ", 1)[-1]


def test_headline_counts_equal_direct_counts(rows):
    h = scorecard.headline(rows)
    pred = [r for r in rows if r["class"] == "prediction"]
    ok = [r for r in pred if r["status"] == "ok"]
    assert sum(h[c] for c in scorecard.CLASSES) == h["entries"] == len(rows)
    assert h["prediction"] == len(pred) and h["ok"] + h["miss"] == len(pred)
    assert h["ok_forced"] == sum(not r["rests_on"] for r in ok)
    assert h["ok_forced"] + h["ok_chosen"] == h["ok"]
    assert h["fitted"] == len(calibrations.FITTED)
    assert h["unexplained"] == sum(r["class"] == "prediction" and r["status"] == "miss"
                                   and r["cause"]["kind"] == "unexplained" for r in rows)
    assert text_end(scorecard.format_headline(h)) == f"Unexplained misses: {h['unexplained']}"
    assert h["derived_ok"] == sum(r["class"] == "derived" and r["status"] == "ok" for r in rows)
    assert sum(h["by_reading"].values()) >= h["ok_chosen"]
    assert scorecard.headline() == h
    text = scorecard.format_headline(h)
    assert f"{h['ok']} of {h['prediction']} predictions" in text
    assert f"{h['ok_forced']} on forced readings alone, {h['ok_chosen']} resting on chosen" in text
    assert f"{h['entries']} entries in all" in text
    for rid in h["by_reading"]:
        assert rid in text


def test_chapter_4_misses_name_a_hypothesis(rows):
    ch4 = [r for r in rows if r["chapter"] == 4]
    assert len(ch4) >= 35
    assert {r["status"] for r in ch4} <= {"ok", "miss", "erratum"}
    miss = [r for r in ch4 if r["status"] == "miss"]
    assert all(r["hypotheses"] for r in miss), miss
    assert all(not r["depends_on"] for r in ch4)
    assert sum(r["class"] == "echo" for r in ch4) == 7


# --- dependencies ---------------------------------------------------------------

def test_stored_dependencies_cover_exactly_the_published_entries(published):
    stored = scorecard.stored_dependencies()
    assert set(stored) == set(published)
    assert all(set(v) <= set(calibrations.CONSTANTS) for v in stored.values())
    by_key = {r["key"]: r for r in scorecard.entries()}
    assert all(by_key[k]["depends_on"] == sorted(v) for k, v in stored.items())


def test_dependency_sanity(published):
    stored = scorecard.stored_dependencies()
    for key, e in published.items():
        if e.table == "Table 5.1" and e.erratum is None:
            assert "gain_product" in stored[key], key
        if e.table.startswith("Table 6."):
            assert stored[key] == {}, key
        if e.table == "Table 7.3" and e.quantity[-1].startswith("defl"):
            assert stored[key] == {}, key       # K_1 does not change the deflections
    # the centre spacing moves configuration 4's second mode, nothing else of Table 5.1
    spacing = {k for k, e in published.items()
               if e.table == "Table 5.1" and "centre_spacing" in stored[k]}
    assert spacing == {k for k, e in published.items() if e.table == "Table 5.1"
                       and e.quantity[1] == 4 and e.quantity[3] == 2}


@pytest.mark.slow
def test_stored_dependencies_match_a_fresh_perturbation_run():
    # Each calibrated constant raised by 1 % (about 20 s of recomputation).
    fresh = scorecard.dependencies()
    stored = scorecard.stored_dependencies()
    assert set(fresh) == set(stored)

    def tolerance(key):
        # an LMI stopped at the solver's tolerance moves with any change of its
        # inputs, and with the BLAS thread count (1.2e-4 relative in Table 8.4's
        # voltages between one and two threads): up to SOLVER_NOISE in the entry
        # and in its perturbed value, twice that over PERTURBATION in an elasticity
        if key.startswith(scorecard.SOLVER_LIMITED):
            return 2 * scorecard.SOLVER_NOISE / scorecard.PERTURBATION
        return 1e-3

    differ = {k: (stored[k], fresh[k]) for k in stored if sorted(stored[k]) != sorted(fresh[k])
              or any(abs(fresh[k][c] - stored[k][c]) > tolerance(k) * max(1.0, abs(stored[k][c]))
                     for c in stored[k])}
    assert not differ, differ


def test_disk_cache_holds_what_a_fresh_fit_gives(tmp_path, monkeypatch):
    """The calibration read back from the disk cache is the fit itself, and a
    cache written for other sources is never read."""
    import dataclasses

    from railvib.params import thesis_defaults
    from railvib.thesis import cache, calibrations

    monkeypatch.setenv("RAILVIB_CACHE", str(tmp_path))
    fresh = calibrations.fit(thesis_defaults())
    cache.store("calibration", dataclasses.asdict(fresh))
    assert cache.load("calibration") == json.loads(json.dumps(dataclasses.asdict(fresh)))
    assert calibrations.load_or_fit() == fresh
    marked = dataclasses.replace(fresh, lever_arm=2 * fresh.lever_arm)
    cache.store("calibration", dataclasses.asdict(marked))
    assert calibrations.load_or_fit() == marked        # read from the cache, not refitted
    cache.store("calibration", dataclasses.asdict(fresh))
    (stored,) = tmp_path.glob("calibration-*.json")
    other = json.loads(stored.read_text())
    other["key"] = "0" * 64
    stored.write_text(json.dumps(other))
    assert cache.load("calibration") is None
    monkeypatch.setenv("RAILVIB_CACHE", "off")
    assert cache.directory() is None and cache.load("calibration") is None
