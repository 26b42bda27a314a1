r"""H-infinity synthesis by one LMI, the route of the thesis (section 8.4.2).

:func:`hinf_lmi` solves the bounded-real LMI of the closed loop after the
change of variables of Scherer, Gahinet & Chilali (1997), which makes it
linear in all its unknowns at a fixed level (one LMI, solved by Clarabel
through cvxpy), rebuilds the controller from the solution explicitly and
checks it by its closed-loop norm, as
:func:`railvib.controllers.hinf_riccati.hinf_synthesis` does its central
controller. It accepts unstable plants that are stabilizable and
detectable. :func:`hinf_lmi_gamma` minimises the level alone. The LMI, the
elimination of its variable :math:`\hat A` and the rebuilt controller are
given in the Notes of :func:`hinf_lmi`; both functions work on the
normalised plant of :mod:`railvib.controllers.standard_problem`.
"""

from __future__ import annotations

import math

import numpy as np
import control

from .standard_problem import _closed_loop_check, _normalized_plant, _to_original

__all__ = ["hinf_lmi", "hinf_lmi_gamma"]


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
        estimate of the optimum of
        :func:`~railvib.controllers.hinf_riccati.hinf_gamma_opt`: the optimum
        is an infimum at which X or Y grows without bound, so the solver stops
        slightly above it.

    See Also
    --------
    railvib.controllers.hinf_riccati.hinf_gamma_opt, hinf_lmi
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
        As :func:`~railvib.controllers.hinf_riccati.hinf_gamma_opt` (discrete
        plant, D12 / D21 rank, an unstabilizable or undetectable plant named
        by the PBH test); a non-positive gamma; ``margin <= 1``.
    ArithmeticError
        No controller reaches ``gamma`` (the LMI has no strictly feasible
        point: "no H-infinity controller at gamma"), or the rebuilt
        controller does not stabilise the plant or its closed-loop norm
        exceeds gamma by more than ``HINF_NORM_RTOL`` (the message gives the
        numbers).

    See Also
    --------
    hinf_lmi_gamma, railvib.controllers.hinf_riccati.hinf_synthesis,
    railvib.controllers.hinf_riccati.hinf_gamma_opt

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
