"""What the reader of a rerun sees (issue 29): ``dev.py run``'s HTML page
reads offline (no script or stylesheet from the network, MathJax copied
beside it, no raw MyST roles) and its printed summary holds text, not
object reprs, with each checked block named."""

import json
import re
import warnings
from pathlib import Path

import pytest

from conftest import load_tool

ROOT = Path(__file__).resolve().parents[1]
nbtools = load_tool("notebooks")

#: Chapters whose prose holds MyST roles (glue, cite, Python objects).
PAGES = sorted(p.stem for p in (ROOT / "chapters").glob("*.ipynb")
               if re.search(r"\{(?:glue|cite|func|class|mod)[^}]*\}`", p.read_text()))
REPRS = ("Text(", "<matplotlib.", "<Figure size", "<IPython.core.display.")


def offline_problems(html_path: Path) -> list:
    """What keeps an HTML page from reading offline as the book does."""
    page = Path(html_path).read_text(encoding="utf-8")
    problems = []
    for tag in re.findall(r"<(?:script|link)\b[^>]*>", page):
        if re.search(r"""(?:src|href)\s*=\s*["']?(?:https?:)?//""", tag):
            problems.append(f"network reference {tag}")
    scripts = re.findall(r"""<script\b[^>]*\bsrc=["']([^"']*tex-chtml\.js)["']""", page)
    if len(scripts) != 1:
        problems.append(f"{len(scripts)} MathJax scripts")
    elif not (Path(html_path).parent / scripts[0]).is_file():
        problems.append(f"MathJax not found at {scripts[0]}")
    # the prose as the reader sees it: no scripts, styles or code (<pre>), no tags
    text = re.sub(r"<(script|style|pre)\b.*?</\1>", "", page, flags=re.S)
    text = re.sub(r"<[^>]+>", "", text)
    for raw in re.findall(r"\{(?:cite|glue)(?::\w+)?\}|\{(?:func|class|mod|meth|attr|ref|"
                          r"numref|eq|doc|math|term)\}", text):
        problems.append(f"raw role {raw!r}")
    return problems


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """Every page with roles, rendered from its stored outputs; rendering
    warns of nothing (nbconvert warns of the glue outputs' papermill mime
    type unless they are left out, as the book leaves them out)."""
    out = tmp_path_factory.mktemp("pages")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return {stem: nbtools.render_html(ROOT / "chapters" / f"{stem}.ipynb",
                                          out / stem / f"{stem}.html", out / "_static")
                for stem in PAGES}


def test_the_pages_with_roles_are_found():
    assert {"ch3_assessment", "ch6_active_suspension", "benchmark"} <= set(PAGES)


@pytest.mark.parametrize("stem", PAGES)
def test_page_of_a_stored_chapter_reads_offline(pages, stem):
    assert offline_problems(pages[stem]) == []


def test_roles_are_written_out(pages):
    ch3 = pages["ch3_assessment"].read_text(encoding="utf-8")
    assert "(Zheng, n.d.)" in ch3                       # {cite:p}`thesis`
    assert "[thesis: not computed]" not in ch3
    labels = {"thesis": ("Zheng", "n.d.")}
    assert nbtools.render_roles("{cite:t}`thesis` and {cite:p}`thesis,nobody`", {}, labels) == \
        "Zheng (n.d.) and (Zheng, n.d.; [nobody])"
    assert nbtools.render_roles("{func}`~railvib.assess.rms` {math}`x^2` "
                                "{glue:text}`v:.2f` {ref}`the page <page>`",
                                {"v": "3.14159"}, labels) == "`rms` $x^2$ 3.14 the page"


@pytest.mark.filterwarnings("ignore:Your element with mimetype")
def test_offline_check_catches_a_cdn_page(tmp_path):
    """The check above is not vacuous: nbconvert's own page fails it."""
    from nbconvert import HTMLExporter
    page = tmp_path / "cdn.html"
    page.write_text(HTMLExporter().from_filename(str(ROOT / "chapters" / "ch4_model.ipynb"))[0])
    problems = offline_problems(page)
    assert any("network reference" in p and "mathjax" in p.lower() for p in problems)
    assert any("{cite:p}" in p for p in problems)


def test_mathjax_is_copied_once_per_folder(tmp_path):
    script = nbtools.install_mathjax(tmp_path / "mathjax")
    assert script.is_file() and (tmp_path / "mathjax" / "output/chtml/fonts/woff-v2").is_dir()
    stamp = script.stat().st_mtime_ns
    assert nbtools.install_mathjax(tmp_path / "mathjax") == script
    assert script.stat().st_mtime_ns == stamp


@pytest.mark.parametrize("stem", sorted(p.stem for p in (ROOT / "chapters").glob("ch*_*.ipynb")))
def test_summary_has_no_reprs(dev, stem):
    lines = dev.summary(ROOT / "chapters" / f"{stem}.ipynb", max_lines=10_000)
    assert lines
    bad = [line for line in lines if line.strip().startswith(REPRS)]
    assert not bad, bad


def test_summary_names_its_tables(dev):
    lines = dev.summary(ROOT / "chapters" / "ch8_centralized.ipynb", max_lines=10_000)
    blocks = [i for i, line in enumerate(lines) if "without piezo  Vert. Acce. centre" in line]
    assert len(blocks) >= 2
    assert [lines[i - 1].strip() for i in blocks[:2]] == ["Table 8.1:", "Table 8.2:"]
    # a displayed Markdown banner is shown as its text
    assert any(line.strip().startswith("**Your run is at the thesis's conditions**")
               for line in lines)


def velocity_psd_level(notebook):
    nb = json.loads(Path(notebook).read_text())
    text = "".join("".join(o.get("text", "")) for c in nb["cells"] if c["cell_type"] == "code"
                   for o in c.get("outputs", []))
    return float(re.search(r"velocity PSD level \(3\.9\):\s+(\S+)", text).group(1))


@pytest.mark.slow
def test_rerun_chapter_3_end_to_end(dev, tmp_path, capfd):
    """Chapter 3 (the cheapest rerun) at 250 km/h with a 200 s record,
    through the command: the track velocity PSD (3.9) scales with the speed,
    the page reads offline, the summary is text."""
    dev.main(["run", "3", "-p", "speed_kmh", "250", "-p", "record_length=200",
              "--out", str(tmp_path)])
    printed, errors = capfd.readouterr()
    out = tmp_path / "ch3_assessment-speed_kmh=250.0_record_length=200.0"
    notebook, html = out / "ch3_assessment.ipynb", out / "ch3_assessment.html"
    assert f"notebook: {notebook}" in printed and f"html:     {html}" in printed
    # thesis conditions: 5.4283e-04 (m/s)^2/Hz at 198 km/h; linear in speed
    assert velocity_psd_level(notebook) == pytest.approx(5.4283e-4 * 250 / 198, rel=1e-3)
    page = html.read_text()
    assert "velocity PSD level (3.9):  6.8539e-04" in page
    assert offline_problems(html) == []
    assert (tmp_path / "_static" / "mathjax" / "tex-chtml.js").is_file()   # shared by runs
    summary = printed.split("summary:\n", 1)[1].splitlines()
    assert summary[0].strip().startswith("your run")
    assert any("time domain (seeded record)" in line for line in summary)
    assert not [line for line in summary if line.strip().startswith(REPRS)]
    assert "papermill.record" not in errors and "Warning" not in errors
