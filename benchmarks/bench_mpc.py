"""Constrained MPC in real time: every candidate law measured side by side.

Run: OPENBLAS_NUM_THREADS=1 nice -n 10 .venv/bin/python benchmarks/bench_mpc.py
     [--duration S] [--ellipsoids N] [--online-window S] [--online-every M]
     [--seeds K] [--solver-window S]

In one run, on the thesis's 14-state model with piezo inputs (configuration
3) and the bounds of railvib.controllers.mpc_constrained (4 kN, 1000 V,
36 mm per sample):

1. the QP solvers (DAQP, OSQP, PIQP, ProxQP, those installed) on the same
   condensed QP law over the first --solver-window s of the rough record:
   per-step time, failures, largest input difference from DAQP;
2. the real-time laws (passive, clipping the unconstrained law, the QP law,
   the QP law with rear preview, the off-line ellipsoids with N ellipsoids,
   plain and interpolated between every pair) on the rough record
   (mpc_compare.ROUGH_FACTOR x the thesis's roughness, seed ROUGH_SEED) and
   on the thesis's track, --duration s each;
3. every law and the online LMI-MPC (solved every M samples, its held
   gain clipped in between) on the common window, the first
   --online-window s of the rough record;
4. clipping and the QP laws on K seeds of the rough roughness;
5. the 12 mm of section 6.2.2 as a per-sample bound on the thesis's track.

All counts are measured on the simulated records. The last line is

    mpc real-time: <law> <t> ms per step, keeps <x> % of clipping's improvement,
    deflection exceedances <n> (clipping <m>), input violations <k>

for the best real-time law (median step <= 0.1 ms; fewest exceedances on
the rough record, then over the seeds of step 4, then no demanded input
beyond a bound, then the largest share): t its median
per-step time in this run (beside the online solve of step 3), x = 100
(passive - law) / (passive - clipping) in RMS centre acceleration on the
rough record, n and m the samples beyond the deflection bound there for the
law and for clipping, k the samples where its demanded input exceeded a
bound before any clipping.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import time

import numpy as np
import pandas as pd

from railvib.controllers import mpc
from railvib.controllers import mpc_compare as cmp
from railvib.controllers import mpc_constrained as mc
from railvib.controllers import mpc_qp as mq
from railvib.params import thesis_defaults
from railvib.thesis import calibrations

SHOW = ["acc_C", "share_of_clipping", "acc_L", "acc_R", "Wb_acc_C", "peak_defl", "exceedances",
        "peak_force", "peak_voltage", "demanded_over", "clipped", "step_median_ms",
        "step_p99_ms", "step_max_ms"]
_MODULE = {"daqp": "daqp", "osqp": "osqp", "piqp": "piqp", "proxqp": "proxsuite"}


def show(title, df):
    print(f"\n{title}")
    with pd.option_context("display.width", 250, "display.max_columns", 30):
        print(df[[c for c in SHOW if c in df.columns]].round(4).to_string())


def solver_table(lmi, bounds, rough, window, seed):
    rows, ref = [], None
    for solver in mq.SOLVERS:
        if importlib.util.find_spec(_MODULE[solver]) is None:
            rows.append({"solver": solver, "note": "not installed"})
            continue
        law = mq.qp_mpc(lmi, bounds, solver=solver)
        rec = cmp.simulate_law(law, lmi, rough, window, seed, bounds.u_max)
        U = np.vstack([rec.signals[s] for s in rec.inputs]).T
        if ref is None:
            ref = U
        T = rec.step_seconds
        rows.append({"solver": solver, "median_ms": 1e3 * np.median(T),
                     "p99_ms": 1e3 * np.quantile(T, 0.99), "max_ms": 1e3 * T.max(),
                     "failures": law.failures, "demanded_over": law.demanded_over,
                     "max |u - u_daqp| / u_max": float(np.max(np.abs(U - ref) / bounds.u_max)),
                     "note": ""})
    return pd.DataFrame(rows).set_index("solver")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--ellipsoids", type=int, default=14)
    ap.add_argument("--online-window", type=float, default=0.5)
    ap.add_argument("--online-every", type=int, default=20)
    ap.add_argument("--seeds", type=int, default=12)
    ap.add_argument("--solver-window", type=float, default=2.0)
    args = ap.parse_args()
    t_start = time.perf_counter()
    print(f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}, "
          f"load average at start {os.getloadavg()[0]:.2f}")
    p = thesis_defaults()
    cal = calibrations.thesis()
    lmi = mpc.MixedLMI(mpc.discrete_model(p, cal.piezo(), cal.configuration(3)))
    bounds = mc.constraint_bounds(lmi)
    clmi = mc.ConstrainedLMI(lmi, bounds)
    rough = cmp.rough_track(p)
    seed = cmp.ROUGH_SEED
    delay = round(p.delay / lmi.Ts)
    print(f"bounds: {bounds.u_max[0] / 1e3:g} kN, {bounds.u_max[2]:g} V, deflection "
          f"{bounds.y_max[0] * 1e3:g} mm per sample; rough record: {cmp.ROUGH_FACTOR:g} x the "
          f"thesis's roughness, seed {seed}; rear preview delay {delay} samples")

    # 1. solvers
    show_solvers = solver_table(lmi, bounds, rough, args.solver_window, seed)
    print(f"\n1. QP solvers, the same QP law, first {args.solver_window:g} s of the rough record")
    with pd.option_context("display.width", 250):
        print(show_solvers.round(4).to_string())

    # 2. real-time laws
    passive = cmp.PassiveLaw(lmi.nu)
    clip = mc.ClippedLaw(mc.central_gain_of(lmi), bounds)
    qp = mq.qp_mpc(lmi, bounds)
    qp_prev = mq.qp_mpc(lmi, bounds, preview_delay=delay)
    t0 = time.perf_counter()
    off = mc.offline_ellipsoids(clmi, mc.default_direction(lmi, p),
                                np.geomspace(1.5, 150.0, args.ellipsoids))
    t_off = time.perf_counter() - t0
    print(f"\noff-line: {len(off)} ellipsoids built ({len(off.skipped)} scales skipped) in "
          f"{t_off:.1f} s; pairs where Wan & Kothare's interpolation condition holds: "
          f"{int(off.pair_ok.sum())} of {len(off) - 1}")
    realtime = [passive, clip, qp, qp_prev, off, off.with_interpolation("always")]
    rough_df, _ = cmp.compare(realtime, lmi, rough, args.duration, seed, bounds)
    show(f"2a. rough record, {args.duration:g} s", rough_df)
    thesis_df, _ = cmp.compare(realtime, lmi, p, args.duration, seed, bounds)
    show(f"2b. thesis's track, {args.duration:g} s, seed {seed}", thesis_df)

    # 3. common window with the online law
    online = mc.OnlineLMILaw(clmi, args.online_every)
    short_df, _ = cmp.compare(realtime + [online], lmi, rough, args.online_window, seed, bounds)
    show(f"3. common window: the first {args.online_window:g} s of the rough record "
         f"(online law: step times are per solve, {len(online.solve_seconds)} solves, "
         f"{online.failures} failed)", short_df)

    # 4. seeds
    rows = []
    first = int(delay)                     # samples before the preview has seen anything
    for s in range(args.seeds):
        df, recs = cmp.compare([passive, clip, qp, qp_prev], lmi, rough, args.duration, s, bounds)
        row = {"seed": s}
        for name, short in zip(df.index[1:], ("clipping", "QP", "QP+preview")):
            row[f"{short} exceed"] = int(df.loc[name, "exceedances"])
            row[f"{short} share %"] = float(df.loc[name, "share_of_clipping"])
        D = np.vstack([np.abs(recs[qp_prev.name].signals[o]) for o in bounds.outputs]).T
        row["QP+preview exceed after first delay"] = int(np.sum(np.any(
            D[first:] > bounds.y_max * (1 + 1e-9), axis=1)))
        rows.append(row)
    seeds_df = pd.DataFrame(rows).set_index("seed")
    seed_totals = {clip.name: seeds_df["clipping exceed"].sum(),
                   qp.name: seeds_df["QP exceed"].sum(),
                   qp_prev.name: seeds_df["QP+preview exceed"].sum()}
    print(f"\n4. seeds of the rough roughness, {args.duration:g} s each")
    with pd.option_context("display.width", 250):
        print(seeds_df.round(1).to_string())
    held = seeds_df[seeds_df["clipping exceed"] > 0]
    print(f"records where clipping passes the bound: {len(held)}; the QP law keeps it on "
          f"{int((held['QP exceed'] == 0).sum())}, the QP law with preview on "
          f"{int((held['QP+preview exceed'] == 0).sum())}")

    # 5. 12 mm per sample on the thesis's track
    b12 = mc.constraint_bounds(lmi, deflection=mc.DEFLECTION_RMS_LIMIT)
    df12, _ = cmp.compare([passive, clip, mq.qp_mpc(lmi, b12, preview_delay=delay)], lmi, p,
                          args.duration, seed, b12)
    print(f"\n5. section 6.2.2's 12 mm as a per-sample bound on the thesis's track "
          f"({args.duration:g} s): samples beyond it")
    print(df12[["exceedances", "peak_defl", "acc_C"]].round(2).to_string())

    # the line
    fast = rough_df[rough_df["step_median_ms"] <= 1e3 * cmp.REAL_TIME_STEP].drop(
        index=["passive"], errors="ignore")
    fast = fast[~fast.index.str.startswith("clipping")].copy()
    fast["seed_exceedances"] = [seed_totals.get(i, np.inf) for i in fast.index]
    best_name = fast.sort_values(["exceedances", "seed_exceedances", "demanded_over",
                                  "share_of_clipping"],
                                 ascending=[True, True, True, False]).index[0]
    print(f"\nreal-time candidates (median step <= {1e3 * cmp.REAL_TIME_STEP:g} ms), ranked by "
          f"exceedances on the rough record, then over the {args.seeds} seeds, then demanded "
          f"inputs beyond a bound, then share:")
    print(fast[["exceedances", "seed_exceedances", "demanded_over", "share_of_clipping",
                "step_median_ms"]].round(3).to_string())
    best = rough_df.loc[best_name]
    clip_row = rough_df.loc[clip.name]
    t_same_run = short_df.loc[best_name, "step_median_ms"]
    print(f"\nmedian step of {best_name}: {best['step_median_ms']:.4f} ms on the rough record, "
          f"{t_same_run:.4f} ms on the common window beside the online solve "
          f"({short_df.loc[online.name, 'step_median_ms']:.0f} ms per solve)")
    print(f"load average at the end {os.getloadavg()[0]:.2f}; total benchmark time "
          f"{time.perf_counter() - t_start:.0f} s")
    print(f"mpc real-time: {best_name} {best['step_median_ms']:.3f} ms per step, keeps "
          f"{best['share_of_clipping']:.1f} % of clipping's improvement, deflection exceedances "
          f"{int(best['exceedances'])} (clipping {int(clip_row['exceedances'])}), input "
          f"violations {int(best['demanded_over'])}")


if __name__ == "__main__":
    main()
