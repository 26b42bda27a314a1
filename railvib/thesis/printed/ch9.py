"""Chapter 9's printed numbers, as data (Table 9.1, improvements on passive in %).

Derived entries: ``railvib.thesis.ch9`` computes them from the RMS of
chapters 7 and 8.
"""

from __future__ import annotations

from . import Published

__all__ = ["PUBLISHED", "STRATEGIES"]

_T91 = "Table 9.1"
_OUTPUTS = (("Center (%)", "acc_C"), ("Left (%)", "acc_L"), ("Right (%)", "acc_R"))

#: Printed rows (strategy label, (centre, left, right) in per cent).
STRATEGIES = {
    "D_1": (51.97, 51.32, 61.07),
    "D_2": (87.83, 82.89, 85.33),
    "H_2 cons. weights": (88.16, 83.55, 85.87),
    "H_2 dyn. weights": (85.20, 78.62, 82.13),
    "H_inf": (81.25, 77.96, 83.47),
    "MPC": (85.20, 77.30, 81.60),
}

PUBLISHED: list[Published] = [
    Published(_T91, row, column, value, "%", 2, ("improvement", row, out), 9, derived=True)
    for row, values in STRATEGIES.items()
    for (column, out), value in zip(_OUTPUTS, values)]
