"""Chapter 4's printed numbers, as data (section 4.6 eigenvalues, Table 4.1, the pulse delay).

``railvib.thesis.ch4`` computes them.
"""

from __future__ import annotations

from . import MODEL_READINGS, Published

__all__ = ["PUBLISHED", "RMS_OUTPUTS", "RIGID_REPRINTED_OTHERWISE"]

_EIG = "Section 4.6 eigenvalues"
_MODES = [
    # row, mode key, real, imag, damping, freq, decimals (real, imag, damping, freq)
    ("Body Bounce", "bounce", -0.67, 4.13, 0.16, 0.67, (2, 2, 2, 2)),
    ("Body Pitch", "pitch", -1.09, 5.21, 0.2, 0.85, (2, 2, 1, 2)),
    ("First flexible", "bending1", -2.73, 53.03, 0.0513, 8.45, (2, 2, 4, 2)),
    ("Second flexible", "bending2", -7.44, 146.0, 0.051, 23.2, (2, 0, 3, 1)),
    ("Front bogie bounce", "bogie_a", -21.08, 62.8, 0.318, 10.55, (2, 1, 3, 2)),
    ("Rear bogie bounce", "bogie_b", -21.10, 62.8, 0.318, 10.55, (2, 1, 3, 2)),
]

#: Entries that restate inputs (``Published.echo``): their values follow from
#: the bending-mode inputs (first frequency, the free-free ratio of the second,
#: modal damping) or the bogie spacing and speed alone, within the strict rule.
_BENDING_INPUTS = "first_bending_frequency, bending_damping"
_ECHOES = {("bending1", "frequency"): _BENDING_INPUTS, ("bending1", "imag"): _BENDING_INPUTS,
           ("bending2", "frequency"): _BENDING_INPUTS, ("bending2", "imag"): _BENDING_INPUTS,
           ("bending2", "real"): _BENDING_INPUTS, ("bending2", "damping"): _BENDING_INPUTS}

PUBLISHED: list[Published] = []
for _row, _key, _re, _im, _zeta, _freq, _dec in _MODES:
    for _column, _value, _unit, _d, _what in (
            ("Eigenvalue (real)", _re, "1/s", _dec[0], "real"),
            ("Eigenvalue (imag)", _im, "rad/s", _dec[1], "imag"),
            ("Damping", _zeta, "-", _dec[2], "damping"),
            ("Freq.(Hz)", _freq, "Hz", _dec[3], "frequency")):
        _notes = MODEL_READINGS + (("E4",) if _what == "frequency" else ())
        if _key == "bounce":
            _notes += ("E5",)
        PUBLISHED.append(Published(_EIG, _row, _column, _value, _unit, _d,
                                   ("mode", _key, _what), 4, _notes,
                                   echo=_ECHOES.get((_key, _what))))

#: RMS outputs in the column order of the RMS tables (left, centre, right).
RMS_OUTPUTS = [("acc_L", "%g"), ("acc_C", "%g"), ("acc_R", "%g"),
               ("defl_L", "mm"), ("defl_R", "mm")]

#: Outputs of the passive rigid vehicle that Tables 4.1 and 6.1 print differently (E2).
RIGID_REPRINTED_OTHERWISE = ("acc_L", "defl_L", "defl_R")

# Table 4.1: columns printed Acce. Left, Centre, Right; Defle. Left, Right.
_T41 = {"Rigid": (False, [2.66, 1.66, 3.41, 7.78, 11.00], [2, 2, 2, 2, 2]),
        "Flexible": (True, [3.04, 3.04, 3.75, 7.8, 11.35], [2, 2, 2, 1, 2])}
_T41_LABELS = ["Acce. Left", "Acce. Centre", "Acce. Right", "Defle. Left", "Defle. Right"]
for _row, (_flex, _values, _decs) in _T41.items():
    for (_out, _unit), _label, _value, _d in zip(RMS_OUTPUTS, _T41_LABELS, _values, _decs):
        # E2: Table 6.1 reprints the rigid row with other values for three outputs.
        _e2 = ("E2",) if not _flex and _out in RIGID_REPRINTED_OTHERWISE else ()
        PUBLISHED.append(Published("Table 4.1", _row, _label, _value, _unit, _d,
                                   ("passive_rms", _flex, _out), 4,
                                   MODEL_READINGS + ("E1",) + _e2))

# Section 4.6: front-to-rear delay of the pulse test input, "0.35 sec".
PUBLISHED.append(Published("Section 4.6 step input", "Pulse test", "time delay",
                           0.35, "s", 2, ("delay",), 4, echo="bogie_spacing / speed"))
