"""The examples in the package's docstrings run and print what they show.

Every module of ``railvib`` is run through :mod:`doctest` (ellipsis and
whitespace-normalised comparison); a module whose examples fail, or an
example whose output drifted from the code, fails here.
"""

import doctest
import importlib
import pkgutil

import pytest

import railvib

MODULES = sorted(m.name for m in pkgutil.walk_packages(railvib.__path__, "railvib.")
                 if not m.name.endswith("__main__"))


def test_the_package_has_examples():
    total = sum(len(doctest.DocTestFinder().find(importlib.import_module(name)))
                for name in MODULES)
    assert total > 50


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), report=False,
                             optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples of {name} failed"
