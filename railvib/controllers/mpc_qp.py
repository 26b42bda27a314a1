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
* What the law knows of the track (its
  :class:`~railvib.controllers.sampled.Information`): nothing ahead (no
  preview), the rear wheelset's track from the front's
  (:class:`RearPreview`, recovered from the states), or a track database
  (:class:`TrackPreview`, read through the simulator's view, which refuses
  anything beyond the class).
* :func:`plan_mpc`: the planning law, the same first move with an open-loop
  plan of the suspension forces over several seconds after it (module doc,
  "The planning law"); the law ``benchmarks/bench_mpc.py`` measures against
  the clairvoyant limit of :mod:`railvib.controllers.clairvoyant`.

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

The planning law (open loop after the first move)
-------------------------------------------------
With ``closed_samples=1`` the prediction keeps ``u_0 = F x + c_0`` and
makes every later input a block value itself, ``u_j = c_{b(j)}`` (only
``tail_inputs`` move; the others are zero): those inputs are then simple
bounds ``|c_b| <= u_max`` that hold over the whole block, so the plan is
one the actuators can follow, which the closed-loop prediction (bounded at
the block starts only, with ``F x_j`` asking for more than the bound in
between) is not. The cost keeps ``c_0^T R_Pi c_0`` and weights the plan's
inputs by ``open_weight L_b R_Pi`` (restricted to ``tail_inputs``); with no
bound near, ``c = 0`` is still optimal and the law is ``F x``. The
deflection rows can be DAQP's soft constraints (``soft="rows"``: one
two-sided row per point and output, each with its own penalty, no slack
variable). The prediction's response to the known track is open loop too,
so it shifts with the record and is updated in O(n^2) per sample
(``_PreviewResponse``) instead of the product of the rows with the
window. A cap on DAQP's iterations (``iter_limit``) bounds the step time;
a sample that reaches it applies the last solved plan's input for that
sample, counted in :attr:`QPMPC.fallbacks`.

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
from .sampled import Information

__all__ = ["SOLVERS", "DEFAULT_BLOCKS", "DEFAULT_MARGIN", "game_cost", "CondensedQP",
           "condense", "default_points", "RearPreview", "TrackPreview", "QPMPC", "qp_mpc",
           "finite_horizon_gain", "qp_design", "PLAN_BLOCKS", "PLAN_MARGIN",
           "PLAN_ITER_LIMIT", "PLAN_OPEN_WEIGHT", "PLAN_LOOKAHEAD_M", "plan_points",
           "plan_mpc"]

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
    ``W_rear`` and ``W_front`` (m, horizon): the rows' response to the rear
    and front track velocities over the horizon (m/s), for a preview
    (:class:`QPMPC`); the rows' offsets are then ``G x + W_front w_front +
    W_rear w_rear`` with the velocities the law knows (zero, their mean,
    for the others). ``closed``: samples predicted in closed loop (the
    rest open loop); ``A_open``, ``B1`` the plant's; ``defl_rows`` the
    deflection rows (in the order point, output, upper then lower),
    ``defl_points`` the points and ``defl_C`` the bounded outputs' rows
    divided by their bounds (for the recursive preview of :class:`QPMPC`).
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
    W_front: np.ndarray
    closed: int = 0
    A_open: np.ndarray | None = None
    B1: np.ndarray | None = None
    defl_rows: np.ndarray | None = None
    defl_points: np.ndarray | None = None
    defl_C: np.ndarray | None = None
    soft_rows: tuple | None = None
    block_of: np.ndarray | None = None
    open_cols: tuple | None = None
    tail_inputs: tuple | None = None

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
             soft_quadratic: float = 1e2, tightening=None,
             inputs_at_points: bool = False, slack_edges=(), closed_samples=None,
             open_weight: float = 1.0, soft: str = "slack",
             tail_inputs=None) -> CondensedQP:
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
    tightening : array_like, optional
        Shape (horizon,): a further tightening per sample ahead, the bound
        at sample j being ``(1 - tightening[j-1]) (1 - margin) y_max``
        (e.g. a tube growing with the unknown track); default none.
    inputs_at_points : bool
        Bound the predicted inputs ``F x_j + c_b(j)`` at the deflection
        points too (default: at the block starts only).
    slack_edges : sequence of int
        Samples ahead that split the points into groups with a slack each
        (per output): a point ``j`` is in the group of the edges below it.
        Default none: one slack per output, the worst predicted exceedance
        over the whole horizon.
    closed_samples : int, optional
        Samples ahead over which the prediction keeps the gain, ``u_j = F x_j
        + c_b(j)`` (a block start in 1..horizon; default the whole horizon).
        After them every input is a block value itself (the planning law of
        the module doc, ``closed_samples=1``).
    open_weight : float
        Factor on the cost of the open-loop block values (the planning law).
    soft : str
        ``"slack"`` (a slack variable per output and group of points) or
        ``"rows"`` (DAQP's soft constraints: each deflection row with its own
        penalty, no slack variable).
    tail_inputs : sequence of int, optional
        The inputs that move after ``closed_samples`` (indices into the
        plant's inputs; default all).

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
    if tightening is not None:
        tightening = np.asarray(tightening, float)
        if tightening.shape != (N,) or np.any(tightening < 0) or np.any(tightening >= 1):
            raise ValueError(f"tightening must have shape ({N},) with values in [0, 1)")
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
    edges = tuple(sorted(set(int(e) for e in slack_edges)))
    if any(not 1 <= e < N for e in edges):
        raise ValueError(f"slack_edges must lie in 1..{N - 1}")
    if soft not in ("slack", "rows"):
        raise ValueError(f"soft must be 'slack' or 'rows', got {soft!r}")
    n_groups = len(edges) + 1
    # slacks: one per output and group of points (none with soft rows: the
    # solver penalises each row's violation itself)
    nst = ns * n_groups if soft == "slack" else 0
    closed = N if closed_samples is None else int(closed_samples)
    if not (1 <= closed <= N and (closed == N or closed in set(int(j) for j in starts))):
        raise ValueError("closed_samples must be a block start in 1..horizon")
    # open-loop blocks (start >= closed): u = c_b, simply bounded; closed-loop
    # blocks: u = F x + c_b. Layout: c_0 (nu), s (nst), the open-loop blocks,
    # then the closed-loop ones (simple bounds come first for DAQP)
    open_b = [b for b in range(1, nb) if starts[b] >= closed]
    closed_b = [b for b in range(1, nb) if starts[b] < closed]
    tail = tuple(range(nu)) if tail_inputs is None else tuple(int(i) for i in tail_inputs)
    if not tail or any(not 0 <= i < nu for i in tail):
        raise ValueError(f"tail_inputs must be input indices in 0..{nu - 1}")
    ins = {b: (tail if b in open_b else tuple(range(nu))) for b in range(nb)}
    cols, at_ = {0: slice(0, nu)}, nu + nst
    for b in open_b + closed_b:
        cols[b] = slice(at_, at_ + len(ins[b]))
        at_ += len(ins[b])
    def col(b):
        return cols[b]
    nv = at_
    Du = np.diag(u_max)
    BD = {b: B2[:, list(ins[b])] * u_max[list(ins[b])][None, :] for b in range(nb)}
    Acl = A + B2 @ F
    # x_j = Phi_j x + Gam_j v + Wf_j w_f(0..N-1) + Wr_j w_r(0..N-1); kept at the
    # samples the rows need only (the response to the track is (n, N) per sample)
    u_points = sorted(j for j in ({int(j) for j in starts[1:]}
                      | ({j for j in points if j < N} if inputs_at_points else set()))
                      if j < closed)
    need = set(points) | set(u_points)
    Phi, Gam = np.eye(n), np.zeros((n, nv))
    Wf, Wr = np.zeros((n, N)), np.zeros((n, N))
    b_front, b_rear = pl.B1[:, 0], pl.B1[:, 1]
    at = {}
    for j in range(N):
        T = Acl if j < closed else A
        Gam = T @ Gam
        Gam[:, col(block_of[j])] += BD[int(block_of[j])]
        Phi = T @ Phi
        Wf, Wr = T @ Wf, T @ Wr
        Wf[:, j] += b_front
        Wr[:, j] += b_rear
        if j + 1 in need:
            at[j + 1] = (Phi.copy(), Gam.copy(), Wf.copy(), Wr.copy())
    zero = np.zeros(N)
    rows_F, rows_W = [], []
    rows_A, rows_G, lo, up, kinds = [], [], [], [], []
    # simple bounds: c_0 and s
    for i in range(nu):
        r = np.zeros(nv)
        r[i] = 1.0
        rows_A.append(r)
        rows_G.append(F[i] / u_max[i])
        rows_F.append(zero)
        rows_W.append(zero)
        lo.append(-_U_INSIDE)
        up.append(_U_INSIDE)
        kinds.append("u0")
    for o in range(nst):
        r = np.zeros(nv)
        r[nu + o] = 1.0
        rows_A.append(r)
        rows_G.append(np.zeros(n))
        rows_F.append(zero)
        rows_W.append(zero)
        lo.append(0.0)
        up.append(_BIG)
        kinds.append("slack")
    for b in open_b:                      # open-loop inputs: simple bounds
        for i in range(len(ins[b])):
            r = np.zeros(nv)
            r[col(b).start + i] = 1.0
            rows_A.append(r)
            rows_G.append(np.zeros(n))
            rows_F.append(zero)
            rows_W.append(zero)
            lo.append(-_U_INSIDE)
            up.append(_U_INSIDE)
            kinds.append("u open")
    yb = (1.0 - margin) * y_max
    for j in points:
        Phi_j, Gam_j, Wf_j, Wr_j = at[j]
        tight = 1.0 - (tightening[j - 1] if tightening is not None else 0.0)
        so = nu + ns * sum(j > e for e in edges)       # this point's group of slacks
        for o in range(ns):
            a = Cy[o] @ Gam_j / y_max[o]
            g = Cy[o] @ Phi_j / y_max[o]
            wf = Cy[o] @ Wf_j / y_max[o]
            wr = Cy[o] @ Wr_j / y_max[o]
            if soft == "rows":                    # |y| <= yb, one soft row
                rows_F.append(wf)
                rows_W.append(wr)
                rows_A.append(a)
                rows_G.append(g)
                lo.append(-tight * yb[o] / y_max[o])
                up.append(tight * yb[o] / y_max[o])
                kinds.append("defl soft")
                continue
            rows_F += [wf, wf]
            rows_W += [wr, wr]
            r = a.copy()
            r[so + o] -= 1.0                      # y - s <= yb
            rows_A.append(r)
            rows_G.append(g)
            lo.append(-_BIG)
            up.append(tight * yb[o] / y_max[o])
            kinds.append("defl+")
            r = a.copy()
            r[so + o] += 1.0                      # y + s >= -yb
            rows_A.append(r)
            rows_G.append(g)
            lo.append(-tight * yb[o] / y_max[o])
            up.append(_BIG)
            kinds.append("defl-")
    for j in u_points:
        b = int(block_of[j])
        Phi_j, Gam_j, Wf_j, Wr_j = at[j]
        M = F @ Gam_j
        M[:, col(b)] += Du
        Gx = F @ Phi_j
        Wuf, Wur = F @ Wf_j, F @ Wr_j
        for i in range(nu):
            rows_A.append(M[i] / u_max[i])
            rows_G.append(Gx[i] / u_max[i])
            rows_F.append(Wuf[i] / u_max[i])
            rows_W.append(Wur[i] / u_max[i])
            lo.append(-_U_INSIDE)
            up.append(_U_INSIDE)
            kinds.append("u")
    H = np.zeros((nv, nv))
    Rs = Du @ Ru @ Du
    for b in range(nb):
        ix = list(ins[b])
        H[col(b), col(b)] = (blocks[b] * Rs[np.ix_(ix, ix)]
                             * (open_weight if b in open_b else 1.0))
    scale = float(np.max(np.diag(H)))
    H /= scale
    f = np.zeros(nv)
    for o in range(nst):
        H[nu + o, nu + o] = soft_quadratic
        f[nu + o] = soft_linear
    soft_w = (float(soft_linear), float(soft_quadratic)) if soft == "rows" else None
    defl = np.array([i for i, k in enumerate(kinds) if k.startswith("defl")], dtype=int)
    defl_pts = np.array(points, dtype=int)
    defl_C = Cy / y_max[:, None]
    return CondensedQP(H, f, np.array(rows_A), np.array(rows_G), np.array(lo), np.array(up),
                       nu + nst + sum(len(ins[b]) for b in open_b), F.copy(), u_max.copy(),
                       blocks, points,
                       tuple(kinds),
                       float(margin), np.array(rows_W), np.array(rows_F), closed,
                       np.asarray(A, float), np.asarray(pl.B1, float), defl, defl_pts, defl_C,
                       soft_w, block_of,
                       tuple(col(b) if b in open_b else None for b in range(nb))
                       if open_b else None, tail)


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
        soft = np.array([k == "defl soft" for k in qp.kinds])
        if qp.soft_rows is not None:
            self.sense[soft] = 8                  # DAQP's soft constraints
        self.m.setup(self.H, self.f, self.A, self.bu, self.bl, self.sense)
        if qp.soft_rows is not None:
            lin, quad = qp.soft_rows
            m = self.bu.size
            r = np.full(m, 1.0 / quad)
            w = np.full(m, lin)
            self.m.soft_weights(rho_l=r, rho_u=r, w_l=w, w_u=w)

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
    r"""The rear wheelset's track velocities ahead, from the front ones the
    states have already shown (wheelbase preview; information class
    :meth:`~railvib.controllers.sampled.Information.wheelbase`).

    The rear input is the front one delayed by ``d = round(tau / Ts)``
    samples (:func:`railvib.track.random_track`, (3.20)). The law sees the
    states and its own inputs, so the track velocities of the previous
    sample follow from the model:

    .. math::

        w(k-1) = B_1^{+} \left(x(k) - A x(k-1) - B_2 u(k-1)\right),

    and for ``j < d`` the rear velocity ``w_r(k + j) = w_f(k + j - d)`` is a
    front velocity already recovered. Velocities before the law's first call
    are taken as zero (it knows nothing of them); beyond ``d`` samples ahead
    the rear velocities are unknown (the prediction takes their mean, zero).

    Parameters
    ----------
    lmi : MixedLMI
        The plant (A, B_1, B_2).
    delay_samples : int
        ``d`` (>= 1).
    horizon : int
        Samples of the prediction; :meth:`window` returns ``min(d, horizon)``.
    """

    def __init__(self, lmi: MixedLMI, delay_samples: int, horizon: int):
        d, N = int(delay_samples), int(horizon)
        if not (N >= 1 and d >= 1):
            raise ValueError(f"the delay ({d} samples) and the horizon ({N}) must be positive")
        self.d, self.N = d, N
        self.information = Information.wheelbase(d)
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
        """``w_r(k .. k + min(d, N) - 1)`` (m/s)."""
        s = self._k % self.d
        return self._hist[s:s + min(self.d, self.N)]

    def windows(self):
        """The known velocities ahead: ``(w_front, w_rear)``, each of the
        length known (here: no front one)."""
        return _EMPTY, self.window()


_EMPTY = np.zeros(0)


class TrackPreview:
    """Track velocities ahead from a track database of ``metres`` ahead of the
    front wheelset (information class
    :meth:`~railvib.controllers.sampled.Information.lookahead`).

    The simulator hands the law a :class:`~railvib.controllers.sampled.TrackView`
    at every sample (``see``), which answers only within the class: the
    front velocities ``h = metres / (v T_s)`` samples ahead, the rear ones
    ``h + d`` (the rear wheelset is the wheelbase behind). Beyond them the
    prediction takes the mean, zero.

    Parameters
    ----------
    information : Information
        A ``"lookahead"`` class.
    horizon : int
        Samples of the prediction (the windows are cut to it).
    """

    def __init__(self, information: Information, horizon: int):
        if information.kind != "lookahead":
            raise ValueError("a track preview needs a look-ahead information class")
        self.information, self.N = information, int(horizon)
        self._nf = min(information.front, self.N)
        self._nr = min(information.rear, self.N)
        self.reset()

    def reset(self):
        """Nothing seen yet."""
        self._wf, self._wr = np.zeros(self._nf), np.zeros(self._nr)

    def see(self, view):
        """Read the windows of this sample from the view."""
        self._wf, self._wr = view.front(self._nf), view.rear(self._nr)

    def observe(self, x):
        """Nothing (the database, not the states, gives the track)."""

    def applied(self, u):
        """Nothing."""

    def windows(self):
        """``(w_front(k .. k+h-1), w_rear(k .. k+h+d-1))``, cut to the horizon (m/s)."""
        return self._wf, self._wr


class _PreviewResponse:
    r"""The bounded outputs' predicted response, at the constraint points, to
    one wheelset's known track velocities, updated in O(n^2) per sample.

    The prediction is open loop after the first move (``closed_samples=1``),
    so the part of the state ``p`` samples ahead due to the known window
    ``w(k .. k+h-1)`` (``h <= N``) is, with the running open-loop response
    :math:`S(m) = A S(m-1) + b\, w(m-1)` to every velocity known so far,

    .. math::

        R_p = S(k+p) - A^p S(k) \ (p \le h), \qquad
        R_p = A^{p-h} S(k+h) - A^p S(k) \ (p > h).

    ``S`` is kept for the ``h + 1`` samples ``k .. k+h`` (a ring), each sample
    appending one ``S`` (one matrix-vector product) and its outputs ``C S``;
    the points need the products with ``C A^p`` (precomputed) only. Exact
    (to round-off) for a window that only slides: a velocity once known is
    not revised.
    """

    def __init__(self, A, b, C, points, N: int, h: int):
        n = A.shape[0]
        self.A, self.b, self.C, self.h = A, b, C, int(h)
        pts = np.asarray(points, dtype=int)
        self.near = pts[pts <= self.h]
        self.far = pts[pts > self.h]
        need = set(pts.tolist()) | set((self.far - self.h).tolist())
        CA, Ap = {}, np.eye(n)                                           # C A^p
        for p in range(int(pts.max()) + 1):
            if p in need:
                CA[p] = C @ Ap
            Ap = A @ Ap
        ns = C.shape[0]
        self.M = np.vstack([CA[int(p)] for p in pts])
        self.Mfar = (np.vstack([CA[int(p - self.h)] for p in self.far])
                     if self.far.size else np.zeros((0, n)))
        self.ns, self.n_near = ns, self.near.size
        L = self.L = self.h + 1
        self.S = np.zeros((L, n))
        self.Y = np.zeros((L, ns))
        self.k = 0

    def start(self, window):
        """The window ``w(0 .. h-1)`` at the first sample, from rest (a loop over it)."""
        self.S[:] = 0.0
        self.Y[:] = 0.0
        self.k = 0
        x = np.zeros(self.A.shape[0])
        for m in range(1, self.h + 1):
            x = self.A @ x + self.b * window[m - 1]
            self.S[m % self.L] = x
            self.Y[m % self.L] = self.C @ x

    def shift(self, window):
        """Move on one sample; ``window[-1]`` is the velocity newly known."""
        if not self.h:
            return
        k, L = self.k, self.L
        x = self.A @ self.S[(k + self.h) % L] + self.b * window[-1]
        self.S[(k + self.h + 1) % L] = x          # overwrites S(k), no longer needed
        self.Y[(k + self.h + 1) % L] = self.C @ x
        self.k = k + 1

    def outputs(self) -> np.ndarray:
        """``C R_p`` at the points, shape (points, outputs)."""
        if not self.h:
            return np.zeros((self.M.shape[0] // self.ns, self.ns))
        k, L, ns = self.k, self.L, self.ns
        out = -(self.M @ self.S[k % L]).reshape(-1, ns)
        out[:self.n_near] += self.Y[(k + self.near) % L]
        if self.far.size:
            out[self.n_near:] += (self.Mfar @ self.S[(k + self.h) % L]).reshape(-1, ns)
        return out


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
    preview : RearPreview or TrackPreview, optional
        Add the track velocities it knows ahead to the predictions of the
        constrained rows (``W_front``, ``W_rear`` of :class:`CondensedQP`);
        the cost is unchanged, so the law is still ``F_inf x`` where no bound
        is near. The law's ``information`` is the preview's (sensors only
        without one).
    iter_limit : int, optional
        Cap on the solver's iterations per step (DAQP); a step that reaches
        it counts as a failure (:attr:`failures`). Default none.

    Attributes
    ----------
    demand : ndarray
        Shape ``(n_u,)``: the input the QP demanded at the last call, before
        any clipping (N, V).
    failures : int
        Calls where the solver did not report success (or reached
        ``iter_limit``); the law then applies the last solved plan's input
        (open-loop plans, :attr:`fallbacks`) or else the unconstrained input
        clipped to the bounds (counted, not hidden).
    demanded_over : int
        Calls where the demanded input exceeded a bound (relative tolerance
        1e-6: solver tolerance); the applied input is then clipped.
    iterations : int
        The last solve's iterations.
    fallbacks : int
        Calls (among ``failures``) where the law applied the last solved
        plan's input instead (open-loop plans only).

    Notes
    -----
    The solver object is set up once; every call updates the bounds only,
    so the active-set and ADMM solvers start from the previous solution
    (warm start). :meth:`reset` rebuilds it (a cold start) and zeroes the
    counters.
    """

    def __init__(self, qp: CondensedQP, solver: str = "daqp", name: str | None = None,
                 sample_time: float = 1e-3, preview: RearPreview | None = None,
                 iter_limit: int | None = None):
        if solver not in SOLVERS:
            raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
        if not (isinstance(sample_time, (int, float)) and math.isfinite(sample_time)
                and sample_time > 0):
            raise ValueError(f"sample_time must be positive, got {sample_time!r}")
        if preview is not None and preview.N != qp.W_rear.shape[1]:
            raise ValueError("the preview's horizon must equal the QP's")
        if iter_limit is not None and (solver != "daqp" or int(iter_limit) < 1):
            raise ValueError("iter_limit is a positive number of DAQP iterations")
        self.iter_limit = None if iter_limit is None else int(iter_limit)
        self.qp, self.solver, self.preview = qp, solver, preview
        self.information = (Information.sensors() if preview is None
                            else preview.information)
        if name is None:
            extra = {"sensors": "", "wheelbase": ", rear preview",
                     "lookahead": f", look-ahead {self.information.metres:g} m"}
            name = f"QP MPC ({solver}{extra[self.information.kind]})"
        self.name = name
        self.sample_time = float(sample_time)
        self._u_max = qp.u_scale
        self._nu = qp.F.shape[0]
        self.reset()

    def reset(self):
        """Cold start: a new solver workspace, counters zeroed."""
        self._backend = _BACKENDS[self.solver](self.qp)
        if self.iter_limit is not None:
            self._backend.m.settings = {"iter_limit": self.iter_limit}
        self.failures = self.demanded_over = self.calls = self.iterations = 0
        self.fallbacks = 0
        self._plan, self._plan_age = None, 0
        self.demand = np.zeros(self._nu)
        if self.preview is not None:
            self.preview.reset()
        qp = self.qp
        self._shifted = None
        if self.preview is not None and qp.closed == 1 and qp.A_open is not None:
            N = qp.W_rear.shape[1]
            hf, hr = (w.size for w in self.preview.windows())
            self._shifted = tuple(
                _PreviewResponse(qp.A_open, qp.B1[:, i], qp.defl_C, qp.defl_points, N, h)
                for i, h in enumerate((hf, hr)))
            self._primed = self._fresh = False

    def see(self, view):
        """Pass the simulator's track view to the preview (look-ahead laws)."""
        if self.preview is not None and hasattr(self.preview, "see"):
            self.preview.see(view)

    def start(self, view):
        """Before the first sample: read the first window and compute the
        preview's response to it (the one step that loops over the
        horizon; the simulator calls it untimed, as a controller is set up
        before the train moves)."""
        self.see(view)
        self._prime()

    def _prime(self):
        if self._shifted is not None:
            for resp, w in zip(self._shifted, self.preview.windows()):
                resp.start(w)
            self._primed = self._fresh = True

    def _offsets(self, x):
        """``G x`` plus the known track's part of the rows (the preview)."""
        qp = self.qp
        g = qp.G @ x
        if self.preview is None:
            return g
        self.preview.observe(x)
        wf, wr = self.preview.windows()
        if self._shifted is None:
            if wf.size:
                g = g + qp.W_front[:, :wf.size] @ wf
            if wr.size:
                g = g + qp.W_rear[:, :wr.size] @ wr
            return g
        rf, rr = self._shifted
        if not self._primed:                # no start(): prime at the first call
            self._prime()
        if self._fresh:                     # the primed window is this sample's
            self._fresh = False
        else:
            rf.shift(wf)
            rr.shift(wr)
        Y = rf.outputs() + rr.outputs()              # (points, outputs)
        g[qp.defl_rows] += Y.ravel() if qp.soft_rows is not None else np.repeat(Y.ravel(), 2)
        return g

    def __call__(self, x) -> np.ndarray:
        """Input u (N, V) at the state x (SI, shape (n,))."""
        qp = self.qp
        g = self._offsets(x)
        v, ok, it = self._backend.solve(qp.lower - g, qp.upper - g)
        self.calls += 1
        self.iterations = it
        u_free = qp.F @ x
        if not ok or v is None or not np.all(np.isfinite(v[:self._nu])):
            self.failures += 1
            planned = self._planned()
            if planned is None:
                self.demand = u_free
            else:
                self.fallbacks += 1
                self.demand = planned
        else:
            self.demand = u_free + v[:self._nu] * self._u_max
            if qp.open_cols is not None:
                self._plan, self._plan_age = v.copy(), 0
        u = self.demand
        if np.any(np.abs(u) > self._u_max * (1 + 1e-6)):
            self.demanded_over += 1
            u = np.clip(u, -self._u_max, self._u_max)
        if self.preview is not None:
            self.preview.applied(u)
        return u

    step = __call__

    def _planned(self):
        """The last solved plan's input at this sample (open-loop part only)."""
        qp = self.qp
        if self._plan is None or qp.open_cols is None:
            return None
        self._plan_age += 1
        j = self._plan_age
        if j >= qp.block_of.size:
            return None
        cols = qp.open_cols[int(qp.block_of[j])]
        if cols is None:
            return None
        u = np.zeros(self._nu)
        idx = list(qp.tail_inputs)
        u[idx] = self._plan[cols] * self._u_max[idx]
        return u


def qp_mpc(lmi: MixedLMI, bounds, solver: str = "daqp", margin: float = DEFAULT_MARGIN,
           blocks=DEFAULT_BLOCKS, points=None, name: str | None = None,
           preview_delay: int | None = None, information: Information | None = None,
           tightening=None, inputs_at_points: bool = False, slack_edges=(),
           closed_samples=None, open_weight: float = 1.0, soft_linear: float = 1e3,
           soft_quadratic: float = 1e2, soft: str = "slack",
           iter_limit: int | None = None, tail_inputs=None) -> QPMPC:
    """The QP law on the plant of ``lmi`` with ``bounds``: :func:`condense`
    then :class:`QPMPC` (arguments as there).

    What the law knows of the track: ``information`` (an
    :class:`~railvib.controllers.sampled.Information`): ``"sensors"`` (or
    None) no preview, ``"wheelbase"`` a :class:`RearPreview` of its
    ``rear`` samples, ``"lookahead"`` a :class:`TrackPreview`;
    ``preview_delay`` (samples, e.g. ``round(p.delay / lmi.Ts)``) is the
    same as ``Information.wheelbase(preview_delay)``.
    """
    if preview_delay is not None:
        if information is not None:
            raise ValueError("give preview_delay or information, not both")
        information = Information.wheelbase(preview_delay)
    qp = condense(lmi, bounds, blocks=blocks, points=points, margin=margin,
                  tightening=tightening, inputs_at_points=inputs_at_points,
                  slack_edges=slack_edges, closed_samples=closed_samples,
                  open_weight=open_weight, soft_linear=soft_linear,
                  soft_quadratic=soft_quadratic, soft=soft, tail_inputs=tail_inputs)
    N = qp.W_rear.shape[1]
    kind = "sensors" if information is None else information.kind
    if kind == "sensors":
        preview = None
    elif kind == "wheelbase":
        preview = RearPreview(lmi, information.rear, N)
    elif kind == "lookahead":
        preview = TrackPreview(information, N)
    else:
        raise ValueError(f"the QP law cannot use the information class {kind!r}")
    return QPMPC(qp, solver, name=name, sample_time=lmi.Ts, preview=preview,
                 iter_limit=iter_limit)


#: Move blocking of the planning law, in samples ahead, over a horizon of 4095
#: samples, about four seconds at 1 ms, several periods of the body's slowest
#: motion (a two-second plan loses the bound on loaded-body records of
#: ``benchmarks/bench_mpc.py``).
PLAN_BLOCKS = tuple(2 ** i for i in range(12))
#: Tightening of the planning law's deflection bound, as a fraction of it; the
#: deflection between constraint points and the unknown track beyond the
#: look-ahead run above the constrained samples.
PLAN_MARGIN = 0.05
#: Weight of the planned open-loop inputs relative to the first move's
#: perturbation: the plan is a certificate that the bound can be kept, not
#: a forecast of the law's own inputs, so using it is cheap.
PLAN_OPEN_WEIGHT = 0.003
#: DAQP iterations per sample of the planning law; a sample that needs more
#: applies the last solved plan's input (:attr:`QPMPC.fallbacks`).
PLAN_ITER_LIMIT = 20
#: The planning law's look-ahead in metres of track ahead of the front
#: wheelset, about the horizon's four seconds at the thesis's speed.
PLAN_LOOKAHEAD_M = 220.0


def plan_points(horizon: int) -> tuple:
    """Constraint points of the planning law (samples ahead): every sample
    up to 10, every 10th up to 500, every 25th up to 2000, every 50th beyond."""
    pts = list(range(1, 11)) + list(range(15, 500, 10)) + list(range(520, 2000, 25))
    pts += list(range(2050, horizon + 1, 50))
    return tuple(sorted(set(j for j in pts if j <= horizon)))


def plan_mpc(lmi: MixedLMI, bounds, information: Information | None = None,
             solver: str = "daqp", name: str | None = None, blocks=PLAN_BLOCKS,
             margin: float = PLAN_MARGIN, iter_limit: int | None = PLAN_ITER_LIMIT,
             open_weight: float = PLAN_OPEN_WEIGHT, points=None) -> QPMPC:
    r"""The planning QP law: a long plan of bounded suspension forces, with
    what the law knows of the track in its predictions.

    The same first move as :func:`qp_mpc`, ``u_0 = F_inf x + c_0`` with the
    cost :math:`c_0^T R_\Pi c_0` (so the law *is* ``F_inf`` where no bound is
    near), but a prediction built for the bound rather than for the ride
    (``benchmarks/bench_mpc.py`` measures it against the clairvoyant limit
    of :mod:`railvib.controllers.clairvoyant`):

    * after the first move the plan is open loop: the two suspension
      forces held over the blocks :data:`PLAN_BLOCKS`, the piezo stacks
      idle (they barely move the deflection; the clairvoyant limit with the
      forces alone is almost the same), each planned force a simple bound
      (``closed_samples=1``, ``tail_inputs``). The plan is then one the
      actuators can follow; the closed-loop prediction ``F_inf x_j + c``
      asks for more than the bound between block starts, and a plan built
      on it is optimistic. Its inputs cost :data:`PLAN_OPEN_WEIGHT` times
      the first move's;
    * the horizon covers several periods of the body's slowest motion,
      and the deflection is constrained at :func:`plan_points`, each point a
      soft row of DAQP (``soft="rows"``) bounded by ``(1 - margin) y_max``;
    * the track velocities the law's ``information`` class knows are in the
      prediction (sensors only: none; wheelbase: the rear wheelset's next
      ``d`` samples; look-ahead: a track database, e.g.
      :data:`PLAN_LOOKAHEAD_M` m, both wheelsets), updated in O(n^2) per
      sample (``_PreviewResponse``).

    A sample whose QP needs more than ``iter_limit`` DAQP iterations applies
    the last solved plan's forces for that sample (the piezo stacks idle;
    counted in :attr:`QPMPC.fallbacks`), which bounds the step time.

    Parameters
    ----------
    lmi : MixedLMI
    bounds : Bounds
    information : Information, optional
        What the law knows (:class:`~railvib.controllers.sampled.Information`);
        None: sensors only.
    solver : str
        ``"daqp"`` (the soft rows are DAQP's).
    name : str, optional
    blocks, margin, iter_limit, open_weight, points
        The design (defaults :data:`PLAN_BLOCKS`, :data:`PLAN_MARGIN`,
        :data:`PLAN_ITER_LIMIT`, :data:`PLAN_OPEN_WEIGHT`, :func:`plan_points`).

    Returns
    -------
    QPMPC

    Raises
    ------
    ValueError
        For a solver other than DAQP, or a plant without suspension forces.
    """
    if solver != "daqp":
        raise ValueError("the planning law's soft rows need DAQP")
    forces = tuple(i for i, nm in enumerate(lmi.plant.inputs) if str(nm).startswith("u_"))
    if not forces:
        raise ValueError("the plant has no suspension forces (inputs u_*)")
    N = sum(blocks)
    points = plan_points(N) if points is None else points
    kind = "sensors" if information is None else information.kind
    if name is None:
        extra = {"sensors": "sensors only", "wheelbase": "rear from front",
                 "lookahead": (f"look-ahead {information.metres:g} m"
                               if information is not None else "")}
        name = f"QP plan ({extra[kind]})"
    return qp_mpc(lmi, bounds, solver=solver, margin=margin, blocks=blocks, points=points,
                  name=name, information=information, closed_samples=1, soft="rows",
                  iter_limit=iter_limit, open_weight=open_weight, tail_inputs=forces)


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

