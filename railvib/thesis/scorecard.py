r"""Reproduction scorecard: every printed number railvib can compute, judged.

``python -m railvib scorecard`` prints the table; ``--json`` emits a list of
objects (strict JSON: ``null``, never ``NaN``) with the fields of
:func:`entries`.

One class per entry
-------------------
Every entry has exactly one ``class``, so the classes add up to the number
of entries:

* ``fitted``: used to choose a calibrated constant
  (:data:`railvib.thesis.calibrations.FITTED`);
* ``erratum``: the thesis provably contradicts itself here: an impossible
  printed value (the entry names the record), or two different printed
  values of one quantity (every printing of it);
* ``reprint``: a later printing of a number printed before (``duplicate_of``),
  or a number the model computes identically to an earlier prediction
  (``identical_to``: the two model values differ by less than
  :data:`IDENTICAL_SHARE` of the strict allowance, e.g. a deflection that the
  structural-damping loop K_1 leaves unchanged);
* ``echo``: restates model inputs (``echo_of``;
  :attr:`railvib.thesis.printed.Published.echo`);
* ``derived``: chapter 9's percentages, computed by the thesis from other
  tables;
* ``prediction``: everything else, the entries the headline counts.

How a status is earned
----------------------
``fitted`` and ``erratum`` entries have that status; every other entry is
``ok`` or ``miss``: within or outside its ``allowed`` deviation, which is the
strict rule (2 % of the printed value or one unit of its last printed digit,
whichever is larger) plus the propagated uncertainty of the calibrated
constants the entry depends on,

.. math::

    \text{allowed}_e = \text{strict}_e
        + |v_e| \sum_i |\varepsilon_{e,i}|\, u_i, \qquad
    u_i = \frac{\tfrac12 10^{-d_{F_i}} / |t_{F_i}|}{|\varepsilon_{F_i, i}|},

where :math:`\varepsilon_{e,i}` is the elasticity of entry e to constant i
(found by perturbation, :func:`dependencies`, stored in ``dependencies.json``),
and :math:`u_i` the relative uncertainty of constant i implied by the printed
precision of the entry :math:`F_i` it was fitted to (half a unit of its last
digit :math:`d_{F_i}`, relative to its printed value :math:`t_{F_i}`, divided
by that entry's elasticity to the constant). Chapter 9's derived percentages
are judged by the strict rule alone. ``allowance`` shows the parts.

Readings
--------
``readings`` lists the reading records an entry is computed with: its own
and those its calibrated constants were fitted under
(:data:`railvib.thesis.calibrations.FITTED_UNDER`). ``chosen_readings`` are
those whose basis is *chosen* (picked because they reproduce the entries,
:mod:`railvib.thesis.errata`), and ``rests_on`` those of them under some other
candidate of which the entry would fall outside its tolerance (recomputed,
:mod:`railvib.thesis.counterfactual`; ``counterfactual`` holds the values).
An ``ok`` prediction that rests on a chosen reading is counted apart in the
headline. ``hypotheses`` names unproven explanations of a miss; they never
change a status.

Causes
------
Every entry that misses has a ``cause`` (:mod:`railvib.thesis.causes`):
``unprinted`` (an input the thesis does not print), ``lead`` (a hypothesis
that reproduces it) or ``unexplained``; a miss without one is an error.
"""

from __future__ import annotations

import copy
import json
from functools import lru_cache
from pathlib import Path

from ..params import VehicleParams, thesis_defaults
from . import calibrations, causes, errata, rows as scorecard_rows
from .evaluate import evaluate
from .printed import Published, ch4, ch5, ch6, ch7, ch8, ch9

__all__ = ["PRINTED", "CLASSES", "published", "reproduce", "dependencies", "entries",
           "headline", "format_table", "format_headline", "strict_allowance",
           "constant_uncertainties", "allowance", "allowed_deviation", "DEPENDENCIES_FILE", "PERTURBATION",
           "THRESHOLD", "IDENTICAL_SHARE", "SOLVER_LIMITED", "SOLVER_NOISE"]

#: The printed entries of each chapter (:mod:`railvib.thesis.printed`), in
#: thesis order; :func:`railvib.thesis.evaluate.evaluate` computes each.
PRINTED = [ch4.PUBLISHED, ch5.PUBLISHED, ch6.PUBLISHED, ch7.PUBLISHED, ch8.PUBLISHED,
           ch9.PUBLISHED]

DEPENDENCIES_FILE = Path(__file__).with_name("dependencies.json")
#: Relative size of the perturbation of each constant.
PERTURBATION = 0.01
#: Relative change of an entry above which it depends on the constant.
THRESHOLD = 1e-4
#: Two model values closer than this share of the strict allowance are one
#: prediction (the later entry is a ``reprint`` with ``identical_to``).
IDENTICAL_SHARE = 1e-3
#: Entries whose value comes out of an LMI solved to the convex solver's
#: stopping tolerance (Table 8.4's fixed MPC gain, and chapter 9's MPC row
#: built on it): any change of the inputs, even at round-off level, moves the
#: solver's stopping point and with it these values (tests/test_roundoff.py
#: bounds how far); their elasticities carry that noise divided by
#: :data:`PERTURBATION`. Key prefixes.
SOLVER_LIMITED = ("Table 8.4 |", "Table 9.1 | MPC |")
#: Relative change below which a solver-limited entry is not counted as
#: depending on a constant: the LMI's stopping point also moves with the BLAS
#: thread count and the CPU (the reduction order), by more than
#: :data:`THRESHOLD`, so their dependencies are read with this coarser floor.
SOLVER_NOISE = 5e-4
#: The classes of :func:`entries`, each entry in exactly one.
CLASSES = scorecard_rows.CLASSES


def published(chapters=None) -> list[Published]:
    """Every printed entry, in thesis order (optionally of some chapters)."""
    out = [e for pub in PRINTED for e in pub]
    keys = [e.key for e in out]
    if len(set(keys)) != len(keys):
        raise RuntimeError("scorecard keys are not unique")
    return [e for e in out if chapters is None or e.chapter in chapters]


def reproduce(p: VehicleParams, cal, entries_=None) -> dict:
    """``{key: reproduced value}`` of the printed entries (all by default)."""
    values = {}
    for e in published() if entries_ is None else entries_:
        values[e.key] = evaluate(e.quantity, p, cal)
    return values


def dependencies(p: VehicleParams | None = None, cal=None, progress: bool = False) -> dict:
    """``{key: {constant: elasticity}}``: the calibrated constants each entry
    depends on and its elasticity to each.

    Each constant of :data:`railvib.thesis.calibrations.CONSTANTS` is
    multiplied by ``1 + PERTURBATION`` (the others held) and every entry
    recomputed; an entry depends on the constant if its relative change
    exceeds :data:`THRESHOLD` (:data:`SOLVER_NOISE` for the entries of
    :data:`SOLVER_LIMITED`), and its elasticity is that change divided by
    ``PERTURBATION`` (an entry printed as zero: the absolute change).
    """
    p = thesis_defaults() if p is None else p
    cal = calibrations.thesis() if cal is None else cal
    base = reproduce(p, cal)
    deps = {k: {} for k in base}
    names = calibrations.CONSTANTS
    if progress:
        from tqdm.auto import tqdm
        names = tqdm(names, desc="perturbing calibrated constants")
    for name in names:
        moved = reproduce(p, calibrations.perturbed(cal, name, 1 + PERTURBATION))
        for k, v in base.items():
            scale = abs(v) if v != 0 else 1.0
            floor = SOLVER_NOISE if k.startswith(SOLVER_LIMITED) else THRESHOLD
            if abs(moved[k] - v) > floor * scale:
                deps[k][name] = round((moved[k] - v) / scale / PERTURBATION, 6)
    return deps


def stored_dependencies() -> dict:
    """The elasticities stored in :data:`DEPENDENCIES_FILE`, ``{key: {constant: elasticity}}``."""
    if not DEPENDENCIES_FILE.exists():
        raise FileNotFoundError(f"{DEPENDENCIES_FILE} is missing: run "
                                "'python -m railvib scorecard --update-dependencies'")
    stored = json.loads(DEPENDENCIES_FILE.read_text())
    if any(not isinstance(v, dict) for v in stored.values()):
        raise ValueError(f"{DEPENDENCIES_FILE} holds lists, not elasticities: run "
                         "'python -m railvib scorecard --update-dependencies'")
    return stored


def write_dependencies(deps: dict) -> None:
    DEPENDENCIES_FILE.write_text(json.dumps(deps, indent=1, ensure_ascii=False,
                                            sort_keys=True) + "\n")


def strict_allowance(entry: Published) -> float:
    """The strict rule: 2 % of the printed value or one unit of its last
    printed digit, whichever is larger."""
    return max(0.02 * abs(entry.thesis), 10.0 ** (-entry.decimals))


def constant_uncertainties(elasticities: dict) -> dict:
    """``{constant: u}``: the relative uncertainty of each calibrated constant
    implied by the printed precision of the entry it was fitted to (half a
    unit of its last digit over its value, divided by its elasticity to the
    constant; module doc)."""
    by_key = {e.key: e for e in published()}
    out = {}
    for name, key in calibrations.FITTED.items():
        e, eps = by_key[key], elasticities.get(key, {}).get(name)
        if not eps:
            raise RuntimeError(f"{key} does not depend on {name}, the constant fitted to it")
        out[name] = 0.5 * 10.0 ** (-e.decimals) / abs(e.thesis) / abs(eps)
    return out


def allowance(entry: Published, value: float, elasticities: dict, uncertainties: dict) -> dict:
    """``{"strict": s, "propagated": {constant: part}, "total": s + sum}`` for
    one entry (module doc); derived entries get the strict rule alone."""
    strict = strict_allowance(entry)
    parts = {} if entry.derived else {
        name: abs(value) * abs(eps) * uncertainties[name] for name, eps in elasticities.items()}
    return {"strict": strict, "propagated": parts, "total": strict + sum(parts.values())}


def _kind_notes(entry, kind):
    return [n for n in entry.notes if errata.get(n).kind == kind]


def _groups(entries_):
    groups = {}
    for e in entries_:
        groups.setdefault(e.quantity, []).append(e)
    return groups


def allowed_deviation(entry: Published, value: float | None = None) -> float:
    """The allowed deviation of ``entry`` at ``value`` (its printed value when
    None): the strict rule plus the propagated part from the stored
    elasticities (:func:`allowance`)."""
    deps = stored_dependencies()
    value = entry.thesis if value is None else float(value)
    return allowance(entry, value, deps.get(entry.key, {}),
                     constant_uncertainties(deps))["total"]


def _readings(entry, constants) -> list[str]:
    """The entry's own reading records, then those its constants were fitted under."""
    own = _kind_notes(entry, "reading")
    return own + [r for r in calibrations.fitted_under(constants) if r not in own]


def _rests_on(entry, chosen, deps, uncertainties, counter) -> list[str]:
    """The chosen readings under some other candidate of which the entry is
    outside its tolerance (a reading without a computed value for it counts)."""
    out = []
    for rid in chosen:
        alternatives = counter.get(rid, {})
        vals = [alt.get(entry.key) for alt in alternatives.values()]
        if not alternatives or any(v is None for v in vals) or any(
                abs(v - entry.thesis) > allowance(entry, v, deps, uncertainties)["total"]
                for v in vals):
            out.append(rid)
    return out


def _rows(p, cal, deps, counter=None) -> list[dict]:
    allp = published()
    values = reproduce(p, cal)
    uncertainties = constant_uncertainties(deps)
    counter = {} if counter is None else counter
    fitted = set(calibrations.FITTED.values())
    canonical, contradiction = {}, {}
    for quantity, group in _groups(allp).items():
        canonical[quantity] = group[0].key
        printed = {e.thesis for e in group}
        if len(printed) > 1:
            ids = sorted({n for e in group for n in _kind_notes(e, "erratum")})
            if not ids:
                raise RuntimeError(f"{[e.key for e in group]} print different values of one "
                                   "quantity but name no erratum record")
            contradiction[quantity] = ids[0]
    rows, predictions = [], []       # predictions so far: (entry, value), thesis order
    for e in allp:
        value = values[e.key]
        elasticities = dict(deps.get(e.key, {}))
        allow = allowance(e, value, elasticities, uncertainties)
        deviation = value - e.thesis
        errs = _kind_notes(e, "erratum")
        dup = canonical[e.quantity] if canonical[e.quantity] != e.key else None
        identical = None
        if e.key in fitted:
            status = klass = "fitted"
        elif e.erratum is not None or e.quantity in contradiction:
            status = klass = "erratum"
            errs = sorted(set(errs) | {e.erratum or contradiction[e.quantity]})
        else:
            status = "ok" if abs(deviation) <= allow["total"] else "miss"
            if dup is None and not e.derived and e.echo is None:
                identical = next((f.key for f, w in predictions if f.unit == e.unit
                                  and f.quantity[-1] == e.quantity[-1]    # same signal or part
                                  and abs(w - value) <= IDENTICAL_SHARE * min(
                                      strict_allowance(f), strict_allowance(e))), None)
            klass = ("reprint" if dup or identical else "echo" if e.echo
                     else "derived" if e.derived else "prediction")
            if klass == "prediction":
                predictions.append((e, value))
        readings = _readings(e, elasticities)
        chosen = [n for n in readings if errata.get(n).basis == "chosen"]
        rests = (_rests_on(e, chosen, elasticities, uncertainties, counter)
                 if status == "ok" else [])
        bases = {rid: errata.get(rid).basis + (f" (proof {errata.get(rid).proof})"
                                               if errata.get(rid).proof else "")
                 for rid in readings}
        rows.append({
            "key": e.key, "chapter": e.chapter, "table": e.table, "row": e.row,
            "column": e.column, "thesis": e.thesis, "reproduced": value, "unit": e.unit,
            "deviation": deviation,
            "relative": deviation / e.thesis if e.thesis else None,
            "allowed": allow["total"],
            "allowance": {"strict": allow["strict"], "propagated": allow["propagated"]},
            "beyond_strict": status == "ok" and abs(deviation) > allow["strict"],
            "tolerance": "propagated" if allow["propagated"] else "strict",
            "depends_on": sorted(elasticities), "elasticities": elasticities,
            "status": status, "class": klass,
            "readings": readings, "reading_bases": bases, "chosen_readings": chosen,
            "rests_on": rests,
            "counterfactual": {rid: {c: alt.get(e.key) for c, alt in counter.get(rid, {}).items()}
                               for rid in chosen},
            "hypotheses": _kind_notes(e, "hypothesis"),
            "errata": errs, "duplicate_of": dup, "identical_to": identical,
            "echo_of": e.echo, "derived": e.derived,
            "counted": klass == "prediction",
        })
    causes.attach(rows, causes.outputs_of(allp))
    return rows


@lru_cache(maxsize=None)
def _thesis_rows() -> tuple:
    """The rows at the thesis's conditions; cached on disk (:mod:`railvib.thesis.cache`)."""
    from . import cache, counterfactual

    stored = cache.load("scorecard-rows")
    if isinstance(stored, list) and len(stored) == len(published()):
        return tuple(stored)
    deps = stored_dependencies()
    rows = _rows(thesis_defaults(), calibrations.thesis(), deps,
                 counterfactual.stored_values(published(), deps))
    cache.store("scorecard-rows", rows)
    return tuple(rows)


def entries(chapters=None, status=None) -> list[dict]:
    """Scorecard rows at the thesis's conditions (a fresh copy of each).

    Parameters
    ----------
    chapters : sequence of int, optional
        Only these thesis chapters.
    status : sequence of str, optional
        Only these statuses (``ok``, ``miss``, ``erratum``, ``fitted``).

    Returns
    -------
    list of dict
        Keys ``key, chapter, table, row, column, thesis, reproduced, unit,
        deviation, relative, allowed, allowance`` (``{"strict": s,
        "propagated": {constant: part}}``), ``beyond_strict, tolerance,
        depends_on, elasticities, status, class, readings, reading_bases
        (``{reading: "forced" | "forced (proof NAME)" | "chosen"}``),
        chosen_readings, rests_on, counterfactual, hypotheses, errata, duplicate_of,
        identical_to, echo_of, derived, counted, cause`` (module doc;
        ``cause`` is None unless the entry misses). ``relative`` is None for
        a printed zero.
    """
    return scorecard_rows.select(copy.deepcopy(list(_thesis_rows())), chapters, status)


def headline(rows: list[dict] | None = None) -> dict:
    """Counts behind the book's one headline (:func:`railvib.thesis.rows.headline`);
    all entries when ``rows`` is None."""
    return scorecard_rows.headline(entries() if rows is None else rows)


def format_headline(h: dict | None = None) -> str:
    """The headline sentence (of all entries when ``h`` is None)."""
    return scorecard_rows.format_headline(headline() if h is None else h)


format_table = scorecard_rows.format_table
