"""Every notebook of the book executes from scratch, within its budget, and
its checked cells print what is stored in git.

The notebooks are executed by ``tools/notebooks.py`` (the executor the book
build uses; one test per notebook, so ``pytest -n 2`` runs two at a time).
An execution of the same inputs that already succeeded in this checkout
(``_build/executed``, e.g. by ``dev.py book`` in the same CI run) is reused;
a fresh clone executes everything. Cells tagged ``nbval-check-output`` are
compared with their stored outputs by nbval's rule (text, not images).
"""

import pytest

from conftest import load_tool

nbtools = load_tool("notebooks")


@pytest.mark.notebook
@pytest.mark.parametrize("nb_path", nbtools.notebooks(), ids=lambda p: p.stem)
def test_notebook(nb_path):
    record = nbtools.ensure_executed(nb_path)
    executed = nbtools.EXECUTED / nb_path.name
    assert record["status"] == "ok", (
        f"{nb_path.name} failed in cell {record['cell']}: {record['error']} "
        f"(executed copy: {executed})")
    assert record["seconds"] <= nbtools.budget(nb_path), (
        f"{nb_path.name} took {record['seconds']:.0f} s, budget {nbtools.budget(nb_path):.0f} s")
    assert not nbtools.error_outputs(executed)
    differences = nbtools.checked_differences(nb_path, executed)
    assert not differences, "checked outputs differ from the stored ones:\n" + "\n".join(differences)
