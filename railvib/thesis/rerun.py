"""Your run beside the thesis's conditions: the contract of every chapter's rerun.

A chapter notebook starts with a cell tagged ``parameters`` (papermill's
convention, so ``python3 dev.py run 6 -p speed_kmh 250`` can replace it).
The same names mean the same thing in every chapter:

=====================  =======================================================
``speed_kmh``          running speed (km/h)
``track_roughness``    vertical track roughness Omega_v of (3.1)-(3.2) (m)
``n_modes``            bending modes kept in the flexible body
``seed``               seed of every random draw (track records, Monte Carlo)
=====================  =======================================================

and each chapter adds its own controller weights and gains under names that
say what they are. Every chapter's thesis module (``railvib.thesis.chN``)
has a function ``your_run(*, <the parameters cell's names>)`` with the same
defaults, returning a :class:`pandas.DataFrame` of the chapter's main numbers
at those values. The thesis comparison tables (the scorecard) are always
computed at the thesis's conditions; ``your_run`` is what changes when the
reader changes a knob, and :func:`beside` puts the two next to each other.
``tests/test_rerun.py`` checks, for every chapter, that the parameters cell
and ``your_run`` agree and that each knob moves at least one number.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from typing import Callable

import pandas as pd

from railvib.params import Range, VehicleParams, physical_range, thesis_defaults
from railvib.signals import display_unit

__all__ = ["THESIS_SPEED_KMH", "THESIS_ROUGHNESS", "CHAPTERS", "KNOBS", "Knob", "check_knobs",
           "display_value", "operating_point", "knob_defaults", "unit_label", "changed", "beside",
           "caption", "banner"]

#: The thesis's running speed in km/h (the default of every ``speed_kmh``).
THESIS_SPEED_KMH = round(thesis_defaults().speed * 3.6, 9)
#: The thesis's track roughness Omega_v (m) (the default of every ``track_roughness``).
THESIS_ROUGHNESS = thesis_defaults().track_roughness


def operating_point(speed_kmh: float = THESIS_SPEED_KMH,
                    track_roughness: float = THESIS_ROUGHNESS, **fields) -> VehicleParams:
    """The thesis's vehicle at another speed (km/h) and roughness (m).

    Further :class:`~railvib.params.VehicleParams` fields can be given by
    name (``first_bending_frequency=9.0``); the constructor checks them all.
    """
    return dataclasses.replace(thesis_defaults(), speed=speed_kmh / 3.6,
                               track_roughness=track_roughness, **fields)


#: Notebook (stem) -> the thesis module holding its ``your_run``.
CHAPTERS = {
    "ch3_assessment": "railvib.thesis.ch3",
    "ch4_model": "railvib.thesis.ch4",
    "ch5_actuators": "railvib.thesis.ch5",
    "ch6_active_suspension": "railvib.thesis.ch6",
    "ch7_decentralized": "railvib.thesis.ch7",
    "ch8_centralized": "railvib.thesis.ch8",
    "ch9_conclusions": "railvib.thesis.ch9",
    "ch10_beyond": "railvib.thesis.beyond",
}


@dataclasses.dataclass(frozen=True)
class Knob:
    """What a parameters-cell name means: its unit (as the reader types it),
    the physical range a value must lie in and why, checked before a
    chapter runs.

    ``check(value)`` returns None for a good value and otherwise the reason,
    phrased in the knob's own unit (``"is outside 10-500 km/h (the speeds
    the model is meant for)"``). ``range`` is that range in the knob's unit
    (None for a choice among names, such as a backend)."""

    unit: str
    check: Callable[[object], str | None]
    range: Range | None = None


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _ranged(unit: str, low: float, high: float, reason: str, *, integer: bool = False,
            low_open: bool = False) -> Knob:
    """A knob whose values are the numbers (or integers) of one range."""
    r = Range(low, high, reason, low_open)
    what = "an integer" if integer else f"a finite number{' of ' + unit if unit else ''}"

    def check(v):
        if not _number(v) or (integer and not isinstance(v, int)):
            return f"must be {what} ({r.describe(unit)}: {reason})"
        return None if r.contains(v) else f"{r.refusal(unit)} ({reason})"
    return Knob(unit, check, r)


def _weight(unit: str = "") -> Knob:
    return _ranged(unit, 0.0, math.inf, "a weight or gain of the design: positive and finite",
                   low_open=True)


def _vehicle_field(field: str, unit: str, per_si: float = 1.0, reason: str | None = None) -> Knob:
    """A knob that is a :class:`~railvib.params.VehicleParams` field times
    ``per_si`` (km/h per m/s): the field's physical range
    (:func:`railvib.params.physical_range`) in the knob's unit, then the
    vehicle's own validation."""
    si = physical_range(field)
    reason = reason or si.reason
    r = Range(si.low * per_si, si.high * per_si, reason, si.low_open)

    def check(v):
        if not _number(v):
            return f"must be a finite number of {unit}" if unit else "must be a finite number"
        if not si.contains(v / per_si):      # compared in SI, as the chapter converts it
            return f"{si.refusal(unit, per_si)} ({reason})"
        try:
            dataclasses.replace(thesis_defaults(), **{field: v / per_si})
        except ValueError as exc:
            reason_ = str(exc).split(", got")[0]
            reason_ = reason_[len(field):].strip() if reason_.startswith(field) else reason_
            return f"{reason_} ({unit})" if unit else reason_
        return None
    return Knob(unit, check, r)


def _backend(v):
    from railvib.robustness import BACKENDS
    return None if v in BACKENDS else f"must be one of {', '.join(BACKENDS)}"


_BODY = thesis_defaults().body_length

#: Every name a parameters cell may hold, with its unit and physical range
#: (one declaration; ``tests/test_rerun.py`` checks that every chapter's
#: knobs are here). A value within its range can still make a loop unstable;
#: the chapter then stops at the cell that needs a stable one and says so.
KNOBS: dict[str, Knob] = {
    "speed_kmh": _vehicle_field("speed", "km/h", 3.6, "the speeds the model is meant for"),
    "track_roughness": _vehicle_field("track_roughness", "m"),
    "n_modes": _ranged("", 1, 20, "bending modes kept in the body: the 20th is above 1 kHz on "
                       "the thesis's body, far beyond the ride, and the chapters' time budgets "
                       "are set for small models", integer=True),
    "seed": _ranged("", 0, 2 ** 32 - 1, "a 32-bit seed of numpy's random generators",
                    integer=True),
    "record_length": _ranged("s", 10.0, 10_000.0, "long enough for a steady RMS, short enough "
                             "for the record to be held in memory at its 2 ms step"),
    "first_bending_frequency": _vehicle_field("first_bending_frequency", "Hz"),
    "bending_damping": _vehicle_field("bending_damping", ""),
    "force_demand_kN": _ranged("kN", 0.0, 10.0, "the force of one suspension actuator (the "
                               "thesis's limit is 4 kN)", low_open=True),
    "demand_frequency": _ranged("Hz", 0.0, 100.0, "a demand within and just above the ride "
                                "band", low_open=True),
    "disturbance_velocity": _ranged("m/s", 0.0, 2.0, "a suspension's extension velocity on "
                                    "track", low_open=True),
    "element_length": _ranged("m", 0.0, 5.0, "a piezo element bonded to the body, much shorter "
                              "than the body (the thesis's stack is 0.194 m)", low_open=True),
    "fixed_sensor": _ranged("m", 0.0, _BODY, "a position on the body, from its front end"),
    "search_step": _ranged("m", 0.025, 2.0, "the grid of the placement search: its three-element "
                           "search grows with the cube of the number of positions, and a "
                           "finer grid does not fit the chapter's time budget"),
    "skyhook_cb": _ranged("N s/m", 0.0, 1e6, "a skyhook damping per actuator (the thesis's "
                          "1.2e5 N s/m already asks for most of the actuators' 4 kN)",
                          low_open=True),
    "skyhook_c1": _ranged("", 0.0, 20.0, "the pitch-to-bounce ratio (the thesis tries 2 and 4)",
                          low_open=True),
    "lqg_q1": _weight("(s^2/m)^2"),
    "lqg_q2": _weight("1/m^2"),
    "lag_corner": _ranged("rad/s", 1.0, 1e5, "the corner of a suspension actuator's lag, from a "
                          "very slow actuator to an almost ideal one"),
    "figure_configuration": _ranged("", 1, 4, "the thesis's four piezo configurations",
                                    integer=True),
    "voltage_limit": _ranged("V", 10.0, 10_000.0, "the voltage range of a piezo stack (the "
                             "thesis's is 1000 V)"),
    "k_u1": _weight(),
    "k_u2": _weight(),
    "hinf_level_factor": _ranged("", 0.0, 50.0, "the H-infinity levels' excess over the "
                                 "optimal one, as a multiple of Table 8.3's calibrated excess: "
                                 "positive (a level above the optimum), and small enough for "
                                 "the design to stay an H-infinity one", low_open=True),
    "mpc_gamma2": _weight(),
    "n_draws": _ranged("", 1, 2000, "Monte Carlo vehicles per controller; the chapter's time "
                       "budget is set for the default", integer=True),
    "backend": Knob("", _backend),
    "bandwidth_factor": _ranged("", 1.0, 10.0, "the spread factor of the actuator corner (1: "
                                "the nominal corner)"),
}


def display_value(value) -> str:
    """A knob value as the reader would type it: floats by ``%.12g``
    (``1 / 0.10 ** 2`` shows as 100, not 99.99999999999999)."""
    if isinstance(value, float):
        text = f"{value:.12g}"
        return text if any(c in text for c in ".e") or not math.isfinite(value) else text + ".0"
    if isinstance(value, (list, tuple)):
        inner = ", ".join(display_value(v) for v in value)
        return f"[{inner}]" if isinstance(value, list) else f"({inner})"
    return repr(value)


def check_knobs(values: dict) -> None:
    """Check parameters-cell values by their knobs' rules before anything runs.

    Raises
    ------
    ValueError
        Naming every bad knob, its value as given and the reason in its unit
        (``speed_kmh = -5.0 must be a positive finite number of km/h``).
    KeyError
        For a name no chapter declares.
    """
    unknown = sorted(set(values) - set(KNOBS))
    if unknown:
        raise KeyError(f"no knob named {', '.join(unknown)}")
    bad = []
    for name, value in values.items():
        reason = KNOBS[name].check(value)
        if reason:
            bad.append(f"{name} = {display_value(value)} {reason}")
    if bad:
        raise ValueError("; ".join(bad))


def knob_defaults(your_run: Callable) -> dict:
    """``{name: default}`` of a chapter's ``your_run`` (keyword-only arguments)."""
    out = {}
    for name, par in inspect.signature(your_run).parameters.items():
        if par.kind is not inspect.Parameter.KEYWORD_ONLY or par.default is inspect.Parameter.empty:
            raise TypeError(f"{your_run.__qualname__}: argument {name!r} must be keyword-only "
                            "with a default (the parameters cell's value)")
        out[name] = par.default
    return out


def _same(a, b) -> bool:
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)
    return a == b


def changed(your_run: Callable, knobs: dict) -> dict:
    """``{name: (thesis default, your value)}`` for the knobs that differ.

    Raises
    ------
    TypeError
        For a knob ``your_run`` does not take.
    """
    defaults = knob_defaults(your_run)
    unknown = sorted(set(knobs) - set(defaults))
    if unknown:
        raise TypeError(f"{your_run.__qualname__} has no parameter(s) {', '.join(unknown)}; "
                        f"it takes: {', '.join(defaults)}")
    return {k: (defaults[k], v) for k, v in knobs.items() if not _same(defaults[k], v)}


def unit_label(column: str) -> str:
    """``acc_C`` -> ``acc_C (%g)``: the display unit of a railvib output name."""
    unit = display_unit(column) if isinstance(column, str) else None
    if unit is None or "(" in column:
        return column
    return f"{column} ({unit})"


def beside(your_run: Callable, knobs: dict, decimals: int | None = 3) -> pd.DataFrame:
    """The chapter's numbers in your run, beside those at the thesis's conditions.

    Parameters
    ----------
    your_run : callable
        A chapter's ``your_run`` function.
    knobs : dict
        The parameters cell's values, ``{name: value}``.
    decimals : int or None
        Rounding of the displayed frame.

    Returns
    -------
    pandas.DataFrame
        ``your_run()`` (the thesis's conditions) when no knob differs from
        its default; otherwise each of its columns twice, a second column
        level saying "thesis conditions" or "your run". Output names carry
        their display unit (``acc_C (%g)``).
    """
    base = your_run().rename(columns=unit_label)
    if changed(your_run, knobs):
        yours = your_run(**knobs).rename(columns=unit_label)
        out = pd.concat({"thesis conditions": base, "your run": yours}, axis=1).swaplevel(0, 1, axis=1)
        out = out[[c for col in base.columns for c in ((col, "thesis conditions"), (col, "your run"))]]
    else:
        out = base
    return out if decimals is None else out.round(decimals)


def caption(your_run: Callable, values: dict, *names: str) -> str:
    """Where a result was computed: the knobs ``names`` at ``values``.

    Parameters
    ----------
    your_run : callable
        The chapter's ``your_run`` (its defaults are the thesis's conditions).
    values : dict
        Knob values (the parameters cell's, or the defaults).
    *names : str
        The knobs the result depends on; none for a result no knob changes.

    Returns
    -------
    str
        For example ``"at 198 km/h, Ω_v = 2.5e-07 m (the thesis's conditions)"``
        or ``"at 300 km/h, Ω_v = 2.5e-07 m (your run; thesis: 198 km/h)"``.
    """
    def show(n, v):
        if n == "speed_kmh":
            return f"{v:g} km/h"
        if n == "track_roughness":
            return f"Ω_v = {v:.2g} m"
        return f"{n} = {display_value(v)} {KNOBS[n].unit}".rstrip()
    if not names:
        return "at the thesis's conditions (no knob of this page changes it)"
    diff = changed(your_run, {n: values[n] for n in names})
    note = ("your run; thesis: " + ", ".join(show(n, d) for n, (d, _) in diff.items())
            if diff else "the thesis's conditions")
    return "at " + ", ".join(show(n, values[n]) for n in names) + f" ({note})"


def banner(your_run: Callable, knobs: dict) -> str:
    """One Markdown sentence: which knobs differ from the thesis's conditions.

    Display it with ``IPython.display.Markdown``.
    """
    diff = changed(your_run, knobs)
    if not diff:
        return ("**Your run is at the thesis's conditions** (the parameters cell holds its "
                "defaults); the comparisons with the thesis below are computed there too.")
    items = ", ".join(f"`{k}` = {display_value(v)} (thesis: {display_value(d)})"
                      for k, (d, v) in diff.items())
    return (f"**Your run differs from the thesis's conditions** in {items}. The tables that "
            "compare with the thesis (and the scorecard) stay at the thesis's conditions; "
            "the 'your run' columns show what your values change.")
