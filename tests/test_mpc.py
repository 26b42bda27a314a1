"""Section 8.5 MPC (railvib.mpc): LMI solution, receding horizon, exact
covariance of the fixed-gain loop, Table 8.4."""

import math

import numpy as np
import pytest
import control

from railvib.controllers import mpc
from railvib.thesis import ch8, scorecard
from railvib.thesis.ch8 import PUBLISHED


@pytest.fixture(scope="module")
def design_args(cal):
    """(piezo, configuration) of section 8.5: calibrated constants, configuration 3."""
    return cal.piezo(), cal.configuration(3)


@pytest.fixture(scope="module")
def sysd(p, design_args):
    return mpc.discrete_model(p, *design_args)


@pytest.fixture(scope="module")
def lmi(sysd):
    return mpc.MixedLMI(sysd)


@pytest.fixture(scope="module")
def step(lmi):
    return mpc.fixed_gain(lmi)


def test_discrete_model_names_and_shape(sysd):
    assert sysd.dt == pytest.approx(mpc.TS)
    assert sysd.input_labels == ["u_L", "u_R", "V_1", "V_2", "V_3", "w_front", "w_rear"]
    assert sysd.output_labels == mpc.MPC_OUTPUTS
    assert sysd.nstates == 14
    # ZOH of a stable plant: spectral radius below 1, very close to it at 1 ms
    rho = np.abs(np.linalg.eigvals(np.asarray(sysd.A))).max()
    assert 0.99 < rho < 1


def test_lmi_is_dpp_and_sized(lmi):
    assert lmi.problem.is_dcp(dpp=True)
    assert lmi.n == 14 and lmi.nu == 5
    assert lmi.Cz.shape == (10, 14) and lmi.Dzu.shape == (10, 5)


def test_lmi_solution_verified_by_eigenvalues(lmi, step):
    assert step.status == "optimal"
    v = lmi.verify(step)
    assert v["ok"], v
    assert v["lmi_850"] < 0 and v["q_min"] > 0 and v["lmi_849"] >= -1e-6
    assert v["rho"] < 1
    assert v["hinf"] < math.sqrt(mpc.GAMMA2)
    # the guaranteed bound (8.48)-(8.49): x0' P x0 + gamma^2 wbar^2 <= alpha^2
    x = step.x0
    assert x @ step.P @ x <= step.alpha2 * (1 + 1e-6)
    # F = Y Q^-1
    np.testing.assert_allclose(step.Y, step.F @ step.Q, rtol=1e-8, atol=0)


def test_literal_850_holds_in_the_original_variables(lmi, step):
    # verify() checks the delta-form congruence; here the literal (8.50) is
    # built from the returned alpha^2, Q, Y (normalised by alpha^2, states
    # brought to comparable scales by a block-diagonal congruence) and has no
    # eigenvalue above rounding of its size
    st = step
    Q, Y = st.Q / st.alpha2, st.Y / st.alpha2
    A, B1, B2, Cz, Dzu = lmi.A, lmi.B1, lmi.B2, lmi.Cz, lmi.Dzu
    T = lmi._Ti    # congruence to comparable scales (T = (Ts P_inf)^(1/2))
    n = lmi.n
    Z = np.zeros
    M = np.block([[-Q, Z((n, 2)), (A @ Q + B2 @ Y).T, (Cz @ Q + Dzu @ Y).T],
                  [Z((2, n)), -lmi.gamma2 * np.eye(2), B1.T, Z((2, 10))],
                  [A @ Q + B2 @ Y, B1, -Q, Z((n, 10))],
                  [Cz @ Q + Dzu @ Y, Z((10, 2)), Z((10, n)), -np.eye(10)]])
    E = np.eye(M.shape[0])
    E[:n, :n] = T
    E[n + 2:2 * n + 2, n + 2:2 * n + 2] = T
    Ms = E @ M @ E.T
    lam = np.linalg.eigvalsh(0.5 * (Ms + Ms.T))
    assert lam.max() < 1e-9 * np.abs(lam).max()


def test_thesis_and_reduced_forms_agree_and_wbar_does_not_change_the_gain(sysd, lmi, step):
    red = mpc.MixedLMI(sysd, form="reduced").solve(step.x0)
    wb = mpc.MixedLMI(sysd, wbar=0.01).solve(step.x0)
    for other in (red, wb):
        assert np.linalg.norm(other.F - step.F) / np.linalg.norm(step.F) < 2e-2
    assert red.alpha2 == pytest.approx(step.alpha2, rel=1e-4)
    # wbar only adds gamma^2 wbar^2 to alpha^2 (module doc)
    assert wb.alpha2 - step.alpha2 == pytest.approx(mpc.GAMMA2 * 0.01 ** 2, rel=1e-3)


def test_lmi_gain_is_the_central_riccati_gain(p, lmi, step):
    F, P = lmi.F_inf, lmi.P_inf
    assert np.linalg.norm(step.F - F) / np.linalg.norm(F) < 1e-2
    # alpha^2 (wbar = 0) approaches x0' P_inf x0 from above
    x = step.x0
    assert step.alpha2 == pytest.approx(x @ P @ x, rel=1e-4)
    r1, r0 = mpc.sampled_rms(lmi, step.F, p), mpc.sampled_rms(lmi, F, p)
    for k in r0:
        assert r1[k] == pytest.approx(r0[k], rel=5e-3), k


def test_gamma_min_and_infeasible_gamma(sysd):
    g = mpc.gamma_min(sysd, rtol=1e-2)
    assert g < math.sqrt(mpc.GAMMA2)          # the printed gamma^2 is achievable
    with pytest.raises(ValueError, match="achievable"):
        mpc.MixedLMI(sysd, gamma2=(0.8 * g) ** 2)


def test_receding_horizon_is_stable_and_matches_the_fixed_gain(p, sysd, lmi, step):
    # 0.3 s, re-solved every 100 samples from the first nonzero state (k = 1,
    # 101, 201: 3 solves, ~0.8 s each; module doc)
    run = mpc.simulate_mpc(lmi, p, 0.3, seed=1, every=100, progress=False)
    assert len(run.steps) == 3 and run.every == 100
    for st in run.steps:
        assert np.abs(np.linalg.eigvals(lmi.A + lmi.B2 @ st.F)).max() < 1
        assert np.linalg.norm(st.F - step.F) / np.linalg.norm(step.F) < 2e-2
    fx = mpc.simulate_fixed(sysd, step.F, p, 0.3, seed=1)
    for k in mpc.MPC_OUTPUTS + ["u_L", "u_R", "V_1"]:
        dev = np.abs(run.signals[k] - fx[k]).max() / np.abs(fx[k]).max()
        assert dev < 2e-2, (k, dev)


def test_delayed_covariance_terms(p, sysd, step):
    # the self terms are the Stein solutions, the result is symmetric, and
    # with both wheels on one sequence (d = 0) the three terms add up to the
    # single Stein equation of the summed input
    import scipy.linalg as sla
    from railvib.track import white_noise_intensity
    pl = mpc.weighted_plant(sysd)
    Acl = pl.A + pl.B2 @ step.F
    S = mpc.delayed_covariance(Acl, pl.B1, p, pl.Ts)
    np.testing.assert_allclose(S, S.T, rtol=0, atol=1e-12 * np.abs(S).max())
    assert np.linalg.eigvalsh(S).min() > -1e-9 * np.abs(S).max()
    Bf, Br = pl.B1[:, [0]], pl.B1[:, [1]]
    np.testing.assert_allclose(mpc._stein(Acl, Bf @ Bf.T),
                               sla.solve_discrete_lyapunov(Acl, Bf @ Bf.T), rtol=1e-6,
                               atol=1e-9 * np.abs(mpc._stein(Acl, Bf @ Bf.T)).max())
    X = mpc._stein(Acl, Bf @ Br.T)
    S0 = mpc._stein(Acl, Bf @ Bf.T) + mpc._stein(Acl, Br @ Br.T) + X + X.T
    B = Bf + Br
    ref = sla.solve_discrete_lyapunov(Acl, B @ B.T)
    np.testing.assert_allclose(S0, ref, rtol=1e-6, atol=1e-9 * np.abs(ref).max())
    # the front/rear correlation matters: S differs from the independent sum
    Sind = (mpc._stein(Acl, Bf @ Bf.T) + mpc._stein(Acl, Br @ Br.T)) \
        * white_noise_intensity(p) / pl.Ts
    assert np.abs(S - Sind).max() > 1e-3 * np.abs(S).max()


def test_covariance_rms_matches_time_domain(p, sysd, step):
    # 2000 s: the scatter of the time-domain RMS over seeds is 2-3 % (one
    # standard deviation) at 200 s, ~0.7-0.9 % at 2000 s, so 3 % is > 3 sigma
    exact = mpc.sampled_rms(sysd, step.F, p)
    sim = mpc.record_rms(sysd, step.F, p, duration=2000.0, seed=0)
    for k in exact:
        assert sim[k] == pytest.approx(exact[k], rel=0.03), k


def test_sampled_loop_close_to_continuous_static_feedback(p, design_args, sysd, step):
    # the same gain on the continuous vehicle (u = F x, exact delay, assess.rms):
    # sampling at 1 ms changes the body signals by < 1 %
    from railvib import assess
    from railvib.controllers.centralized import design_vehicle
    G = design_vehicle(p, *design_args)
    u = list(sysd.input_labels[:5])
    iu = [list(G.input_labels).index(s) for s in u]
    iw = [list(G.input_labels).index(s) for s in ("w_front", "w_rear")]
    rows = [list(G.output_labels).index(s) for s in mpc.MPC_OUTPUTS]
    A, B = np.asarray(G.A), np.asarray(G.B)
    C, D = np.asarray(G.C)[rows], np.asarray(G.D)[rows][:, iu]
    cl = control.ss(A + B[:, iu] @ step.F, B[:, iw], np.vstack([C + D @ step.F, step.F]),
                    np.zeros((10, 2)), inputs=["w_front", "w_rear"],
                    outputs=mpc.MPC_OUTPUTS + u)
    cont = assess.to_display(assess.rms(cl, p))
    disc = mpc.sampled_rms(sysd, step.F, p)
    for k in mpc.MPC_OUTPUTS + ["u_L", "u_R"]:
        assert disc[k] == pytest.approx(cont[k], rel=0.01), k


def test_table_8_4_within_class_where_reproduced(p, cal, printed):
    rows = {(r["row"], r["column"]): r for r in scorecard.entries(chapters=[8])
            if r["table"] == "Table 8.4"}
    assert len(rows) == 17
    ok = {k for k, r in rows.items() if r["status"] == "ok"}
    expected_ok = {("without piezo", c) for c in
                   ("Vert. Acce. centre", "Vert. Acce. right")} | {
        ("with piezo", c) for c in
        ("Vert. Acce. centre", "Vert. Acce. left", "Vert. Acce. right")}
    assert ok == expected_ok, sorted(ok ^ expected_ok)
    # Only the voltages depend on a calibrated constant (the lever arm); they
    # lie 7-8 % above the printed ones, a miss the propagated uncertainty of the
    # lever arm (printed precision of its fitted entry) does not cover.
    entries = {(e.row, e.column): e for e in PUBLISHED if e.table == "Table 8.4"}
    for k, e in entries.items():
        assert bool(printed.deps[e.key]) == k[1].startswith("Piezo"), e.key
        assert rows[k]["tolerance"] == ("propagated" if printed.deps[e.key] else "strict")
        if k[1].startswith("Piezo"):
            assert 0.06 < rows[k]["relative"] < 0.09, k
    t = ch8.table_8_4(p, cal)
    assert {k: t[k] for k in t} == {k: ch8.rms(p, cal, "8.4", k == "with piezo") for k in t}
    # piezo control: small gain at the centre, none at the ends (as the thesis says)
    assert t["with piezo"]["acc_C"] < t["without piezo"]["acc_C"]
    assert abs(t["with piezo"]["acc_L"] - t["without piezo"]["acc_L"]) < 0.02


def test_mixed_lmi_helper_and_loops(p, design_args, lmi, step):
    other = mpc.mixed_lmi(p, *design_args)
    assert other.n == lmi.n and other.nu == lmi.nu
    np.testing.assert_allclose(other.A, lmi.A, rtol=1e-12)
    cl = mpc.sampled_loop(lmi, step.F)
    assert cl.input_labels == ["w_front", "w_rear"]
    assert cl.output_labels == mpc.MPC_OUTPUTS + ["u_L", "u_R", "V_1", "V_2", "V_3"]
    perf = lmi.performance_loop(step.F)
    assert perf.dt == pytest.approx(mpc.TS) and perf.input_labels == ["w_front", "w_rear"]
    assert float(control.linfnorm(perf)[0]) < math.sqrt(mpc.GAMMA2)
    no_piezo = mpc.discrete_model(p, *design_args, piezo_inputs=False)
    assert no_piezo.input_labels == ["u_L", "u_R", "w_front", "w_rear"]


def test_invalid_inputs_raise(p, design_args, sysd, lmi):
    with pytest.raises(ValueError, match="wbar"):
        mpc.MixedLMI(sysd, wbar=-1.0)
    with pytest.raises(ValueError, match="wbar"):
        mpc.MixedLMI(sysd, wbar=float("nan"))
    with pytest.raises(ValueError, match="discrete"):
        mpc.MixedLMI(control.ss(-np.eye(1), np.ones((1, 7)), np.ones((5, 1)),
                                np.zeros((5, 7))))
    with pytest.raises(ValueError, match="form"):
        mpc.MixedLMI(sysd, form="nope")
    with pytest.raises(ValueError, match="gamma2"):
        mpc.MixedLMI(sysd, gamma2=-1.0)
    with pytest.raises(ValueError):
        mpc.discrete_model(p, *design_args, Ts=0.0)
    with pytest.raises(TypeError):
        mpc.discrete_model(p, design_args[0], 3)       # a number is not a configuration
    with pytest.raises(ValueError, match="shape"):
        lmi.solve(np.zeros(3))
    with pytest.raises(ValueError, match="degenerate"):
        lmi.solve(np.zeros(14))
    with pytest.raises(ValueError, match="finite"):
        lmi.solve(np.full(14, np.nan))
    with pytest.raises(ValueError, match="every"):
        mpc.simulate_mpc(lmi, p, 0.1, every=0)
    with pytest.raises(ValueError, match="shape"):
        mpc.sampled_rms(sysd, np.zeros((2, 14)), p)
    with pytest.raises(ValueError, match="stable"):
        mpc.sampled_rms(sysd, np.full((5, 14), 1e6), p)
