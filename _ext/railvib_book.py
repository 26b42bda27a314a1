"""Local Sphinx extension of the railvib book: page fixes the stock extensions lack.

* Each script is included once per page. sphinx-thebe registers its inline
  configuration script every time Sphinx reads the sources, and a second copy
  of ``const THEBE_JS_URL = ...`` is a console error
  ("Identifier 'THEBE_JS_URL' has already been declared") on every page.
* ``static/railvib_book.css`` is added to every page: a cell's wide output
  (a table, a long line) scrolls inside its own box instead of widening the
  page, and tables use a smaller font. The folder is put on
  ``html_static_path`` here, so the file lands in the build's ``_static``;
  it is not the book's own ``_static`` folder, whose every ``.js`` Jupyter
  Book would add to every page.
* Citations read as author and year in round brackets: the referencing
  style ``railvib_author_year`` (sphinxcontrib-bibtex's ``author_year``
  with parentheses) makes ``{cite:p}`` print "(Zheng, n.d.)", and the
  bibliography style of the same name (unsrt formatting, author-year labels)
  labels the list entry "Zheng, n.d." instead of alpha's "Zhed.".
* A module constant whose value does not fit on a line is documented
  without its value (the docstring says what it holds): the scorecard's
  ``PRINTED`` would otherwise print every printed entry of the thesis into
  the signature line.
"""

from dataclasses import dataclass, field
from pathlib import Path

import sphinxcontrib.bibtex.plugin
from pybtex.plugin import register_plugin
from pybtex.style.formatting.unsrt import Style as UnsrtStyle
from pybtex.style.labels import BaseLabelStyle
from sphinxcontrib.bibtex.style.referencing import BracketStyle
from sphinxcontrib.bibtex.style.referencing.author_year import AuthorYearReferenceStyle

STATIC = Path(__file__).resolve().parent / "static"
CSS = "railvib_book.css"
#: Longest value (characters of its repr) shown beside a documented constant.
MAX_VALUE_CHARS = 120


def _key(script):
    attributes = getattr(script, "attributes", {}) or {}
    # an inline script has filename None or "" depending on who added it
    return (getattr(script, "filename", None) or "",
            tuple(sorted((k, str(v)) for k, v in attributes.items())))


def unique_scripts(app, pagename, templatename, context, doctree):
    scripts = context.get("script_files")
    if not scripts:
        return
    seen, kept = set(), []
    for script in scripts:
        key = _key(script)
        if key not in seen:
            seen.add(key)
            kept.append(script)
    scripts[:] = kept


class AuthorYearLabels(BaseLabelStyle):
    """Labels "Zheng, n.d.": the first author's last name and the year
    ("n.d." when the entry has none), with a, b, ... for repeats."""

    def format_labels(self, sorted_entries):
        seen = {}
        for entry in sorted_entries:
            persons = entry.persons.get("author") or entry.persons.get("editor") or []
            name = " ".join(persons[0].last_names) if persons else entry.fields.get("title", "?")
            if len(persons) > 2:
                name += " et al."
            elif len(persons) == 2:
                name += " and " + " ".join(persons[1].last_names)
            label = f"{name}, {entry.fields.get('year', 'n.d.')}"
            seen[label] = seen.get(label, 0) + 1
            yield label if seen[label] == 1 else label + "abcdefghijklmnopqrstuvwxyz"[seen[label] - 2]


class AuthorYearStyle(UnsrtStyle):
    """pybtex's unsrt formatting with :class:`AuthorYearLabels`."""

    default_label_style = AuthorYearLabels


def _round() -> BracketStyle:
    return BracketStyle(left="(", right=")")


@dataclass
class RoundAuthorYearReferenceStyle(AuthorYearReferenceStyle):
    """``author_year`` in parentheses: "(Zheng, n.d.)", "Zheng (n.d.)"."""

    bracket_parenthetical: BracketStyle = field(default_factory=_round)
    bracket_textual: BracketStyle = field(default_factory=_round)
    bracket_author: BracketStyle = field(default_factory=_round)
    bracket_label: BracketStyle = field(default_factory=_round)
    bracket_year: BracketStyle = field(default_factory=_round)


def _add_static_path(app, config):
    if str(STATIC) not in map(str, config.html_static_path):
        config.html_static_path.append(str(STATIC))


def _short_value_documenter():
    from sphinx.ext.autodoc import DataDocumenter
    from sphinx.util.inspect import object_description

    class ShortValueDataDocumenter(DataDocumenter):
        """Module data whose value's repr is longer than
        :data:`MAX_VALUE_CHARS` is shown without it."""

        def should_suppress_value_header(self):
            if super().should_suppress_value_header():
                return True
            try:
                return len(object_description(self.object)) > MAX_VALUE_CHARS
            except ValueError:
                return False

    return ShortValueDataDocumenter


def setup(app):
    app.connect("html-page-context", unique_scripts, priority=900)
    app.connect("config-inited", _add_static_path)
    app.add_css_file(CSS)
    register_plugin("pybtex.style.formatting", "railvib_author_year", AuthorYearStyle)
    sphinxcontrib.bibtex.plugin.register_plugin(
        "sphinxcontrib.bibtex.style.referencing", "railvib_author_year",
        RoundAuthorYearReferenceStyle)
    app.setup_extension("sphinx.ext.autodoc")
    app.add_autodocumenter(_short_value_documenter(), override=True)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
