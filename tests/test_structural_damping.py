"""Structural damping controller K_1 (thesis section 7.3.1, Tables 7.1-7.2)."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg as sla

from railvib.actuators import piezo as pz_mod
from railvib.controllers import loops, structural_damping as sd
from railvib.thesis import calibrations, ch7, scorecard
from railvib.thesis.ch7 import PUBLISHED, compute


def _entries(table, column=None):
    return [e for e in PUBLISHED if e.table == table and (column is None or e.column == column)]


def _k1(p, cal, n, regulator="state_only"):
    cfg, pz = cal.k1_configuration(n), cal.piezo()   # chapter 7's placement (E7.7)
    k = sd.structural_damping(p, cfg, cal.k1_weights(n), pz, regulator)
    return sd.close_k1(p, cfg, k, pz)


@pytest.fixture(scope="module")
def k1_loops(p, cal):
    return {c: _k1(p, cal, c) for c in (1, 2, 3, 4)}


def test_named_signals(p, cal):
    pz = cal.piezo()
    for c, (n_in, n_out) in {1: (3, 3), 2: (1, 1), 3: (1, 3), 4: (3, 3)}.items():
        cfg = cal.configuration(c)
        k = sd.structural_damping(p, cfg, cal.k1_weights(c), pz)
        assert k.input_labels == [f"s_{j + 1}" for j in range(n_in)]
        assert k.output_labels == [f"V_{i + 1}" for i in range(n_out)]
        assert np.all(np.asarray(k.D) == 0)          # strictly proper
        assert sd.actuator_inputs(p, cfg) == k.output_labels
        assert sd.sensor_outputs(p, cfg) == k.input_labels
    g1 = sd.design_model(p, cal.configuration(1), pz)
    assert g1.input_labels == ["V_1", "V_2", "V_3", "F_L", "F_R"]
    assert g1.output_labels == ["s_1", "s_2", "s_3", "yf_C", "yf_L", "yf_R"]
    assert g1.state_labels == ["q1_rate", "q1", "q2_rate", "q2"]
    g3 = sd.design_model(p, cal.configuration(3), pz)
    assert g3.state_labels == ["q1_rate", "q1"]     # one design mode


def test_table_7_1_damping_is_fitted(p, cal, printed):
    # The weights are fitted to these entries; the check guards the fit and
    # the pole selection.
    entries = _entries("Table 7.1", "ξ_i")
    assert len(entries) == 5
    fitted = {calibrations.FITTED[n] for n in calibrations.CONSTANTS if n.startswith("q_y")}
    assert {e.key for e in entries} == fitted
    rows = {r["key"]: r for r in scorecard.entries(chapters=[7])}
    for e in entries:
        assert rows[e.key]["status"] == "fitted"
        assert rows[e.key]["tolerance"] == "propagated" and rows[e.key]["depends_on"]
        got = compute(p, e.quantity, cal)
        assert printed.judge(e, got)["status"] == "ok"
        assert got == pytest.approx(e.thesis, rel=1e-6)          # fitted, so exact


def test_table_7_1_frequencies_rise_with_damping(p, cal):
    # Predictions (not fitted): configs 2-4 eigenvalues and frequencies.
    checked = 0
    for e in _entries("Table 7.1"):
        if e.row.startswith(("config. 2", "config. 3", "config. 4")) and e.column != "ξ_i":
            got = compute(p, e.quantity, cal)
            assert abs(got / e.thesis - 1) < 0.015, (e.key, got)
            checked += 1
    assert checked == 9


def test_exact_expansion_would_lower_the_frequency(p, cal, printed):
    # Reading E7.1: with the cross term the first mode at the printed damping
    # drops well below the printed frequency, which the default reading gives.
    damping = printed["Table 7.1 | config. 3, 1st flexible mode | ξ_i"]
    freq = printed["Table 7.1 | config. 3, 1st flexible mode | ω_i (Hz)"]
    cfg, pz = cal.configuration(3), cal.piezo()
    q = sd.fit_weight(p, cfg, pz, (damping.thesis,), "exact")
    m = sd.flexible_modes(sd.close_k1(p, cfg, sd.structural_damping(p, cfg, q, pz, "exact"), pz), p)
    assert m[1]["damping"] == pytest.approx(damping.thesis, abs=1e-6)
    assert m[1]["frequency"] < 0.8 * freq.thesis
    assert compute(p, freq.quantity, cal) == pytest.approx(freq.thesis, rel=0.01)
    assert printed.within(freq, compute(p, freq.quantity, cal))


def test_config_1_row_is_self_inconsistent():
    # Erratum E7.2, from the printed numbers alone: in configuration 1 the
    # printed frequency of mode 1 and the printed damping of mode 2 do not
    # follow from the printed eigenvalues; every other row is consistent.
    rows = {}
    for e in _entries("Table 7.1"):
        rows.setdefault(e.row, {})[e.quantity[-1]] = e
    assert len(rows) == 5
    for row, r in rows.items():
        lam = complex(r["real"].thesis, r["imag"].thesis)
        off = {"frequency": abs(abs(lam) / (2 * math.pi) / r["frequency"].thesis - 1),
               "damping": abs(-lam.real / abs(lam) / r["damping"].thesis - 1)}
        flagged = any(e.erratum == "E7.2" for e in r.values())
        if row.startswith("config. 1"):
            assert flagged
            assert max(off.values()) > 0.02, row
        else:
            assert not flagged
            assert max(off.values()) < 0.005, row
    assert rows["config. 1, 1st flexible mode"]["frequency"].erratum == "E7.2"


def test_lever_arm_and_weight_fits_reproduce_their_entries(p, cal, printed):
    # Config 4's weight refitted at the calibrated lever arm is the calibrated
    # one, and the calibrated constants give Table 7.2's config-4 A1 voltage
    # (the lever arm's target: config 3's voltages are contradicted, E7.4).
    target = printed[calibrations.FITTED["q_y[4]"]]
    q = sd.fit_weight(p, cal.configuration(4), cal.piezo(), (target.thesis,))
    assert q == cal.k1_weights(4)
    volt = printed[calibrations.FITTED["lever_arm"]]
    assert volt.quantity == ("ch7_rms", 4, None, "V_1")
    assert compute(p, volt.quantity, cal) == pytest.approx(volt.thesis, rel=1e-6)
    assert sd.voltage_rms(_k1(p, cal, 4), p)["V_1"] == pytest.approx(volt.thesis, rel=1e-6)


def test_table_7_2_accelerations_and_deflections(p, cal, printed):
    rows = [printed.judge(e, compute(p, e.quantity, cal)) for e in _entries("Table 7.2")
            if e.column.startswith(("Vertical", "Susp"))]
    assert len(rows) == 20
    bad = [r for r in rows if r["status"] not in ("ok", "erratum")]
    # configuration 2's centre acceleration lies 3 % high; everything else is
    # within the strict rule (or contradicted by a reprint, E7.4)
    assert [r["key"] for r in bad] == ["Table 7.2 | 2 | Vertical Acc. centre"], bad
    assert 0.025 < bad[0]["reproduced"] / bad[0]["thesis"] - 1 < 0.035


def test_column_order_centre_is_the_smallest(p, cal, printed):
    # Table 7.2 prints centre, left, right; with K_1 the centre (antinode of
    # mode 1) falls most, so the smallest printed value is the centre one.
    r = loops.rms_display(_k1(p, cal, 3), p, ["acc_L", "acc_C", "acc_R"])
    assert r["acc_C"] < r["acc_L"] < r["acc_R"]
    centre = printed["Table 7.2 | 3 | Vertical Acc. centre"]
    assert centre.quantity[-1] == "acc_C"
    assert printed.within(centre, r["acc_C"])
    values = [printed.one("Table 7.2", "3", output=o).thesis for o in ("acc_C", "acc_L", "acc_R")]
    assert values == sorted(values)


def test_stable_and_voltages_within_limit(p, k1_loops):
    for c, cl in k1_loops.items():
        assert loops.is_stable(cl)
        v = sd.voltage_rms(cl, p)
        assert 0 < max(v.values()) < sd.VOLTAGE_LIMIT


def test_ch7_k1_loop_is_the_controllers_loop(p, cal, k1_loops):
    f = np.array([1.0, p.first_bending_frequency, 20.0])
    from railvib import assess
    for c in (1, 3):
        a = assess.psd(ch7.k1_loop(p, cal, c), p, f, ["acc_C", "V_1"])
        b = assess.psd(k1_loops[c], p, f, ["acc_C", "V_1"])
        for k in a:
            np.testing.assert_allclose(a[k], b[k], rtol=1e-10)


def test_regulator_cost_lyapunov_equals_riccati(p, cal):
    # Second route: the LQR cost-to-go of the state feedback V = -K_r x on
    # the design model solves a Lyapunov equation; it must equal the Riccati X.
    cfg = cal.configuration(1)
    d = sd.structural_damping_design(p, cfg, cal.k1_weights(1), cal.piezo())
    m = len(sd.actuator_inputs(p, cfg))
    A = np.asarray(d.model.A)
    B = np.asarray(d.model.B)[:, :m]
    Acl = A - B @ d.K_r
    rhs = d.Q + d.K_r.T @ d.R @ d.K_r - d.N @ d.K_r - d.K_r.T @ d.N.T
    X = sla.solve_continuous_lyapunov(Acl.T, -rhs)
    np.testing.assert_allclose(X, d.X, rtol=1e-6, atol=1e-9 * np.abs(d.X).max())


def test_psds_show_the_first_mode_reduced(p, cal):
    f = np.array([1.0, p.first_bending_frequency, 20.0])
    psd = ch7.figure_psds(p, cal, f, "7.3")
    assert set(psd) == {"G (passive)"} | {f"G + K_1 (config. {c})" for c in (1, 2, 3, 4)}
    assert psd["G + K_1 (config. 3)"][1] < 0.2 * psd["G (passive)"][1]
    volts = ch7.figure_psds(p, cal, f, "7.6")
    assert sorted(volts) == ["V_1", "V_2", "V_3"]
    with pytest.raises(ValueError, match="figure"):
        ch7.figure_psds(p, cal, f, "7.7")


def test_clear_errors(p, cal):
    cfg, pz, q = cal.configuration(3), cal.piezo(), cal.k1_weights(3)
    with pytest.raises(TypeError, match="Configuration"):
        sd.structural_damping(p, 3, q, pz)             # a number is not a configuration
    with pytest.raises(ValueError, match="q_y"):
        sd.structural_damping(p, cfg, (1.0, 2.0), pz)
    with pytest.raises(TypeError, match="q_y"):
        sd.structural_damping(p, cfg, None, pz)
    with pytest.raises(TypeError):
        sd.structural_damping(p, cfg, q, None)
    with pytest.raises(ValueError, match="lever_arm"):
        sd.structural_damping(p, cfg, q, pz_mod.PiezoParams())
    with pytest.raises(ValueError, match="regulator"):
        sd.structural_damping(p, cfg, q, pz, regulator="lqry")
    with pytest.raises(ValueError, match="not reached"):
        sd.fit_weight(p, cfg, pz, (0.95,))
    with pytest.raises(ValueError, match="two target"):
        sd.fit_weight(p, cal.configuration(1), pz, (0.1,))
    with pytest.raises(ValueError, match="configuration"):
        cal.k1_weights(5)


def _fitted_entries_reproduced(p, c):
    keys = {n: k for n, k in calibrations.FITTED.items() if n != "centre_spacing"}
    entries = [e for e in scorecard.published() if e.key in keys.values()]
    assert len(entries) == len(keys)
    values = scorecard.reproduce(p, c, entries)
    return {e.key: values[e.key] / e.thesis - 1 for e in entries}


def test_fit_reproduces_the_entries_it_is_fitted_to(p, cal):
    # The calibration is calibrations.fit at the thesis parameters; every
    # constant reproduces the entry it was fitted to (the centre spacing is a
    # round value inside its interval: test_placement).
    assert calibrations.thesis() is cal
    for key, rel in _fitted_entries_reproduced(p, cal).items():
        assert abs(rel) < 1e-6, key


def test_fit_at_other_parameters_reproduces_the_entries(p, cal):
    # The procedure, not stored numbers: a lighter-damped body needs other
    # constants, and fit finds them (~10 s).
    other = dataclasses.replace(p, bending_damping=0.04)
    c = calibrations.fit(other)
    assert c.gain_product != pytest.approx(cal.gain_product, rel=0.01)
    assert c.q_y[2] != pytest.approx(cal.q_y[2], rel=0.01)
    for key, rel in _fitted_entries_reproduced(other, c).items():
        assert abs(rel) < 1e-6, key
