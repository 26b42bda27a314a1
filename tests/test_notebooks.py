"""Every notebook of the book executes from scratch with the book's executor,
within its budget, and shows no error.

What this adds to nbval (``python3 dev.py test`` also runs ``pytest
--nbval-lax`` on every notebook, which executes each notebook again and
compares the cells tagged ``nbval-check-output`` with the outputs stored in
git; that comparison is nbval's alone):

* the execution is the book's (``tools/notebooks.py``: one kernel per
  notebook in its own process, ``skip-execution`` cells skipped), and one
  that already succeeded for the same inputs in this checkout
  (``_build/executed``, e.g. by ``dev.py book`` in the same CI run) is
  reused;
* each notebook's time budget (``BUDGET_S``), from kernel start to its last
  cell;
* a failure names the cell and the executed copy to open, and an error
  output saved anywhere in the notebook fails it.

One test per notebook, so ``pytest -n 2`` runs two at a time.
"""

from pathlib import Path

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


def _notebook_with_failing_cell(path):
    import nbformat
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("print('before')"),
                nbformat.v4.new_code_cell("raise ValueError('a failing chapter')"),
                nbformat.v4.new_code_cell("print('after')")]
    # a stale output stored below the failing cell, as git would hold it
    nb.cells[2].outputs = [nbformat.v4.new_output("stream", name="stdout", text="stale\n")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nbformat.write(nb, path)
    return path


def test_a_failing_chapter_stays_failed_and_shows_nothing_stale(tmp_path):
    src = _notebook_with_failing_cell(tmp_path / "failing.ipynb")
    out = tmp_path / "executed"
    first = nbtools.execute_all([src], out, jobs=1)["failing.ipynb"]
    assert first["status"] == "error" and "a failing chapter" in first["error"]
    assert first["cell"] == 1
    executed = out / "failing.ipynb"
    assert nbtools.error_outputs(executed) == ["cell 1: ValueError: a failing chapter"]
    import json
    cells = json.loads(executed.read_text())["cells"]
    assert "".join(cells[0]["outputs"][0]["text"]) == "before\n"
    assert cells[2]["outputs"] == []                      # no stale output below the failure
    # a rebuild does not reuse a failure: it executes again and fails again
    assert nbtools.reusable(src, out) is None
    second = nbtools.execute_all([src], out, jobs=1)["failing.ipynb"]
    assert second["status"] == "error" and not second["reused"]


def test_a_cell_past_its_budget_is_stopped(tmp_path):
    import nbformat
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import time; time.sleep(60)")]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    src = tmp_path / "slow.ipynb"
    nbformat.write(nb, src)
    record = nbtools.run_child(src, tmp_path / "executed", timeout=3)
    assert record["status"] == "timeout" and record["seconds"] < 50


def test_dev_book_fails_when_a_chapter_failed_although_the_html_built(dev, monkeypatch, tmp_path):
    """dev.py book exits non-zero whenever an execution failed (the HTML is
    still built, so the page shows the error)."""
    import subprocess as sp
    calls = []
    monkeypatch.setattr(dev, "ensure_env", lambda: tmp_path / "python")
    monkeypatch.setattr(dev, "notebook_tool", lambda py, *args: calls.append(args) or 1)
    monkeypatch.setattr(dev, "stage_book", lambda source, stage: stage)
    monkeypatch.setattr(dev.subprocess, "run", lambda *a, **k: sp.CompletedProcess(a, 0))
    with pytest.raises(SystemExit) as info:
        dev.book([])
    assert info.value.code == 1 and calls and calls[0][0] == "execute"


def test_slider_cells_are_not_executed_headless():
    """ipywidgets.interact without a front end can leave the executor waiting
    (nbclient issue 312): every such cell carries skip-execution."""
    import json
    for nb_path in nbtools.notebooks():
        for cell in json.loads(nb_path.read_text())["cells"]:
            if cell["cell_type"] == "code" and "interact(" in "".join(cell["source"]):
                assert nbtools.SKIP_TAG in cell.get("metadata", {}).get("tags", []), nb_path.name


def test_parameters_are_injected_after_the_parameters_cell(tmp_path):
    import nbformat
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("speed_kmh = 198.0\nseed = 0"),
                nbformat.v4.new_code_cell("print(speed_kmh, seed)")]
    nb.cells[0].metadata["tags"] = ["parameters"]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    src = tmp_path / "p.ipynb"
    nbformat.write(nb, src)
    record = nbtools.execute_one(src, tmp_path / "out.ipynb", {"speed_kmh": 250.0, "seed": 3})
    assert record["status"] == "ok"
    cells = nbformat.read(tmp_path / "out.ipynb", as_version=4).cells
    assert cells[1].metadata["tags"] == ["injected-parameters"]
    assert "".join(cells[2].outputs[0]["text"]) == "250.0 3\n"


def test_dev_test_runs_nbval_on_every_notebook(dev, monkeypatch):
    """``dev.py test`` runs the tests and nbval on every chapter notebook in one
    pytest run, a notebook's cells kept on one worker (``--dist loadgroup``,
    tests/conftest.py groups them); arguments naming tests run only those."""
    calls = []
    monkeypatch.setattr(dev, "ensure_env", lambda: Path("python"))
    monkeypatch.setattr(dev, "run", lambda *cmd, **kw: calls.append([str(c) for c in cmd]))
    dev.test([])
    cmd = calls[-1]
    assert "--nbval-lax" in cmd and cmd[cmd.index("--dist") + 1] == "loadgroup"
    assert cmd[cmd.index("-n") + 1] == "2" and "tests" in cmd
    assert {Path(a).name for a in cmd if a.endswith(".ipynb")} == \
        {p.name for p in nbtools.notebooks()}
    dev.test(["--", "-q", "tests/test_params.py"])
    assert "--nbval-lax" not in calls[-1] and "tests/test_params.py" in calls[-1]
    dev.test(["--", "-m", "not slow"])
    assert "--nbval-lax" in calls[-1]
