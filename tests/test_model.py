from dataclasses import replace

import numpy as np
import pytest

from railvib import assess, model
from railvib.model import vehicle, modes


def test_signals_are_named(p, rigid, flexible):
    assert rigid.input_labels == ["u_L", "u_R", "w_front", "w_rear"]
    assert flexible.output_labels == ["acc_L", "acc_C", "acc_R", "defl_L", "defl_R"]
    assert rigid.nstates == 10 and flexible.nstates == 14
    assert flexible.state_labels[-4:] == ["q1_rate", "q1", "q2_rate", "q2"]
    assert vehicle(p, n_modes=4).nstates == 18


def test_rigid_matrices_equal_the_printed_ones_up_to_the_pitch_sign(p, rigid):
    """(4.21)-(4.23) transcribed from the thesis, with the typos of E9 fixed.

    The printed pitch row (row 2 of A_r and B_r) uses theta positive with the
    rear end up, while (4.5) and the R_1/R_2 rows use front end up (E6): it
    matches ours once negated.
    """
    Mv, Mb, I = p.body_mass, p.bogie_mass, p.body_pitch_inertia
    Ks, Ka, Ksr, Bsr = (p.secondary_stiffness, p.secondary_area_stiffness,
                        p.reservoir_stiffness, p.reservoir_damping)
    Kp, Bp, Lc = p.primary_stiffness, p.primary_damping, p.half_bogie_spacing
    K = Ks + Ka
    Ar = np.array([
        [0, 0, 0, 0, -K / Mv, -K / Mv, Ks / Mv, Ks / Mv, 0, 0],
        [0, 0, 0, 0, Lc * K / I, -Lc * K / I, -Lc * Ks / I, Lc * Ks / I, 0, 0],
        [0, 0, -Bp / Mb, 0, K / Mb, 0, -Ks / Mb, 0, -Kp / Mb, 0],
        [0, 0, 0, -Bp / Mb, 0, K / Mb, 0, -Ks / Mb, 0, -Kp / Mb],
        [1, Lc, -1, 0, 0, 0, 0, 0, 0, 0],
        [1, -Lc, 0, -1, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 0, Ks / Bsr, 0, -(Ks + Ksr) / Bsr, 0, 0, 0],
        [0, 0, 0, 0, 0, Ks / Bsr, 0, -(Ks + Ksr) / Bsr, 0, 0],
        [0, 0, 1, 0, 0, 0, 0, 0, 0, 0],
        [0, 0, 0, 1, 0, 0, 0, 0, 0, 0]])
    Br = np.zeros((10, 2))
    Br[0] = [1 / Mv, 1 / Mv]
    Br[1] = [-Lc / I, Lc / I]
    Br[2, 0] = Br[3, 1] = -1 / Mb
    G = np.zeros((10, 2))
    G[2, 0] = G[3, 1] = Bp / Mb          # printed "E_p / M_b"
    G[8, 0] = G[9, 1] = -1
    flip = np.diag([1, -1] + [1] * 8)
    np.testing.assert_allclose(rigid.A, flip @ Ar, rtol=1e-12)
    np.testing.assert_allclose(rigid.B[:, :2], flip @ Br, rtol=1e-12)
    np.testing.assert_allclose(rigid.B[:, 2:], G, rtol=1e-12)


def test_flexible_model_reduces_to_rigid_when_the_body_is_very_stiff(p, rigid):
    stiff = vehicle(replace(p, first_bending_frequency=2000.0), n_modes=2)
    a = assess.rms(stiff, p)
    b = assess.rms(rigid, p)
    for k in b:
        assert a[k] == pytest.approx(b[k], rel=1e-3)


def test_steady_track_velocity_leaves_no_deflection(flexible):
    # A constant track velocity (a ramp in height) is followed without strain:
    # zero DC gain from the track to every deflection and acceleration.
    dc = -flexible.C @ np.linalg.solve(flexible.A, flexible.B) + flexible.D
    w = [flexible.input_labels.index(n) for n in ("w_front", "w_rear")]
    np.testing.assert_allclose(dc[:, w].sum(axis=1), 0.0, atol=1e-9)


def test_sign_convention_front_force_lifts_the_front(p, flexible):
    # A constant u_L statically extends the front suspension more than the rear.
    dc = -flexible.C @ np.linalg.solve(flexible.A, flexible.B) + flexible.D
    u_L = flexible.input_labels.index("u_L")
    defl_L = dc[flexible.output_labels.index("defl_L"), u_L]
    defl_R = dc[flexible.output_labels.index("defl_R"), u_L]
    assert defl_L > 0 and defl_L > abs(defl_R)
    # Static balance: u_L is carried by the front suspension springs alone
    # (the reservoir branch is in series, so the static secondary stiffness is
    # K_s K_sr / (K_s + K_sr)); the bogie rides down on the primary.
    k_static = p.secondary_stiffness * p.reservoir_stiffness / (
        p.secondary_stiffness + p.reservoir_stiffness)
    assert defl_L == pytest.approx(1 / k_static, rel=1e-9)


def test_in_phase_track_input_excites_no_pitch_and_no_antisymmetric_mode(flexible):
    t = np.arange(0, 3, 1e-3)
    pulse = np.where(t < 0.3, 1.0, 0.0)
    y = assess.simulate(flexible, t, {"w_front": pulse, "w_rear": pulse})
    np.testing.assert_allclose(y["acc_L"], y["acc_R"], atol=1e-9)
    np.testing.assert_allclose(y["defl_L"], y["defl_R"], atol=1e-12)


def test_eigenvalue_table_of_section_4_6(p, flexible, printed):
    """Frequencies and damping of all six modes (thesis section 4.6).

    Freq. is |lambda|/2 pi (E4). The bounce eigenvalue's real and imaginary
    parts disagree with the RMS tables (E5); its frequency and damping are
    still within the specified tolerance.
    """
    from railvib.thesis import ch4
    table = [e for e in ch4.PUBLISHED if e.quantity[0] == "mode"]
    found = {m["mode"]: m for m in modes(flexible, p)}
    assert set(found) == {e.quantity[1] for e in table} and len(table) == 24
    for e in table:
        _, name, what = e.quantity
        if what in ("frequency", "damping"):
            assert printed.within(e, found[name][what]), e.key
            assert printed.deps[e.key] == {}
    # The printed bounce eigenvalue itself is off (hypothesis E5).
    bounce = found["bounce"]["eigenvalue"]
    for e in table:
        if e.quantity[1] == "bounce" and e.quantity[2] in ("real", "imag"):
            assert "E5" in e.notes
            got = bounce.real if e.quantity[2] == "real" else bounce.imag
            assert not printed.within(e, got), e.key


def test_more_modes_change_little(p, flexible):
    four = vehicle(p, n_modes=4)
    a, b = assess.rms(four, p), assess.rms(flexible, p)
    for k in b:
        assert a[k] == pytest.approx(b[k], rel=0.02)


def test_bad_arguments_raise(p):
    with pytest.raises(ValueError):
        vehicle(p, n_modes=0)
    with pytest.raises(TypeError):
        vehicle({"body_mass": 1.0})


def test_piezo_inputs_and_outputs_act_on_bending_only(p, cal):
    from types import SimpleNamespace
    from railvib import beam
    from railvib.thesis.calibrations import printed_candidates
    centre, front = p.centre_position, printed_candidates()[1]
    piezo = SimpleNamespace(moment_constant=50.0, actuator_length=0.194,
                            sensor_constant=2.0, sensor_length=0.02)
    g = vehicle(p, actuators=[centre, front], sensors=[centre], piezo=piezo)
    assert g.input_labels[-2:] == ["V_1", "V_2"] and g.output_labels[-1] == "s_1"
    V1 = g.input_labels.index("V_1")
    rows = {name: g.state_labels.index(name) for name in ("q1_rate", "q2_rate", "body_vel")}
    # (4.56): K_a Psi_r / M_v on the modal accelerations, nothing on rigid motion.
    assert g.B[rows["q1_rate"], V1] == pytest.approx(
        50.0 * beam.psi(1, centre, 0.194, p.body_length) / p.body_mass, rel=1e-12)
    assert abs(g.B[rows["q2_rate"], V1]) < 1e-15        # node of mode 2
    assert g.B[rows["body_vel"], V1] == 0.0
    # (5.21): the sensor sees the modal displacements only.
    s1 = g.C[g.output_labels.index("s_1")]
    assert set(np.flatnonzero(s1)) == {g.state_labels.index("q1")}
    with pytest.raises(ValueError):
        vehicle(p, flexible=False, actuators=[centre], piezo=piezo)
    # No calibrated defaults below the thesis layer: the constants are required.
    with pytest.raises(ValueError, match="piezo"):
        vehicle(p, actuators=[centre])
    with pytest.raises(ValueError, match="piezo"):
        vehicle(p, sensors=[centre])
    calibrated = vehicle(p, actuators=[centre], piezo=cal.piezo())
    assert calibrated.B[rows["q1_rate"], V1] == pytest.approx(
        cal.piezo().moment_constant * beam.psi(1, centre, 0.194, p.body_length) / p.body_mass,
        rel=1e-12)
