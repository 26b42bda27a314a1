#!/usr/bin/env python3
"""Open every page of the built book in headless Chromium and check what a reader sees.

Fails (exit 1) if a page has
* untypeset math: a MathJax error (``mjx-merror``), or a math element that
  MathJax left without its rendered ``mjx-container``;
* a missing image: an ``<img>`` whose local file does not exist or is empty;
* a console error: an uncaught exception or failed load reported by the page;
* a reference to the network: a script, stylesheet, image, iframe or font
  loaded from ``http(s)://`` (links a reader may follow are fine);
* an error output: a traceback a cell left on the page (a chapter that
  failed to execute; a traceback in a docstring's example on an API page is
  not one), or raw ``{glue...}`` markup (a glued number missing);
* a stray return value: an output whose text starts with one of
  :data:`STRAY_PREFIXES` (``Text(0.5, 0.98, ...)`` above a figure whose
  cell ends in ``fig.suptitle(...)``, ``<matplotlib.legend.Legend at 0x...>``,
  ``<Figure size ...>``, ``<IPython.core.display.Markdown object>``): end
  the cell with ``;`` or assign the value;
* a page too tall to read: taller than :data:`MAX_HEIGHT_PX` at a window
  :data:`WINDOW_WIDTH` px wide (split it), or wider than that window (a
  wide table or line that does not scroll in its own box);
* something cut off at the right edge: a cell output or a table whose
  content is wider than its box at that window, so that part of it shows
  only after scrolling the box sideways (wrap long lines, transpose or split
  a wide table, shorten its labels); or a row of a table printed as text
  that the box wraps onto a second line (printed lines wrap at the box,
  ``_ext/static/railvib_book.css``, which garbles a text table's columns).
  Each offending element is listed with the section it is in and the start
  of its text.

The sizes are measured in the page itself: the browser opens a copy of the
page (beside it, so every relative link resolves) with a small script added
that writes the document's scroll height and width, and the elements wider
than their boxes, into attributes of ``<html>`` every 250 ms after load, and
``--dump-dom`` prints the last values once MathJax and the theme have laid
the page out. Pages in :data:`HEIGHT_ALLOWED` are measured and reported but
do not fail for their height.

Usage: ``python3 .ci/check_book.py [_build/html] [--browser PATH]``. Uses only
the standard library, so it runs with any Python 3.11+.
"""

from __future__ import annotations

import argparse
import html
import json
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

#: Window size of the measurement (px): a laptop screen.
WINDOW_WIDTH, WINDOW_HEIGHT = 1400, 1000
#: Tallest page a reader should have to scroll through (px at WINDOW_WIDTH).
MAX_HEIGHT_PX = 25_000
#: Pages measured and reported, but not failed, for their height: {page: why}.
HEIGHT_ALLOWED: dict = {}
#: How an output's text may not start: the repr of a value a cell returned
#: by accident (tests/test_notebook_outputs.py applies the same list to the
#: stored notebooks).
STRAY_PREFIXES = ("Text(", "<matplotlib.", "[<matplotlib.", "<Figure size",
                  "<IPython.core.display.", "<Axes")
#: Content this many px wider than its box counts as cut off (sub-pixel
#: rounding of table borders stays below it).
OVERFLOW_TOLERANCE_PX = 2
#: Injected before </body> of the measured copy (see the module docstring).
#: ``overflow`` lists every cell output (``div.cell_output``) and table
#: (Markdown tables sit in ``div.pst-scrollable-table-container``) with an
#: element inside it whose content is wider than its box (``scrollWidth >
#: clientWidth``), and every printed line of a text table (two or more runs
#: of several spaces between words) wider than the box that wraps it.
MEASURE_SCRIPT = r"""<script>(function () {
  var TOL = %d, canvas = document.createElement("canvas").getContext("2d");
  function clean(t) { return t.replace(/[#\u00b6]/g, "").replace(/\s+/g, " ").trim(); }
  function section(el) {
    for (var n = el; n && n !== document.body; n = n.parentElement) {
      for (var s = n.previousElementSibling; s; s = s.previousElementSibling) {
        if (/^H[1-6]$/.test(s.tagName)) return clean(s.textContent);
        var h = s.querySelectorAll ? s.querySelectorAll("h1,h2,h3,h4,h5,h6") : [];
        if (h.length) return clean(h[h.length - 1].textContent);
      }
    }
    return "";
  }
  function widest(box) {
    var worst = null, els = [box].concat(Array.prototype.slice.call(box.querySelectorAll("*")));
    els.forEach(function (e) {
      if (e.clientWidth > 0 && e.scrollWidth - e.clientWidth > TOL &&
          (!worst || e.scrollWidth - e.clientWidth > worst.scrollWidth - worst.clientWidth)) worst = e;
    });
    return worst;
  }
  function wrappedRows(pre) {
    var st = getComputedStyle(pre);
    if (!/^(pre-wrap|pre-line|break-spaces)$/.test(st.whiteSpace)) return [];
    canvas.font = st.font;
    var room = pre.clientWidth - parseFloat(st.paddingLeft) - parseFloat(st.paddingRight);
    return pre.textContent.split("\n").filter(function (line) {
      return /\S {2,}\S.*\S {2,}\S/.test(line) && canvas.measureText(line).width > room + TOL;
    });
  }
  function measure() {
    var d = document.documentElement, b = document.body || d, found = [];
    var boxes = document.querySelectorAll("div.cell_output, div.pst-scrollable-table-container");
    boxes.forEach(function (box, k) {
      var what = box.classList.contains("cell_output") ? "output" : "table";
      var e = widest(box);
      if (e) found.push({what: what, section: section(box), text: clean(box.textContent).slice(0, 60),
                         content: e.scrollWidth, box: e.clientWidth, element: e.tagName.toLowerCase()});
      box.querySelectorAll("pre").forEach(function (pre) {
        var rows = wrappedRows(pre);
        if (rows.length) found.push({what: "text table", section: section(box), rows: rows.length,
                                     text: clean(rows[0]).slice(0, 60), box: pre.clientWidth});
      });
    });
    d.setAttribute("data-railvib-height", Math.max(d.scrollHeight, b.scrollHeight));
    d.setAttribute("data-railvib-width", Math.max(d.scrollWidth, b.scrollWidth));
    d.setAttribute("data-railvib-window", window.innerWidth);
    d.setAttribute("data-railvib-overflow", JSON.stringify(found));
  }
  window.addEventListener("load", function () { measure(); setInterval(measure, 250); });
})();</script>""" % OVERFLOW_TOLERANCE_PX
SIZE = re.compile(r'data-railvib-(height|width|window)="(\d+)"')
OVERFLOW = re.compile(r'data-railvib-overflow="([^"]*)"')

BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
#: Console messages that are errors (Chromium prints every console message).
CONSOLE_ERROR = re.compile(r"Uncaught|Error|Failed to load|net::ERR_", re.I)
#: Console messages of the theme that contain none of the above but are known benign.
LOADING_TAGS = {"script": "src", "img": "src", "iframe": "src", "source": "src",
                "audio": "src", "video": "src", "embed": "src"}


class Page(HTMLParser):
    """What matters of one page's DOM: math, images, loaded resources."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.math = 0            # elements of class "math" (inline or display)
        self.rendered = 0        # mjx-container elements
        self.errors = 0          # mjx-merror elements
        self.images: list[str] = []
        self.remote: list[str] = []
        self.tracebacks = 0      # error outputs of cells (myst-nb: class "traceback")
        self.output_text: list[str] = []   # text inside cell outputs (div.cell_output)
        self.output_blocks: list[str] = []  # text of each <pre> inside a cell output
        self._divs = 0           # depth of open <div>s
        self._outputs: list[int] = []      # depths at which a cell output opened
        self._pre: list[str] | None = None  # the <pre> of a cell output being read

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        classes = (a.get("class") or "").split()
        if tag == "div":
            self._divs += 1
            if "cell_output" in classes:
                self._outputs.append(self._divs)
        if "math" in classes and tag in ("span", "div"):
            self.math += 1
        if "traceback" in classes or "output_error" in classes:
            self.tracebacks += 1
        if tag == "pre" and self._outputs:
            self._pre = []
        if tag == "mjx-container":
            self.rendered += 1
        if tag == "mjx-merror":
            self.errors += 1
        if tag == "img" and a.get("src"):
            self.images.append(a["src"])
        url = a.get(LOADING_TAGS.get(tag, ""), "") or ""
        if tag == "link" and "stylesheet" in (a.get("rel") or "") or tag == "link" and \
                (a.get("rel") or "") in ("preload", "icon", "manifest"):
            url = a.get("href") or ""
        if re.match(r"(https?:)?//", url):
            self.remote.append(f"<{tag}> {url}")


    def handle_endtag(self, tag):
        if tag == "pre" and self._pre is not None:
            self.output_blocks.append("".join(self._pre))
            self._pre = None
        if tag == "div":
            if self._outputs and self._outputs[-1] == self._divs:
                self._outputs.pop()
            self._divs -= 1

    def handle_data(self, data):
        if self._outputs:
            self.output_text.append(data)
        if self._pre is not None:
            self._pre.append(data)

    def printed_traceback(self) -> bool:
        """A traceback printed as text by a cell (not a docstring's example)."""
        return "Traceback (most recent call last)" in "".join(self.output_text)

    def stray_outputs(self) -> list[str]:
        """The outputs whose text starts with one of :data:`STRAY_PREFIXES`."""
        return [b.strip() for b in self.output_blocks if b.lstrip().startswith(STRAY_PREFIXES)]


def browser(explicit: str | None) -> str:
    for name in ([explicit] if explicit else BROWSERS):
        path = shutil.which(name) if name else None
        if path:
            return path
    sys.exit("check_book: no Chromium found (install Debian's 'chromium' package)")


def measured_copy(page: Path) -> Path:
    """A copy of ``page`` beside it with :data:`MEASURE_SCRIPT` added."""
    text = page.read_text(encoding="utf-8")
    at = text.rfind("</body>")
    text = text[:at] + MEASURE_SCRIPT + text[at:] if at >= 0 else text + MEASURE_SCRIPT
    copy = page.with_name(f".{page.stem}.check-book-{os.getpid()}.html")
    copy.write_text(text, encoding="utf-8")
    return copy


def size_problems(page: Path, root: Path, dom: str) -> tuple[list[str], list[str]]:
    """(problems, notes) of the page's measured height and width."""
    sizes = {k: int(v) for k, v in SIZE.findall(dom)}
    rel = page.relative_to(root).as_posix()
    if len(sizes) < 3:
        if re.search(r'http-equiv="refresh"', page.read_text(encoding="utf-8"), re.I):
            return [], []                # a redirect (index.html): its target is checked
        return ["the page's size could not be measured"], []
    problems, notes = [], []
    if sizes["height"] > MAX_HEIGHT_PX:
        text = (f"{sizes['height']:,} px tall at a {WINDOW_WIDTH} px window "
                f"(limit {MAX_HEIGHT_PX:,}): split the page")
        if rel in HEIGHT_ALLOWED:
            notes.append(f"{text} (allowed for now: {HEIGHT_ALLOWED[rel]})")
        else:
            problems.append(text)
    if sizes["width"] > sizes["window"]:
        problems.append(f"{sizes['width']:,} px wide in a {sizes['window']} px window: "
                        "a wide element does not scroll in its own box")
    return problems + overflow_problems(dom), notes


def overflow_problems(dom: str) -> list[str]:
    """One line per element the measuring script found wider than its box."""
    m = OVERFLOW.search(dom)
    if not m:
        return ["the widths of the outputs and tables could not be measured"]
    out = []
    for e in json.loads(html.unescape(m.group(1))):
        where = f'under "{e["section"][:50]}"' if e["section"] else "at the top"
        if e["what"] == "text table":
            out.append(f'cut off: {e["rows"]} row(s) of a text table wrap in their '
                       f'{e["box"]} px box, {where}: "{e["text"]}"')
        else:
            out.append(f'cut off: {e["what"]} {e["content"]:,} px wide in its {e["box"]} px box '
                       f'(<{e["element"]}>), {where}: "{e["text"]}"')
    return out


def check(page: Path, root: Path, chrome: str) -> tuple[list[str], list[str]]:
    copy = measured_copy(page)
    cmd = [chrome, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           "--disable-background-networking", "--disable-component-update",
           f"--window-size={WINDOW_WIDTH},{WINDOW_HEIGHT}",
           "--virtual-time-budget=20000", "--enable-logging=stderr", "--v=0",
           "--dump-dom", copy.resolve().as_uri()]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    finally:
        copy.unlink(missing_ok=True)
    problems = []
    if proc.returncode != 0 or "</html>" not in proc.stdout:
        return [f"the browser could not render it (exit {proc.returncode})"], []
    dom = Page()
    dom.feed(proc.stdout)
    static = Page()                  # the file as shipped: resources it asks for
    static.feed(page.read_text(encoding="utf-8"))
    if dom.errors:
        problems.append(f"{dom.errors} MathJax error(s) (mjx-merror)")
    if static.tracebacks or dom.printed_traceback():
        problems.append(f"error output: {max(static.tracebacks, 1)} cell(s) show a traceback")
    for text in static.stray_outputs():
        problems.append(f"stray return value shown: {text[:100]!r}")
    raw_glue = re.findall(r"\{glue(?::\w+)?\}`[^`]*`", proc.stdout)
    if raw_glue:
        problems.append(f"raw glue markup: {', '.join(dict.fromkeys(raw_glue))[:200]}")
    if dom.math > dom.rendered:
        problems.append(f"untypeset math: {dom.math} math elements, {dom.rendered} rendered")
    for src in dict.fromkeys(dom.images):
        if src.startswith("data:"):
            continue
        if re.match(r"(https?:)?//", src):
            problems.append(f"remote image {src}")
            continue
        target = (page.parent / unquote(urlparse(src).path)).resolve()
        if not target.is_file() or target.stat().st_size == 0:
            problems.append(f"missing image {src}")
    for ref in dict.fromkeys(static.remote + dom.remote):
        problems.append(f"network reference {ref}")
    for line in proc.stderr.splitlines():
        if "CONSOLE" in line and CONSOLE_ERROR.search(line):
            problems.append("console: " + line.split("] ", 1)[-1][:200])
        elif "net::ERR_" in line:
            problems.append("network: " + line.split("] ", 1)[-1][:200])
    sizes, notes = size_problems(page, root, proc.stdout)
    return problems + sizes, notes


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("html", nargs="?", default="_build/html", type=Path)
    ap.add_argument("--browser")
    ap.add_argument("--jobs", type=int, default=2)
    opts = ap.parse_args(argv)
    root = opts.html
    pages = sorted(p for p in root.rglob("*.html") if "_static" not in p.parts
                   and "_sources" not in p.parts and not p.name.startswith("."))
    if not pages:
        sys.exit(f"check_book: no pages under {root}")
    chrome = browser(opts.browser)
    with ThreadPoolExecutor(opts.jobs) as pool:
        results = list(pool.map(lambda p: (p, check(p, root, chrome)), pages))
    bad = 0
    for page, (problems, notes) in results:
        rel = page.relative_to(root)
        if problems:
            bad += 1
            print(f"FAIL {rel}")
        else:
            print(f"ok   {rel}")
        for p in problems:
            print(f"     {p}")
        for n in notes:
            print(f"     note: {n}")
    print(f"check_book: {len(pages) - bad} of {len(pages)} pages clean")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
