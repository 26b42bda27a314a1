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
  calls that solve; and the 99th percentile of the call's CPU time (the
  law's own computation, without what the scheduler gave to other work).
  A real-time law is judged on its 99th percentile and worst step, not on
  its median.

``share_of_clipping`` is ``100 (passive - law) / (passive - clipping)`` in
the RMS centre acceleration: the share of the improvement that clipping
the unconstrained law achieves which a law keeps (above 100: more).

Against the physical limit
--------------------------
:func:`against_limit` puts the laws of one record beside its clairvoyant
limit (:func:`railvib.controllers.clairvoyant.limit`: the least peak
deflection any input sequence within the input bounds reaches with the
whole record known), and :func:`set_summary` counts, over a set of
records, where each law keeps the bound against where the limit does.
:data:`RECORD_SET` is the set ``benchmarks/bench_mpc.py`` runs:
:data:`SEEDS` seeds at three roughness levels and on the loaded body (the
heaviest of the Monte Carlo's range, :class:`railvib.robustness.Ranges`),
every law designed once by the same procedure for the vehicle it runs on.
A count that holds by construction (a QP law's demanded input within its
bound) is not a result and is not put beside clipping's.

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
           "RECORD_SET", "SEEDS", "LOADED_BODY_MASS", "simulate_law", "wb_rms", "summarise",
           "compare", "for_display", "meets_target", "rough_track", "record_vehicle",
           "standard_laws", "against_limit", "set_summary"]

#: The rough record's roughness as a multiple of the thesis's (module doc).
ROUGH_FACTOR = 3.0
#: The rough record's seed.
ROUGH_SEED = 0
#: The real-time target's 99th-percentile step in s, a tenth of the 1 ms sample.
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
           "step_max_ms": "step worst (ms)", "cpu_p99_ms": "CPU p99 (ms)",
           "limit_peak": "clairvoyant peak (mm)"}

#: The body mass of the loaded car in kg, the top of the Monte Carlo's mass
#: range (:class:`railvib.robustness.Ranges`, empty to crush-laden).
LOADED_BODY_MASS = 48000.0
#: The record set of ``benchmarks/bench_mpc.py``, each label with the roughness
#: as a multiple of the thesis's and the body mass in kg (None for the
#: thesis's): three, three and a half and four times the roughness, and the
#: loaded body at three.
RECORD_SET = {f"{f:g}x": (f, None) for f in (3.0, 3.5, 4.0)}
RECORD_SET["48 t, 3x"] = (ROUGH_FACTOR, LOADED_BODY_MASS)
#: Seeds per condition of :data:`RECORD_SET`.
SEEDS = 12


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
        ``step_max_ms``, ``cpu_p99_ms`` (NaN where the solve times are not
        the step times).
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
    cpu = rec.step_cpu_seconds
    row["cpu_p99_ms"] = (1e3 * float(np.quantile(cpu, 0.99)) if cpu is not None
                         and ts is rec.step_seconds else float("nan"))
    return row


def for_display(df):
    """The summary columns of :func:`compare` under their display names
    (:data:`COLUMNS`), in that order."""
    return df[[c for c in COLUMNS if c in df.columns]].rename(columns=COLUMNS)


def meets_target(df, timing: bool = True):
    """Which rows of :func:`compare` meet the real-time target.

    A law meets it on a record when it keeps at least :data:`TARGET_SHARE` %
    of clipping's improvement, no sample passes the deflection bound, it
    never asks for an input beyond its bound and its 99th-percentile step is
    within :data:`REAL_TIME_STEP`. The first three parts are properties of
    the simulated record; the step time is measured on the machine that ran
    it and moves with what else runs there.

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
    return met & (df["step_p99_ms"] <= 1e3 * REAL_TIME_STEP) if timing else met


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


def record_vehicle(p: VehicleParams, factor: float, body_mass: float | None = None
                   ) -> VehicleParams:
    """The vehicle of a record of :data:`RECORD_SET`: ``p``'s roughness times
    ``factor``, and (if given) the body mass, with the pitch inertia scaled
    with it (payload spread along the body, as
    :func:`railvib.robustness.draw` does)."""
    from dataclasses import replace
    q = rough_track(p, factor)
    if body_mass is None:
        return q
    if not (math.isfinite(body_mass) and body_mass > 0):
        raise ValueError(f"body_mass must be positive, got {body_mass!r}")
    return replace(q, body_mass=float(body_mass),
                   body_pitch_inertia=p.body_pitch_inertia * body_mass / p.body_mass)


def standard_laws(lmi: MixedLMI, bounds, p: VehicleParams, lookahead_m: float | None = None):
    """The laws every record is run with, each designed by the same procedure
    for ``lmi``'s vehicle, and each stating what it knows of the track.

    passive; clipping the unconstrained law; the QP law of
    :func:`~railvib.controllers.mpc_qp.qp_mpc` with sensors only and with
    the rear preview; the planning law of
    :func:`~railvib.controllers.mpc_qp.plan_mpc` with sensors only, with the
    rear wheelset's track from the front's, and with a track database of
    ``lookahead_m`` metres (default
    :data:`~railvib.controllers.mpc_qp.PLAN_LOOKAHEAD_M`).

    Returns
    -------
    list
        Law objects (:mod:`railvib.controllers.sampled`), each with
        ``information``.
    """
    from .mpc_constrained import ClippedLaw, central_gain_of
    from .mpc_qp import PLAN_LOOKAHEAD_M, plan_mpc, qp_mpc
    from .sampled import Information
    d = int(round(p.delay / lmi.Ts))
    metres = PLAN_LOOKAHEAD_M if lookahead_m is None else float(lookahead_m)
    laws = [PassiveLaw(lmi.nu), ClippedLaw(central_gain_of(lmi), bounds),
            qp_mpc(lmi, bounds), qp_mpc(lmi, bounds, preview_delay=d),
            plan_mpc(lmi, bounds), plan_mpc(lmi, bounds, Information.wheelbase(d)),
            plan_mpc(lmi, bounds, Information.lookahead(metres, p, lmi.Ts))]
    for law in laws:
        if not hasattr(law, "information"):
            law.information = Information.sensors()
    return laws


def against_limit(laws, lmi: MixedLMI, p: VehicleParams, duration: float, seed: int = 0,
                  bounds=None, forces_only: bool = False):
    """Laws on one record beside the record's clairvoyant limit.

    Parameters
    ----------
    laws, lmi, p, duration, seed, bounds
        As for :func:`compare`.
    forces_only : bool
        Also compute the limit with the suspension forces alone.

    Returns
    -------
    (pandas.DataFrame, dict, dict)
        The rows of :func:`compare` with ``information`` (the law's class),
        ``limit_peak`` (mm, the record's) and ``fallbacks``; the records;
        and ``{"limit": Limit, "forces": Limit or None}``.
    """
    from .clairvoyant import limit
    from .mpc_constrained import constraint_bounds
    from .sampled import information_of
    bounds = constraint_bounds(lmi) if bounds is None else bounds
    df, recs = compare(laws, lmi, p, duration, seed, bounds)
    df["information"] = [information_of(law).label() for law in laws]
    df["fallbacks"] = [int(getattr(law, "fallbacks", 0)) for law in laws]
    lim = limit(lmi, bounds, p, duration, seed, tolerance=1e-7)
    forces = None
    if forces_only:
        names = [s for s in lmi.plant.inputs if str(s).startswith("u_")]
        forces = limit(lmi, bounds, p, duration, seed, inputs=names, tolerance=1e-7)
    df["limit_peak"] = 1e3 * lim.peak
    df.attrs["y_max_mm"] = 1e3 * float(np.max(bounds.y_max))
    df.attrs["forces_limit_peak"] = float("nan") if forces is None else 1e3 * forces.peak
    return df, recs, {"limit": lim, "forces": forces}


def set_summary(rows, law: str):
    """One law over a set of records (rows of :func:`against_limit`, one
    DataFrame per record) against the clairvoyant limit.

    Returns
    -------
    dict
        ``n`` records; ``kept`` where the law passes no bound; ``limit_kept``
        where the limit keeps it; ``kept_where_limit`` where both do;
        ``share_min`` (%); ``worst_peak`` (mm) and the ``worst_limit`` (mm)
        of that record; ``p99_max_ms``, the largest 99th-percentile step
        seen (on whatever machine ran it).
    """
    r = [df.loc[law] for df in rows]
    y_kept = [bool(x["exceedances"] == 0) for x in r]
    bound = [df.attrs.get("y_max_mm", float("nan")) for df in rows]
    lim_kept = [bool(x["limit_peak"] <= b * (1 + 1e-9)) for x, b in zip(r, bound)]
    worst = int(np.argmax([x["peak_defl"] for x in r]))
    return {"n": len(r), "kept": int(sum(y_kept)), "limit_kept": int(sum(lim_kept)),
            "kept_where_limit": int(sum(a and b for a, b in zip(y_kept, lim_kept))),
            "share_min": float(min(x["share_of_clipping"] for x in r)),
            "worst_peak": float(r[worst]["peak_defl"]),
            "worst_limit": float(r[worst]["limit_peak"]),
            "p99_max_ms": float(max(x["step_p99_ms"] for x in r))}
