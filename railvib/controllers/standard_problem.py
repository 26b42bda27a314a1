r"""The standard problem the H2 and H-infinity syntheses solve: a partitioned generalized plant.

A continuous-time generalized plant ``P`` maps the exogenous inputs ``w``
and the controls ``u`` to the error outputs ``z`` and the measurements
``y``,

.. math::

    \begin{bmatrix} \dot x \\ z \\ y \end{bmatrix} =
    \begin{bmatrix} A & B_1 & B_2 \\ C_1 & D_{11} & D_{12} \\
    C_2 & D_{21} & D_{22} \end{bmatrix}
    \begin{bmatrix} x \\ w \\ u \end{bmatrix},
    \qquad u = K y,

with the last ``ncon`` inputs the controls and the last ``nmeas`` outputs
the measurements, the order in which
:func:`railvib.controllers.generalized_plant.generalized_plant` builds the
plant of the thesis's (8.7). This module holds what the synthesis routes
share (all private; :mod:`railvib.controllers.h2_riccati`,
:mod:`railvib.controllers.hinf_riccati` and :mod:`railvib.controllers.hinf_lmi`
call them):

* ``_partition``: the blocks of P, guarding the python-control traps with
  ``ValueError``: a discrete plant, D12 = 0, rank-deficient D12 or D21;
* ``_scalings``: controls and measurements scaled to unit D12 columns and
  D21 rows (the H2 route and slycot's fallback);
* ``_pbh_check``, ``_balancing_transformation``, ``_normalized_plant``: the
  coordinates both H-infinity routes work in (D12'D12 = I, D21 D21' = I, D22
  set aside, balanced states; every step a change of coordinates, so gamma
  and the achievable closed loops are unchanged), and ``_to_original``, the
  way back to the original units with the loop shift for D22;
* ``_closed_loop_check``: every H-infinity controller is checked on the
  plant as given, ``Fl(P, K)`` stable with its H-infinity norm within
  :data:`HINF_NORM_RTOL` of the level.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import control

__all__ = ["HINF_NORM_RTOL"]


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


def _to_original(m, Ak, Bk, Ck, Dk, nmeas, ncon):
    """A controller of the normalized plant ``m`` in the original units,
    loop-shifted for D22 (``u = K y`` on the plant as given)."""
    Su, Sy, D22 = m["Su"], m["Sy"], m["D22"]
    Bk, Ck, Dk = Bk @ Sy, Su @ Ck, Su @ Dk @ Sy      # original units, u = K0 y0
    # loop shift for D22: y0 = y - D22 u  =>  u = (I + Dk D22)^-1 (Ck xk + Dk y)
    Dl = np.linalg.inv(np.eye(ncon) + Dk @ D22)
    return (Ak - Bk @ D22 @ Dl @ Ck, Bk @ (np.eye(nmeas) - D22 @ Dl @ Dk), Dl @ Ck, Dl @ Dk)
