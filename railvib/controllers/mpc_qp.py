r"""Real-time constrained MPC: a condensed QP around the unconstrained gain.

The thesis's MPC (section 8.5) solves an LMI at every sample; with input and
deflection bounds that LMI (:class:`~railvib.controllers.mpc_constrained.ConstrainedLMI`)
takes far longer than the 1 ms sample. This module states the same
control problem as a small quadratic programme whose data change with the
state only through its bounds, solved by an embedded, warm-started QP
solver at every sample.

Parts of the QP law
-------------------
* :func:`game_cost`: the cost matrices for which the unconstrained optimum
  is exactly the central gain ``F_inf`` the thesis's LMI approaches.
* :func:`condense`: the condensed QP (a :class:`CondensedQP`) for given
  input blocks and constraint points.
* :class:`QPMPC`: the law, ``u = F_inf x + c_0`` with ``c`` the QP's
  solution; a small object with ``name``, ``sample_time``, ``__call__(x)``,
  ``reset()`` and honest counters (QP failures, demanded inputs beyond a
  bound, the last solve's iterations).
* :data:`SOLVERS`: the QP solvers it can call (DAQP, OSQP, PIQP, ProxQP),
  each through its persistent, warm-startable interface; the ones not
  installed raise ImportError when asked for.

The problem (closed-loop paradigm)
----------------------------------
Let ``F`` be the central H-infinity gain and ``P`` the stabilising solution
of the game Riccati equation (:func:`~railvib.controllers.mpc.central_gain`),
and

.. math::

    \Pi = (P^{-1} - B_1 B_1^T / \gamma^2)^{-1}, \qquad
    R_\Pi = D_{zu}^T D_{zu} + B_2^T \Pi B_2,

so that ``F = -R_Pi^-1 (B_2' Pi A + D_zu' C_z)``. With the stage cost
:math:`\ell(x, u) = z^T z + x^T (\Pi - P) x` (z of section 8.5.4) the game
Riccati equation reads :math:`\Pi = A^T \Pi A + C_z^T C_z + (\Pi - P) - G
R_\Pi^{-1} G^T`, i.e. ``Pi`` is the LQ cost-to-go of that stage cost and
``F`` its LQ gain, and for any input sequence of a stable loop

.. math::

    \sum_{k \ge 0} \ell(x_k, u_k) = x_0^T \Pi x_0
    + \sum_{k \ge 0} (u_k - F x_k)^T R_\Pi (u_k - F x_k).

The law writes ``u_k = F x_k + c_k`` and optimises the perturbations
``c_k``, held over ``blocks`` (move blocking: ``c`` takes one value per
block, zero after the last block), predicted with the track velocity set to
zero (it is white noise, so zero is its conditional mean). The QP is

.. math::

    \min_{c, s}\ \sum_b L_b\, c_b^T R_\Pi c_b + \rho_1 \textstyle\sum_o s_o
    + \rho_2 \textstyle\sum_o s_o^2
    \quad \text{s.t.}\quad
    |F x_j + c_{b(j)}| \le \bar u \ (j \text{ at the block starts}),\quad
    |y_{o}(j)| \le (1 - m)\, \bar y + s_o,\ s_o \ge 0,

with ``x_j = A_cl^j x + sum_i A_cl^(j-1-i) B_2 c_b(i)``, ``A_cl = A + B_2
F``, ``y_o`` the suspension deflections at the constraint points ``j`` of
``points``, ``m`` the tightening margin and one slack ``s_o`` per
deflection (the worst predicted exceedance over the horizon, penalised
exactly by the linear term for ``rho_1`` large). The cost does not depend on
the state; the state enters the bounds only (``l - G x <= A v <= u - G x``).
Hence:

* where no bound is active the optimum is ``c = 0`` and the law *is* the
  unconstrained gain ``F`` (the test suite checks this against the
  finite-horizon LQ solution computed by a backward Riccati recursion);
* the input bound of the first sample is a simple bound on ``c_0``: the
  solution satisfies it to the solver's tolerance, and :class:`QPMPC`
  counts every sample where it does not (``demanded_over``) instead of
  assuming it;
* the deflection bound is *soft*: the controller cannot change the
  deflection of the next few samples (force acts on it through a double
  integration), and the track can drive it beyond any bound the actuators
  cannot counter; a soft bound keeps the QP feasible, and the records show
  how often the deflection actually passes the bound.

Input scaling: the variables are ``c / u_max`` and ``s / y_max``, and the
Hessian is normalised by its largest diagonal entry, so the problem is well
conditioned for every solver.

Solvers
-------
``daqp`` (dual active set, Arnström et al. 2022): ``daqp.Model`` keeps its
workspace and working set between solves (warm start), simple bounds on
the leading variables (``c_0`` and the slacks) handled as bounds.
``osqp`` (ADMM): ``osqp.OSQP`` with ``warm_starting`` and solution
polishing. ``piqp`` (proximal interior point): ``piqp.DenseSolver``,
updated bounds. ``proxqp`` (proxsuite's dense ProxQP): warm start from the
previous result. The choice between them is measured in
``benchmarks/bench_mpc.py``, not asserted here.

Units: SI (N, V, m, s) at the interface; the QP variables are scaled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .design import Design, state_feedback
from .mpc import MPC_OUTPUTS, MixedLMI

__all__ = ["SOLVERS", "DEFAULT_BLOCKS", "DEFAULT_MARGIN", "game_cost", "CondensedQP",
           "condense", "default_points", "RearPreview", "QPMPC", "qp_mpc",
           "finite_horizon_gain", "qp_design"]

#: QP solvers :class:`QPMPC` can use (each imported only when asked for).
SOLVERS = ("daqp", "osqp", "piqp", "proxqp")

#: Default move blocking, block lengths in samples (horizon 127 samples).
DEFAULT_BLOCKS = (1, 2, 4, 8, 16, 32, 64)
#: Default tightening of the predicted deflection bound, a tenth of it (the
#: prediction sets the track to zero, so the real deflection runs above it).
DEFAULT_MARGIN = 0.1

_BIG = 1e20
#: The input bounds in the QP, as a fraction of the true bounds: a hair inside,
#: so that a solution within the solvers' tolerance (~1e-6) still keeps them.
_U_INSIDE = 1.0 - 1e-5


def game_cost(lmi: MixedLMI):
    r"""Cost matrices whose unconstrained LQ optimum is the central gain.

    Parameters
    ----------
    lmi : MixedLMI
        Supplies the plant, gamma^2, the central gain ``F_inf`` and the game
        Riccati solution ``P_inf``.

    Returns
    -------
    Pi : ndarray
        Shape ``(n, n)``: :math:`(P^{-1} - B_1 B_1^T/\gamma^2)^{-1}`, the
        cost-to-go of the stage cost ``z'z + x'(Pi - P)x`` under ``F_inf``.
    R_pi : ndarray
        Shape ``(n_u, n_u)``: :math:`D_{zu}^T D_{zu} + B_2^T \Pi B_2`, the
        weight of the perturbations ``c = u - F_inf x``.
    Q_extra : ndarray
        Shape ``(n, n)``: ``Pi - P`` (positive semidefinite), added to
        ``Cz'Cz`` in the stage cost.

    Notes
    -----
    Module doc, "The problem". The Riccati residual is not checked here
    (:func:`~railvib.controllers.mpc.central_gain` checks it).
    """
    if not isinstance(lmi, MixedLMI):
        raise ValueError("lmi must be a MixedLMI")
    P, B1, B2 = lmi.P_inf, lmi.B1, lmi.B2
    Pi = np.linalg.inv(np.linalg.inv(P) - B1 @ B1.T / lmi.gamma2)
    Pi = 0.5 * (Pi + Pi.T)
    Ru = lmi.Dzu.T @ lmi.Dzu + B2.T @ Pi @ B2
    return Pi, 0.5 * (Ru + Ru.T), Pi - P


def finite_horizon_gain(lmi: MixedLMI, horizon: int) -> np.ndarray:
    r"""First-move gain of the finite-horizon LQ problem of the module doc,
    by a backward Riccati recursion (an independent route to the QP's
    unconstrained solution).

    Parameters
    ----------
    lmi : MixedLMI
    horizon : int
        Number of free moves N >= 1; terminal cost ``x_N' Pi x_N``.

    Returns
    -------
    ndarray
        Shape ``(n_u, n)``: ``K_0`` with ``u_0 = K_0 x_0`` minimising
        :math:`\sum_{k<N} \ell(x_k, u_k) + x_N^T \Pi x_N`.

    Notes
    -----
    With :math:`S = C_z^T D_{zu}`, :math:`Q = C_z^T C_z + \Pi - P`,
    :math:`R = D_{zu}^T D_{zu}`:

    .. math::

        K_k = -(R + B_2^T X_{k+1} B_2)^{-1}(B_2^T X_{k+1} A + S^T),\quad
        X_k = A^T X_{k+1} A + Q - (A^T X_{k+1} B_2 + S)(R + B_2^T X_{k+1} B_2)^{-1}(\cdot)^T,

    from ``X_N = Pi``.
    """
    if not (isinstance(horizon, (int, np.integer)) and horizon >= 1):
        raise ValueError(f"horizon must be a positive integer, got {horizon!r}")
    Pi, _, Qx = game_cost(lmi)
    A, B, Cz, Dzu = lmi.A, lmi.B2, lmi.Cz, lmi.Dzu
    Q, R, S = Cz.T @ Cz + Qx, Dzu.T @ Dzu, Cz.T @ Dzu
    X = Pi
    K = None
    for _ in range(int(horizon)):
        Rk = R + B.T @ X @ B
        Gk = A.T @ X @ B + S
        K = -np.linalg.solve(Rk, Gk.T)
        X = A.T @ X @ A + Q + Gk @ K
        X = 0.5 * (X + X.T)
    return K


def default_points(horizon: int) -> tuple:
    """Samples ahead at which the deflections are constrained: every sample
    up to 10, then about 12 % apart, and the last sample of the horizon."""
    pts, j = list(range(1, min(horizon, 10) + 1)), 10
    while j < horizon:
        j = min(horizon, max(j + 1, int(round(j * 1.12))))
        pts.append(j)
    return tuple(sorted(set(pts)))


@dataclass(frozen=True)
class CondensedQP:
    """The condensed QP of the module doc, in scaled variables.

    Variables ``v = [c_0 / u_max (n_u), s / y_max (n_s), c_1 / u_max, ...]``;
    the first ``n_simple = n_u + n_s`` rows of ``A`` are the identity (simple
    bounds). Constraints ``lower - G x <= A v <= upper - G x``; cost
    ``0.5 v' H v + f' v``. ``F`` the gain, ``u_scale`` (n_u,) the input
    scaling (N, V), ``blocks`` and ``points`` the structure, ``kinds`` a
    label per row (``"u0"``, ``"slack"``, ``"defl+"``, ``"defl-"``, ``"u"``).
    ``W_rear`` (m, horizon): the rows' response to the rear track velocities
    over the horizon (m/s), for the preview (:class:`QPMPC`); the rows'
    offsets are then ``G x + W_rear w_rear``.
    """

    H: np.ndarray
    f: np.ndarray
    A: np.ndarray
    G: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    n_simple: int
    F: np.ndarray
    u_scale: np.ndarray
    blocks: tuple
    points: tuple
    kinds: tuple
    margin: float
    W_rear: np.ndarray

    @property
    def n_var(self) -> int:
        """Number of variables."""
        return self.H.shape[0]

    def bounds_at(self, x):
        """``(lower, upper)`` of ``A v`` at the state x (SI)."""
        g = self.G @ x
        return self.lower - g, self.upper - g


def condense(lmi: MixedLMI, bounds, blocks=DEFAULT_BLOCKS, points=None,
             margin: float = 0.0, soft_linear: float = 1e3,
             soft_quadratic: float = 1e2) -> CondensedQP:
    r"""Build the condensed QP of the module doc.

    Parameters
    ----------
    lmi : MixedLMI
        Plant, central gain and game Riccati solution.
    bounds : Bounds
        From :func:`railvib.controllers.mpc_constrained.constraint_bounds`;
        its bounded outputs (the deflections) become the soft constraints.
    blocks : sequence of int
        Block lengths (samples) of the perturbation ``c``; the first block's
        value is the applied ``c_0``.
    points : sequence of int, optional
        Samples ahead (1..horizon) where the deflections are constrained
        (default :func:`default_points`).
    margin : float
        Tightening: the predicted deflections are bounded by
        ``(1 - margin) y_max`` (0 <= margin < 1).
    soft_linear, soft_quadratic : float
        Weights rho_1, rho_2 of the slack (in the scaled variables,
        relative to the normalised Hessian).

    Returns
    -------
    CondensedQP

    Raises
    ------
    ValueError
        For empty or non-positive blocks, points outside the horizon, a
        margin outside [0, 1) or non-positive weights.
    """
    blocks = tuple(int(b) for b in blocks)
    if not blocks or any(b < 1 for b in blocks) or blocks[0] != 1:
        raise ValueError("blocks must be positive integers, the first equal to 1")
    N = sum(blocks)
    points = default_points(N) if points is None else tuple(sorted(set(int(j) for j in points)))
    if any(not 1 <= j <= N for j in points):
        raise ValueError(f"points must lie in 1..{N}")
    if not (0.0 <= margin < 1.0):
        raise ValueError(f"margin must be in [0, 1), got {margin!r}")
    if not (soft_linear > 0 and soft_quadratic > 0):
        raise ValueError("soft weights must be positive")
    F = lmi.F_inf
    _, Ru, _ = game_cost(lmi)
    pl = lmi.plant
    A, B2 = pl.A, pl.B2
    n, nu = A.shape[0], B2.shape[1]
    u_max = np.asarray(bounds.u_max, float)
    if u_max.shape != (nu,):
        raise ValueError("bounds do not match the plant's inputs")
    y_idx = [MPC_OUTPUTS.index(s) for s in bounds.outputs]
    y_max = np.asarray(bounds.y_max, float)
    ns = len(y_idx)
    Cy = pl.C[y_idx]
    if ns and np.any(pl.D1u[y_idx] != 0):
        raise ValueError("bounded outputs must not feed through the inputs")
    nb = len(blocks)
    starts = np.cumsum((0,) + blocks)[:-1]
    block_of = np.repeat(np.arange(nb), blocks)
    # variable layout: c_0 (nu), s (ns), c_1..c_{nb-1} (nu each)
    def col(b):
        return slice(0, nu) if b == 0 else slice(nu + ns + (b - 1) * nu, nu + ns + b * nu)
    nv = nu * nb + ns
    Du = np.diag(u_max)
    Acl = A + B2 @ F
    Phi = np.eye(n)
    Gam = np.zeros((n, nv))
    Phis, Gams = [Phi], [Gam]
    # response of x_j to the rear track velocities w_r(0..N-1): Wx[j] (n, N)
    b_rear = pl.B1[:, 1]
    Wx = np.zeros((n, N))
    Wxs = [Wx]
    for j in range(N):
        Gam = Acl @ Gam
        Gam[:, col(block_of[j])] += B2 @ Du
        Phi = Acl @ Phi
        Wx = Acl @ Wx
        Wx[:, j] += b_rear
        Phis.append(Phi)
        Gams.append(Gam)
        Wxs.append(Wx)
    rows_W = []
    rows_A, rows_G, lo, up, kinds = [], [], [], [], []
    # simple bounds: c_0 and s
    for i in range(nu):
        r = np.zeros(nv)
        r[i] = 1.0
        rows_A.append(r)
        rows_G.append(F[i] / u_max[i])
        rows_W.append(np.zeros(N))
        lo.append(-_U_INSIDE)
        up.append(_U_INSIDE)
        kinds.append("u0")
    for o in range(ns):
        r = np.zeros(nv)
        r[nu + o] = 1.0
        rows_A.append(r)
        rows_G.append(np.zeros(n))
        rows_W.append(np.zeros(N))
        lo.append(0.0)
        up.append(_BIG)
        kinds.append("slack")
    yb = (1.0 - margin) * y_max
    for j in points:
        for o in range(ns):
            a = Cy[o] @ Gams[j] / y_max[o]
            g = Cy[o] @ Phis[j] / y_max[o]
            wr = Cy[o] @ Wxs[j] / y_max[o]
            rows_W += [wr, wr]
            r = a.copy()
            r[nu + o] -= 1.0                      # y - s <= yb
            rows_A.append(r)
            rows_G.append(g)
            lo.append(-_BIG)
            up.append(yb[o] / y_max[o])
            kinds.append("defl+")
            r = a.copy()
            r[nu + o] += 1.0                      # y + s >= -yb
            rows_A.append(r)
            rows_G.append(g)
            lo.append(-yb[o] / y_max[o])
            up.append(_BIG)
            kinds.append("defl-")
    for b in range(1, nb):
        j = starts[b]
        M = F @ Gams[j]
        M[:, col(b)] += Du
        Gx = F @ Phis[j]
        Wu = F @ Wxs[j]
        for i in range(nu):
            rows_A.append(M[i] / u_max[i])
            rows_G.append(Gx[i] / u_max[i])
            rows_W.append(Wu[i] / u_max[i])
            lo.append(-_U_INSIDE)
            up.append(_U_INSIDE)
            kinds.append("u")
    H = np.zeros((nv, nv))
    Rs = Du @ Ru @ Du
    for b in range(nb):
        H[col(b), col(b)] = blocks[b] * Rs
    scale = float(np.max(np.diag(H)))
    H /= scale
    f = np.zeros(nv)
    for o in range(ns):
        H[nu + o, nu + o] = soft_quadratic
        f[nu + o] = soft_linear
    return CondensedQP(H, f, np.array(rows_A), np.array(rows_G), np.array(lo), np.array(up),
                       nu + ns, F.copy(), u_max.copy(), blocks, points, tuple(kinds),
                       float(margin), np.array(rows_W))


# ---------------------------------------------------------------------------
# Solver back ends: setup(qp) once; solve(lower, upper) -> (v, ok, iterations)
# ---------------------------------------------------------------------------

class _DAQP:
    def __init__(self, qp: CondensedQP):
        import daqp
        self.m = daqp.Model()
        ns = qp.n_simple
        self.H = np.ascontiguousarray(qp.H)
        self.f = qp.f.copy()
        self.A = np.ascontiguousarray(qp.A[ns:])
        # DAQP takes the simple bounds as the first elements of the bound vectors
        self.bu = np.minimum(qp.upper, 1e30).copy()
        self.bl = np.maximum(qp.lower, -1e30).copy()
        self.sense = np.zeros(self.bu.size, dtype=np.int32)
        self.m.setup(self.H, self.f, self.A, self.bu, self.bl, self.sense)

    def solve(self, lower, upper):
        self.bu[:] = upper
        self.bl[:] = lower
        self.m.update(bupper=self.bu, blower=self.bl)
        v, _, flag, info = self.m.solve()
        return v, flag >= 1, int(info["iterations"])


class _OSQP:
    def __init__(self, qp: CondensedQP):
        import osqp
        import scipy.sparse as sp
        self.p = osqp.OSQP()
        self.p.setup(sp.triu(sp.csc_matrix(qp.H), format="csc"), qp.f.copy(),
                     sp.csc_matrix(qp.A), qp.lower.copy(), qp.upper.copy(), verbose=False,
                     warm_starting=True, polishing=True, eps_abs=1e-5, eps_rel=1e-5,
                     max_iter=4000)

    def solve(self, lower, upper):
        self.p.update(l=lower, u=upper)
        r = self.p.solve()
        return r.x, r.info.status_val == 1, int(r.info.iter)


class _PIQP:
    def __init__(self, qp: CondensedQP):
        import piqp
        self.s = piqp.DenseSolver()
        self.s.settings.verbose = False
        self.s.settings.compute_timings = False
        ns = qp.n_simple
        self.ns = ns
        self.G = np.asfortranarray(qp.A[ns:])
        self.xl = np.full(qp.n_var, -np.inf)
        self.xu = np.full(qp.n_var, np.inf)
        self.xl[:ns], self.xu[:ns] = qp.lower[:ns], np.minimum(qp.upper[:ns], np.inf)
        self.xu[self.xu >= _BIG] = np.inf
        hl, hu = qp.lower[ns:].copy(), qp.upper[ns:].copy()
        hl[hl <= -_BIG], hu[hu >= _BIG] = -np.inf, np.inf
        self.s.setup(np.asfortranarray(qp.H), qp.f.copy(), None, None, self.G, hl, hu,
                     self.xl, self.xu)

    def solve(self, lower, upper):
        ns = self.ns
        xl, xu = lower[:ns].copy(), upper[:ns].copy()
        xu[xu >= _BIG] = np.inf
        self.xl[:ns], self.xu[:ns] = xl, xu
        hl, hu = lower[ns:].copy(), upper[ns:].copy()
        hl[hl <= -_BIG], hu[hu >= _BIG] = -np.inf, np.inf
        self.s.update(h_l=hl, h_u=hu, x_l=self.xl, x_u=self.xu)
        status = self.s.solve()
        return self.s.result.x, status.value == 1, int(self.s.result.info.iter)


class _ProxQP:
    def __init__(self, qp: CondensedQP):
        from proxsuite import proxqp
        n, m = qp.n_var, qp.A.shape[0]
        self.qp = proxqp.dense.QP(n, 0, m)
        self.qp.settings.initial_guess = proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        self.qp.settings.eps_abs = 1e-7
        self.qp.settings.verbose = False
        # keep every array alive: the bindings may keep references to them
        self._data = (np.array(qp.H), qp.f.copy(), np.zeros((0, n)), np.zeros(0), np.array(qp.A),
                      qp.lower.copy(), qp.upper.copy())
        self.qp.init(*self._data)
        self.qp.solve()          # an update before the first solve crashes proxsuite 0.8
        self._solved = proxqp.QPSolverOutput.PROXQP_SOLVED

    def solve(self, lower, upper):
        self._lu = (lower, upper)
        self.qp.update(l=lower, u=upper)
        self.qp.solve()
        r = self.qp.results
        return r.x, r.info.status == self._solved, int(r.info.iter)


_BACKENDS = {"daqp": _DAQP, "osqp": _OSQP, "piqp": _PIQP, "proxqp": _ProxQP}


class RearPreview:
    r"""The rear wheelset's track velocities over the horizon, from the front
    ones the states have already shown (wheelbase preview).

    The rear input is the front one delayed by ``d = round(tau / Ts)``
    samples (:func:`railvib.track.random_track`, (3.20)). The law sees the
    states and its own inputs, so the track velocities of the previous
    sample follow from the model:

    .. math::

        w(k-1) = B_1^{+} \left(x(k) - A x(k-1) - B_2 u(k-1)\right),

    and for ``j < d`` the rear velocity ``w_r(k + j) = w_f(k + j - d)`` is a
    front velocity already recovered. Velocities before the law's first call
    are taken as zero (it knows nothing of them).

    Parameters
    ----------
    lmi : MixedLMI
        The plant (A, B_1, B_2).
    delay_samples : int
        ``d``; must be at least the horizon.
    horizon : int
        Samples of preview returned by :meth:`window`.
    """

    def __init__(self, lmi: MixedLMI, delay_samples: int, horizon: int):
        d, N = int(delay_samples), int(horizon)
        if not (N >= 1 and d >= N):
            raise ValueError(f"the delay ({d} samples) must be at least the horizon ({N})")
        self.d, self.N = d, N
        self._A, self._B2 = lmi.A, lmi.B2
        self._B1p = np.linalg.pinv(lmi.B1)
        self.reset()

    def reset(self):
        """Forget the recovered velocities."""
        self._hist = np.zeros(2 * self.d)
        self._x, self._u, self._k = None, None, 0

    def observe(self, x):
        """Record the state of this sample (recovers w(k-1) from the last one)."""
        k = self._k
        if self._x is not None:
            w = self._B1p @ (x - self._A @ self._x - self._B2 @ self._u)
            i = (k - 1) % self.d
            self._hist[i] = self._hist[i + self.d] = w[0]
        self._x = x

    def applied(self, u):
        """Record the input applied at this sample; advance to the next."""
        self._u = u
        self._k += 1

    def window(self) -> np.ndarray:
        """``w_r(k .. k + N - 1)`` (m/s), shape (N,)."""
        s = self._k % self.d
        return self._hist[s:s + self.N]


class QPMPC:
    r"""Condensed QP MPC (module doc): ``u = F_inf x + c_0`` at every sample.

    Parameters
    ----------
    qp : CondensedQP
        From :func:`condense`.
    solver : str
        One of :data:`SOLVERS`.
    name : str, optional
        Label (default ``"QP MPC (<solver>)"``).
    sample_time : float
        Sample time (s) of the model the QP was built on.
    preview : RearPreview, optional
        Add the rear track velocities it recovers to the predictions of the
        constrained rows (``W_rear`` of :class:`CondensedQP`); the cost is
        unchanged, so the law is still ``F_inf x`` where no bound is near.

    Attributes
    ----------
    demand : ndarray
        Shape ``(n_u,)``: the input the QP demanded at the last call, before
        any clipping (N, V).
    failures : int
        Calls where the solver did not report success; the law then applies
        the unconstrained input clipped to the bounds (counted, not hidden).
    demanded_over : int
        Calls where the demanded input exceeded a bound (relative tolerance
        1e-6: solver tolerance); the applied input is then clipped.
    iterations : int
        The last solve's iterations.

    Notes
    -----
    The solver object is set up once; every call updates the bounds only,
    so the active-set and ADMM solvers start from the previous solution
    (warm start). :meth:`reset` rebuilds it (a cold start) and zeroes the
    counters.
    """

    def __init__(self, qp: CondensedQP, solver: str = "daqp", name: str | None = None,
                 sample_time: float = 1e-3, preview: RearPreview | None = None):
        if solver not in SOLVERS:
            raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
        if not (isinstance(sample_time, (int, float)) and math.isfinite(sample_time)
                and sample_time > 0):
            raise ValueError(f"sample_time must be positive, got {sample_time!r}")
        if preview is not None and preview.N != qp.W_rear.shape[1]:
            raise ValueError("the preview's horizon must equal the QP's")
        self.qp, self.solver, self.preview = qp, solver, preview
        self.name = name or (f"QP MPC ({solver}" + (", rear preview)" if preview else ")"))
        self.sample_time = float(sample_time)
        self._u_max = qp.u_scale
        self._nu = qp.F.shape[0]
        self.reset()

    def reset(self):
        """Cold start: a new solver workspace, counters zeroed."""
        self._backend = _BACKENDS[self.solver](self.qp)
        self.failures = self.demanded_over = self.calls = self.iterations = 0
        self.demand = np.zeros(self._nu)
        if self.preview is not None:
            self.preview.reset()

    def __call__(self, x) -> np.ndarray:
        """Input u (N, V) at the state x (SI, shape (n,))."""
        qp = self.qp
        g = qp.G @ x
        if self.preview is not None:
            self.preview.observe(x)
            g = g + qp.W_rear @ self.preview.window()
        v, ok, it = self._backend.solve(qp.lower - g, qp.upper - g)
        self.calls += 1
        self.iterations = it
        u_free = qp.F @ x
        if not ok or v is None or not np.all(np.isfinite(v[:self._nu])):
            self.failures += 1
            self.demand = u_free
        else:
            self.demand = u_free + v[:self._nu] * self._u_max
        u = self.demand
        if np.any(np.abs(u) > self._u_max * (1 + 1e-6)):
            self.demanded_over += 1
            u = np.clip(u, -self._u_max, self._u_max)
        if self.preview is not None:
            self.preview.applied(u)
        return u

    step = __call__


def qp_mpc(lmi: MixedLMI, bounds, solver: str = "daqp", margin: float = DEFAULT_MARGIN,
           blocks=DEFAULT_BLOCKS, points=None, name: str | None = None,
           preview_delay: int | None = None) -> QPMPC:
    """The QP law on the plant of ``lmi`` with ``bounds``: :func:`condense`
    then :class:`QPMPC` (arguments as there); ``preview_delay`` (samples,
    e.g. ``round(p.delay / lmi.Ts)``) adds a :class:`RearPreview`."""
    qp = condense(lmi, bounds, blocks=blocks, points=points, margin=margin)
    preview = (None if preview_delay is None
               else RearPreview(lmi, preview_delay, qp.W_rear.shape[1]))
    return QPMPC(qp, solver, name=name, sample_time=lmi.Ts, preview=preview)


def qp_design(lmi: MixedLMI, bounds, name: str = "QP MPC", **kwargs) -> Design:
    """The QP law of :func:`qp_mpc` as a sampled :class:`~railvib.controllers.design.Design`.

    ``law`` is the :class:`QPMPC` (what a sampled simulation applies, e.g.
    :func:`railvib.controllers.mpc_compare.simulate_law`); ``gain`` is its
    linearisation ``F_inf`` (the law where no bound is near), which the
    linear studies close. Keyword arguments go to :func:`qp_mpc`.
    """
    law = qp_mpc(lmi, bounds, name=name, **kwargs)
    return state_feedback(name, np.asarray(lmi.F_inf, float), tuple(lmi.plant.inputs),
                          sample_time=lmi.Ts, law=law, bounds=bounds,
                          solver=kwargs.get("solver", "daqp"))

