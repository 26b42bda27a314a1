"""Decentralized control K_1 + K_2 (thesis section 7.4, Tables 7.3-7.7)."""

import numpy as np
import pytest

from railvib import assess
from railvib.controllers import loops, decentralized as dc, structural_damping as sd
from railvib.thesis import ch7, errata, scorecard
from railvib.thesis.ch7 import PUBLISHED
from railvib.thesis.evaluate import evaluate


def _rows(p, cal, printed, table, row):
    entries = [e for e in PUBLISHED if e.table == table and e.row == row]
    assert entries, (table, row)
    return [(e, printed.judge(e, evaluate(e.quantity, p, cal))) for e in entries]


def _k1_args(cal, n=3):
    return cal.configuration(n), cal.k1_weights(n), cal.piezo()


def test_config_3_rows_of_table_7_3(p, cal, printed):
    rows = _rows(p, cal, printed, "Table 7.3", "3")
    assert len(rows) == 10
    for e, r in rows:
        deps = printed.deps[e.key]
        if e.quantity[-1].startswith(("defl", "u_")):
            # K_1 does not move the deflections and forces: nothing calibrated,
            # and the printed ones lie above G + K_sky's (property erratum E7.8).
            assert deps == {} and e.erratum == "E7.8"
            assert r["status"] == "erratum", r
            assert abs(r["reproduced"] - e.thesis) <= 0.10 * abs(e.thesis), r    # a near miss
        else:
            assert deps, e.key
            # centre and voltages within tolerance; left and right 3-4 % high
            if e.quantity[-1] in ("acc_L", "acc_R"):
                assert r["status"] == "miss" and 0.03 < r["relative"] < 0.04, r
            else:
                assert r["status"] == "ok", r


def test_config_3_rows_of_table_7_5(p, cal, printed):
    rows = _rows(p, cal, printed, "Table 7.5", "3")
    assert len(rows) == 10
    assert all(r["status"] == "ok" for _, r in rows), rows
    # the voltages depend on the calibrated constants, the suspension on none
    for e, _ in rows:
        if e.quantity[-1].startswith(("V_", "acc_C")):
            assert printed.deps[e.key], e.key
        if e.quantity[-1].startswith(("defl", "u_")):
            assert printed.deps[e.key] == {}, e.key


@pytest.mark.parametrize("table,row", [("Table 7.4", "G + K_sky"), ("Table 7.6", "G + K_rLQG"),
                                       ("Table 7.7", "G + K_LQG")])
def test_k2_alone_rows_are_specified_and_reproduced(p, cal, printed, table, row):
    rows = _rows(p, cal, printed, table, row)
    assert len(rows) == 7
    for e, r in rows:
        assert e.quantity[0] == "ch6_rms"              # chapter 6's quantity: a reprint
        assert printed.deps[e.key] == {}
        assert r["status"] == "ok", r


def test_thesis_layer_rms_is_the_controllers_rms(p, cal):
    cfg, q, pz = _k1_args(cal)
    for k2 in (None, "sky", "rLQG"):
        assert ch7.rms(p, cal, 3, k2) == dc.decentralized_rms(p, cfg, k2, q, pz)
    assert ch7.rms(p, cal, None, "LQG") == dc.decentralized_rms(p, None, "LQG")
    assert ch7.K2_ALONE["sky"][1:] == dc.SKYHOOK_GAINS


def test_every_combined_loop_is_stable_and_within_1000_V(p, cal):
    for c in (1, 2, 3, 4):
        cfg, q, pz = _k1_args(cal, c)
        for k2 in (None, "sky", "rLQG", "LQG"):
            cl = dc.decentralized_loop(p, cfg, k2, q, pz)
            assert loops.is_stable(cl), (c, k2)
            volts = dc.decentralized_rms(p, cfg, k2, q, pz)
            assert max(v for k, v in volts.items() if k.startswith("V_")) < sd.VOLTAGE_LIMIT
    for k2 in dc.K2_KINDS:
        assert loops.is_stable(dc.decentralized_loop(p, None, k2))


def test_named_signals(p, cal):
    cfg, q, pz = _k1_args(cal, 1)
    cl = dc.decentralized_loop(p, cfg, "rLQG", q, pz)
    assert cl.input_labels == ["w_front", "w_rear"]
    assert cl.output_labels == ["acc_L", "acc_C", "acc_R", "defl_L", "defl_R", "u_L", "u_R",
                                "V_1", "V_2", "V_3"]
    assert "q1_rate" in cl.state_labels and "K_1.xhat_q1_rate" in cl.state_labels
    assert dc.decentralized_loop(p, None, "sky").output_labels == [
        "acc_L", "acc_C", "acc_R", "defl_L", "defl_R", "u_L", "u_R"]
    assert dc.suspension_controller(p, "sky").input_labels == ["acc_L", "acc_R"]


def test_covariance_rms_matches_frequency_domain(p, cal):
    # Second route for one combined loop: integrate the PSD instead of
    # solving a Lyapunov equation.
    cfg, q, pz = _k1_args(cal)
    cl = dc.decentralized_loop(p, cfg, "sky", q, pz)
    names = ["acc_C", "defl_L", "u_L", "V_1"]
    cov = assess.rms(cl, p, names)
    freq = assess.rms_frequency(cl, p, names, f_max=200.0, n_points=100_001)
    for n in names:
        assert freq[n] == pytest.approx(cov[n], rel=1e-5), n


def test_complementarity(p, cal):
    imp = dc.improvements(p, *_k1_args(cal))
    # K_1 + K_sky: better than either alone at every position, by >10 %.
    for o in ("acc_L", "acc_C", "acc_R"):
        assert imp["sky"][o]["vs_K_1"] > 10 and imp["sky"][o]["vs_K_2"] > 10
    # K_1 + K_rLQG: K_1 removes a further large part of the centre acceleration.
    assert imp["rLQG"]["acc_C"]["vs_K_2"] > 10
    # K_1 + K_LQG: little gain (< 3 %) and far smaller voltages than G + K_1.
    for o in ("acc_L", "acc_C", "acc_R"):
        assert abs(imp["LQG"][o]["vs_K_2"]) < 3
    assert imp["LQG"]["voltage_ratio"] < 0.2


def test_figure_helpers(p, cal):
    f = np.array([0.8, p.first_bending_frequency])
    psd = ch7.combined_psds(p, cal, f, "7.11")
    assert list(psd) == ["G + K_1", "G + K_rLQG", "G + K_1 + K_rLQG"]
    assert psd["G + K_1 + K_rLQG"][1] < psd["G + K_rLQG"][1]
    assert set(ch7.COMBINED_FIGURES) >= {"7.8", "7.11", "7.15"}
    res = dc.pulse_response(p, *_k1_args(cal), duration=2.0, dt=2e-3)
    assert set(res) == {"G + K_1 + K_rLQG", "G + K_rLQG"}
    r = res["G + K_1 + K_rLQG"]
    assert r["t"].shape == r["acc_C"].shape and np.all(np.isfinite(r["acc_C"]))


def test_errata_ids_are_declared():
    used = {n for e in PUBLISHED for n in e.notes} | {e.erratum for e in PUBLISHED if e.erratum}
    for rid in used:
        errata.get(rid)                           # KeyError for an unknown id
    assert all(errata.get(e.erratum).kind in ("erratum", "property")
               for e in PUBLISHED if e.erratum)
    assert all(e.chapter == 7 for e in PUBLISHED)
    with pytest.raises(KeyError):
        errata.get("E7.99")


def test_clear_errors(p, cal):
    with pytest.raises(ValueError, match="K_2 kind"):
        dc.suspension_controller(p, "hinf")
    with pytest.raises(ValueError, match="at least one"):
        dc.decentralized_loop(p, None, None)
    with pytest.raises(ValueError, match="figure"):
        ch7.combined_psds(p, cal, [1.0], "7.14")
    with pytest.raises(TypeError):
        dc.decentralized_loop(p, cal.configuration(3), "sky")      # no q_y, no piezo
