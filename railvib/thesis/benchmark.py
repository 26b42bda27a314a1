"""``python -m railvib benchmark``: your controller, your vehicle, beside the thesis's.

The benchmark puts every design of the thesis's registry
(:mod:`railvib.thesis.designs`) and the user's controllers through one set
of studies (:mod:`railvib.studies.benchmark`) on the thesis's vehicle or the
user's, and reports them as a table, as JSON or as an HTML page.

Specification
-------------
* **Vehicle**: :class:`railvib.params.VehicleParams`, the thesis's by
  default, any of its fields set by a vehicle file. The study is the
  thesis's (:func:`setup_for`): piezo configuration 3 placed from the body's
  own mode shapes, two bending modes, ideal actuators, the limits of
  :class:`railvib.setup.Limits`; the thesis's designs are made anew for the
  vehicle.
* **Track**: the random track of the thesis at the vehicle's ``speed`` and
  ``track_roughness``, the rear wheelset seeing the front one's input
  ``bogie_spacing / speed`` later.
* **Controller**: a controller file (below), or the registry's designs.
* **Measures**: those of :mod:`railvib.studies.benchmark`; the Monte Carlo
  closes the suspension forces behind the lag of :func:`robustness_setup`
  and draws the vehicles within :func:`ranges_for`. Designs are ranked by
  the EN 12299 mean comfort at the body's centre.

Both files are read and checked before anything is computed; every refusal
is a :class:`BenchmarkInputError` whose message starts with the file and,
where one is to blame, the line (``my_vehicle.toml, line 3: ...``), and the
command then exits with status 2 having written nothing.

The vehicle file
----------------
TOML (read with the standard library's ``tomllib``): any subset of the fields of
:class:`~railvib.params.VehicleParams`, by name, at the top level, in SI
units; the other fields keep the thesis's values::

    body_mass = 45000.0          # kg
    speed = 69.444               # m/s (250 km/h)

An unknown name is refused with the nearest valid ones (``difflib``); a
``[table]`` (such as ``[vehicle]``) or a value that is not a number is
refused naming the field; a number the vehicle refuses gets
:class:`~railvib.params.VehicleParams`'s own message, and one outside the
field's physical range (:func:`railvib.params.out_of_range`: a speed of
10-500 km/h in m/s, masses, stiffnesses and dampings of a railway car) is
refused with that range and its reason, each naming the field.

The controller file
-------------------
Python, defining ``controller(setup)``, called once with the benchmark's
:class:`~railvib.setup.Setup` (vehicle, piezo elements, limits) and
returning either a :class:`~railvib.controllers.design.Design` or a named
:class:`control.StateSpace` whose inputs are plant outputs (``acc_L``,
``acc_C``, ``acc_R`` in m/s^2, ``defl_L``, ``defl_R`` in m, ``s_1``... in V)
and whose outputs are actuator inputs (``u_L``, ``u_R`` in N, ``V_1``... in
V). Its name in the report is the object's ``name`` (the file's stem for a
system left with python-control's automatic ``sys[k]`` name). An exception
while the file loads or while ``controller`` runs, a missing ``controller``,
a wrong return type and unknown signal names are refused naming the file
and the line (of the exception, or of the ``return`` that gave the object).

Sections below: the input files (:func:`read_vehicle`,
:func:`load_controller`), the run (:func:`prepare`, :func:`run`), what it
gives (:func:`document`, :func:`tables`, :func:`figures`, :func:`write`)
and the command line (:func:`main`).
"""

from __future__ import annotations

import argparse
import base64
import dataclasses
import difflib
import html
import importlib.util
import io
import itertools
import json
import math
import re
import sys
import tomllib
import traceback
from dataclasses import dataclass, field
from pathlib import Path

import control
import numpy as np

from .. import __version__, robustness, signals
from ..controllers.design import Design
from ..model import TRACK_INPUTS
from ..params import GRAVITY, VehicleParams, out_of_range, thesis_defaults
from ..setup import Setup
from ..studies import benchmark as study
from . import designs as registry

__all__ = ["BenchmarkInputError", "VEHICLE_FIELDS", "DEFAULT_DRAWS", "read_vehicle",
           "load_controller", "setup_for", "robustness_setup", "ranges_for", "Inputs",
           "prepare", "Benchmark", "run", "document", "conditions", "rows", "format_rows",
           "table_parts", "tables", "signal_table", "specification", "psd_figure", "speed_figure",
           "monte_carlo_figure", "figures", "write", "main"]


# ===================================================================== input files

#: The names a vehicle file may set (the fields of VehicleParams, in order).
VEHICLE_FIELDS = tuple(f.name for f in dataclasses.fields(VehicleParams))
_AUTO_NAME = re.compile(r"sys\[\d+\]")
_DEFAULT_SIGNAL = re.compile(r"[uyx]\[\d+\]")
_counter = itertools.count()


class BenchmarkInputError(ValueError):
    """A vehicle or controller file the benchmark refuses; the message names
    the file (and the line where one is to blame)."""


def _where(path: Path, line: int | None) -> str:
    return f"{path}, line {line}" if line else f"{path}"


def _key_line(text: str, key: str) -> int | None:
    """Line (1-based) where ``key`` is assigned in TOML ``text``, or where
    it opens a table (``[key]``, ``[[key]]``, ``[key.sub]``) or a dotted
    key (``key.sub = ...``)."""
    k = re.escape(key)
    name = rf"(?:\"{k}\"|'{k}'|{k})"
    pattern = re.compile(rf"^[ \t]*(?:{name}[ \t]*[=.]|\[\[?[ \t]*{name}[ \t]*[\].])", re.M)
    m = pattern.search(text)
    return text.count("\n", 0, m.start()) + 1 if m else None


def _unit(name: str) -> str:
    f = next(f for f in dataclasses.fields(VehicleParams) if f.name == name)
    return f.metadata.get("unit", "")


def read_vehicle(path) -> VehicleParams:
    """The vehicle of a vehicle file (module doc): the thesis's
    :class:`~railvib.params.VehicleParams` with the file's fields.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    VehicleParams

    Raises
    ------
    BenchmarkInputError
        A missing or unreadable file, invalid TOML, a table, an unknown
        name (with the nearest valid names), a value that is not a number,
        a value the vehicle refuses (its message, naming the field) or one
        outside the field's physical range; with the file and line.
    """
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise BenchmarkInputError(f"{path}: cannot read the vehicle file ({exc.strerror})") \
            from None
    except UnicodeDecodeError:
        raise BenchmarkInputError(f"{path}: the vehicle file is not UTF-8 text") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise BenchmarkInputError(f"{path}: not a valid TOML file: {exc}") from None
    for key, value in data.items():
        line = _key_line(text, key)
        if isinstance(value, (dict, list)) and not isinstance(value, bool):
            kind = "a table" if isinstance(value, dict) else "an array"
            raise BenchmarkInputError(
                f"{_where(path, line)}: {key!r} is {kind}; a vehicle file sets "
                "railvib.params.VehicleParams fields at the top level, as 'name = number' "
                "lines without a [section] header")
        if key not in VEHICLE_FIELDS:
            near = difflib.get_close_matches(key, VEHICLE_FIELDS, 3)
            hint = (f"did you mean {', '.join(near)}?" if near else
                    f"the fields are {', '.join(VEHICLE_FIELDS)}")
            raise BenchmarkInputError(
                f"{_where(path, line)}: unknown vehicle field {key!r}; {hint} (the names are "
                "those of railvib.params.VehicleParams)")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            kind = "a table" if isinstance(value, dict) else type(value).__name__
            raise BenchmarkInputError(
                f"{_where(path, line)}: {key} must be a number ({_unit(key)}, SI), "
                f"got {kind} {value!r}")
    try:
        vehicle = dataclasses.replace(thesis_defaults(), **data)
    except ValueError as exc:
        named = [k for k in data if re.search(rf"\b{re.escape(k)}\b", str(exc))]
        line = _key_line(text, named[0]) if named else None
        raise BenchmarkInputError(f"{_where(path, line)}: {exc}") from None
    outside = out_of_range(vehicle)
    if outside:
        raise BenchmarkInputError("; ".join(f"{_where(path, _key_line(text, name))}: {why}"
                                            for name, why in outside))
    return vehicle


def _raised(exc: BaseException, path: Path, what: str) -> BenchmarkInputError:
    """The refusal of an exception raised by the file: the line of the
    innermost frame in ``path`` (and its function, if not the module's)."""
    frames = [f for f in traceback.extract_tb(exc.__traceback__) if Path(f.filename) == path]
    where = _where(path, frames[-1].lineno if frames else None)
    if frames and frames[-1].name != "<module>":
        where += f" (in {frames[-1].name})"
    return BenchmarkInputError(f"{where}: {what} {type(exc).__name__}: {exc}")


def _call_and_find_return(fn, setup):
    """``fn(setup)`` and the line of the ``return`` it left by (None if unknown)."""
    code, found = fn.__code__, {}

    def profile(frame, event, arg):
        if event == "return" and frame.f_code is code:
            found["line"] = frame.f_lineno

    previous = sys.getprofile()
    sys.setprofile(profile)
    try:
        result = fn(setup)
    finally:
        sys.setprofile(previous)
    return result, found.get("line")


def load_controller(path, setup: Setup) -> Design:
    """The design of a controller file (module doc), checked against ``setup``.

    Parameters
    ----------
    path : str or pathlib.Path
        The Python file defining ``controller(setup)``.
    setup : Setup
        What ``controller`` is given, and what its signals are checked
        against (:func:`railvib.studies.benchmark.check`).

    Returns
    -------
    Design
        The returned design, or a one-block design of the returned system
        (named as the system is, or after the file).

    Raises
    ------
    BenchmarkInputError
        With the file and line: the file cannot be read or raises while it
        loads, it has no callable ``controller``, ``controller`` raises,
        returns neither a Design nor a StateSpace, or its signals are not
        the plant's.
    """
    path = Path(path).resolve()
    shown = Path(path).name
    if not path.is_file():
        raise BenchmarkInputError(f"{path}: no such controller file")
    spec = importlib.util.spec_from_file_location(
        f"railvib_benchmark_controller_{next(_counter)}", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module       # dataclasses and pickling look modules up there
    sys.path.insert(0, str(path.parent))  # helper modules beside the file import
    try:
        try:
            spec.loader.exec_module(module)
        except SyntaxError as exc:
            raise BenchmarkInputError(f"{_where(path, exc.lineno)}: syntax error: {exc.msg}") \
                from None
        except (Exception, SystemExit) as exc:
            raise _raised(exc, path, "loading the file raised") from None
        fn = getattr(module, "controller", None)
        if not callable(fn):
            raise BenchmarkInputError(f"{path}: the file defines no function "
                                      "controller(setup)")
        try:
            if hasattr(fn, "__code__"):
                result, line = _call_and_find_return(fn, setup)
            else:
                result, line = fn(setup), None
        except (Exception, SystemExit) as exc:
            raise _raised(exc, path, "controller(setup) raised") from None
    finally:
        sys.path.remove(str(path.parent))
    line = line or getattr(getattr(fn, "__code__", None), "co_firstlineno", None)
    where = _where(path, line)
    if isinstance(result, control.StateSpace):
        name = result.name if result.name and not _AUTO_NAME.fullmatch(result.name) \
            else path.stem
        try:
            result = Design(name, (result,))
        except (TypeError, ValueError) as exc:
            raise BenchmarkInputError(f"{where}: {exc}") from None
    elif not isinstance(result, Design):
        raise BenchmarkInputError(
            f"{where}: controller(setup) returned {type(result).__name__}, not a "
            "railvib.controllers.design.Design or a named control.StateSpace")
    problems = study.check(setup, result)
    if problems:
        default = [s for b in result.blocks for s in (*b.input_labels, *b.output_labels)
                   if _DEFAULT_SIGNAL.fullmatch(s)]
        hint = (" (python-control's default names: name the signals with control.ss(..., "
                "inputs=[...], outputs=[...]))" if default else "")
        raise BenchmarkInputError(f"{where}: the controller {result.name!r} of {shown} "
                                  + "; ".join(problems) + hint)
    return result


# ===================================================================== the run

#: Monte Carlo vehicles per design by default (small enough that one user
#: controller goes through the whole command, beside the thesis's designs,
#: within the budget measured by benchmarks/bench_benchmark.py).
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
    :data:`railvib.thesis.designs.ACTUATOR_CORNER`, rad/s)."""
    return setup.at(actuator="lag", lag_corner=registry.ACTUATOR_CORNER)


def ranges_for(vehicle: VehicleParams) -> robustness.Ranges:
    """Perturbation ranges of the Monte Carlo for ``vehicle``: those of
    :class:`railvib.robustness.Ranges`, whose body-mass bounds are factors on
    the vehicle's own mass (empty to crush-laden), so any vehicle is drawn
    around itself."""
    return robustness.Ranges()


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
        if selection == ["all"]:
            return tuple(registry.REGISTRY)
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
    vehicle_file : str or pathlib.Path, optional
        TOML vehicle file (:func:`read_vehicle`);
        the thesis's vehicle without one.
    controller_files : sequence of str or pathlib.Path
        Controller files (:func:`load_controller`),
        each called with the setup of the vehicle.
    names : str or sequence of str, optional
        The registry's designs to assess: all by default (or ``"all"``), a
        comma-separated string or a sequence of names, ``"none"`` for none.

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
    the vehicle, ``labels`` ``{name: label}`` of the registry's designs."""

    inputs: Inputs
    draws: int
    seed: int
    robustness_setup: Setup
    ranges: robustness.Ranges
    results: dict
    failed: dict
    labels: dict = field(default_factory=dict)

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
        from tqdm import tqdm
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
    return Benchmark(inputs, draws, seed, rob, ranges, results, failed,
                     registry.labels(inputs.names))


def document(bench: Benchmark) -> dict:
    """The JSON of a run, every value in SI units (None where a loop is
    unstable): ``{"benchmark": {...}, "vehicle": {field: value}, "setup":
    {...}, "monte_carlo": {...}, "designs": {name: metrics}}``, the metrics
    those of :class:`railvib.studies.benchmark.Assessment`, each with its
    ``source`` (``"thesis"`` or the controller file) and ``label``."""
    inp, s = bench.inputs, bench.inputs.setup
    cfg = s.configuration
    labels = bench.labels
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
                           # the body-mass bounds in kg for this vehicle (SI), the others as drawn
                           "ranges": {**dataclasses.asdict(bench.ranges), "mass": [
                               bench.inputs.vehicle.body_mass * m for m in bench.ranges.mass]}},
           "designs": {}}
    for name, a in bench.results.items():
        source = inp.controller_files.get(name, "thesis")
        out["designs"][name] = {"source": source, "label": labels.get(name, name),
                                **a.as_json()}
    return study.jsonable(out)


# ---------------------------------------------------------------- display

def _pct_g(x) -> str:
    """An acceleration (m/s^2) in %g."""
    return "-" if x is None or not math.isfinite(x) else \
        f"{x * signals.display_factor('acc'):.3f}"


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


def _shown(path) -> str:
    """A file as the report names it: relative to the current directory when
    it lies below it, else as given."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def conditions(bench: Benchmark) -> list[str]:
    """Lines saying what the run was: vehicle (fields that differ from the
    thesis's), operating point, piezo elements, actuators, limits, Monte
    Carlo."""
    inp, s = bench.inputs, bench.inputs.setup
    p, thesis = inp.vehicle, thesis_defaults()
    units = {f.name: f.metadata.get("unit", "") for f in dataclasses.fields(VehicleParams)}
    changed = [f"{k} = {getattr(p, k):g} {units[k]} (thesis {getattr(thesis, k):g})"
               for k in VEHICLE_FIELDS if getattr(p, k) != getattr(thesis, k)]
    where = (f"the vehicle of {_shown(inp.vehicle_file)}: " + "; ".join(changed)) \
        if inp.vehicle_file else "the thesis's vehicle"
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
                     f"{p.body_mass * r.mass[0] / 1e3:.3g}-{p.body_mass * r.mass[1] / 1e3:.3g} t, "
                     "bending frequency "
                     f"±{100 * r.bending:g} %, modal damping {r.damping[0]:g}-{r.damping[1]:g}, "
                     f"suspension ±{100 * r.suspension:g} %, suspension forces behind a lag of "
                     f"corner {bench.robustness_setup.lag_corner:g} rad/s drawn within a "
                     f"factor {r.actuator:g}")
    else:
        lines.append("Monte Carlo: none (--draws 0)")
    return lines


def signal_table(setup: Setup) -> list[dict]:
    """The signals a controller may read and drive in ``setup``, one row per
    signal: ``signal``, ``kind`` (what a controller does with it), ``unit``
    (SI, :func:`railvib.signals.unit`) and ``what`` (where on the vehicle)."""
    p, cfg = setup.vehicle, setup.configuration
    G = setup.plant()
    where = {"acc_L": f"body acceleration above the front bogie (x = {p.front_position:g} m)",
             "acc_C": f"body acceleration at the centre (x = {p.centre_position:g} m)",
             "acc_R": f"body acceleration above the rear bogie (x = {p.rear_position:g} m)",
             "defl_L": "front secondary suspension deflection (extension positive)",
             "defl_R": "rear secondary suspension deflection (extension positive)",
             "u_L": "front secondary suspension actuator force (up on the body)",
             "u_R": "rear secondary suspension actuator force (up on the body)",
             "w_front": "track velocity under the front wheelset (the disturbance)",
             "w_rear": "track velocity under the rear wheelset (the front one, delayed)"}
    for i, x in enumerate(cfg.sensors if cfg else (), 1):
        where[f"s_{i}"] = f"piezo patch sensor voltage at x = {x:.3f} m"
    for i, x in enumerate(cfg.actuators if cfg else (), 1):
        where[f"V_{i}"] = f"piezo stack actuator voltage at x = {x:.3f} m"
    out = [{"signal": s, "kind": "read (plant output)", "unit": signals.unit(s),
            "what": where.get(s, "")} for s in G.output_labels]
    out += [{"signal": s, "kind": "not a controller's (track input)" if s in TRACK_INPUTS
             else "drive (actuator input)", "unit": signals.unit(s), "what": where.get(s, "")}
            for s in G.input_labels]
    return out


def specification(setup: Setup | None = None, draws: int = DEFAULT_DRAWS,
                  seed: int = 0) -> list[str]:
    """Lines stating what the benchmark measures on ``setup`` (the thesis's
    by default) with ``draws`` Monte Carlo vehicles: the operating point and
    track, the limits, the speed sweep, the spillover models, the Monte
    Carlo and the ranking, every number taken from the objects that fix it."""
    setup = setup or setup_for()
    p, lim = setup.vehicle, setup.limits
    r, rob = ranges_for(p), robustness_setup(setup)
    lo, hi = study.SPEEDS_KMH[0], study.SPEEDS_KMH[-1]
    step = study.SPEEDS_KMH[1] - study.SPEEDS_KMH[0]
    f = study.FREQUENCIES
    return [
        f"track: random, velocity spectrum flat at (2 pi)^2 Omega_v v with Omega_v = "
        f"{p.track_roughness:g} m, at v = {p.speed:.4g} m/s ({p.speed * 3.6:.4g} km/h); the "
        f"rear wheelset's input is the front one's {p.delay:.4g} s later "
        f"(bogie_spacing / speed)",
        f"plant: the flexible body with {setup.n_modes} bending modes, "
        f"{setup.plant().nstates} states, {setup.actuator} actuators",
        f"limits: force {lim.force:g} N, voltage {lim.voltage:g} V, deflection "
        f"{lim.deflection:g} m (share of time beyond each, for a Gaussian signal of the "
        "loop's RMS)",
        f"comfort: at {', '.join(study.POSITIONS)}: Wb-weighted RMS (EN 12299), N_MV,z and "
        "its class, Sperling's Wz and its class",
        f"PSD of acc_C: {len(f)} frequencies from {f[0]:g} to {f[-1]:g} Hz",
        f"speed sweep: {lo:g} to {hi:g} km/h in steps of {step:g} km/h, the designs kept as "
        "made at the vehicle's speed, the roughness unchanged",
        f"spillover: the designs closed around the body with "
        f"{', '.join(map(str, study.SPILLOVER_MODES))} bending modes",
        f"Monte Carlo: {draws} vehicles per design (seed {seed}; the same vehicles for every "
        f"design), body mass {p.body_mass * r.mass[0]:g}-{p.body_mass * r.mass[1]:g} kg, "
        "first bending frequency "
        f"±{100 * r.bending:g} %, modal damping {r.damping[0]:g}-{r.damping[1]:g}, each "
        f"suspension element ±{100 * r.suspension:g} %, suspension forces behind a "
        f"first-order lag of corner {rob.lag_corner:g} rad/s times a factor drawn "
        f"log-uniformly within {r.actuator:g} either way",
        "ranking: by N_MV,z at acc_C, lower is better; unstable loops last"]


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


def _columns(rows_: list[dict], keys) -> list[dict]:
    """``rows_`` with only the columns ``keys``, in that order."""
    return [{k: r[k] for k in keys} for r in rows_]


def table_parts(bench: Benchmark) -> list[tuple[str, list[dict]]]:
    """The two tables of :func:`rows` in five parts, ``[(heading, rows), ...]``.

    Each part is about 80 characters wide as text (:func:`format_rows`), so
    that it fits a terminal and the book's page without wrapping, and starts
    with the design's name: the nominal RMS, the comfort at the centre, the
    limits and the speed sweep, the Monte Carlo, the spillover.
    """
    nominal, robust = rows(bench)
    lo, hi = study.SPEEDS_KMH[0], study.SPEEDS_KMH[-1]
    first = ["rank", "design"]
    rms = first + ["stable", "acc_C %g", "acc_L %g", "acc_R %g", "defl mm", "u kN", "V"]
    ride = first + ["Wb m/s²", "N_MV,z", "EN 12299", "Wz"]
    keys = list(robust[0]) if robust else []     # design, 3 limits, 2 speed, 3 Monte Carlo, spillover
    return [
        ("Nominal loop, ranked by N_MV,z at the centre: RMS of the centre and end "
         "accelerations (%g), the largest deflection, force and voltage RMS (* your "
         "controllers):", _columns(nominal, rms)),
        ("Comfort at the centre (EN 12299 and Sperling):", _columns(nominal, ride)),
        (f"Limits (share of time beyond, Gaussian) and the speed sweep {lo:g}-{hi:g} km/h "
         "with the designs fixed:", _columns(robust, keys[:6])),
        ("Monte Carlo (stable draws):", _columns(robust, keys[:1] + keys[6:9])),
        ("Spillover (the designs on a body with more bending modes):",
         _columns(robust, keys[:1] + keys[9:]))]


def tables(bench: Benchmark) -> str:
    """The printed report: conditions, the tables (:func:`table_parts`),
    failures and notes."""
    out = conditions(bench)
    for heading, part in table_parts(bench):
        out += ["", heading, format_rows(part)]
    for name, msg in bench.failed.items():
        out.append(f"{name}: not assessed, its design failed for this vehicle: {msg}")
    for name, a in bench.results.items():
        for note in a.metrics["notes"]:
            out.append(f"{name}: {note}")
        for study_name, msg in a.metrics["errors"].items():
            out.append(f"{name}: {study_name} not computed: {msg}")
    return "\n".join(out)


# ===================================================================== report
#
# Figures are matplotlib Figure objects made without pyplot (matplotlib is
# imported only when one is drawn): writing a report opens no window and
# needs no display; a notebook shows them as any figure.

def _figure(**kwargs):
    from matplotlib.figure import Figure
    return Figure(layout="constrained", **kwargs)


def _styles(bench: Benchmark) -> dict:
    """``{name: plot keywords}``: a colour and line style per design
    (:func:`railvib.plots.curve_styles`: twelve designs are more than ten
    colours), the user's thick and dashed."""
    from ..plots import curve_styles
    user = bench.inputs.user
    return {name: {**style, "label": name + (" (yours)" if name in user else "")}
            for name, style in curve_styles(list(bench.results), highlight=user).items()}


def _title(bench: Benchmark) -> str:
    p = bench.inputs.vehicle
    which = f"vehicle of {Path(bench.inputs.vehicle_file).name}" if bench.inputs.vehicle_file \
        else "thesis's vehicle"
    return (f"{which}, {p.speed * 3.6:.4g} km/h, Ω_v = {p.track_roughness:.2g} m, "
            f"{bench.inputs.setup.n_modes} bending modes")


def _plain_log_ticks(ax) -> None:
    """Tick labels of a logarithmic y axis as plain numbers at 1, 2 and 5 per decade."""
    from matplotlib.ticker import FuncFormatter

    def label(y, _):
        if y <= 0:
            return ""
        mantissa = y / 10 ** np.floor(np.log10(y))
        return f"{y:g}" if np.isclose(mantissa, (1, 2, 5)).any() else ""
    ax.yaxis.set_major_formatter(FuncFormatter(label))
    ax.yaxis.set_minor_formatter(FuncFormatter(label))


def psd_figure(bench: Benchmark):
    """PSD of the centre acceleration ((m/s²)²/Hz) of every stable design."""
    fig = _figure(figsize=(8.5, 4.2))
    ax = fig.add_subplot()
    style = _styles(bench)
    for name in bench.ranking:
        a = bench.results[name]
        if a.psd is not None:
            ax.loglog(a.frequencies, a.psd, **style[name])
    ax.set(xlabel="frequency (Hz)", ylabel="centre acceleration PSD ((m/s²)²/Hz)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2, loc="lower left")
    ax.set_title(_title(bench), fontsize=9)
    return fig


def speed_figure(bench: Benchmark):
    """Centre acceleration RMS (%g) and Sperling's Wz over the speed sweep
    (each design fixed as made at the vehicle's speed; gaps where unstable)."""
    fig = _figure(figsize=(10, 4.0))
    axs = fig.subplots(1, 2)
    style = _styles(bench)
    for name in bench.ranking:
        sweep = bench.results[name].metrics["speed_sweep"]
        v = np.array([r["speed"] * 3.6 for r in sweep])
        rms = np.array([100 * r["rms"] / GRAVITY for r in sweep])
        wz = np.array([r["Wz"] for r in sweep])
        axs[0].plot(v, rms, **style[name])
        axs[1].plot(v, wz, **style[name])
    axs[0].set(xlabel="speed (km/h)", ylabel="centre acceleration RMS (%g)", yscale="log")
    _plain_log_ticks(axs[0])
    axs[1].set(xlabel="speed (km/h)", ylabel="Sperling Wz (-)")
    fig.legend(*axs[0].get_legend_handles_labels(), loc="outside right center", fontsize=7)
    fig.suptitle("designs made at the vehicle's speed; " + _title(bench), fontsize=9)
    return fig


def monte_carlo_figure(bench: Benchmark):
    """Box plots (5th-95th percentiles) of the centre acceleration RMS (%g)
    and Wz over the stable Monte Carlo draws; None without draws."""
    names = [n for n in bench.ranking if bench.results[n].draws is not None
             and bench.results[n].draws["stable"].any()]
    if not names:
        return None
    fig = _figure(figsize=(9.5, 4.2))
    axs = fig.subplots(1, 2)
    for ax, key, scale, label in ((axs[0], "rms", 100 / GRAVITY,
                                   "centre acceleration RMS (%g)"),
                                  (axs[1], "Wz", 1.0, "Sperling Wz (-)")):
        data = [scale * bench.results[n].draws[key][bench.results[n].draws["stable"]]
                for n in names]
        ax.boxplot(data, whis=(5, 95), showfliers=False)
        ax.set_xticks(range(1, len(names) + 1),
                      [n + (" *" if n in bench.inputs.user else "") for n in names],
                      rotation=45, ha="right", fontsize=8)
        ax.set(ylabel=label)
    axs[0].set_yscale("log")
    _plain_log_ticks(axs[0])
    yours = "; * yours" if bench.inputs.user else ""
    fig.suptitle(f"Monte Carlo: {bench.draws} vehicles (seed {bench.seed}), stable draws"
                 f"{yours}\n" + _title(bench), fontsize=9)
    return fig


def figures(bench: Benchmark) -> dict:
    """``{"psd": Figure, "speed": Figure, "monte_carlo": Figure or None}``."""
    return {"psd": psd_figure(bench), "speed": speed_figure(bench),
            "monte_carlo": monte_carlo_figure(bench)}


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _html_table(rows_: list[dict]) -> str:
    if not rows_:
        return "<p>(no designs)</p>"
    head = "".join(f"<th>{html.escape(h)}</th>" for h in rows_[0])
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in r.values())
                   + "</tr>" for r in rows_)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


_CSS = """body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;font-size:13px;margin:1em 0}th,td{border:1px solid #ccc;
padding:3px 6px;text-align:right}th{background:#f3f3f3}td:nth-child(-n+2){text-align:left}
img{max-width:100%}.small{font-size:12px;color:#555}pre{font-size:12px;background:#f7f7f7;
padding:8px;overflow-x:auto}"""


def write(bench: Benchmark, out) -> Path:
    """Write ``index.html`` (conditions, tables, figures embedded) and
    ``benchmark.json`` to the directory ``out`` (made if needed); return the
    page's path."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "benchmark.json").write_text(
        json.dumps(document(bench), indent=1, ensure_ascii=False, allow_nan=False) + "\n",
        encoding="utf-8")
    nominal, robust = rows(bench)
    figs = figures(bench)
    captions = {"psd": "PSD of the centre acceleration of every stable design.",
                "speed": "Speed sweep: each design as made at the vehicle's speed.",
                "monte_carlo": "Monte Carlo distributions over the stable draws "
                               "(boxes: quartiles; whiskers: 5th-95th percentiles)."}
    imgs = "".join(f"<figure><img alt='{k}' src='data:image/png;base64,{_png(f)}'>"
                   f"<figcaption>{html.escape(captions[k])}</figcaption></figure>"
                   for k, f in figs.items() if f is not None)
    tail = tables(bench).split("\n")
    extra = [line for line in tail if ": not assessed," in line or " not computed: " in line
             or ": nonlinear law" in line]
    page = f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>railvib benchmark</title>
<style>{_CSS}</style></head><body>
<h1>railvib benchmark</h1>
<p>{"<br>".join(html.escape(line) for line in conditions(bench))}</p>
<h2>Nominal loop</h2>
<p class="small">Ranked by the EN 12299 mean comfort N_MV,z at the body's centre; RMS of the
centre and end accelerations (%g), the largest deflection (mm), force (kN) and voltage (V) RMS;
* marks your controllers.</p>
{_html_table(nominal)}
<h2>Limits, speed, robustness, spillover</h2>
<p class="small">Share of time beyond each limit for a Gaussian signal of the loop's RMS; the
speed sweep keeps each design as made at the vehicle's speed; the Monte Carlo summarises the
stable draws; spillover closes each design around the body with more bending modes.</p>
{_html_table(robust)}
{"".join(f"<p>{html.escape(line)}</p>" for line in extra)}
<h2>Figures</h2>
{imgs}
<p class="small">Made by railvib {html.escape(__version__)} (python -m railvib benchmark).
Every number, in SI units, is in benchmark.json beside this page.</p>
</body></html>
"""
    path = out / "index.html"
    path.write_text(page, encoding="utf-8")
    return path


# ===================================================================== command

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
                    help="comma-separated designs of the thesis's registry to include, "
                         f"of {', '.join(registry.REGISTRY)} (default: all; 'none' for none)")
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
        path = write(bench, args.out)
        print(f"report written to {path}", file=sys.stderr if args.json else sys.stdout)
    return 0
