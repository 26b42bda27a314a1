"""Closed loops of the constrained laws on the seeded random track, and their reports.

* :func:`simulate_constrained`: a law in closed loop on the seeded random
  track (:func:`railvib.track.random_track`) from rest, through the one
  sampled simulator (:func:`railvib.controllers.sampled.simulate`), keeping
  the states; the record is a :class:`TrackRun`, with the samples where the
  law's demand exceeded an input bound;
* :func:`violations`: the samples of a run beyond each bound;
* :func:`active_table`: per on-line step, which constraint blocks are
  active (the off-line law's report along a state sequence is
  :meth:`railvib.controllers.mpc_offline.OfflineMPC.report`).

Units: SI (N, V, m, m/s, m/s^2, s); tables in display units (%g, mm, kN, V).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..params import VehicleParams
from . import sampled
from .mpc import MixedLMI
from .mpc_bounds import Bounds, constraint_bounds
from .mpc_constrained_lmi import ConstrainedLMI
from .mpc_laws import OnlineLMILaw

__all__ = ["TrackRun", "simulate_constrained", "violations", "active_table"]


@dataclass
class TrackRun:
    """Closed loop on the track (:func:`simulate_constrained`).

    t : sample times (s); signals : ``{name: array}`` outputs (8.40) and
    controls (SI); states : array (N, n) of x(k) (if kept); law : its name;
    demanded_over : samples where the law's demand exceeded an input bound
    (before any clipping or projection); steps : on-line
    :class:`~railvib.controllers.mpc_constrained_lmi.ConstrainedStep` list.
    """

    t: np.ndarray
    signals: dict
    states: np.ndarray | None
    law: str
    demanded_over: int = 0
    steps: list = field(default_factory=list)


def simulate_constrained(law, lmi: MixedLMI, p: VehicleParams, duration: float,
                         seed: int = 0, keep_states: bool = True,
                         name: str | None = None) -> TrackRun:
    """Closed loop ``x(k+1) = A x + B_2 u(k) + B_1 w(k)`` on the seeded random
    track from rest, with ``u(k) = law(x(k))``, keeping the states.

    Parameters
    ----------
    law : callable
        A law object (:mod:`railvib.controllers.mpc_laws`); its ``demand``
        attribute, if any, is read after every call. A
        :class:`~railvib.controllers.mpc_constrained_lmi.ConstrainedLMI` is
        wrapped in an :class:`~railvib.controllers.mpc_laws.OnlineLMILaw`
        solved every sample.
    lmi : MixedLMI
        The plant.
    p : VehicleParams
        Track (e.g. ``dataclasses.replace(p, track_roughness=3 * p.track_roughness)``).
    duration : float
        Seconds.
    seed, keep_states, name
        Track seed, keep x(k), label.

    Returns
    -------
    TrackRun
        ``demanded_over`` is counted against the bounds of
        :func:`~railvib.controllers.mpc_bounds.constraint_bounds` with their defaults.

    See Also
    --------
    railvib.controllers.sampled.simulate : the one sampled simulator, run here.
    """
    if isinstance(law, ConstrainedLMI):
        law = OnlineLMILaw(law, 1)
    u_max = np.asarray(constraint_bounds(lmi).u_max)
    rec = sampled.simulate(law, lmi, p, duration, seed, u_max)
    over = int(np.sum(np.any(np.abs(rec.demand) > u_max * (1 + 1e-9), axis=1)))
    return TrackRun(rec.t, rec.signals, rec.states if keep_states else None,
                    name or rec.law, over, list(getattr(law, "steps", [])))


def violations(run, bounds: Bounds, rtol: float = 1e-9) -> dict:
    """Samples beyond each bound in a run (a :class:`TrackRun` or any object
    with ``signals``): ``{name: count}`` (inputs, outputs)."""
    out = {}
    for s, b in zip(bounds.inputs, bounds.u_max):
        out[s] = int(np.sum(np.abs(run.signals[s]) > b * (1 + rtol)))
    for s, b in zip(bounds.outputs, bounds.y_max):
        out[s] = int(np.sum(np.abs(run.signals[s]) > b * (1 + rtol)))
    return out


def active_table(steps):
    """Per-step report of the constraint blocks: one row per
    :class:`~railvib.controllers.mpc_constrained_lmi.ConstrainedStep` with the
    usage of each block (1 = active), gamma_eff^2 and the list of active
    blocks."""
    import pandas as pd
    rows = []
    for k, s in enumerate(steps):
        r = {"step": k, "alpha2": s.alpha2, "gamma2_eff": s.gamma2}
        r.update({f"usage_{n}": v for n, v in s.usage.items()})
        r["active"] = ",".join(s.active())
        rows.append(r)
    return pd.DataFrame(rows)
