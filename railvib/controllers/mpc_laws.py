"""The constrained MPC laws applied on line, and the clipped baseline.

Every law of the constrained family is a small object with ``name``,
``sample_time`` (s), ``__call__(x) -> u`` (N for the two forces, V for the
voltages) and ``demand`` (the input it asked for at the last call, before
any clipping), so that saturation is measured on the records, not assumed;
:func:`railvib.controllers.sampled.simulate` runs any of them.

* :class:`OnlineLMILaw`: the thesis's receding-horizon law with the
  constrained LMI
  (:class:`railvib.controllers.mpc_constrained_lmi.ConstrainedLMI`),
  re-solved every ``every`` samples; between solves the held gain's input is
  clipped to the bounds (and counted).
* :class:`ClippedLaw`: the unconstrained gain (:func:`central_gain_of`) with
  its input clipped, the baseline.

The off-line law, :class:`railvib.controllers.mpc_offline.OfflineMPC`, has
the same interface.

Real time. One on-line solve of the constrained LMI (Clarabel, one thread)
is orders of magnitude longer than the 1 ms sample; the off-line look-up
and the QP law (:mod:`railvib.controllers.mpc_qp`) are not.
``benchmarks/bench_mpc.py`` times them in one run.
"""

from __future__ import annotations

import time

import numpy as np

from .mpc import LMIError, MixedLMI
from .mpc_bounds import Bounds
from .mpc_constrained_lmi import ConstrainedLMI

__all__ = ["ClippedLaw", "OnlineLMILaw", "central_gain_of"]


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


def central_gain_of(lmi: MixedLMI) -> np.ndarray:
    """The unconstrained law's gain: the central H-infinity gain the LMI's
    gain approaches (:func:`~railvib.controllers.mpc.central_gain`)."""
    return lmi.F_inf
