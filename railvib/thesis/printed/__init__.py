"""The record of one printed number of the thesis.

Every number the scorecard judges is a :class:`Published` entry, typed once in
the module of its chapter here (``railvib.thesis.printed.ch4`` ... ``ch9``),
data only; ``railvib.thesis.ch4`` ... ``ch9`` compute them. An entry
says where the number is printed (table, row and column labels as printed),
its value and printed precision, which quantity railvib computes to
reproduce it (a :class:`Quantity`, evaluated by
:func:`railvib.thesis.evaluate.evaluate`) and which errata/readings records concern it
(:mod:`railvib.thesis.errata`).

Nothing here is a status: statuses, tolerances, dependencies on calibrated
constants and duplicates are worked out by :mod:`railvib.thesis.scorecard`.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Published", "Quantity", "KINDS", "decimals_of", "MODEL_READINGS"]

#: The readings every entry computed with the vehicle model rests on (errata records).
MODEL_READINGS = ("E6", "E7", "E8", "E9")

#: Every kind of quantity the scorecard computes, with the names of its
#: arguments, and the chapter module whose ``compute`` evaluates it
#: (:func:`railvib.thesis.evaluate.evaluate` dispatches on this).
KINDS = {
    "mode": (4, ("mode", "part")),                       # section 4.6 eigenvalue
    "passive_rms": (4, ("flexible", "output")),          # passive RMS, Tables 4.1, 6.1
    "delay": (4, ()),                                    # front-to-rear delay, s
    "hydraulic": (5, ("measure",)),                      # section 5.1.6 force loop
    "candidate": (5, ("mode", "index")),                 # section 5.3.3 positions, m
    "table_5_1": (5, ("configuration", "norm", "mode")),
    "ch6_rms": (6, ("controller", "plant_flexible", "actuator", "output")),
    "ch7_mode": (7, ("configuration", "mode", "part")),
    "ch7_rms": (7, ("configuration", "k2", "output")),
    "ch8_rms": (8, ("table", "with_piezo", "output")),
    "improvement": (9, ("strategy", "output")),          # Table 9.1, %
}


class Quantity(tuple):
    """What railvib computes to reproduce a printed number: a kind and its
    arguments, checked against :data:`KINDS` when made.

    A tuple ``(kind, *args)`` (so it compares and hashes as the plain tuple,
    and keys caches the same way) whose arguments also read by name.

    Parameters
    ----------
    kind : str
        A key of :data:`KINDS`.
    *args
        Its arguments, in the order :data:`KINDS` names them.

    Raises
    ------
    ValueError
        An unknown kind or the wrong number of arguments.

    Examples
    --------
    >>> q = Quantity("ch8_rms", "8.4", True, "acc_C")
    >>> q.table, q.output, q == ("ch8_rms", "8.4", True, "acc_C")
    ('8.4', 'acc_C', True)
    """

    __slots__ = ()

    def __new__(cls, kind, *args):
        if kind not in KINDS:
            raise ValueError(f"unknown quantity kind {kind!r}; the kinds are {sorted(KINDS)}")
        names = KINDS[kind][1]
        if len(args) != len(names):
            raise ValueError(f"quantity {kind!r} takes {len(names)} arguments {names}, "
                             f"got {args!r}")
        return super().__new__(cls, (kind, *args))

    def __getnewargs__(self):
        return tuple(self)

    @property
    def kind(self) -> str:
        """The kind (a key of :data:`KINDS`)."""
        return self[0]

    @property
    def chapter(self) -> int:
        """The chapter whose module computes the quantity."""
        return KINDS[self[0]][0]

    def __getattr__(self, name):
        names = KINDS[self[0]][1]
        if name in names:
            return self[1 + names.index(name)]
        raise AttributeError(f"quantity {self[0]!r} has no argument {name!r}; it has {names}")

    def __repr__(self) -> str:
        args = ", ".join(f"{n}={v!r}" for n, v in zip(KINDS[self[0]][1], self[1:]))
        return f"Quantity({self[0]!r}{', ' if args else ''}{args})"


@dataclass(frozen=True)
class Published:
    """One printed number.

    Attributes
    ----------
    table, row, column : str
        Where it is printed, labels as printed.
    thesis : float
        The printed value.
    unit : str
        Unit of the printed value (%g, mm, kN, V, Hz, ...).
    decimals : int
        Decimal places of the last printed digit (negative for tens etc.).
    quantity : Quantity
        What railvib computes (a plain tuple ``(kind, *args)`` is made a
        :class:`Quantity`, checked, on construction). Two entries with equal
        ``quantity`` print the same number twice.
    chapter : int
        Thesis chapter of the table.
    notes : tuple of str
        Ids of the errata/readings records that concern the entry (see
        :mod:`railvib.thesis.errata`).
    erratum : str or None
        Id of an erratum record that proves this printed value wrong (an
        impossible value); such an entry is shown, judged, never counted.
    derived : bool
        Computed by the thesis from other printed numbers (chapter 9).
    echo : str or None
        The model inputs the printed number restates (e.g. the first bending
        frequency): reproducing it tests the transcription, not the model.
        Declared only where the inputs alone, without the model, give the
        printed value within the strict rule (the chapter module's
        ``input_only_value``; ``tests/test_scorecard.py`` checks it).
    """

    table: str
    row: str
    column: str
    thesis: float
    unit: str
    decimals: int
    quantity: tuple
    chapter: int
    notes: tuple = ()
    erratum: str | None = None
    derived: bool = False
    echo: str | None = None

    def __post_init__(self):
        if not isinstance(self.quantity, Quantity):
            object.__setattr__(self, "quantity", Quantity(*self.quantity))

    @property
    def key(self) -> str:
        """Identifier ``table | row | column``, unique over the scorecard."""
        return f"{self.table} | {self.row} | {self.column}"


def decimals_of(text: str) -> int:
    """Decimal places of the last printed digit of a number like ``'1.9e-6'``."""
    mant, _, exp = text.lower().partition("e")
    return len(mant.partition(".")[2]) - int(exp or 0)
