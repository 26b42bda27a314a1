"""Optimal H2 synthesis by the two Riccati equations (thesis section 8.3).

:func:`h2_synthesis` solves the control and filter Riccati equations of the
standard H2 problem itself, with the controls and measurements scaled to
unit D12'D12 and D21 D21' diagonals and the residuals checked. The
controller is the observer-based one, strictly proper with the plant's
order. ``control.h2syn`` on the unscaled plant returns a visibly different,
less accurate controller (with halved V it even destabilises the loop), so
it serves only as a cross-check on a scaled plant. The plant's partition
and its guards are those of :mod:`railvib.controllers.standard_problem`.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import control

from .standard_problem import _partition, _scalings

__all__ = ["h2_synthesis"]


def h2_synthesis(P: control.StateSpace, nmeas: int, ncon: int):
    """Optimal H2 controller of a continuous generalized plant, ``u = K y``.

    P is partitioned with the last ``ncon`` inputs the controls and the last
    ``nmeas`` outputs the measurements. Requires D11 = 0 (else the H2 norm is
    infinite), D12 of full column rank, D21 of full row rank; D22 may be
    nonzero. Solves the control and filter Riccati equations::

        X: A'X + XA - (XB2 + C1'D12)(D12'D12)^-1(B2'X + D12'C1) + C1'C1 = 0
        Y: AY + YA' - (YC2' + B1D21')(D21D21')^-1(C2Y + D21B1') + B1B1' = 0

    with the controls and measurements scaled to unit D12 columns and D21
    rows, and returns ``(Ak, Bk, Ck, Dk, X, Y)``, the controller matrices
    (strictly proper, n states) in the original units.
    """
    A, B1, B2, C1, C2, D11, D12, D21, D22 = _partition(P, nmeas, ncon)
    if np.any(D11 != 0):
        raise ValueError("D11 != 0: the closed-loop H2 norm would be infinite "
                         "(and control.h2syn ignores D11 silently)")
    Su, Sy = _scalings(D12, D21)
    B2s, D12s = B2 @ Su, D12 @ Su
    C2s, D21s, D22s = Sy @ C2, Sy @ D21, Sy @ D22 @ Su
    R1, S1 = D12s.T @ D12s, C1.T @ D12s
    X = sla.solve_continuous_are(A, B2s, C1.T @ C1, R1, s=S1)
    F = -np.linalg.solve(R1, B2s.T @ X + S1.T)
    R2, S2 = D21s @ D21s.T, B1 @ D21s.T
    Y = sla.solve_continuous_are(A.T, C2s.T, B1 @ B1.T, R2, s=S2)
    L = -(Y @ C2s.T + S2) @ np.linalg.inv(R2)
    for name, M, scale in (("control", A.T @ X + X @ A + C1.T @ C1
                            - (X @ B2s + S1) @ np.linalg.solve(R1, B2s.T @ X + S1.T),
                            np.linalg.norm(A.T @ X) + np.linalg.norm(C1.T @ C1)),
                           ("filter", A @ Y + Y @ A.T + B1 @ B1.T
                            - (Y @ C2s.T + S2) @ np.linalg.solve(R2, C2s @ Y + S2.T),
                            np.linalg.norm(A @ Y) + np.linalg.norm(B1 @ B1.T))):
        if not np.linalg.norm(M) <= 1e-8 * scale:
            raise ArithmeticError(f"H2 {name} Riccati residual too large")
    if np.linalg.eigvals(A + B2s @ F).real.max() >= 0 or \
            np.linalg.eigvals(A + L @ C2s).real.max() >= 0:
        raise ArithmeticError("H2 Riccati solutions are not stabilising")
    # x_hat' = A x_hat + B2 u + L (C2 x_hat + D22 u - y'),  u' = F x_hat
    Ak = A + B2s @ F + L @ C2s + L @ D22s @ F
    Bk = -L @ Sy
    Ck = Su @ F
    return Ak, Bk, Ck, np.zeros((ncon, nmeas)), 0.5 * (X + X.T), 0.5 * (Y + Y.T)
