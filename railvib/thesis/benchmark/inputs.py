"""The benchmark's two input files: a vehicle (TOML) and a controller (Python).

Both are read and checked before anything is computed; every refusal is a
:class:`BenchmarkInputError` whose message starts with the file and, where
one is to blame, the line (``my_vehicle.toml, line 3: ...``).

The vehicle file
----------------
Any subset of the fields of :class:`railvib.params.VehicleParams`, by name,
at the top level, in SI units; the other fields keep the thesis's values::

    body_mass = 45000.0          # kg
    speed = 69.4                 # m/s (250 km/h)

An unknown name is refused with the nearest valid ones (:mod:`difflib`); a
value that is not a number is refused naming the field; a number the vehicle
refuses gets :class:`~railvib.params.VehicleParams`'s own message.

The controller file
-------------------
Defines ``controller(setup)``, called once with the benchmark's
:class:`~railvib.setup.Setup` (the vehicle, its piezo elements and limits),
returning either a :class:`~railvib.controllers.design.Design` or a named
:class:`control.StateSpace` whose inputs are plant outputs (``acc_L``,
``acc_C``, ``acc_R`` in m/s^2, ``defl_L``, ``defl_R`` in m, ``s_1``... in V)
and whose outputs are actuator inputs (``u_L``, ``u_R`` in N, ``V_1``... in
V). Its name in the report is the object's ``name`` (the file's stem for a
system left with python-control's automatic ``sys[k]`` name). An exception
while the file loads or ``controller`` runs, a missing ``controller``, a
wrong return type or unknown signal names are refused naming the file and
the line (of the exception, or of the ``return`` that gave the object).
"""

from __future__ import annotations

import dataclasses
import difflib
import importlib.util
import itertools
import re
import sys
import tomllib
import traceback
from pathlib import Path

import control

from ...controllers.design import Design
from ...params import VehicleParams, thesis_defaults
from ...setup import Setup
from ...studies import benchmark as study

__all__ = ["BenchmarkInputError", "VEHICLE_FIELDS", "read_vehicle", "load_controller"]

#: The names a vehicle file may set (the fields of VehicleParams, in order).
VEHICLE_FIELDS = tuple(f.name for f in dataclasses.fields(VehicleParams))
_AUTO_NAME = re.compile(r"sys\[\d+\]")
_counter = itertools.count()


class BenchmarkInputError(ValueError):
    """A vehicle or controller file the benchmark refuses; the message names
    the file (and the line where one is to blame)."""


def _where(path: Path, line: int | None) -> str:
    return f"{path}, line {line}" if line else f"{path}"


def _key_line(text: str, key: str) -> int | None:
    """Line (1-based) where ``key`` is assigned in TOML ``text``."""
    pattern = re.compile(rf"^\s*([\"']?){re.escape(key)}\1\s*=", re.M)
    m = pattern.search(text)
    return text.count("\n", 0, m.start()) + 1 if m else None


def _unit(name: str) -> str:
    f = next(f for f in dataclasses.fields(VehicleParams) if f.name == name)
    return f.metadata.get("unit", "")


def read_vehicle(path) -> VehicleParams:
    """The vehicle of a TOML file (module doc): the thesis's
    :class:`~railvib.params.VehicleParams` with the file's fields.

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    VehicleParams

    Raises
    ------
    BenchmarkInputError
        A missing or unreadable file, invalid TOML, an unknown name (with
        the nearest valid names), a value that is not a number, or a value
        the vehicle refuses (its message, naming the field).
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
        if key not in VEHICLE_FIELDS:
            near = difflib.get_close_matches(key, VEHICLE_FIELDS, 3)
            hint = (f"did you mean {', '.join(near)}?" if near else
                    f"the fields are {', '.join(VEHICLE_FIELDS)}")
            raise BenchmarkInputError(
                f"{_where(path, line)}: unknown vehicle field {key!r} ({hint}; the names are "
                "those of railvib.params.VehicleParams)")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            kind = "a table" if isinstance(value, dict) else type(value).__name__
            raise BenchmarkInputError(
                f"{_where(path, line)}: {key} must be a number ({_unit(key)}, SI), "
                f"got {kind} {value!r}")
    try:
        return dataclasses.replace(thesis_defaults(), **data)
    except ValueError as exc:
        named = [k for k in data if re.match(rf"\W*{re.escape(k)}\b", str(exc))]
        line = _key_line(text, named[0]) if named else None
        raise BenchmarkInputError(f"{_where(path, line)}: {exc}") from None


def _line_in(tb, path: Path) -> int | None:
    """Line of the innermost frame of traceback ``tb`` that is in ``path``."""
    lines = [f.lineno for f in traceback.extract_tb(tb) if Path(f.filename) == path]
    return lines[-1] if lines else None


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
    path : str or Path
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
    try:
        spec.loader.exec_module(module)
    except SyntaxError as exc:
        raise BenchmarkInputError(f"{_where(path, exc.lineno)}: syntax error: {exc.msg}") \
            from None
    except (Exception, SystemExit) as exc:
        raise BenchmarkInputError(
            f"{_where(path, _line_in(exc.__traceback__, path))}: the file raised "
            f"{type(exc).__name__}: {exc} while loading") from None
    fn = getattr(module, "controller", None)
    if not callable(fn):
        raise BenchmarkInputError(f"{path}: the file defines no function controller(setup)")
    try:
        if hasattr(fn, "__code__"):
            result, line = _call_and_find_return(fn, setup)
        else:
            result, line = fn(setup), None
    except (Exception, SystemExit) as exc:
        raise BenchmarkInputError(
            f"{_where(path, _line_in(exc.__traceback__, path))}: controller(setup) raised "
            f"{type(exc).__name__}: {exc}") from None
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
        raise BenchmarkInputError(f"{where}: the controller {result.name!r} of {shown} "
                                  + "; ".join(problems))
    return result
