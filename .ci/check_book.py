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
  failed to execute), or raw ``{glue...}`` markup (a glued number missing).

Usage: ``python3 .ci/check_book.py [_build/html] [--browser PATH]``. Uses only
the standard library, so it runs with any Python 3.11+.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlparse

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

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        classes = (a.get("class") or "").split()
        if "math" in classes and tag in ("span", "div"):
            self.math += 1
        if "traceback" in classes or "output_error" in classes:
            self.tracebacks += 1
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


def browser(explicit: str | None) -> str:
    for name in ([explicit] if explicit else BROWSERS):
        path = shutil.which(name) if name else None
        if path:
            return path
    sys.exit("check_book: no Chromium found (install Debian's 'chromium' package)")


def check(page: Path, root: Path, chrome: str) -> list[str]:
    cmd = [chrome, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
           "--disable-background-networking", "--disable-component-update",
           "--virtual-time-budget=20000", "--enable-logging=stderr", "--v=0",
           "--dump-dom", page.resolve().as_uri()]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    problems = []
    if proc.returncode != 0 or "</html>" not in proc.stdout:
        return [f"the browser could not render it (exit {proc.returncode})"]
    dom = Page()
    dom.feed(proc.stdout)
    static = Page()                  # the file as shipped: resources it asks for
    static.feed(page.read_text(encoding="utf-8"))
    if dom.errors:
        problems.append(f"{dom.errors} MathJax error(s) (mjx-merror)")
    if static.tracebacks or "Traceback (most recent call last)" in proc.stdout:
        problems.append(f"error output: {max(static.tracebacks, 1)} cell(s) show a traceback")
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
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("html", nargs="?", default="_build/html", type=Path)
    ap.add_argument("--browser")
    ap.add_argument("--jobs", type=int, default=2)
    opts = ap.parse_args(argv)
    root = opts.html
    pages = sorted(p for p in root.rglob("*.html") if "_static" not in p.parts
                   and "_sources" not in p.parts)
    if not pages:
        sys.exit(f"check_book: no pages under {root}")
    chrome = browser(opts.browser)
    with ThreadPoolExecutor(opts.jobs) as pool:
        results = list(pool.map(lambda p: (p, check(p, root, chrome)), pages))
    bad = 0
    for page, problems in results:
        rel = page.relative_to(root)
        if problems:
            bad += 1
            print(f"FAIL {rel}")
            for p in problems:
                print(f"     {p}")
        else:
            print(f"ok   {rel}")
    print(f"check_book: {len(pages) - bad} of {len(pages)} pages clean")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
