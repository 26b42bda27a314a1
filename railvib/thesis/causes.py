"""Why each miss misses: an unprinted input, a lead, or unexplained.

Every scorecard entry outside its tolerance has a ``cause`` (a dict with
``kind``, ``record`` and ``why``):

* ``"unprinted"``: the thesis does not print an input the entry depends on;
  ``record`` names the errata record of kind ``unprinted`` that says which
  and what railvib uses in its place;
* ``"lead"``: a hypothesis that reproduces the entry without proof;
  ``record`` names the errata record of kind ``hypothesis`` (the book's
  chapter shows the value under it);
* ``"unexplained"``: neither; ``why`` says what was tried. These are the open
  research questions of the reproduction, listed first on the scorecard page.

The causes are declared here once, as rules on where an entry is printed
(:data:`RULES`); :func:`attach` gives every missing entry the first rule that
matches it and refuses a miss that no rule explains (so a new miss cannot
pass unexamined). A rule never changes a value or a status.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import errata

__all__ = ["KINDS", "Rule", "RULES", "cause_of", "attach", "outputs_of", "MissWithoutCause"]

#: The kinds of cause, in the order the book lists them.
KINDS = ("unprinted", "lead", "unexplained")
_RECORD_KIND = {"unprinted": "unprinted", "lead": "hypothesis"}


class MissWithoutCause(ValueError):
    """A scorecard entry misses and no rule of :data:`RULES` gives its cause."""


@dataclass(frozen=True)
class Rule:
    """The cause of the misses of some printed entries.

    ``table`` as printed; ``rows`` and ``outputs`` (the quantity's output
    names, e.g. ``"V_"`` prefixes) restrict it, empty meaning all.
    """

    table: str
    kind: str
    why: str
    record: str | None = None
    rows: tuple = ()
    outputs: tuple = ()

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"cause kind must be one of {KINDS}, got {self.kind!r}")
        want = _RECORD_KIND.get(self.kind)
        if want is None and self.record is not None:
            raise ValueError("an unexplained cause names no record")
        if want is not None and (self.record is None or errata.get(self.record).kind != want):
            raise ValueError(f"a {self.kind} cause names a record of kind {want!r}, "
                             f"got {self.record!r}")

    def matches(self, row: dict) -> bool:
        output = row.get("output") or ""
        return (row["table"] == self.table and (not self.rows or row["row"] in self.rows)
                and (not self.outputs or output.startswith(self.outputs)))

    def as_dict(self) -> dict:
        return {"kind": self.kind, "record": self.record, "why": self.why}


_FORCES = ("u_",)
_VOLTS = ("V_",)
_ACC = ("acc_",)
_DEFL = ("defl_",)

_H2_FORCES = (
    "the H2 designs' suspension forces lie above the print in all four rows of Tables 8.1 "
    "and 8.2 by a common factor while their accelerations and deflections agree; no change "
    "tried moves the forces alone (railvib.thesis.leads.ch8.h2_force_trials: the design "
    "track intensity, the sensor noise, the force weights, the spectra integrated over a "
    "band only)")

#: The causes of the misses, in the order they are tried (the first match wins).
RULES: tuple[Rule, ...] = (
    Rule("Section 4.6 eigenvalues", "unexplained",
         "the body-bounce eigenvalue needs a heavier or softer-sprung body than the Appendix A "
         "values that reproduce every RMS table (record E5); no printed value resolves it",
         rows=("Body Bounce",)),
    Rule("Table 7.2", "unexplained",
         "configuration 2's single pair at the centre: its voltage is low and its centre "
         "acceleration high at the damping of Table 7.1, with the calibrated lever arm that "
         "reproduces configurations 3 and 4", rows=("2",)),
    Rule("Table 7.2", "unexplained",
         "configuration 1's voltages with chapter 7's sensor placement (E7.7) and the "
         "calibrated lever arm lie just above the print (with chapter 5's collocated sensors "
         "far above it: the errata page)",
         rows=("1",), outputs=_VOLTS),
    Rule("Table 7.3", "unprinted", "the K_1 weights of the runs with K_sky are not printed "
         "(the voltages follow the weight)", record="E7.9", outputs=_VOLTS),
    Rule("Table 7.3", "lead", "a stronger skyhook in the combined runs (two gains fitted to "
         "the printed deflections) moves the side accelerations towards the print",
         record="E7.5", outputs=_ACC),
    Rule("Table 7.5", "lead", "another configuration's K_1 tuning (record E7.6)",
         record="E7.6", rows=("2", "4")),
    Rule("Table 7.5", "unprinted", "the K_1 weights of the runs with K_rLQG are not printed: "
         "configuration 1's printed voltages are far above the model's at Table 7.1's "
         "weights", record="E7.9", rows=("1",)),
    Rule("Table 7.7", "lead", "configuration 4's K_1 weight (record E7.6)", record="E7.6"),
    Rule("Table 8.1", "unexplained", _H2_FORCES, outputs=_FORCES),
    Rule("Table 8.2", "unexplained", _H2_FORCES, outputs=_FORCES),
    Rule("Table 8.1", "unexplained",
         "the stack voltages of the constant-weight H2 design lie just above the print "
         "(the lever arm fitted to Table 7.2 sets their scale)", outputs=_VOLTS),
    Rule("Table 8.2", "lead", "the printed A1 holds the model's middle-stack voltage "
         "(record E8.8)", record="E8.8", outputs=("V_1",)),
    Rule("Table 8.2", "unexplained",
         "the dynamic-weight H2 design's outer-stack voltages lie above the printed A2 and "
         "A3, whichever columns they are read in; the middle stack's agrees with the "
         "printed A1 (record E8.8)", outputs=_VOLTS),
    Rule("Table 8.3", "unprinted", "the LMI's level and solution point (record E8.6): the "
         "central controller at the calibrated level stands for it", record="E8.6"),
    Rule("Table 8.4", "unprinted", "the MPC's time record, disturbance bound and LMI point "
         "(record E8.7)", record="E8.7"),
    Rule("Table 9.1", "unprinted", "derived from Table 8.3's H-infinity row (record E8.6)",
         record="E8.6", rows=("H_inf",)),
    Rule("Table 9.1", "unprinted", "derived from Table 7.3's K_1 + K_sky row, whose K_1 "
         "weights are not printed (record E7.9)", record="E7.9", rows=("D_1",)),
)


def cause_of(row: dict) -> dict | None:
    """The cause of a scorecard row's miss (the first matching rule), or None."""
    for rule in RULES:
        if rule.matches(row):
            return rule.as_dict()
    return None


def outputs_of(entries) -> dict:
    """``{key: output name}`` of printed entries (the last argument of their
    quantity when it names a signal), what :func:`attach` matches rules on."""
    return {e.key: _output(e.quantity) for e in entries}


def attach(rows: list[dict], outputs: dict) -> None:
    """Give every missing row its ``cause`` (None for the others), in place.

    A reprint that misses takes the cause of the entry it reprints.

    ``outputs`` maps a row's key to the output name its quantity computes
    (:func:`outputs_of`). Raises :class:`MissWithoutCause` naming every
    missing row that no rule explains.
    """
    unexplained, by_key = [], {r["key"]: r for r in rows}
    for r in rows:            # thesis order: a reprint comes after what it reprints
        r["cause"] = None
        if r["status"] != "miss":
            continue
        first = by_key.get(r.get("duplicate_of") or r.get("identical_to") or "")
        cause = (first or {}).get("cause") or cause_of({**r, "output": outputs.get(r["key"], "")})
        if cause is None:
            unexplained.append(r["key"])
        r["cause"] = cause
    if unexplained:
        raise MissWithoutCause(f"{len(unexplained)} entries miss without a cause in "
                               f"railvib.thesis.causes.RULES: {unexplained}")


def _output(quantity) -> str:
    last = quantity[-1] if len(quantity) > 1 else ""
    return last if isinstance(last, str) else ""
