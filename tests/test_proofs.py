"""The computed proofs behind forced readings and property errata, the
counterfactuals of the chosen readings, and the causes of the misses."""

import numpy as np
import pytest

from railvib.params import thesis_defaults
from railvib.thesis import causes, counterfactual, errata, proofs, scorecard


@pytest.fixture(scope="module")
def rows():
    return scorecard.entries()


@pytest.fixture(scope="module")
def locus(cal):
    return proofs.e71_locus(thesis_defaults(), cal)


def test_every_computed_anchor_names_a_proof():
    named = {r.proof for r in errata.RECORDS if r.proof}
    assert named == set(proofs.PROOFS)
    for r in errata.RECORDS:
        if r.kind == "property":
            assert r.proof and r.anchor
    with pytest.raises(KeyError):
        proofs.run("no such proof")


def test_e71_exact_expansion_never_raises_the_first_mode(locus):
    """E7.1 is forced: at every weight, and at half and twice the calibrated
    lever arm, the exact expansion keeps the first mode at or below its
    open-loop frequency, while Table 7.1 prints 9.95 and 9.14 Hz above it;
    the state-only regulator reaches above both."""
    assert locus["holds"]
    f0 = locus["open_loop"]
    assert 8.4 < f0 < 8.55
    for (cand, number, factor), f in locus["frequency"].items():
        assert np.all(np.isfinite(f)), (cand, number, factor)
        if cand == "exact":
            assert f.max() <= f0 * (1 + 1e-9), (number, factor)
            assert f.min() < 0.5 * f0           # the weight range reaches strong control
        else:
            assert f.max() > max(t for t, _ in locus["printed"].values())
    for number, (freq, _) in locus["printed"].items():
        assert freq - 0.005 > locus["exact_max"], number
    # the locus covers the printed damping for both candidates
    for number, (_, damping) in locus["printed"].items():
        for cand in proofs.E71_CANDIDATES:
            assert locus["damping"][cand, number, 1.0].max() > damping


def test_e71_proof_would_fail_if_the_print_were_below_the_open_loop(cal):
    """The proof can fail: configuration 2's printed 8.47 Hz lies within half
    a unit of the open-loop frequency, so it alone cannot exclude the exact
    expansion."""
    out = proofs.e71_locus(thesis_defaults(), cal, log_q=np.arange(-6.0, 4.01, 1.0),
                           lever_factors=(1.0,), configurations=(2,))
    assert not out["holds"]


def test_e78_property_confirmed_by_model_and_tables(cal):
    out = proofs.e78_property(thesis_defaults(), cal)
    assert out["holds"]
    assert out["model_max"] < 0.01             # K_1 leaves them (nearly) unchanged
    assert out["shown_max"] <= 0.001 + 1e-9    # Tables 7.5-7.7: one unit of the last digit
    assert out["sky_min"] > 0.04               # Table 7.3: 5-6 % above G + K_sky
    sky = [v for k, v in out["printed"].items() if k[3] == "sky"]
    assert len(sky) == 16 and min(sky) > 0


def test_property_erratum_entries(rows):
    e78 = [r for r in rows if "E7.8" in r["errata"]]
    assert len(e78) == 20                       # 4 configurations x 4 columns, and the reprint row
    assert all(r["status"] == "erratum" and r["class"] == "erratum" for r in e78)
    assert {r["table"] for r in e78} == {"Table 7.3", "Table 7.4"}


def test_every_chosen_reading_has_its_counterfactual(rows):
    deps = scorecard.stored_dependencies()
    values = counterfactual.stored_values(scorecard.published(), deps)
    assert set(values) == set(counterfactual.CHOSEN) == {"E5.2", "E6.4"}
    for rid, cands in counterfactual.CHOSEN.items():
        assert set(values[rid]) == set(cands[1:])
        concerned = {e.key for e in counterfactual.concerned(scorecard.published(), deps, rid)}
        for cand, vals in values[rid].items():
            assert set(vals) == concerned, (rid, cand)
    # E6.4's other corners move the real-actuator entries
    e64 = values["E6.4"]
    key = "Table 6.4 | with real act. | Vertical Acc. Center"
    by_row = {r["key"]: r for r in rows}
    assert all(abs(v[key] - by_row[key]["reproduced"]) > 0.01 for v in e64.values())


def test_a_miss_without_cause_is_refused():
    row = {"key": "Table 99.9 | x | y", "table": "Table 99.9", "row": "x", "column": "y",
           "status": "miss", "duplicate_of": None, "identical_to": None}
    with pytest.raises(causes.MissWithoutCause, match="Table 99.9"):
        causes.attach([row], outputs={row["key"]: "acc_C"})
    ok = dict(row, status="ok")
    causes.attach([ok], outputs={row["key"]: "acc_C"})
    assert ok["cause"] is None


def test_every_miss_has_a_cause_of_a_known_kind(rows):
    for r in rows:
        if r["status"] == "miss":
            c = r["cause"]
            assert c["kind"] in causes.KINDS and c["why"], r["key"]
            if c["kind"] != "unexplained":
                assert errata.get(c["record"]).kind == {"unprinted": "unprinted",
                                                        "lead": "hypothesis"}[c["kind"]]
        else:
            assert r["cause"] is None
    with pytest.raises(ValueError):
        causes.Rule("Table 7.2", "lead", "a lead must name a hypothesis", record="E7.1")


def test_leads_reproduce_the_entries_they_explain(rows, cal):
    """A lead is a cause only where the hypothesis reproduces the printed value."""
    from railvib.thesis.leads import ch7 as leads7
    from railvib.thesis import ch8
    under = {f"{r['table']} | {r['row']} | {r['column']}": r["under"]
             for r in leads7.hypothesis_rows(thesis_defaults(), cal)}
    middle = ch8.rms(thesis_defaults(), cal, "8.2", True)["V_2"]
    for r in rows:
        if r["status"] != "miss" or r["cause"]["kind"] != "lead":
            continue
        key = r["duplicate_of"] or r["identical_to"] or r["key"]     # a reprint: its first printing
        value = middle if r["cause"]["record"] == "E8.8" else under[key]
        assert abs(value / r["thesis"] - 1) < 0.025, (r["key"], value)


def test_counterfactual_verdicts_are_far_from_their_boundary(rows):
    """A verdict under another candidate must not hang on round-off: every
    counterfactual value is at least a ten-thousandth of its allowance away from
    the edge of that allowance (the round-off test moves values by far less)."""
    from railvib.thesis.rows import allowed_at
    closest = min(abs(abs(v - r["thesis"]) - allowed_at(r, v)) / allowed_at(r, v)
                  for r in rows if r["status"] == "ok"
                  for alts in r["counterfactual"].values() for v in alts.values()
                  if v is not None)
    assert closest > 1e-4
