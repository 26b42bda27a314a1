"""The headline quoted in README.md and chapters/intro.md is the live one."""

import re
from pathlib import Path

import pytest

from railvib.thesis import scorecard

ROOT = Path(__file__).resolve().parents[1]


def _quoted(path: Path) -> str:
    lines = path.read_text().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("> ") and "predictions within" in l)
    block = []
    for line in lines[start:]:
        if not line.startswith(">"):
            break
        block.append(line[1:].strip())
    return re.sub(r"\s+", " ", " ".join(block)).strip()


@pytest.mark.parametrize("name", ["README.md", "chapters/intro.md"])
def test_quoted_headline_is_current(name):
    assert _quoted(ROOT / name) == scorecard.format_headline(), (
        f"{name}: update the quoted headline from 'python -m railvib scorecard --summary'")
