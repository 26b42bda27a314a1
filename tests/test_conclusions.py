"""Table 9.1: the formula behind it, checked on the thesis's own numbers, and
our reproduction within its class."""

import pytest

from railvib.thesis import ch9, scorecard

OUTPUTS = ("acc_C", "acc_L", "acc_R")

SOURCES = {  # Table 9.1 row -> where the thesis printed its accelerations
    "D_1": ("Table 7.3", "3"),
    "D_2": ("Table 7.5", "3"),
    "H_2 cons. weights": ("Table 8.1", "with piezo"),
    "H_2 dyn. weights": ("Table 8.2", "with piezo"),
    "H_inf": ("Table 8.3", "C_2"),
    "MPC": ("Table 8.4", "with piezo"),
}


def test_every_strategy_has_its_source():
    assert set(SOURCES) == set(ch9.STRATEGIES)
    assert {e.row for e in ch9.PUBLISHED} == set(SOURCES)


@pytest.mark.parametrize("strategy", list(SOURCES))
def test_table_9_1_is_the_improvement_over_the_passive_vehicle(printed, strategy):
    # 100 (1 - a / a_passive) with the thesis's own table values (the passive
    # flexible row of Table 4.1) gives its Table 9.1 to the printed digit,
    # which confirms how the table was made.
    table, row = SOURCES[strategy]
    entries = [e for e in ch9.PUBLISHED if e.row == strategy]
    assert sorted(e.quantity[-1] for e in entries) == sorted(OUTPUTS)
    for e in entries:
        out = e.quantity[-1]
        a = printed.one(table, row, output=out).thesis
        passive = printed.one("Table 4.1", "Flexible", output=out).thesis
        assert 100 * (1 - a / passive) == pytest.approx(e.thesis, abs=10.0 ** -e.decimals), \
            (strategy, out)


def test_derived_improvements_judged_by_the_strict_rule():
    """Chapter 9's percentages are judged by the strict rule alone: the H2 and
    MPC rows, D_2 and the H-infinity row (at Table 8.3's calibrated levels)
    are within it; D_1's sides are not, and their miss has a cause."""
    rows = scorecard.entries(chapters=[9])
    assert len(rows) == 18
    assert all(r["class"] == "derived" and not r["allowance"]["propagated"] for r in rows)
    miss = {(r["row"], r["column"]) for r in rows if r["status"] == "miss"}
    assert miss == {("D_1", "Left (%)"), ("D_1", "Right (%)")}
    assert all(r["cause"]["kind"] == "unprinted" for r in rows if r["status"] == "miss")


def test_unknown_strategy_raises(p, cal):
    with pytest.raises(KeyError):
        ch9.strategy_accelerations(p, cal, "fuzzy logic")
