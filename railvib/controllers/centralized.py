"""Centralized H2 and H-infinity control of the flexible vehicle (thesis sections 8.1-8.4).

One controller K(s) measures the three body accelerations and drives both
secondary-suspension actuators and the three piezo stack actuators
(8.4), (8.13)-(8.14)::

    y_m = [acc_L, acc_C, acc_R] (m/s^2)  ->  u = [u_L, u_R (N), V_1, V_2, V_3 (V)].

Design model: the full flexible vehicle of :func:`railvib.model.vehicle`
(ten rigid states, two bending modes, 14 states (8.3)) with the actuators of
placement configuration 3 (three mounting positions around the body centre,
Fig. 8.2 and section 8.1; a :class:`railvib.actuators.placement.Configuration`).
The piezo constants are an argument (:class:`~railvib.actuators.piezo.PiezoParams`;
the book's calibrated ones come from :mod:`railvib.thesis.calibrations`).

Generalized plant (8.5)-(8.7), (8.12), (8.15), (8.24), Fig. 8.5
----------------------------------------------------------------
Exogenous inputs, all unit-intensity white noise: ``d_front, d_rear`` (track,
scaled by ``W_d = W^(1/2)`` to the track velocities ``w_front, w_rear``) and
``n_L, n_C, n_R`` (sensor noise, scaled by ``W_n = V^(1/2)``). As in chapter
6 the design model carries the two track inputs as independent noises (no
front-to-rear delay). Error outputs ``z_acc_L, z_acc_C, z_acc_R,
z_defl_L, z_defl_R`` (the regulated outputs (8.19) through ``W_y``) and
``z_u_L, z_u_R, z_V_1.. z_V_3`` (the inputs through ``W_u``); measurements
``ym_L, ym_C, ym_R`` = accelerations + weighted noise. The regulated
accelerations keep their direct feedthrough from u (the printed (8.12) shows a
zero there; without it the cost does not penalise the true acceleration and
the design is useless, erratum E8.1). D22 (acceleration feedthrough from u)
is kept in the synthesis.

Reading of the printed weights (erratum E8.2)
---------------------------------------------
(8.18) writes ``z = [Q_y^(1/2) y; R^(1/2) u]``. Taken literally with Q_y and
R of (8.20)-(8.21) the controller does almost nothing (accelerations stay at
their passive level). Table 8.1 is reproduced when the printed numbers are the
*gains* of the error signals, ``z = [diag(50, 50, 50, 83.33, 83.33) y;
diag(0.001, 0.001, 0.0025, 0.0025, 0.0025) u]``; the quadratic weights are
their squares. Supporting evidence: 83.33^2 = 1/0.012^2 is chapter 6's q_2,
and the frequency-dependent weights of (8.26)-(8.27) and (8.33)-(8.37),
which are gains in Fig. 8.5, have coefficients of the same size (k_u1 =
0.0045 against 0.001, k_z2 = 50). ``reading="gain"`` (default) implements
this; ``reading="quadratic"`` the literal formula.

Noise intensities: ``W = 5.4283e-4 I_2`` m^2/s (8.16), the printed
``(2 pi)^2 Omega v`` (as chapter 6's filter, erratum E6.2), and ``V =
1.3323e-5 I_3`` (m/s^2)^2 s (8.17) = (0.01 * 0.365)^2 of (6.40).

Synthesis
---------
:func:`h2_synthesis` solves the two H2 Riccati equations itself (inputs and
measurements scaled to unit D12'D12 and D21 D21' diagonals, residuals
checked); ``control.h2syn`` on the unscaled plant returns a visibly
different, less accurate controller (its left acceleration differs by about
2 %; with halved V it even destabilises the loop), so it serves only as a
cross-check on a scaled plant. :func:`hinf_gamma_opt` finds the optimal level by
bisection on the Riccati existence conditions (Zhou, Doyle & Glover);
:func:`hinf_synthesis` builds the central controller 1 % above it from the
same accurate Riccati solutions (Zhou, Doyle & Glover's formulas), checked by
its closed-loop norm; slycot's ``sb10fd`` is only a fallback (D11 != 0, or
no Riccati solution at that level) and a cross-check in the tests
(``control.hinfsyn`` is not used: the level it returns is wrong on some
plants). :func:`hinf_lmi` is the LMI
route of the thesis (Scherer, Gahinet & Chilali's change of variables, one
LMI solved by Clarabel, the controller rebuilt explicitly and checked the
same way); it accepts unstable plants that are stabilizable and
detectable. All guard the python-control traps with ``ValueError``:
discrete plants, D11 != 0 (H2), D12 = 0 or rank-deficient D12 / D21. Controllers follow
u = K y_m; they are renamed to read the true accelerations ``acc_L, acc_C,
acc_R`` when closed around the vehicle (the sensor noise enters only the
design).

Units: SI throughout (N, V, m, m/s^2). Frequencies in the weight factories
are given in Hz, as printed, and converted to rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import scipy.linalg as sla
import control

from .. import assess
from .lqg import riccati_regulator, kalman_bucy, track_process_noise
from ..model import vehicle, ACC_OUTPUTS, DEFL_OUTPUTS, OUTPUTS, CONTROL_INPUTS, TRACK_INPUTS
from ..params import VehicleParams
from ..actuators.piezo import PiezoParams, resolve
from ..actuators.placement import Configuration
from .design import Design, close

__all__ = [
    "PIEZO_INPUTS", "MEASUREMENTS", "NOISE_INPUTS", "DISTURBANCE_INPUTS",
    "design_track_intensity", "ACCELEROMETER_NOISE_INTENSITY", "Q_Y_GAINS", "R_GAINS", "Weights",
    "constant_weights", "second_order_weight", "dynamic_weights", "hinf_weights",
    "HINF_TEXT", "HINF_CAPTION", "H2_DYNAMIC_TEXT", "H2_DYNAMIC_CAPTION",
    "design_vehicle", "generalized_plant", "h2_synthesis", "hinf_synthesis",
    "h2_design", "hinf_design", "lqg_equivalent", "centralized_loop",
    "design_rms", "hinf_lmi_design",
]

#: Piezo voltage inputs of the vehicle model (configuration 3), V.
PIEZO_INPUTS = ["V_1", "V_2", "V_3"]
#: Measured outputs of the generalized plant (accelerations + noise), m/s^2.
MEASUREMENTS = ["ym_L", "ym_C", "ym_R"]
#: Unit-intensity exogenous inputs of the generalized plant.
DISTURBANCE_INPUTS = ["d_front", "d_rear"]
NOISE_INPUTS = ["n_L", "n_C", "n_R"]

#: Sensor-noise intensity of (8.17) on each accelerometer, (m/s^2)^2 s.
ACCELEROMETER_NOISE_INTENSITY = 1.3323e-5


def design_track_intensity(p: VehicleParams) -> float:
    r"""Track-velocity intensity of the design model (8.16), m^2/s.

    The printed :math:`(2\pi)^2 \Omega v` on each wheelset, as in the
    chapter-6 Kalman filter (:func:`railvib.controllers.lqg.track_process_noise`),
    i.e. twice the intensity of the RMS analysis.
    """
    return float(track_process_noise(p)[0, 0])
#: Output gains of (8.20) as printed, on acc_L, acc_C, acc_R, defl_L, defl_R.
Q_Y_GAINS = (50.0, 50.0, 50.0, 83.33, 83.33)
#: Input gains of (8.21) as printed, on u_L, u_R, V_1, V_2, V_3.
R_GAINS = (0.001, 0.001, 0.0025, 0.0025, 0.0025)

_REGULATED = ACC_OUTPUTS + DEFL_OUTPUTS       # y of (8.19)
_ALL_INPUTS = CONTROL_INPUTS + PIEZO_INPUTS   # u of (8.14)


# ---------------------------------------------------------------------------
# Weights
# ---------------------------------------------------------------------------

def _siso(w, name: str) -> control.StateSpace:
    """A scalar or SISO LTI weight as a StateSpace (continuous, proper)."""
    if isinstance(w, (int, float, np.floating, np.integer)):
        if not (math.isfinite(w) and w >= 0):
            raise ValueError(f"weight {name} must be finite and >= 0, got {w!r}")
        return control.ss([], [], [], [[float(w)]])
    if isinstance(w, (control.TransferFunction, control.StateSpace)):
        if w.ninputs != 1 or w.noutputs != 1:
            raise ValueError(f"weight {name} must be SISO")
        if not control.isctime(w, strict=False) or (w.dt not in (0, None)):
            raise ValueError(f"weight {name} must be continuous-time")
        s = control.ss(w) if isinstance(w, control.TransferFunction) else w
        if np.linalg.eigvals(np.asarray(s.A, float)).real.max(initial=-1.0) >= 0:
            raise ValueError(f"weight {name} must be stable")
        return control.ss(s.A, s.B, s.C, s.D)
    raise ValueError(f"weight {name} must be a number or a SISO LTI system, got {type(w)}")


@dataclass(frozen=True)
class Weights:
    """Weights of the generalized plant, Fig. 8.5.

    * ``W_y``: 5 SISO weights (numbers or LTI) on acc_L, acc_C, acc_R
      (s^2/m), defl_L, defl_R (1/m);
    * ``W_u``: 5 SISO weights on u_L, u_R (1/N), V_1..V_3 (1/V); the last
      three are ignored when the piezo inputs are not used;
    * ``W``: (2, 2) track-velocity intensity (m^2/s); W_d = W^(1/2) (8.22);
    * ``V``: (3, 3) sensor-noise intensity ((m/s^2)^2 s); W_n = V^(1/2) (8.23);
    * ``label``: free text for reports.
    """

    W_y: tuple
    W_u: tuple
    W: np.ndarray
    V: np.ndarray
    label: str = ""

    def __post_init__(self):
        if len(self.W_y) != 5:
            raise ValueError(f"W_y needs 5 weights (acc_L, acc_C, acc_R, defl_L, "
                             f"defl_R), got {len(self.W_y)}")
        if len(self.W_u) != 5:
            raise ValueError(f"W_u needs 5 weights (u_L, u_R, V_1, V_2, V_3), got "
                             f"{len(self.W_u)}")
        for name, M, n in (("W", self.W, 2), ("V", self.V, 3)):
            M = np.atleast_2d(np.asarray(M, float))
            if M.shape != (n, n):
                raise ValueError(f"{name} must be {n}x{n}, got {M.shape}")
            if not np.allclose(M, M.T) or np.linalg.eigvalsh(M).min() < 0:
                raise ValueError(f"{name} must be symmetric positive semidefinite")
        if np.linalg.eigvalsh(np.asarray(self.V, float)).min() <= 0:
            raise ValueError("V must be positive definite (regular H2/H-inf problem)")
        for i, w in enumerate(self.W_y):
            _siso(w, f"W_y[{i}]")
        for i, w in enumerate(self.W_u):
            _siso(w, f"W_u[{i}]")

    def __hash__(self):
        return hash((self.label, tuple(map(repr, self.W_y)), tuple(map(repr, self.W_u)),
                     np.asarray(self.W).tobytes(), np.asarray(self.V).tobytes()))

    def __eq__(self, other):
        return isinstance(other, Weights) and hash(self) == hash(other)


def constant_weights(p: VehicleParams, Q_y: Sequence[float] = Q_Y_GAINS,
                     R: Sequence[float] = R_GAINS, W: float | None = None,
                     V: float = ACCELEROMETER_NOISE_INTENSITY,
                     reading: str = "gain") -> Weights:
    """Constant weights of section 8.3.1, (8.16)-(8.21).

    ``Q_y`` (5 values: three accelerations, two deflections) and ``R`` (5
    values: two forces, three voltages) are the printed numbers. With
    ``reading="gain"`` (default, see module doc) they are the error-signal
    gains, ``z = Q_y y``, ``z = R u``; with ``"quadratic"`` the quadratic
    weights of (8.18), ``z = Q_y^(1/2) y``. ``W`` and ``V`` are the scalar
    intensities on each track input / sensor; ``W`` defaults to
    :func:`design_track_intensity` of ``p``.
    """
    W = design_track_intensity(p) if W is None else W
    if reading not in ("gain", "quadratic"):
        raise ValueError(f"reading must be 'gain' or 'quadratic', got {reading!r}")
    Q_y, R = [float(q) for q in Q_y], [float(r) for r in R]
    if len(Q_y) != 5 or len(R) != 5:
        raise ValueError("Q_y and R need 5 values each")
    if min(Q_y) < 0 or min(R) <= 0:
        raise ValueError("Q_y must be >= 0 and R > 0")
    f = (lambda v: v) if reading == "gain" else math.sqrt
    return Weights(tuple(f(q) for q in Q_y), tuple(f(r) for r in R),
                   W * np.eye(2), V * np.eye(3), label=f"constant ({reading})")


def second_order_weight(k: float, zeta_num: float, f_num: float, zeta_den: float,
                        f_den: float) -> control.TransferFunction:
    """``k (s^2 + 2 zn wn s + wn^2) / (s^2 + 2 zd wd s + wd^2)``, w = 2 pi f (f in Hz),
    the form of (8.26), (8.27), (8.35)-(8.37)."""
    for name, v in (("k", k), ("zeta_num", zeta_num), ("f_num", f_num),
                    ("zeta_den", zeta_den), ("f_den", f_den)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be positive and finite, got {v!r}")
    wn, wd = 2 * np.pi * f_num, 2 * np.pi * f_den
    return control.tf([k, 2 * k * zeta_num * wn, k * wn ** 2],
                      [1, 2 * zeta_den * wd, wd ** 2])


#: Gains of section 8.3.2 as in the text.
H2_DYNAMIC_TEXT = {"k_u1": 0.0045, "k_u2": 0.001}
#: Gains of section 8.3.2 as in the caption of Fig. 8.6.
H2_DYNAMIC_CAPTION = {"k_u1": 0.004, "k_u2": 0.001}
#: Gains of section 8.4.1 as in the text (k_z2 is not given there; the
#: caption's 50 is used).
HINF_TEXT = {"k_z1": 50.0, "k_z2": 50.0, "k_u1": 0.0014, "k_u2": 0.01}
#: Gains of section 8.4.1 as in the caption of Fig. 8.17.
HINF_CAPTION = {"k_z1": 33.33, "k_z2": 50.0, "k_u1": 0.0016, "k_u2": 0.005}

_F1 = 8.45     # first bending frequency of the weights, Hz (printed, not p's)


def _wu(k_u1, k_u2, zeta_2a):
    wu1 = second_order_weight(k_u1, 0.7, 4.0, 0.7, 10.0)            # (8.26), (8.36)
    wu2 = second_order_weight(k_u2, zeta_2a, _F1, 0.7, _F1)         # (8.27), (8.37)
    return (wu1, wu1, wu2, wu2, wu2)


def dynamic_weights(p: VehicleParams, k_u1: float = H2_DYNAMIC_TEXT["k_u1"],
                    k_u2: float = H2_DYNAMIC_TEXT["k_u2"],
                    Q_y: Sequence[float] = Q_Y_GAINS, zeta_2a: float = 0.2,
                    W: float | None = None,
                    V: float = ACCELEROMETER_NOISE_INTENSITY) -> Weights:
    """Frequency-dependent input weights of section 8.3.2 (H2).

    ``W_u = diag(W_u1, W_u1, W_u2, W_u2, W_u2)`` (8.25) with W_u1 of (8.26)
    (xi = 0.7, 4 Hz over xi = 0.7, 10 Hz) and W_u2 of (8.27) (xi_2a = 0.2
    over 0.7 at 8.45 Hz). Section 8.3.2 gives no output weight; the constant
    gains of (8.20) (gain reading) are kept, ``W_y = diag(Q_y)``. ``W``
    defaults to :func:`design_track_intensity` of ``p``.
    """
    W = design_track_intensity(p) if W is None else W
    return Weights(tuple(float(q) for q in Q_y), _wu(k_u1, k_u2, zeta_2a),
                   W * np.eye(2), V * np.eye(3),
                   label=f"H2 dynamic (k_u1={k_u1:g}, k_u2={k_u2:g})")


def hinf_weights(p: VehicleParams, k_z1: float = HINF_CAPTION["k_z1"],
                 k_z2: float = HINF_CAPTION["k_z2"], k_u1: float = HINF_CAPTION["k_u1"],
                 k_u2: float = HINF_CAPTION["k_u2"], W: float | None = None,
                 V: float = ACCELEROMETER_NOISE_INTENSITY) -> Weights:
    """Weights of section 8.4.1 (H-infinity), (8.33)-(8.37).

    ``W_y = diag(W_z1, W_z1, W_z1, k_z2, k_z2)`` with W_z1 of (8.35) (xi_1c =
    0.7 over xi_1d = 0.3 at 8.45 Hz: a gain peak of 7/3 at the first bending
    mode); ``W_u`` as (8.36)-(8.37) with xi_2a = 0.4. The default gains are
    the caption of Fig. 8.17 (:data:`HINF_CAPTION`), the only complete set;
    the text's (:data:`HINF_TEXT`) lacks k_z2 (erratum E8.4). ``W`` defaults
    to :func:`design_track_intensity` of ``p``.
    """
    W = design_track_intensity(p) if W is None else W
    wz1 = second_order_weight(k_z1, 0.7, _F1, 0.3, _F1)
    return Weights((wz1, wz1, wz1, float(k_z2), float(k_z2)), _wu(k_u1, k_u2, 0.4),
                   W * np.eye(2), V * np.eye(3),
                   label=f"Hinf (k_z1={k_z1:g}, k_z2={k_z2:g}, k_u1={k_u1:g}, k_u2={k_u2:g})")


# ---------------------------------------------------------------------------
# Plants
# ---------------------------------------------------------------------------

def design_vehicle(p: VehicleParams, piezo: PiezoParams, config: Configuration,
                   n_modes: int = 2) -> control.StateSpace:
    """The full flexible vehicle with the piezo actuators of ``config``
    (configuration 3 in the thesis) and no piezo sensors: inputs ``u_L, u_R,
    w_front, w_rear, V_1..V_3``, outputs ``acc_L, acc_C, acc_R, defl_L,
    defl_R``."""
    if not isinstance(p, VehicleParams):
        raise TypeError("p must be a railvib.params.VehicleParams")
    if not isinstance(config, Configuration):
        raise TypeError("config must be a railvib.actuators.placement.Configuration")
    return vehicle(p, flexible=True, n_modes=n_modes, actuators=config.actuators,
                   piezo=resolve(piezo))


def _inputs(piezo_inputs: bool):
    return list(_ALL_INPUTS if piezo_inputs else CONTROL_INPUTS)


def generalized_plant(G: control.StateSpace, weights: Weights,
                      piezo_inputs: bool = True) -> control.StateSpace:
    """Generalized plant P of (8.7), (8.12), Fig. 8.5, built from names.

    Inputs ``d_front, d_rear, n_L, n_C, n_R`` (unit white noise), then the
    controls ``u_L, u_R`` (N) [and ``V_1..V_3`` (V)]. Outputs ``z_acc_L,
    z_acc_C, z_acc_R, z_defl_L, z_defl_R, z_u_L, z_u_R`` [``z_V_1..z_V_3``],
    then ``ym_L, ym_C, ym_R`` (m/s^2). Exogenous inputs first, measurements
    last, as :func:`h2_synthesis` / :func:`hinf_synthesis` expect.
    """
    if not isinstance(weights, Weights):
        raise TypeError("weights must be a centralized.Weights")
    u = _inputs(piezo_inputs)
    missing = [s for s in u + TRACK_INPUTS if s not in G.input_labels]
    missing += [s for s in _REGULATED if s not in G.output_labels]
    if missing:
        raise KeyError(f"signals {missing} not in the vehicle model")
    Wd = sla.sqrtm(np.asarray(weights.W, float)).real
    Wn = sla.sqrtm(np.asarray(weights.V, float)).real
    veh = control.ss(G.A, G.B, G.C, G.D, inputs=G.input_labels, outputs=G.output_labels,
                     states=G.state_labels, name="G")
    blocks = [veh,
              control.ss([], [], [], Wd, inputs=DISTURBANCE_INPUTS, outputs=TRACK_INPUTS,
                         name="W_d"),
              control.ss([], [], [], np.hstack([np.eye(3), Wn]),
                         inputs=ACC_OUTPUTS + NOISE_INPUTS, outputs=MEASUREMENTS,
                         name="sensors")]
    for k, sig in enumerate(_REGULATED):
        w = _siso(weights.W_y[k], f"W_y[{k}]")
        blocks.append(control.ss(w.A, w.B, w.C, w.D, inputs=[sig], outputs=[f"z_{sig}"],
                                 name=f"Wy_{sig}"))
    for k, sig in enumerate(u):
        w = _siso(weights.W_u[k], f"W_u[{k}]")
        blocks.append(control.ss(w.A, w.B, w.C, w.D, inputs=[sig], outputs=[f"z_{sig}"],
                                 name=f"Wu_{sig}"))
    z = [f"z_{s}" for s in _REGULATED + u]
    P = control.interconnect(blocks, inputs=DISTURBANCE_INPUTS + NOISE_INPUTS + u,
                             outputs=z + MEASUREMENTS, name="P",
                             check_unused=False)
    return control.ss(P.A, P.B, P.C, P.D, inputs=P.input_labels, outputs=P.output_labels,
                      states=P.state_labels, name="P")


# ---------------------------------------------------------------------------
# Synthesis
# ---------------------------------------------------------------------------

def _partition(P, nmeas, ncon):
    if not isinstance(P, control.StateSpace):
        raise TypeError("P must be a control.StateSpace")
    if P.dt not in (0, None):
        raise ValueError("the generalized plant must be continuous-time (P.dt = 0): "
                         "python-control's h2syn/hinfsyn treat a discrete plant as "
                         "continuous (wrong or hanging)")
    if not (0 < nmeas < P.noutputs and 0 < ncon < P.ninputs):
        raise ValueError(f"nmeas={nmeas}, ncon={ncon} do not fit a plant with "
                         f"{P.noutputs} outputs and {P.ninputs} inputs")
    A, B, C, D = (np.asarray(M, float) for M in (P.A, P.B, P.C, P.D))
    nw, nz = P.ninputs - ncon, P.noutputs - nmeas
    B1, B2 = B[:, :nw], B[:, nw:]
    C1, C2 = C[:nz], C[nz:]
    D11, D12 = D[:nz, :nw], D[:nz, nw:]
    D21, D22 = D[nz:, :nw], D[nz:, nw:]
    if not np.any(D12):
        raise ValueError("D12 = 0: every control input needs a weight on the error "
                         "output (hinfsyn hangs on such plants)")
    if np.linalg.matrix_rank(D12) < ncon:
        raise ValueError("D12 is rank deficient: weight every control input directly")
    if np.linalg.matrix_rank(D21) < nmeas:
        raise ValueError("D21 is rank deficient: every measurement needs noise")
    return A, B1, B2, C1, C2, D11, D12, D21, D22


def _scalings(D12, D21):
    Su = np.diag(1 / np.linalg.norm(D12, axis=0))     # u = Su u'
    Sy = np.diag(1 / np.linalg.norm(D21, axis=1))     # y' = Sy y
    return Su, Sy


def h2_synthesis(P: control.StateSpace, nmeas: int, ncon: int):
    """Optimal H2 controller of a continuous generalized plant, ``u = K y``.

    P is partitioned with the last ``ncon`` inputs the controls and the last
    ``nmeas`` outputs the measurements. Requires D11 = 0 (else the H2 norm is
    infinite), D12 of full column rank, D21 of full row rank; D22 may be
    nonzero. Solves the control and filter Riccati equations::

        X: A'X + XA - (XB2 + C1'D12)(D12'D12)^-1(B2'X + D12'C1) + C1'C1 = 0
        Y: AY + YA' - (YC2' + B1D21')(D21D21')^-1(C2Y + D21B1') + B1B1' = 0

    with the controls and measurements scaled to unit D12 columns and D21
    rows, and returns ``(Ak, Bk, Ck, Dk, X, Y)``, the controller matrices
    (strictly proper, n states) in the original units.
    """
    A, B1, B2, C1, C2, D11, D12, D21, D22 = _partition(P, nmeas, ncon)
    if np.any(D11 != 0):
        raise ValueError("D11 != 0: the closed-loop H2 norm would be infinite "
                         "(and control.h2syn ignores D11 silently)")
    Su, Sy = _scalings(D12, D21)
    B2s, D12s = B2 @ Su, D12 @ Su
    C2s, D21s, D22s = Sy @ C2, Sy @ D21, Sy @ D22 @ Su
    R1, S1 = D12s.T @ D12s, C1.T @ D12s
    X = sla.solve_continuous_are(A, B2s, C1.T @ C1, R1, s=S1)
    F = -np.linalg.solve(R1, B2s.T @ X + S1.T)
    R2, S2 = D21s @ D21s.T, B1 @ D21s.T
    Y = sla.solve_continuous_are(A.T, C2s.T, B1 @ B1.T, R2, s=S2)
    L = -(Y @ C2s.T + S2) @ np.linalg.inv(R2)
    for name, M, scale in (("control", A.T @ X + X @ A + C1.T @ C1
                            - (X @ B2s + S1) @ np.linalg.solve(R1, B2s.T @ X + S1.T),
                            np.linalg.norm(A.T @ X) + np.linalg.norm(C1.T @ C1)),
                           ("filter", A @ Y + Y @ A.T + B1 @ B1.T
                            - (Y @ C2s.T + S2) @ np.linalg.solve(R2, C2s @ Y + S2.T),
                            np.linalg.norm(A @ Y) + np.linalg.norm(B1 @ B1.T))):
        if not np.linalg.norm(M) <= 1e-8 * scale:
            raise ArithmeticError(f"H2 {name} Riccati residual too large")
    if np.linalg.eigvals(A + B2s @ F).real.max() >= 0 or \
            np.linalg.eigvals(A + L @ C2s).real.max() >= 0:
        raise ArithmeticError("H2 Riccati solutions are not stabilising")
    # x_hat' = A x_hat + B2 u + L (C2 x_hat + D22 u - y'),  u' = F x_hat
    Ak = A + B2s @ F + L @ C2s + L @ D22s @ F
    Bk = -L @ Sy
    Ck = Su @ F
    return Ak, Bk, Ck, np.zeros((ncon, nmeas)), 0.5 * (X + X.T), 0.5 * (Y + Y.T)


def _sb10fd(Ps, nmeas, ncon, gamma):
    """Central controller of slycot ``sb10fd`` at level ``gamma`` on the
    scaled plant ``Ps``, or None when sb10fd reports the level infeasible."""
    import slycot
    n, m, npp = Ps.nstates, Ps.ninputs, Ps.noutputs
    try:
        Ak, Bk, Ck, Dk, _ = slycot.sb10fd(n, m, npp, ncon, nmeas, gamma,
                                          np.asarray(Ps.A), np.asarray(Ps.B),
                                          np.asarray(Ps.C), np.asarray(Ps.D))
    except Exception:          # slycot raises on an infeasible gamma
        return None
    return control.ss(Ak, Bk, Ck, Dk)


#: Relative slack allowed between a controller's closed-loop H-infinity norm
#: and the level it is returned with (the norm itself is computed to about
#: 1e-10 by ``ab13dd``; the slack only absorbs that).
HINF_NORM_RTOL = 1e-6


def _closed_loop_check(P, K, nmeas, ncon, gamma, what):
    """Closed loop ``Fl(P, K)``: raise ArithmeticError with the numbers unless
    it is stable and its H-infinity norm is at most ``gamma (1 + HINF_NORM_RTOL)``;
    return the norm."""
    from ..norms import hinf_norm
    cl = P.lft(K, ncon, nmeas)
    Acl = np.asarray(cl.A, float)
    if not np.all(np.isfinite(Acl)):
        raise ArithmeticError(f"{what}: the closed loop at gamma = {gamma:.8g} has "
                              "non-finite entries")
    abscissa = float(np.linalg.eigvals(Acl).real.max()) if Acl.size else -np.inf
    if abscissa >= 0:
        raise ArithmeticError(f"{what} does not stabilise the plant at gamma = {gamma:.8g} "
                              f"(closed-loop spectral abscissa {abscissa:.3g} rad/s)")
    norm = hinf_norm(control.ss(cl.A, cl.B, cl.C, cl.D))
    if not norm <= gamma * (1 + HINF_NORM_RTOL):
        raise ArithmeticError(f"{what}: closed-loop H-infinity norm {norm:.8g} exceeds "
                              f"gamma = {gamma:.8g} (ratio {norm / gamma:.8f})")
    return norm


def _pbh_check(A, B2, C2):
    """ValueError unless (A, B2) is stabilizable and (C2, A) detectable (PBH
    rank test at every eigenvalue with a non-negative real part)."""
    n = A.shape[0]
    scale = max(np.linalg.norm(A, 2), 1e-300)
    for lam in np.linalg.eigvals(A):
        if lam.real < -1e-9 * scale:
            continue
        M = A - lam * np.eye(n)
        for name, pencil, side in (("(A, B2) is not stabilizable", np.hstack([M, B2]),
                                    "control inputs"),
                                   ("(C2, A) is not detectable", np.vstack([M, C2]),
                                    "measurements")):
            s_min = np.linalg.svd(pencil, compute_uv=False)[-1]
            if s_min <= 1e-9 * max(scale, np.linalg.norm(pencil, 2)):
                raise ValueError(f"{name}: the mode at {lam:.6g} rad/s is not reached from "
                                 f"the {side}; no controller can stabilise the plant")


def _balancing_transformation(Wc, Wo, ridge):
    """``(T, T^-1, sigma)`` with ``T^-1 Wc T^-T = T' Wo T = diag(sigma)`` for
    Wc, Wo >= 0 (Laub's square-root method). A ridge of ``ridge`` times the
    larger trace keeps the Cholesky factors defined when either matrix is
    singular (modes that one of them does not see)."""
    n = Wc.shape[0]
    eps = ridge * max(np.trace(Wc), np.trace(Wo), 1e-300)
    Lc = np.linalg.cholesky(0.5 * (Wc + Wc.T) + eps * np.eye(n))
    Lo = np.linalg.cholesky(0.5 * (Wo + Wo.T) + eps * np.eye(n))
    U, sigma, Vt = np.linalg.svd(Lo.T @ Lc)
    T = Lc @ Vt.T / np.sqrt(sigma)[None, :]
    Ti = (U / np.sqrt(sigma)[None, :]).T @ Lo.T
    return T, Ti, sigma


def _normalized_plant(P, nmeas, ncon):
    """The plant in the coordinates both H-infinity routes work in.

    Controls and measurements transformed so that ``D12'D12 = I`` and
    ``D21 D21' = I`` (``u = Su u'``, ``y' = Sy y``); D22 set aside (a loop
    shift restores it; gamma does not depend on it); states first balanced by
    ``scipy.linalg.matrix_balance`` and then put in the balanced realisation
    of the shifted system ``(A - alpha I, [B1 B2], [C1; C2])`` with ``alpha =
    max(0, max Re lambda(A) + rho(A) / 2)``, so that an unstable A is handled
    as a stable one. Every step is a change of coordinates: gamma and the set
    of achievable closed loops are invariant. Returns a dict of the scaled
    matrices and ``Su``, ``Sy``, ``D22`` (original units)."""
    A, B1, B2, C1, C2, D11, D12, D21, D22 = _partition(P, nmeas, ncon)
    n = A.shape[0]
    if n == 0:
        raise ValueError("the generalized plant has no states")
    _pbh_check(A, B2, C2)
    Su = np.real(sla.inv(sla.sqrtm(D12.T @ D12)))
    Sy = np.real(sla.inv(sla.sqrtm(D21 @ D21.T)))
    B2, D12, C2, D21 = B2 @ Su, D12 @ Su, Sy @ C2, Sy @ D21
    # The plant mixes N, V, m and m/s^2: equalise the row and column norms of
    # A first, or the Gramians below lose most of their digits.
    _, (d, _) = sla.matrix_balance(A, permute=False, separate=True)
    A, B1, B2 = A * d[None, :] / d[:, None], B1 / d[:, None], B2 / d[:, None]
    C1, C2 = C1 * d[None, :], C2 * d[None, :]
    ev = np.linalg.eigvals(A)
    # shift so that every mode of A - alpha I decays at least at rho(A) / 2:
    # with smaller shifts the Gramians of an unstable plant are dominated by its
    # slowest shifted mode and the fixed-level LMI loses its margin sooner
    alpha = max(0.0, float(ev.real.max() + 0.5 * np.abs(ev).max()))
    As = A - alpha * np.eye(n)
    B, C = np.hstack([B1, B2]), np.vstack([C1, C2])
    T, Ti, _ = _balancing_transformation(sla.solve_continuous_lyapunov(As, -B @ B.T),
                                         sla.solve_continuous_lyapunov(As.T, -C.T @ C), 1e-12)
    nw, nz = B1.shape[1], C1.shape[0]
    Ab, Bb, Cb = Ti @ A @ T, Ti @ B, C @ T
    return dict(A=Ab, B1=Bb[:, :nw], B2=Bb[:, nw:], C1=Cb[:nz], C2=Cb[nz:], D11=D11,
                D12=D12, D21=D21, D22=D22, Su=Su, Sy=Sy)


def _parrott_bound(m):
    """``max(sigma_max(U_perp' D11), sigma_max(D11 V_perp))``: no controller
    reaches a level at or below it (D11 + D12 Dk D21 cannot be made smaller)."""
    D11, D12, D21 = m["D11"], m["D12"], m["D21"]
    if not D11.size:
        return 0.0
    Up = sla.null_space(D12.T)          # orthogonal complement of range(D12)
    Vp = sla.null_space(D21)            # complement of the row space of D21
    b = [np.linalg.norm(Up.T @ D11, 2) if Up.size else 0.0,
         np.linalg.norm(D11 @ Vp, 2) if Vp.size else 0.0]
    return float(max(b))


def _hinf_riccati(A, B, Q, R, S):
    """Stabilising solution X >= 0 of ``A'X + XA - (XB + S) R^-1 (B'X + S') + Q
    = 0`` (R symmetric, nonsingular, indefinite), or None when there is none:
    the solver fails, the residual is not small, the closed-loop Hamiltonian
    matrix ``A - B R^-1 (B'X + S')`` is not Hurwitz or X is not semidefinite."""
    try:
        X = sla.solve_continuous_are(A, B, Q, R, s=S)
    except (np.linalg.LinAlgError, ValueError):
        return None
    if not np.all(np.isfinite(X)):
        return None
    X = 0.5 * (X + X.T)
    G = np.linalg.solve(R, B.T @ X + S.T)
    residual = A.T @ X + X @ A - (X @ B + S) @ G + Q
    scale = 2 * np.linalg.norm(A.T @ X) + np.linalg.norm((X @ B + S) @ G) + np.linalg.norm(Q)
    if not np.linalg.norm(residual) <= 1e-8 * max(scale, 1e-300):
        return None
    if np.linalg.eigvals(A - B @ G).real.max() >= 0:
        return None
    # semidefinite up to round-off: relative to X, or to the size ||Q|| / ||A||
    # the data give it (X may be exactly zero, e.g. a trivial filtering problem)
    floor = 1e-10 * max(np.linalg.norm(X, 2),
                        np.linalg.norm(Q, 2) / max(2 * np.linalg.norm(A, 2), 1e-300))
    if np.linalg.eigvalsh(X).min() < -floor:
        return None
    return X


def _riccati_solutions(m, gamma):
    """``(X_inf, Y_inf)`` of the normalized plant ``m`` at level ``gamma``
    (stabilising, semidefinite; see :func:`hinf_gamma_opt`, Notes), or None
    when gamma is not above the Parrott bound or either does not exist. The
    formulas hold for any D12, D21 of full rank (not only normalised ones)."""
    A, B1, B2, C1, C2, D11, D12, D21 = (m[k] for k in ("A", "B1", "B2", "C1", "C2", "D11",
                                                       "D12", "D21"))
    nw, nz, nu, ny = B1.shape[1], C1.shape[0], B2.shape[1], C2.shape[0]
    if not gamma > _parrott_bound(m):
        return None
    D1_ = np.hstack([D11, D12])
    R = D1_.T @ D1_ - sla.block_diag(gamma ** 2 * np.eye(nw), np.zeros((nu, nu)))
    X = _hinf_riccati(A, np.hstack([B1, B2]), C1.T @ C1, R, C1.T @ D1_)
    if X is None:
        return None
    D_1 = np.vstack([D11, D21])
    Rt = D_1 @ D_1.T - sla.block_diag(gamma ** 2 * np.eye(nz), np.zeros((ny, ny)))
    Y = _hinf_riccati(A.T, np.vstack([C1, C2]).T, B1 @ B1.T, Rt, B1 @ D_1.T)
    if Y is None:
        return None
    return X, Y


def _spectral_radius_product(X, Y):
    """rho(XY) for X, Y >= 0, as the largest eigenvalue of the symmetric
    X^(1/2) Y X^(1/2) (more accurate than the eigenvalues of XY)."""
    w, V = np.linalg.eigh(X)
    root = (V * np.sqrt(np.clip(w, 0, None))) @ V.T
    return float(np.linalg.eigvalsh(root @ Y @ root).max())


def _riccati_conditions(m, gamma):
    """Whether level ``gamma`` is achievable on the normalized plant ``m``
    (Zhou, Doyle & Glover 1996, Theorem 17.9 / section 17.3 for D11 != 0):
    gamma above the Parrott bound, stabilising X_inf >= 0 and Y_inf >= 0,
    rho(X_inf Y_inf) < gamma^2."""
    sol = _riccati_solutions(m, gamma)
    return sol is not None and _spectral_radius_product(*sol) < gamma ** 2


def hinf_gamma_opt(P: control.StateSpace, nmeas: int, ncon: int, rtol: float = 1e-9) -> float:
    r"""Optimal H-infinity level of a generalized plant by the Riccati existence
    conditions.

    A level :math:`\gamma` is achievable by a stabilising controller
    ``u = K y`` if and only if, on the plant normalised to
    :math:`D_{12}^T D_{12} = I`, :math:`D_{21} D_{21}^T = I` (D22 set aside:
    :math:`\gamma` does not depend on it),

    * :math:`\gamma > \max(\bar\sigma(U_\perp^T D_{11}),\ \bar\sigma(D_{11} V_\perp))`
      (Parrott bound; :math:`U_\perp`, :math:`V_\perp` orthonormal complements
      of the range of :math:`D_{12}` and of the row space of :math:`D_{21}`);
    * the two H-infinity Riccati equations have stabilising solutions
      :math:`X_\infty \succeq 0`, :math:`Y_\infty \succeq 0`;
    * :math:`\rho(X_\infty Y_\infty) < \gamma^2`.

    The level is bisected on these conditions.

    Parameters
    ----------
    P : control.StateSpace
        Continuous-time generalized plant; the last ``ncon`` inputs are the
        controls, the last ``nmeas`` outputs the measurements. D12 must have
        full column rank, D21 full row rank; (A, B2) stabilizable and (C2, A)
        detectable (A itself may be unstable).
    nmeas, ncon : int
        Number of measurements and of controls.
    rtol : float
        Relative width of the final bracket.

    Returns
    -------
    float
        The upper end ``hi`` of the final bracket ``[lo, hi]``: ``hi``
        satisfies the conditions, ``lo`` does not, and ``hi - lo <= rtol * hi``;
        so the true optimum lies in ``[(1 - rtol) hi, hi]``.

    Raises
    ------
    ValueError
        Discrete-time plant, D12 = 0 or rank deficient, D21 rank deficient,
        an unstabilizable or undetectable plant (PBH test, named), rtol not
        in (0, 0.1).
    ArithmeticError
        No level up to 2^60 times the first trial satisfies the conditions
        (e.g. a plant that violates the imaginary-axis rank conditions).

    See Also
    --------
    hinf_synthesis : the central controller at a margin above this level.
    hinf_lmi_gamma : the same optimum by an LMI (a cross-check).

    Notes
    -----
    With :math:`D_{1\bullet} = [D_{11}\ D_{12}]`,
    :math:`D_{\bullet 1} = [D_{11};\ D_{21}]`, :math:`B = [B_1\ B_2]`,
    :math:`C = [C_1;\ C_2]` and the indefinite

    .. math::

        R = D_{1\bullet}^T D_{1\bullet} - \begin{bmatrix}\gamma^2 I & 0\\ 0 & 0\end{bmatrix},
        \qquad
        \tilde R = D_{\bullet 1} D_{\bullet 1}^T - \begin{bmatrix}\gamma^2 I & 0\\ 0 & 0\end{bmatrix},

    :math:`X_\infty` solves
    :math:`A^T X + X A - (X B + C_1^T D_{1\bullet}) R^{-1} (B^T X + D_{1\bullet}^T C_1)
    + C_1^T C_1 = 0` with :math:`A - B R^{-1}(B^T X + D_{1\bullet}^T C_1)`
    Hurwitz, and :math:`Y_\infty` the dual equation in
    :math:`(A^T, C^T, B_1 B_1^T, \tilde R, B_1 D_{\bullet 1}^T)` (Zhou, Doyle
    & Glover 1996, chapter 17; the general case D12'C1 != 0, B1 D21' != 0).
    Each solution of ``scipy.linalg.solve_continuous_are`` is accepted only
    with a relative residual below 1e-8, a Hurwitz closed-loop Hamiltonian
    matrix and eigenvalues above -1e-10 times its largest. The plant is
    first put in balanced coordinates (a state transformation; see
    ``_normalized_plant``). The conditions are monotone in gamma; the
    imaginary-axis rank conditions of the standard problem are assumed.
    """
    if not (0 < rtol < 0.1):
        raise ValueError(f"rtol must be in (0, 0.1), got {rtol!r}")
    m = _normalized_plant(P, nmeas, ncon)
    lo = _parrott_bound(m)
    hi = max(2 * lo, 1.0)
    for _ in range(61):
        if _riccati_conditions(m, hi):
            break
        lo, hi = hi, 2 * hi
    else:
        raise ArithmeticError("no level satisfies the H-infinity Riccati conditions; "
                              "check the imaginary-axis rank conditions of the plant")
    while hi - lo > rtol * hi:
        # geometric steps while the bracket spans decades (gamma may be tiny)
        if lo == 0.0:
            mid = 0.5 * hi
        elif hi > 4 * lo:
            mid = math.sqrt(lo * hi)
        else:
            mid = 0.5 * (lo + hi)
        if _riccati_conditions(m, mid):
            hi = mid
        else:
            lo = mid
    return float(hi)


def _central_controller(m, gamma):
    r"""The central controller of the normalized plant ``m`` at ``gamma`` from
    its Riccati solutions (D11 = 0, D22 set aside), or None when D11 != 0.

    With :math:`X_\infty, Y_\infty` of :func:`_riccati_solutions` (general
    :math:`D_{12}'C_1`, :math:`B_1 D_{21}'`; Zhou, Doyle & Glover 1996, ch. 17):

    .. math::

        F = -(D_{12}'C_1 + B_2'X_\infty), \quad
        L = -(B_1 D_{21}' + Y_\infty C_2'), \quad
        Z = (I - \gamma^{-2} Y_\infty X_\infty)^{-1},

        A_K = A + \gamma^{-2} B_1 B_1' X_\infty + B_2 F
              + Z L (C_2 + \gamma^{-2} D_{21} B_1' X_\infty), \quad
        B_K = -Z L, \quad C_K = F, \quad D_K = 0.

    Computed from the accurate scipy solutions rather than by slycot
    ``sb10fd``, whose controller here carries relative errors near 1e-4 that
    the closed-loop RMS of chapter 8 shows (``tests/test_roundoff.py``)."""
    if np.any(m["D11"]):
        return None
    sol = _riccati_solutions(m, gamma)
    if sol is None:
        return None
    X, Y = sol
    A, B1, B2, C1, C2, D12, D21 = (m[k] for k in ("A", "B1", "B2", "C1", "C2", "D12", "D21"))
    g2 = gamma ** 2
    F = -(D12.T @ C1 + B2.T @ X)
    L = -(B1 @ D21.T + Y @ C2.T)
    Z = np.linalg.inv(np.eye(A.shape[0]) - Y @ X / g2)
    Ak = A + B1 @ B1.T @ X / g2 + B2 @ F + Z @ L @ (C2 + D21 @ B1.T @ X / g2)
    return Ak, -Z @ L, F, np.zeros((B2.shape[1], C2.shape[0]))


def _to_original(m, Ak, Bk, Ck, Dk, nmeas, ncon):
    """A controller of the normalized plant ``m`` in the original units,
    loop-shifted for D22 (``u = K y`` on the plant as given)."""
    Su, Sy, D22 = m["Su"], m["Sy"], m["D22"]
    Bk, Ck, Dk = Bk @ Sy, Su @ Ck, Su @ Dk @ Sy      # original units, u = K0 y0
    # loop shift for D22: y0 = y - D22 u  =>  u = (I + Dk D22)^-1 (Ck xk + Dk y)
    Dl = np.linalg.inv(np.eye(ncon) + Dk @ D22)
    return (Ak - Bk @ D22 @ Dl @ Ck, Bk @ (np.eye(nmeas) - D22 @ Dl @ Dk), Dl @ Ck, Dl @ Dk)


def hinf_synthesis(P: control.StateSpace, nmeas: int, ncon: int, margin: float = 1.01,
                   rtol: float = 1e-9):
    r"""Suboptimal central H-infinity controller, ``u = K y``.

    The optimal level comes from the Riccati existence conditions
    (:func:`hinf_gamma_opt`); the controller is the central one at
    :math:`\gamma = \text{margin}\cdot\gamma_{opt}`, built from the
    Riccati solutions :math:`X_\infty, Y_\infty` of the normalized plant
    (Zhou, Doyle & Glover 1996, ch. 17) and returned in the original units
    with a loop shift for D22 (right at the optimum the central controller is
    singular; a margin of 1 %, as MATLAB's default gamma tolerance, gives a
    well-conditioned loop). Only where those formulas give no controller
    (D11 != 0, or no stabilising Riccati solution at gamma) is the central
    controller taken from slycot's ``sb10fd``.

    Parameters
    ----------
    P : control.StateSpace
        Continuous-time generalized plant (last ``ncon`` inputs the
        controls, last ``nmeas`` outputs the measurements); D22 may be
        nonzero.
    nmeas, ncon : int
        Number of measurements and of controls.
    margin : float
        Level over the optimum, > 1.
    rtol : float
        Bracket tolerance of :func:`hinf_gamma_opt`. Tight by default: the
        central controller's closed-loop RMS can move tens of times a
        relative change of its level, so a loose bracket would let the
        bisection's last step (which round-off can flip) show in the results.

    Returns
    -------
    K : control.StateSpace
        The controller in the original units (n states).
    gamma : float
        ``margin * gamma_opt``, the level K is checked against.
    gamma_opt : float
        :func:`hinf_gamma_opt` of P.

    Raises
    ------
    ValueError
        As :func:`hinf_gamma_opt`; ``margin <= 1``.
    ArithmeticError
        Neither route gives a central controller at gamma (sb10fd fails
        too), or the controller does not stabilise the plant or exceeds
        gamma by more than ``HINF_NORM_RTOL`` (the message gives the
        numbers).

    See Also
    --------
    hinf_gamma_opt, hinf_lmi

    Notes
    -----
    The closed loop :math:`F_l(P, K)` is checked: stable and

    .. math::

        \|F_l(P, K)\|_\infty \le \gamma\,(1 + 10^{-6})

    by ``ab13dd`` (:func:`railvib.norms.hinf_norm`). The controls and
    measurements are scaled to unit D12 columns / D21 rows and the states
    balanced by ``scipy.linalg.matrix_balance`` before either route (gamma
    and the central controller are invariant). The Riccati route comes first
    because sb10fd's controller carries round-off that the chapter-8 RMS
    values show (``tests/test_roundoff.py``; ``tests/test_centralized.py``
    compares the two routes). ``control.hinfsyn`` is not used: the level it
    returns is wrong on some plants, and it is slower.
    """
    if not (math.isfinite(margin) and margin > 1):
        raise ValueError(f"margin must be > 1, got {margin!r}")
    gamma_opt = hinf_gamma_opt(P, nmeas, ncon, rtol)
    gamma = margin * gamma_opt
    m = _normalized_plant(P, nmeas, ncon)
    central = _central_controller(m, gamma)
    if central is not None:
        K = control.ss(*_to_original(m, *central, nmeas, ncon))
        _closed_loop_check(P, K, nmeas, ncon, gamma, "the central controller")
        return K, float(gamma), float(gamma_opt)
    # D11 != 0: slycot's central controller
    A, B1, B2, C1, C2, D11, D12, D21, D22 = _partition(P, nmeas, ncon)
    Su, Sy = _scalings(D12, D21)
    Bs = np.hstack([B1, B2 @ Su])
    Cs = np.vstack([C1, Sy @ C2])
    Ds = np.block([[D11, D12 @ Su], [Sy @ D21, Sy @ D22 @ Su]])
    # Balance the state coordinates (the plant mixes N, V and m/s^2 scales).
    _, (d, _) = sla.matrix_balance(A, permute=False, separate=True)
    Ps = control.ss(A * d[None, :] / d[:, None], Bs / d[:, None], Cs * d[None, :], Ds)
    K = _sb10fd(Ps, nmeas, ncon, gamma)
    if K is None:
        raise ArithmeticError(f"sb10fd finds no central controller at gamma = {gamma:.8g} "
                              f"({margin:g} x gamma_opt = {gamma_opt:.8g})")
    Ak, Bk, Ck, Dk = (np.asarray(M, float) for M in (K.A, K.B, K.C, K.D))
    K = control.ss(Ak, Bk @ Sy, Su @ Ck, Su @ Dk @ Sy)
    _closed_loop_check(P, K, nmeas, ncon, gamma, "the central controller (sb10fd)")
    return K, float(gamma), float(gamma_opt)


__all__ += ["hinf_gamma_opt", "HINF_NORM_RTOL"]


# ---------------------------------------------------------------------------
# H-infinity synthesis by LMI (Scherer, Gahinet & Chilali 1997)
# ---------------------------------------------------------------------------

#: Clarabel settings of the level minimisation and of the solve at a fixed
#: level. The margin t of the latter is absolute and can be as small as 1e-4
#: at 1 % above the optimum on a nearly unstabilisable plant, hence tight gaps.
_LMI_MIN_OPTS = dict(max_threads=1, tol_gap_abs=1e-6, tol_gap_rel=1e-6, tol_feas=1e-8)
_LMI_FIX_OPTS = dict(max_threads=1, tol_gap_abs=1e-8, tol_gap_rel=1e-6, tol_feas=1e-9)
#: Bound on trace(X)/n and trace(Y)/n at a fixed level (normalised plant): the
#: margin t is bounded anyway, but without it the solver drifts to large X, Y.
_LMI_TRACE_BOUND = 1e4


def _lmi_blocks(m, g, X, Y, Bh, Ch, Dh):
    r"""The two halves of the Scherer-Gahinet-Chilali H-infinity LMI on the
    normalised plant ``m`` (D22 = 0), with the variable :math:`\hat A`
    eliminated (it enters only the off-diagonal block between them)."""
    import cvxpy as cp
    A, B1, B2, C1, C2, D11, D12, D21 = (m[k] for k in ("A", "B1", "B2", "C1", "C2", "D11",
                                                       "D12", "D21"))
    nw, nz = B1.shape[1], C1.shape[0]
    Dcl = D11 + D12 @ Dh @ D21
    Gw, Gz = -g * np.eye(nw), -g * np.eye(nz)
    AY = A @ Y + B2 @ Ch
    BY = B1 + B2 @ Dh @ D21
    CY = C1 @ Y + D12 @ Ch
    L_Y = cp.bmat([[AY + AY.T, BY, CY.T], [BY.T, Gw, Dcl.T], [CY, Dcl, Gz]])
    XA = X @ A + Bh @ C2
    XB = X @ B1 + Bh @ D21
    CX = C1 + D12 @ Dh @ C2
    L_X = cp.bmat([[XA + XA.T, XB, CX.T], [XB.T, Gw, Dcl.T], [CX, Dcl, Gz]])
    n = A.shape[0]
    coupling = cp.bmat([[Y, np.eye(n)], [np.eye(n), X]])
    # cvxpy wants the PSD constraints on expressions it can see are symmetric
    return 0.5 * (L_Y + L_Y.T), 0.5 * (L_X + L_X.T), 0.5 * (coupling + coupling.T)


def _lmi_variables(m):
    import cvxpy as cp
    n, ny, nu = m["A"].shape[0], m["C2"].shape[0], m["B2"].shape[1]
    return (cp.Variable((n, n), symmetric=True), cp.Variable((n, n), symmetric=True),
            cp.Variable((n, ny)), cp.Variable((nu, n)), cp.Variable((nu, ny)))


def _solve(prob, opts):
    import warnings
    import cvxpy as cp
    with warnings.catch_warnings():
        # "solution may be inaccurate": accepted, because every controller is
        # checked by its closed-loop norm and the minimised level is a bound
        warnings.simplefilter("ignore", UserWarning)
        try:
            prob.solve(solver="CLARABEL", **opts)
        except cp.error.SolverError as err:
            raise ArithmeticError(f"H-infinity LMI not solved (Clarabel: {err})") from err
    return prob.status


def _lmi_min_level(m):
    """Minimised gamma of the LMI on the normalised plant ``m``."""
    import cvxpy as cp
    X, Y, Bh, Ch, Dh = _lmi_variables(m)
    g = cp.Variable()
    L_Y, L_X, coupling = _lmi_blocks(m, g, X, Y, Bh, Ch, Dh)
    prob = cp.Problem(cp.Minimize(g), [L_Y << 0, L_X << 0, coupling >> 0])
    status = _solve(prob, _LMI_MIN_OPTS)
    if status not in ("optimal", "optimal_inaccurate") or g.value is None:
        raise ArithmeticError(f"H-infinity LMI not solved (Clarabel status {status!r})")
    return float(g.value)


def _lmi_at_level(m, gamma):
    """A well-centred strictly feasible point of the LMI at level ``gamma``:
    maximise t with both halves <= -t I, the coupling >= t I and trace(X),
    trace(Y) <= ``_LMI_TRACE_BOUND`` n. Returns ``(t, point)``; ``t <= 0``:
    the LMI has no strictly feasible point with X, Y in that bound. (Dividing the error outputs by gamma
    to work at unit level looks tidier but costs the solver digits when
    gamma is far from 1.)"""
    import cvxpy as cp
    n = m["A"].shape[0]
    X, Y, Bh, Ch, Dh = _lmi_variables(m)
    t = cp.Variable()
    L_Y, L_X, coupling = _lmi_blocks(m, gamma, X, Y, Bh, Ch, Dh)
    cons = [L_Y << -t * np.eye(L_Y.shape[0]), L_X << -t * np.eye(L_X.shape[0]),
            coupling >> t * np.eye(2 * n),
            cp.trace(X) <= _LMI_TRACE_BOUND * n, cp.trace(Y) <= _LMI_TRACE_BOUND * n]
    prob = cp.Problem(cp.Maximize(t), cons)
    status = _solve(prob, _LMI_FIX_OPTS)
    if status in ("infeasible", "infeasible_inaccurate"):
        return -np.inf, None
    if status not in ("optimal", "optimal_inaccurate") or t.value is None:
        raise ArithmeticError(f"H-infinity LMI not solved (Clarabel status {status!r})")
    point = {k: np.asarray(v.value, float) for k, v in
             (("X", X), ("Y", Y), ("Bh", Bh), ("Ch", Ch), ("Dh", Dh))}
    return float(t.value), dict(point, gamma=float(gamma))


def _lmi_controller(m, point):
    r"""Controller (Ak, Bk, Ck, Dk) of the normalised plant ``m`` (u' = K y',
    D22 = 0) from a strictly feasible LMI point, by the explicit inverse of
    the change of variables (see :func:`hinf_lmi`, Notes)."""
    g = point["gamma"]
    A, B1, B2, C1, C2, D11, D12, D21 = (m[k] for k in ("A", "B1", "B2", "C1", "C2", "D11",
                                                       "D12", "D21"))
    n, nw, nz = A.shape[0], B1.shape[1], C1.shape[0]
    X, Y = 0.5 * (point["X"] + point["X"].T), 0.5 * (point["Y"] + point["Y"].T)
    Bh, Ch, Dh = point["Bh"], point["Ch"], point["Dh"]
    # A-hat: zero the off-diagonal block of the Schur complement
    Dcl = D11 + D12 @ Dh @ D21
    Mrr = np.block([[-g * np.eye(nw), Dcl.T], [Dcl, -g * np.eye(nz)]])
    M1r = np.hstack([B1 + B2 @ Dh @ D21, (C1 @ Y + D12 @ Ch).T])
    M2r = np.hstack([X @ B1 + Bh @ D21, (C1 + D12 @ Dh @ C2).T])
    Ah = (M1r @ np.linalg.solve(Mrr, M2r.T)).T - (A + B2 @ Dh @ C2).T
    # M N' = I - XY, split by its SVD so that M and N have equal singular values
    W, sv, Zt = np.linalg.svd(np.eye(n) - X @ Y)
    M, N = W * np.sqrt(sv), Zt.T * np.sqrt(sv)
    Dk = Dh
    Ck = np.linalg.solve(N, (Ch - Dk @ C2 @ Y).T).T
    Bk = np.linalg.solve(M, Bh - X @ B2 @ Dk)
    rhs = Ah - M @ Bk @ C2 @ Y - X @ B2 @ Ck @ N.T - X @ (A + B2 @ Dk @ C2) @ Y
    Ak = np.linalg.solve(N, np.linalg.solve(M, rhs).T).T
    return Ak, Bk, Ck, Dk


def hinf_lmi_gamma(P: control.StateSpace, nmeas: int, ncon: int) -> float:
    r"""Optimal H-infinity level by LMI: gamma minimised subject to the LMI of
    :func:`hinf_lmi` (no controller built).

    Parameters
    ----------
    P : control.StateSpace
        Generalized plant as for :func:`hinf_lmi`.
    nmeas, ncon : int
        Number of measurements and of controls.

    Returns
    -------
    float
        The minimised level (Clarabel, gap tolerance 1e-6). It is an upper
        estimate of the optimum of :func:`hinf_gamma_opt`: the optimum is an
        infimum at which X or Y grows without bound, so the solver stops
        slightly above it.

    See Also
    --------
    hinf_gamma_opt, hinf_lmi
    """
    return _lmi_min_level(_normalized_plant(P, nmeas, ncon))


def hinf_lmi(P: control.StateSpace, nmeas: int, ncon: int, gamma: float | None = None,
             margin: float = 1.01):
    r"""H-infinity controller by LMI, ``u = K y``; the route of the thesis
    (section 8.4.2).

    One LMI, linear in all its unknowns at a fixed level, characterises every
    controller of the plant's order that reaches the level (the change of
    variables of Scherer, Gahinet & Chilali 1997); the controller is rebuilt
    from its solution explicitly and then checked by its closed-loop norm.

    Parameters
    ----------
    P : control.StateSpace
        Continuous-time generalized plant; the last ``ncon`` inputs are the
        controls, the last ``nmeas`` outputs the measurements. D12 of full
        column rank, D21 of full row rank, (A, B2) stabilizable, (C2, A)
        detectable; A may be unstable and D22 nonzero.
    nmeas, ncon : int
        Number of measurements and of controls.
    gamma : float, optional
        Level to design for. None: the level is minimised by the LMI
        (:func:`hinf_lmi_gamma`) and the controller built at ``margin`` times
        that minimum.
    margin : float
        Used only when ``gamma`` is None; > 1.

    Returns
    -------
    K : control.StateSpace
        Inputs ``y[i]``, outputs ``u[i]``; n states, proper (D_k != 0 in
        general); not the central controller.
    gamma : float
        The level K is checked against: ``gamma`` as given, or ``margin``
        times the minimised level.

    Raises
    ------
    ValueError
        As :func:`hinf_gamma_opt` (discrete plant, D12 / D21 rank, an
        unstabilizable or undetectable plant named by the PBH test); a
        non-positive gamma; ``margin <= 1``.
    ArithmeticError
        No controller reaches ``gamma`` (the LMI has no strictly feasible
        point: "no H-infinity controller at gamma"), or the rebuilt
        controller does not stabilise the plant or its closed-loop norm
        exceeds gamma by more than ``HINF_NORM_RTOL`` (the message gives the
        numbers).

    See Also
    --------
    hinf_lmi_gamma, hinf_synthesis, hinf_gamma_opt

    Notes
    -----
    On the normalised plant (``_normalized_plant``: D12'D12 = I, D21 D21' = I,
    balanced states, D22 = 0 by a loop shift) the closed-loop bounded-real
    LMI at level :math:`\gamma` with
    Lyapunov matrix :math:`\mathcal X = [X, M; M^T, \ast]`,
    :math:`\mathcal X^{-1} = [Y, N; N^T, \ast]` becomes, with

    .. math::

        \hat A = M A_k N^T + M B_k C_2 Y + X B_2 C_k N^T + X (A + B_2 D_k C_2) Y,
        \quad \hat B = M B_k + X B_2 D_k,
        \quad \hat C = C_k N^T + D_k C_2 Y,
        \quad \hat D = D_k,

    linear in :math:`(X, Y, \hat A, \hat B, \hat C, \hat D)`:

    .. math::

        \begin{bmatrix}
        A Y + Y A^T + B_2 \hat C + \hat C^T B_2^T & \ast & \ast & \ast \\
        \hat A + (A + B_2 \hat D C_2)^T & A^T X + X A + \hat B C_2 + C_2^T \hat B^T & \ast & \ast \\
        (B_1 + B_2 \hat D D_{21})^T & (X B_1 + \hat B D_{21})^T & -\gamma I & \ast \\
        C_1 Y + D_{12} \hat C & C_1 + D_{12} \hat D C_2 & D_{11} + D_{12} \hat D D_{21} & -\gamma I
        \end{bmatrix} \prec 0,
        \qquad
        \begin{bmatrix} Y & I \\ I & X \end{bmatrix} \succ 0.

    :math:`\hat A` enters only the off-diagonal block, so it is eliminated:
    the LMI holds for some :math:`\hat A` if and only if the two matrices
    with its first or its second block row and column removed are negative
    definite, and the choice that zeroes the off-diagonal block of the
    Schur complement with respect to the last two blocks makes it hold,
    :math:`\hat A = (M_{1r} M_{rr}^{-1} M_{2r}^T)^T - (A + B_2 \hat D C_2)^T`
    with :math:`M_{1r}`, :math:`M_{2r}` the first and second block rows in
    the last two block columns and :math:`M_{rr}` the last two blocks. At
    the level used, the solver maximises :math:`t` with both halves
    :math:`\preceq -tI`, the coupling :math:`\succeq tI` and
    :math:`\mathrm{tr}\,X, \mathrm{tr}\,Y \le 10^4 n`, which keeps
    :math:`I - XY` away from singular. Then :math:`M N^T = I - XY` is split
    by its SVD :math:`W \Sigma Z^T` as :math:`M = W \Sigma^{1/2}`,
    :math:`N = Z \Sigma^{1/2}`, and

    .. math::

        D_k = \hat D,\quad C_k = (\hat C - D_k C_2 Y) N^{-T},\quad
        B_k = M^{-1} (\hat B - X B_2 D_k),\\
        A_k = M^{-1} (\hat A - M B_k C_2 Y - X B_2 C_k N^T - X (A + B_2 D_k C_2) Y) N^{-T}.

    The controller is transformed back to the original units and
    loop-shifted for D22, :math:`u = (I + D_k D_{22})^{-1}(C_k x_k + D_k y)`.
    Whatever the solver's accuracy, the returned K is checked on the
    original plant: :math:`F_l(P, K)` stable and
    :math:`\|F_l(P, K)\|_\infty \le \gamma (1 + 10^{-6})` by ``ab13dd``.
    Clarabel through cvxpy, one thread.
    """
    if gamma is not None and not (math.isfinite(gamma) and gamma > 0):
        raise ValueError(f"gamma must be positive and finite, got {gamma!r}")
    if gamma is None and not (math.isfinite(margin) and margin > 1):
        raise ValueError(f"margin must be > 1, got {margin!r}")
    m = _normalized_plant(P, nmeas, ncon)
    level = float(gamma) if gamma is not None else margin * _lmi_min_level(m)
    t, point = _lmi_at_level(m, level)
    if not t > 0:
        raise ArithmeticError(f"no H-infinity controller at gamma = {level:.8g} "
                              f"(largest LMI margin {t:.3g} <= 0)")
    Ak, Bk, Ck, Dk = _to_original(m, *_lmi_controller(m, point), nmeas, ncon)
    K = control.ss(Ak, Bk, Ck, Dk,
                   inputs=[f"y[{i}]" for i in range(nmeas)],
                   outputs=[f"u[{i}]" for i in range(ncon)], name="K_lmi")
    _closed_loop_check(P, K, nmeas, ncon, level, "the LMI controller")
    return K, level


__all__ += ["hinf_lmi", "hinf_lmi_gamma"]


# ---------------------------------------------------------------------------
# Designs and closed loops
# ---------------------------------------------------------------------------

def _design(K: control.StateSpace, P, G, weights, method: str, gamma=float("nan"),
            gamma_opt=float("nan"), X=None, Y=None) -> Design:
    """A centralized :class:`~railvib.controllers.design.Design`: the one block
    ``K`` (named StateSpace, inputs ``acc_L, acc_C, acc_R`` in m/s^2, outputs
    ``u_L, u_R`` in N [``V_1..V_3`` in V]; u = K y, no sign flip) and its
    info: ``plant`` (the generalized plant P it was designed on), ``vehicle``
    (the design vehicle, also the evaluation model), ``weights`` (the
    :class:`Weights`), ``method`` (``"h2"``, ``"hinf"`` central from the
    Riccati solutions, or ``"hinf_lmi"``), ``gamma`` (the H-infinity level
    the controller guarantees; nan for H2), ``gamma_opt`` (the optimal level;
    nan for H2), ``X``, ``Y`` (H2 Riccati solutions; None for H-infinity)."""
    return Design(K.name, (K,), info=dict(plant=P, vehicle=G, weights=weights, method=method,
                                          gamma=gamma, gamma_opt=gamma_opt, X=X, Y=Y))


def _named_controller(Ak, Bk, Ck, Dk, u, name):
    return control.ss(Ak, Bk, Ck, Dk, inputs=ACC_OUTPUTS, outputs=u,
                      states=[f"k{i}" for i in range(np.asarray(Ak).shape[0])], name=name)


def h2_design(p: VehicleParams, weights: Weights, piezo_inputs: bool,
              piezo: PiezoParams, config: Configuration, n_modes: int = 2,
              name: str | None = None) -> Design:
    """H2 controller of section 8.3 (constant weights by default, (8.16)-(8.21)).

    ``piezo_inputs=False`` designs with the suspension forces only (the
    "without piezo" rows of Tables 8.1-8.2); the evaluation vehicle is the
    same (its voltage inputs are then left at zero).
    """
    G = design_vehicle(p, piezo, config, n_modes)
    P = generalized_plant(G, weights, piezo_inputs)
    u = _inputs(piezo_inputs)
    Ak, Bk, Ck, Dk, X, Y = h2_synthesis(P, 3, len(u))
    K = _named_controller(Ak, Bk, Ck, Dk, u, name or ("K_H2" + ("_piezo" if piezo_inputs else "")))
    return _design(K, P, G, weights, "h2", X=X, Y=Y)


def hinf_design(p: VehicleParams, weights: Weights, piezo_inputs: bool,
                piezo: PiezoParams, config: Configuration, n_modes: int = 2,
                name: str | None = None, margin: float = 1.01) -> Design:
    """H-infinity controller of section 8.4 (weights :func:`hinf_weights` by
    default). ``piezo_inputs`` False/True gives C_1/C_2 of Table 8.3;
    ``margin``: gamma over gamma_opt (:func:`hinf_synthesis`)."""
    G = design_vehicle(p, piezo, config, n_modes)
    P = generalized_plant(G, weights, piezo_inputs)
    u = _inputs(piezo_inputs)
    K, gamma, gamma_opt = hinf_synthesis(P, 3, len(u), margin)
    Kn = _named_controller(K.A, K.B, K.C, K.D, u, name or ("C_2" if piezo_inputs else "C_1"))
    return _design(Kn, P, G, weights, "hinf", gamma=gamma, gamma_opt=gamma_opt)


def lqg_equivalent(p: VehicleParams, weights: Weights, piezo_inputs: bool,
                   piezo: PiezoParams, config: Configuration,
                   n_modes: int = 2) -> control.StateSpace:
    """The LQG controller (section 6.2 structure,
    :func:`railvib.controllers.lqg.riccati_regulator` and
    :func:`railvib.controllers.lqg.kalman_bucy`) for constant weights: ``Q = C_z'C_z``,
    ``R = D_z'D_z``, ``N = C_z'D_z`` from the error outputs, the filter with
    the track intensity W and sensor noise V. For constant weights it equals
    the H2 controller (section 8.3: LQG is a special case of H2). Named like
    ``Design.controller``."""
    if any(not isinstance(w, (int, float)) for w in weights.W_y + weights.W_u):
        raise ValueError("lqg_equivalent needs constant weights")
    G = design_vehicle(p, piezo, config, n_modes)
    u = _inputs(piezo_inputs)
    iu = [list(G.input_labels).index(s) for s in u]
    iw = [list(G.input_labels).index(s) for s in TRACK_INPUTS]
    reg = [list(G.output_labels).index(s) for s in _REGULATED]
    A = np.asarray(G.A, float)
    B, Bw = np.asarray(G.B, float)[:, iu], np.asarray(G.B, float)[:, iw]
    Wy = np.diag(weights.W_y)
    Wu = np.diag(weights.W_u[:len(u)])
    Cz = np.vstack([Wy @ np.asarray(G.C, float)[reg], np.zeros((len(u), A.shape[0]))])
    Dz = np.vstack([Wy @ np.asarray(G.D, float)[np.ix_(reg, iu)], Wu])
    K_r, _ = riccati_regulator(A, B, Cz.T @ Cz, Dz.T @ Dz, Cz.T @ Dz)
    Cm = np.asarray(G.C, float)[:3]
    Dm = np.asarray(G.D, float)[np.ix_(range(3), iu)]
    K_f, _ = kalman_bucy(A, Bw, Cm, np.asarray(weights.W, float), np.asarray(weights.V, float))
    Ak = A - K_f @ Cm - (B - K_f @ Dm) @ K_r
    return _named_controller(Ak, K_f, -K_r, np.zeros((len(u), 3)), u, "K_LQG_equiv")


def centralized_loop(G: control.StateSpace, controller: control.StateSpace,
               name: str | None = None) -> control.StateSpace:
    """Vehicle ``G`` with a centralized controller (:func:`railvib.controllers.design.close`).

    The controller reads ``acc_L, acc_C, acc_R`` and drives any of ``u_L,
    u_R, V_1..V_3``; inputs it does not drive stay at zero. A proper
    controller (D_k != 0, e.g. from :func:`hinf_lmi`) makes an algebraic
    loop with the vehicle's feedthrough from u to the accelerations, which
    ``close`` solves. Returns inputs ``w_front, w_rear`` (m/s), outputs
    ``acc_L, acc_C, acc_R`` (m/s^2), ``defl_L, defl_R`` (m) and the
    controller outputs (N, V).
    """
    bad = [s for s in controller.input_labels if s not in G.output_labels]
    bad += [s for s in controller.output_labels if s not in G.input_labels]
    if bad:
        raise KeyError(f"controller signals {bad} do not match the vehicle")
    return close(G, Design(controller.name, (controller,)),
                 outputs=OUTPUTS + list(controller.output_labels),
                 name=name or f"G+{controller.name}")


def hinf_lmi_design(p: VehicleParams, weights: Weights, piezo_inputs: bool,
                    piezo: PiezoParams, config: Configuration, n_modes: int = 2,
                    gamma: float | None = None, margin: float = 1.01,
                    name: str | None = None, lmi=None) -> Design:
    """H-infinity controller of section 8.4 by the LMI route of the thesis
    (:func:`hinf_lmi`) on the plant of :func:`hinf_design`.

    ``gamma=None``: ``margin`` times the LMI's own minimised level; else the
    level ``gamma`` (e.g. ``margin * hinf_design(...).gamma_opt`` to compare
    with the central controller at the same level). The controller is proper
    (D_k != 0) and generally not the central one; its closed-loop norm is
    checked against the level (:func:`hinf_lmi`). ``gamma_opt`` of the
    returned :class:`~railvib.controllers.design.Design` is the LMI's minimised level (the level divided
    by ``margin``) when ``gamma`` is None, nan otherwise. ``lmi``: a callable
    with the signature of :func:`hinf_lmi` used instead of it."""
    G = design_vehicle(p, piezo, config, n_modes)
    P = generalized_plant(G, weights, piezo_inputs)
    u = _inputs(piezo_inputs)
    K, level = (lmi or hinf_lmi)(P, 3, len(u), gamma=gamma, margin=margin)
    Kn = _named_controller(K.A, K.B, K.C, K.D, u,
                           name or ("C_2" if piezo_inputs else "C_1") + " (LMI)")
    g_opt = level / margin if gamma is None else float("nan")
    return _design(Kn, P, G, weights, "hinf_lmi", gamma=level, gamma_opt=g_opt)


def design_rms(p: VehicleParams, design: Design) -> dict:
    """RMS of the design's closed loop under the thesis track (exact delayed
    covariance, :func:`railvib.assess.rms`), in the tables' units: %g, mm,
    kN, V."""
    cl = centralized_loop(design.vehicle, design.controller)
    return assess.to_display(assess.rms(cl, p))


def performance_loop(design: Design) -> control.StateSpace:
    """Closed loop of the generalized plant: w = (d_front, d_rear, n_L, n_C,
    n_R) -> z, the system whose H2 / H-infinity norm the design minimises."""
    P = design.plant
    K = design.controller
    ctrl = control.ss(K.A, K.B, K.C, K.D, inputs=MEASUREMENTS, outputs=K.output_labels,
                      states=K.state_labels, name="K")
    z = [s for s in P.output_labels if s.startswith("z_")]
    return close(P, Design("K", (ctrl,)), inputs=DISTURBANCE_INPUTS + NOISE_INPUTS,
                 outputs=z, name="Fl(P,K)")


__all__.append("performance_loop")
