"""The lag-actuator reading of Tables 6.4-6.5 (record E6.4) and the physical actuator.

Printed values come from ``railvib.thesis.ch6.PUBLISHED`` and the scorecard only.
"""

import math

import numpy as np
import pytest

from railvib.controllers import loops
from railvib.controllers.skyhook import skyhook
from railvib.model import vehicle
from railvib.thesis import ch6, errata, scorecard

REAL_TABLES = ("Table 6.4", "Table 6.5")


@pytest.fixture(scope="module")
def real_rows():
    rows = [r for r in scorecard.entries(chapters=[6])
            if r["table"] in REAL_TABLES and r["row"] == "with real act."]
    assert len(rows) == 14
    return rows


def test_real_rows_are_judged_against_the_lag_reading(real_rows):
    assert errata.get(ch6.LAG_READING).kind == "reading"
    by_key = {e.key: e for e in ch6.real_rows()}
    for r in real_rows:
        assert by_key[r["key"]].quantity[3] == ch6.LAG_ACTUATOR
        assert ch6.LAG_READING in r["readings"]
        assert r["status"] == "ok" and r["counted"], r
        assert r["tolerance"] == "strict"
        # every entry within 2 % of its printed value, not only within the last digit
        assert abs(r["relative"]) <= ch6.FIT_TOLERANCE, r


def test_printed_candidates_and_the_adopted_corner(p):
    fits = ch6.candidate_fits(p)
    assert len(fits) == 3
    assert ch6.LAG_CORNER in [c for c, _ in fits.values()]
    # the printed bandwidth in Hz misses; read as rad/s it fits best of the three
    worst = {corner: dev for corner, dev in fits.values()}
    assert worst[ch6.LAG_CORNER] == min(worst.values()) < ch6.FIT_TOLERANCE
    assert max(worst.values()) > 3 * ch6.FIT_TOLERANCE
    assert worst[ch6.LAG_CORNER] == pytest.approx(0.0139, abs=5e-4)


def test_fitting_window_brackets_the_corner_and_is_bounded(p):
    # independent coarse scan of the worst deviation over the fourteen entries
    w = np.arange(155.0, 456.0, 10.0)
    fits = np.array([ch6.worst_lag_deviation(p, x) <= ch6.FIT_TOLERANCE for x in w])
    assert fits.any() and not fits[0] and not fits[-1]        # bounded on both sides
    inside = w[fits]
    assert np.all(np.diff(np.flatnonzero(fits)) == 1)         # one window
    assert inside[0] < ch6.LAG_CORNER < inside[-1]
    lo, hi = ch6.lag_window(p)
    assert lo < ch6.LAG_CORNER < hi
    assert inside[0] - 10 < lo <= inside[0] and inside[-1] <= hi < inside[-1] + 10
    # 222-293 rad/s, i.e. about 35.4-46.6 Hz
    assert lo / (2 * math.pi) == pytest.approx(35.4, abs=0.1)
    assert hi / (2 * math.pi) == pytest.approx(46.6, abs=0.1)
    assert ch6.worst_lag_deviation(p, 0.99 * lo) > ch6.FIT_TOLERANCE
    assert ch6.worst_lag_deviation(p, 1.01 * hi) > ch6.FIT_TOLERANCE


def test_lag_actuator_gain_and_corner():
    wc = 230.0
    act = loops.lag_actuator(wc)
    assert act.input_labels == ["force_demand"] and act.output_labels == ["force"]
    assert complex(act(0)).real == pytest.approx(1.0)
    h = complex(act(1j * wc))
    assert 20 * math.log10(abs(h)) == pytest.approx(-3.0103, abs=1e-4)
    assert math.degrees(np.angle(h)) == pytest.approx(-45.0)


def test_lag_loop_signals_and_the_ideal_limit(p, flexible):
    k_sky = skyhook(p, 12e4, 4.0)
    lag = loops.suspension_loop(flexible, k_sky, "lag", lag_corner=230.0)
    assert lag.output_labels == loops.LOOP_OUTPUTS + ["u_L_demand", "u_R_demand"]
    assert {"actuator_L.force", "actuator_R.force"} <= set(lag.state_labels)
    assert loops.is_stable(lag) and np.all(lag.D == 0)
    ideal = loops.rms_display(loops.suspension_loop(flexible, k_sky), p)
    fast = loops.rms_display(loops.suspension_loop(flexible, k_sky, "lag", lag_corner=1e6), p)
    for out in loops.LOOP_OUTPUTS:
        assert fast[out] == pytest.approx(ideal[out], rel=1e-3), out


@pytest.mark.parametrize("corner", [None, 0.0, -230.0, math.nan, math.inf, "230", True])
def test_bad_lag_corners_are_refused(p, flexible, corner):
    k_sky = skyhook(p, 12e4, 4.0)
    with pytest.raises(ValueError, match="lag_corner"):
        loops.suspension_loop(flexible, k_sky, "lag", lag_corner=corner)
    if corner is not None:
        with pytest.raises(ValueError, match="lag_corner"):
            loops.lag_actuator(corner)


def test_lag_corner_only_with_the_lag_actuator(p, flexible):
    with pytest.raises(ValueError, match="lag_corner"):
        loops.suspension_loop(flexible, skyhook(p, 12e4, 4.0), "ideal", lag_corner=230.0)


def test_physical_actuator_turns_the_conclusion_around(p):
    # project's own analysis: with the extension-velocity coupling the
    # hydraulic actuator lowers the skyhook accelerations below the ideal ones
    rows = [r for r in ch6.actuator_comparison(p) if r["table"] == "Table 6.4"
            and r["unit"] == "%g"]
    assert len(rows) == 3
    for r in rows:
        assert r["ideal"] < r["lag"]                   # the lag reading: a small rise
        assert r["physical"] < 0.9 * r["ideal"]        # the physical model: a fall


def test_equivalent_impedance_is_an_inerter_and_a_damper():
    imp = loops.actuator_impedance(np.array([5.0, 10.0]))
    b, c = imp["inertance"], imp["damping"]
    assert np.all((110 < b) & (b < 160)) and b[0] > b[1]
    assert 1.2e3 < c[0] < 1.6e3 and 4.0e3 < c[1] < 4.6e3
    with pytest.raises(ValueError):
        loops.actuator_impedance([0.0, 1.0])


def test_force_ratio_unity_band(p):
    f = np.linspace(0.1, 30, 597)
    ratios = ch6.force_ratios(p, f)
    lag, phys = ch6.unity_band(f, ratios["lag"]), ch6.unity_band(f, ratios["physical"])
    assert 3.5 < lag < 4.5 and phys < lag
    band = (f >= 5) & (f <= 15)
    assert 1.05 < np.median(ratios["lag"]["u_L"][band]) < 1.1
    assert np.median(ratios["physical"]["u_L"][band]) > 1.5
