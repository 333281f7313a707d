"""Finished points on disk: one JSON file per point, named by its content hash.

Each file is written atomically (:mod:`fuzzynsb.io.atomic`) the moment its point finishes, so
an interrupted, crashed or killed sweep keeps everything that finished, and a rerun finds it
(:meth:`PointStore.load`) and computes only what is missing.

Examples
--------
>>> import tempfile
>>> store = PointStore(tempfile.mkdtemp())
>>> store.save({"key": "abc", "status": "ok"})
>>> store.load("abc")["status"], store.load("missing")
('ok', None)
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fuzzynsb.errors import InputError
from fuzzynsb.io.atomic import write_text

__all__ = ["PointStore"]


@dataclass(frozen=True)
class PointStore:
    """The folder ``root/points`` holding one ``<hash>.json`` per finished point."""

    root: Path | str

    @property
    def folder(self) -> Path:
        """Where the point files are."""
        return Path(self.root) / "points"

    def path(self, key: str) -> Path:
        """The file of the point ``key``."""
        return self.folder / f"{key}.json"

    def load(self, key: str) -> dict[str, Any] | None:
        """The stored row of ``key``, or ``None`` if it has not finished (or is unreadable:
        a file that is not a row is computed again)."""
        p = self.path(key)
        try:
            row = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError):
            return None
        if not isinstance(row, dict) or row.get("key") != key:
            return None
        return row

    def save(self, row: Mapping[str, Any]) -> None:
        """Write ``row`` (a :func:`~fuzzynsb.sweep.tasks.run_point` result) atomically."""
        key = row.get("key")
        if not isinstance(key, str) or not key:
            raise InputError("a stored row needs its key", key="key", expected="a content hash")
        try:
            write_text(self.path(key), json.dumps(dict(row), allow_nan=False) + "\n")
        except ValueError:  # a non-finite number slipped into the row: keep it as text
            write_text(self.path(key), json.dumps(_finite(dict(row))) + "\n")


def _finite(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_finite(v) for v in x]
    return x
