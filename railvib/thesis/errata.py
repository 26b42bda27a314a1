"""Errata and readings: where the printed thesis cannot be taken literally.

Each record has an id (``E<n>`` for chapters 3-4, ``E<chapter>.<n>`` after),
a ``kind`` and a one-line ``title``; ``used`` says what railvib does. The
evidence is computed on the book's errata page (``chapters/errata.ipynb``).
Printed numbers are not retyped here: the records name the entries, and the
scorecard (:mod:`railvib.thesis.scorecard`) lists on every entry the records
that concern it.

Kinds
-----
``"erratum"``
    The thesis provably contradicts itself: two printed values of one
    quantity, or a printed value that is impossible. Entries that the record
    proves wrong get the status ``erratum``.
``"reading"``
    A printed equation or label that, taken literally, does not reproduce
    the tables, and the reading that does. Every entry computed with it
    lists it. A reading has a ``basis``:

    * ``"forced"``: anchored by *another* printed number or statement of the
      thesis (``anchor`` names it), so it would have been adopted without
      looking at the entries it concerns;
    * ``"chosen"``: picked because it reproduces the entries (``anchor`` names
      the candidates it was chosen among). The scorecard's headline counts
      the entries that are within tolerance only with a chosen reading apart.
``"property"``
    An erratum shown by a property the thesis states and its own tables
    confirm: two printings that the property makes equal, yet different.
    ``anchor`` names the statement and the tables that show the property;
    ``proof`` names the function of :mod:`railvib.thesis.proofs` that
    confirms it on the model. The entries it names get the status
    ``erratum``.
``"unprinted"``
    An input the thesis does not print and no printed number fixes, with
    what railvib uses in its place (``used``); a miss it explains names it as
    its cause (:mod:`railvib.thesis.causes`).
``"hypothesis"``
    A plausible explanation of a miss that is not proven. Entries stay
    ``miss`` (or ``ok``) and name it.

Proofs
------
A ``forced`` reading whose anchor is a computation (not a printed sentence)
names it in ``proof``: a function of :mod:`railvib.thesis.proofs` returning
a dict whose ``"holds"`` says whether the proof still holds
(``tests/test_proofs.py`` fails when it does not). A ``chosen`` reading
lists its ``candidates`` (the first is the one used); the scorecard
recomputes its entries under each (:mod:`railvib.thesis.counterfactual`).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Record", "RECORDS", "KINDS", "get", "by_kind"]

KINDS = ("erratum", "reading", "property", "unprinted", "hypothesis")


BASES = ("forced", "chosen")


@dataclass(frozen=True)
class Record:
    """One erratum, reading, property erratum or hypothesis.

    ``basis`` and ``anchor`` for readings; ``proof`` (a function name in
    :mod:`railvib.thesis.proofs`) for a reading forced by computation and for
    a property erratum; ``candidates`` for a chosen reading (the one used
    first).
    """

    id: str
    kind: str
    title: str
    used: str
    basis: str | None = None
    anchor: str = ""
    proof: str = ""
    candidates: tuple = ()

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"{self.id}: kind must be one of {KINDS}")
        if (self.kind == "reading") != (self.basis is not None):
            raise ValueError(f"{self.id}: a reading, and only a reading, has a basis")
        if self.basis is not None and (self.basis not in BASES or not self.anchor):
            raise ValueError(f"{self.id}: basis must be one of {BASES}, with its anchor")
        if self.kind == "property" and not (self.anchor and self.proof):
            raise ValueError(f"{self.id}: a property erratum names its anchor and its proof")
        if (self.basis == "chosen") != bool(self.candidates):
            raise ValueError(f"{self.id}: a chosen reading, and only one, lists its candidates")


_R = Record
RECORDS: tuple[Record, ...] = (
    _R("E1", "reading", "the track's white-noise intensity is half of (3.16)'s "
       "(2π)² Ω v (one-sided spectrum)", "half the printed intensity in every RMS",
       basis="forced", anchor="(3.9) is a one-sided spectrum, and one-sided S belongs to white noise of intensity S/2; the passive rigid row of Table 6.1 has no free parameter"),
    _R("E2", "erratum", "Table 4.1 and Table 6.1 print different RMS values for the same "
       "passive rigid vehicle (left acceleration, left and right deflection)",
       "both printings shown and judged; neither counted"),
    _R("E3", "reading", "Table 6.1, passive rows: the columns labelled centre and left "
       "hold the left and centre values", "each printed column compared with the output "
       "it holds",
       basis="forced", anchor="Table 4.1 prints the same passive values under the right labels"),
    _R("E4", "reading", "the eigenvalue table's 'Freq.' is the undamped natural frequency "
       "|λ|/2π", "|λ|/2π",
       basis="forced", anchor="|λ|/2π of the printed eigenvalues gives the printed 'Freq.' in every row"),
    _R("E5", "hypothesis", "the body-bounce eigenvalue would need a heavier body than the "
       "one that reproduces every RMS table", "Appendix A's body mass; the entries stay "
       "judged"),
    _R("E6", "reading", "the pitch sign flips between (4.5)/(4.29) and rows of "
       "(4.21)-(4.22)", "pitch positive with the front end up throughout",
       basis="forced", anchor="the equations of motion (4.5) and (4.29)"),
    _R("E7", "reading", "mode normalisation (4.33) is l delta_rp, not delta_rp",
       "modal mass M_v",
       basis="forced", anchor="(4.35) and (4.40) divide the modal forcing by the body mass, right only for a modal mass M_v"),
    _R("E8", "reading", "primary suspension values per axle stand for two axles per "
       "lumped wheelset", "twice the per-axle values",
       basis="forced", anchor="the printed bogie-bounce eigenvalue of section 4.6"),
    _R("E9", "reading", "typos in the printed matrices (4.21)-(4.23), (4.58), (4.59)",
       "the matrices derived from the equations of motion",
       basis="forced", anchor="the equations of motion the matrices are derived from"),
    _R("E5.1", "erratum", "Table 5.1, second mode of configurations 2 and 3: the centre "
       "is a node of mode 2 and the sensor sits there, so the printed values are "
       "round-off of an exact zero", "exact zero"),
    _R("E5.2", "reading", "Table 5.1 uses the exact H2 norm and (5.26) with raw b, c "
       "for H-inf, combined by root-sum-square; (5.25) and the sums (5.27)-(5.28) as "
       "printed do not give the table", "method='table' of placement.triple_norms",
       basis="chosen", anchor="(5.25)-(5.28) as printed against the exact H2 norm, (5.26) with raw gains and root-sum-squares: the combination that gives Table 5.1",
       candidates=("table", "printed", "gawronski", "exact")),
    _R("E5.3", "reading", "(5.3)/(5.13): the annulus pressure-flow term has the wrong "
       "sign (as printed the annulus pressure is unstable)", "the stable sign",
       basis="forced", anchor="the definition of k_c1 as the positive slope of (5.2): as printed the annulus pressure is unstable"),
    _R("E5.4", "reading", "(5.13), row 4: beta k_c2 / V_2 stands in the P_1 column",
       "the P_2 column",
       basis="forced", anchor="the structure of (5.3): k_c2 acts on P_2"),
    _R("E5.5", "reading", "(5.13) uses one piston area; the margins and bandwidth need "
       "the two areas of Table B.1", "annulus and bore areas",
       basis="forced", anchor="Table B.1 prints two piston areas"),
    _R("E6.1", "reading", "the LQR input weight after (6.35) is printed R = D'D; "
       "expanding (6.33) gives R = D' Q_y D", "R = D' Q_y D",
       basis="forced", anchor="expanding the cost (6.33)"),
    _R("E6.2", "reading", "the Kalman filter's W (6.39) is the printed (2π)² Ω v, "
       "twice the intensity of the RMS analysis (E1)", "printed W in the filter",
       basis="forced", anchor="(6.39) as printed"),
    _R("E6.3", "reading", "typos: (6.30) lists dq1, dq1, dq2, dq2; (6.22)-(6.23) omit "
       "the cross weight N", "the corrected forms",
       basis="forced", anchor="the MATLAB call lqr(A, B, Q, R, N) quoted in the thesis and (4.52)'s state order"),
    _R("E6.4", "reading", "Tables 6.4-6.5, 'with real act.': the rows match an actuator "
       "that is a first-order lag on the force demand with no extension-velocity input, "
       "its corner the '230' of section 5.1.6 read as rad/s, not the chapter-5 force "
       "loop. Chosen after the fact among three candidates, of which it fits best "
       "(chapter 6 computes each candidate's worst entry and the window of corners "
       "that keeps all fourteen entries within 2 %); with the physical actuator "
       "(coupling connected) the skyhook accelerations fall below their "
       "ideal-actuator values instead of rising", "lag actuator at 230 rad/s for these rows; "
       "the physical actuator shown beside them as the project's own analysis",
       basis="chosen", anchor="three readings of section 5.1.6's '230': 230 Hz, 230 rad/s, the bore-chamber pole of the Table B.1 actuator",
       candidates=("230 rad/s", "230 Hz", "bore pole")),
    _R("E7.1", "reading", "K_1's regulator ignores the voltage feedthrough D_12 of "
       "(7.3): Table 7.1's frequencies rise with the damping, the exact expansion "
       "lowers them", "Q = C_2' Q_y C_2, R = R_0, N = 0 ('state_only')",
       basis="forced", anchor="Table 7.1 prints first-mode frequencies above the open-loop "
       "one for configurations 3 and 4; with the exact expansion of (7.18) and (7.3) no "
       "weight raises the first mode above its open-loop frequency (the locus over the "
       "whole weight range, at the calibrated lever arm and at half and twice it)",
       proof="e71_locus"),
    _R("E7.2", "erratum", "Table 7.1, configuration 1: four printed numbers of each mode "
       "cannot all belong to one eigenvalue. Mode 1: the real and imaginary parts and the "
       "damping agree with each other, the frequency 8.83 Hz is not their |λ|/2π "
       "(8.62 Hz). Mode 2: with the imaginary part 146, the real part -16.6 means a damping of "
       "0.113 and the damping 0.122 a real part near -17.9; the frequency (23.4 Hz) fits "
       "either, so which of the two is misprinted cannot be told",
       "mode 1's frequency and mode 2's real part shown, not counted; mode 2's damping, "
       "the other member of the contradicted pair, is the side weight's calibration target "
       "(no uncontradicted printing pins that weight: the imaginary part and frequency "
       "hardly move with it)"),
    _R("E7.3", "reading", "section 7.4.1 prints other skyhook gains than the ones "
       "Table 7.4's G + K_sky row was computed with (Table 6.1's c_b = 12e4, c_1 = 4)",
       "c_b = 12e4, c_1 = 4",
       basis="forced", anchor="Table 7.4's G + K_sky row reprints Table 6.1's c_b = 12e4, c_1 = 4 row"),
    _R("E7.4", "erratum", "Tables 7.4 and 7.6 print G + K_1 (configuration 3) with "
       "other values than Table 7.2 prints for the same system (centre and right "
       "accelerations, the three voltages)", "every printing of a differing quantity shown "
       "and judged, none counted (which printing is right cannot be told); the lever arm is "
       "fitted to configuration 4's voltage, which no erratum contradicts"),
    _R("E7.5", "hypothesis", "Table 7.3: a stronger skyhook in the combined runs: two gains "
       "fitted after the fact to the two printed deflections "
       "(leads.ch7.fit_skyhook_to_deflections) bring the table's accelerations close, while "
       "Table 7.4's G + K_sky row keeps the printed gains",
       "the printed gains; the entries stay judged"),
    _R("E7.6", "hypothesis", "Tables 7.5 and 7.7: some combined runs look as if made with "
       "another configuration's K_1 tuning (found after the fact: Table 7.5 configuration 2 "
       "at configuration 3's damping, configuration 4 with configuration 3's weight, Table "
       "7.7 with configuration 4's weight; leads.ch7.MIXUPS)", "each configuration's own K_1; "
       "the entries stay judged"),
    _R("E7.7", "reading", "configuration 1's sensors are placed twice: collocated with the "
       "actuators in section 5.3.3 (Table 5.1), at x_C, x_L and x_R in (7.8) (the K_1 "
       "design of chapter 7)", "each chapter's own printing: collocated pairs for Table 5.1, "
       "sensors at the centre and above the bogies for Tables 7.1-7.5 (the K_1 weights of "
       "configuration 1 fitted under it)",
       basis="forced", anchor="section 5.3.3 and (7.8), each in its own chapter"),
    _R("E7.9", "unprinted", "the K_1 weights of the runs with K_2 (Tables 7.3, 7.5, 7.7) are "
       "not printed", "the weights fitted to Table 7.1's damping ratios for K_1 alone"),
    _R("E7.8", "property", "Table 7.3's deflections and suspension forces of G + K_1 + K_sky "
       "are printed above those of G + K_sky (Tables 6.1 and 7.4), which K_1 cannot change",
       "Table 7.3's deflections and forces (and their reprint in Table 7.4) shown, not counted",
       anchor="sections 7.3.1 and 7.4.2 state that K_1 only acts on the flexible modes; "
       "Tables 7.5-7.7 show it (K_1 moves the deflections and forces by at most one unit "
       "of the last digit with K_rLQG and K_LQG) and Table 6.1 shows that removing the "
       "flexibility altogether moves them by at most 0.02",
       proof="e78_property"),
    _R("E8.1", "reading", "(8.12) prints a zero feedthrough from u to the regulated "
       "accelerations", "the feedthrough kept",
       basis="forced", anchor="the vehicle model of chapter 4: a force on the body has a direct term in its acceleration"),
    _R("E8.2", "reading", "Q_y (8.20) and R (8.21) are the gains of the error signals "
       "(z = Q_y y), not the quadratic weights of (8.18)", "gain reading",
       basis="forced", anchor="83.33 = 1/0.012 is chapter 6's deflection weight as a gain, and the dynamic weights of Fig. 8.5 are gains"),
    _R("E8.3", "reading", "k_u1 of the H2 dynamic weight differs between the text and "
       "the caption of Fig. 8.6", "the text's value",
       basis="forced", anchor="section 8.3.2 states that satisfying performance was achieved "
       "with k_u1 = 0.0045 and k_u2 = 0.001; the caption's 0.004 labels a plot of the weights"),
    _R("E8.4", "reading", "the H-infinity weights of the text are incomplete (no k_z2) "
       "and differ from the caption of Fig. 8.17", "the caption's complete set",
       basis="forced", anchor="only the caption's set is complete (the text has no k_z2)"),
    _R("E8.6", "unprinted", "Table 8.3's H-infinity controllers are solved by LMI (section "
       "8.4); the level above the optimal γ and which of the LMI's many controllers at "
       "that level the solver returned are not printed", "the central (Riccati) controller at "
       "a level calibrated to each row's centre acceleration (railvib.thesis.calibrations)"),
    _R("E8.7", "unprinted", "Table 8.4 is an MPC run on a time record whose length, seed, "
       "disturbance bound w-bar and LMI solution point are not printed",
       "the exact covariance of the fixed gain of one LMI solve (chapter 8 shows where the "
       "printed values fall among time records)"),
    _R("E8.8", "hypothesis", "Table 8.2's first voltage column holds the middle actuator: "
       "the model's middle-stack voltage reproduces the printed A1", "the printed labels; "
       "the entries stay judged"),
    _R("E8.5", "reading", "the MPC model's stated state count does not match the model "
       "it is said to be", "the 14-state model of the rest of chapter 8",
       basis="forced", anchor="the 14-state model of sections 8.1-8.4"),
)

def _order(record: Record) -> tuple:
    """Chapters 3-4's records (``E<n>``) first, then by chapter and number."""
    head, _, tail = record.id[1:].partition(".")
    return (0, int(head), 0) if not tail else (1, int(head), int(tail))


RECORDS = tuple(sorted(RECORDS, key=_order))
_BY_ID = {r.id: r for r in RECORDS}


def get(record_id: str) -> Record:
    """The record with this id; ``KeyError`` naming the known ids otherwise."""
    try:
        return _BY_ID[record_id]
    except KeyError:
        raise KeyError(f"no errata record {record_id!r}; known: {sorted(_BY_ID)}") from None


def by_kind(kind: str) -> list[Record]:
    """Records of one kind."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}")
    return [r for r in RECORDS if r.kind == kind]
