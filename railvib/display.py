"""Rich notebook outputs whose plain-text form is their content.

``IPython.display.Markdown`` and ``HTML`` store ``<IPython.core.display.Markdown
object>`` as their plain-text form: a reader of the stored notebook, a text
summary of a run (``dev.py run``) or any front end without Markdown sees that
repr instead of the text. These two classes render the same in Jupyter and in
the book and keep a readable plain-text form.

Examples
--------
>>> Markdown("**Table 8.1**")
**Table 8.1**
>>> HTML("<b>bold</b>", text="bold")
bold
"""

from __future__ import annotations

__all__ = ["Markdown", "HTML"]


class Markdown:
    """Markdown text shown as Markdown, its plain-text form the text itself.

    Parameters
    ----------
    text : str
        The Markdown source.
    """

    def __init__(self, text: str):
        self.text = str(text)

    def _repr_markdown_(self) -> str:
        return self.text

    def __repr__(self) -> str:
        return self.text


class HTML:
    """HTML shown as HTML, with a plain-text form given by the caller.

    Parameters
    ----------
    html : str
        The HTML.
    text : str
        What a text-only reader sees instead (a one-line description).
    """

    def __init__(self, html: str, text: str):
        self.html, self.text = str(html), str(text)

    def _repr_html_(self) -> str:
        return self.html

    def __repr__(self) -> str:
        return self.text
