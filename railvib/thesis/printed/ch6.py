"""Chapter 6's printed numbers, as data (Tables 6.1-6.5).

``railvib.thesis.ch6`` computes them. Quantity keys::

    ("passive_rms", flexible, output)                        (chapter 4's key)
    ("ch6_rms", controller, plant_flexible, actuator, output)

with ``controller`` one of ``("sky", c_b, c_1)`` or ``("lqg",
design_flexible, q_1, q_2)``, ``actuator`` ``"ideal"`` or ``("lag",
corner_rad_s)`` and ``output`` one of ``acc_L, acc_C, acc_R, defl_L,
defl_R, u_L, u_R``.

Column labels: Table 6.1 prints "centre, left, right"; for its controlled
rows the values are in that order, for its passive rows the first two are
left and centre (E3). Tables 6.2-6.5 print "Center, Left, Right" and hold
the values in that order.

The "with real act." rows of Tables 6.4 and 6.5 are keyed with the lag
actuator of reading E6.4: its corner is the closed-loop bandwidth number
printed in section 5.1.6 read as rad/s (:data:`LAG_ACTUATOR`, taken from
chapter 5's printed entry, so the key holds a printed number, not a
computed one).
"""

from __future__ import annotations

from . import MODEL_READINGS, Published
from .ch4 import RIGID_REPRINTED_OTHERWISE, RMS_OUTPUTS
from .ch5 import PUBLISHED as _CH5

__all__ = ["PUBLISHED", "ACTUATOR_TABLES", "LAG_READING", "LAG_ACTUATOR", "REAL_ROW",
           "IDEAL_ROW", "Q1_PRINTED", "Q2_PRINTED"]

#: Record of the lag reading of the real-actuator rows.
LAG_READING = "E6.4"
#: The LQG weights printed with Tables 6.2 and 6.5, q_1 = 1/0.1^2 ((s^2/m)^2)
#: and q_2 = 1/0.012^2 (1/m^2).
Q1_PRINTED, Q2_PRINTED = 1 / 0.1 ** 2, 1 / 0.012 ** 2
#: Controller key of each real-actuator table (on the flexible vehicle G).
ACTUATOR_TABLES = {"Table 6.4": ("sky", 12e4, 4.0),
                   "Table 6.5": ("lqg", True, Q1_PRINTED, Q2_PRINTED)}
IDEAL_ROW, REAL_ROW = "with ideal act.", "with real act."

(_BANDWIDTH,) = [e.thesis for e in _CH5 if e.quantity == ("hydraulic", "bandwidth")]
#: Actuator key of the real-actuator rows, reading E6.4 (a first-order lag
#: whose corner is the printed bandwidth number read as rad/s).
LAG_ACTUATOR = ("lag", _BANDWIDTH)

_UNITS = {"acc": "%g", "defl": "mm", "u": "kN"}
_OUTPUTS = ["acc_C", "acc_L", "acc_R", "defl_L", "defl_R", "u_L", "u_R"]

PUBLISHED: list[Published] = []

# Table 6.1, passive rows. Printed column order: centre, left, right; the
# values are in fact left, centre, right (E3), so each printed column is
# compared with the output it really holds.
_T61_PASSIVE_LABELS = ["Acceleration centre", "Acceleration left", "Acceleration right",
                       "Susp. Def. left", "Susp. Def. right"]
_T61_PASSIVE = {"G_r (passive)": (False, [2.68, 1.66, 3.41, 7.81, 11.34]),
                "G (passive)": (True, [3.04, 3.04, 3.75, 7.8, 11.35])}
for _row, (_flex, _values) in _T61_PASSIVE.items():
    for (_out, _unit), _label, _value in zip(RMS_OUTPUTS, _T61_PASSIVE_LABELS, _values):
        _d = 1 if (_flex and _out == "defl_L") else 2
        _notes = MODEL_READINGS + ("E1",) + (("E3",) if _out in ("acc_L", "acc_C") else ())
        if not _flex and _out in RIGID_REPRINTED_OTHERWISE:
            _notes += ("E2",)
        PUBLISHED.append(Published("Table 6.1", _row, _label, _value, _unit, _d,
                                   ("passive_rms", _flex, _out), 6, _notes))


def _notes(quantity):
    _, ctrl, _, actuator, _ = quantity
    notes = MODEL_READINGS + ("E1",)
    if ctrl[0] == "lqg":
        notes += ("E6.1", "E6.2")
    if actuator == "hydraulic":
        notes += ("E5.3", "E5.4", "E5.5")
    if isinstance(actuator, tuple) and actuator[0] == "lag":
        notes += (LAG_READING,)
    return notes


def _add(table, row, labels, values, quantity_of, decimals=2):
    for out, label, value in zip(_OUTPUTS, labels, values):
        q = quantity_of(out)
        PUBLISHED.append(Published(table, row, label, value, _UNITS[out.split("_")[0]],
                                   decimals, q, 6, _notes(q)))


# Table 6.1, controlled rows; columns as printed (correct for these rows).
_T61_LABELS = ["Acceleration centre", "Acceleration left", "Acceleration right",
               "Susp. Def. left", "Susp. Def. right", "Act. forces left",
               "Act. forces right"]
_T61 = [
    (6e4, 2.0, "6×10^4", False, [1.14, 1.86, 1.85, 8.19, 6.64, 1.94, 1.88]),
    (6e4, 2.0, "6×10^4", True, [2.47, 2.21, 2.29, 8.19, 6.64, 1.94, 1.89]),
    (6e4, 4.0, "6×10^4", False, [1.15, 1.69, 1.65, 9.11, 5.71, 2.42, 1.97]),
    (6e4, 4.0, "6×10^4", True, [2.47, 2.07, 2.14, 9.11, 5.71, 2.42, 1.98]),
    (12e4, 4.0, "12×10^4", False, [1.03, 1.41, 1.39, 11.09, 6.77, 3.52, 2.54]),
    (12e4, 4.0, "12×10^4", True, [2.19, 1.76, 1.83, 11.09, 6.76, 3.52, 2.56]),
]
for _c_b, _c_1, _cb_text, _flex, _values in _T61:
    _add("Table 6.1", f"c_b={_cb_text}, c_1={_c_1:g}, {'G' if _flex else 'G_r'} + K_sky",
         _T61_LABELS, _values,
         lambda out, c_b=_c_b, c_1=_c_1, flex=_flex: ("ch6_rms", ("sky", c_b, c_1),
                                                      flex, "ideal", out))

_LQG_LABELS = ["Vertical Acc. Center", "Vertical Acc. Left", "Vertical Acc. Right",
               "Susp. Def. Left", "Susp. Def. Right", "Act. Force Left",
               "Act. Force Right"]

# Table 6.2: K_rLQG (designed on the rigid model), q_1 = 1/0.1^2, q_2 = 1/0.012^2.
_RIGID_LQG = ("lqg", False, Q1_PRINTED, Q2_PRINTED)
for _row, _flex, _values in (
        ("K_rLQG + G_r", False, [0.35, 0.51, 0.53, 10.27, 10.69, 3.82, 3.97]),
        ("K_rLQG + G", True, [0.46, 0.53, 0.57, 10.27, 10.70, 3.82, 3.97])):
    _add("Table 6.2", _row, _LQG_LABELS, _values,
         lambda out, flex=_flex: ("ch6_rms", _RIGID_LQG, flex, "ideal", out))

# Table 6.3: K_LQG (flexible design model) on G, q_2 = 1/0.012^2, three q_1.
for _row, _q_1, _values in (
        ("1/(0.20)^2", 1 / 0.20 ** 2, [0.53, 0.81, 0.86, 8.78, 9.20, 3.16, 3.33]),
        ("1/(0.15)^2", 1 / 0.15 ** 2, [0.45, 0.66, 0.71, 9.40, 9.84, 3.46, 3.62]),
        ("1/(0.10)^2", 1 / 0.10 ** 2, [0.36, 0.50, 0.54, 10.33, 10.79, 3.87, 4.02])):
    _add("Table 6.3", _row, _LQG_LABELS, _values,
         lambda out, q_1=_q_1: ("ch6_rms", ("lqg", True, q_1, Q2_PRINTED), True,
                                "ideal", out))

# Tables 6.4 and 6.5: G + K_sky (c_b = 12e4, c_1 = 4) and G + K_LQG (q_1 =
# 1/0.1^2), ideal vs "real" actuators.
_T64_T65 = {
    "Table 6.4": ((IDEAL_ROW, "ideal", [2.19, 1.76, 1.83, 11.09, 6.76, 3.52, 2.56]),
                  (REAL_ROW, LAG_ACTUATOR, [2.26, 1.85, 1.93, 11.04, 6.77, 3.51, 2.57])),
    "Table 6.5": ((IDEAL_ROW, "ideal", [0.36, 0.50, 0.54, 10.33, 10.79, 3.87, 4.02]),
                  (REAL_ROW, LAG_ACTUATOR, [0.36, 0.55, 0.58, 10.33, 10.79, 3.87, 4.02])),
}
for _table, _table_rows in _T64_T65.items():
    for _row, _act, _values in _table_rows:
        _add(_table, _row, _LQG_LABELS, _values,
             lambda out, ctrl=ACTUATOR_TABLES[_table], act=_act: ("ch6_rms", ctrl, True, act,
                                                                  out))
