"""The record of one printed number of the thesis.

Every number the scorecard judges is a :class:`Published` entry, typed once in
the module of its chapter (``railvib.thesis.ch4`` ... ``ch9``). An entry
says where the number is printed (table, row and column labels as printed),
its value and printed precision, which quantity railvib computes to
reproduce it (``quantity``, a hashable key that the chapter module's
``compute`` understands) and which errata/readings records concern it
(:mod:`railvib.thesis.errata`).

Nothing here is a status: statuses, tolerances, dependencies on calibrated
constants and duplicates are worked out by :mod:`railvib.thesis.scorecard`.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Published", "decimals_of", "MODEL_READINGS"]

#: The readings every entry computed with the vehicle model rests on (errata records).
MODEL_READINGS = ("E6", "E7", "E8", "E9")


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
    quantity : tuple
        What railvib computes (key of the chapter module's ``compute``). Two
        entries with equal ``quantity`` print the same number twice.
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

    @property
    def key(self) -> str:
        """Identifier ``table | row | column``, unique over the scorecard."""
        return f"{self.table} | {self.row} | {self.column}"


def decimals_of(text: str) -> int:
    """Decimal places of the last printed digit of a number like ``'1.9e-6'``."""
    mant, _, exp = text.lower().partition("e")
    return len(mant.partition(".")[2]) - int(exp or 0)
