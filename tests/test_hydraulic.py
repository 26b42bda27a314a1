"""Tests for railvib.actuators.hydraulic (thesis section 5.1, Table B.1).

Tolerances. The published gain margin, phase margin, closed-loop bandwidth
and the lag design frequency (printed entries of railvib.thesis.ch5) follow
entirely from printed data (Table B.1 and the constants of (5.14)); nothing
is fitted, so the scorecard gives them the "specified" band (its
allowed_deviation: 2 % or one unit of the last printed digit).
Checks that compare two numerical routes to the same quantity use tight
tolerances (1e-6 relative), since both should agree to solver precision.
"""

import dataclasses
import math

import control as ct
import numpy as np
import pytest

from railvib.actuators import hydraulic as hyd
from railvib.thesis import ch5, scorecard

#: Printed force-loop results of section 5.1.6, by what they are.
FORCE_LOOP = {e.quantity[1]: e for e in ch5.PUBLISHED if e.quantity[0] == "hydraulic"}


def _assert_reproduces(what, value):
    e = FORCE_LOOP[what]
    assert scorecard.stored_dependencies()[e.key] == {}       # nothing calibrated
    assert abs(value - e.thesis) <= scorecard.strict_allowance(e), \
        (e.key, value)


@pytest.fixture(scope="module")
def hp():
    return hyd.hydraulic_defaults()


@pytest.fixture(scope="module")
def cl(hp):
    return hyd.closed_loop_actuator(hp)


# --------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------


def test_defaults_are_table_b1(hp):
    expected = dict(
        spool_mass=0.075, spool_stiffness=185000.0, spool_damping=471.0,
        torque_motor_gain=142.0, supply_pressure=2e7,
        flow_gain_annulus=0.00935, flow_gain_bore=0.01218,
        pressure_flow_annulus=2.022e-12, pressure_flow_bore=-1.9232e-12,
        bulk_modulus=1.38e9, volume_annulus=5.063e-6, volume_bore=9.039e-6,
        area_annulus=2.25e-4, area_bore=4.02e-4, ram_damping=1.2e3,
    )
    assert {f.name for f in dataclasses.fields(hp)} == set(expected)
    for k, v in expected.items():
        assert getattr(hp, k) == v, k


def test_params_are_frozen(hp):
    with pytest.raises(dataclasses.FrozenInstanceError):
        hp.spool_mass = 1.0


@pytest.mark.parametrize(
    "field",
    ["spool_mass", "spool_stiffness", "torque_motor_gain", "supply_pressure",
     "flow_gain_annulus", "flow_gain_bore", "bulk_modulus", "volume_annulus",
     "volume_bore", "area_annulus", "area_bore"],
)
@pytest.mark.parametrize("bad", [0.0, -1.0])
def test_non_positive_values_raise(field, bad):
    with pytest.raises(ValueError, match=field):
        hyd.HydraulicParams(**{field: bad})


@pytest.mark.parametrize(
    "field,bad",
    [("spool_damping", -1.0), ("ram_damping", -1.0),
     ("pressure_flow_annulus", -2.022e-12),  # the (5.3) sign: unstable annulus
     ("pressure_flow_bore", 1.9232e-12),
     ("spool_mass", float("nan")), ("area_bore", float("inf")),
     ("bulk_modulus", "1.38e9"), ("ram_damping", True)],
)
def test_other_invalid_values_raise(field, bad):
    with pytest.raises(ValueError, match=field):
        hyd.HydraulicParams(**{field: bad})


def test_zero_dampings_are_allowed():
    hyd.HydraulicParams(spool_damping=0.0, ram_damping=0.0, pressure_flow_annulus=0.0,
                        pressure_flow_bore=0.0)


def test_wrong_param_type_raises():
    with pytest.raises(TypeError):
        hyd.actuator({"spool_mass": 1.0})


# --------------------------------------------------------------------------
# Plant, compensator, closed loop: structure and signal names
# --------------------------------------------------------------------------


def test_actuator_signals(hp):
    g = hyd.actuator(hp)
    assert isinstance(g, ct.StateSpace)
    assert g.input_labels == ["current", "ext_vel"]
    assert g.output_labels == ["force"]
    assert g.state_labels == list(hyd.ACTUATOR_STATES)
    assert (g.nstates, g.ninputs, g.noutputs) == (4, 2, 1)


def test_actuator_static_gains_match_hand_derivation(hp):
    # With s = 0: x_v = k_i i / k_s; p_a = -(k_q1 x_v - a_a v) / k_c1;
    # p_b = -(k_q2 x_v - a_b v) / k_c2; F = a_b p_b - a_a p_a - c_act v.
    g = hyd.actuator(hp)
    dc = np.asarray(ct.dcgain(g)).reshape(-1)
    xv = hp.torque_motor_gain / hp.spool_stiffness
    f_i = (hp.area_bore * hp.flow_gain_bore / -hp.pressure_flow_bore
           + hp.area_annulus * hp.flow_gain_annulus / hp.pressure_flow_annulus) * xv
    f_v = (-hp.area_bore**2 / -hp.pressure_flow_bore
           - hp.area_annulus**2 / hp.pressure_flow_annulus - hp.ram_damping)
    np.testing.assert_allclose(dc, [f_i, f_v], rtol=1e-9)
    assert f_i > 0 and f_v < 0  # positive current extends; extending meets resistance


def test_actuator_high_frequency_velocity_path_is_ram_damping(hp):
    g = hyd.actuator(hp)
    assert g.D[0, 1] == -hp.ram_damping and g.D[0, 0] == 0.0


def test_actuator_state_scaling_preserves_si_model(hp):
    # Rebuild the unscaled SI model and compare frequency responses.
    ms, ks, cs, ki = hp.spool_mass, hp.spool_stiffness, hp.spool_damping, hp.torque_motor_gain
    ga, gb = hp.bulk_modulus / hp.volume_annulus, hp.bulk_modulus / hp.volume_bore
    A = np.array([[0, 1, 0, 0], [-ks / ms, -cs / ms, 0, 0],
                  [-ga * hp.flow_gain_annulus, 0, -ga * hp.pressure_flow_annulus, 0],
                  [gb * hp.flow_gain_bore, 0, 0, gb * hp.pressure_flow_bore]])
    B = np.array([[0, 0], [ki / ms, 0], [0, ga * hp.area_annulus], [0, -gb * hp.area_bore]])
    C = np.array([[0, 0, -hp.area_annulus, hp.area_bore]])
    w = np.array([1.0, 1e2, 1e3, 1e4])
    g = hyd.actuator(hp)
    for j in range(2):
        ref = np.array([(C @ np.linalg.solve(1j * wk * np.eye(4) - A, B[:, j]))[0]
                        + (0.0 if j == 0 else -hp.ram_damping) for wk in w])
        got = np.asarray(g[0, j](1j * w)).reshape(-1)
        np.testing.assert_allclose(got, ref, rtol=1e-8)


def test_compensator_is_printed_5_14():
    h = hyd.compensator()
    assert h.input_labels == ["force_error"] and h.output_labels == ["current"]
    assert h.state_labels == ["lead", "lag"]
    s = 1j * np.array([0.1, 10.0, 1e3, 1e5, 1e7])
    T1, T2 = 3.3311e-7, 0.0089
    ref = (3282.1 * T1 * s + 1) / (T1 * s + 1) * (T2 * s + 1) / (T2 * 462.38 * s + 1)
    np.testing.assert_allclose(np.asarray(h(s)).reshape(-1), ref, rtol=1e-10)
    assert float(ct.dcgain(h)) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("kw", [dict(lead_ratio=0.0), dict(lag_time_constant=-1.0),
                                dict(gain=float("nan")), dict(lag_ratio="x")])
def test_compensator_invalid_raises(kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        hyd.compensator(**kw)


def test_closed_loop_signals(cl):
    assert isinstance(cl, ct.StateSpace)
    assert cl.input_labels == ["force_demand", "ext_vel"]
    assert cl.output_labels == ["force"]
    assert cl.nstates == 6
    assert "actuator_p_b_MPa" in cl.state_labels and "compensator_lead" in cl.state_labels


def test_closed_loop_optional_outputs(hp):
    sys = hyd.closed_loop_actuator(hp, outputs=("force", "current"))
    assert sys.output_labels == ["force", "current"]
    with pytest.raises(ValueError, match="outputs"):
        hyd.closed_loop_actuator(hp, outputs=("pressure",))


def test_closed_loop_is_stable(cl):
    assert np.all(np.linalg.eigvals(cl.A).real < 0.0)


def test_closed_loop_dc_gain_is_loop_gain_fraction(hp, cl):
    # No integrator in (5.14): static tracking is L0 / (1 + L0), not exactly 1.
    g = hyd.actuator(hp)
    g_dc = np.asarray(ct.dcgain(g)).reshape(-1)
    L0 = g_dc[0] * float(ct.dcgain(hyd.compensator()))
    dc = np.asarray(ct.dcgain(cl)).reshape(-1)
    assert dc[0] == pytest.approx(L0 / (1.0 + L0), rel=1e-9)
    assert abs(dc[0] - 1.0) < 1e-3
    # Static force per unit extension velocity is cut by the same factor.
    # (looser: this static gain is a small difference of large oil-column terms)
    assert dc[1] == pytest.approx(g_dc[1] / (1.0 + L0), rel=1e-6)


def test_closed_loop_matches_hand_feedback_formula(hp, cl):
    # T = GH / (1 + GH) evaluated block by block, independent of interconnect.
    g, h = hyd.actuator(hp), hyd.compensator()
    w = np.logspace(0, 5, 11)
    G = np.asarray(g[0, 0](1j * w)).reshape(-1)
    Gv = np.asarray(g[0, 1](1j * w)).reshape(-1)
    H = np.asarray(h(1j * w)).reshape(-1)
    np.testing.assert_allclose(np.asarray(cl[0, 0](1j * w)).reshape(-1), G * H / (1 + G * H),
                               rtol=1e-7)
    np.testing.assert_allclose(np.asarray(cl[0, 1](1j * w)).reshape(-1), Gv / (1 + G * H),
                               rtol=1e-7)


def test_closed_loop_connects_by_name_to_a_mass(cl):
    # Reuse as a chapter-6 building block: actuator pushing a 1 t mass off the ground.
    m = 1000.0
    mass = ct.ss([[0.0]], [[1.0 / m]], [[1.0]], [[0.0]], inputs=["force"],
                 outputs=["ext_vel"], states=["v"], name="mass")
    sys = ct.interconnect([cl, mass], inputs=["force_demand"], outputs=["force", "ext_vel"])
    assert sys.nstates == 7
    poles = np.linalg.eigvals(sys.A)
    assert np.sum(np.abs(poles) < 1e-6) <= 1  # rigid-body mode only
    assert np.all(poles.real < 1e-9)


# --------------------------------------------------------------------------
# Published numbers (figures 5.3, 5.5, 5.6)
# --------------------------------------------------------------------------


def test_uncompensated_force_loop_is_unstable(hp):
    r = hyd.uncompensated_loop(hp)
    assert np.all(r.plant_poles.real < 0.0)  # the actuator alone is stable ...
    assert r.unstable  # ... but unity force feedback without (5.14) is not
    assert np.max(r.unity_feedback_poles.real) > 1e3
    assert r.margins.gain_margin_db < 0.0 and r.margins.phase_margin_deg < 0.0
    # chamber poles -beta k_c / V with the Table B.1 signs
    expected = sorted([-hp.bulk_modulus * hp.pressure_flow_annulus / hp.volume_annulus,
                       hp.bulk_modulus * hp.pressure_flow_bore / hp.volume_bore])
    got = np.sort(r.plant_poles.real)
    for e in expected:
        assert np.min(np.abs(got - e)) < 1e-6 * abs(e)


def test_margins_match_thesis(hp):
    m = hyd.margins(hp)
    _assert_reproduces("gain_margin", m.gain_margin_db)
    _assert_reproduces("phase_margin", m.phase_margin_deg)
    # the lag section was designed at the printed frequency: the gain crossover
    _assert_reproduces("gain_crossover", m.gain_crossover_hz)


def test_margins_two_routes_agree(hp):
    a = hyd.margins(hp, method="control")
    b = hyd.margins(hp, method="search")
    for x, y in zip(a, b):
        assert x == pytest.approx(y, rel=1e-6)


def test_margins_search_evaluates_loop_at_crossovers(hp):
    m = hyd.margins(hp, method="search")
    L = hyd.loop_transfer(hp)
    lc = complex(np.asarray(L(2j * math.pi * m.gain_crossover_hz)).reshape(-1)[0])
    assert abs(lc) == pytest.approx(1.0, abs=1e-8)
    assert 180.0 + math.degrees(np.angle(lc)) == pytest.approx(m.phase_margin_deg, abs=1e-6)
    lp = complex(np.asarray(L(2j * math.pi * m.phase_crossover_hz)).reshape(-1)[0])
    assert abs(np.angle(lp)) == pytest.approx(math.pi, abs=1e-8)
    assert -20 * math.log10(abs(lp)) == pytest.approx(m.gain_margin_db, abs=1e-6)


def test_bandwidth_matches_thesis(hp):
    _assert_reproduces("bandwidth", hyd.closed_loop_bandwidth(hp))


def test_bandwidth_routes_agree(hp, cl):
    b1 = hyd.closed_loop_bandwidth(hp, method="bisection")
    b2 = hyd.closed_loop_bandwidth(hp, method="control")
    assert b1 == pytest.approx(b2, rel=1e-6)
    # third route: dense grid of |T(jw)|, linear interpolation in log w
    f = np.logspace(1, 4, 30001)
    mag = np.abs(np.asarray(cl[0, 0](2j * np.pi * f)).reshape(-1))
    level = abs(float(np.real(ct.dcgain(cl[0, 0])))) / math.sqrt(2)
    k = np.nonzero(mag < level)[0][0]
    fk = 10 ** np.interp(level, [mag[k], mag[k - 1]], np.log10([f[k], f[k - 1]]))
    assert b1 == pytest.approx(fk, rel=1e-4)
    assert np.all(mag[:k] >= level)


def test_invalid_method_raises(hp):
    with pytest.raises(ValueError, match="method"):
        hyd.margins(hp, method="nichols")
    with pytest.raises(ValueError, match="method"):
        hyd.closed_loop_bandwidth(hp, method="guess")


@pytest.mark.parametrize("area_name", ["area_annulus", "area_bore"])
def test_printed_5_13_is_unstable_in_closed_loop(hp, area_name):
    # Errata evidence: the model as printed cannot give the published results.
    p = hyd.actuator_as_printed(hp, getattr(hp, area_name))
    poles = np.linalg.eigvals(p.A)
    unstable_chamber = hp.bulk_modulus * hp.pressure_flow_annulus / hp.volume_annulus
    assert np.min(np.abs(poles - unstable_chamber)) < 1e-6 * unstable_chamber
    assert np.min(np.abs(poles)) < 1e-9  # bore pressure became an integrator
    T = hyd.closed_loop_actuator(hp, plant=p)
    assert np.max(np.linalg.eigvals(T.A).real) > 0.0
    with pytest.raises(ValueError, match="unstable"):
        hyd.closed_loop_bandwidth(hp, plant=p)


# --------------------------------------------------------------------------
# Time responses (figures 5.7, 5.8)
# --------------------------------------------------------------------------


def test_force_following_square_wave(hp, cl):
    r = hyd.force_following(hp)
    n = 3 * 10000
    assert r.time.shape == r.demand.shape == r.force.shape == (n,)
    assert r.time[1] - r.time[0] == pytest.approx(1e-5)
    assert set(np.unique(r.demand)) == {0.0, 1000.0}
    dc = float(np.asarray(ct.dcgain(cl)).reshape(-1)[0])
    half = 5000
    for j in range(6):
        end = (j + 1) * half - 1
        target = 1000.0 * dc if j % 2 == 0 else 0.0
        assert r.force[end] == pytest.approx(target, abs=1.0)  # settled to 0.1 %
    # well-damped (PM 74 deg): no more than 1 % overshoot
    assert r.force.max() < 1010.0 and r.force.min() > -10.0
    # fast: 90 % of the step within 2 ms
    k90 = np.nonzero(r.force[:half] > 900.0)[0][0]
    assert r.time[k90] < 2e-3


def test_force_following_matches_control_forced_response(hp, cl):
    r = hyd.force_following(hp, n_periods=0.5, samples_per_period=4000)
    dt = r.time[1] - r.time[0]
    u = np.vstack([r.demand, np.zeros_like(r.time)])
    ref = ct.forced_response(ct.sample_system(cl, dt, method="zoh"), T=r.time, U=u)
    np.testing.assert_allclose(r.force, np.asarray(ref.outputs).reshape(-1), atol=1e-6)


def test_disturbance_rejection(hp, cl):
    r = hyd.disturbance_rejection(hp, n_periods=1.0, samples_per_period=20000)
    assert r.time.shape == r.ext_vel.shape == r.force.shape == r.demand.shape == (20000,)
    assert np.all(r.demand == 0.0)
    assert set(np.unique(r.ext_vel)) == {-1.0, 1.0}
    gv = float(np.asarray(ct.dcgain(cl)).reshape(-1)[1])
    assert r.force[9999] == pytest.approx(gv * 1.0, rel=1e-3)
    assert r.force[-1] == pytest.approx(gv * -1.0, rel=1e-3)
    # the loop cuts the static oil-column force by the loop gain (about 2750)
    g_v = float(np.asarray(ct.dcgain(hyd.actuator(hp))).reshape(-1)[1])
    assert abs(gv) < abs(g_v) / 1000.0
    # the transient is over long before the next switch
    assert np.all(np.abs(r.force[2000:10000] - gv) < 1e-3 * np.abs(r.force).max())


@pytest.mark.parametrize("kw", [dict(samples_per_period=3), dict(frequency=0.0),
                                dict(n_periods=-1.0), dict(amplitude=float("nan"))])
def test_time_response_invalid_raises(hp, kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        hyd.force_following(hp, **kw)
