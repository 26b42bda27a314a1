"""MPC based on mixed H2/H-infinity state feedback via LMIs (thesis section 8.5).

What is here
------------
* :func:`discrete_model`: the sampled vehicle (8.38)-(8.41).
* :class:`MixedLMI`: the LMI problem of Theorem 8.5.1, (8.49)-(8.50), as a
  DPP cvxpy problem compiled once (the current state is a Parameter) and
  solved by Clarabel, with an independent eigenvalue check of every returned
  point (:meth:`MixedLMI.verify`).
* :func:`central_gain`: the Riccati solution the LMI approaches (used to
  precondition the LMI and as a cross-check).
* :func:`simulate_mpc`: the receding-horizon loop (:class:`RecedingLaw`) on
  the sampled model driven by the seeded random track of
  :func:`railvib.track.random_track`, run by the one sampled simulator
  :func:`railvib.controllers.sampled.simulate`; :func:`simulate_fixed` the
  fast (modal) route of a fixed gain.
* :func:`delayed_covariance`, :func:`sampled_rms`: the exact stationary RMS of a
  fixed-gain discrete loop under the delayed track (Stein analogue of
  :func:`railvib.assess.rms`).
* :func:`fixed_gain`: the fixed-gain reading of the receding horizon (Table
  8.4 is computed from it in ``railvib.thesis.ch8``).

Model (8.38)
------------
The flexible vehicle of :func:`railvib.controllers.centralized.design_vehicle` (two
bending modes, 14 states, the model of the rest of chapter 8) sampled with a
zero-order hold at Ts = 1 ms. The thesis writes x in R^12 "as for the
flexible model of chapter 5", but its chapter-5 model has 16 states in its
own count (A_r 12x12 plus A_f 4x4, (4.59)); ``n_modes=1`` gives 12 states
here (chapter 8 shows how little Table 8.4 moves with it). Inputs ``u = [u_L, u_R, V_1,
V_2, V_3]`` (8.39) (or the forces only), track velocities w (2), outputs
``y = [acc_C, acc_L, acc_R, defl_L, defl_R]`` (8.40) with ``y = C x + D_1u
u`` (D_1w = 0), ``z = [R_LQ^(1/2) u; Q_LQ^(1/2) y]`` with R_LQ (8.54),
Q_LQ (8.55) and the tuning of section 8.5.4.

Structure of the optimisation
-----------------------------
(8.50) is the Schur form of the discrete bounded-real inequality K < 0
(8.46)-(8.47) for ``P = alpha^2 Q^-1``, ``F = Y Q^-1``; (8.49) says
``x0' P x0 + gamma^2 wbar^2 <= alpha^2`` (its second row and column are
scaled here by 1/(gamma wbar): ``[[1, g wbar, x0'], [g wbar, a, 0], [x0, 0,
Q]] >= 0``, a = alpha^2, which also stays valid at wbar = 0).

(8.50) is homogeneous of degree one in (a, Q, Y). Substituting ``Q = a Q~,
Y = a Y~`` shows that the problem is *exactly* ``alpha^2 = gamma^2 wbar^2 +
min x0' P x0`` over all P = Q~^-1 satisfying the bounded-real LMI at a = 1.
Consequences used below:

* the gain F = Y Q^-1 does not depend on wbar, nor on the length of x0
  (only on its direction); wbar only shifts alpha^2. Hence wbar needs no
  calibration: it is an argument (default 0) that changes alpha^2 alone.
* every P feasible for (8.50) exceeds the stabilising solution P_inf of the
  state-feedback H-infinity Riccati equation at level gamma (the cost of
  any admissible gain bounds the game's value from above), and P_inf is the
  infimum; so for every x0 != 0 the optimum tends to x0' P_inf x0 and the
  gain to the central gain F_inf of :func:`central_gain`: the
  receding-horizon law is a fixed gain up to solver tolerance and to
  near-degenerate directions of the state (chapter 8 measures the
  difference along a record). Whether the printed gamma^2 = 1000 is
  feasible is decided by the lowest achievable level, :func:`gamma_min`
  (chapter 8 computes it).
* at the printed x0 = 0 (8.53) the optimum alpha^2 = gamma^2 wbar^2 leaves
  Q and Y free (any admissible gain is optimal); since u = F x0 = 0 there,
  :func:`simulate_mpc` makes its first solve at the first nonzero state.

Numerics (why the LMI as written fails and what makes it solve)
---------------------------------------------------------------
At Ts = 1 ms, A = I + Ts A_d: in (8.50) the -Q and A Q blocks cancel to
a small fraction of their size and both Clarabel and SCS fail. Three exact
changes make Clarabel converge (``benchmarks/bench_mpc.py`` times a solve):

1. Delta form. With A_d = (A - I)/Ts, B_2d = B_2/Ts, B_1d = B_1/Ts, the
   variables Q = Ts Q^, Y = Ts Y^ (the discrete cost-to-go is 1/Ts times the
   continuous one) and the congruence on the block rows (x/sqrt(Ts), w,
   (x+ + x)/Ts, z) (add the first block row/column to the third, then
   scale), (8.50) becomes::

       [ -Q^             0          sqrt(Ts) G'   sqrt(Ts) Zr' ]
       [  0           -a g^2 I      a B1d'        a Dzw'       ]  < 0
       [ sqrt(Ts) G    a B1d        G + G'        Zr'          ]
       [ sqrt(Ts) Zr   a Dzw        Zr            -a I         ]

   with G = A_d Q^ + B_2d Y^, Zr = Cz Q^ + Dzu Y^: the continuous
   bounded-real LMI plus O(sqrt(Ts)) couplings; (8.49) becomes
   ``[[1, g wbar, x0'/sqrt(Ts)], [g wbar, a, 0], [x0/sqrt(Ts), 0, Q^]] >= 0``.
2. State and input scaling. Diagonal scaling of the states (passive RMS) is
   not enough: the optimal Q^ stays badly conditioned in those
   coordinates and Clarabel still stops with NumericalError. The states are
   therefore changed by the full congruence x = T xs with
   ``T = (Ts P_inf)^(-1/2)`` (P_inf from the Riccati equation), so
   the optimal Q^ is near the identity; the inputs are scaled to unit
   columns of Dzu (N and V differ by 1e3 in weight).
3. Normalisation. The problem is scaled by ``c^2 = 1 / (x0' P_inf x0 +
   gamma^2 wbar^2)`` (x0 -> c x0, wbar -> c wbar: alpha^2 -> c^2 alpha^2,
   Q, Y -> c^2 Q, c^2 Y, F unchanged), so the optimal a is ~1 whatever the
   size of the state.

Strictness: (8.50) is imposed as <= -margin I (margin 1e-5 in the scaled
coordinates) because the solver's tolerance (1e-7) would otherwise let the
returned point sit just outside the open set. :meth:`MixedLMI.verify`
rebuilds both LMIs in numpy from the returned (alpha^2, Q, Y) in the
original units and checks them by eigenvalues, plus closed-loop stability,
the H-infinity norm < gamma (``control.linfnorm``) and x0'Px0 + gamma^2
wbar^2 <= alpha^2. ``form="reduced"`` solves the equivalent a = 1 problem
(min t, ``[[t, x0'], [x0, Q~]] >= 0``) instead of the literal one; both give
the same gain.

Input/state constraints (8.51)-(8.52) are not implemented here: the thesis
prints no H_j, E_j or bounds for them (:mod:`railvib.controllers.mpc_constrained`
adds them, with chosen bounds, beyond the thesis).

Receding horizon and cost
-------------------------
:func:`simulate_mpc` re-solves every ``every`` samples; ``every=1`` is the
thesis's per-sample law, one LMI solve per sample
(``benchmarks/bench_mpc.py`` times a solve; chapter 8 runs the law). Chapter
8 compares it with :func:`simulate_fixed`, the gain of :func:`fixed_gain`
held on the same track, and ``tests/test_mpc_receding.py`` holds the two
within a stated tolerance: re-solving changes the gain little along a
record, so Table 8.4 is computed from the fixed gain of :func:`fixed_gain`
(one LMI solve per row) by the exact covariance of :func:`sampled_rms`.

Delayed covariance (discrete)
-----------------------------
For ``x(k+1) = A_cl x(k) + B_f w(k) + B_r w(k - d)`` with white w of
variance s^2 per sample, the stationary covariance is ``s^2 (P_ff + P_rr +
A_cl^d X + X' A_cl^d')`` with Stein equations ``P_ff = A_cl P_ff A_cl' +
B_f B_f'`` (likewise P_rr) and ``X = A_cl X A_cl' + B_f B_r'``: the front
sample at k - 1 - j - d meets the rear sample at k - 1 - j. d =
round(tau / Ts) (345 samples for tau = 0.34545 s), the delay the sampled
track of :func:`railvib.track.random_track` carries; s^2 = q / Ts with the
intensity q of :func:`railvib.track.white_noise_intensity`.

Units: SI (N, V, m, m/s, m/s^2, s); :func:`sampled_rms`
return the table's display units (%g, mm, kN, V).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import control

from .. import assess
from ..assess import to_display
from .centralized import design_vehicle, PIEZO_INPUTS
from . import sampled
from .design import Design, close, state_feedback
from ..model import CONTROL_INPUTS, TRACK_INPUTS
from ..params import VehicleParams
from ..actuators.piezo import PiezoParams
from ..actuators.placement import Configuration
from ..track import random_track, white_noise_intensity

__all__ = ["MPC_OUTPUTS", "TS", "GAMMA2", "R1", "R2", "Q1", "Q2", "LMIError",
           "discrete_model", "weighted_plant", "central_gain", "gamma_min",
           "MixedLMI", "mixed_lmi", "MPCStep", "delayed_covariance", "sampled_rms",
           "sampled_loop", "simulate_fixed", "record_rms", "simulate_mpc", "RecedingLaw", "MPCRun", "fixed_gain",
           "representative_state", "fixed_gain_design", "SOLVER_OPTIONS"]

#: Output order of (8.40).
MPC_OUTPUTS = ["acc_C", "acc_L", "acc_R", "defl_L", "defl_R"]
#: Sampling time of section 8.5.3, s.
TS = 1e-3
#: gamma^2 of (8.43), tuning of section 8.5.4.
GAMMA2 = 1000.0
#: Input weights r_1 (1/N^2) and r_2 (1/V^2) of (8.54), tuning of section 8.5.4.
R1, R2 = 1e-8, 1e-7
#: Output weights q_1 ((s^2/m)^2) and q_2 (1/m^2) of (8.55), tuning of section 8.5.4.
Q1, Q2 = 1 / 0.15 ** 2, 1 / 0.02 ** 2

#: Clarabel's settings for every LMI of the MPC modules (one thread; gap and
#: feasibility tolerances of 1e-7).
SOLVER_OPTIONS = dict(max_threads=1, tol_gap_abs=1e-7, tol_gap_rel=1e-7, tol_feas=1e-7)


class LMIError(ArithmeticError):
    """The mixed H2/H-infinity LMI was not solved, or its solution failed
    the independent check."""


def discrete_model(p: VehicleParams, piezo: PiezoParams, config: Configuration,
                   Ts: float = TS, piezo_inputs: bool = True,
                   n_modes: int = 2) -> control.StateSpace:
    """ZOH discretisation of the vehicle (8.38): inputs ``u_L, u_R[, V_1..V_3],
    w_front, w_rear``; outputs (8.40) ``acc_C, acc_L, acc_R, defl_L, defl_R``;
    ``dt = Ts``. Raises ValueError for Ts <= 0."""
    if not (isinstance(Ts, (int, float)) and math.isfinite(Ts) and Ts > 0):
        raise ValueError(f"Ts must be positive, got {Ts!r}")
    G = design_vehicle(p, piezo, config, n_modes)
    u = list(CONTROL_INPUTS) + (PIEZO_INPUTS if piezo_inputs else [])
    cols = [list(G.input_labels).index(s) for s in u + TRACK_INPUTS]
    rows = [list(G.output_labels).index(s) for s in MPC_OUTPUTS]
    Gc = control.ss(G.A, np.asarray(G.B)[:, cols], np.asarray(G.C)[rows],
                    np.asarray(G.D)[np.ix_(rows, cols)])
    Gd = control.c2d(Gc, Ts, "zoh")
    return control.ss(Gd.A, Gd.B, Gd.C, Gd.D, Ts, inputs=u + TRACK_INPUTS,
                      outputs=MPC_OUTPUTS, states=list(G.state_labels), name="vehicle_d")


@dataclass(frozen=True)
class _Plant:
    """Matrices of (8.38) with the z of section 8.5.4."""

    A: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    C: np.ndarray
    D1u: np.ndarray
    Cz: np.ndarray
    Dzu: np.ndarray
    Dzw: np.ndarray
    Ts: float
    inputs: tuple
    states: tuple
    outputs: tuple = tuple(MPC_OUTPUTS)


def weighted_plant(sysd: control.StateSpace, r=(R1, R2), q=(Q1, Q2)) -> _Plant:
    """Split a :func:`discrete_model` into (8.38)'s A, B_1 (track), B_2
    (controls), C, D_1u and build ``z = [R_LQ^(1/2) u; Q_LQ^(1/2) y]`` with
    R_LQ = diag(r_1, r_1, r_2, r_2, r_2) (8.54), Q_LQ = diag(q_1, q_1, q_1,
    q_2, q_2) (8.55). Raises ValueError for a continuous system, missing
    track inputs, D_1w != 0 or non-positive weights."""
    if not isinstance(sysd, control.StateSpace) or sysd.dt in (0, None, True):
        raise ValueError("sysd must be a discrete-time StateSpace with a numeric dt")
    labels = list(sysd.input_labels)
    if any(s not in labels for s in TRACK_INPUTS):
        raise ValueError(f"sysd needs the track inputs {TRACK_INPUTS}")
    if list(sysd.output_labels) != MPC_OUTPUTS:
        raise ValueError(f"sysd outputs must be {MPC_OUTPUTS}")
    for name, v in (("r", r), ("q", q)):
        if len(v) != 2 or not all(math.isfinite(x) and x > 0 for x in v):
            raise ValueError(f"{name} must be two positive weights, got {v!r}")
    iw = [labels.index(s) for s in TRACK_INPUTS]
    iu = [i for i in range(len(labels)) if i not in iw]
    A, B, C, D = (np.asarray(M, float) for M in (sysd.A, sysd.B, sysd.C, sysd.D))
    n, nu = A.shape[0], len(iu)
    if np.any(D[:, iw] != 0):
        raise ValueError("D_1w must be zero (the outputs (8.40) do not feed through the track)")
    Rh = np.diag([math.sqrt(r[0])] * min(nu, 2) + [math.sqrt(r[1])] * (nu - 2))
    Qh = np.diag([math.sqrt(q[0])] * 3 + [math.sqrt(q[1])] * 2)
    Cz = np.vstack([np.zeros((nu, n)), Qh @ C])
    Dzu = np.vstack([Rh, Qh @ D[:, iu]])
    return _Plant(A, B[:, iw], B[:, iu], C, D[:, iu], Cz, Dzu,
                  np.zeros((Cz.shape[0], 2)), float(sysd.dt),
                  tuple(labels[i] for i in iu), tuple(sysd.state_labels))


def _central(pl: _Plant, gamma2: float):
    """Stabilising solution of the state-feedback H-infinity Riccati equation
    at level gamma^2 and the central gain, or None if gamma is not achievable.

    ``P = A' Pi A + Cz'Cz - (A' Pi B2 + Cz'Dzu)(Dzu'Dzu + B2' Pi B2)^-1 (.)'``
    with ``Pi = (P^-1 - B1 B1'/gamma^2)^-1``, ``F = -(Dzu'Dzu + B2' Pi B2)^-1
    (B2' Pi A + Dzu'Cz)``; solved as the indefinite DARE of the game
    (B = [B2, B1], R = diag(Dzu'Dzu, -gamma^2 I)).
    """
    A, B1, B2, Cz, Dzu = pl.A, pl.B1, pl.B2, pl.Cz, pl.Dzu
    n = A.shape[0]
    Bb = np.hstack([B2, B1])
    R = sla.block_diag(Dzu.T @ Dzu, -gamma2 * np.eye(B1.shape[1]))
    S = np.hstack([Cz.T @ Dzu, np.zeros((n, B1.shape[1]))])
    try:
        P = sla.solve_discrete_are(A, Bb, Cz.T @ Cz, R, s=S)
    except (np.linalg.LinAlgError, ValueError):
        return None
    P = 0.5 * (P + P.T)
    if not np.all(np.isfinite(P)) or np.linalg.eigvalsh(P).min() <= 0:
        return None
    if np.linalg.eigvalsh(gamma2 * np.eye(B1.shape[1]) - B1.T @ P @ B1).min() <= 0:
        return None
    Pi = np.linalg.inv(np.linalg.inv(P) - B1 @ B1.T / gamma2)
    Pi = 0.5 * (Pi + Pi.T)
    Ru = Dzu.T @ Dzu + B2.T @ Pi @ B2
    F = -np.linalg.solve(Ru, B2.T @ Pi @ A + Dzu.T @ Cz)
    if np.abs(np.linalg.eigvals(A + B2 @ F)).max() >= 1:
        return None
    G = A.T @ Pi @ B2 + Cz.T @ Dzu
    res = A.T @ Pi @ A + Cz.T @ Cz - G @ np.linalg.solve(Ru, G.T) - P
    if not np.linalg.norm(res) <= 1e-8 * np.linalg.norm(P):
        return None
    return F, P


def central_gain(sysd: control.StateSpace, gamma2: float = GAMMA2, r=(R1, R2),
                 q=(Q1, Q2)):
    """Central state-feedback H-infinity gain at level gamma^2, ``(F, P)``
    with u = F x and P the stabilising solution of the state-feedback
    H-infinity Riccati equation: the infimum of the LMI set of (8.50) and the limit of
    its gain (module doc). Raises ValueError if gamma^2 is not achievable."""
    if not (math.isfinite(gamma2) and gamma2 > 0):
        raise ValueError(f"gamma2 must be positive, got {gamma2!r}")
    out = _central(weighted_plant(sysd, r, q), float(gamma2))
    if out is None:
        raise ValueError(f"gamma^2 = {gamma2:g} is not achievable by state feedback "
                         f"(see gamma_min)")
    return out


def gamma_min(sysd: control.StateSpace, r=(R1, R2), q=(Q1, Q2), rtol: float = 1e-3) -> float:
    """Lowest achievable H-infinity level gamma (not squared) of the
    state-feedback problem, by bisection on the solvability of its Riccati
    equation (:func:`central_gain`)."""
    pl = weighted_plant(sysd, r, q)
    hi = 1.0
    while _central(pl, hi ** 2) is None:
        hi *= 2
        if hi > 1e8:
            raise ArithmeticError("no achievable gamma found")
    lo = 0.0
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        if _central(pl, mid ** 2) is None:
            lo = mid
        else:
            hi = mid
    return hi


@dataclass
class MPCStep:
    """Result of one LMI solve, in the thesis's variables and SI units.

    F : gain (n_u x n), u = F x.  alpha2 : alpha^2 of (8.49).
    Q, Y : the LMI variables (Q = alpha^2 P^-1, Y = F Q).  P : alpha^2 Q^-1.
    x0 : the state it was solved at.  wbar : the disturbance bound used.
    status, iterations, seconds : solver report.
    """

    F: np.ndarray
    alpha2: float
    Q: np.ndarray
    Y: np.ndarray
    P: np.ndarray
    x0: np.ndarray
    wbar: float
    status: str
    iterations: int
    seconds: float


class MixedLMI:
    """The LMI problem of Theorem 8.5.1 for a discrete model, compiled once.

    Parameters
    ----------
    sysd : StateSpace
        Discrete model of :func:`discrete_model` (named inputs).
    gamma2 : float
        gamma^2 of (8.43); default the printed tuning, :data:`GAMMA2`.
    r : tuple of float
        ``(r_1, r_2)`` of (8.54).
    q : tuple of float
        ``(q_1, q_2)`` of (8.55).
    wbar : float
        Disturbance bound of (8.48), ``||w||_2 <= wbar`` (m/s); not printed.
        It changes alpha^2 only, never the gain (module doc). Default 0.
    margin : float
        Strictness margin of (8.50) in the scaled coordinates.
    form : str
        ``"thesis"`` (variables alpha^2, Q, Y of (8.49)-(8.50)) or
        ``"reduced"`` (the equivalent alpha = 1 problem, module doc).

    Raises
    ------
    ValueError
        For invalid arguments or an unachievable gamma^2.

    Notes
    -----
    Call :meth:`solve` with the current state.
    """

    def __init__(self, sysd: control.StateSpace, gamma2: float = GAMMA2,
                 r=(R1, R2), q=(Q1, Q2), wbar: float = 0.0, margin: float = 1e-5,
                 form: str = "thesis"):
        import cvxpy as cp
        pl = weighted_plant(sysd, r, q)
        if not (isinstance(wbar, (int, float)) and math.isfinite(wbar) and wbar >= 0):
            raise ValueError(f"wbar (disturbance bound of (8.48)) must be finite and "
                             f">= 0, got {wbar!r}")
        if not (math.isfinite(gamma2) and gamma2 > 0):
            raise ValueError(f"gamma2 must be positive, got {gamma2!r}")
        if not (math.isfinite(margin) and 0 < margin < 1e-2):
            raise ValueError(f"margin must be in (0, 1e-2), got {margin!r}")
        if form not in ("thesis", "reduced"):
            raise ValueError(f"form must be 'thesis' or 'reduced', got {form!r}")
        F_inf, P_inf = central_gain(sysd, gamma2, r, q)
        self.plant, self.form = pl, form
        self.gamma2, self.wbar, self.margin = float(gamma2), float(wbar), float(margin)
        self.F_inf, self.P_inf = F_inf, P_inf
        Ts = pl.Ts
        n, nu, nz = pl.A.shape[0], pl.B2.shape[1], pl.Cz.shape[0]
        self.Ts, self.n, self.nu, self.nz = Ts, n, nu, nz
        # compatibility aliases
        self.A, self.B1, self.B2 = pl.A, pl.B1, pl.B2
        self.Cz, self.Dzu, self.Dzw = pl.Cz, pl.Dzu, pl.Dzw

        # scalings (module doc, "Numerics")
        Su = np.diag(1 / np.linalg.norm(pl.Dzu, axis=0))
        lam, V = np.linalg.eigh(Ts * P_inf)
        T = V @ np.diag(lam ** -0.5) @ V.T
        Ti = V @ np.diag(lam ** 0.5) @ V.T
        self._Su, self._T, self._Ti = Su, T, Ti
        self._Ads = Ti @ ((pl.A - np.eye(n)) / Ts) @ T
        self._Bds = Ti @ (pl.B2 / Ts) @ Su
        self._B1ds = Ti @ (pl.B1 / Ts)
        self._Czs = pl.Cz @ T
        self._Dzus = pl.Dzu @ Su

        Q = cp.Variable((n, n), symmetric=True)
        Y = cp.Variable((nu, n))
        a = cp.Variable(nonneg=True)           # alpha^2 (thesis) or t (reduced)
        x0 = cp.Parameter(n)                   # scaled, normalised state / sqrt(Ts)
        gw = cp.Parameter(nonneg=True)         # gamma * wbar, normalised
        ar = a if form == "thesis" else 1.0
        M = self._lmi_850(Q, Y, ar, cp)
        x0c = cp.reshape(x0, (n, 1), order="C")
        one = np.ones((1, 1))
        if form == "thesis":
            N = cp.bmat([[one, cp.reshape(gw, (1, 1), order="C"), x0c.T],
                         [cp.reshape(gw, (1, 1), order="C"), cp.reshape(a, (1, 1), order="C"),
                          np.zeros((1, n))],
                         [x0c, np.zeros((n, 1)), Q]])
        else:
            N = cp.bmat([[cp.reshape(a, (1, 1), order="C"), x0c.T], [x0c, Q]])
        size = M.shape[0]
        cons = [0.5 * (M + M.T) << -margin * np.eye(size), 0.5 * (N + N.T) >> 0]
        self._x0, self._gw, self._Q, self._Y, self._a = x0, gw, Q, Y, a
        self.problem = cp.Problem(cp.Minimize(a), cons)
        if not self.problem.is_dcp(dpp=True):
            raise RuntimeError("mixed LMI problem is not DPP")

    @property
    def scaling(self) -> tuple:
        """``(T, Ti, Su)``: the state scaling ``x = T x_s`` (``Ti`` its inverse,
        from ``Ts P_inf``) and the input scaling ``u = Su u_s`` the LMI is
        posed in (module doc, "Numerics"). For problems built on this one
        (:class:`railvib.controllers.mpc_constrained.ConstrainedLMI`)."""
        return self._T, self._Ti, self._Su

    def lmi_850(self, Qs, Ys, a, lib=None, h=None):
        """The delta-form of (8.50) in scaled variables, as a block matrix.

        Parameters
        ----------
        Qs, Ys : cvxpy.Expression or numpy.ndarray
            Q and Y in the scaled states and inputs of :attr:`scaling`.
        a : cvxpy.Expression or float
            alpha^2 (thesis form) or 1.
        lib : types.ModuleType, optional
            ``cvxpy`` to build the constraint; None evaluates it with numpy.
        h : optional
            Factor of the gamma^2 block on its own (default ``a``); the
            constrained problem relaxes gamma^2 through it.

        Returns
        -------
        cvxpy.Expression or numpy.ndarray
            The matrix that (8.50) requires to be negative definite.
        """
        return self._lmi_850(Qs, Ys, a, lib, h)

    def normalisation(self, x0) -> float:
        """The normalisation ``c`` of the module doc for the state ``x0`` (SI):
        ``1 / sqrt(x0' P_inf x0 + gamma^2 wbar^2)``."""
        return self._scale(x0)

    # -- the delta-form (8.50), usable with cvxpy expressions or numpy arrays;
    # h scales the gamma^2 block on its own (default a; the constrained
    # problem of railvib.controllers.mpc_constrained relaxes gamma^2 through it)
    def _lmi_850(self, Qs, Ys, a, lib=None, h=None):
        h = a if h is None else h
        n, nz = self.n, self.nz
        rt = math.sqrt(self.Ts)
        G = self._Ads @ Qs + self._Bds @ Ys
        Zr = self._Czs @ Qs + self._Dzus @ Ys
        Z = lambda r_, c_: np.zeros((r_, c_))
        rows = [[-Qs, Z(n, 2), rt * G.T, rt * Zr.T],
                [Z(2, n), -h * self.gamma2 * np.eye(2), a * self._B1ds.T, a * self.plant.Dzw.T],
                [rt * G, a * self._B1ds, G + G.T, Zr.T],
                [rt * Zr, a * self.plant.Dzw, Zr, -a * np.eye(nz)]]
        return lib.bmat(rows) if lib is not None else np.block(rows)

    def _scale(self, x0):
        """Normalisation c of the module doc for state x0 (SI)."""
        v = float(x0 @ self.P_inf @ x0) + self.gamma2 * self.wbar ** 2
        if not v > 0:
            raise ValueError("x0 = 0 with wbar = 0: the problem is degenerate (any "
                             "admissible gain is optimal); give a nonzero state or wbar")
        return 1.0 / math.sqrt(v)

    def solve(self, x0, check: bool = True) -> MPCStep:
        """Solve (8.49)-(8.50) for the current state ``x0`` (shape (n,), SI).

        Returns :class:`MPCStep` in the original coordinates. Raises
        ValueError for a wrong shape or non-finite state, :class:`LMIError`
        if Clarabel does not reach an optimal point or (``check``) the point
        fails :meth:`verify`.
        """
        import cvxpy as cp
        x0 = np.asarray(x0, float).reshape(-1)
        if x0.shape != (self.n,):
            raise ValueError(f"x0 must have shape ({self.n},), got {x0.shape}")
        if not np.all(np.isfinite(x0)):
            raise ValueError("x0 must be finite")
        c = self._scale(x0)
        self._x0.value = c * (self._Ti @ x0) / math.sqrt(self.Ts)
        self._gw.value = c * math.sqrt(self.gamma2) * self.wbar
        t0 = time.perf_counter()
        try:
            self.problem.solve(solver=cp.CLARABEL, **SOLVER_OPTIONS)
        except cp.error.SolverError as exc:
            raise LMIError(f"Clarabel failed on the mixed H2/Hinf LMI: {exc}") from exc
        seconds = time.perf_counter() - t0
        status = self.problem.status
        if status != "optimal":
            raise LMIError(f"mixed H2/Hinf LMI not solved: status {status!r}")
        Qs, Ys, av = self._Q.value, self._Y.value, float(self._a.value)
        Fs = np.linalg.solve(Qs.T, Ys.T).T          # F in scaled states and inputs
        F = self._Su @ Fs @ self._Ti
        # back to the thesis's variables (undo delta scaling and normalisation)
        if self.form == "thesis":
            alpha2 = av / c ** 2
            Q = self.Ts * self._T @ Qs @ self._T.T / c ** 2
        else:
            # reduced: a = 1, t bounds c^2 x0' P x0; alpha^2 = x0'Px0 + g^2 wbar^2
            Qt = self.Ts * self._T @ Qs @ self._T.T
            alpha2 = av / c ** 2 + self.gamma2 * self.wbar ** 2
            Q = alpha2 * Qt
        Q = 0.5 * (Q + Q.T)
        Y = F @ Q
        P = alpha2 * np.linalg.inv(Q)
        step = MPCStep(F, alpha2, Q, Y, 0.5 * (P + P.T), x0.copy(), self.wbar, status,
                       int(self.problem.solver_stats.num_iters or 0), seconds)
        if check:
            v = self.verify(step)
            if not v["ok"]:
                raise LMIError(f"LMI solution fails the independent check: {v}")
        return step

    def verify(self, step: MPCStep, hinf: bool = True) -> dict:
        """Independent check of a solution (numpy only, original variables).

        Rebuilds (8.50) from ``step.alpha2, Q, Y`` through the exact
        congruence of the module doc (normalised by alpha^2) and (8.49) from
        its Schur complement, and returns the largest eigenvalue of (8.50)
        (``lmi_850``, must be < 0), the smallest of Q in the scaled
        coordinates (``q_min`` > 0), the slack of (8.49) (``lmi_849`` =
        1 - gamma^2 wbar^2/alpha^2 - x0'Q^-1 x0 >= -1e-6), the spectral
        radius of A + B2 F (``rho`` < 1) and, if ``hinf``, the closed-loop
        H-infinity norm w -> z (``hinf`` < gamma). ``ok`` combines them.
        """
        a = step.alpha2
        Qs = self._Ti @ (step.Q / (a * self.Ts)) @ self._Ti.T
        Ys = np.linalg.solve(self._Su, step.Y / (a * self.Ts)) @ self._Ti.T
        M = self._lmi_850(0.5 * (Qs + Qs.T), Ys, 1.0)
        e850 = float(np.linalg.eigvalsh(0.5 * (M + M.T)).max())
        qmin = float(np.linalg.eigvalsh(0.5 * (Qs + Qs.T)).min())
        x = step.x0
        xs = self._Ti @ x
        quad = float(xs @ np.linalg.solve(Qs, xs)) / (a * self.Ts)   # x0' Q^-1 x0
        s849 = 1.0 - self.gamma2 * step.wbar ** 2 / a - quad
        Acl = self.A + self.B2 @ step.F
        rho = float(np.abs(np.linalg.eigvals(Acl)).max())
        out = {"lmi_850": e850, "q_min": qmin, "lmi_849": s849, "rho": rho}
        ok = e850 < 0 and qmin > 0 and s849 >= -1e-6 and rho < 1
        if hinf and rho < 1:
            cl = control.ss(Acl, self.B1, self.Cz + self.Dzu @ step.F, self.Dzw, self.Ts)
            out["hinf"] = float(control.linfnorm(cl)[0])
            ok = ok and out["hinf"] < math.sqrt(self.gamma2)
        out["ok"] = bool(ok)
        return out

    def performance_loop(self, F: np.ndarray) -> control.StateSpace:
        """Discrete closed loop w -> z for u = F x (A + B2 F, B1, Cz + Dzu F, Dzw)."""
        z = [f"z_{s}" for s in self.plant.inputs] + [f"z_{s}" for s in MPC_OUTPUTS]
        return control.ss(self.A + self.B2 @ F, self.B1, self.Cz + self.Dzu @ F,
                          self.Dzw, self.Ts, inputs=list(TRACK_INPUTS), outputs=z[:self.nz],
                          states=list(self.plant.states), name="mixed_cl")


def mixed_lmi(p: VehicleParams, piezo: PiezoParams, config: Configuration,
              wbar: float = 0.0, piezo_inputs: bool = True, n_modes: int = 2,
              Ts: float = TS, gamma2: float = GAMMA2, form: str = "thesis") -> MixedLMI:
    """:class:`MixedLMI` for the thesis model and tuning of section 8.5.4."""
    return MixedLMI(discrete_model(p, piezo, config, Ts, piezo_inputs, n_modes), gamma2,
                    wbar=wbar, form=form)


# ---------------------------------------------------------------------------
# Fixed-gain loop: exact covariance and simulation
# ---------------------------------------------------------------------------

def _as_plant(sys_or_plant):
    if isinstance(sys_or_plant, MixedLMI):
        return sys_or_plant.plant
    if isinstance(sys_or_plant, _Plant):
        return sys_or_plant
    return weighted_plant(sys_or_plant)


def _check_gain(pl: _Plant, F):
    F = np.asarray(F, float)
    if F.shape != (pl.B2.shape[1], pl.A.shape[0]):
        raise ValueError(f"F must have shape {(pl.B2.shape[1], pl.A.shape[0])}, got {F.shape}")
    Acl = pl.A + pl.B2 @ F
    rho = np.abs(np.linalg.eigvals(Acl)).max()
    if not rho < 1:
        raise ValueError(f"closed loop A + B2 F is not stable (spectral radius {rho:.6f})")
    return F, Acl


def sampled_loop(sysd, F) -> control.StateSpace:
    """Discrete closed loop of the vehicle with u = F x: inputs ``w_front,
    w_rear`` (m/s), outputs (8.40) then the controls (N, V), ``dt = Ts``
    (:func:`railvib.controllers.design.close` of the sampled design)."""
    pl = _as_plant(sysd)
    F, _ = _check_gain(pl, F)
    D = np.hstack([pl.D1u, np.zeros((pl.C.shape[0], 2))])
    plant = control.ss(pl.A, np.hstack([pl.B2, pl.B1]), pl.C, D, pl.Ts, inputs=list(pl.inputs) + list(TRACK_INPUTS), outputs=MPC_OUTPUTS,
                       states=list(pl.states), name="vehicle_d")
    law = state_feedback("F", F, pl.inputs, sample_time=pl.Ts)
    return close(plant, law, name="vehicle_d+F")


def _stein(A, S):
    """X with X = A X A' + S (S need not be symmetric), by Kronecker solve."""
    n = A.shape[0]
    x = np.linalg.solve(np.eye(n * n) - np.kron(A, A), S.reshape(-1))
    return x.reshape(n, n)


def delayed_covariance(Acl: np.ndarray, B1: np.ndarray, p: VehicleParams,
                       Ts: float) -> np.ndarray:
    """Stationary state covariance of ``x(k+1) = Acl x(k) + B_f w(k) + B_r
    w(k - d)`` under the sampled thesis track (module doc), SI units squared."""
    Acl, B1 = np.asarray(Acl, float), np.asarray(B1, float)
    if np.abs(np.linalg.eigvals(Acl)).max() >= 1:
        raise ValueError("the discrete closed loop is not stable: no stationary RMS")
    d = int(round(p.delay / Ts))
    Bf, Br = B1[:, [0]], B1[:, [1]]
    Pff = _stein(Acl, Bf @ Bf.T)
    Prr = _stein(Acl, Br @ Br.T)
    X = _stein(Acl, Bf @ Br.T)
    Ad = np.linalg.matrix_power(Acl, d)
    S = Pff + Prr + Ad @ X + X.T @ Ad.T
    return white_noise_intensity(p) / Ts * 0.5 * (S + S.T)


def sampled_rms(sysd, F, p: VehicleParams, display: bool = True) -> dict:
    """Exact RMS of the fixed-gain discrete loop u = F x under the delayed
    random track: outputs (8.40) and the controls, in %g, mm, kN, V
    (``display``) or SI."""
    cl = sampled_loop(sysd, F)
    S = delayed_covariance(np.asarray(cl.A), np.asarray(cl.B), p, float(cl.dt))
    C = np.asarray(cl.C)
    var = np.einsum("ij,jk,ik->i", C, S, C)
    out = {o: float(np.sqrt(max(v, 0.0))) for o, v in zip(cl.output_labels, var)}
    return to_display(out) if display else out


class _ModalLoop:
    """Modal recursion of ``x(k+1) = Acl x(k) + B1 w(k)`` from rest, keeping
    its state between chunks (one first-order filter per eigenvalue)."""

    def __init__(self, Acl, B1, Cy):
        lam, V = np.linalg.eig(Acl)
        if np.linalg.cond(V) > 1e10:
            raise ValueError("closed loop not diagonalisable enough for the modal recursion")
        self.lam, self.VB, self.CV = lam, np.linalg.solve(V, B1), Cy @ V
        self.z = np.zeros(lam.size, complex)

    def outputs(self, W: np.ndarray) -> np.ndarray:
        """Outputs at the samples of ``W`` (2, N): array (n_y, N)."""
        return np.real(self.CV @ assess.modal_recursion(self.lam, self.VB @ W, self.z))


def simulate_fixed(sysd, F, p: VehicleParams, duration: float, seed: int = 0,
                   settle: float = 0.0) -> dict:
    """Fixed-gain loop u = F x on the seeded random track (ZOH model, exact at
    the samples), from rest, by modal recursion of A + B2 F (no Python loop
    per sample): the fast route of a linear law, equal at the samples to
    :func:`railvib.controllers.sampled.simulate` with
    :class:`~railvib.controllers.sampled.GainLaw` (the tests hold the two
    routes together). Returns ``{"t", <outputs (8.40)>, <controls>}`` in SI,
    the samples after ``settle`` s."""
    pl = _as_plant(sysd)
    F, Acl = _check_gain(pl, F)
    t, wf, wr, _ = random_track(p, duration + settle, pl.Ts, seed)
    Cy = np.vstack([pl.C + pl.D1u @ F, F])
    Yv = _ModalLoop(Acl, pl.B1, Cy).outputs(np.vstack([wf, wr]))
    first = int(round(settle / pl.Ts))
    out = {"t": t[first:] - first * pl.Ts}
    out.update({nm: Yv[i, first:] for i, nm in enumerate(MPC_OUTPUTS + list(pl.inputs))})
    return out


def record_rms(sysd, F, p: VehicleParams, duration: float = 2000.0, seed: int = 0,
               settle: float = 20.0, chunk: int = 200_000) -> dict:
    """RMS of the fixed-gain loop from a simulation on the seeded random track
    (:func:`simulate_fixed`, processed in chunks of ``chunk`` samples so long
    records need little memory), after discarding ``settle`` s; display
    units. Its statistical scatter falls as 1/sqrt(duration) (chapter 8
    measures it over seeds and record lengths)."""
    pl = _as_plant(sysd)
    F, Acl = _check_gain(pl, F)
    t, wf, wr, _ = random_track(p, duration + settle, pl.Ts, seed)
    Cy = np.vstack([pl.C + pl.D1u @ F, F])
    loop = _ModalLoop(Acl, pl.B1, Cy)
    first = int(round(settle / pl.Ts))
    sums = np.zeros(Cy.shape[0])
    for start in range(0, t.size, chunk):
        stop = min(start + chunk, t.size)
        y = loop.outputs(np.vstack([wf[start:stop], wr[start:stop]]))
        sums += np.sum(y[:, max(first - start, 0):] ** 2, axis=1)
    names = MPC_OUTPUTS + list(pl.inputs)
    return to_display({nm: float(np.sqrt(s_ / (t.size - first))) for nm, s_ in zip(names, sums)})


def _rms_of(run: dict, names) -> dict:
    return to_display({nm: float(np.sqrt(np.mean(run[nm] ** 2))) for nm in names})


@dataclass
class MPCRun:
    """Receding-horizon simulation (:func:`simulate_mpc`).

    t : sample times (s); signals : ``{name: array}`` outputs (8.40) and
    controls (SI); rms : RMS over the run after ``settle`` (display units);
    steps : every :class:`MPCStep` solved (F history); every : re-solve period
    in samples; solve_seconds : total solver time.
    """

    t: np.ndarray
    signals: dict
    rms: dict
    steps: list = field(default_factory=list)
    every: int = 1
    solve_seconds: float = 0.0


class RecedingLaw:
    """The receding-horizon law of (8.49)-(8.50) as a law object
    (:mod:`railvib.controllers.sampled`).

    At the first nonzero state, and then every ``every`` samples, the LMI
    is solved at the current state, F(k) = Y Q^-1, and u(k) = F(k) x(k) is
    applied (F held between solves; u = 0 before the first solve, from rest
    (8.53)).

    Parameters
    ----------
    lmi : MixedLMI
        The problem re-solved.
    every : int
        Re-solve period in samples (1: the thesis's per-sample law).
    keep_steps : bool
        Keep every :class:`MPCStep` in ``steps``.
    """

    def __init__(self, lmi: MixedLMI, every: int = 1, keep_steps: bool = True):
        if not (isinstance(every, (int, np.integer)) and every >= 1):
            raise ValueError(f"every must be a positive integer, got {every!r}")
        self.lmi, self.every, self.keep_steps = lmi, int(every), keep_steps
        self.name = f"receding-horizon LMI (every {self.every})"
        self.reset()

    def reset(self):
        """Forget the gain: the next nonzero state is solved again."""
        self.F, self._k, self._next = None, 0, None
        self.steps, self.solve_seconds = [], []
        self._zero = np.zeros(self.lmi.plant.B2.shape[1])

    def __call__(self, x) -> np.ndarray:
        """u(k) = F(k) x(k)."""
        k = self._k
        self._k += 1
        if self.F is None and np.any(x != 0):
            self._next = k
        if self._next is not None and k == self._next:
            st = self.lmi.solve(x)
            self.F = st.F
            self.solve_seconds.append(st.seconds)
            if self.keep_steps:
                self.steps.append(st)
            self._next = k + self.every
        return self.F @ x if self.F is not None else self._zero


def simulate_mpc(lmi: MixedLMI, p: VehicleParams, duration: float, seed: int = 0,
                 every: int = 1, settle: float = 0.0, progress: bool | None = None,
                 keep_steps: bool = True) -> MPCRun:
    """Receding-horizon mixed H2/H-infinity MPC on the sampled vehicle.

    :class:`RecedingLaw` run by :func:`railvib.controllers.sampled.simulate`
    from rest on the seeded random track, the first ``settle`` s
    discarded. ``every=1`` is the per-sample law (one LMI solve per
    sample; ``benchmarks/bench_mpc.py`` times a solve). ``progress`` shows
    a tqdm bar (default: when more than 20 solves).
    """
    law = RecedingLaw(lmi, every, keep_steps)
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive, got {duration!r}")
    pl = lmi.plant
    n_samples = int(round((duration + settle) / pl.Ts))
    if progress is None:
        progress = n_samples // law.every + 1 > 20
    rec = sampled.simulate(law, lmi, p, duration + settle, seed, progress=progress)
    first = int(round(settle / pl.Ts))
    names = MPC_OUTPUTS + list(pl.inputs)
    signals = {nm: rec.signals[nm][first:] for nm in names}
    return MPCRun(rec.t[first:] - rec.t[first], signals, _rms_of(signals, names), law.steps,
                  law.every, float(np.sum(law.solve_seconds)))


# ---------------------------------------------------------------------------
# The fixed-gain reading
# ---------------------------------------------------------------------------

def fixed_gain_design(sysd, gamma2: float = GAMMA2, name: str = "MPC") -> Design:
    """The fixed-gain MPC of Table 8.4 as a sampled :class:`~railvib.controllers.design.Design`.

    One LMI solve (:class:`MixedLMI` and :func:`fixed_gain`) on the sampled
    model ``sysd`` (:func:`discrete_model`); the design is ``u = F x``
    sampled at ``sysd.dt`` on the inputs ``u_L, u_R[, V_1..V_3]``. Its info
    holds ``gamma2`` and the ``lmi`` (for its bounds and verifications).
    :meth:`~railvib.controllers.design.Design.continuous` applies the gain without sampling.
    """
    lmi = MixedLMI(sysd, gamma2)
    F = fixed_gain(lmi).F
    return state_feedback(name, np.asarray(F, float), list(sysd.input_labels)[:-2],
                          sample_time=float(sysd.dt), gamma2=gamma2, lmi=lmi)


def representative_state(sysd) -> np.ndarray:
    """The state one sample after a unit front-wheel velocity from rest,
    ``B_1 [1, 0]'``: up to scale (which the gain ignores), the state at which
    the receding-horizon loop started from x0 = 0 makes its first solve."""
    pl = _as_plant(sysd)
    return pl.B1[:, 0].copy()


def fixed_gain(lmi: MixedLMI, x=None) -> MPCStep:
    """One LMI solve at ``x`` (default :func:`representative_state`); its
    gain is the fixed-gain alternative to the receding-horizon law."""
    x = representative_state(lmi.plant) if x is None else x
    return lmi.solve(x)
