"""Constrained MPC (railvib.controllers.mpc_constrained): bounds (8.44)-(8.45)
as LMIs, the off-line nested ellipsoids of Wan & Kothare (2003), checked by
eigenvalues and by sampling, independently of the solver.

Seven LMI solves (the two off-line ellipsoids, two of the online law, and
three in the two tests marked slow)."""

import dataclasses

import numpy as np
import pytest

from railvib.controllers import mpc
from railvib.controllers import mpc_constrained as mc

#: Scales of the off-line states x_i = s_i d (d'P_inf d = 1); the bounds become
#: active from s ~ 2 (force) and gamma must be relaxed from s ~ 20; the outer
#: ellipsoid holds most states of the 4x-rough track.
SCALES = (8.0, 160.0)
TOL = 1e-5


@pytest.fixture(scope="module")
def clmi(lmi, bounds):
    return mc.ConstrainedLMI(lmi, bounds)


@pytest.fixture(scope="module")
def direction(lmi, p):
    return mc.default_direction(lmi, p)


@pytest.fixture(scope="module")
def offline(clmi, direction):
    return mc.offline_ellipsoids(clmi, direction, SCALES)


@pytest.fixture(scope="module")
def rough_run(offline, lmi, p):
    p4 = dataclasses.replace(p, track_roughness=4 * p.track_roughness)
    return mc.simulate_constrained(offline, lmi, p4, 2.0, seed=0)


def test_bounds_and_bad_input(lmi, bounds, clmi):
    assert bounds.inputs == ("u_L", "u_R", "V_1", "V_2", "V_3")
    np.testing.assert_array_equal(bounds.u_max, [4e3, 4e3, 1e3, 1e3, 1e3])
    assert bounds.outputs == ("defl_L", "defl_R")
    np.testing.assert_array_equal(bounds.y_max, [mc.DEFLECTION_MAX] * 2)
    # the per-sample working space: three times section 6.2.2's 12 mm read as an RMS limit
    assert mc.DEFLECTION_MAX == pytest.approx(3 * 0.012)
    with pytest.raises(ValueError):
        mc.constraint_bounds(lmi, force=-1.0)
    with pytest.raises(ValueError):
        mc.constraint_bounds(lmi, voltage=float("inf"))
    bad = dataclasses.replace(bounds, u_max=bounds.u_max[:2])
    with pytest.raises(ValueError):
        mc.ConstrainedLMI(lmi, bad)
    with pytest.raises(ValueError):
        mc.ConstrainedLMI(lmi, dataclasses.replace(bounds, outputs=("nope", "defl_R")))
    with pytest.raises(ValueError):
        clmi.solve(np.ones(3))
    with pytest.raises(ValueError):
        clmi.solve(np.full(clmi.n, np.nan))
    with pytest.raises(ValueError):
        clmi.solve(np.ones(clmi.n), Q_outer=np.eye(clmi.n))   # not a nested problem
    with pytest.raises(ValueError):
        mc.offline_ellipsoids(clmi, np.zeros(clmi.n), SCALES)
    with pytest.raises(ValueError):
        mc.offline_ellipsoids(clmi, np.ones(clmi.n), (1.0, -2.0))


def test_offline_ellipsoids_are_nested(offline, clmi):
    assert len(offline) == len(SCALES)
    Ti = clmi._Ti          # congruence to the well-conditioned coordinates
    for outer, inner in zip(offline.steps[:-1], offline.steps[1:]):
        D = Ti @ (outer.Q - inner.Q) @ Ti.T
        scale = np.linalg.norm(Ti @ outer.Q @ Ti.T, 2)
        assert np.linalg.eigvalsh(0.5 * (D + D.T)).min() >= -1e-7 * scale
        # and the inner point lies in the outer ellipsoid
        assert inner.x0 @ np.linalg.solve(outer.Q, inner.x0) <= 1 + TOL
    # levels x'Q_i^-1 x are non-decreasing for any state
    rng = np.random.default_rng(1)
    for _ in range(20):
        x = offline.steps[0].x0 * rng.uniform(0.01, 2) + rng.normal(size=clmi.n) * 1e-3
        q = offline.levels(x)
        assert np.all(np.diff(q) >= -1e-9 * q.max())


def test_each_gain_keeps_its_ellipsoid_invariant_and_the_bounds(offline, clmi, bounds):
    rng = np.random.default_rng(0)
    A, B2 = clmi.plant.A, clmi.plant.B2
    for st in offline.steps:
        F, Q = st.F, st.Q
        # bounds on the whole ellipsoid: max |F_j x| = sqrt(F_j Q F_j')
        assert np.all(np.einsum("ij,jk,ik->i", F, Q, F) <= bounds.u_max ** 2 * (1 + TOL))
        assert st.x0 @ np.linalg.solve(Q, st.x0) <= 1 + TOL
        assert np.abs(np.linalg.eigvals(A + B2 @ F)).max() < 1
        assert clmi.decrease(F, Q) < 0
        v = clmi.verify(st)
        assert v["ok"] and v["lmi_850"] < 0, v
        # sampled points of the boundary (in the P_inf-congruent coordinates x = T xs,
        # for conditioning): inputs in bounds and the next state inside
        T, Ti = clmi._T, clmi._Ti
        Qs = Ti @ Q @ Ti.T
        L = np.linalg.cholesky(0.5 * (Qs + Qs.T))
        Z = rng.normal(size=(clmi.n, 2000))
        Xs = L @ (Z / np.linalg.norm(Z, axis=0))
        assert np.all(np.abs(F @ T @ Xs) <= bounds.u_max[:, None] * (1 + TOL))
        Xn = Ti @ (A + B2 @ F) @ T @ Xs
        Wn = np.linalg.solve(L, Xn)
        assert np.all(np.einsum("ij,ij->j", Wn, Wn) < 1)


def test_gain_changes_with_the_size_of_the_state(offline):
    inner, outer = offline.steps[-1], offline.steps[0]
    assert np.linalg.norm(outer.F - inner.F) > 0.1 * np.linalg.norm(inner.F)
    # the outer ellipsoid needed a relaxed H-infinity level, the inner one did not
    assert outer.gamma2 > 1.5 * mpc.GAMMA2
    assert inner.gamma2 == pytest.approx(mpc.GAMMA2, rel=1e-6)
    assert "u_R" in outer.active() and "gamma" not in inner.active()


def test_offline_law_keeps_its_input_bounds_as_built(rough_run, offline, bounds):
    """An implementation check, not a result: inside an ellipsoid its gain
    keeps the input bounds (Cauchy-Schwarz), outside E_1 the radial
    projection keeps them; the demand recorded outside E_1 is the unprojected
    F_1 x, so a count of demanded inputs beyond a bound can be non-zero."""
    X = rough_run.states
    inside = np.array([offline.index(x) >= 0 for x in X])
    assert inside.sum() > 0.5 * X.shape[0]
    U = np.array([offline.step(x) for x in X[inside]])
    assert np.all(np.abs(U) <= bounds.u_max * (1 + 1e-9))
    v = mc.violations(rough_run, bounds)
    assert all(v[s] == 0 for s in bounds.inputs), v
    # the plain look-up is the gain of the smallest ellipsoid containing x
    plain = offline.with_interpolation(False)
    x = X[np.argmax(inside)]
    i = plain.index(x)
    np.testing.assert_allclose(plain.step(x), plain.F[i] @ x)
    # outside E_1: applied = demand / sqrt(level), demand = F_1 x
    x_out = 3.0 * offline.steps[0].x0
    assert offline.index(x_out) == -1
    u = offline.step(x_out)
    np.testing.assert_allclose(offline.demand, offline.F[0] @ x_out)
    np.testing.assert_allclose(u, offline.demand / np.sqrt(offline.levels(x_out)[0]))


def test_online_law_holds_its_gain_and_clips_between_solves(clmi, lmi, bounds, p):
    """OnlineLMILaw solves at the first nonzero state and every ``every``
    samples; in between the held gain's demand is clipped (counted in the
    records as demanded inputs beyond a bound)."""
    law = mc.OnlineLMILaw(clmi, every=20)
    p4 = dataclasses.replace(p, track_roughness=4 * p.track_roughness)
    run = mc.simulate_constrained(law, lmi, p4, 0.03, seed=1)
    assert len(law.steps) == 2 and len(law.solve_seconds) == 2 and law.failures == 0
    X = run.states
    F_held = law.steps[-1].F
    x = X[-1]
    u = law(x)                                   # sample 30: no solve, held gain
    np.testing.assert_allclose(law.demand, F_held @ x)
    np.testing.assert_allclose(u, np.clip(F_held @ x, -bounds.u_max, bounds.u_max))
    assert "every 20" in law.name and law.sample_time == lmi.Ts
    with pytest.raises(ValueError):
        mc.OnlineLMILaw(clmi, every=0)


@pytest.mark.slow
def test_online_constrained_solve_satisfies_the_bounds(rough_run, clmi, bounds, lmi):
    X = rough_run.states
    x = X[np.argmax(np.abs(X @ lmi.F_inf.T).max(axis=1))]   # largest unconstrained demand
    assert np.abs(lmi.F_inf @ x).max() > 2 * bounds.u_max[0]
    st = clmi.solve(x)
    assert np.all(np.abs(st.F @ x) <= bounds.u_max * (1 + TOL))
    assert all(st.usage[s] <= 1 + TOL for s in bounds.inputs)
    assert st.active()                        # the bounds shape this gain
    assert clmi.verify(st)["ok"]
    table = mc.active_table([st])
    assert table.shape[0] == 1 and "usage_u_L" in table.columns


@pytest.mark.slow
def test_unconstrained_limit_reproduces_mixed_lmi(lmi, bounds, direction):
    huge = mc.Bounds(bounds.u_max * 100, bounds.outputs, bounds.y_max * 100, bounds.inputs)
    big = mc.ConstrainedLMI(lmi, huge)
    x = direction
    st, ref = big.solve(x), lmi.solve(x)
    assert max(st.usage.values()) < 0.05 and not st.active()
    assert st.gamma2 == pytest.approx(mpc.GAMMA2, rel=1e-6)
    assert st.alpha2 == pytest.approx(ref.alpha2, rel=1e-4)
    # the LMI's optimum is flat in F (mpc module doc): both gains near F_inf
    assert np.linalg.norm(st.F - ref.F) < 5e-2 * np.linalg.norm(ref.F)
    assert np.linalg.norm(st.F - lmi.F_inf) < 5e-2 * np.linalg.norm(lmi.F_inf)


def test_interpolated_law_keeps_the_bounds_by_convexity(offline, rough_run, bounds):
    """Wan & Kothare's interpolation u = (l F_i + (1-l) F_i+1) x with
    x'(l Q_i^-1 + (1-l) Q_i+1^-1) x = 1 keeps the input bounds whatever the
    invariance check says (the bound is jointly convex in (F, Q^-1));
    ``interpolate="always"`` uses it for every pair."""
    law = offline.with_interpolation("always")
    assert "interpolated always" in law.name
    X = rough_run.states
    ring = [x for x in X if 0 <= law.index(x) < len(law) - 1]
    assert len(ring) > 50
    U = np.array([law.step(x) for x in ring])
    assert np.all(np.abs(U) <= bounds.u_max * (1 + TOL))
    # it is a genuine interpolation: differs from the plain look-up somewhere
    plain = np.array([offline.F[offline.index(x)] @ x for x in ring])
    assert np.abs(U - plain).max() > 1e-3 * np.abs(plain).max()
    with pytest.raises(ValueError):
        offline.with_interpolation("sometimes")


def test_direction_from_states_is_normalised_and_checked(lmi, rough_run, direction):
    d = mc.default_direction(lmi, None, states=rough_run.states)
    assert d @ lmi.P_inf @ d == pytest.approx(1.0)
    assert direction @ lmi.P_inf @ direction == pytest.approx(1.0)
    with pytest.raises(ValueError):
        mc.default_direction(lmi, None, states=np.zeros((5, lmi.n)))
    with pytest.raises(ValueError):
        mc.default_direction(lmi, None, states=np.ones((5, 3)))
