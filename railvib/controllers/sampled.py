r"""The one sampled simulator: any law ``x -> u`` on the sampled vehicle.

The sampled vehicle of section 8.5.3 (zero-order hold, sample time
:math:`T_s`, exact at the samples) runs from rest on a seeded record of
:func:`railvib.track.random_track`,

.. math::

    x(k+1) = A x(k) + B_2 u(k) + B_1 w(k), \qquad u(k) = \ell(x(k)),
    \qquad y(k) = C x(k) + D_{1u} u(k),

(8.38)-(8.40), for a *law* :math:`\ell` that is any callable. Every sampled
controller of the package runs through :func:`simulate`: a fixed gain
(:class:`GainLaw`), the receding-horizon LMI of (8.49)-(8.50)
(:func:`railvib.controllers.mpc.simulate_mpc`), clipped gains, ellipsoids,
the condensed QP and the online constrained LMI
(:mod:`railvib.controllers.mpc_constrained`, :mod:`railvib.controllers.mpc_qp`),
and a :class:`~railvib.controllers.design.Design`'s ``law``.
:func:`railvib.controllers.mpc.simulate_fixed` is the fast route for a
*linear* law only (modal recursion of :math:`A + B_2 F`, no Python loop per
sample); the tests hold the two routes equal.

The law protocol
----------------
``law(x) -> u`` (array of the plant's inputs, N and V), called once per
sample in order, and optionally:

* ``name``: a label for the record;
* ``reset()``: called before the first sample (a law with memory starts
  again);
* ``demand``: read after every call, the input the law asked for before
  any clipping or projection (default: what it returned);
* ``solve_seconds``: the wall times of the calls that solved an
  optimisation (default: every call's time).

Units: SI throughout (N, V, m, m/s, m/s^2, s).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from ..params import VehicleParams
from ..track import random_track

__all__ = ["LawRecord", "PassiveLaw", "GainLaw", "simulate"]


@dataclass
class LawRecord:
    """One law on one record (:func:`~railvib.controllers.sampled.simulate`), SI units.

    law : name; t : sample times (s), shape (N,); signals : ``{name:
    array (N,)}`` the plant's outputs and the applied inputs; demand : array
    (N, n_u) of the inputs the law asked for; step_seconds : array (N,) wall
    time of each call; solve_seconds : array of the solving calls' times
    (a law that solves optimisations; otherwise equal to ``step_seconds``);
    u_max : (n_u,) the input bounds (inf where none); inputs : input names;
    states : array (N, n) of x(k).
    """

    law: str
    t: np.ndarray
    signals: dict
    demand: np.ndarray
    step_seconds: np.ndarray
    solve_seconds: np.ndarray
    u_max: np.ndarray
    inputs: tuple
    states: np.ndarray | None = None


class PassiveLaw:
    """No control: ``u = 0`` (the passive vehicle with the actuators idle)."""

    def __init__(self, n_inputs: int, sample_time: float = 1e-3):
        self.name, self.sample_time = "passive", float(sample_time)
        self.demand = np.zeros(int(n_inputs))

    def reset(self):
        """Nothing to reset."""

    def __call__(self, x) -> np.ndarray:
        """Zero input."""
        return self.demand


class GainLaw:
    """The linear law ``u = F x`` (a fixed state-feedback gain).

    Parameters
    ----------
    F : array_like
        Gain, shape (n_u, n), N and V per state unit.
    name : str
        Label.
    """

    def __init__(self, F, name: str = "fixed gain"):
        self.F = np.asarray(F, float)
        if self.F.ndim != 2:
            raise ValueError(f"F must be a 2-D gain matrix, got shape {self.F.shape}")
        self.name = name

    def __call__(self, x) -> np.ndarray:
        """``F x``."""
        return self.F @ x


def simulate(law, plant, p: VehicleParams, duration: float, seed: int = 0, u_max=None,
             progress: bool = False) -> LawRecord:
    """Run a law on the seeded random track from rest (module doc).

    Parameters
    ----------
    law : callable
        ``law(x) -> u`` with the optional members of the module doc.
    plant : object
        The sampled plant: ``A, B1, B2, C, D1u, Ts, inputs, outputs`` (the
        matrices of (8.38)-(8.40), as
        :func:`railvib.controllers.mpc.weighted_plant` returns), or an
        object holding one as ``plant`` (a
        :class:`~railvib.controllers.mpc.MixedLMI`).
    p : VehicleParams
        Speed and roughness of the track.
    duration : float
        Seconds, > 0.
    seed : int
        Track seed.
    u_max : array_like, optional
        Input bounds recorded with the run (N, V); default none (inf).
    progress : bool
        Show a tqdm bar.

    Returns
    -------
    LawRecord

    Raises
    ------
    ValueError
        A non-positive duration, or a law returning an input of the wrong
        shape.

    See Also
    --------
    railvib.controllers.mpc.simulate_fixed : the modal route of a fixed gain.
    """
    pl = getattr(plant, "plant", plant)
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive, got {duration!r}")
    A, B2, C, D1u = (np.asarray(M, float) for M in (pl.A, pl.B2, pl.C, pl.D1u))
    N_in = B2.shape[1]
    u_max = np.full(N_in, np.inf) if u_max is None else np.asarray(u_max, float)
    t, wf, wr, _ = random_track(p, duration, pl.Ts, seed)
    N, n = t.size, A.shape[0]
    BW = np.vstack([wf, wr]).T @ np.asarray(pl.B1, float).T
    X, U, D = np.empty((N, n)), np.empty((N, N_in)), np.empty((N, N_in))
    T = np.empty(N)
    if hasattr(law, "reset"):
        law.reset()
    has_demand = hasattr(law, "demand")
    x = np.zeros(n)
    clock = time.perf_counter
    from tqdm.auto import tqdm
    bar = tqdm(total=N, disable=not progress, unit="sample",
               desc=str(getattr(law, "name", "law")))
    for k in range(N):
        X[k] = x
        t0 = clock()
        u = law(x)
        T[k] = clock() - t0
        if k == 0 and np.shape(u) != (N_in,):
            raise ValueError(f"the law must return {N_in} inputs {tuple(pl.inputs)}, "
                             f"got shape {np.shape(u)}")
        U[k] = u
        D[k] = law.demand if has_demand else u
        x = A @ x + B2 @ u + BW[k]
        if k % 1000 == 999:
            bar.update(1000)
    bar.update(N - bar.n)
    bar.close()
    Yv = X @ C.T + U @ D1u.T
    sig = {nm: Yv[:, i] for i, nm in enumerate(pl.outputs)}
    sig.update({nm: U[:, i] for i, nm in enumerate(pl.inputs)})
    solves = np.asarray(getattr(law, "solve_seconds", T), float)
    return LawRecord(getattr(law, "name", type(law).__name__), t, sig, D, T,
                     solves if solves.size else T, u_max, tuple(pl.inputs), X)
