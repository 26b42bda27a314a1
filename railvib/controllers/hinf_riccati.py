r"""H-infinity synthesis by Riccati equations: optimal level and central controller (section 8.4).

:func:`hinf_gamma_opt` finds the optimal level by bisection on the Riccati
existence conditions of Zhou, Doyle & Glover (1996, chapter 17): above the
Parrott bound, stabilising :math:`X_\infty \succeq 0` and
:math:`Y_\infty \succeq 0`, and :math:`\rho(X_\infty Y_\infty) < \gamma^2`.
:func:`hinf_synthesis` builds the central controller at a margin above it
(1 % by default) from the same accurate Riccati solutions, checked by its
closed-loop norm; slycot's ``sb10fd`` is only a fallback (D11 != 0, or no
Riccati solution at that level) and a cross-check in the tests
(``control.hinfsyn`` is not used: the level it returns is wrong on some
plants). Both work in the normalised coordinates of
:mod:`railvib.controllers.standard_problem`; the LMI route of the thesis is
:mod:`railvib.controllers.hinf_lmi`.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla
import control

from .standard_problem import (_partition, _scalings, _closed_loop_check, _normalized_plant,
                               _to_original)

__all__ = ["hinf_gamma_opt", "hinf_synthesis"]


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
    railvib.controllers.hinf_lmi.hinf_lmi_gamma : the same optimum by an LMI (a
        cross-check).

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
    ``sb10fd``, whose controller here carries relative errors that the
    closed-loop RMS of chapter 8 shows (``tests/test_roundoff.py``)."""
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
    hinf_gamma_opt, railvib.controllers.hinf_lmi.hinf_lmi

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
