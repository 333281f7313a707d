"""Short HTML tables for the notebook view of results (``_repr_html_``), written once.

>>> text = html_table("Design", [("d", 10), ("sets", "7 <exact>")])
>>> text.startswith("<table><caption>Design</caption>"), "<td>7 &lt;exact&gt;</td>" in text
(True, True)
"""

from __future__ import annotations

import html
from collections.abc import Iterable

__all__ = ["html_table"]


def html_table(caption: str, rows: Iterable[tuple[str, object]]) -> str:
    """A two-column table (``name``, ``value``), every text escaped."""
    cells = "".join(
        f'<tr><th style="text-align:left">{html.escape(str(k))}</th>'
        f"<td>{html.escape(str(v))}</td></tr>"
        for k, v in rows
    )
    return f"<table><caption>{html.escape(caption)}</caption>{cells}</table>"
