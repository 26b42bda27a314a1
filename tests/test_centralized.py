"""Centralized H2 / H-infinity control of chapter 8 (railvib.centralized)."""

import numpy as np
import pytest
import control
import scipy.linalg as sla

from railvib import norms
from railvib.actuators import piezo as pz_mod
from railvib.controllers import centralized as c
from railvib.thesis import ch8, errata
from railvib.thesis.ch8 import PUBLISHED, compute


@pytest.fixture(scope="module")
def design_args(cal):
    """(piezo, configuration) of chapter 8: the calibrated constants, configuration 3."""
    return cal.piezo(), cal.configuration(3)


@pytest.fixture(scope="module")
def h2_const(p, design_args):
    return {on: c.h2_design(p, c.constant_weights(p), on, *design_args) for on in (False, True)}


@pytest.fixture(scope="module")
def h2_dyn(p, design_args):
    return {on: c.h2_design(p, c.dynamic_weights(p), on, *design_args) for on in (False, True)}


@pytest.fixture(scope="module")
def hinf(p, design_args):
    return {on: c.hinf_design(p, c.hinf_weights(p, **c.HINF_CAPTION), on, *design_args)
            for on in (False, True)}


def _stable(sys):
    return np.linalg.eigvals(np.asarray(sys.A, float)).real.max() < 0


def test_every_design_stabilises_the_vehicle(h2_const, h2_dyn, hinf):
    for designs in (h2_const, h2_dyn, hinf):
        for d in designs.values():
            assert _stable(c.centralized_loop(d.vehicle, d.controller))
            assert _stable(c.performance_loop(d))


def test_named_signals(h2_const, hinf):
    d = h2_const[True]
    assert d.controller.input_labels == ["acc_L", "acc_C", "acc_R"]
    assert d.controller.output_labels == ["u_L", "u_R", "V_1", "V_2", "V_3"]
    assert h2_const[False].controller.output_labels == ["u_L", "u_R"]
    assert hinf[False].controller.name == "C_1" and hinf[True].controller.name == "C_2"
    P = d.plant
    assert P.input_labels == ["d_front", "d_rear", "n_L", "n_C", "n_R",
                              "u_L", "u_R", "V_1", "V_2", "V_3"]
    assert P.output_labels[-3:] == ["ym_L", "ym_C", "ym_R"]
    assert P.output_labels[0] == "z_acc_L" and P.output_labels[-4] == "z_V_3"
    cl = c.centralized_loop(d.vehicle, d.controller)
    assert cl.input_labels == ["w_front", "w_rear"]
    assert cl.output_labels == ["acc_L", "acc_C", "acc_R", "defl_L", "defl_R",
                                "u_L", "u_R", "V_1", "V_2", "V_3"]


@pytest.mark.parametrize("on", [False, True])
def test_constant_weight_h2_equals_lqg(p, design_args, h2_const, on):
    """Section 8.3: with constant weights the H2 controller is the LQG one
    built from railvib.lqg's regulator and Kalman-Bucy filter."""
    k_h2 = h2_const[on].controller
    k_lqg = c.lqg_equivalent(p, c.constant_weights(p), on, *design_args)
    f = np.logspace(-1, 2, 60)
    from railvib import assess
    H1 = assess.frequency_response(k_h2, f, k_h2.input_labels)
    H2 = assess.frequency_response(k_lqg, f, k_lqg.input_labels)
    np.testing.assert_allclose(H1, H2, rtol=1e-5, atol=1e-6 * np.abs(H1).max())


def test_h2_is_optimal_against_h2syn(p, h2_const):
    """control.h2syn on the same plant (controls and measurements scaled to
    unit D12 columns / D21 rows, states balanced; the norm is invariant)
    cannot do better. (Unbalanced, h2syn returns a destabilising controller.)"""
    d = h2_const[True]
    P = d.plant
    ncon, nmeas = 5, 3
    A, B, C, D = (np.asarray(M, float).copy() for M in (P.A, P.B, P.C, P.D))
    Su = np.diag(1 / np.linalg.norm(D[:10, 5:], axis=0))
    Sy = np.diag(1 / np.linalg.norm(D[-nmeas:, :5], axis=1))
    B[:, 5:] = B[:, 5:] @ Su
    D[:, 5:] = D[:, 5:] @ Su
    C[-nmeas:] = Sy @ C[-nmeas:]
    D[-nmeas:] = Sy @ D[-nmeas:]
    _, (s, _) = sla.matrix_balance(A, permute=False, separate=True)
    Ps = control.ss(A * s[None, :] / s[:, None], B / s[:, None], C * s[None, :], D)
    K = control.h2syn(Ps, nmeas, ncon)
    ref = Ps.lft(K, ncon, nmeas)
    ours = c.performance_loop(d)
    n_ref = norms.h2_norm(control.ss(ref.A, ref.B, ref.C, ref.D))
    n_ours = norms.h2_norm(ours)
    assert n_ours <= n_ref * (1 + 1e-6)
    assert n_ours == pytest.approx(n_ref, rel=1e-3)


def test_h2_norm_routes_agree(h2_const):
    cl = c.performance_loop(h2_const[True])
    a = norms.h2_norm(cl, "lyapunov")
    assert norms.h2_norm(cl, "control") == pytest.approx(a, rel=1e-6)
    assert norms.h2_norm(cl, "quad") == pytest.approx(a, rel=1e-6)
    # trapezoidal grid: truncated at f_max, so slightly low
    b = norms.h2_norm(cl, "grid")
    assert b == pytest.approx(a, rel=2e-3) and b <= a
    # the optimal cost: the Riccati solutions give the same norm
    d = h2_const[True]
    assert d.X is not None and d.Y is not None


@pytest.mark.parametrize("on", [False, True])
def test_gamma_two_routes(hinf, on):
    d = hinf[on]
    cl = c.performance_loop(d)
    exact = norms.hinf_norm(cl, "slycot")
    assert norms.hinf_norm(cl, "peak") == pytest.approx(exact, rel=1e-6)
    sweep = norms.hinf_norm(cl, "sweep", np.linspace(0, 60, 12001))
    assert sweep == pytest.approx(exact, rel=5e-3)
    assert sweep <= exact * (1 + 1e-9)
    assert d.gamma_opt <= exact <= d.gamma * (1 + 1e-6)
    assert d.gamma == pytest.approx(1.01 * d.gamma_opt)


def _score(p, cal, printed, table, row):
    rows = [printed.judge(e, compute(p, e.quantity, cal)) for e in PUBLISHED
            if e.table == table and e.row == row]
    return {r["column"]: r for r in rows}


def test_table_8_1(p, cal, printed):
    """Accelerations and deflections within tolerance. The forces miss by
    about +3.4 % and the voltages (which depend on the lever arm, fitted to
    chapter 7's configuration 4) by about +2.5 %: misses, asserted as such
    and kept visible on the scorecard."""
    for row in ("without piezo", "with piezo"):
        s = _score(p, cal, printed, "Table 8.1", row)
        assert len(s) == (10 if row == "with piezo" else 7)
        for col, r in s.items():
            if "forces" in col or "Voltages" in col:
                assert r["status"] == "miss" and 0.02 < r["relative"] < 0.04, (row, col, r)
            else:
                assert r["status"] == "ok", (row, col, r)
            if "Voltages" in col:
                assert printed.deps[r["key"]], r["key"]
    t = {on: ch8.rms(p, cal, "8.1", on) for on in (False, True)}
    assert t[True]["acc_C"] < t[False]["acc_C"]


def test_design_and_rms_helpers_are_the_controllers(p, cal, h2_const):
    d = ch8.design(p, cal, "8.1", True)
    assert ch8.rms(p, cal, "8.1", True) == c.design_rms(p, d)
    assert c.design_rms(p, h2_const[True]) == pytest.approx(c.design_rms(p, d), rel=1e-9)
    with pytest.raises(KeyError):
        ch8.design(p, cal, "8.9", True)


def test_table_8_2_accelerations(p, cal, printed):
    s = _score(p, cal, printed, "Table 8.2", "without piezo")
    for col in ("Vert. Acce. centre", "Vert. Acce. left", "Vert. Acce. right",
                "Susp. Def. left", "Susp. Def. right"):
        assert s[col]["status"] == "ok"


def test_published_entries_are_well_formed(printed):
    assert len(PUBLISHED) == 68
    assert all(e.chapter == 8 for e in PUBLISHED)
    for e in PUBLISHED:
        for rid in e.notes:
            errata.get(rid)                        # every note is a known record
        assert e.erratum is None
    # only the rows with piezo inputs can depend on the piezo constants; their
    # voltages do (the dependencies are found by perturbation); Table 8.3's
    # rows depend on their own calibrated level and not on the other's
    for e in PUBLISHED:
        deps = set(printed.deps[e.key])
        if e.row in ("without piezo", "C_1"):
            assert deps <= ({"hinf_level C_1"} if e.row == "C_1" else set()), e.key
        if e.table == "Table 8.3" and e.quantity[-1].startswith("acc_"):
            assert f"hinf_level {e.row}" in deps, e.key
            assert f"hinf_level {'C_1' if e.row == 'C_2' else 'C_2'}" not in deps, e.key
        if e.quantity[-1].startswith("V_"):
            assert "lever_arm" in printed.deps[e.key], e.key
    with pytest.raises(KeyError):
        compute(None, ("nope",), None)


def test_weights_factories(p):
    w = c.second_order_weight(0.0045, 0.7, 4.0, 0.7, 10.0)
    assert abs(control.evalfr(w, 0)) == pytest.approx(0.0045 * 0.16)
    assert abs(control.evalfr(w, 1e6j)) == pytest.approx(0.0045, rel=1e-3)
    q = c.constant_weights(p, reading="quadratic")
    assert q.W_y[0] == pytest.approx(np.sqrt(50))


def test_invalid_inputs_raise(p, design_args, h2_const):
    W, V = np.eye(2), np.eye(3)
    with pytest.raises(ValueError):
        c.constant_weights(p, reading="squared")
    with pytest.raises(ValueError):
        c.Weights((1.0,) * 4, (1.0,) * 5, W, V)
    with pytest.raises(ValueError):
        c.Weights((1.0,) * 5, (1.0,) * 5, W, np.zeros((3, 3)))
    with pytest.raises(TypeError):
        c.Weights((1.0,) * 5, (1.0,) * 5)          # the intensities are required
    with pytest.raises(ValueError):
        c.second_order_weight(-1, 0.7, 4, 0.7, 10)
    P = h2_const[True].plant
    with pytest.raises(ValueError, match="continuous"):
        c.h2_synthesis(control.c2d(P, 1e-3), 3, 5)
    D = np.asarray(P.D, float).copy()
    D[:10, 5:] = 0
    with pytest.raises(ValueError, match="D12"):
        c.hinf_synthesis(control.ss(P.A, P.B, P.C, D), 3, 5)
    D = np.asarray(P.D, float).copy()
    D[0, 0] = 1.0
    with pytest.raises(ValueError, match="D11"):
        c.h2_synthesis(control.ss(P.A, P.B, P.C, D), 3, 5)
    D = np.asarray(P.D, float).copy()
    D[-3:, :5] = 0
    with pytest.raises(ValueError, match="D21"):
        c.h2_synthesis(control.ss(P.A, P.B, P.C, D), 3, 5)
    with pytest.raises(ValueError):
        c.hinf_design(p, c.hinf_weights(p), True, *design_args, margin=1.0)
    with pytest.raises(TypeError):
        c.h2_design("not params", c.constant_weights(p), True, *design_args)
    with pytest.raises(TypeError):
        c.design_vehicle(p, design_args[0], 3)     # a number is not a configuration
    with pytest.raises(TypeError):
        c.design_vehicle(p, None, design_args[1])
    with pytest.raises(ValueError, match="lever_arm"):
        c.design_vehicle(p, pz_mod.PiezoParams(), design_args[1])
    with pytest.raises(KeyError):
        c.centralized_loop(h2_const[True].vehicle, control.ss(
            [[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["gyro"], outputs=["u_L"]))


@pytest.mark.parametrize("on", [False, True], ids=["C_1", "C_2"])
def test_central_controller_near_the_optimum(hinf, on):
    """gamma_opt is the Riccati optimum (c.hinf_gamma_opt, a bracket of relative
    width rtol whose upper end is returned), not the lowest level at which
    sb10fd's controller still passes a norm test. 0.5 % above it the central
    controller exists, is stable and reaches the level (norm by a frequency
    search here, ab13dd in the code). Closer than about 0.2 % sb10fd's own
    round-off (a few 1e-6 of the level) can exceed the level's slack."""
    d = hinf[on]
    ncon = len(d.controller.output_labels)
    fine = c.hinf_gamma_opt(d.plant, 3, ncon, rtol=1e-9)
    assert d.gamma_opt * (1 - 1e-6) <= fine <= d.gamma_opt
    K, gamma, gamma_opt = c.hinf_synthesis(d.plant, 3, ncon, margin=1.005)
    assert gamma_opt == d.gamma_opt
    cl = d.plant.lft(K, ncon, 3)
    cl = control.ss(cl.A, cl.B, cl.C, cl.D)
    assert _stable(cl)
    norm = norms.hinf_norm(cl, "peak")
    assert fine * (1 - 1e-9) <= norm <= gamma * (1 + 1e-6)


@pytest.mark.parametrize("on", [False, True], ids=["C_1", "C_2"])
def test_central_controller_formula_agrees_with_slycot(hinf, on):
    """The central controller from the Riccati solutions (the design's) and
    slycot's sb10fd at the same level are one controller computed two ways:
    frequency responses within 1e-3 of the largest entry.

    sb10fd is given the plant in balanced state coordinates (a diagonal
    similarity, scipy's ``matrix_balance``: the controller's transfer
    function does not change). On the plant as built, whose states span
    many orders of magnitude, sb10fd's controller is accurate only to a few
    per cent and moves by that much under a 1e-10 relative perturbation of
    the plant (on an AMD EPYC it missed the level; the design's controller
    moved by ~1e-8), so an unbalanced comparison holds on one CPU and fails
    on another. Balanced, the two routes agree to ~1e-4 under the same
    perturbations, which is why the design does not use sb10fd."""
    import scipy.linalg as sla
    from railvib.controllers.standard_problem import _partition, _scalings
    from railvib.controllers.hinf_riccati import _sb10fd
    d = hinf[on]
    n = len(d.controller.output_labels)
    A, B1, B2, C1, C2, D11, D12, D21, D22 = _partition(d.plant, 3, n)
    Su, Sy = _scalings(D12, D21)
    _, (scale, _) = sla.matrix_balance(A, permute=False, separate=True)
    T, Ti = np.diag(scale), np.diag(1 / scale)
    Ps = control.ss(Ti @ A @ T, Ti @ np.hstack([B1, B2 @ Su]), np.vstack([C1, Sy @ C2]) @ T,
                    np.block([[D11, D12 @ Su], [Sy @ D21, Sy @ D22 @ Su]]))
    K = _sb10fd(Ps, 3, n, d.gamma)
    slycot_K = control.ss(K.A, K.B @ Sy, Su @ K.C, Su @ K.D @ Sy)
    ours = control.ss(d.controller.A, d.controller.B, d.controller.C, d.controller.D)
    for f in (0.3, 1.0, 3.0, 10.0, 30.0, 100.0):
        a, b = ours(2j * np.pi * f), slycot_K(2j * np.pi * f)
        assert np.abs(a - b).max() <= 1e-3 * np.abs(b).max(), f
