"""Shared fixtures.

Printed thesis numbers come from the thesis layer only (``printed`` looks
entries up by :attr:`railvib.thesis.printed.Published.key` and judges a value
by the scorecard's own rule); calibrated constants from ``cal``
(:func:`railvib.thesis.calibrations.thesis`).
"""

import importlib.util
from pathlib import Path

import pytest

from railvib.model import vehicle
from railvib.params import thesis_defaults
from railvib.thesis import calibrations, scorecard


ROOT = Path(__file__).resolve().parents[1]


def load_tool(name: str):
    """``tools/<name>.py`` (or ``dev.py`` for "dev") as a module."""
    path = ROOT / "dev.py" if name == "dev" else ROOT / "tools" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"railvib_tool_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "slow: takes tens of seconds (still runs by default; deselect with "
        "-m 'not slow')")
    config.addinivalue_line(
        "markers", "notebook: executes a chapter notebook (deselect with -m 'not notebook')")


def _nbval(item) -> bool:
    """A cell of a notebook collected by nbval (``--nbval-lax``)."""
    return item.path.suffix == ".ipynb"


def pytest_collection_modifyitems(config, items):
    """Notebook executions first, longest first: with ``-n 2`` they start at
    once and the unit tests fill the workers around them.

    nbval's cells of one notebook share a kernel and run in order, so each
    notebook is one xdist group (``--dist loadgroup`` sends a group to one
    worker); they are marked ``notebook`` too, and their notebooks are
    ordered by the executor's budgets, longest first (``tools/notebooks.py``).
    """
    budget = load_tool("notebooks").budget
    for item in items:
        if _nbval(item):
            item.add_marker(pytest.mark.notebook)
            item.add_marker(pytest.mark.xdist_group(item.path.name))
    nb = [i for i in items if i.get_closest_marker("notebook") and not _nbval(i)]
    cells = sorted((i for i in items if _nbval(i)), key=lambda i: (-budget(i.path), i.path.name))
    rest = [i for i in items if not i.get_closest_marker("notebook")]
    items[:] = nb + cells + rest


@pytest.fixture(scope="session")
def dev():
    """The repository's dev.py as a module (its run/lab/book helpers)."""
    return load_tool("dev")


@pytest.fixture(scope="session")
def p():
    return thesis_defaults()


@pytest.fixture(scope="session")
def rigid(p):
    return vehicle(p, flexible=False)


@pytest.fixture(scope="session")
def flexible(p):
    return vehicle(p, flexible=True, n_modes=2)


@pytest.fixture(scope="session")
def cal():
    """The book's calibrated constants (fitted once, ~3 s)."""
    return calibrations.thesis()


class Printed:
    """The printed entries of the scorecard, by key, and the scorecard's rule.

    ``printed[key]`` is the :class:`~railvib.thesis.printed.Published` entry;
    ``printed.value(key)`` its printed value; ``printed.select(table, row=...,
    column=..., output=...)`` the entries of a table in thesis order;
    ``printed.judge(entry, value)`` a row-like dict with ``status`` ``ok`` /
    ``miss`` (``erratum`` for an entry that names one) under
    :func:`railvib.thesis.scorecard.allowed_deviation`, with the stored
    dependencies deciding the tolerance band.
    """

    def __init__(self):
        self.entries = scorecard.published()
        self.by_key = {e.key: e for e in self.entries}
        self.deps = scorecard.stored_dependencies()

    def __getitem__(self, key):
        return self.by_key[key]

    def value(self, key):
        return self.by_key[key].thesis

    def select(self, table, row=None, column=None, output=None):
        return [e for e in self.entries if e.table == table
                and (row is None or e.row == row)
                and (column is None or e.column == column)
                and (output is None or e.quantity[-1] == output)]

    def one(self, table, row=None, column=None, output=None):
        (e,) = self.select(table, row, column, output)
        return e

    def allowed(self, entry, value=None):
        return scorecard.allowed_deviation(entry, value)

    def within(self, entry, value):
        return abs(float(value) - entry.thesis) <= self.allowed(entry, value)

    def judge(self, entry, value):
        value = float(value)
        if entry.erratum is not None:
            status = "erratum"
        else:
            status = "ok" if self.within(entry, value) else "miss"
        return {"key": entry.key, "table": entry.table, "row": entry.row,
                "column": entry.column, "thesis": entry.thesis, "reproduced": value,
                "relative": value / entry.thesis - 1 if entry.thesis else None,
                "allowed": self.allowed(entry, value), "status": status}


@pytest.fixture(scope="session")
def lmi(p, cal):
    """The mixed H2/H-infinity LMI of section 8.5 on the sampled model with the
    piezo inputs (configuration 3), shared by the constrained and real-time MPC tests."""
    from railvib.controllers import mpc
    return mpc.MixedLMI(mpc.discrete_model(p, cal.piezo(), cal.configuration(3)))


@pytest.fixture(scope="session")
def bounds(lmi):
    """The input and deflection bounds of the constrained laws for :func:`lmi`."""
    from railvib.controllers import mpc_constrained as mc
    return mc.constraint_bounds(lmi)


@pytest.fixture(scope="session")
def printed():
    return Printed()
