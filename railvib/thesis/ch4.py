"""Chapter 4's printed numbers (section 4.6 and Table 4.1) and how railvib computes them.

* The eigenvalue table of section 4.6: eigenvalue, damping ratio and
  frequency of six modes of the passive flexible vehicle
  (:func:`railvib.model.modes`); the 'Freq.' column is read as |lambda|/2 pi
  (E4). The body-bounce eigenvalue disagrees with our model (E5, a
  hypothesis: the entries stay judged).
* Table 4.1: RMS accelerations and deflections of the passive rigid and
  flexible vehicles (:func:`railvib.assess.rms`).
* The 0.35 s front-to-rear delay of the pulse test.

Quantity keys: ``("mode", key, what)``, ``("passive_rms", flexible,
output)``, ``("delay",)``; ``compute(p, quantity, cal)`` evaluates them
(``cal`` is unused: nothing here depends on a calibrated constant).
"""

from __future__ import annotations

from functools import lru_cache

import pandas as pd

from .. import assess, model
from ..params import VehicleParams, thesis_defaults
from .printed import MODEL_READINGS, Published
from .rerun import THESIS_ROUGHNESS, THESIS_SPEED_KMH, operating_point

_DEFAULTS = thesis_defaults()

__all__ = ["PUBLISHED", "compute", "RMS_OUTPUTS"]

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


def input_only_value(p, quantity: tuple):
    """What a chapter-4 quantity is from the inputs alone, without the model
    (None where the inputs do not give it): a bending mode as an uncoupled
    oscillator at its free-free frequency with the modal damping, the delay as
    bogie spacing over speed. The reference for :attr:`Published.echo`."""
    import math

    from ..beam import mode_frequencies
    kind, *args = quantity
    if kind == "delay":
        return p.bogie_spacing / p.speed
    if kind != "mode" or args[0] not in ("bending1", "bending2"):
        return None
    f = mode_frequencies(p.first_bending_frequency, 2)[int(args[0][-1]) - 1]
    w, z = 2 * math.pi * f, p.bending_damping
    return {"frequency": f, "damping": z, "real": -z * w,
            "imag": w * math.sqrt(1 - z * z)}[args[1]]


@lru_cache(maxsize=None)
def _passive_rms(p: VehicleParams, flexible: bool):
    return assess.to_display(assess.rms(model.vehicle(p, flexible=flexible, n_modes=2), p))


@lru_cache(maxsize=None)
def _modes(p: VehicleParams):
    return {m["mode"]: m for m in model.modes(model.vehicle(p, True, 2), p)}


def compute(p: VehicleParams, quantity: tuple, cal=None) -> float:
    """Value of a chapter-4 quantity (see module doc) in its table's unit."""
    kind, *args = quantity
    if kind == "passive_rms":
        flexible, output = args
        return _passive_rms(p, flexible)[output]
    if kind == "mode":
        key, what = args
        m = _modes(p)[key]
        return {"real": m["eigenvalue"].real, "imag": m["eigenvalue"].imag,
                "damping": m["damping"], "frequency": m["frequency"]}[what]
    if kind == "delay":
        return p.delay
    raise KeyError(f"unknown quantity {quantity!r}")


def your_run(*, speed_kmh: float = THESIS_SPEED_KMH, track_roughness: float = THESIS_ROUGHNESS,
             n_modes: int = 2,
             first_bending_frequency: float = _DEFAULTS.first_bending_frequency,
             bending_damping: float = _DEFAULTS.bending_damping) -> pd.DataFrame:
    """Passive RMS of the rigid and flexible vehicles (Table 4.1's quantities).

    Parameters
    ----------
    speed_kmh, track_roughness : float
        Operating point (km/h, m).
    n_modes : int
        Bending modes of the flexible body.
    first_bending_frequency : float
        Its first bending frequency (Hz).
    bending_damping : float
        Modal damping ratio of the bending modes.

    Returns
    -------
    pandas.DataFrame
        Rows ``rigid``, ``flexible``; columns acc_L, acc_C, acc_R (%g),
        defl_L, defl_R (mm).
    """
    p = operating_point(speed_kmh, track_roughness, first_bending_frequency=first_bending_frequency,
                        bending_damping=bending_damping)
    outputs = ["acc_L", "acc_C", "acc_R", "defl_L", "defl_R"]
    rows = {"rigid": assess.to_display(assess.rms(model.vehicle(p, flexible=False), p)),
            "flexible": assess.to_display(assess.rms(model.vehicle(p, n_modes=n_modes), p))}
    return pd.DataFrame(rows).T[outputs]
