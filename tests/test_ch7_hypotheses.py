"""The leads for chapter 7's remaining misses (records E7.5-E7.7), each
reproduced or refuted. None is adopted by the scorecard: the entries keep
the model's values and name the hypothesis."""

import pytest

from railvib.params import thesis_defaults
from railvib.thesis import ch7, errata, scorecard
from railvib.thesis.leads import ch7 as leads7


@pytest.fixture(scope="module")
def rows(cal):
    return leads7.hypothesis_rows(thesis_defaults(), cal)


def _rel(a, b):
    return abs(a / b - 1)


def test_records_are_hypotheses_named_on_their_entries():
    for rid in ("E7.5", "E7.6"):
        assert errata.get(rid).kind == "hypothesis"
    assert errata.get("E7.7").kind == "reading" and errata.get("E7.7").basis == "forced"
    named = {(r["table"], r["row"]) for r in scorecard.entries(chapters=[7])
             if "E7.6" in r["hypotheses"]}
    assert named == set(leads7.MIXUPS)


def test_configuration_mixups_reproduce_the_voltages(rows):
    """E7.6: with another configuration's K_1 tuning the printed voltages come
    within about 2 %, where the model's own tuning misses them by 15-76 %
    (the lever arm fitted to configuration 4, E7.4, raises every voltage by
    0.7 % against the earlier fit to configuration 3)."""
    volts = [r for r in rows if r["hypothesis"] == "E7.6" and "Voltages" in r["column"]]
    assert len(volts) == 7
    for r in volts:
        assert _rel(r["under"], r["printed"]) < 0.021, r
        assert _rel(r["model"], r["printed"]) > 0.10, r


def test_stronger_skyhook_explains_the_deflection_shift(cal, rows):
    """E7.5: two skyhook gains fitted to Table 7.3's two deflections bring
    every Table 7.3 entry within 3.5 % except configuration 2's voltage."""
    p = thesis_defaults()
    c_b, c_1 = leads7.fit_skyhook_to_deflections(p, cal)
    assert c_b > ch7.K2_ALONE["sky"][1] and c_1 > ch7.K2_ALONE["sky"][2]
    t73 = [r for r in rows if r["table"] == "Table 7.3"]
    assert len(t73) == 38
    for r in t73:
        if "Def." in r["column"]:
            assert _rel(r["under"], r["printed"]) < 1e-3, r
            assert _rel(r["model"], r["printed"]) > 0.04, r
        if (r["row"], r["column"]) == ("2", "Piezo Act. Voltages A1"):
            assert _rel(r["under"], r["printed"]) > 0.05
        else:
            assert _rel(r["under"], r["printed"]) < 0.035, r


def test_table_7_4_skyhook_row_keeps_the_printed_gains(cal):
    """The G + K_sky row of Table 7.4 is reproduced by the printed gains, not
    by the stronger ones: the combined runs and the K_sky run differ."""
    p = thesis_defaults()
    c_b, c_1 = leads7.fit_skyhook_to_deflections(p, cal)
    strong = leads7.skyhook_rms(p, cal, None, c_b, c_1)
    printed = {r["column"]: r for r in scorecard.entries(chapters=[7])
               if r["table"] == "Table 7.4" and r["row"] == "G + K_sky"}
    centre = printed["Vertical Acc. centre"]
    assert centre["status"] == "ok"
    assert _rel(strong["acc_C"], centre["thesis"]) > 0.015


def test_configuration_1_sensor_reading(cal):
    """E7.7: chapter 7's own placement (sensors at the centre and above the
    bogies, (7.8)) gives Table 7.2's configuration-1 voltages within 3 %;
    chapter 5's collocated pairs, with their weights refitted to Table 7.1,
    give them 11 % high."""
    from railvib.controllers import decentralized as dc, structural_damping as sd
    p = thesis_defaults()
    rows = {r["key"]: r for r in scorecard.entries(chapters=[7])}
    collocated, pz = cal.configuration(1), cal.piezo()
    assert cal.k1_configuration(1).sensors != collocated.sensors
    q = sd.fit_weight(p, collocated, pz, leads7._damping(1))
    other = dc.decentralized_rms(p, collocated, None, q, pz)
    for out, label in (("V_1", "A1"), ("V_2", "A2"), ("V_3", "A3")):
        r = rows[f"Table 7.2 | 1 | Piezo Act. Voltages {label}"]
        assert _rel(r["reproduced"], r["thesis"]) < 0.03
        assert _rel(other[out], r["thesis"]) > 0.10


def test_still_unexplained_stay_misses():
    rows = {r["key"]: r for r in scorecard.entries(chapters=[7])}
    assert rows["Table 7.2 | 2 | Piezo Act. Voltages A1"]["status"] == "miss"
    assert rows["Table 7.5 | 1 | Piezo Act. Voltages A1"]["status"] == "miss"
