"""Weights of the centralized H2 and H-infinity designs (thesis sections 8.3-8.4).

The weighting blocks of the generalized plant of Fig. 8.5: ``W_y`` on the
regulated outputs of (8.19), ``W_u`` on the controls of (8.14), and the
intensities ``W`` of the track velocities (8.16) and ``V`` of the sensor
noise (8.17), whose square roots scale the unit-intensity exogenous inputs,
``W_d = W^(1/2)`` (8.22) and ``W_n = V^(1/2)`` (8.23). A :class:`Weights`
holds one set; the factories give the thesis's sets:

* :func:`constant_weights`: constant gains of section 8.3.1, (8.16)-(8.21);
* :func:`dynamic_weights`: the frequency-dependent input weights of the H2
  design of section 8.3.2, (8.25)-(8.27);
* :func:`hinf_weights`: the H-infinity weights of section 8.4.1,
  (8.33)-(8.37);

the dynamic ones built from :func:`second_order_weight`, the second-order
form of (8.26), (8.27), (8.35)-(8.37). The printed gains are data here
(:data:`Q_Y_GAINS`, :data:`R_GAINS`, :data:`H2_DYNAMIC_TEXT`,
:data:`H2_DYNAMIC_CAPTION`, :data:`HINF_TEXT`, :data:`HINF_CAPTION`). The
plant they weight is built by
:func:`railvib.controllers.generalized_plant.generalized_plant`.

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

Units: SI throughout (N, V, m, m/s^2). Frequencies in the weight factories
are given in Hz, as printed, and converted to rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import control

from .lqg import track_process_noise
from ..params import VehicleParams

__all__ = ["ACCELEROMETER_NOISE_INTENSITY", "design_track_intensity", "Q_Y_GAINS", "R_GAINS",
           "Weights", "constant_weights", "second_order_weight", "H2_DYNAMIC_TEXT",
           "H2_DYNAMIC_CAPTION", "HINF_TEXT", "HINF_CAPTION", "dynamic_weights", "hinf_weights"]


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
