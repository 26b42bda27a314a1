r"""Constrained laws side by side on seeded track records (beyond thesis 8.5).

One loop runs every law (:func:`simulate_law`, i.e.
:func:`railvib.controllers.sampled.simulate`): the sampled vehicle of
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
thesis's track it does not); the book's page "Beyond chapter 8: constraints and
real time" counts how many samples it passes
there and runs the same laws on the thesis's track, and
``benchmarks/bench_mpc.py`` on other seeds.

Units: SI in the records; the summary rows are in display units (%g, mm,
kN, V, ms).
"""

from __future__ import annotations

import math

import numpy as np

from .. import comfort
from ..params import VehicleParams
from .mpc import MixedLMI
from .sampled import LawRecord, PassiveLaw, simulate

__all__ = ["ROUGH_FACTOR", "ROUGH_SEED", "COLUMNS", "REAL_TIME_STEP", "TARGET_SHARE",
           "simulate_law", "wb_rms", "summarise", "compare", "for_display", "meets_target",
           "rough_track"]

#: The rough record's roughness as a multiple of the thesis's (module doc).
ROUGH_FACTOR = 3.0
#: The rough record's seed.
ROUGH_SEED = 0
#: The real-time target's median step in s, a tenth of the 1 ms sample.
REAL_TIME_STEP = 1e-4
#: The real-time target's least share of clipping's improvement (%).
TARGET_SHARE = 90.0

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


def simulate_law(law, lmi: MixedLMI, p: VehicleParams, duration: float, seed: int = 0,
                 u_max=None) -> LawRecord:
    """Run a law on the seeded random track from rest, recorded with the
    input bounds of the comparison.

    :func:`railvib.controllers.sampled.simulate` (the one sampled
    simulator) on ``lmi``'s plant, with ``u_max`` defaulting to the bounds
    of :func:`~railvib.controllers.mpc_constrained.constraint_bounds`.

    Parameters
    ----------
    law : callable
        A law object (:mod:`railvib.controllers.sampled`).
    lmi : MixedLMI
        The sampled plant.
    p : VehicleParams
        Speed and roughness of the track.
    duration : float
        Seconds, > 0.
    seed : int
        Track seed.
    u_max : array_like, optional
        Input bounds (N, V) for the counts.

    Returns
    -------
    LawRecord
    """
    from .mpc_constrained import constraint_bounds
    if u_max is None:
        u_max = constraint_bounds(lmi).u_max
    return simulate(law, lmi, p, duration, seed, u_max)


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


def meets_target(df, timing: bool = True):
    """Which rows of :func:`compare` meet the real-time target.

    A law meets it on a record when it keeps at least :data:`TARGET_SHARE` %
    of clipping's improvement, no sample passes the deflection bound, it
    never asks for an input beyond its bound and its median step is within
    :data:`REAL_TIME_STEP`. The first three parts are properties of the
    simulated record; the step time is measured on the machine that ran it
    and moves with what else runs there.

    Parameters
    ----------
    df : pandas.DataFrame
        Rows of :func:`compare` (with ``share_of_clipping``).
    timing : bool
        Include the step-time part (False: only the three parts that do not
        depend on the machine).

    Returns
    -------
    pandas.Series
        Booleans indexed by law name.
    """
    met = ((df["share_of_clipping"] >= TARGET_SHARE)
           & (df["exceedances"] == 0) & (df["demanded_over"] == 0))
    return met & (df["step_median_ms"] <= 1e3 * REAL_TIME_STEP) if timing else met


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
