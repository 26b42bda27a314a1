"""Real-time constrained MPC (railvib.controllers.mpc_qp) and the comparison
of laws on records (railvib.controllers.mpc_compare).

The QP law is checked by routes that do not share its code: its cost
decomposition sample by sample, its unconstrained first move against a
backward Riccati recursion and the central gain of the game Riccati
equation (scipy), its QP solutions against Clarabel through cvxpy, its
preview against the track the simulation drew, and its bounds on a
simulated record where clipping the unconstrained law does not keep them.
No LMI is solved here; no timing is asserted (benchmarks/bench_mpc.py)."""

import numpy as np
import pytest

from railvib.controllers import mpc
from railvib.controllers import mpc_compare as cmp
from railvib.controllers import mpc_constrained as mc
from railvib.controllers import mpc_qp as mq
from railvib.track import random_track


@pytest.fixture(scope="module")
def qp(lmi, bounds):
    return mq.condense(lmi, bounds)


@pytest.fixture(scope="module")
def rough_states(lmi, bounds, p):
    """States of the clipped law on the rough record (the first 3 s)."""
    run = mc.simulate_constrained(mc.ClippedLaw(lmi.F_inf, bounds), lmi, cmp.rough_track(p),
                                  3.0, seed=cmp.ROUGH_SEED)
    return run.states


def test_cost_decomposes_around_the_central_gain(lmi):
    """l(x, u) + x+' Pi x+ - x' Pi x = (u - F x)' R_Pi (u - F x) for any x, u
    (undisturbed step), with l = z'z + x'(Pi - P) x: the identity the QP's
    cost rests on."""
    Pi, Ru, Qx = mq.game_cost(lmi)
    assert np.linalg.eigvalsh(0.5 * (Qx + Qx.T)).min() > -1e-9 * np.abs(Qx).max()
    rng = np.random.default_rng(0)
    F = lmi.F_inf
    for _ in range(5):
        x = rng.normal(size=lmi.n) * 1e-2
        u = rng.normal(size=lmi.nu) * np.array([1e3, 1e3, 1e2, 1e2, 1e2])
        z = lmi.Cz @ x + lmi.Dzu @ u
        xn = lmi.A @ x + lmi.B2 @ u
        lhs = z @ z + x @ Qx @ x + xn @ Pi @ xn - x @ Pi @ x
        c = u - F @ x
        rhs = c @ Ru @ c
        assert lhs == pytest.approx(rhs, rel=1e-6, abs=1e-9 * abs(x @ Pi @ x))


def test_unconstrained_first_move_is_the_finite_horizon_lq_solution(lmi, qp, bounds):
    """Where no bound is active the QP law's input equals the first move of
    the finite-horizon LQ problem (backward Riccati recursion) and the
    central gain of the game Riccati equation (scipy's DARE)."""
    F_sc = lmi.F_inf                 # mpc.central_gain: scipy's solve_discrete_are
    for N in (1, 40, sum(mq.DEFAULT_BLOCKS)):
        K = mq.finite_horizon_gain(lmi, N)
        np.testing.assert_allclose(K, F_sc, rtol=0, atol=1e-7 * np.abs(F_sc).max())
    law = mq.QPMPC(qp, "daqp")
    x = mpc.representative_state(lmi.plant) * 1e-3        # small: nothing binds
    assert np.all(np.abs(lmi.F_inf @ x) < 0.5 * bounds.u_max)
    u = law(x)
    K = mq.finite_horizon_gain(lmi, sum(qp.blocks))
    np.testing.assert_allclose(u, K @ x, rtol=1e-7, atol=1e-9 * np.abs(K @ x).max())
    assert law.failures == 0 and law.demanded_over == 0


def test_qp_solutions_agree_with_clarabel(lmi, qp, rough_states):
    """DAQP's solution of the condensed QP equals Clarabel's (through cvxpy)
    at states where bounds bind."""
    import cvxpy as cp
    law = mq.QPMPC(qp, "daqp")
    v = cp.Variable(qp.n_var)
    lo, up = cp.Parameter(qp.A.shape[0]), cp.Parameter(qp.A.shape[0])
    finite_lo, finite_up = qp.lower > -1e19, qp.upper < 1e19
    cons = [qp.A[finite_lo] @ v >= lo[finite_lo], qp.A[finite_up] @ v <= up[finite_up]]
    prob = cp.Problem(cp.Minimize(0.5 * cp.quad_form(v, cp.psd_wrap(qp.H)) + qp.f @ v), cons)
    X = rough_states
    ks = np.linspace(200, X.shape[0] - 1, 6).astype(int)
    binding = 0
    for k in ks:
        x = X[k]
        l_, u_ = qp.bounds_at(x)
        lo.value, up.value = np.where(finite_lo, l_, 0.0), np.where(finite_up, u_, 0.0)
        prob.solve(solver=cp.CLARABEL)
        assert prob.status == "optimal"
        law.reset()
        u = law(x)
        u_ref = qp.F @ x + v.value[:lmi.nu] * qp.u_scale
        np.testing.assert_allclose(u, u_ref, rtol=0, atol=1e-4 * bounds_scale(qp))
        binding += bool(np.any(np.abs(qp.F @ x) > qp.u_scale))
    assert binding >= 3          # the states tested make the bounds bind


def bounds_scale(qp):
    return float(np.max(qp.u_scale))


def test_preview_recovers_the_rear_track(lmi, bounds, p):
    """The rear velocities the preview returns are the ones the simulation
    applies over the horizon (after the first delay, before which the law
    has seen nothing)."""
    d = round(p.delay / lmi.Ts)
    law = mq.qp_mpc(lmi, bounds, preview_delay=d)
    N = sum(law.qp.blocks)
    rough = cmp.rough_track(p)
    t, wf, wr, _ = random_track(rough, 0.6, lmi.Ts, 1)
    x = np.zeros(lmi.n)
    checked = 0
    for k in range(t.size):
        u = law(x)
        if k >= d and k + N <= t.size and k % 50 == 0:
            win = law.preview.window()    # the preview has advanced: w_r(k+1 .. k+N)
            np.testing.assert_allclose(win, wr[k + 1:k + 1 + N], rtol=0,
                                       atol=1e-8 * np.abs(wr).max())
            checked += 1
        x = lmi.A @ x + lmi.B2 @ u + lmi.B1 @ np.array([wf[k], wr[k]])
    assert checked >= 3
    with pytest.raises(ValueError):
        mq.RearPreview(lmi, 0, N)


def test_qp_law_keeps_the_bounds_where_clipping_does_not(lmi, bounds, p):
    """On the rough record the clipped unconstrained law passes the
    deflection bound; the QP law with preview does not, asks for no input
    beyond a bound, and keeps most of clipping's ride improvement. Counted
    on the simulated record."""
    d = round(p.delay / lmi.Ts)
    laws = [cmp.PassiveLaw(lmi.nu), mc.ClippedLaw(lmi.F_inf, bounds),
            mq.qp_mpc(lmi, bounds, preview_delay=d)]
    df, recs = cmp.compare(laws, lmi, cmp.rough_track(p), 10.0, cmp.ROUGH_SEED, bounds)
    clip, qp = df.loc["clipping the unconstrained law"], df.iloc[2]
    assert clip["exceedances"] > 0 and clip["demanded_over"] > 0
    assert qp["exceedances"] == 0
    assert qp["demanded_over"] == 0 and qp["clipped"] == 0
    assert qp["share_of_clipping"] >= 90
    # applied inputs within the bounds, measured on the record
    rec = recs[df.index[2]]
    U = np.vstack([rec.signals[s] for s in rec.inputs]).T
    assert np.all(np.abs(U) <= bounds.u_max * (1 + 1e-9))
    # and it differs from clipping: the constraints shaped its inputs
    assert qp["peak_defl"] < clip["peak_defl"]


def test_summary_counts_and_comfort_on_a_made_up_record(bounds):
    """summarise counts what is in the record; wb_rms matches the weighting's
    magnitude on a sine."""
    from railvib import comfort
    Ts, n = 1e-3, 20000
    t = np.arange(n) * Ts
    f0, amp = 4.0, 0.5
    acc = amp * np.sin(2 * np.pi * f0 * t)
    defl = np.zeros(n)
    defl[[100, 101, 5000]] = 2 * bounds.y_max[0]
    u = np.zeros((n, 5))
    demand = u.copy()
    demand[[7, 8, 9], 0] = 2 * bounds.u_max[0]
    u[[7, 8, 9], 0] = bounds.u_max[0]
    sig = {"acc_C": acc, "acc_L": acc, "acc_R": acc, "defl_L": defl, "defl_R": -defl}
    inputs = bounds.inputs
    sig.update({nm: u[:, i] for i, nm in enumerate(inputs)})
    rec = cmp.LawRecord("made up", t, sig, demand, np.full(n, 1e-5), np.full(n, 1e-5),
                        bounds.u_max, inputs)
    row = cmp.summarise(rec, bounds)
    assert row["exceedances"] == 3 and row["demanded_over"] == 3 and row["clipped"] == 3
    assert row["peak_defl"] == pytest.approx(2e3 * bounds.y_max[0])
    expect = amp / np.sqrt(2) * float(comfort.weighting_magnitude(f0))
    settled = cmp.wb_rms(acc, Ts)            # from rest: a short transient
    assert settled == pytest.approx(expect, rel=2e-2)


def test_target_needs_all_four_criteria():
    """meets_target: a row fails on any one of step time, share, exceedances
    and demanded inputs, at the limits the target states; without timing,
    the slow row passes."""
    import pandas as pd
    ms = 1e3 * cmp.REAL_TIME_STEP
    good = {"step_p99_ms": ms, "share_of_clipping": cmp.TARGET_SHARE,
            "exceedances": 0, "demanded_over": 0}
    rows = {"good": good,
            "slow": {**good, "step_p99_ms": 1.01 * ms},
            "weak": {**good, "share_of_clipping": cmp.TARGET_SHARE - 0.1},
            "passes": {**good, "exceedances": 1},
            "asks": {**good, "demanded_over": 1}}
    df = pd.DataFrame.from_dict(rows, orient="index")
    assert cmp.meets_target(df).to_dict() == {"good": True, "slow": False, "weak": False,
                                              "passes": False, "asks": False}
    assert cmp.meets_target(df, timing=False).to_dict() == {
        "good": True, "slow": True, "weak": False, "passes": False, "asks": False}


def test_bad_arguments(lmi, bounds, qp):
    with pytest.raises(ValueError):
        mq.condense(lmi, bounds, blocks=(2, 4))
    with pytest.raises(ValueError):
        mq.condense(lmi, bounds, margin=1.0)
    with pytest.raises(ValueError):
        mq.condense(lmi, bounds, points=(0, 5))
    with pytest.raises(ValueError):
        mq.QPMPC(qp, "cplex")
    with pytest.raises(ValueError):
        cmp.simulate_law(cmp.PassiveLaw(lmi.nu), lmi, None, -1.0)
    assert qp.n_simple == lmi.nu + len(bounds.outputs)
    assert qp.W_rear.shape == (qp.A.shape[0], sum(qp.blocks))


def test_qp_law_as_a_design(p, cal):
    """The QP law is a sampled Design: its law is the QP, its gain the law's
    linearisation F_inf, which the one loop builder closes."""
    from railvib.controllers import mpc, mpc_constrained as mc, mpc_qp
    from railvib.controllers.design import close, is_stable
    sysd = mpc.discrete_model(p, cal.piezo(), cal.configuration(3), mpc.TS, True, 2)
    lmi = mpc.MixedLMI(sysd)
    d = mpc_qp.qp_design(lmi, mc.constraint_bounds(lmi))
    assert isinstance(d.law, mpc_qp.QPMPC) and d.sample_time == mpc.TS
    np.testing.assert_array_equal(d.gain, lmi.F_inf)
    x = 1e-8 * np.ones(lmi.n)               # far inside every bound
    np.testing.assert_allclose(d.law(x), lmi.F_inf @ x, rtol=1e-6, atol=1e-9)
    assert is_stable(close(sysd, d))
