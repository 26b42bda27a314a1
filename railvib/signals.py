"""Looking up named signals of a ``control.StateSpace``."""

from __future__ import annotations

__all__ = ["indices", "output_indices", "input_indices"]


def indices(labels, names, what: str = "signals") -> list[int]:
    """Positions of ``names`` in ``labels``; ``KeyError`` naming the missing ones."""
    labels = list(labels)
    missing = [n for n in names if n not in labels]
    if missing:
        raise KeyError(f"{what} {missing} not found; available: {labels}")
    return [labels.index(n) for n in names]


def output_indices(sys, names) -> list[int]:
    """Rows of the outputs ``names`` of ``sys``."""
    return indices(sys.output_labels, names, "outputs")


def input_indices(sys, names) -> list[int]:
    """Columns of the inputs ``names`` of ``sys``."""
    return indices(sys.input_labels, names, "inputs")
