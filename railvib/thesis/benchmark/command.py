"""The benchmark run: the thesis's study on a vehicle, every design through it.

:func:`prepare` reads and checks the inputs (nothing is computed if one is
refused), :func:`run` makes the thesis's designs for the vehicle and
assesses them and the user's (:func:`railvib.studies.benchmark.assess`),
:func:`document` is the JSON, :func:`tables` the printed tables and
:func:`main` the command ``python -m railvib benchmark``.
"""

from __future__ import annotations

import argparse
import dataclasses
import difflib
import json
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

from ... import __version__, robustness
from ...controllers.design import Design
from ...params import GRAVITY, VehicleParams, thesis_defaults
from ...setup import Setup
from ...studies import benchmark as study
from .. import beyond, designs as registry
from .inputs import VEHICLE_FIELDS, BenchmarkInputError, load_controller, read_vehicle

__all__ = ["DEFAULT_DRAWS", "Inputs", "Benchmark", "prepare", "setup_for", "robustness_setup",
           "ranges_for", "run", "document", "tables", "main"]

#: Monte Carlo vehicles per design by default: small enough that one user
#: controller goes through the whole command, beside the thesis's designs,
#: within the budget measured by benchmarks/bench_benchmark.py.
DEFAULT_DRAWS = 200


def setup_for(vehicle: VehicleParams | None = None) -> Setup:
    """The thesis's study on ``vehicle`` (:func:`railvib.thesis.designs.thesis_setup`:
    configuration 3, its piezo elements placed from the body's own mode
    shapes when the body length is not the thesis's, two bending modes,
    ideal actuators, the limits of :class:`railvib.setup.Limits`).

    Raises
    ------
    BenchmarkInputError
        When the body's mode shapes do not give the configuration's positions.
    """
    try:
        return registry.thesis_setup(vehicle)
    except ValueError as exc:
        raise BenchmarkInputError(f"the vehicle's piezo elements cannot be placed: {exc}") \
            from None


def robustness_setup(setup: Setup) -> Setup:
    """The Monte Carlo's setup: ``setup`` with the suspension forces behind
    the first-order lag of chapter 10 (corner
    :data:`railvib.thesis.beyond.ACTUATOR_CORNER`, rad/s)."""
    return setup.at(actuator="lag", lag_corner=beyond.ACTUATOR_CORNER)


def ranges_for(vehicle: VehicleParams) -> robustness.Ranges:
    """Perturbation ranges of the Monte Carlo for ``vehicle``: those of
    :class:`railvib.robustness.Ranges`, with the body mass drawn from the
    vehicle's own (empty) mass up by the same ratio as the default range
    over the thesis's body mass (empty to crush-laden)."""
    lo, hi = robustness.Ranges().mass
    m0, m = thesis_defaults().body_mass, vehicle.body_mass
    return robustness.Ranges(mass=(m * lo / m0, m * hi / m0))


@dataclass(frozen=True)
class Inputs:
    """The checked inputs of one run: the vehicle (and its file), the setup,
    the registry's design names and the user's designs with their files."""

    vehicle: VehicleParams
    setup: Setup
    names: tuple
    user: dict = field(default_factory=dict)
    vehicle_file: str | None = None
    controller_files: dict = field(default_factory=dict)


def _names(selection) -> tuple:
    if selection is None:
        return tuple(registry.REGISTRY)
    if isinstance(selection, str):
        selection = [s.strip() for s in selection.split(",") if s.strip()]
        if selection == ["none"]:
            return ()
    bad = [n for n in selection if n not in registry.REGISTRY]
    if bad:
        hints = "; ".join(f"{n!r}" + (f" (did you mean {', '.join(h)}?)" if (
            h := difflib.get_close_matches(n, list(registry.REGISTRY), 3)) else "") for n in bad)
        raise BenchmarkInputError(f"--designs: no design {hints} in the thesis's registry; "
                                  f"it has {', '.join(registry.REGISTRY)} (or 'none')")
    return tuple(dict.fromkeys(selection))


def prepare(vehicle_file=None, controller_files=(), names=None) -> Inputs:
    """Read and check every input before anything is computed.

    Parameters
    ----------
    vehicle_file : str or Path, optional
        TOML vehicle file (:func:`~railvib.thesis.benchmark.inputs.read_vehicle`);
        the thesis's vehicle without one.
    controller_files : sequence of str or Path
        Controller files (:func:`~railvib.thesis.benchmark.inputs.load_controller`),
        each called with the setup of the vehicle.
    names : str or sequence of str, optional
        The registry's designs to assess: all by default, a comma-separated
        string or a sequence of names, ``"none"`` for none.

    Raises
    ------
    BenchmarkInputError
        A refused file (file and line in the message), an unknown design
        name, or two designs of one name.
    """
    vehicle = read_vehicle(vehicle_file) if vehicle_file else thesis_defaults()
    setup = setup_for(vehicle)
    chosen = _names(names)
    user, files = {}, {}
    for f in controller_files:
        d = load_controller(f, setup)
        clash = None
        if d.name in chosen:
            clash = "a design of the thesis's registry (leave it out with --designs)"
        elif d.name in user:
            clash = f"the controller of {files[d.name]}"
        if clash:
            raise BenchmarkInputError(f"{f}: the controller's name {d.name!r} is taken by "
                                      f"{clash}; give it another name")
        user[d.name], files[d.name] = d, str(f)
    return Inputs(vehicle, setup, chosen, user, str(vehicle_file) if vehicle_file else None,
                  files)


@dataclass
class Benchmark:
    """A finished run: its inputs, options and ``{name: Assessment}``
    (registry designs first, then the user's); ``failed`` holds
    ``{name: message}`` for registry designs that could not be made for
    the vehicle."""

    inputs: Inputs
    draws: int
    seed: int
    robustness_setup: Setup
    ranges: robustness.Ranges
    results: dict
    failed: dict

    @property
    def ranking(self) -> list:
        """Names from the best to the worst (:func:`railvib.studies.benchmark.rank`)."""
        return study.rank(self.results)


def run(inputs: Inputs, draws: int = DEFAULT_DRAWS, seed: int = 0,
        backend: str = "sequential", progress: bool = False) -> Benchmark:
    """Make the registry's designs for the vehicle and assess every design.

    Parameters
    ----------
    inputs : Inputs
        From :func:`prepare`.
    draws, seed : int
        Monte Carlo vehicles per design (0: none) and their seed.
    backend : str
        Joblib backend of the Monte Carlo; it does not change the numbers.
    progress : bool
        Show a progress bar (tqdm, on standard error).
    """
    setup = inputs.setup
    rob = robustness_setup(setup)
    ranges = ranges_for(inputs.vehicle)
    per = study.steps(draws=draws)
    total = len(inputs.names) * (per + 1) + len(inputs.user) * per
    bar = None
    if progress:
        from tqdm.auto import tqdm
        bar = tqdm(total=total, desc="benchmark", unit="step", file=sys.stderr,
                   dynamic_ncols=True)

    def tick(name, step):
        if bar is not None:
            bar.set_postfix_str(f"{name}: {step}", refresh=False)
            bar.update(1)

    made, failed = {}, {}
    for name in inputs.names:
        try:
            made[name] = registry.design(name, setup)
        except Exception as exc:        # a design that cannot be made for this vehicle
            failed[name] = f"{type(exc).__name__}: {exc}"
            if bar is not None:
                bar.update(per)
        tick(name, "design")
    made.update(inputs.user)
    try:
        results = study.benchmark(setup, made, draws=draws, seed=seed, robustness_setup=rob,
                                  ranges=ranges, backend=backend, progress=tick)
    finally:
        if bar is not None:
            bar.close()
    return Benchmark(inputs, draws, seed, rob, ranges, results, failed)


def document(bench: Benchmark) -> dict:
    """The JSON of a run, every value in SI units (None where a loop is
    unstable): ``{"benchmark": {...}, "vehicle": {field: value}, "setup":
    {...}, "monte_carlo": {...}, "designs": {name: metrics}}``, the metrics
    those of :class:`railvib.studies.benchmark.Assessment`, each with its
    ``source`` (``"thesis"`` or the controller file) and ``label``."""
    inp, s = bench.inputs, bench.inputs.setup
    cfg = s.configuration
    labels = registry.labels(inp.names)
    out = {"benchmark": {"railvib": __version__, "ranked_by": "comfort.acc_C.N_MV_z",
                         "ranking": bench.ranking, "vehicle_file": inp.vehicle_file,
                         "failed": bench.failed},
           "vehicle": dataclasses.asdict(inp.vehicle),
           "setup": {"n_modes": s.n_modes, "actuator": s.actuator,
                     "configuration": None if cfg is None else {
                         "number": cfg.number, "actuators": list(cfg.actuators),
                         "sensors": list(cfg.sensors)},
                     "limits": dataclasses.asdict(s.limits),
                     "speeds": [v / 3.6 for v in study.SPEEDS_KMH],
                     "spillover_modes": list(study.SPILLOVER_MODES)},
           "monte_carlo": {"draws": bench.draws, "seed": bench.seed,
                           "actuator": bench.robustness_setup.actuator,
                           "lag_corner": bench.robustness_setup.lag_corner,
                           "ranges": dataclasses.asdict(bench.ranges)},
           "designs": {}}
    for name, a in bench.results.items():
        source = inp.controller_files.get(name, "thesis")
        out["designs"][name] = {"source": source, "label": labels.get(name, name),
                                **a.as_json()}
    return study.jsonable(out)


# ---------------------------------------------------------------- display

def _pct_g(x) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{100 * x / GRAVITY:.3f}"


def _num(x, fmt=".3f") -> str:
    return "-" if x is None or not math.isfinite(x) else format(x, fmt)


def _share(x) -> str:
    """A share of time (0-1) in per cent."""
    if x is None or not math.isfinite(x):
        return "-"
    p = 100 * x
    return "0" if p < 5e-4 else f"{p:.3f}" if p < 1 else f"{p:.1f}"


def _largest(values: dict, prefix: str):
    v = [x for k, x in values.items() if k.startswith(prefix)]
    return max(v) if v else None


def conditions(bench: Benchmark) -> list[str]:
    """Lines saying what the run was: vehicle (fields that differ from the
    thesis's), operating point, piezo elements, actuators, limits, Monte
    Carlo."""
    inp, s = bench.inputs, bench.inputs.setup
    p, thesis = inp.vehicle, thesis_defaults()
    units = {f.name: f.metadata.get("unit", "") for f in dataclasses.fields(VehicleParams)}
    changed = [f"{k} = {getattr(p, k):g} {units[k]} (thesis {getattr(thesis, k):g})"
               for k in VEHICLE_FIELDS if getattr(p, k) != getattr(thesis, k)]
    where = (f"the vehicle of {inp.vehicle_file}: " + "; ".join(changed)) if inp.vehicle_file \
        else "the thesis's vehicle"
    cfg, lim, r = s.configuration, s.limits, bench.ranges
    lines = [f"vehicle: {where}",
             f"at {p.speed * 3.6:.4g} km/h, track roughness {p.track_roughness:g} m, "
             f"{s.n_modes} bending modes, {s.actuator} actuators"]
    if cfg is not None:
        lines.append(f"piezo configuration {cfg.number}: actuators at "
                     + ", ".join(f"{x:.3f}" for x in cfg.actuators) + " m, sensors at "
                     + ", ".join(f"{x:.3f}" for x in cfg.sensors) + " m")
    lines.append(f"limits: {lim.force / 1e3:g} kN, {lim.voltage:g} V, "
                 f"{lim.deflection * 1e3:g} mm deflection")
    if bench.draws:
        lines.append(f"Monte Carlo: {bench.draws} vehicles (seed {bench.seed}), body mass "
                     f"{r.mass[0] / 1e3:.3g}-{r.mass[1] / 1e3:.3g} t, bending frequency "
                     f"±{100 * r.bending:g} %, modal damping {r.damping[0]:g}-{r.damping[1]:g}, "
                     f"suspension ±{100 * r.suspension:g} %, suspension forces behind a lag of "
                     f"corner {bench.robustness_setup.lag_corner:g} rad/s drawn within a "
                     f"factor {r.actuator:g}")
    else:
        lines.append("Monte Carlo: none (--draws 0)")
    return lines


def rows(bench: Benchmark) -> tuple[list[dict], list[dict]]:
    """The two tables of a run in display units, ranked: the nominal loop,
    then limits and robustness (one dict per design, column -> text)."""
    lim = bench.inputs.setup.limits
    nominal, robust = [], []
    for k, name in enumerate(bench.ranking, 1):
        m = bench.results[name].metrics
        c, rms, ex = m["comfort"]["acc_C"], m["rms"], m["exceedance"]
        user = name in bench.inputs.user
        shown = name + (" *" if user else "")
        stable = bool(m["stable"])
        nominal.append({
            "rank": str(k) if stable else "-", "design": shown,
            "stable": "yes" if stable else "UNSTABLE",
            "acc_C %g": _pct_g(rms["acc_C"]), "acc_L %g": _pct_g(rms["acc_L"]),
            "acc_R %g": _pct_g(rms["acc_R"]), "Wb m/s²": _num(c["Wb"], ".4f"),
            "N_MV,z": _num(c["N_MV_z"], ".3f"), "EN 12299": c["N_MV_class"] or "-",
            "Wz": _num(c["Wz"], ".2f"),
            "defl mm": _num(1e3 * max(rms["defl_L"], rms["defl_R"]), ".2f"),
            "u kN": _num(max(rms["u_L"], rms["u_R"]) / 1e3, ".2f"),
            "V": _num(_largest(rms, "V_"), ".1f") if _largest(rms, "V_") is not None else "-"})
        sweep = [r for r in m["speed_sweep"]]
        ok = [r for r in sweep if r["stable"]]
        worst = max(ok, key=lambda r: r["rms"]) if ok else None
        mc = m["monte_carlo"] or {}
        spill = {r["n_modes"]: r for r in m["spillover"]}
        robust.append({
            "design": shown,
            f">{lim.force / 1e3:g} kN %": _share(_largest(ex, "u_")),
            f">{lim.voltage:g} V %": _share(_largest(ex, "V_"))
            if _largest(ex, "V_") is not None else "-",
            f">{lim.deflection * 1e3:g} mm %": _share(_largest(ex, "defl_")),
            "speeds stable": f"{len(ok)}/{len(sweep)}",
            "worst acc_C %g (km/h)": "-" if worst is None else
            f"{_pct_g(worst['rms'])} ({worst['speed'] * 3.6:.0f})",
            "MC stable %": _num(100 * mc["stable_share"], ".1f") if mc else "-",
            "MC acc_C %g median/p95": f"{_pct_g(mc['rms_median'])}/{_pct_g(mc['rms_p95'])}"
            if mc else "-",
            "MC Wz median/p95": f"{_num(mc['Wz_median'], '.2f')}/{_num(mc['Wz_p95'], '.2f')}"
            if mc else "-",
            **{f"{n} modes acc_C %g": _pct_g(r["rms"]) if r["stable"] else "UNSTABLE"
               for n, r in spill.items()}})
    return nominal, robust


def format_rows(rows_: list[dict]) -> str:
    """Plain-text table of rows of equal keys."""
    if not rows_:
        return "(no designs)"
    head = list(rows_[0])
    body = [[r[h] for h in head] for r in rows_]
    widths = [max(len(str(x)) for x in col) for col in zip(head, *body)]
    line = lambda cells: "  ".join(str(c).ljust(w) for c, w in zip(cells, widths)).rstrip()
    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(b) for b in body])


def tables(bench: Benchmark) -> str:
    """The printed report: conditions, the two tables, failures and notes."""
    nominal, robust = rows(bench)
    lo, hi = study.SPEEDS_KMH[0], study.SPEEDS_KMH[-1]
    out = conditions(bench) + [
        "", "Nominal loop, ranked by N_MV,z at the centre (RMS of the centre and end "
        "accelerations in %g, the largest deflection, force and voltage RMS; * your "
        "controllers):", format_rows(nominal), "",
        f"Limits (share of time beyond, Gaussian), speed sweep {lo:g}-{hi:g} km/h with the "
        "designs fixed, Monte Carlo (stable draws), spillover:", format_rows(robust)]
    for name, msg in bench.failed.items():
        out.append(f"{name}: not assessed, its design failed for this vehicle: {msg}")
    for name, a in bench.results.items():
        for note in a.metrics["notes"]:
            out.append(f"{name}: {note}")
        for study_name, msg in a.metrics["errors"].items():
            out.append(f"{name}: {study_name} not computed: {msg}")
    return "\n".join(out)


# ---------------------------------------------------------------- command

def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m railvib benchmark",
        description="Assess the thesis's controllers and yours on the thesis's vehicle or "
                    "yours: RMS, comfort, limits, speed sweep, Monte Carlo robustness and "
                    "spillover (the book's page 'Benchmark: your controller, your vehicle' "
                    "is the specification).")
    ap.add_argument("--controller", action="append", default=[], metavar="FILE.py",
                    help="a Python file defining controller(setup) (repeatable)")
    ap.add_argument("--vehicle", metavar="FILE.toml",
                    help="a TOML file of VehicleParams fields in SI units (the rest: the "
                         "thesis's)")
    ap.add_argument("--designs", metavar="NAMES",
                    help="comma-separated designs of the thesis's registry to include "
                         f"(default: all, {', '.join(registry.REGISTRY)}; 'none' for none)")
    ap.add_argument("--draws", type=int, default=DEFAULT_DRAWS, metavar="N",
                    help=f"Monte Carlo vehicles per design (default {DEFAULT_DRAWS}; 0: none)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the Monte Carlo draws")
    ap.add_argument("--backend", default="sequential", choices=robustness.BACKENDS,
                    help="joblib backend of the Monte Carlo (default sequential; the "
                         "numbers do not depend on it)")
    ap.add_argument("--json", action="store_true", help="print strict JSON (SI units)")
    ap.add_argument("--out", metavar="DIR", type=Path,
                    help="write an HTML report with its plots (and the JSON) to DIR")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    return ap


def main(argv=None) -> int:
    """``python -m railvib benchmark``: exit status 0, or 2 for a refused input
    (the message names the file and line; nothing is computed or written)."""
    args = _parser().parse_args(argv)
    prog = "python -m railvib benchmark"
    try:
        if args.draws < 0:
            raise BenchmarkInputError(f"--draws must be >= 0, got {args.draws}")
        if args.out is not None and args.out.exists() and not args.out.is_dir():
            raise BenchmarkInputError(f"--out {args.out}: exists and is not a directory")
        inputs = prepare(args.vehicle, args.controller, args.designs)
        if not inputs.names and not inputs.user:
            raise BenchmarkInputError("nothing to assess: --designs none and no --controller")
    except BenchmarkInputError as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    bench = run(inputs, args.draws, args.seed, args.backend, progress=not args.quiet)
    if args.json:
        print(json.dumps(document(bench), indent=1, ensure_ascii=False, allow_nan=False))
    else:
        print(tables(bench))
    if args.out is not None:
        from .report import write
        path = write(bench, args.out)
        print(f"report written to {path}", file=sys.stderr if args.json else sys.stdout)
    return 0
