r"""Constrained mixed H2/H-infinity MPC, on line and off line (beyond thesis 8.5).

The thesis states input and state constraints for its MPC, (8.44)-(8.45),
and LMIs for them, (8.51)-(8.52), but gives no H_j, E_j and no results
with them. This module adds them to the LMI of :class:`~railvib.controllers.mpc.MixedLMI`
and makes the constrained law real time by the off-line formulation of
Wan & Kothare (2003). The condensed-QP law is in
:mod:`railvib.controllers.mpc_qp`, the side-by-side comparison on seeded
records in :mod:`railvib.controllers.mpc_compare`.

Parts of the constrained laws
-----------------------------
* :func:`constraint_bounds`: the bounds (a :class:`Bounds`): 4 kN per
  hydraulic actuator (the limit section 6.2.2 states), 1000 V per piezo
  actuator (the range of section 7), and the per-sample suspension
  deflection bound :data:`DEFLECTION_MAX` (see below).
* :class:`ConstrainedLMI`: (8.49)-(8.50) plus the Kothare, Balakrishnan &
  Morari (1996) constraint LMIs, compiled once as a DPP problem (x0 is a
  cvxpy Parameter, and so are the state-dependent bounds); :meth:`~ConstrainedLMI.solve`
  returns a :class:`ConstrainedStep` that reports which constraint blocks are
  active (their usage, 1 = active); :meth:`~ConstrainedLMI.verify` checks a
  solution by eigenvalues, independently of the solver.
* :class:`OnlineLMILaw`: the thesis's receding-horizon law with the
  constrained LMI, re-solved every ``every`` samples; between solves the
  held gain's input is clipped to the bounds (and counted).
* :func:`offline_ellipsoids`: the nested invariant ellipsoids of Wan &
  Kothare (2003), giving an :class:`OfflineMPC` (a look-up, one stacked
  matrix-vector product per step); :func:`default_direction` picks the
  direction.
* :class:`ClippedLaw`: the unconstrained gain with its input clipped, the
  baseline.
* :func:`active_table` (on-line steps) and :meth:`OfflineMPC.report` (a state
  sequence): per step, which constraint blocks are active and how much of
  each bound the applied input uses.
* :func:`simulate_constrained`: a closed loop on the seeded random track
  (:func:`railvib.track.random_track`) keeping the states, for the tests
  and the reports above.

Every law is a small object with ``name``, ``sample_time`` (s),
``__call__(x) -> u`` (N for the two forces, V for the voltages) and
``demand`` (the input it asked for at the last call, before any clipping),
so that saturation is measured on the records, not assumed.

Constraints (8.44)-(8.45) as LMIs
---------------------------------
With ``P = alpha^2 Q^-1`` (module doc of :mod:`railvib.controllers.mpc`),
(8.49) puts x0 in the ellipsoid :math:`\mathcal E = \{x: x^T Q^{-1} x \le 1\}`
and (8.50) makes :math:`x^T P x` decrease along the loop by at least
:math:`z^T z - \gamma^2 w^T w`; so :math:`\mathcal E` is invariant for the
undisturbed loop (and the level set ``x'Px <= alpha^2`` contains every state
reached under ``||w||_2 <= wbar``). A bound holds for every future state if it
holds on :math:`\mathcal E` (Kothare et al. 1996, section 3.2):

.. math::

    \max_{x \in \mathcal E} |F_j x|^2 = F_j Q F_j^T = (Y Q^{-1} Y^T)_{jj}
    \le \bar u_j^2 \iff
    \begin{bmatrix} X & Y \\ Y^T & Q \end{bmatrix} \ge 0,\ X_{jj} \le \bar u_j^2,

the input bound (8.44) with :math:`H_j = e_j^T` in the form of (8.51) (one
block for all inputs). For an output row ``y_j = C_j x + D_{1u,j} u``
(suspension deflections here, for which D_1u = 0), the state bound (8.45)
becomes

.. math::

    \begin{bmatrix} Z & C_y Q + D_{1u,y} Y \\ (\cdot)^T & Q \end{bmatrix} \ge 0,
    \quad Z_{jj} \le \bar y_j^2 (1 + \sigma_j),\ \sigma_j \ge 0,

which bounds the outputs on all of :math:`\mathcal E` (the thesis's (8.52)
bounds ``x(k+1)`` instead; at Ts = 1 ms the two differ by O(Ts)).
The deflection bound is *soft* (slack sigma, penalty ``ConstrainedLMI.rho_state``):
the deflection at the current state is not the controller's to choose, so a
hard bound would make the LMI infeasible whenever the track has already
pushed the state beyond it.

Relaxed H-infinity level. The passive vehicle's H-infinity norm w -> z
exceeds the printed gamma (gamma^2 = 1000), so every admissible gain has a
minimal size and for a large enough state no ellipsoid through it keeps
``|F x| <= u_bar``: with gamma fixed the constrained problem is infeasible
on a rough track for most of the time. Section 8.5.4 says so ("when
stricter constraints on control inputs are imposed ..., gamma^2 may need to
be increased too if LMI becomes infeasible"). With ``relax_gamma=True``
(default) the (2,2) block ``-alpha^2 gamma^2 I`` of (8.50) becomes ``-h
gamma^2 I`` with a variable ``h >= alpha^2`` (so ``gamma_eff^2 = gamma^2 h /
alpha^2 >= gamma^2``) and the objective ``alpha^2 + rho_gamma (h -
alpha^2)``: an exact penalty, so h = alpha^2 (the thesis's problem)
whenever that is feasible and not too costly, and the least increase of
gamma^2 otherwise. The disturbance term of (8.49) keeps the printed gamma.

Non-homogeneity. Without bounds the gain depends only on the direction of x0
(:mod:`railvib.controllers.mpc`); the bounds are not homogeneous in the
state, so the gain changes with the state's size: small states get the
thesis's gain, large ones a gentler gain whose ellipsoid just meets the
bounds (``ConstrainedStep.usage``).

Scaling. The problem is solved in the delta-form, P_inf-congruent,
normalised coordinates of :class:`~railvib.controllers.mpc.MixedLMI` (its
module doc); the bounds transform to

.. math::

    X_{jj} \le \frac{c^2 \bar u_j^2}{T_s s_j^2},\qquad
    Z_{jj} \le \frac{c^2 \bar y_j^2}{T_s}

(c the normalisation, s_j the input scaling), which are Parameters as x0 is.

Deflection bound (read from section 6.2.2)
------------------------------------------
Section 6.2.2 states the physical constraints the weights were tuned to:
"deflection <= 12 mm, control force <= 4 kN", and sets the deflection weight
to the inverse square of that "expected value" (q_2 = 1/0.012^2 of Table
6.3). Its tables meet both numbers as *RMS* values (the RMS deflections and
forces of Tables 6.3 and 8.4 lie below 12 mm and 4 kN, while the peaks of a
Gaussian signal are about three times its RMS), and on the thesis's track
the passive vehicle's RMS deflection is already close to 12 mm: read as a
per-sample bound, 12 mm is crossed by every law, passive or active, on the
thesis's own track, the QP law that minimises the predicted excess
included (``benchmarks/bench_mpc.py`` counts it). So the
12 mm is read as the RMS limit (:data:`~railvib.setup.DEFLECTION_RMS_LIMIT`) and the
per-sample working space is three times it,
:data:`DEFLECTION_MAX` = 36 mm (:data:`~railvib.setup.DEFLECTION_PEAK_FACTOR` = 3, our
choice: a Gaussian deflection at the RMS limit passes it in 0.27 % of the
samples). The 4 kN force limit is applied per sample as the brief of this
study fixes it, which the thesis's RMS forces already come close to; so the
unconstrained law saturates often even on the thesis's track.

Off-line formulation (Wan & Kothare 2003)
-----------------------------------------
Off line, for states ``x_i = s_i d`` (s_1 > s_2 > ... > s_N) along a chosen
direction d, solve the constrained LMI at x_i with the extra nesting
constraint :math:`Q_i \le Q_{i-1}` (i >= 2), giving nested ellipsoids
:math:`\mathcal E_N \subset \dots \subset \mathcal E_1` and gains
:math:`F_i = Y_i Q_i^{-1}`. On line, find the smallest ellipsoid containing x
(N quadratic forms ``x' Q_i^-1 x``, one matrix-vector product) and apply its
gain; each gain satisfies the bounds on its ellipsoid, so the law satisfies
them wherever x is in :math:`\mathcal E_1`. Optionally (``interpolate``)
between neighbours as in the paper: for ``x`` in :math:`\mathcal E_i
\setminus \mathcal E_{i+1}`, ``u = (l F_i + (1 - l) F_{i+1}) x`` with ``x'
(l Q_i^-1 + (1 - l) Q_{i+1}^-1) x = 1``. The bounds hold for it by
convexity: :math:`F_j Q F_j^T \le \bar u_j^2` is the LMI
:math:`[[\bar u_j^2, F_j], [F_j^T, Q^{-1}]] \ge 0`, jointly linear in
:math:`(F, Q^{-1})`. Invariance needs Wan & Kothare's extra condition that
E_i be invariant under F_{i+1}; it is checked off line per pair
(:attr:`OfflineMPC.pair_ok`) and the law interpolates only where it holds,
unless ``interpolate="always"`` (every pair: the input bounds still hold by
convexity, invariance is then not guaranteed). On the thesis model the
condition fails for the pairs tried (the page "Beyond chapter 8" shows it): the inner
gains are the more aggressive ones and do not keep the larger ellipsoids.
Outside E_1 (no guarantee is possible there) the law applies ``F_1 x /
sqrt(x' Q_1^-1 x)``, the input of E_1 at the state's radial projection onto
it: a form of clipping, counted in the records (``demand`` is then
``F_1 x``).

Why guaranteed bounds cost ride quality
---------------------------------------
A gain of this family must respect the bounds on the whole ellipsoid
through the state, and the off-line law's ellipsoids, shaped for states
along one direction, are larger than the optimal one through the track's
states; clipping the unconstrained gain, in contrast, saturates only where
the demand is large. Chapter 8 measures both on the same records, beside
the QP law of :mod:`railvib.controllers.mpc_qp`, which constrains the
predicted trajectory instead of a whole ellipsoid.

Real time. One on-line solve of the constrained LMI (Clarabel, one thread)
is orders of magnitude longer than the 1 ms sample; the off-line look-up
and the QP law are not. ``benchmarks/bench_mpc.py`` times them in one run.

Units: SI (N, V, m, m/s, m/s^2, s); tables in display units (%g, mm, kN, V).

References
----------
Kothare, M. V., Balakrishnan, V., Morari, M. (1996). Robust constrained model
predictive control using linear matrix inequalities. Automatica 32(10).
Wan, Z., Kothare, M. V. (2003). An efficient off-line formulation of robust
model predictive control using linear matrix inequalities. Automatica 39(5).
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..params import VehicleParams
from ..setup import DEFLECTION_PEAK_FACTOR, DEFLECTION_RMS_LIMIT, Limits
from . import sampled
from .mpc import (MPC_OUTPUTS, GAMMA2, LMIError, MixedLMI, MPCStep, delayed_covariance,
                  SOLVER_OPTIONS)

__all__ = ["FORCE_MAX", "VOLTAGE_MAX", "DEFLECTION_RMS_LIMIT", "DEFLECTION_PEAK_FACTOR",
           "DEFLECTION_MAX", "Bounds", "constraint_bounds",
           "ConstrainedStep", "ConstrainedLMI", "OnlineLMILaw", "OfflineMPC",
           "offline_ellipsoids", "default_direction", "ClippedLaw", "TrackRun",
           "simulate_constrained", "active_table", "violations", "central_gain_of"]

#: Bound on each hydraulic actuator force, N (the limit section 6.2.2 states;
#: :class:`railvib.setup.Limits`, the one home of the limits).
FORCE_MAX = Limits().force
#: Bound on each piezo actuator voltage, V (the required range, thesis section 7).
VOLTAGE_MAX = Limits().voltage
#: Bound on each suspension deflection at every sample, m (3 x 12 mm, module doc).
DEFLECTION_MAX = Limits().deflection

#: Tolerance on a bound in the independent checks (relative, solver tolerance ~1e-7).
_BOUND_RTOL = 1e-5


# ---------------------------------------------------------------------------
# Bounds
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Bounds:
    """Symmetric bounds ``|u_j| <= u_max[j]`` (8.44) and ``|y_j| <= y_max[j]``
    (8.45) for the outputs ``outputs`` of (8.40).

    u_max : array (n_u,) in N / V, in the order of the plant's inputs.
    outputs : names of the bounded outputs (of :data:`~railvib.controllers.mpc.MPC_OUTPUTS`).
    y_max : array (len(outputs),), SI.
    inputs : the input names (for tables).
    """

    u_max: np.ndarray
    outputs: tuple
    y_max: np.ndarray
    inputs: tuple

    def names(self) -> list:
        """Names of the constraint blocks: inputs then bounded outputs."""
        return list(self.inputs) + list(self.outputs)


def constraint_bounds(lmi: MixedLMI, force: float = FORCE_MAX, voltage: float = VOLTAGE_MAX,
                      deflection: float | None = DEFLECTION_MAX) -> Bounds:
    """Bounds of (8.44)-(8.45) for the inputs of ``lmi``'s plant.

    Parameters
    ----------
    lmi : MixedLMI
        Supplies the input names (``u_L, u_R[, V_1..V_3]``).
    force : float
        Bound on each actuator force u_L, u_R (N), default 4 kN.
    voltage : float
        Bound on each piezo voltage V_j (V), default 1000 V.
    deflection : float or None
        Bound on each suspension deflection defl_L, defl_R (m), default
        :data:`DEFLECTION_MAX` (read from section 6.2.2, module doc); None for
        no state bound.

    Returns
    -------
    Bounds

    Raises
    ------
    ValueError
        For a bound that is not finite and positive.
    """
    if not isinstance(lmi, MixedLMI):
        raise ValueError("lmi must be a MixedLMI")
    for name, v in (("force", force), ("voltage", voltage)) + (
            (("deflection", deflection),) if deflection is not None else ()):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} bound must be finite and positive, got {v!r}")
    inputs = tuple(lmi.plant.inputs)
    u_max = np.array([float(force) if s.startswith("u_") else float(voltage) for s in inputs])
    outs = ("defl_L", "defl_R") if deflection is not None else ()
    y_max = np.full(len(outs), float(deflection) if deflection is not None else 0.0)
    return Bounds(u_max, outs, y_max, inputs)


# ---------------------------------------------------------------------------
# The constrained LMI
# ---------------------------------------------------------------------------

@dataclass
class ConstrainedStep:
    """One constrained LMI solve, in the thesis's variables and SI units.

    F : gain (n_u x n), u = F x.  alpha2 : alpha^2 of (8.49).
    Q, Y, P : the LMI variables (Q = alpha^2 P^-1, Y = F Q); the ellipsoid is
    ``x' Q^-1 x <= 1``.  x0 : the state it was solved at.
    gamma2 : effective H-infinity level gamma_eff^2 (>= the printed one; larger
    only where the relaxation was needed).
    usage : ``{block: max over the ellipsoid of |signal| / bound}``, inputs and
    bounded outputs (1 = the constraint LMI is active; > 1 only for a soft
    output bound).  objective : solver objective.  status, iterations,
    seconds : solver report.
    """

    F: np.ndarray
    alpha2: float
    Q: np.ndarray
    Y: np.ndarray
    P: np.ndarray
    x0: np.ndarray
    gamma2: float
    usage: dict
    objective: float
    status: str
    iterations: int
    seconds: float
    gamma2_nominal: float = GAMMA2

    def active(self, tol: float = 1e-3) -> list:
        """Names of the constraint blocks at (or beyond) their bound, and
        ``"gamma"`` if the H-infinity level was relaxed."""
        out = [k for k, v in self.usage.items() if v >= 1 - tol]
        if self.gamma2 > self.gamma2_nominal * (1 + tol):
            out.append("gamma")
        return out

    def as_mpc_step(self) -> MPCStep:
        """The solution as an :class:`~railvib.controllers.mpc.MPCStep`."""
        return MPCStep(self.F, self.alpha2, self.Q, self.Y, self.P, self.x0, 0.0,
                       self.status, self.iterations, self.seconds)


class ConstrainedLMI:
    r"""(8.49)-(8.50) with the input and state constraint LMIs, compiled once.

    Parameters
    ----------
    base : MixedLMI
        The thesis's LMI (supplies the plant, gamma^2, wbar and the scaled
        coordinates of its module doc).
    bounds : Bounds
        From :func:`constraint_bounds`.
    relax_gamma : bool
        Let the H-infinity level rise where the bounds need it (module doc);
        False keeps the printed gamma^2 (the problem may then be infeasible:
        :class:`~railvib.controllers.mpc.LMIError`).
    rho_gamma : float
        Exact-penalty weight on ``h - alpha^2`` (normalised units).
    rho_state : float
        Penalty weight on the slacks of the soft output bounds.
    nested : bool
        Add the nesting constraint ``Q <= Q_outer`` of Wan & Kothare (2003)
        (used by :func:`offline_ellipsoids`; pass ``Q_outer`` to :meth:`solve`).

    Raises
    ------
    ValueError
        For bounds that do not match the plant or non-positive weights.

    Notes
    -----
    The problem, in the scaled coordinates (hats dropped), is

    .. math::

        \min\ a + \rho_\gamma (h - a) + \rho_x \textstyle\sum_j \sigma_j
        \quad\text{s.t. (8.49), (8.50) with } -h\gamma^2 I,\ h \ge a,\
        \begin{bmatrix} X & Y\\ Y^T & Q\end{bmatrix} \ge 0,\
        \begin{bmatrix} Z & C_y Q + D_y Y\\ \cdot & Q\end{bmatrix} \ge 0,

    with the diagonal bounds on X and Z of the module doc; all data that
    depend on the state (x0 and the scaled bounds) are Parameters (DPP).
    """

    def __init__(self, base: MixedLMI, bounds: Bounds, relax_gamma: bool = True,
                 rho_gamma: float = 100.0, rho_state: float = 1e3, nested: bool = False):
        import cvxpy as cp
        if not isinstance(base, MixedLMI):
            raise ValueError("base must be a MixedLMI")
        if base.form != "thesis":
            raise ValueError("base must use form='thesis'")
        if not isinstance(bounds, Bounds):
            raise ValueError("bounds must be a Bounds (see constraint_bounds)")
        pl = base.plant
        n, nu = base.n, base.nu
        u_max = np.asarray(bounds.u_max, float)
        if u_max.shape != (nu,) or not np.all(np.isfinite(u_max) & (u_max > 0)):
            raise ValueError(f"bounds.u_max must be {nu} finite positive values")
        if tuple(bounds.inputs) != tuple(pl.inputs):
            raise ValueError(f"bounds are for inputs {bounds.inputs}, the plant has {pl.inputs}")
        y_idx = []
        for s in bounds.outputs:
            if s not in MPC_OUTPUTS:
                raise ValueError(f"bounded output {s!r} is not one of {MPC_OUTPUTS}")
            y_idx.append(MPC_OUTPUTS.index(s))
        y_max = np.asarray(bounds.y_max, float)
        if y_max.shape != (len(y_idx),) or not np.all(np.isfinite(y_max) & (y_max > 0)):
            raise ValueError("bounds.y_max must be finite positive values, one per output")
        for name, v in (("rho_gamma", rho_gamma), ("rho_state", rho_state)):
            if not (math.isfinite(v) and v > 1):
                raise ValueError(f"{name} must be finite and > 1, got {v!r}")
        self.base, self.bounds, self.plant = base, bounds, pl
        self.relax_gamma, self.nested = bool(relax_gamma), bool(nested)
        self.rho_gamma, self.rho_state = float(rho_gamma), float(rho_state)
        self.n, self.nu, self.Ts = n, nu, base.Ts
        self.gamma2 = base.gamma2
        self._u_max, self._y_max, self._y_idx = u_max, y_max, y_idx
        self._Cy = pl.C[y_idx]
        self._Dy = pl.D1u[y_idx]
        # scaled matrices of the base problem (mpc module doc, "Numerics")
        T, Ti, Su = base.scaling
        self._T, self._Ti, self._Su = T, Ti, Su
        self._su = np.diag(Su).copy()
        self._Cys = self._Cy @ T
        self._Dys = self._Dy @ Su
        ny = len(y_idx)

        Q = cp.Variable((n, n), symmetric=True)
        Y = cp.Variable((nu, n))
        a = cp.Variable(nonneg=True)
        h = cp.Variable(nonneg=True) if self.relax_gamma else a
        X = cp.Variable((nu, nu), symmetric=True)
        x0 = cp.Parameter(n)
        gw = cp.Parameter(nonneg=True)
        ub = cp.Parameter(nu, nonneg=True)
        M = self._lmi(Q, Y, a, h, cp)
        x0c = cp.reshape(x0, (n, 1), order="C")
        one = np.ones((1, 1))
        gwm = cp.reshape(gw, (1, 1), order="C")
        N = cp.bmat([[one, gwm, x0c.T],
                     [gwm, cp.reshape(a, (1, 1), order="C"), np.zeros((1, n))],
                     [x0c, np.zeros((n, 1)), Q]])
        U = cp.bmat([[X, Y], [Y.T, Q]])
        size = M.shape[0]
        # margin relative to a: the same strictness after normalising by alpha^2
        margin = cp.Parameter(nonneg=True, value=base.margin)
        self._margin = margin
        cons = [0.5 * (M + M.T) + margin * a * np.eye(size) << 0, 0.5 * (N + N.T) >> 0,
                0.5 * (U + U.T) >> 0, cp.diag(X) <= ub]
        obj = a
        if self.relax_gamma:
            cons.append(h >= a)
            obj = obj + self.rho_gamma * (h - a)
        yb = sig = None
        if ny:
            Z = cp.Variable((ny, ny), symmetric=True)
            sig = cp.Variable(ny, nonneg=True)
            yb = cp.Parameter(ny, nonneg=True)
            Wy = self._Cys @ Q + self._Dys @ Y
            V = cp.bmat([[Z, Wy], [Wy.T, Q]])
            cons += [0.5 * (V + V.T) >> 0, cp.diag(Z) <= yb + cp.multiply(yb, sig)]
            obj = obj + self.rho_state * cp.sum(sig)
        qo = None
        if self.nested:
            qo = cp.Parameter((n, n), PSD=True)
            cons.append(qo - Q >> 0)
        self._Q, self._Y, self._a, self._h, self._x0, self._gw = Q, Y, a, h, x0, gw
        self._ub, self._yb, self._sig, self._qo = ub, yb, sig, qo
        self.problem = cp.Problem(cp.Minimize(obj), cons)
        if not self.problem.is_dcp(dpp=True):
            raise RuntimeError("constrained LMI problem is not DPP")

    # -- (8.50) in delta form with the (2,2) block -h gamma^2 I (the base problem's
    # own block builder: gamma^2 is the base's, h relaxes it)
    def _lmi(self, Qs, Ys, a, h, lib=None):
        return self.base.lmi_850(Qs, Ys, a, lib, h=h)

    def _check_state(self, x0):
        x0 = np.asarray(x0, float).reshape(-1)
        if x0.shape != (self.n,):
            raise ValueError(f"x0 must have shape ({self.n},), got {x0.shape}")
        if not np.all(np.isfinite(x0)):
            raise ValueError("x0 must be finite")
        return x0

    def usage(self, F: np.ndarray, Q: np.ndarray) -> dict:
        r"""Usage of each constraint block for gain F on ellipsoid Q (SI):
        :math:`\sqrt{F_j Q F_j^T} / \bar u_j` and
        :math:`\sqrt{(C_y + D_y F)_j Q (\cdot)_j^T} / \bar y_j` (numpy, in the
        scaled coordinates for conditioning)."""
        Qs = self._Ti @ Q @ self._Ti.T
        Fs = F @ self._T                                   # gain on scaled states
        uu = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", Fs, Qs, Fs), 0)) / self._u_max
        out = dict(zip(self.bounds.inputs, map(float, uu)))
        if self._y_idx:
            Wy = (self._Cy + self._Dy @ F) @ self._T
            yy = np.sqrt(np.maximum(np.einsum("ij,jk,ik->i", Wy, Qs, Wy), 0)) / self._y_max
            out.update(zip(self.bounds.outputs, map(float, yy)))
        return out

    def solve(self, x0, Q_outer: np.ndarray | None = None, check: bool = True) -> ConstrainedStep:
        """Solve the constrained LMI at the current state ``x0`` (shape (n,), SI).

        Parameters
        ----------
        x0 : array_like
            Current state (nonzero unless the base problem has wbar > 0).
        Q_outer : ndarray, optional
            The outer ellipsoid's Q (SI) for the nesting constraint; required
            iff the problem was built with ``nested=True``.
        check : bool
            Verify the point with :meth:`verify` (numpy eigenvalues).

        Returns
        -------
        ConstrainedStep

        Raises
        ------
        ValueError
            For a wrong shape or non-finite state, or a missing/unexpected Q_outer.
        LMIError
            If Clarabel does not reach an optimal point or the point fails the
            check (after raising the strictness margin of (8.50) twice).
        """
        x0 = self._check_state(x0)
        if self.nested != (Q_outer is not None):
            raise ValueError("Q_outer is required exactly when the problem is nested")
        c = self.base.normalisation(x0)
        Ts = self.Ts
        self._x0.value = c * (self._Ti @ x0) / math.sqrt(Ts)
        self._gw.value = c * math.sqrt(self.gamma2) * self.base.wbar
        self._ub.value = c ** 2 * self._u_max ** 2 / (Ts * self._su ** 2)
        if self._yb is not None:
            self._yb.value = c ** 2 * self._y_max ** 2 / Ts
        if Q_outer is not None:
            Qo = np.asarray(Q_outer, float)
            if Qo.shape != (self.n, self.n):
                raise ValueError(f"Q_outer must be {self.n}x{self.n}")
            Qo = c ** 2 / Ts * self._Ti @ Qo @ self._Ti.T
            self._qo.value = 0.5 * (Qo + Qo.T)
        t0 = time.perf_counter()
        last = None
        # the strictness margin is raised (x30, x1000) only if a point fails the
        # independent check by a rounding-level eigenvalue
        for factor in ((1.0, 30.0, 1e3) if check else (1.0,)):
            self._margin.value = self.base.margin * factor
            step, last = self._solve_once(c, x0, check)
            if step is not None:
                step.seconds = time.perf_counter() - t0
                return step
        raise LMIError(f"constrained LMI not solved: {last}")

    def _solve_once(self, c, x0, check):
        """One Clarabel solve at the set parameters: (step, None) or (None, why)."""
        import cvxpy as cp
        Ts = self.Ts
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)   # inaccurate: checked below
                self.problem.solve(solver=cp.CLARABEL, **SOLVER_OPTIONS)
        except cp.error.SolverError as exc:
            return None, f"Clarabel failed: {exc}"
        status = self.problem.status
        # an inaccurate point is accepted only if it passes the independent check
        if status not in ("optimal", "optimal_inaccurate") or (
                status == "optimal_inaccurate" and not check):
            return None, f"status {status!r}"
        Qs, Ys, av = self._Q.value, self._Y.value, float(self._a.value)
        hv = float(self._h.value) if self.relax_gamma else av
        Fs = np.linalg.solve(Qs.T, Ys.T).T
        F = self._Su @ Fs @ self._Ti
        alpha2 = av / c ** 2
        Q = Ts * self._T @ Qs @ self._T.T / c ** 2
        Q = 0.5 * (Q + Q.T)
        P = alpha2 * np.linalg.inv(Q)
        step = ConstrainedStep(F, alpha2, Q, F @ Q, 0.5 * (P + P.T), x0.copy(),
                               self.gamma2 * max(hv / av, 1.0), self.usage(F, Q),
                               float(self.problem.value), status,
                               int(self.problem.solver_stats.num_iters or 0), 0.0,
                               self.gamma2)
        if check:
            v = self.verify(step)
            if not v["ok"]:
                return None, f"the point fails the independent check: {v}"
        return step, None

    def decrease(self, F: np.ndarray, Q: np.ndarray) -> float:
        r"""Largest eigenvalue of :math:`(A_{cl}^T Q^{-1} A_{cl} - Q^{-1}) / T_s`
        in the scaled coordinates (delta form, ``A_cl = A + B_2 F``), normalised
        by :math:`\|Q^{-1}\|`: < 0 iff the ellipsoid ``x'Q^-1 x <= 1`` is
        invariant (contractive) for the undisturbed loop."""
        Ts = self.Ts
        Qs = self._Ti @ Q @ self._Ti.T
        Ps = np.linalg.inv(0.5 * (Qs + Qs.T))
        Ad = self._Ti @ ((self.plant.A - np.eye(self.n)) / Ts + self.plant.B2 @ F / Ts) @ self._T
        D = Ad.T @ Ps + Ps @ Ad + Ts * Ad.T @ Ps @ Ad
        return float(np.linalg.eigvalsh(0.5 * (D + D.T)).max() / np.linalg.norm(Ps, 2))

    def verify(self, step: ConstrainedStep, tol: float = _BOUND_RTOL) -> dict:
        """Independent check of a solution (numpy eigenvalues, original variables).

        Returns ``lmi_850`` (largest eigenvalue of the delta-form (8.50) at
        gamma_eff, rebuilt from alpha^2, Q, Y; < 0), ``lmi_849`` (slack
        ``1 - gamma^2 wbar^2 / alpha^2 - x0' Q^-1 x0`` >= -tol), ``decrease``
        (:meth:`decrease` < 0), ``rho`` (spectral radius of A + B2 F, < 1), the
        worst input usage ``u_usage`` (<= 1 + tol) and ``ok``.
        """
        a = step.alpha2
        Qs = self._Ti @ (step.Q / (a * self.Ts)) @ self._Ti.T
        Qs = 0.5 * (Qs + Qs.T)
        Ys = np.linalg.solve(self._Su, step.Y / (a * self.Ts)) @ self._Ti.T
        M = self._lmi(Qs, Ys, 1.0, step.gamma2 / self.gamma2)
        e850 = float(np.linalg.eigvalsh(0.5 * (M + M.T)).max())
        xs = self._Ti @ step.x0
        quad = float(xs @ np.linalg.solve(Qs, xs)) / (a * self.Ts)
        s849 = 1.0 - self.gamma2 * self.base.wbar ** 2 / a - quad
        dec = self.decrease(step.F, step.Q)
        rho = float(np.abs(np.linalg.eigvals(self.plant.A + self.plant.B2 @ step.F)).max())
        use = self.usage(step.F, step.Q)
        umax = max(use[s] for s in self.bounds.inputs)
        ok = e850 < 0 and s849 >= -1e-6 and dec < 0 and rho < 1 and umax <= 1 + tol
        return {"lmi_850": e850, "lmi_849": s849, "decrease": dec, "rho": rho,
                "u_usage": umax, "ok": bool(ok)}


# ---------------------------------------------------------------------------
# Off-line formulation
# ---------------------------------------------------------------------------

def default_direction(lmi: MixedLMI, p: VehicleParams, states=None) -> np.ndarray:
    r"""Direction d for the off-line sequence: the most costly direction of a
    state distribution.

    Parameters
    ----------
    lmi : MixedLMI
        Supplies P_inf and the central gain.
    p : VehicleParams
        Track of the stationary covariance (used when ``states`` is None).
    states : array_like, optional
        Shape ``(N, n)``.
        Sampled states (e.g. ``simulate_constrained(...).states`` of the
        clipped law on the track of interest); their second moment replaces
        the stationary covariance.

    Returns
    -------
    ndarray
        Shape ``(n,)``.
        :math:`d = \Sigma^{1/2} v` with v the top eigenvector of
        :math:`\Sigma^{1/2} P_\infty \Sigma^{1/2}`, normalised to
        :math:`d^T P_\infty d = 1`; Sigma is the stationary state covariance of
        the central gain under the track of ``p`` (:func:`~railvib.controllers.mpc.delayed_covariance`)
        or the second moment of ``states``.

    Notes
    -----
    The two can differ much on a rough track, where the clipped loop's
    states are far from the stationary covariance of the unconstrained
    loop; an off-line law is only as good as the direction its ellipsoids
    are built along (the page "Beyond chapter 8" builds them along the
    clipped loop's states).
    """
    if states is None:
        S = delayed_covariance(lmi.A + lmi.B2 @ lmi.F_inf, lmi.B1, p, lmi.Ts)
    else:
        X = np.atleast_2d(np.asarray(states, float))
        if X.shape[1] != lmi.n or not np.all(np.isfinite(X)) or not np.any(X != 0):
            raise ValueError(f"states must be finite, nonzero, of shape (N, {lmi.n})")
        S = X.T @ X / X.shape[0]
    lam, V = np.linalg.eigh(0.5 * (S + S.T))
    Sh = V @ np.diag(np.sqrt(np.maximum(lam, 0))) @ V.T
    w, U = np.linalg.eigh(Sh @ lmi.P_inf @ Sh)
    d = Sh @ U[:, -1]
    return d / math.sqrt(float(d @ lmi.P_inf @ d))


class OfflineMPC:
    """Off-line constrained MPC (Wan & Kothare 2003): a look-up of nested
    ellipsoids and their gains (from :func:`offline_ellipsoids`).

    Attributes
    ----------
    steps : list of ConstrainedStep
        Outermost first (E_1 contains E_2 ...).
    F : ndarray
        Shape ``(N, n_u, n)``.
        Gains.
    pair_ok : ndarray
        Booleans, shape ``(N - 1,)``.
        Pairs (i, i+1) between which interpolation keeps the bounds and
        invariance (module doc).
    interpolate : bool or str
        Interpolate between neighbours where :attr:`pair_ok` (True, default),
        never (False), or between every pair (``"always"``, module doc).
    name, sample_time, demand
        The law interface (module doc).
    skipped : list
        ``(scale, reason)`` of the points :func:`offline_ellipsoids` skipped.
    """

    def __init__(self, steps: list, clmi: ConstrainedLMI, interpolate=True,
                 name: str | None = None):
        if len(steps) < 1:
            raise ValueError("need at least one ellipsoid")
        if interpolate not in (True, False, "always"):
            raise ValueError("interpolate must be True, False or 'always'")
        self.steps, self.interpolate = list(steps), interpolate
        self.skipped = []
        self.sample_time = clmi.Ts
        self.name = name or (f"off-line ellipsoids ({len(steps)}"
                             + (", interpolated always)" if interpolate == "always" else ")"))
        self.demand = np.zeros(clmi.nu)
        self.bounds = clmi.bounds
        n = clmi.n
        self.F = np.array([s.F for s in steps])
        # x' Q_i^-1 x = |L_i x|^2 with L_i' L_i = Q_i^-1: one stacked matvec
        Ls = []
        for s in steps:
            Qi = np.linalg.inv(s.Q)
            Qi = 0.5 * (Qi + Qi.T)
            Ls.append(np.linalg.cholesky(Qi).T)
        self._L = np.vstack(Ls)
        self._N, self._n = len(steps), n
        # Wan & Kothare's condition for interpolating between E_i and E_i+1:
        # E_i is invariant under F_i+1 (the bounds need no check, module doc)
        self.pair_ok = np.array([clmi.decrease(steps[i + 1].F, steps[i].Q) < 0
                                 for i in range(len(steps) - 1)], bool)
        self._use_pair = (np.ones(len(steps) - 1, bool) if interpolate == "always"
                          else self.pair_ok.copy())

    def with_interpolation(self, interpolate) -> "OfflineMPC":
        """The same ellipsoids and gains with another interpolation rule
        (True: where :attr:`pair_ok`; False: plain look-up; ``"always"``:
        between every pair, bounds by convexity, no invariance guarantee)."""
        import copy
        if interpolate not in (True, False, "always"):
            raise ValueError("interpolate must be True, False or 'always'")
        law = copy.copy(self)
        law.interpolate = interpolate
        law._use_pair = (np.ones(self._N - 1, bool) if interpolate == "always"
                         else self.pair_ok.copy())
        law.name = (f"off-line ellipsoids ({self._N}"
                    + (", interpolated always)" if interpolate == "always" else ")"))
        law.demand = np.zeros_like(self.demand)
        return law

    def reset(self):
        """Nothing to reset (the law has no memory); for the law interface."""
        self.demand = np.zeros_like(self.demand)

    def __len__(self):
        return self._N

    def levels(self, x) -> np.ndarray:
        """``x' Q_i^-1 x`` for every ellipsoid (non-decreasing, nested)."""
        v = self._L @ x
        return np.einsum("ij,ij->i", v.reshape(self._N, self._n), v.reshape(self._N, self._n))

    def index(self, x) -> int:
        """Index of the smallest ellipsoid containing x (-1: outside E_1)."""
        q = self.levels(np.asarray(x, float))
        return int(np.searchsorted(q, 1.0, side="right")) - 1

    def step(self, x) -> np.ndarray:
        """Control input u(k) (N, V) at the state x (SI). Outside E_1 the
        input is that of the radial projection (module doc); ``demand``
        is then the unprojected ``F_1 x``."""
        v = self._L @ x
        v = v.reshape(self._N, self._n)
        q = np.einsum("ij,ij->i", v, v)
        i = int(np.searchsorted(q, 1.0, side="right")) - 1
        if i < 0:                                  # outside E_1: radial projection
            self.demand = self.F[0] @ x
            return self.demand / math.sqrt(q[0])
        if self.interpolate and i < self._N - 1 and self._use_pair[i]:
            lam = (1.0 - q[i + 1]) / (q[i] - q[i + 1]) if q[i] != q[i + 1] else 1.0
            self.demand = (lam * self.F[i] + (1.0 - lam) * self.F[i + 1]) @ x
        else:
            self.demand = self.F[i] @ x
        return self.demand

    __call__ = step

    def report(self, states):
        """Per-step report along a state sequence (array (N, n), SI): the
        ellipsoid used (``i``, 1 = outermost, 0 = outside E_1), its level
        ``x' Q_i^-1 x``, the actual ``|u_j|`` / bound at the state, and the active
        blocks of the ellipsoid's LMI (its usage >= 1 - 1e-3, and ``gamma`` if
        its H-infinity level was relaxed)."""
        import pandas as pd
        X = np.atleast_2d(np.asarray(states, float))
        rows = []
        for k, x in enumerate(X):
            i = self.index(x)
            s = self.steps[max(i, 0)]
            u = self.step(x)
            r = {"k": k, "i": i + 1, "level": float(self.levels(x)[max(i, 0)]),
                 "gamma2_eff": s.gamma2}
            r.update({f"u/bound_{n}": float(abs(v) / b)
                      for n, v, b in zip(self.bounds.inputs, u, self.bounds.u_max)})
            r["active"] = ",".join(s.active())
            rows.append(r)
        return pd.DataFrame(rows)

    def table(self):
        """pandas DataFrame: one row per ellipsoid (``|x_i|`` in SI, alpha^2, gamma_eff^2,
        usage of each constraint block)."""
        import pandas as pd
        rows = []
        for i, s in enumerate(self.steps):
            r = {"i": i + 1, "norm_x0": float(np.linalg.norm(s.x0)), "alpha2": s.alpha2,
                 "gamma2_eff": s.gamma2}
            r.update({f"usage_{k}": v for k, v in s.usage.items()})
            r["interpolate_next"] = bool(self.pair_ok[i]) if i < self._N - 1 else None
            rows.append(r)
        return pd.DataFrame(rows)


def offline_ellipsoids(clmi: ConstrainedLMI, direction, scales,
                       interpolate: bool = True, progress: bool = False) -> OfflineMPC:
    r"""Off-line sequence of nested invariant ellipsoids (Wan & Kothare 2003).

    Parameters
    ----------
    clmi : ConstrainedLMI
        Built with ``nested=True`` (a non-nested one is rebuilt as nested).
    direction : array_like
        Shape ``(n,)``.
        State direction d (SI); e.g. :func:`default_direction`.
    scales : array_like
        Positive factors s_i; the states are ``x_i = s_i d``, solved from the
        largest down (E_1 the outermost).
    interpolate : bool
        Passed to :class:`OfflineMPC`.
    progress : bool
        Print one line per ellipsoid solved or scale skipped.

    Returns
    -------
    OfflineMPC

    Raises
    ------
    ValueError
        For a zero direction or non-positive scales.
    LMIError
        If none of the LMIs is solved.

    Notes
    -----
    For i >= 2 the point x_i must lie in E_{i-1}; points that do not are
    skipped (the previous ellipsoid already covers them with its gain), and so
    are points whose LMI is not solved (infeasible with gamma fixed, or a
    numerical failure of Clarabel at an extreme scale); they are listed in
    the result's ``skipped`` attribute as ``(scale, reason)``. The
    problem for i >= 2 adds :math:`Q_i \le Q_{i-1}`, so
    :math:`\mathcal E_i \subseteq \mathcal E_{i-1}` by construction.
    """
    d = np.asarray(direction, float).reshape(-1)
    if d.shape != (clmi.n,) or not np.all(np.isfinite(d)) or not np.any(d != 0):
        raise ValueError(f"direction must be a finite nonzero vector of length {clmi.n}")
    s = np.sort(np.asarray(scales, float).reshape(-1))[::-1]
    if s.size < 1 or not np.all(np.isfinite(s) & (s > 0)):
        raise ValueError("scales must be finite positive numbers")
    outer = clmi if not clmi.nested else ConstrainedLMI(
        clmi.base, clmi.bounds, clmi.relax_gamma, clmi.rho_gamma, clmi.rho_state)
    inner = clmi if clmi.nested else ConstrainedLMI(
        clmi.base, clmi.bounds, clmi.relax_gamma, clmi.rho_gamma, clmi.rho_state, nested=True)
    steps, failed = [], []
    for k, sk in enumerate(s):
        x = sk * d
        try:
            if not steps:
                st = outer.solve(x)
            else:
                prev = steps[-1]
                if float(x @ np.linalg.solve(prev.Q, x)) > 1.0:
                    continue
                st = inner.solve(x, Q_outer=prev.Q)
        except LMIError as exc:
            failed.append((float(sk), str(exc)))
            if progress:
                print(f"scale {sk:.3g} skipped: {exc}")
            continue
        steps.append(st)
        if progress:
            print(f"ellipsoid {len(steps)}: scale {sk:.3g}, active {st.active()}, "
                  f"{st.seconds:.2f} s")
    if not steps:
        raise LMIError(f"no ellipsoid solved: {failed}")
    law = OfflineMPC(steps, clmi, interpolate)
    law.skipped = failed
    return law


# ---------------------------------------------------------------------------
# Closed loops on the track
# ---------------------------------------------------------------------------

class ClippedLaw:
    """The unconstrained law ``u = F x`` clipped to the input bounds
    (saturation), the baseline.

    Parameters
    ----------
    F : ndarray
        Shape ``(n_u, n)``: the gain (e.g. :func:`central_gain_of`).
    bounds : Bounds
    name : str
    sample_time : float
        Seconds.
    """

    def __init__(self, F: np.ndarray, bounds: Bounds, name: str = "clipping the unconstrained law",
                 sample_time: float = 1e-3):
        self.F, self.u_max = np.asarray(F, float), np.asarray(bounds.u_max, float)
        self.name, self.sample_time = name, float(sample_time)
        self.demand = np.zeros(self.F.shape[0])

    def reset(self):
        """Nothing to reset (the law has no memory)."""
        self.demand = np.zeros_like(self.demand)

    def step(self, x) -> np.ndarray:
        """Clipped input at the state x; ``demand`` is ``F x``."""
        self.demand = self.F @ x
        return np.clip(self.demand, -self.u_max, self.u_max)

    __call__ = step


class OnlineLMILaw:
    """The thesis's receding-horizon law with the constrained LMI.

    At the first nonzero state and then every ``every`` samples the
    constrained LMI is solved at the current state; in between, the gain of
    the last solve is held and its input clipped to the bounds (the LMI
    guarantees the bounds on its ellipsoid only while the state stays in
    it). ``every=1`` is the per-sample law of the thesis.

    Parameters
    ----------
    clmi : ConstrainedLMI
    every : int
        Re-solve period (samples), >= 1.
    name : str, optional

    Attributes
    ----------
    steps : list of ConstrainedStep
        Every solve.
    solve_seconds : list of float
        Wall time of each solving call (s).
    failures : int
        Solves that raised :class:`~railvib.controllers.mpc.LMIError` (the
        previous gain is then kept).
    demand : ndarray
        ``F x`` of the held gain at the last call (before clipping).
    """

    def __init__(self, clmi: ConstrainedLMI, every: int = 1, name: str | None = None):
        if not isinstance(clmi, ConstrainedLMI):
            raise ValueError("clmi must be a ConstrainedLMI")
        if not (isinstance(every, (int, np.integer)) and every >= 1):
            raise ValueError(f"every must be a positive integer, got {every!r}")
        self.clmi, self.every = clmi, int(every)
        self.sample_time = clmi.Ts
        self.name = name or f"online LMI-MPC (solved every {self.every})"
        self.u_max = np.asarray(clmi.bounds.u_max, float)
        self.reset()

    def reset(self):
        """Forget the held gain, the solves and the counters."""
        self.F, self._next, self._k = None, None, 0
        self.steps, self.solve_seconds, self.failures = [], [], 0
        self.demand = np.zeros(self.clmi.nu)

    def __call__(self, x) -> np.ndarray:
        """Input at the state x (N, V): the held gain's input, clipped."""
        x = np.asarray(x, float)
        k = self._k
        self._k += 1
        if self._next is None and np.any(x != 0):
            self._next = k
        if self._next is not None and k == self._next:
            t0 = time.perf_counter()
            try:
                st = self.clmi.solve(x)
                self.steps.append(st)
                self.F = st.F
            except LMIError:
                self.failures += 1
            self.solve_seconds.append(time.perf_counter() - t0)
            self._next = k + self.every
        if self.F is None:
            self.demand = np.zeros(self.clmi.nu)
            return self.demand
        self.demand = self.F @ x
        return np.clip(self.demand, -self.u_max, self.u_max)

    step = __call__


@dataclass
class TrackRun:
    """Closed loop on the track (:func:`simulate_constrained`).

    t : sample times (s); signals : ``{name: array}`` outputs (8.40) and
    controls (SI); states : array (N, n) of x(k) (if kept); law : its name;
    demanded_over : samples where the law's demand exceeded an input bound
    (before any clipping or projection); steps : on-line
    :class:`ConstrainedStep` list.
    """

    t: np.ndarray
    signals: dict
    states: np.ndarray | None
    law: str
    demanded_over: int = 0
    steps: list = field(default_factory=list)


def simulate_constrained(law, lmi: MixedLMI, p: VehicleParams, duration: float,
                         seed: int = 0, keep_states: bool = True,
                         name: str | None = None) -> TrackRun:
    """Closed loop ``x(k+1) = A x + B_2 u(k) + B_1 w(k)`` on the seeded random
    track from rest, with ``u(k) = law(x(k))``, keeping the states.

    Parameters
    ----------
    law : callable
        A law object (module doc); its ``demand`` attribute, if any, is read
        after every call. A :class:`ConstrainedLMI` is wrapped in an
        :class:`OnlineLMILaw` solved every sample.
    lmi : MixedLMI
        The plant.
    p : VehicleParams
        Track (e.g. ``dataclasses.replace(p, track_roughness=3 * p.track_roughness)``).
    duration : float
        Seconds.
    seed, keep_states, name
        Track seed, keep x(k), label.

    Returns
    -------
    TrackRun
        ``demanded_over`` is counted against the bounds of
        :func:`constraint_bounds` with their defaults.

    See Also
    --------
    railvib.controllers.sampled.simulate : the one sampled simulator, run here.
    """
    if isinstance(law, ConstrainedLMI):
        law = OnlineLMILaw(law, 1)
    u_max = np.asarray(constraint_bounds(lmi).u_max)
    rec = sampled.simulate(law, lmi, p, duration, seed, u_max)
    over = int(np.sum(np.any(np.abs(rec.demand) > u_max * (1 + 1e-9), axis=1)))
    return TrackRun(rec.t, rec.signals, rec.states if keep_states else None,
                    name or rec.law, over, list(getattr(law, "steps", [])))


def violations(run, bounds: Bounds, rtol: float = 1e-9) -> dict:
    """Samples beyond each bound in a run (a :class:`TrackRun` or any object
    with ``signals``): ``{name: count}`` (inputs, outputs)."""
    out = {}
    for s, b in zip(bounds.inputs, bounds.u_max):
        out[s] = int(np.sum(np.abs(run.signals[s]) > b * (1 + rtol)))
    for s, b in zip(bounds.outputs, bounds.y_max):
        out[s] = int(np.sum(np.abs(run.signals[s]) > b * (1 + rtol)))
    return out


def central_gain_of(lmi: MixedLMI) -> np.ndarray:
    """The unconstrained law's gain: the central H-infinity gain the LMI's
    gain approaches (:func:`~railvib.controllers.mpc.central_gain`)."""
    return lmi.F_inf


def active_table(steps):
    """Per-step report of the constraint blocks: one row per
    :class:`ConstrainedStep` with the usage of each block (1 = active),
    gamma_eff^2 and the list of active blocks."""
    import pandas as pd
    rows = []
    for k, s in enumerate(steps):
        r = {"step": k, "alpha2": s.alpha2, "gamma2_eff": s.gamma2}
        r.update({f"usage_{n}": v for n, v in s.usage.items()})
        r["active"] = ",".join(s.active())
        rows.append(r)
    return pd.DataFrame(rows)
