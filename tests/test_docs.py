"""The project's documentation says what the code does.

(a) Parameters: in every public function, class and method of ``railvib``
whose numpydoc docstring has a ``Parameters`` section, each name documented
there is a parameter of its signature, and each parameter of its signature
is documented (``self``/``cls`` and ``*args``/``**kwargs`` apart; a name
documented for a function taking ``**kwargs`` may be one of those keywords).
The idea is python-control's ``control/tests/docstrings_test.py``; the
docstrings are read by the small parser below (numpydoc is not in the lock).

(b) The front door: README.md is at most 100 lines and keeps the two
commands CI runs (``.ci/run``); LICENSE is the MIT licence pyproject.toml
names; CITATION.cff is valid CFF 1.2.0 citing the software at pyproject's
version and the thesis as references.bib records it.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
import re
import tomllib
from pathlib import Path

import pytest
import yaml

import railvib

ROOT = Path(__file__).resolve().parents[1]
SECTIONS = ("Parameters", "Other Parameters")


# ----------------------------------------------------------- (a) parameters

def documented_parameters(doc: str) -> list[str] | None:
    """Names in the ``Parameters`` (and ``Other Parameters``) sections of a
    numpydoc docstring, in order; None when it has no such section.

    A name line sits at the section's own indentation: ``name : type``,
    ``name1, name2 : type`` or ``name`` alone (``*args``, ``**kwargs`` are
    given without their stars). The section ends at the next underlined
    heading or at text indented less than it.
    """
    lines = inspect.cleandoc(doc).splitlines()
    underline = re.compile(r"-{3,}")

    def heading(i: int) -> bool:
        return i + 1 < len(lines) and bool(underline.fullmatch(lines[i + 1].strip())) \
            and bool(lines[i].strip())

    names, found, i = [], False, 0
    while i < len(lines):
        if heading(i) and lines[i].strip() in SECTIONS:
            found = True
            base = len(lines[i]) - len(lines[i].lstrip())
            i += 2
            while i < len(lines):
                line = lines[i]
                indent = len(line) - len(line.lstrip())
                if line.strip() and (indent < base or (indent == base and heading(i))):
                    break
                if line.strip() and indent == base:
                    head = line.split(" : ")[0] if " : " in line else line
                    names += [n.strip().lstrip("*") for n in head.split(",") if n.strip()]
                i += 1
            continue
        i += 1
    return names if found else None


def _modules():
    yield railvib
    for info in pkgutil.walk_packages(railvib.__path__, "railvib."):
        if not info.name.endswith("__main__"):
            yield importlib.import_module(info.name)


def _documented_objects():
    """``{qualified name: callable}`` of every public function, class and
    method defined in ``railvib`` whose docstring has a Parameters section
    (cached functions unwrapped)."""
    found = {}
    for mod in _modules():
        for name, obj in vars(mod).items():
            if name.startswith("_"):
                continue
            obj = inspect.unwrap(obj) if callable(obj) else obj
            if getattr(obj, "__module__", None) != mod.__name__:
                continue
            targets = []
            if inspect.isfunction(obj):
                targets.append((name, obj))
            elif inspect.isclass(obj):
                targets.append((name, obj))
                for attr, member in vars(obj).items():
                    if attr.startswith("_") and attr != "__init__":
                        continue
                    if isinstance(member, (staticmethod, classmethod)):
                        member = member.__func__
                    if isinstance(member, property):
                        continue
                    member = inspect.unwrap(member) if callable(member) else member
                    if inspect.isfunction(member):
                        targets.append((f"{name}.{attr}", member))
            for qual, target in targets:
                doc = target.__doc__
                if doc and documented_parameters(doc) is not None:
                    found[f"{mod.__name__}.{qual}"] = target
    return found


DOCUMENTED = _documented_objects()


def _source_sections():
    """``module.qualname`` of every public def/class of the package's source
    whose docstring has a Parameters section (read with ast, nothing imported)."""
    found = set()
    for path in sorted((ROOT / "railvib").rglob("*.py")):
        rel = path.relative_to(ROOT).with_suffix("")
        module = ".".join(rel.parts[:-1] if rel.name == "__init__" else rel.parts)

        def visit(node, prefix):
            for child in ast.iter_child_nodes(node):
                if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                    public = not child.name.startswith("_") or child.name == "__init__"
                    doc = ast.get_docstring(child)
                    if public and doc and documented_parameters(doc) is not None:
                        found.add(f"{module}.{prefix}{child.name}")
                    if isinstance(child, ast.ClassDef) and public:
                        visit(child, f"{prefix}{child.name}.")
        visit(ast.parse(path.read_text()), "")
    return found


def test_parser_reads_numpydoc_sections():
    doc = """Summary.

    Parameters
    ----------
    a, b : int
        Two of them.
    c
        No type.
    **kwargs
        Passed on.

    Other Parameters
    ----------------
    d : float, optional
        Rarely needed.

    Returns
    -------
    x : float
        Not a parameter.
    """
    assert documented_parameters(doc) == ["a", "b", "c", "kwargs", "d"]
    assert documented_parameters("Summary.\n\nReturns\n-------\nint\n") is None


def test_every_parameters_section_is_checked():
    """The import-based walk sees every docstring with a Parameters section
    that the source has (none hidden behind a decorator or a re-export)."""
    assert len(DOCUMENTED) > 100
    missing = _source_sections() - set(DOCUMENTED)
    assert not missing, sorted(missing)


@pytest.mark.parametrize("qualname", sorted(DOCUMENTED))
def test_documented_parameters_match_the_signature(qualname):
    target = DOCUMENTED[qualname]
    names = documented_parameters(target.__doc__)
    params = [p for p in inspect.signature(target).parameters.values()
              if p.name not in ("self", "cls")]
    in_signature = {p.name for p in params}
    takes_kwargs = any(p.kind is p.VAR_KEYWORD for p in params)
    unknown = [n for n in names if n not in in_signature and not takes_kwargs]
    undocumented = [p.name for p in params if p.name not in names
                    and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    duplicated = sorted({n for n in names if names.count(n) > 1})
    assert not (unknown or undocumented or duplicated), (
        f"{qualname}: documented but not in the signature {unknown}, "
        f"in the signature but not documented {undocumented}, documented twice {duplicated}")


# --------------------------------------------------------- (b) front door

def _pyproject():
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def test_readme_is_short_and_keeps_the_two_commands():
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 100
    blocks = re.findall(r"^```[^\n]*\n(.*?)^```", text, re.S | re.M)
    commands = [line.split("#")[0].strip() for b in blocks for line in b.splitlines()]
    assert "python3 dev.py book" in commands and "python3 dev.py test" in commands
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert "python3 dev.py book" in ci and "python3 dev.py test" in ci
    assert "--out _build/benchmark-report/" in text


def test_readme_links_resolve():
    """Every relative link and image of README.md and CONTRIBUTING.md names a
    file of the checkout (no network reference)."""
    for name in ("README.md", "CONTRIBUTING.md", "benchmarks/README.md"):
        path = ROOT / name
        for target in re.findall(r"\]\(([^)\s]+)\)", path.read_text()):
            assert "://" not in target, (name, target)
            assert (path.parent / target.split("#")[0]).exists(), (name, target)


def test_readme_figure_is_small():
    figure = ROOT / "docs" / "readme-figure.png"
    assert figure.exists() and figure.stat().st_size < 100_000


def test_license_is_the_mit_licence_pyproject_names():
    assert _pyproject()["license"] == "MIT"
    text = (ROOT / "LICENSE").read_text()
    assert text.startswith("MIT License")
    assert "Copyright (c) 2026 the railvib authors" in text
    assert "THE SOFTWARE IS PROVIDED \"AS IS\"" in text


def _bib_thesis() -> dict:
    entry = re.search(r"@phdthesis\{thesis,(.*?)\n\}", (ROOT / "references.bib").read_text(), re.S)
    return dict(re.findall(r"(\w+)\s*=\s*\{(.*?)\},?\n", entry.group(1) + "\n"))


def test_citation_file_is_valid_cff():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    for key in ("cff-version", "message", "title", "authors"):       # required by CFF 1.2.0
        assert cff.get(key), key
    assert cff["cff-version"] == "1.2.0"
    assert cff["type"] == "software" and cff["title"] == "railvib"
    assert cff["version"] == _pyproject()["version"]
    assert cff["license"] == _pyproject()["license"]
    assert cff["authors"] == [{"name": "the railvib authors"}]
    theses = [r for r in cff["references"] if r["type"] == "thesis"]
    assert len(theses) == 1
    thesis, bib = theses[0], _bib_thesis()
    for key in ("type", "title", "authors"):                         # required of a reference
        assert thesis.get(key), key
    assert thesis["title"] == bib["title"]
    family, given = (s.strip() for s in bib["author"].split(","))
    assert thesis["authors"] == [{"family-names": family, "given-names": given}]
    assert thesis["institution"]["name"] == bib["school"]
    assert thesis["thesis-type"] == "PhD"
