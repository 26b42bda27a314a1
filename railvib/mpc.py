"""MPC based on mixed H2/H-infinity state feedback via LMIs (thesis section 8.5).

PARTIAL, AND NOT YET WORKING. Status: on the thesis model (14 states, 5
inputs, Ts = 1 ms, gamma^2 = 1000) Clarabel stops with NumericalError after
two iterations, with the delta-form congruence below and with the states
scaled by the passive RMS; :meth:`MixedLMI.solve` then raises
ArithmeticError. Not yet tried: rescaling z and w (the weighted outputs
reach ~300 per unit scaled state while the inputs act at ~3), checking
feasibility at larger gamma^2, SCS. What is here: the discrete-time design model (8.38)-(8.41) and the
LMI problem of Theorem 8.5.1, (8.49)-(8.50), as a DPP-parametrised cvxpy
problem (the current state x0 is a Parameter, so the problem compiles once
and each MPC step re-solves it), solved with Clarabel; the resulting gain
``F = Y Q^-1`` (u = F x) and checks of what the theorem guarantees.
What is missing: the receding-horizon simulation on the random track and
hence Table 8.4. The table cannot be reproduced from printed data anyway:
the disturbance bound w-bar of (8.48)-(8.49) is not printed, and at the
printed initial state x0 = 0 (8.53) the LMI's optimum (alpha^2 = gamma^2
w-bar^2) leaves Q and Y free, so the gain is whatever interior point the
solver returns. Input/state constraints (8.51)-(8.52) are not implemented
(the thesis prints no H_j, E_j or bounds for them).

Model (8.38)
------------
The flexible vehicle of :func:`railvib.centralized.design_vehicle` (14
states; the thesis says x in R^12 "as in chapter 5", i.e. one bending mode:
``n_modes=1`` gives that) sampled with zero-order hold at Ts = 1 ms, inputs
``u = [u_L, u_R, V_1, V_2, V_3]`` (8.39) (or the two forces only), track
velocities w (2), outputs ``y = [acc_C, acc_L, acc_R, defl_L, defl_R]``
(8.40) with ``y = C x + D_1u u`` (D_1w = 0), and
``z = [R_LQ^(1/2) u; Q_LQ^(1/2) y]``.

LMIs
----
With ``P = alpha^2 Q^-1`` and ``Y = F Q`` the bounded-real condition K < 0
of (8.46) is, after a congruence with diag(Q, alpha^2 I) and Schur
complements, (8.50):

    [ -Q        0             *     *          ]
    [  0     -a g^2 I         *     *          ]  < 0,   a = alpha^2
    [ AQ+B2Y   a B1          -Q     0          ]
    [ CzQ+DzY  a Dzw          0    -a I        ]

(the thesis splits the z rows into its C_1 and C_2 parts). (8.49), ``x0'
P x0 + gamma^2 w-bar^2 <= alpha^2``, is written as ``[[1, g wbar, x0'],
[g wbar, a, 0], [x0, 0, Q]] >= 0``, which is the printed matrix after
scaling its second row and column by 1/(g wbar).

Delta form: at Ts = 1 ms, A = I + Ts A_d with A_d = (A - I)/Ts, and the
-Q / AQ blocks cancel to ~1e-3 of their size; both Clarabel and SCS fail on
the LMI as written (toolchain notes). With the variables rescaled, Q = Ts Q^,
Y = Ts Y^ (the discrete cost-to-go is 1/Ts times the continuous one), and the
exact congruence on the block rows (x / sqrt(Ts), w, (x+ + x) / Ts, z), the
LMI becomes

    [ -Q^             0          sqrt(Ts) G'   sqrt(Ts) Zr' ]
    [  0           -a g^2 I      a B1d'        a Dzw'       ]  < 0
    [ sqrt(Ts) G    a B1d        G + G'        Zr'          ]
    [ sqrt(Ts) Zr   a Dzw        Zr            -a I         ]

with G = A_d Q^ + (B2/Ts) Y^, B1d = B1/Ts, Zr = Cz Q^ + Dzu Y^: the
continuous bounded-real LMI plus O(sqrt(Ts)) couplings. (8.49) becomes
[[1, g wbar, x0'/sqrt(Ts)], [g wbar, a, 0], [x0/sqrt(Ts), 0, Q^]] >= 0.
F = Y Q^-1 = Y^ Q^^-1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import control

from .centralized import design_vehicle, PIEZO_INPUTS
from .model import CONTROL_INPUTS, TRACK_INPUTS
from .params import VehicleParams
from .piezo import PiezoParams

__all__ = ["MPC_OUTPUTS", "TS", "GAMMA2", "R1", "R2", "Q1", "Q2", "discrete_model",
           "MixedLMI", "mixed_lmi", "MPCStep"]

#: Output order of (8.40).
MPC_OUTPUTS = ["acc_C", "acc_L", "acc_R", "defl_L", "defl_R"]
#: Sampling time of section 8.5.3, s.
TS = 1e-3
#: Tuning of section 8.5.4: gamma^2, r_1 (1/N^2), r_2 (1/V^2), q_1 ((s^2/m)^2), q_2 (1/m^2).
GAMMA2 = 1000.0
R1, R2 = 1e-8, 1e-7
Q1, Q2 = 1 / 0.15 ** 2, 1 / 0.02 ** 2


def discrete_model(p: VehicleParams, Ts: float = TS, piezo_inputs: bool = True,
                   piezo: PiezoParams | None = None, n_modes: int = 2) -> control.StateSpace:
    """ZOH discretisation of the vehicle (8.38): inputs ``u_L, u_R[, V_1..V_3],
    w_front, w_rear``; outputs (8.40) ``acc_C, acc_L, acc_R, defl_L, defl_R``;
    ``dt = Ts``. Raises ValueError for Ts <= 0."""
    if not (math.isfinite(Ts) and Ts > 0):
        raise ValueError(f"Ts must be positive, got {Ts!r}")
    G = design_vehicle(p, piezo, n_modes)
    u = list(CONTROL_INPUTS) + (PIEZO_INPUTS if piezo_inputs else [])
    cols = [list(G.input_labels).index(s) for s in u + TRACK_INPUTS]
    rows = [list(G.output_labels).index(s) for s in MPC_OUTPUTS]
    Gc = control.ss(G.A, np.asarray(G.B)[:, cols], np.asarray(G.C)[rows],
                    np.asarray(G.D)[np.ix_(rows, cols)])
    Gd = control.c2d(Gc, Ts, "zoh")
    return control.ss(Gd.A, Gd.B, Gd.C, Gd.D, Ts, inputs=u + TRACK_INPUTS,
                      outputs=MPC_OUTPUTS, states=list(G.state_labels), name="vehicle_d")


@dataclass
class MPCStep:
    """Result of one LMI solve: gain F (n_u x n, u = F x), alpha^2, Q, Y,
    solver status."""

    F: np.ndarray
    alpha2: float
    Q: np.ndarray
    Y: np.ndarray
    status: str


class MixedLMI:
    """The LMI problem of Theorem 8.5.1 for a discrete model, compiled once.

    Parameters
    ----------
    sysd : discrete StateSpace of :func:`discrete_model` (named inputs).
    gamma2 : gamma^2 of (8.43) (printed 1000).
    r : (r_1, r_2) of (8.54); q : (q_1, q_2) of (8.55).
    wbar : disturbance energy bound w-bar (not printed; required), (m/s) s^0.5.
    eps : strictness margin of (8.50) (the LMI is solved as <= -eps I).

    Call :meth:`solve` with the current state.
    """

    def __init__(self, sysd: control.StateSpace, gamma2: float = GAMMA2,
                 r=(R1, R2), q=(Q1, Q2), wbar: float | None = None, eps: float = 1e-9):
        import cvxpy as cp
        if not isinstance(sysd, control.StateSpace) or sysd.dt in (0, None, True):
            raise ValueError("sysd must be a discrete-time StateSpace with a numeric dt")
        if wbar is None or not (math.isfinite(wbar) and wbar > 0):
            raise ValueError("wbar (disturbance bound of (8.48)) must be given and > 0; "
                             "the thesis does not print it")
        if not (math.isfinite(gamma2) and gamma2 > 0):
            raise ValueError(f"gamma2 must be positive, got {gamma2!r}")
        Ts = float(sysd.dt)
        labels = list(sysd.input_labels)
        iw = [labels.index(s) for s in TRACK_INPUTS]
        iu = [i for i in range(len(labels)) if i not in iw]
        A, B, C, D = (np.asarray(M, float) for M in (sysd.A, sysd.B, sysd.C, sysd.D))
        n, nu = A.shape[0], len(iu)
        B2, B1 = B[:, iu], B[:, iw]
        D1u, D1w = D[:, iu], D[:, iw]
        Rh = np.diag([math.sqrt(r[0])] * 2 + [math.sqrt(r[1])] * (nu - 2))
        Qh = np.diag([math.sqrt(q[0])] * 3 + [math.sqrt(q[1])] * 2)
        Cz = np.vstack([np.zeros((nu, n)), Qh @ C])
        Dzu = np.vstack([Rh, Qh @ D1u])
        Dzw = np.vstack([np.zeros((nu, 2)), Qh @ D1w])
        nz = Cz.shape[0]
        # input scaling u = Su us (unit columns of Dzu): N and V differ by 1e3
        Su = np.diag(1 / np.linalg.norm(Dzu, axis=0))
        self._Su = Su
        # state scaling: balance the continuous-like matrix for conditioning
        Ad = (A - np.eye(n)) / Ts
        # x = T xs with T the state RMS of the passive vehicle under unit white
        # noise on the track inputs (continuous-time surrogate A_d, B1/Ts):
        # makes the scaled states O(1).
        Pc = sla.solve_continuous_lyapunov(Ad, -(B1 / Ts) @ (B1 / Ts).T)
        s = np.sqrt(np.clip(np.diag(Pc), 1e-300, None))
        T, Ti = np.diag(s), np.diag(1 / s)
        self._T = T
        Ads, Bds, B1ds = Ti @ Ad @ T, Ti @ B2 @ Su / Ts, Ti @ B1 / Ts
        Czs = Cz @ T
        self.Ts, self.n, self.nu = Ts, n, nu
        self.gamma2, self.wbar = float(gamma2), float(wbar)
        self.A, self.B1, self.B2, self.Cz, self.Dzu, self.Dzw = A, B1, B2, Cz, Dzu, Dzw

        Q = cp.Variable((n, n), symmetric=True)
        Y = cp.Variable((nu, n))
        a = cp.Variable(nonneg=True)
        x0 = cp.Parameter(n)
        g = math.sqrt(gamma2)
        rt = math.sqrt(Ts)
        Gm = Ads @ Q + Bds @ Y
        Zr = Czs @ Q + Dzu @ Su @ Y
        I2, Iz = np.eye(2), np.eye(nz)
        Z = lambda r_, c_: np.zeros((r_, c_))
        # congruence of (8.50): rows (x, w, (x+ + x)/sqrt(Ts), sqrt(Ts) z)
        # Delta-form congruence of (8.50) with Q = Ts Qh, Y = Ts Yh (module doc):
        # rows x/sqrt(Ts), w, (x+ + x)/Ts, z.
        M = cp.bmat([
            [-Q, Z(n, 2), rt * Gm.T, rt * Zr.T],
            [Z(2, n), -a * gamma2 * I2, a * B1ds.T, a * Dzw.T],
            [rt * Gm, a * B1ds, Gm + Gm.T, Zr.T],
            [rt * Zr, a * Dzw, Zr, -a * Iz]])
        # (8.49) with Q = Ts Qh, x0 row scaled by 1/sqrt(Ts):
        x0s = cp.reshape(Ti @ x0, (n, 1), order="C") / rt
        N = cp.bmat([[np.ones((1, 1)), g * wbar * np.ones((1, 1)), x0s.T],
                     [g * wbar * np.ones((1, 1)), cp.reshape(a, (1, 1), order="C"), Z(1, n)],
                     [x0s, Z(n, 1), Q]])
        size = M.shape[0]
        cons = [0.5 * (M + M.T) << -eps * np.eye(size), 0.5 * (N + N.T) >> 0,
                Q >> eps * np.eye(n)]
        self._x0, self._Q, self._Y, self._a = x0, Q, Y, a
        self.problem = cp.Problem(cp.Minimize(a), cons)
        if not self.problem.is_dcp(dpp=True):
            raise RuntimeError("mixed LMI problem is not DPP")

    def solve(self, x0) -> MPCStep:
        """Solve for the current state ``x0`` (shape (n,), SI); returns
        :class:`MPCStep` with F in the original state coordinates. Raises
        ArithmeticError if Clarabel does not reach an optimal solution."""
        import cvxpy as cp
        x0 = np.asarray(x0, float).reshape(-1)
        if x0.shape != (self.n,):
            raise ValueError(f"x0 must have shape ({self.n},), got {x0.shape}")
        self._x0.value = x0
        try:
            self.problem.solve(solver=cp.CLARABEL, max_threads=1, tol_gap_abs=1e-6,
                               tol_gap_rel=1e-6, tol_feas=1e-6)
        except cp.error.SolverError as exc:
            raise ArithmeticError(f"Clarabel failed on the mixed H2/Hinf LMI: {exc}") from exc
        status = self.problem.status
        if status not in ("optimal",):
            raise ArithmeticError(f"mixed H2/Hinf LMI not solved: {status}")
        Qs, Ys = self._Q.value, self._Y.value
        Fs = np.linalg.solve(Qs.T, Ys.T).T           # F_s = Y Q^-1 in scaled states
        F = self._Su @ Fs @ np.linalg.inv(self._T)
        Q = self.Ts * self._T @ Qs @ self._T.T
        return MPCStep(F, float(self._a.value), Q, self.Ts * self._Su @ Ys @ self._T.T, status)

    def closed_loop(self, F: np.ndarray) -> control.StateSpace:
        """Discrete closed loop w -> z for u = F x (A + B2 F, B1, Cz + Dzu F, Dzw)."""
        return control.ss(self.A + self.B2 @ F, self.B1, self.Cz + self.Dzu @ F,
                          self.Dzw, self.Ts)


def mixed_lmi(p: VehicleParams, wbar: float, piezo_inputs: bool = True,
              piezo: PiezoParams | None = None, n_modes: int = 2, Ts: float = TS,
              gamma2: float = GAMMA2) -> MixedLMI:
    """:class:`MixedLMI` for the thesis model and tuning of section 8.5.4."""
    return MixedLMI(discrete_model(p, Ts, piezo_inputs, piezo, n_modes), gamma2,
                    wbar=wbar)
