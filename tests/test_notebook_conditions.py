"""Cells checked against the thesis compute at the thesis's conditions.

A cell tagged ``nbval-check-output`` is compared with the output stored in
git (``tests/test_notebooks.py``) and ``dev.py run`` presents it as "checked
against the thesis (always at the thesis's conditions)". So it must not
depend on a knob: it may not read a name assigned in the parameters cell
(the cell tagged ``parameters``), nor a name assigned from one, followed
through the notebook's code cells in order (``p = operating_point(speed_kmh)``
makes ``p`` a knob's value, ``table = f(p)`` makes ``table`` one, and so on).
A clean reassignment (``p = thesis_defaults()``) ends the dependence.

The analysis is static (``ast``) and deliberately simple: it follows
assignments, augmented assignments, ``for`` and ``with`` targets, item and
attribute assignments (``d[k] = knob`` taints ``d``), and functions whose body
or defaults read a knob-derived name; it does not follow mutation through
method calls. A loop body is followed twice, so that a value carried round
the loop is seen.
"""

import ast
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = ROOT / "chapters"
PARAMETERS, CHECKED = "parameters", "nbval-check-output"


def _tags(cell) -> list:
    return cell.get("metadata", {}).get("tags", [])


def _source(cell) -> str:
    src = cell["source"]
    text = src if isinstance(src, str) else "".join(src)
    # IPython magics and shell escapes are not Python
    return "\n".join(line for line in text.splitlines() if not line.lstrip().startswith(("%", "!")))


def _bound(target) -> set:
    """Names a target binds (``x``, ``a, b``, ``*rest``) or changes in place (``x[i]``, ``x.a``)."""
    if isinstance(target, ast.Name):
        return {target.id}
    if isinstance(target, (ast.Tuple, ast.List)):
        return set().union(set(), *(_bound(t) for t in target.elts))
    if isinstance(target, ast.Starred):
        return _bound(target.value)
    if isinstance(target, (ast.Subscript, ast.Attribute)):
        return _bound(target.value)
    return set()


def _rebinds(target) -> bool:
    """Assigning to ``target`` replaces whole names (not ``x[i] = ...``)."""
    if isinstance(target, ast.Name):
        return True
    if isinstance(target, (ast.Tuple, ast.List)):
        return all(_rebinds(t) for t in target.elts)
    if isinstance(target, ast.Starred):
        return _rebinds(target.value)
    return False


def _reads(node) -> set:
    """Free names a node reads: every loaded name less those bound inside it
    by comprehensions and as arguments of lambdas and functions."""
    loads = {n.id for n in ast.walk(node) if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load)}
    local = set()
    for n in ast.walk(node):
        if isinstance(n, ast.comprehension):
            local |= _bound(n.target)
        elif isinstance(n, (ast.Lambda, ast.FunctionDef, ast.AsyncFunctionDef)):
            a = n.args
            local |= {x.arg for x in a.posonlyargs + a.args + a.kwonlyargs}
            local |= {x.arg for x in (a.vararg, a.kwarg) if x is not None}
    return loads - local


class _Flow:
    """Knob values followed through a notebook's code cells in execution order."""

    def __init__(self, knobs):
        self.tainted = set(knobs)
        self.problems = []          # (cell index, line, names read)
        self.cell, self.checked = None, False

    def read(self, node, line) -> bool:
        names = _reads(node) & self.tainted
        if names and self.checked:
            self.problems.append((self.cell, line, tuple(sorted(names))))
        return bool(names)

    def bind(self, targets, dirty):
        names = set().union(set(), *(_bound(t) for t in targets))
        if dirty:
            self.tainted |= names
        elif all(_rebinds(t) for t in targets):
            self.tainted -= names

    def run(self, stmts):
        for s in stmts:
            line = s.lineno
            if isinstance(s, ast.Assign):
                self.bind(s.targets, self.read(s.value, line))
            elif isinstance(s, ast.AugAssign):
                self.bind([s.target], self.read(s.value, line) | self.read(s.target, line))
            elif isinstance(s, ast.AnnAssign):
                if s.value is not None:
                    self.bind([s.target], self.read(s.value, line))
            elif isinstance(s, (ast.For, ast.AsyncFor)):
                self.bind([s.target], self.read(s.iter, line))
                self.run(s.body); self.run(s.body); self.run(s.orelse)
            elif isinstance(s, ast.While):
                self.read(s.test, line)
                self.run(s.body); self.run(s.body); self.run(s.orelse)
            elif isinstance(s, ast.If):
                self.read(s.test, line)
                self.run(s.body); self.run(s.orelse)
            elif isinstance(s, (ast.With, ast.AsyncWith)):
                for item in s.items:
                    dirty = self.read(item.context_expr, line)
                    if item.optional_vars is not None:
                        self.bind([item.optional_vars], dirty)
                self.run(s.body)
            elif isinstance(s, ast.Try):
                self.run(s.body)
                for handler in s.handlers:
                    self.run(handler.body)
                self.run(s.orelse); self.run(s.finalbody)
            elif isinstance(s, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                # a function that reads a knob-derived global (or has one as a default) computes from it
                self.bind([ast.Name(s.name, ast.Store())], self.read(s, line))
            elif isinstance(s, (ast.Import, ast.ImportFrom)):
                self.bind([ast.Name((a.asname or a.name).split(".")[0], ast.Store()) for a in s.names],
                          False)
            else:                   # expressions, assert, return, del, ...: reads only
                self.read(s, line)


def knob_reads(nb: dict) -> list[tuple[int, int, tuple]]:
    """``(cell index, line, names)`` for every statement of a cell tagged
    ``nbval-check-output`` that reads a knob or a value computed from one;
    empty for a notebook without a parameters cell."""
    cells = nb["cells"]
    params = [c for c in cells if c["cell_type"] == "code" and PARAMETERS in _tags(c)]
    if not params:
        return []
    knobs = set()
    for s in ast.parse(_source(params[0])).body:
        if isinstance(s, ast.Assign):
            knobs |= set().union(*(_bound(t) for t in s.targets))
        elif isinstance(s, (ast.AnnAssign, ast.AugAssign)):
            knobs |= _bound(s.target)
    flow = _Flow(knobs)
    for index, cell in enumerate(cells):
        if cell["cell_type"] != "code" or cell is params[0]:
            continue
        flow.cell, flow.checked = index, CHECKED in _tags(cell)
        flow.run(ast.parse(_source(cell)).body)
    return list(dict.fromkeys(flow.problems))


def _chapters() -> list[Path]:
    """Every chapter notebook with a parameters cell (ch3-ch10, explore)."""
    out = []
    for path in sorted(CHAPTERS.glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        if any(c["cell_type"] == "code" and PARAMETERS in _tags(c) for c in nb["cells"]):
            out.append(path)
    return out


def test_the_chapters_with_knobs_are_found():
    stems = {p.stem for p in _chapters()}
    assert {"ch3_assessment", "ch4_model", "ch5_actuators", "ch6_active_suspension",
            "ch7_decentralized", "ch8_centralized", "ch9_conclusions", "ch10_beyond",
            "explore"} <= stems


@pytest.mark.parametrize("nb_path", _chapters(), ids=lambda p: p.stem)
def test_checked_cells_do_not_read_knobs(nb_path):
    nb = json.loads(nb_path.read_text(encoding="utf-8"))
    problems = knob_reads(nb)
    assert not problems, (
        f"{nb_path.name}: cells tagged {CHECKED} read knob-derived names (cell, line, names): "
        f"{problems}; compute them at the thesis's conditions (the chapter's your_run() with no "
        "arguments, rerun.operating_point(), thesis_defaults()) or remove the tag")


# ------------------------------------------------------- the analysis itself

def _nb(*cells):
    """A notebook from ``(tags, source)`` pairs (all code cells)."""
    return {"cells": [{"cell_type": "code", "metadata": {"tags": list(tags)}, "source": src}
                      for tags, src in cells]}


def test_a_knob_read_directly_is_found():
    nb = _nb((["parameters"], "speed_kmh = 198.0\n"), ([CHECKED], "print(speed_kmh)\n"))
    assert knob_reads(nb) == [(1, 1, ("speed_kmh",))]


def test_a_knob_is_followed_through_assignments_across_cells():
    nb = _nb((["parameters"], "speed_kmh = 198.0\nseed = 0\n"),
             ([], "p = operating_point(speed_kmh)\n"),
             ([], "table = compute(p, cal)\nrows = [r for r in table]\n"),
             ([CHECKED], "x = 1\nprint(rows[0])\n"))
    assert knob_reads(nb) == [(3, 2, ("rows",))]


def test_loops_items_and_functions_carry_a_knob():
    nb = _nb((["parameters"], "n_modes = 2\n"),
             ([], "for n in range(n_modes):\n    last = n\n"),
             ([], "d = {}\nd['k'] = n_modes\n"),
             ([], "def f():\n    return n_modes\n"),
             ([CHECKED], "print(last)\n"), ([CHECKED], "print(d)\n"), ([CHECKED], "f()\n"))
    assert [problem[0] for problem in knob_reads(nb)] == [4, 5, 6]


def test_a_clean_reassignment_ends_the_dependence():
    nb = _nb((["parameters"], "speed_kmh = 300.0\n"),
             ([], "p = operating_point(speed_kmh)\n"),
             ([], "p = thesis_defaults()\n"),
             ([CHECKED], "print(p)\n"),
             ([CHECKED], "q = operating_point()\nprint(q, [x for x in range(3)])\n"),
             ([CHECKED], "def g(speed_kmh):\n    return speed_kmh\nprint(g(198.0))\n"))
    assert knob_reads(nb) == []


def test_unchecked_cells_may_read_knobs_and_notebooks_without_knobs_pass():
    nb = _nb((["parameters"], "seed = 1\n"), ([], "print(seed)\n"), (["your-run"], "seed + 1\n"))
    assert knob_reads(nb) == []
    assert knob_reads(_nb(([CHECKED], "print(speed_kmh)\n"))) == []
