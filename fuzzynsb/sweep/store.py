"""Finished points on disk: one JSON file per point, named by its content hash.

Each file is written atomically (:mod:`fuzzynsb.io.atomic`) the moment its point finishes, so
an interrupted, crashed or killed sweep keeps everything that finished, and a rerun finds it
(:meth:`PointStore.load`) and computes only what is missing.

A file holds the row and a SHA-256 ``digest`` of the row's canonical JSON text (sorted keys,
strict JSON: a non-finite number is stored as ``null``). :meth:`PointStore.load` reads at most
:data:`~fuzzynsb.io.limits.MAX_POINT_BYTES` of a regular file and accepts the row only if it
parses as strict JSON, names its key and matches its digest; a file that does not (truncated,
edited by hand, nested too deeply, with a ``NaN``, too large) is reported with a
:class:`CorruptPointWarning` and its point is computed again.

Examples
--------
>>> import tempfile
>>> store = PointStore(tempfile.mkdtemp())
>>> store.save({"key": "abc", "status": "ok"})
>>> store.load("abc")["status"], store.load("missing")
('ok', None)
"""

from __future__ import annotations

import hashlib
import json
import os
import stat
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fuzzynsb.errors import InputError
from fuzzynsb.io.atomic import write_text
from fuzzynsb.io.jsontext import finite_or_none, json_text
from fuzzynsb.io.limits import MAX_POINT_BYTES

__all__ = ["CorruptPointWarning", "PointStore", "row_digest"]


class CorruptPointWarning(UserWarning):
    """A stored point file that is not a valid row: the point is computed again."""


def row_digest(row: Mapping[str, Any]) -> str:
    """SHA-256 (hex) of ``row``'s canonical text: strict JSON, sorted keys, no spaces."""
    text = json.dumps(row, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not strict JSON")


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

    def _read(self, p: Path) -> str | None:
        """The file's text, ``None`` if there is none; raises ``ValueError`` if unusable."""
        try:
            fd = os.open(p, os.O_RDONLY | os.O_NONBLOCK)
        except FileNotFoundError:
            return None
        with os.fdopen(fd, "rb") as fh:
            info = os.fstat(fh.fileno())
            if not stat.S_ISREG(info.st_mode):
                raise ValueError("not a regular file")
            if info.st_size > MAX_POINT_BYTES:
                raise ValueError(f"larger than {MAX_POINT_BYTES} bytes")
            blob = fh.read(MAX_POINT_BYTES + 1)
        if len(blob) > MAX_POINT_BYTES:
            raise ValueError(f"larger than {MAX_POINT_BYTES} bytes")
        return blob.decode("utf-8")

    def load(self, key: str) -> dict[str, Any] | None:
        """The stored row of ``key``, or ``None`` if it has not finished.

        A file that is not a valid row (see the module docstring) gives a
        :class:`CorruptPointWarning` and ``None``: the point is computed again.
        """
        p = self.path(key)
        try:
            text = self._read(p)
            if text is None:
                return None
            data = json.loads(text, parse_constant=_no_constant)
            if not isinstance(data, dict) or not isinstance(data.get("row"), dict):
                raise ValueError("not a stored row")
            row: dict[str, Any] = data["row"]
            if row.get("key") != key:
                raise ValueError("the row names another point")
            if data.get("digest") != row_digest(row):
                raise ValueError("its digest does not match its content (edited or damaged)")
        except (OSError, ValueError, RecursionError) as exc:  # JSONDecodeError, Unicode...
            reason = str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__
            warnings.warn(
                f"{p}: ignoring a corrupt point file ({reason}); the point is computed again",
                CorruptPointWarning,
                stacklevel=2,
            )
            return None
        return row

    def save(self, row: Mapping[str, Any]) -> None:
        """Write ``row`` (a :func:`~fuzzynsb.sweep.tasks.run_point` result) atomically, with
        its digest; a non-finite number is stored as ``null``."""
        key = row.get("key")
        if not isinstance(key, str) or not key:
            raise InputError("a stored row needs its key", key="key", expected="a content hash")
        finite = finite_or_none(dict(row))
        path = self.path(key)
        self._clear(path)
        write_text(path, json_text({"row": finite, "digest": row_digest(finite)}) + "\n")

    def _clear(self, path: Path) -> None:
        """Remove a corrupt entry that is not a regular file (a FIFO, a link, a socket) from the
        store's own folder: writes refuse to replace one (:mod:`fuzzynsb.io.atomic`), and
        :meth:`load` has already warned that the point is computed again."""
        try:
            info = os.lstat(path)
        except FileNotFoundError:
            return
        if not stat.S_ISREG(info.st_mode) and not stat.S_ISDIR(info.st_mode):
            path.unlink()
