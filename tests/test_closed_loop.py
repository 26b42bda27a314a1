"""Closing the chapter-6 controllers, with ideal and hydraulic actuators."""

import numpy as np
import pytest
import control

from railvib import assess
from railvib.controllers import loops
from railvib.controllers.lqg import lqg
from railvib.model import vehicle
from railvib.thesis.ch6 import PUBLISHED, compute
from railvib.controllers.skyhook import skyhook


@pytest.fixture(scope="module")
def k_sky(p):
    return skyhook(p, 12e4, 4.0)


@pytest.fixture(scope="module")
def real_sky(p, k_sky):
    return loops.suspension_loop(vehicle(p, flexible=True), k_sky, "hydraulic")


def test_deflection_rates_are_derivatives(flexible):
    g = loops.with_deflection_rates(flexible)
    assert g.output_labels[-2:] == ["defl_rate_L", "defl_rate_R"]
    for f in (0.7, 8.45, 30.0):
        s = 2j * np.pi * f
        H = g(s)
        lab = list(g.output_labels)
        for side in "LR":
            np.testing.assert_allclose(H[lab.index(f"defl_rate_{side}")],
                                       s * H[lab.index(f"defl_{side}")], rtol=1e-9)


def test_hydraulic_loop_signals_and_stability(real_sky):
    assert real_sky.input_labels == ["w_front", "w_rear"]
    assert real_sky.output_labels == loops.LOOP_OUTPUTS + [
        "u_L_demand", "u_R_demand", "defl_rate_L", "defl_rate_R"]
    assert any(s.startswith("actuator_L.") for s in real_sky.state_labels)
    assert any(s.startswith("K_sky.") for s in real_sky.state_labels)
    assert loops.is_stable(real_sky)
    assert np.all(real_sky.D == 0)


def test_balanced_covariance_agrees_with_frequency_domain(p, real_sky):
    # The hydraulic loop spans poles from -0.1 to -3e6 rad/s; after balancing
    # the Lyapunov route must agree with the PSD integral.
    cov = assess.rms(real_sky, p, loops.LOOP_OUTPUTS)
    freq = assess.rms_frequency(real_sky, p, loops.LOOP_OUTPUTS, f_max=500.0,
                                n_points=200_001)
    for name in loops.LOOP_OUTPUTS:
        assert cov[name] == pytest.approx(freq[name], rel=5e-3), name


def test_balance_keeps_the_transfer_function(real_sky):
    # (control's own evaluation sys(s) is itself inaccurate on the unbalanced
    # loop, so compare through assess's eigen-decomposition route)
    b = assess.balance(real_sky)
    f = np.array([0.5, 4.0, 12.0])
    inputs = ["w_front", "w_rear"]
    np.testing.assert_allclose(assess.frequency_response(b, f, inputs),
                               assess.frequency_response(real_sky, f, inputs), rtol=1e-6)
    assert b.state_labels == real_sky.state_labels
    # the vehicle is symmetric front/rear: acc_L from the front input equals
    # acc_R from the rear input
    H = assess.frequency_response(b, f, inputs, ["acc_L", "acc_R"])
    np.testing.assert_allclose(H[0, 0], H[1, 1], rtol=1e-6)


def test_every_hydraulic_loop_is_stable(p, k_sky):
    G = vehicle(p, flexible=True)
    for k in (k_sky, lqg(p)):
        for coupling in (True, False):
            loop = loops.suspension_loop(G, k, "hydraulic", velocity_coupling=coupling)
            assert loops.is_stable(loop)


def test_force_ratio_is_unity_at_low_frequency(p, k_sky):
    f = np.array([0.2, 1.0, 2.0, 10.0])
    r = loops.force_ratio(p, k_sky, f)
    for side in ("u_L", "u_R"):
        assert r[side].shape == f.shape
        np.testing.assert_allclose(r[side][:3], 1.0, atol=0.03)
        assert r[side][3] > 1.2        # the real force exceeds the ideal one


@pytest.mark.parametrize("table", ["Table 6.4", "Table 6.5"])
def test_ideal_rows_repeat_the_earlier_tables(p, printed, table):
    rows = [printed.judge(e, compute(p, e.quantity)) for e in PUBLISHED
            if e.table == table and e.row == "with ideal act."]
    assert len(rows) == 7
    assert all(r["status"] == "ok" for r in rows), rows


@pytest.mark.parametrize("table", ["Table 6.4", "Table 6.5"])
def test_real_actuator_leaves_the_deflections(p, printed, table):
    # The hydraulic actuator barely changes the suspension deflections, as
    # printed (the accelerations are reported misses, see railvib.thesis.ch6).
    rows = [printed.judge(e, compute(p, e.quantity)) for e in PUBLISHED
            if e.table == table and e.row == "with real act." and e.unit == "mm"]
    assert len(rows) == 2 and all(r["status"] == "ok" for r in rows), rows


def test_bad_controllers_are_refused(p, flexible):
    proper = control.ss([], [], [], np.ones((2, 2)), inputs=["acc_L", "acc_R"],
                        outputs=["u_L", "u_R"], name="static")
    with pytest.raises(ValueError, match="strictly proper"):
        loops.suspension_loop(flexible, proper)
    wrong = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]], inputs=["gyro"],
                       outputs=["u_L"], name="wrong")
    with pytest.raises(KeyError):
        loops.suspension_loop(flexible, wrong)
    with pytest.raises(ValueError):
        loops.suspension_loop(flexible, skyhook(p, 6e4, 2.0), actuator="magic")
