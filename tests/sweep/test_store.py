"""The point store: rows written with their digest, read back only when intact."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pytest

from fuzzynsb.io.limits import MAX_POINT_BYTES
from fuzzynsb.sweep.store import CorruptPointWarning, PointStore, row_digest

ROW = {"key": "k1", "status": "ok", "error": None, "result": {"R": 12.5, "v": [1, 2]}}


def test_file_holds_row_and_its_digest(tmp_path: Path) -> None:
    store = PointStore(tmp_path)
    store.save(ROW)
    data = json.loads(store.path("k1").read_text())
    canonical = json.dumps(ROW, sort_keys=True, separators=(",", ":"))
    assert data == {"row": ROW, "digest": hashlib.sha256(canonical.encode()).hexdigest()}
    assert row_digest(ROW) == data["digest"]
    assert store.load("k1") == ROW


def test_non_finite_numbers_stored_as_null(tmp_path: Path) -> None:
    store = PointStore(tmp_path)
    store.save({**ROW, "result": {"a": float("nan"), "b": [float("-inf"), 1.0]}})
    text = store.path("k1").read_text()
    assert "NaN" not in text and "Infinity" not in text
    assert store.load("k1")["result"] == {"a": None, "b": [None, 1.0]}  # type: ignore[index]


def _edit(path: Path) -> None:
    path.write_text(path.read_text().replace("12.5", "13.5"))


def _nan(path: Path) -> None:
    path.write_text(path.read_text().replace("12.5", "NaN"))


def _other_key(path: Path) -> None:
    data = json.loads(path.read_text())
    data["row"]["key"] = "k2"
    data["digest"] = row_digest(data["row"])
    path.write_text(json.dumps(data))


def _deep(path: Path) -> None:
    path.write_text("[" * 100_000 + "]" * 100_000)


def _big(path: Path) -> None:
    with open(path, "r+b") as fh:
        fh.truncate(MAX_POINT_BYTES + 1)


def _fifo(path: Path) -> None:
    path.unlink()
    os.mkfifo(path)


def _bytes(path: Path) -> None:
    path.write_bytes(b"\xff\xfe" + os.urandom(64))


def _cut(path: Path) -> None:
    path.write_text(path.read_text()[:30])


@pytest.mark.parametrize(
    ("damage", "reason"),
    [
        (_edit, "digest"),
        (_nan, "strict JSON"),
        (_other_key, "another point"),
        (_deep, "recursion"),
        (_big, "larger than"),
        (_fifo, "regular file"),
        (_bytes, "codec"),
        (_cut, "Expecting"),
    ],
)
def test_damaged_point_warns_and_is_missing(tmp_path: Path, damage: object, reason: str) -> None:
    store = PointStore(tmp_path)
    store.save(ROW)
    damage(store.path("k1"))  # type: ignore[operator]
    with pytest.warns(CorruptPointWarning) as seen:
        assert store.load("k1") is None
    (message,) = [str(w.message) for w in seen]
    assert str(store.path("k1")) in message and "computed again" in message
    assert reason.lower() in message.lower()
    assert "\n" not in message
    store.save(ROW)  # the recomputed row replaces it (a FIFO too)
    assert store.load("k1") == ROW


def test_missing_point_is_silent(tmp_path: Path) -> None:
    assert PointStore(tmp_path).load("absent") is None  # filterwarnings = error
