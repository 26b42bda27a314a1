r"""Off-line constrained MPC (Wan & Kothare 2003): nested invariant ellipsoids and their gains.

:func:`offline_ellipsoids` solves the constrained LMI
(:class:`railvib.controllers.mpc_constrained_lmi.ConstrainedLMI`) off line
at states along one direction (:func:`default_direction` picks it), giving
an :class:`OfflineMPC`: a law that is a look-up, one stacked matrix-vector
product per step, with the law interface of
:mod:`railvib.controllers.mpc_laws`. :meth:`OfflineMPC.report` reports,
along a state sequence, which constraint blocks are active and how much of
each bound the applied input uses.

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

References
----------
Wan, Z., Kothare, M. V. (2003). An efficient off-line formulation of robust
model predictive control using linear matrix inequalities. Automatica 39(5).
"""

from __future__ import annotations

import math

import numpy as np

from ..params import VehicleParams
from .mpc import LMIError, MixedLMI, delayed_covariance
from .mpc_constrained_lmi import ConstrainedLMI

__all__ = ["default_direction", "OfflineMPC", "offline_ellipsoids"]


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
        The law interface (:mod:`railvib.controllers.mpc_laws`).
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
