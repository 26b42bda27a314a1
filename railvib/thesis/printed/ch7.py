"""Chapter 7's printed numbers, as data (Tables 7.1-7.7).

``railvib.thesis.ch7`` computes them; :mod:`railvib.thesis.calibrations`
fits the K_1 weights to Table 7.1 and the lever arm to Table 7.2. The rows of
a K_2 alone (G + K_sky, G + K_rLQG, G + K_LQG) are chapter 6's loops, keyed
by chapter 6's controller settings (:data:`K2_ALONE`).
"""

from __future__ import annotations

from ...controllers.lqg import Q1_DEFAULT, Q2_DEFAULT
from ...signals import display_unit
from . import MODEL_READINGS, Published, decimals_of

__all__ = ["PUBLISHED", "K2_ALONE", "FULL_LABELS", "FULL_OUTPUTS", "T72_LABELS", "T72_OUTPUTS"]

#: Chapter-6 controller key of each K_2 kind (the gains of E7.3 for the skyhook).
K2_ALONE = {"sky": ("sky", 12e4, 4.0), "rLQG": ("lqg", False, Q1_DEFAULT, Q2_DEFAULT),
            "LQG": ("lqg", True, Q1_DEFAULT, Q2_DEFAULT)}

PUBLISHED: list[Published] = []


_decimals = decimals_of


def _k2_notes(k2):
    if k2 == "sky":
        return ("E7.3",)
    if k2 in ("rLQG", "LQG"):
        return ("E6.1", "E6.2")
    return ()


# --- Table 7.1 -------------------------------------------------------------------
_T71 = [  # config, mode, row label, real, imag, damping, frequency (printed text)
    (1, 1, "1st flexible mode", "-9", "53.4", "0.166", "8.83"),
    (1, 2, "2nd flexible mode", "-16.6", "146", "0.122", "23.4"),
    (2, 1, "1st flexible mode", "-4.78", "53", "0.0898", "8.47"),
    (3, 1, "1st flexible mode", "-23.7", "57.8", "0.3800", "9.95"),
    (4, 1, "1st flexible mode", "-16", "55.1", "0.279", "9.14"),
]
for cfg, mode, label, *texts in _T71:
    for what, column, unit, text in zip(
            ("real", "imag", "damping", "frequency"),
            ("eigenvalues (real)", "eigenvalues (imag)", "ξ_i", "ω_i (Hz)"),
            ("1/s", "rad/s", "-", "Hz"), texts):
        off = (cfg == 1 and ((mode == 1 and what == "frequency")
                             or (mode == 2 and what == "real")))
        PUBLISHED.append(Published(
            "Table 7.1", f"config. {cfg}, {label}", column, float(text), unit,
            _decimals(text), ("ch7_mode", cfg, mode, what), 7,
            MODEL_READINGS + ("E7.1",) + (("E4",) if what == "frequency" else ()),
            erratum="E7.2" if off else None))

# --- RMS tables ------------------------------------------------------------------


#: Records naming whole printed rows: the G + K_1 row printed with two sets of
#: values (E7.4) and the rows the hypotheses E7.6 (configuration mix-ups, see
#: :data:`MIXUPS`) concerns.
_ROW_NOTES = {("Table 7.2", "3"): ("E7.4",), ("Table 7.4", "G + K_1"): ("E7.4",),
              ("Table 7.6", "G + K_1"): ("E7.4",),
              ("Table 7.5", "2"): ("E7.6",), ("Table 7.5", "4"): ("E7.6",),
              ("Table 7.7", "G + K_1 + K_LQG"): ("E7.6",)}


def _add(table, row, labels, outputs, texts, config, k2, extra_of=None, erratum_of=None):
    for label, out, text in zip(labels, outputs, texts):
        if text is None:
            continue
        if config is None:
            q = ("ch6_rms", K2_ALONE[k2], True, "ideal", out)
            notes = MODEL_READINGS + ("E1",) + _k2_notes(k2)
        else:
            q = ("ch7_rms", config, k2, out)
            notes = MODEL_READINGS + ("E1", "E7.1") + _k2_notes(k2)
            if config == 1:
                notes += ("E7.7",)             # chapter 7's sensor placement
            if k2 is not None:
                notes += ("E7.9",)             # K_1's weights in the runs with K_2
        if extra_of is not None:
            notes += extra_of(out)
        PUBLISHED.append(Published(
            table, row, label, float(text), display_unit(out), _decimals(text),
            q, 7, notes + _ROW_NOTES.get((table, row), ()),
            erratum=None if erratum_of is None else erratum_of(out)))


T72_LABELS = ["Vertical Acc. centre", "Vertical Acc. left", "Vertical Acc. right",
               "Susp. Def. left", "Susp. Def. right", "Piezo Act. Voltages A1",
               "Piezo Act. Voltages A2", "Piezo Act. Voltages A3"]
T72_OUTPUTS = ["acc_C", "acc_L", "acc_R", "defl_L", "defl_R", "V_1", "V_2", "V_3"]
_T72 = {1: ("2.24", "2.82", "3.53", "7.80", "11.35", "270.09", "179.16", "178.99"),
        2: ("2.49", "2.89", "3.6", "7.80", "11.35", "284.11", None, None),
        3: ("2.03", "2.77", "3.48", "7.80", "11.35", "283.40", "283.38", "283.38"),
        4: ("2.02", "2.77", "3.47", "7.80", "11.35", "292.02", "291.99", "291.99")}
for cfg, texts in _T72.items():
    _add("Table 7.2", str(cfg), T72_LABELS, T72_OUTPUTS, texts, cfg, None)

FULL_LABELS = ["Vertical Acc. centre", "Vertical Acc. left", "Vertical Acc. right",
                "Susp. Def. left", "Susp. Def. right", "susp. forces left",
                "susp. forces right", "Piezo Act. Voltages A1", "Piezo Act. Voltages A2",
                "Piezo Act. Voltages A3"]
FULL_OUTPUTS = ["acc_C", "acc_L", "acc_R", "defl_L", "defl_R", "u_L", "u_R",
             "V_1", "V_2", "V_3"]
#: Table 7.3's deflections and forces: property erratum E7.8 (K_1 cannot move
#: them, yet they are printed 5-6 % above G + K_sky's); its other columns carry
#: the lead of a stronger skyhook (E7.5).
_E78 = lambda out: "E7.8" if out.startswith(("defl", "u_")) else None
_E75 = lambda out: () if _E78(out) else ("E7.5",)

_T73 = {1: ("1.65", "1.55", "1.54", "11.66", "7.09", "3.74", "2.69", "212.73", "141.03", "141.06"),
        2: ("1.87", "1.61", "1.65", "11.66", "7.09", "3.74", "2.70", "209.71", None, None),
        3: ("1.46", "1.48", "1.46", "11.66", "7.09", "3.74", "2.68", "219.95", "219.93", "219.93"),
        4: ("1.44", "1.48", "1.45", "11.66", "7.09", "3.74", "2.68", "228.24", "228.22", "228.22")}
for cfg, texts in _T73.items():
    _add("Table 7.3", str(cfg), FULL_LABELS, FULL_OUTPUTS, texts, cfg, "sky", extra_of=_E75,
         erratum_of=_E78)

_G_K1_ROW = ("2.04", "2.77", "3.47", "7.80", "11.35", None, None, "281.95", "281.95", "281.92")
_add("Table 7.4", "G + K_1", FULL_LABELS, FULL_OUTPUTS, _G_K1_ROW, 3, None)
_add("Table 7.4", "G + K_sky", FULL_LABELS, FULL_OUTPUTS,
     ("2.19", "1.76", "1.83", "11.09", "6.76", "3.52", "2.56", None, None, None),
     None, "sky")
_add("Table 7.4", "G + K_1 + K_sky", FULL_LABELS, FULL_OUTPUTS, _T73[3], 3, "sky",
     extra_of=_E75, erratum_of=_E78)

_T75 = {1: ("0.36", "0.51", "0.54", "10.27", "10.70", "3.82", "3.97", "99.29", "66.21", "66.02"),
        2: ("0.37", "0.52", "0.55", "10.27", "10.70", "3.82", "3.97", "144.04", None, None),
        3: ("0.37", "0.52", "0.55", "10.28", "10.70", "3.82", "3.97", "48.22", "48.22", "48.22"),
        4: ("0.37", "0.52", "0.54", "10.27", "10.70", "3.82", "3.97", "58.77", "58.76", "58.76")}
for cfg, texts in _T75.items():
    _add("Table 7.5", str(cfg), FULL_LABELS, FULL_OUTPUTS, texts, cfg, "rLQG")

_add("Table 7.6", "G + K_1", FULL_LABELS, FULL_OUTPUTS, _G_K1_ROW, 3, None)
_add("Table 7.6", "G + K_rLQG", FULL_LABELS, FULL_OUTPUTS,
     ("0.46", "0.53", "0.57", "10.27", "10.70", "3.82", "3.97", None, None, None),
     None, "rLQG")
_add("Table 7.6", "G + K_1 + K_rLQG", FULL_LABELS, FULL_OUTPUTS, _T75[3], 3, "rLQG")

_add("Table 7.7", "G + K_LQG", FULL_LABELS, FULL_OUTPUTS,
     ("0.36", "0.50", "0.54", "10.33", "10.79", "3.87", "4.02", None, None, None),
     None, "LQG")
_add("Table 7.7", "G + K_1 + K_LQG", FULL_LABELS, FULL_OUTPUTS,
     ("0.35", "0.51", "0.54", "10.34", "10.79", "3.87", "4.02", "33.90", "33.89", "33.89"),
     3, "LQG")
