r"""Constrained laws side by side on seeded track records (beyond thesis 8.5).

One loop runs every law (:func:`simulate_law`): the sampled vehicle of
:mod:`railvib.controllers.mpc` from rest on a seeded record of
:func:`railvib.track.random_track`, ``u(k) = law(x(k))``, with the wall time
of every call. :func:`summarise` turns a record into one row of measured
numbers and :func:`compare` runs several laws on the same record.

What is measured (on the simulated records, not from the laws' guarantees)
---------------------------------------------------------------------------
* RMS of the body accelerations ``acc_C, acc_L, acc_R`` (%g) and the
  Wb-weighted RMS of ``acc_C`` (%g; the EN 12299 weighting of
  :func:`railvib.comfort.weighting_filter`, discretised by the bilinear
  transform and run over the record from rest);
* the samples where a deflection is beyond its bound (``exceedances``) and
  the peak deflection;
* input use: the peak force and voltage applied, and ``demanded_over``,
  the samples where the input the law *asked for* (its ``demand``
  attribute, before any clipping or projection) exceeded a bound, and
  ``clipped``, the samples where the applied input differs from the
  demand (the law clipped);
* per-step time: median, 99th percentile and worst of the wall time of one
  call (s), on whatever machine runs it; for the online LMI law, of the
  calls that solve.

``share_of_clipping`` is ``100 (passive - law) / (passive - clipping)`` in
the RMS centre acceleration: the share of the improvement that clipping
the unconstrained law achieves which a law keeps (above 100: more).

The records
-----------
:data:`ROUGH_FACTOR` times the thesis's roughness, seed :data:`ROUGH_SEED`:
a record on which clipping the unconstrained law passes the per-sample
deflection bound of :mod:`railvib.controllers.mpc_constrained` (on the
thesis's track it does not); chapter 8 counts how many samples it passes
there and runs the same laws on the thesis's track, and
``benchmarks/bench_mpc.py`` on other seeds.

Units: SI in the records; the summary rows are in display units (%g, mm,
kN, V, ms).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from .. import comfort
from ..params import VehicleParams
from ..track import random_track
from .mpc import MPC_OUTPUTS, MixedLMI

__all__ = ["ROUGH_FACTOR", "ROUGH_SEED", "COLUMNS", "PassiveLaw", "LawRecord", "simulate_law",
           "wb_rms", "summarise", "compare", "for_display", "rough_track"]

#: The rough record's roughness as a multiple of the thesis's (module doc).
ROUGH_FACTOR = 3.0
#: The rough record's seed.
ROUGH_SEED = 0

_G = 9.81

#: Display names of the summary columns (:func:`for_display`), in table order.
COLUMNS = {"acc_C": "acc C (%g)", "share_of_clipping": "share of clipping's gain (%)",
           "acc_L": "acc L (%g)", "acc_R": "acc R (%g)", "Wb_acc_C": "Wb acc C (%g)",
           "peak_defl": "peak defl (mm)", "exceedances": "samples beyond defl bound",
           "peak_force": "peak force (kN)", "peak_voltage": "peak voltage (V)",
           "demanded_over": "demand beyond input bound", "clipped": "samples clipped",
           "step_median_ms": "step median (ms)", "step_p99_ms": "step p99 (ms)",
           "step_max_ms": "step worst (ms)"}


def rough_track(p: VehicleParams, factor: float = ROUGH_FACTOR) -> VehicleParams:
    """``p`` with its track roughness multiplied by ``factor`` (> 0)."""
    from dataclasses import replace
    if not (math.isfinite(factor) and factor > 0):
        raise ValueError(f"factor must be positive, got {factor!r}")
    return replace(p, track_roughness=factor * p.track_roughness)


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


@dataclass
class LawRecord:
    """One law on one record (:func:`simulate_law`), SI units.

    law : name; t : sample times (s), shape (N,); signals : ``{name:
    array (N,)}`` the outputs (8.40) and the applied inputs; demand : array
    (N, n_u) of the inputs the law asked for; step_seconds : array (N,) wall
    time of each call; solve_seconds : array of the solving calls' times
    (the online law; otherwise equal to ``step_seconds``); u_max : (n_u,)
    the input bounds; inputs : input names; states : array (N, n) of x(k).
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


def simulate_law(law, lmi: MixedLMI, p: VehicleParams, duration: float, seed: int = 0,
                 u_max=None) -> LawRecord:
    """Run a law on the seeded random track from rest: the one sampled simulator.

    ``x(k+1) = A x + B_2 u(k) + B_1 w(k)`` with ``u(k) = law(x(k))`` on the
    zero-order-hold model of ``lmi`` (exact at the samples); any law object
    works (clipped gains, ellipsoids, the QP, the online LMI, a
    :class:`~railvib.controllers.design.Design`'s ``law``).

    Parameters
    ----------
    law : callable
        A law object: ``law(x) -> u`` (N, V), optionally with ``name``,
        ``reset()`` (called first), ``demand`` (read after every call) and
        ``solve_seconds`` (the online law's solving calls).
    lmi : MixedLMI
        The sampled plant.
    p : VehicleParams
        Speed and roughness of the track.
    duration : float
        Seconds, > 0.
    seed : int
        Track seed.
    u_max : array_like, optional
        Input bounds (N, V) for the counts (default those of
        :func:`~railvib.controllers.mpc_constrained.constraint_bounds`).

    Returns
    -------
    LawRecord
    """
    from .mpc_constrained import constraint_bounds
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be positive, got {duration!r}")
    pl = lmi.plant
    u_max = np.asarray(constraint_bounds(lmi).u_max if u_max is None else u_max, float)
    t, wf, wr, _ = random_track(p, duration, pl.Ts, seed)
    N, n, nu = t.size, pl.A.shape[0], pl.B2.shape[1]
    A, B2 = pl.A, pl.B2
    BW = np.vstack([wf, wr]).T @ pl.B1.T
    X, U, D = np.empty((N, n)), np.empty((N, nu)), np.empty((N, nu))
    T = np.empty(N)
    if hasattr(law, "reset"):
        law.reset()
    has_demand = hasattr(law, "demand")
    x = np.zeros(n)
    clock = time.perf_counter
    for k in range(N):
        X[k] = x
        t0 = clock()
        u = law(x)
        T[k] = clock() - t0
        U[k] = u
        D[k] = law.demand if has_demand else u
        x = A @ x + B2 @ u + BW[k]
    Yv = X @ pl.C.T + U @ pl.D1u.T
    sig = {nm: Yv[:, i] for i, nm in enumerate(MPC_OUTPUTS)}
    sig.update({nm: U[:, i] for i, nm in enumerate(pl.inputs)})
    solves = np.asarray(getattr(law, "solve_seconds", T), float)
    return LawRecord(getattr(law, "name", type(law).__name__), t, sig, D, T,
                     solves if solves.size else T, u_max, tuple(pl.inputs), X)


def wb_rms(acc, sample_time: float, weighting: str = "Wb") -> float:
    """Frequency-weighted RMS of an acceleration record (m/s^2).

    Parameters
    ----------
    acc : array_like
        Acceleration samples (m/s^2), from rest.
    sample_time : float
        Seconds.
    weighting : str
        A weighting of :func:`railvib.comfort.weighting_filter`.

    Returns
    -------
    float
        RMS of the weighted record (m/s^2).

    Notes
    -----
    The continuous weighting filter is discretised by the bilinear
    (Tustin) transform at the record's sample time and run from rest; its
    0.4 Hz high pass makes short records read low.
    """
    import control
    from scipy.signal import dlsim
    w = comfort.weighting_filter(weighting)
    wd = control.c2d(control.ss(w.A, w.B, w.C, w.D), sample_time, "tustin")
    a = np.asarray(acc, float)
    _, y, _ = dlsim((np.asarray(wd.A), np.asarray(wd.B), np.asarray(wd.C), np.asarray(wd.D),
                     sample_time), a)
    return float(np.sqrt(np.mean(np.asarray(y).reshape(-1) ** 2)))


def summarise(rec: LawRecord, bounds, settle: float = 0.0) -> dict:
    """One row of measured numbers (module doc) in display units.

    Parameters
    ----------
    rec : LawRecord
    bounds : Bounds
        Deflection bounds for the exceedances (``bounds.outputs``,
        ``bounds.y_max``); the input bounds are the record's.
    settle : float
        Seconds at the start left out of the RMS values (0: none).

    Returns
    -------
    dict
        ``acc_C, acc_L, acc_R, Wb_acc_C`` (%g), ``peak_defl`` (mm),
        ``exceedances`` (samples with any deflection beyond its bound),
        ``peak_force`` (kN), ``peak_voltage`` (V), ``demanded_over``,
        ``clipped`` (samples), ``step_median_ms``, ``step_p99_ms``,
        ``step_max_ms``.
    """
    first = int(round(settle / (rec.t[1] - rec.t[0]))) if rec.t.size > 1 else 0
    s = slice(first, None)
    sig = rec.signals
    row = {"law": rec.law}
    for o in ("acc_C", "acc_L", "acc_R"):
        row[o] = 100 * float(np.sqrt(np.mean(sig[o][s] ** 2))) / _G
    Ts = float(rec.t[1] - rec.t[0])
    row["Wb_acc_C"] = 100 * wb_rms(sig["acc_C"], Ts) / _G
    D = np.vstack([np.abs(sig[o]) for o in bounds.outputs]).T
    ymax = np.asarray(bounds.y_max, float)
    row["peak_defl"] = 1e3 * float(D.max())
    row["exceedances"] = int(np.sum(np.any(D > ymax * (1 + 1e-9), axis=1)))
    forces = [i for i, nm in enumerate(rec.inputs) if nm.startswith("u_")]
    volts = [i for i, nm in enumerate(rec.inputs) if not nm.startswith("u_")]
    U = np.vstack([sig[nm] for nm in rec.inputs]).T
    row["peak_force"] = float(np.abs(U[:, forces]).max()) / 1e3
    row["peak_voltage"] = float(np.abs(U[:, volts]).max()) if volts else float("nan")
    row["demanded_over"] = int(np.sum(np.any(np.abs(rec.demand) > rec.u_max * (1 + 1e-9),
                                             axis=1)))
    row["clipped"] = int(np.sum(np.any(np.abs(U - rec.demand) > 1e-9 * rec.u_max, axis=1)))
    ts = rec.solve_seconds
    row["step_median_ms"] = 1e3 * float(np.median(ts))
    row["step_p99_ms"] = 1e3 * float(np.quantile(ts, 0.99))
    row["step_max_ms"] = 1e3 * float(np.max(ts))
    return row


def for_display(df):
    """The summary columns of :func:`compare` under their display names
    (:data:`COLUMNS`), in that order."""
    return df[[c for c in COLUMNS if c in df.columns]].rename(columns=COLUMNS)


def compare(laws, lmi: MixedLMI, p: VehicleParams, duration: float, seed: int = 0,
            bounds=None, passive: str = "passive", clipping: str | None = None):
    """Several laws on the same seeded record, one row each.

    Parameters
    ----------
    laws : sequence
        Law objects (with ``name``).
    lmi : MixedLMI
    p : VehicleParams
    duration : float
        Seconds (the same record for every law).
    seed : int
    bounds : Bounds, optional
        Default :func:`~railvib.controllers.mpc_constrained.constraint_bounds`.
    passive, clipping : str, optional
        Names of the passive and clipping rows for ``share_of_clipping``
        (module doc); default the row named ``passive`` and the first name
        starting with ``clipping``.

    Returns
    -------
    (pandas.DataFrame, dict)
        The rows indexed by law name, and ``{name: LawRecord}``.
    """
    import pandas as pd
    from .mpc_constrained import constraint_bounds
    bounds = constraint_bounds(lmi) if bounds is None else bounds
    records = {}
    for law in laws:
        rec = simulate_law(law, lmi, p, duration, seed, bounds.u_max)
        records[rec.law] = rec
    df = pd.DataFrame([summarise(r, bounds) for r in records.values()]).set_index("law")
    if clipping is None:
        clipping = next((i for i in df.index if str(i).startswith("clipping")), None)
    if passive in df.index and clipping in df.index:
        gain = df.loc[passive, "acc_C"] - df.loc[clipping, "acc_C"]
        df.insert(1, "share_of_clipping", 100 * (df.loc[passive, "acc_C"] - df["acc_C"]) / gain)
    return df, records
