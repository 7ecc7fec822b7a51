"""What the notebooks show besides their dashboards: worked answers, the glossary, the paper's tables.

:func:`answer` wraps a worked answer in a ``<details>`` block, closed until the reader
clicks it ("predict, then look"); the notebooks compute the numbers in it and assert them
in the same cell. :func:`glossary` renders the one list of symbols, ``railnb/data/glossary.md``,
shipped with the package (package data, like the map of notebook 09), so that the notebooks
never copy it. :func:`table_1_html` and :func:`errata_html` put Table 1 printed against exact,
and the errata of :mod:`railnb.errata`, into HTML tables.

This module needs IPython (the notebooks' extra); nothing in railnb's core imports it.
"""

from __future__ import annotations

import html
import re
from pathlib import Path

from IPython.display import Markdown

from . import errata as _errata

__all__ = ["GLOSSARY", "answer", "glossary", "table_1_html", "errata_html"]

#: The glossary of symbols, package data: ``railnb/data/glossary.md``.
GLOSSARY = Path(__file__).resolve().parent / "data" / "glossary.md"

_CELL = "padding:2px 10px;text-align:right"


def answer(text: str, title: str = "Answer") -> Markdown:
    """``text`` (Markdown) folded under a clickable ``title``: shown closed, opened on a click.

    Examples
    --------
    >>> print(answer("It falls.").data)
    <details><summary><b>Answer</b></summary>
    <BLANKLINE>
    It falls.
    <BLANKLINE>
    </details>
    """
    return Markdown(f"<details><summary><b>{title}</b></summary>\n\n{text.strip()}\n\n</details>")


def glossary(path: Path = GLOSSARY, demote: int = 1) -> Markdown:
    """The glossary of symbols (:data:`GLOSSARY`) as Markdown, read from the file itself.

    ``demote`` pushes its headings down that many levels, so that it sits under a notebook's
    own title (the file is shown as it is, only its headings nested).

    Examples
    --------
    >>> glossary().data.splitlines()[0]
    '## Glossary: one symbol, one meaning'
    >>> glossary(demote=0).data == GLOSSARY.read_text(encoding="utf-8")
    True
    """
    text = Path(path).read_text(encoding="utf-8")
    return Markdown(re.sub(r"^(#+)(?=\s)", lambda m: m.group(1) + "#" * demote, text, flags=re.M))


def table_1_html():
    """Table 1 of the paper beside railnb's exact maxima of Eq. (10), as an HTML table."""
    rows = _errata.table_1()
    head = "".join(f"<th style='{_CELL}'>{h}</th>" for h in
                   ("n = T₁/T_n", "printed ŷ (the paper's ζ)", "exact ŷ = max y", "at μ", "exact − printed"))
    body = "".join(
        "<tr>" + "".join(
            f"<td style='{_CELL}'>{v}</td>"
            for v in (f"{r['n']:g}", f"{r['printed']:g}", f"{r['exact']:.4f}", f"{r['mu']:.3f}",
                      f"{r['difference']:+.4f}")
        ) + "</tr>"
        for r in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def errata_html(keys=None):
    """The errata (all, or those with the given keys) as an HTML table, each row linking
    to the notebook that shows it."""
    items = [e for e in _errata.errata() if keys is None or e.key in keys]
    head = "".join(f"<th style='text-align:left;padding:2px 8px'>{h}</th>" for h in
                   ("where", "printed", "railnb, as printed", "consistent", "why", "shown in"))
    cell = "<td style='text-align:left;padding:2px 8px;vertical-align:top'>{}</td>"
    body = "".join(
        "<tr>"
        + "".join(cell.format(html.escape(v)) for v in (e.where, e.printed, e.as_printed, e.consistent, e.reason))
        + cell.format(f'<a href="{e.notebook}.ipynb">{html.escape(e.notebook)}</a>')
        + "</tr>"
        for e in items
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"
