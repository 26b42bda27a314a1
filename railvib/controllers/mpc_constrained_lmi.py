r"""The constrained LMI of the MPC: (8.49)-(8.50) with the constraint LMIs (8.51)-(8.52).

:class:`ConstrainedLMI` adds the input and state constraint LMIs of Kothare,
Balakrishnan & Morari (1996) to the LMI of
:class:`~railvib.controllers.mpc.MixedLMI`, compiled once as a DPP problem
(x0 is a cvxpy Parameter, and so are the state-dependent bounds of a
:class:`railvib.controllers.mpc_bounds.Bounds`). :meth:`ConstrainedLMI.solve`
returns a :class:`ConstrainedStep` that reports which constraint blocks are
active (their usage, 1 = active); :meth:`ConstrainedLMI.verify` checks a
solution by eigenvalues, independently of the solver. The laws that use it
are :class:`railvib.controllers.mpc_laws.OnlineLMILaw` (solved on line) and
:func:`railvib.controllers.mpc_offline.offline_ellipsoids` (solved off
line).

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

References
----------
Kothare, M. V., Balakrishnan, V., Morari, M. (1996). Robust constrained model
predictive control using linear matrix inequalities. Automatica 32(10).
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass

import numpy as np

from .mpc import MPC_OUTPUTS, GAMMA2, LMIError, MixedLMI, MPCStep, SOLVER_OPTIONS
from .mpc_bounds import Bounds

__all__ = ["ConstrainedStep", "ConstrainedLMI"]


#: Tolerance on a bound in the independent checks (relative, solver tolerance ~1e-7).
_BOUND_RTOL = 1e-5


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
        From :func:`~railvib.controllers.mpc_bounds.constraint_bounds`.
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
        (used by :func:`~railvib.controllers.mpc_offline.offline_ellipsoids`;
        pass ``Q_outer`` to :meth:`solve`).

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
