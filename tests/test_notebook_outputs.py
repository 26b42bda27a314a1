"""No stored notebook shows a stray return value.

A cell whose last line is ``fig.suptitle(...)``, ``ax.legend(...)`` or a call
returning a Figure or an Axes shows that value's repr above the figure
(``Text(0.5, 0.98, ...)``, ``<matplotlib.legend.Legend at 0x...>``). The
outputs kept in git are those the book shows, so they are checked here, with
the prefixes ``.ci/check_book.py`` fails on in the built pages
(``STRAY_PREFIXES``). An output's ``text/plain`` counts only when it is what
a reader sees: a figure's or a table's ``text/plain`` (``<Figure size ...>``
beside its PNG) is a fallback no page shows. The plain-text form of rich
Markdown or HTML outputs is what a text reader of the stored notebook (or of
a run's summary) sees, so it must not be IPython's object repr either
(:mod:`railvib.display`).
"""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "chapters").glob("*.ipynb"))


def _check_book():
    spec = importlib.util.spec_from_file_location("check_book", ROOT / ".ci" / "check_book.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


PREFIXES = _check_book().STRAY_PREFIXES


def shown_texts(output: dict) -> list[str]:
    """The text a reader sees of one output: a stream's text, or the
    ``text/plain`` of a result that has no richer representation."""
    if output.get("output_type") == "stream":
        return ["".join(output.get("text", ""))]
    data = output.get("data", {})
    if output.get("output_type") in ("execute_result", "display_data") and "text/plain" in data:
        if set(data) == {"text/plain"} or not set(data) & {"image/png", "image/jpeg", "image/svg+xml"}:
            return ["".join(data["text/plain"])]
    return []


def stray_outputs(nb_path: Path) -> list[str]:
    """``"cell N: <text>"`` for every shown output starting with a stray prefix."""
    nb = json.loads(nb_path.read_text(encoding="utf-8"))
    return [f"cell {i}: {text.strip()[:80]}"
            for i, cell in enumerate(nb["cells"]) for out in cell.get("outputs", [])
            for text in shown_texts(out) if text.lstrip().startswith(PREFIXES)]


def test_the_rule_finds_a_stray_value_and_ignores_a_figures_fallback():
    suptitle = {"output_type": "execute_result",
                "data": {"text/plain": "Text(0.5, 0.98, 'at 198 km/h')"}}
    figure = {"output_type": "display_data",
              "data": {"image/png": "iVBOR", "text/plain": "<Figure size 640x480 with 1 Axes>"}}
    legend = {"output_type": "execute_result",
              "data": {"text/plain": "<matplotlib.legend.Legend at 0x7f63>"}}
    assert [t.lstrip().startswith(PREFIXES) for o in (suptitle, figure, legend)
            for t in shown_texts(o)] == [True, True]
    markdown = {"output_type": "display_data",
                "data": {"text/markdown": "**x**", "text/plain": "<IPython.core.display.Markdown object>"}}
    ours = {"output_type": "display_data", "data": {"text/markdown": "**x**", "text/plain": "**x**"}}
    assert [t.lstrip().startswith(PREFIXES) for o in (markdown, ours) for t in shown_texts(o)] \
        == [True, False]


@pytest.mark.parametrize("nb_path", NOTEBOOKS, ids=lambda p: p.stem)
def test_no_stored_output_is_a_stray_return_value(nb_path):
    found = stray_outputs(nb_path)
    assert not found, (f"{nb_path.name} shows return values (end the cell with ';' or assign "
                       "the value):\n" + "\n".join(found))
