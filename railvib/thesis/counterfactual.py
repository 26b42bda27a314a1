"""Every chosen reading, undone: the entries recomputed under its other candidates.

A prediction *rests on* a chosen reading (:mod:`railvib.thesis.errata`) only
if it would fall outside its tolerance under some other candidate of that
reading. :func:`values` recomputes, for each chosen reading, every entry it
concerns under each of its candidates: those that list the reading and those
that depend on a calibrated constant fitted under it
(:data:`railvib.thesis.calibrations.FITTED_UNDER`), with the constants
refitted under the candidate. The scorecard (:mod:`railvib.thesis.scorecard`)
judges each value with the entry's own allowance.

Candidates (the first of each record's ``candidates`` is the book's):

* E5.2, how Table 5.1's norms are computed: the gain product and centre
  spacing, then the lever arm, the K_1 weights and Table 8.3's levels, are
  refitted with each method of
  :func:`railvib.actuators.placement.configuration_norms`
  (``calibrations.fit(p, table_method=...)``); a candidate under which a fit
  has no solution is reported as such (``None`` values).
* E6.4, the corner of the real actuator's lag: Tables 6.4-6.5's real-actuator
  entries recomputed with the corner of each candidate
  (``railvib.thesis.ch6.LAG_CORNER_CANDIDATES``).

Cached on disk with the scorecard (:mod:`railvib.thesis.cache`).
"""

from __future__ import annotations

from ..params import VehicleParams, thesis_defaults
from . import calibrations, ch6, errata
from .evaluate import evaluate
from .printed import Quantity

__all__ = ["CHOSEN", "concerned", "values", "stored_values"]


def _chosen_ids() -> tuple:
    return tuple(r.id for r in errata.by_kind("reading") if r.basis == "chosen")


#: The chosen readings, each with its candidates (the book's first).
CHOSEN = {rid: errata.get(rid).candidates for rid in _chosen_ids()}

#: E6.4's candidate labels -> keys of ``railvib.thesis.ch6.LAG_CORNER_CANDIDATES``
#: (in that dict's order: the printed Hz, the number as rad/s, the bore pole).
_E64_KEYS = dict(zip(("230 Hz", "230 rad/s", "bore pole"), ch6.LAG_CORNER_CANDIDATES))


def concerned(entries, deps: dict, reading: str) -> list:
    """The entries a reading concerns: those listing it, and those depending
    on a constant fitted under it."""
    out = []
    for e in entries:
        constants = deps.get(e.key, {})
        if reading in e.notes or reading in calibrations.fitted_under(constants):
            out.append(e)
    return out


def _e52(p, entries):
    out = {}
    for method in CHOSEN["E5.2"][1:]:
        try:
            cal = calibrations.fit(p, table_method=method)
        except ValueError:
            out[method] = {e.key: None for e in entries}
            continue
        out[method] = {e.key: evaluate(e.quantity, p, cal) for e in entries}
    return out


def _e64(p, entries):
    out = {}
    for label in CHOSEN["E6.4"][1:]:
        corner = ch6.LAG_CORNER_CANDIDATES[_E64_KEYS[label]].corner
        vals = {}
        for e in entries:
            q = e.quantity
            if q.kind != "ch6_rms" or not (isinstance(q.actuator, tuple) and q.actuator[0] == "lag"):
                raise RuntimeError(f"{e.key} lists E6.4 but is not a lag-actuator entry")
            vals[e.key] = evaluate(Quantity(q.kind, q.controller, q.plant_flexible,
                                            ("lag", corner), q.output), p)
        out[label] = vals
    return out


_COMPUTE = {"E5.2": _e52, "E6.4": _e64}


def values(entries, deps: dict, p: VehicleParams | None = None,
           progress: bool = False) -> dict:
    """``{reading: {candidate: {key: value or None}}}`` for every chosen reading
    and each of its candidates but the book's (tables' units).

    Parameters
    ----------
    entries : list of Published
        The printed entries (:func:`railvib.thesis.scorecard.published`).
    deps : dict
        ``{key: {constant: elasticity}}``: the scorecard's stored dependencies.
    p : VehicleParams, optional
        The thesis's by default.
    progress : bool
        Show a progress bar over the readings.
    """
    p = thesis_defaults() if p is None else p
    missing = set(CHOSEN) - set(_COMPUTE)
    if missing:
        raise RuntimeError(f"chosen readings without a counterfactual: {sorted(missing)}")
    readings = list(CHOSEN)
    if progress:
        from tqdm.auto import tqdm
        readings = tqdm(readings, desc="counterfactual readings")
    return {rid: _COMPUTE[rid](p, concerned(entries, deps, rid)) for rid in readings}


def stored_values(entries, deps: dict) -> dict:
    """:func:`values` at the thesis's conditions, from the disk cache
    (:mod:`railvib.thesis.cache`, keyed by the package's sources) when present."""
    from . import cache

    stored = cache.load("counterfactuals")
    if isinstance(stored, dict) and set(stored) == set(CHOSEN):
        return stored
    out = values(entries, deps)
    cache.store("counterfactuals", out)
    return out
