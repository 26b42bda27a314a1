"""One evaluation of a printed quantity: the scorecard's single entry point.

Every printed number's :class:`~railvib.thesis.printed.Quantity` names its
kind; :data:`~railvib.thesis.printed.KINDS` says which chapter module
computes that kind, and :func:`evaluate` calls that module's ``compute``.
The scorecard, the dependencies on calibrated constants and the round-off
test all go through it.
"""

from __future__ import annotations

from ..params import VehicleParams, thesis_defaults
from . import calibrations, ch4, ch5, ch6, ch7, ch8, ch9
from .printed import KINDS, Quantity

__all__ = ["evaluate", "COMPUTERS"]

_MODULES = {4: ch4, 5: ch5, 6: ch6, 7: ch7, 8: ch8, 9: ch9}
#: ``kind -> compute(p, quantity, cal)`` of the chapter module of each kind.
COMPUTERS = {kind: _MODULES[chapter].compute for kind, (chapter, _) in KINDS.items()}


def evaluate(quantity, p: VehicleParams | None = None, cal=None) -> float:
    """The value railvib computes for a printed quantity, in its table's unit.

    Parameters
    ----------
    quantity : railvib.thesis.printed.Quantity or tuple
        ``(kind, *args)`` (a tuple is checked as a
        :class:`~railvib.thesis.printed.Quantity`).
    p : VehicleParams, optional
        Vehicle and operating point (default the thesis's, Appendix A at
        198 km/h).
    cal : railvib.thesis.calibrations.Calibration, optional
        The calibrated constants (default :func:`railvib.thesis.calibrations.thesis`).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        An unknown kind or a wrong number of arguments.
    KeyError
        Arguments the chapter's ``compute`` does not know.

    Examples
    --------
    >>> round(evaluate(("delay",)), 5)        # front-to-rear delay (s) at 198 km/h
    0.34545
    """
    q = quantity if isinstance(quantity, Quantity) else Quantity(*quantity)
    p = thesis_defaults() if p is None else p
    if cal is None and q.chapter >= 5:
        cal = calibrations.thesis()
    return float(COMPUTERS[q.kind](p, q, cal))
