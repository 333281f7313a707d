"""The tables of a sweep: ``results.csv`` and ``results.jsonl``, one row per point.

Columns: the grid keys (in the file's order, then ``seed`` from ``repeat``), the task's result
columns (:data:`fuzzynsb.sweep.tasks.TASK_COLUMNS`), then ``status`` (of the point: ``ok``,
``failed`` or ``missing`` when an interrupted sweep had not reached it), ``error``, ``elapsed``
(seconds) and ``key`` (the content hash, the name of the point's file under ``points/``). A
task column that clashes with a grid key or with ``status`` gets a ``task_`` prefix.

Examples
--------
>>> head, rows = table(["robots"], "certify", [({"robots": 3}, {"status": "ok", "key": "k",
...     "elapsed": 0.5, "error": None, "result": {"R_star": 12.5}})])
>>> head[:3], rows[0]["R_star"], rows[0]["status"]
(['robots', 'sigma_paper', 'R_star'], 12.5, 'ok')
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Mapping, Sequence
from typing import Any

from fuzzynsb.io.jsontext import json_text
from fuzzynsb.sweep.tasks import TASK_COLUMNS

__all__ = ["csv_text", "jsonl_text", "table"]

_TAIL = ("status", "error", "elapsed", "key")


def _columns(keys: Sequence[str], task: str) -> list[tuple[str, str]]:
    """``(column, result field)`` pairs of the task's columns."""
    taken = set(keys) | set(_TAIL)
    return [(f"task_{c}" if c in taken else c, c) for c in TASK_COLUMNS[task]]


def table(
    keys: Sequence[str],
    task: str,
    points: Sequence[tuple[Mapping[str, Any], Mapping[str, Any] | None]],
) -> tuple[list[str], list[dict[str, Any]]]:
    """The header and the rows of the results table.

    Parameters
    ----------
    keys:
        The grid keys.
    task:
        The sweep's task.
    points:
        For each point, in order: its grid values and its stored row (``None``: missing).
    """
    cols = _columns(keys, task)
    head = [*keys, *(c for c, _ in cols), *_TAIL]
    out: list[dict[str, Any]] = []
    for values, row in points:
        rec: dict[str, Any] = {k: values.get(k) for k in keys}
        result = (row or {}).get("result") or {}
        for col, name in cols:
            rec[col] = result.get(name)
        rec["status"] = "missing" if row is None else row.get("status")
        rec["error"] = None if row is None else row.get("error")
        rec["elapsed"] = None if row is None else row.get("elapsed")
        rec["key"] = None if row is None else row.get("key")
        out.append(rec)
    return head, out


def _cell(x: Any) -> str:
    if isinstance(x, (list, dict)):
        return json.dumps(x)
    if x is None or isinstance(x, bool):  # JSON's spelling: empty, true, false
        return "" if x is None else str(x).lower()
    return repr(x) if isinstance(x, float) else str(x)


def csv_text(head: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> str:
    """``results.csv``: the header, then one line per point (empty cell: no value).

    >>> csv_text(["a", "b"], [{"a": 1, "b": None}])
    'a,b\\r\\n1,\\r\\n'
    """
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(head)
    for r in rows:
        writer.writerow([_cell(r.get(c)) for c in head])
    return buf.getvalue()


def jsonl_text(head: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> str:
    """``results.jsonl``: one strict JSON object per point, keys in column order (a
    non-finite number is ``null``).

    >>> jsonl_text(["a", "b"], [{"a": 1.5, "b": float("nan")}])
    '{"a": 1.5, "b": null}\\n'
    """
    return "".join(json_text({c: r.get(c) for c in head}) + "\n" for r in rows)
