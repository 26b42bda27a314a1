"""Named signals: their units, and their positions in a ``control.StateSpace``.

Models and controllers in railvib are connected by signal name. The name's
prefix says what a signal is and so its unit (:data:`UNITS`, the one table
of units: SI inside the package, the display unit of the thesis's tables
for showing it); the index helpers turn names into row and column
positions and fail loudly on a typo.
"""

from __future__ import annotations

from .params import GRAVITY

__all__ = ["UNITS", "unit", "display_unit", "display_factor", "indices", "output_indices",
           "input_indices"]

#: Signal families by name prefix, ``prefix -> (SI unit, display unit, factor
#: from SI to display)``. Accelerations ``acc_*`` in %g (of
#: :data:`railvib.params.GRAVITY`),
#: deflections ``defl_*`` in mm, forces ``u_*`` (and ``force*``) in kN,
#: voltages ``V_*`` (actuators) and ``s_*`` (sensors) in V, track velocity
#: inputs ``w_*`` in m/s.
UNITS = {
    "acc": ("m/s^2", "%g", 100.0 / GRAVITY),
    "defl_rate": ("m/s", "m/s", 1.0),
    "defl": ("m", "mm", 1e3),
    "u_": ("N", "kN", 1e-3),
    "force": ("N", "kN", 1e-3),
    "V_": ("V", "V", 1.0),
    "s_": ("V", "V", 1.0),
    "w_": ("m/s", "m/s", 1.0),
}


def _family(name: str):
    if isinstance(name, str):
        for prefix, family in UNITS.items():
            if name.startswith(prefix):
                return family
    return None


def unit(name: str) -> str | None:
    """SI unit of the signal ``name`` (None for a name of no known family)."""
    f = _family(name)
    return f[0] if f else None


def display_unit(name: str) -> str | None:
    """Display unit of the signal ``name`` (%g, mm, kN, V, ...; None if unknown)."""
    f = _family(name)
    return f[1] if f else None


def display_factor(name: str) -> float:
    """Factor from the SI value of ``name`` to its display unit (1 if unknown)."""
    f = _family(name)
    return f[2] if f else 1.0


def indices(labels, names, what: str = "signals") -> list[int]:
    """Positions of `names` in `labels`.

    Parameters
    ----------
    labels : sequence of str
        All available signal names, in order.
    names : sequence of str
        The names to look up.
    what : str, optional
        Word used for the signals in the error message.

    Returns
    -------
    list of int
        ``labels.index(n)`` for each ``n`` in `names`, in the order given.

    Raises
    ------
    KeyError
        If some names are not in `labels`; the message lists all the missing
        ones and the available labels.

    See Also
    --------
    output_indices, input_indices

    Examples
    --------
    >>> indices(["acc_L", "acc_C", "acc_R"], ["acc_R", "acc_L"])
    [2, 0]
    >>> indices(["acc_L"], ["acc_X"], "outputs")
    Traceback (most recent call last):
    ...
    KeyError: "outputs ['acc_X'] not found; available: ['acc_L']"
    """
    labels = list(labels)
    missing = [n for n in names if n not in labels]
    if missing:
        raise KeyError(f"{what} {missing} not found; available: {labels}")
    return [labels.index(n) for n in names]


def output_indices(sys, names) -> list[int]:
    """Rows of the named outputs of a system.

    Parameters
    ----------
    sys : control.StateSpace
        Any system with ``output_labels``.
    names : sequence of str
        Output names.

    Returns
    -------
    list of int
        Row indices into ``sys.C`` and ``sys.D``.

    Raises
    ------
    KeyError
        If an output name is not found.

    See Also
    --------
    indices, input_indices

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> output_indices(vehicle(thesis_defaults()), ["acc_C", "defl_R"])
    [1, 4]
    """
    return indices(sys.output_labels, names, "outputs")


def input_indices(sys, names) -> list[int]:
    """Columns of the named inputs of a system.

    Parameters
    ----------
    sys : control.StateSpace
        Any system with ``input_labels``.
    names : sequence of str
        Input names.

    Returns
    -------
    list of int
        Column indices into ``sys.B`` and ``sys.D``.

    Raises
    ------
    KeyError
        If an input name is not found.

    See Also
    --------
    indices, output_indices

    Examples
    --------
    >>> from railvib.params import thesis_defaults
    >>> from railvib.model import vehicle
    >>> input_indices(vehicle(thesis_defaults()), ["w_front", "w_rear"])
    [2, 3]
    """
    return indices(sys.input_labels, names, "inputs")
