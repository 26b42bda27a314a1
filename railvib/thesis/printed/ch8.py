"""Chapter 8's printed numbers, as data (Tables 8.1-8.4).

``railvib.thesis.ch8`` computes them.
"""

from __future__ import annotations

from ...signals import display_unit
from . import MODEL_READINGS, Published

__all__ = ["PUBLISHED"]

_OUTPUTS = ["acc_C", "acc_L", "acc_R", "defl_L", "defl_R", "u_L", "u_R", "V_1", "V_2", "V_3"]
_LABELS = ["Vert. Acce. centre", "Vert. Acce. left", "Vert. Acce. right",
           "Susp. Def. left", "Susp. Def. right", "Susp. forces left",
           "Susp. forces right", "Piezo Actu. Voltages A1", "Piezo Actu. Voltages A2",
           "Piezo Actu. Voltages A3"]

_TABLES = {
    "8.1": ("Table 8.1", "E8.2", [
        ("without piezo", False, [0.36, 0.49, 0.53, 10.55, 11.03, 3.75, 3.90]),
        ("with piezo", True, [0.36, 0.50, 0.53, 10.47, 10.91, 3.68, 3.83,
                              65.10, 65.09, 65.09])]),
    "8.2": ("Table 8.2", "E8.3", [
        ("without piezo", False, [0.45, 0.61, 0.63, 10.82, 11.35, 3.76, 3.94]),
        ("with piezo", True, [0.45, 0.65, 0.67, 10.59, 11.00, 3.61, 3.77,
                              205.13, 211.95, 211.20])]),
    "8.3": ("Table 8.3", "E8.4", [
        ("C_1", False, [0.69, 0.83, 0.78, 8.91, 9.54, 3.2, 3.61]),
        ("C_2", True, [0.57, 0.67, 0.62, 9.59, 9.56, 3.50, 3.78,
                       100.94, 103.05, 101.26])]),
    "8.4": ("Table 8.4", "E8.5", [
        ("without piezo", False, [0.48, 0.65, 0.68, 5.65, 7.71, 2.40, 3.0]),
        ("with piezo", True, [0.45, 0.69, 0.69, 8.36, 7.88, 3.08, 2.98,
                              107.1, 107, 107])]),
}

#: Printed decimals that differ from 2: (table, row, output) -> decimals.
_DECIMALS = {("8.3", "C_1", "u_L"): 1, ("8.4", "without piezo", "u_R"): 1,
             ("8.4", "with piezo", "V_1"): 1, ("8.4", "with piezo", "V_2"): 0,
             ("8.4", "with piezo", "V_3"): 0}

PUBLISHED: list[Published] = []
for _key, (_table, _err, _rows) in _TABLES.items():
    for _row, _piezo, _values in _rows:
        for _out, _label, _value in zip(_OUTPUTS, _LABELS, _values):
            _dec = _DECIMALS.get((_key, _row, _out), 2)
            _notes = MODEL_READINGS + ("E1", _err) + (("E8.1", "E8.2") if _key in ("8.1", "8.2")
                                                      else ("E8.1",))
            if _key == "8.3":
                _notes += ("E8.6",)            # the LMI's level and solution point, not printed
            if _key == "8.4":
                _notes += ("E8.7",)            # the record, bound and LMI point, not printed
            if _key == "8.2" and _out.startswith("V_"):
                _notes += ("E8.8",)            # lead: A1 holds the middle actuator
            PUBLISHED.append(Published(
                _table, _row, _label, _value, display_unit(_out), _dec,
                ("ch8_rms", _key, _piezo, _out), 8, tuple(dict.fromkeys(_notes))))
