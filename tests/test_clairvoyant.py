"""The physical limit (railvib.controllers.clairvoyant), information classes
(railvib.controllers.sampled) and the planning QP law (railvib.controllers.mpc_qp).

The clairvoyant LP is checked by routes that do not share its code: its
inputs replayed through the one sampled simulator, a second solver (HiGHS
against Clarabel), and the bound it must be on the same record for every law
there is (passive, clipping, the QP laws of every information class). The
information classes are checked by laws that try to read what their class
does not give them. The planning law's recursive preview is checked against
the direct product of its rows with the known track. Short records: no
timing is asserted (benchmarks/bench_mpc.py)."""

import numpy as np
import pytest

from railvib.controllers import clairvoyant as cv
from railvib.controllers import mpc
from railvib.controllers import mpc_compare as cmp
from railvib.controllers import mpc_constrained as mc
from railvib.controllers import mpc_qp as mq
from railvib.controllers import sampled
from railvib.track import random_track

SEED = 7              # a record of the rough roughness where the bound binds early
DURATION = 1.0


@pytest.fixture(scope="module")
def rough(p):
    return cmp.rough_track(p)


@pytest.fixture(scope="module")
def limit(lmi, bounds, rough):
    return cv.limit(lmi, bounds, rough, DURATION, SEED)


def peak_of(rec, bounds):
    return float(np.max(np.abs(np.vstack([rec.signals[o] for o in bounds.outputs]))))


def test_the_clairvoyant_inputs_reproduce_their_peak_forward(limit, lmi, bounds, rough):
    """The LP's peak equals the peak of its inputs replayed through the
    simulator (a route that shares only the record with the LP), and the
    inputs keep their bounds."""
    assert limit.lp_peak == pytest.approx(limit.peak, rel=0, abs=cv.FORWARD_RTOL * 36e-3)
    rec = sampled.simulate(cv.ReplayLaw(limit.inputs), lmi, rough, DURATION, SEED)
    assert peak_of(rec, bounds) == pytest.approx(limit.lp_peak, rel=1e-6)
    U = np.vstack([rec.signals[s] for s in rec.inputs]).T
    assert np.all(np.abs(U) <= bounds.u_max * (1 + 1e-9))
    assert limit.kept == (limit.peak <= bounds.y_max.max())
    assert limit.inputs.shape == (round(DURATION / lmi.Ts), lmi.nu)


def test_clarabel_and_highs_agree(lmi, bounds, rough, limit):
    """The same LP by HiGHS's interior point (scipy) gives the same peak."""
    other = cv.limit(lmi, bounds, rough, DURATION, SEED, solver="highs")
    assert other.peak == pytest.approx(limit.peak, rel=1e-6)


def test_the_limit_is_below_every_law(limit, lmi, bounds, rough, p):
    """On the same record no law of any information class has a smaller peak
    than the clairvoyant one (it is a bound), and a law that keeps less
    information does not beat it either."""
    d = round(p.delay / lmi.Ts)
    laws = [cmp.PassiveLaw(lmi.nu), mc.ClippedLaw(lmi.F_inf, bounds),
            mq.qp_mpc(lmi, bounds), mq.qp_mpc(lmi, bounds, preview_delay=d),
            mq.plan_mpc(lmi, bounds),
            mq.plan_mpc(lmi, bounds, sampled.Information.wheelbase(d)),
            mq.plan_mpc(lmi, bounds, sampled.Information.lookahead(mq.PLAN_LOOKAHEAD_M, p,
                                                                   lmi.Ts))]
    for law in laws:
        rec = cmp.simulate_law(law, lmi, rough, DURATION, SEED, bounds.u_max)
        assert peak_of(rec, bounds) >= limit.peak * (1 - 1e-9), law.name


def test_fewer_inputs_cannot_lower_the_limit(limit, lmi, bounds, rough):
    """The suspension forces alone (piezo stacks idle) reach no lower peak."""
    forces = cv.limit(lmi, bounds, rough, DURATION, SEED, inputs=("u_L", "u_R"))
    assert forces.peak >= limit.peak * (1 - 1e-7)
    assert np.all(forces.inputs[:, 2:] == 0)
    with pytest.raises(ValueError, match="unknown inputs"):
        cv.limit(lmi, bounds, rough, DURATION, SEED, inputs=("u_X",))


def test_exceedance_objective_where_the_bound_cannot_be_kept(lmi, bounds, rough, limit):
    """With a bound below the least peak, the least total excess is positive,
    the record is not kept, and the least peak is above the bound; with the
    real bound (kept on this record) the excess is zero."""
    tight = mc.constraint_bounds(lmi, deflection=0.5 * limit.peak)
    ex = cv.limit(lmi, tight, rough, DURATION, SEED, objective="exceedance")
    assert ex.excess > 0 and not ex.kept and ex.exceedances > 0
    assert ex.peak >= limit.peak * (1 - 1e-7)       # the least peak is the peak LP's
    ok = cv.limit(lmi, bounds, rough, DURATION, SEED, objective="exceedance")
    assert limit.kept and ok.kept and ok.excess == pytest.approx(0.0, abs=1e-9)
    with pytest.raises(ValueError):
        cv.limit(lmi, bounds, rough, DURATION, SEED, objective="rms")


def test_clairvoyant_ride_is_a_bound_for_laws_that_keep_the_bounds(lmi, bounds, rough, p):
    """The least RMS centre acceleration within the bounds (a QP, checked
    forward) is no more than that of a law keeping the bounds on the record."""
    ride = cv.ride_limit(lmi, bounds, rough, DURATION, SEED)
    assert ride.feasible and ride.peak <= bounds.y_max.max() * (1 + 1e-6)
    law = mq.plan_mpc(lmi, bounds, sampled.Information.lookahead(mq.PLAN_LOOKAHEAD_M, p,
                                                                 lmi.Ts))
    rec = cmp.simulate_law(law, lmi, rough, DURATION, SEED, bounds.u_max)
    assert peak_of(rec, bounds) <= bounds.y_max.max()
    rms = float(np.sqrt(np.mean(rec.signals["acc_C"] ** 2)))
    assert ride.rms <= rms * (1 + 1e-6)
    tight = mc.constraint_bounds(lmi, deflection=1e-4)
    assert not cv.ride_limit(lmi, tight, rough, 0.3, SEED).feasible


# ---------------------------------------------------------------- information


class _Reader:
    """A law that reads ``ahead`` samples of the front track at every sample
    through whatever view it is given, and records what it saw."""

    def __init__(self, information, ahead):
        self.information, self.ahead = information, ahead
        self.seen, self.calls = [], 0

    def reset(self):
        self.seen, self.calls = [], 0

    def see(self, view):
        self.seen.append(view.front(self.ahead).copy())

    def __call__(self, x):
        self.calls += 1
        return np.zeros(5)


def test_a_causal_law_is_given_no_view_of_the_record(lmi, rough):
    """A law of the sensors or wheelbase class never gets the record, even if
    it has a ``see`` method; a law declaring nothing is sensors only."""
    for info in (sampled.Information.sensors(), sampled.Information.wheelbase(345), None):
        law = _Reader(info, 1)
        sampled.simulate(law, lmi, rough, 0.05, SEED)
        assert law.calls == 50 and law.seen == []
        assert sampled.information_of(law).kind in ("sensors", "wheelbase")


def test_a_lookahead_law_sees_its_window_and_no_further(lmi, rough, p):
    """A look-ahead law reads exactly the record's next samples; asking for one
    sample more than its class allows raises InformationError."""
    info = sampled.Information.lookahead(5 * p.speed * lmi.Ts, p, lmi.Ts)   # 5 samples
    assert info.front == 5 and info.rear == 5 + round(p.delay / lmi.Ts)
    law = _Reader(info, 5)
    sampled.simulate(law, lmi, rough, 0.05, SEED)
    _, wf, _, _ = random_track(rough, 1.0, lmi.Ts, SEED)
    assert len(law.seen) == 50
    for k, w in enumerate(law.seen):
        np.testing.assert_array_equal(w, wf[k:k + 5])
    with pytest.raises(sampled.InformationError, match="allows 5"):
        sampled.simulate(_Reader(info, 6), lmi, rough, 0.05, SEED)
    view = sampled.TrackView(wf, wf, info)
    with pytest.raises(sampled.InformationError):
        view.rear(info.rear + 1)


def test_the_lookahead_record_extends_the_same_record(rough, lmi):
    """The simulator draws a look-ahead law's record longer; its first samples
    are those of the record every other law runs on."""
    short = random_track(rough, 1.0, lmi.Ts, SEED)
    long = random_track(rough, 1.5, lmi.Ts, SEED)
    for a, b in zip(short[1:3], long[1:3]):
        np.testing.assert_array_equal(a, b[:a.size])


# ------------------------------------------------------------ the planning law


@pytest.mark.parametrize("kind", ["lookahead", "wheelbase"])
def test_recursive_preview_equals_the_direct_product(lmi, bounds, rough, p, kind):
    """The planning law's O(n^2) preview recursion gives the rows' offsets of
    the direct product of the rows with the known windows (``W_front``,
    ``W_rear``), along a simulated record."""
    d = round(p.delay / lmi.Ts)
    info = (sampled.Information.lookahead(mq.PLAN_LOOKAHEAD_M, p, lmi.Ts)
            if kind == "lookahead" else sampled.Information.wheelbase(d))
    law = mq.plan_mpc(lmi, bounds, info)
    qp, recursive = law.qp, law._offsets
    errors = []

    def checked(x):
        g = recursive(x)
        wf, wr = law.preview.windows()
        direct = qp.G @ x + qp.W_front[:, :wf.size] @ wf + qp.W_rear[:, :wr.size] @ wr
        errors.append(np.max(np.abs(g - direct)) / max(np.max(np.abs(direct)), 1e-300))
        return g

    law._offsets = checked
    cmp.simulate_law(law, lmi, rough, 0.6, SEED, bounds.u_max)
    assert len(errors) == 600 and max(errors) < 1e-9


def test_plan_law_is_the_unconstrained_law_where_no_bound_is_near(lmi, bounds):
    """Far inside every bound the planning law's input is F_inf x, and its
    plan keeps the force bounds."""
    law = mq.plan_mpc(lmi, bounds)
    x = mpc.representative_state(lmi.plant) * 1e-4
    u = law(x)
    np.testing.assert_allclose(u, lmi.F_inf @ x, rtol=1e-6, atol=1e-9 * np.abs(lmi.F_inf @ x).max())
    assert law.failures == 0 and law.information.kind == "sensors"
    planned = law._planned()
    assert planned is not None and np.all(np.abs(planned) <= bounds.u_max)
    assert np.all(planned[2:] == 0)                      # piezo stacks idle in the plan
    with pytest.raises(ValueError):
        mq.plan_mpc(lmi, bounds, solver="osqp")


def test_plan_law_with_lookahead_keeps_the_bound_where_the_rear_preview_does_not(
        lmi, bounds, rough, p):
    """On the rough record of seed 7 the rear-preview QP law passes the bound;
    the planning law with a track database keeps it, with most of clipping's
    ride improvement, and the limit keeps it too (counted on the records)."""
    d = round(p.delay / lmi.Ts)
    laws = [cmp.PassiveLaw(lmi.nu), mc.ClippedLaw(lmi.F_inf, bounds),
            mq.qp_mpc(lmi, bounds, preview_delay=d),
            mq.plan_mpc(lmi, bounds, sampled.Information.lookahead(mq.PLAN_LOOKAHEAD_M, p,
                                                                   lmi.Ts))]
    df, _ = cmp.compare(laws, lmi, rough, 10.0, SEED, bounds)
    old, new = df.iloc[2], df.iloc[3]
    assert old["exceedances"] > 0
    assert new["exceedances"] == 0 and new["share_of_clipping"] >= 90
    assert new["demanded_over"] == 0


def test_laws_beside_the_limit_and_their_summary(lmi, bounds, rough, p):
    """against_limit puts the record's limit beside every law (each with its
    class), and set_summary counts kept records against the limit's, on
    records short enough that the bound is kept, and on a bound below the
    limit, where neither keeps it."""
    laws = [cmp.PassiveLaw(lmi.nu), mc.ClippedLaw(lmi.F_inf, bounds), mq.plan_mpc(lmi, bounds)]
    rows = []
    for seed in (0, 1):
        df, _, lims = cmp.against_limit(laws, lmi, rough, 0.3, seed, bounds)
        np.testing.assert_allclose(df["limit_peak"], 1e3 * lims["limit"].peak, rtol=1e-12)
        assert np.all(df["peak_defl"] >= df["limit_peak"] * (1 - 1e-9))
        assert set(df["information"]) == {"sensors only"}
        rows.append(df)
    sm = cmp.set_summary(rows, laws[2].name)
    assert sm["n"] == 2 and sm["kept"] == sm["limit_kept"] == sm["kept_where_limit"] == 2
    low = mc.constraint_bounds(lmi, deflection=1e-4)
    df, _, _ = cmp.against_limit(laws[:2], lmi, rough, 0.3, 0, low)
    sm = cmp.set_summary([df], laws[1].name)
    assert sm["kept"] == sm["limit_kept"] == 0
    q = cmp.record_vehicle(p, 3.0, cmp.LOADED_BODY_MASS)
    assert q.body_mass == cmp.LOADED_BODY_MASS and q.track_roughness == 3.0 * p.track_roughness
    assert q.body_pitch_inertia / q.body_mass == pytest.approx(p.body_pitch_inertia / p.body_mass)
