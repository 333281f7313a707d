"""Atomic writes: the destination is either the old file or the complete new one."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from fuzzynsb.errors import OutputError
from fuzzynsb.io.atomic import atomic_path, outputs, refuse_special, write_json, write_text


def test_write_and_mode(tmp_path: Path) -> None:
    p = write_text(tmp_path / "a" / "b.txt", "hello")
    assert p.read_text() == "hello"
    mask = os.umask(0)
    os.umask(mask)
    assert stat.S_IMODE(p.stat().st_mode) == 0o666 & ~mask


def test_failure_leaves_old_content_and_no_temp(tmp_path: Path) -> None:
    dest = tmp_path / "out.json"
    write_json(dest, {"v": 1})
    with pytest.raises(RuntimeError), atomic_path(dest) as tmp:
        tmp.write_text("partial")
        raise RuntimeError("boom")
    assert dest.read_text() == '{\n  "v": 1\n}\n'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_suffix_is_kept_for_format_inference(tmp_path: Path) -> None:
    with atomic_path(tmp_path / "fig.png") as tmp:
        assert tmp.suffix == ".png" and tmp.parent == tmp_path
        tmp.write_bytes(b"x")
    assert (tmp_path / "fig.png").read_bytes() == b"x"


def _listing(folder: Path) -> list[tuple[str, int, str]]:
    return [
        (p.name, stat.S_IFMT(p.lstat().st_mode), os.readlink(p) if p.is_symlink() else "")
        for p in sorted(folder.iterdir())
    ]


@pytest.mark.parametrize("kind", ["file", "folder"])
def test_refuse_special_passes_the_right_kind_and_absent_paths(tmp_path: Path, kind: str) -> None:
    refuse_special(tmp_path / "absent", key="--out", kind=kind)  # type: ignore[arg-type]
    right = tmp_path / "right"
    if kind == "file":
        right.write_text("x")
    else:
        right.mkdir()
    refuse_special(right, key="--out", kind=kind)  # type: ignore[arg-type]
    wrong = "folder" if kind == "file" else "file"
    with pytest.raises(OutputError, match=f"right: --out: is a {kind} .expected a {wrong}"):
        refuse_special(right, key="--out", kind=wrong)  # type: ignore[arg-type]


def test_a_fifo_appearing_during_the_run_is_not_replaced(tmp_path: Path) -> None:
    dest = tmp_path / "out.txt"
    with pytest.raises(OutputError, match=r"out\.txt: --x: is a FIFO"), outputs() as out:
        out.file(dest, key="--x").write_text("new")
        os.mkfifo(dest)  # after the up-front checks, before publishing
    assert _listing(tmp_path) == [("out.txt", stat.S_IFIFO, "")]


def test_a_link_appearing_during_the_run_is_not_published_into(tmp_path: Path) -> None:
    (tmp_path / "target").mkdir()
    (tmp_path / "target" / "mine.txt").write_text("mine")
    dest = tmp_path / "run"
    with pytest.raises(OutputError, match="symbolic link"), outputs() as out:
        (out.directory(dest, key="--out") / "a.txt").write_text("new")
        dest.symlink_to("target")
    assert _listing(tmp_path) == [("run", stat.S_IFLNK, "target"), ("target", stat.S_IFDIR, "")]
    assert [p.name for p in (tmp_path / "target").iterdir()] == ["mine.txt"]


def test_a_link_is_refused_before_a_temporary_is_made(tmp_path: Path) -> None:
    (tmp_path / "real.txt").write_text("real")
    (tmp_path / "link.txt").symlink_to("real.txt")
    with pytest.raises(OutputError, match="not a link"):
        write_text(tmp_path / "link.txt", "new")
    assert (tmp_path / "real.txt").read_text() == "real"
    assert _listing(tmp_path) == [
        ("link.txt", stat.S_IFLNK, "real.txt"),
        ("real.txt", stat.S_IFREG, ""),
    ]


def test_a_link_appearing_at_a_new_destination_is_not_replaced(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the destination is absent when checked, and a link when renamed: no rename over it
    # (renameat2's RENAME_NOREPLACE fails, and the check runs again)
    import fuzzynsb.io.atomic as atomic

    dest = tmp_path / "new.txt"
    real = atomic.refuse_special
    calls: list[Path] = []

    def late(path: str | Path, **kw: object) -> None:
        calls.append(Path(path))
        real(path, **kw)  # type: ignore[arg-type]
        if len(calls) == 1:  # the check when the temporary is made has passed: a link appears
            dest.symlink_to("elsewhere")

    monkeypatch.setattr(atomic, "refuse_special", late)
    with pytest.raises(OutputError, match="symbolic link"), outputs() as out:
        out.file(dest, key="--x").write_text("new")
    assert _listing(tmp_path) == [("new.txt", stat.S_IFLNK, "elsewhere")]
