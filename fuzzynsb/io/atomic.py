"""Atomic output: nothing is ever half-written, and an output set is all or nothing.

Every file the toolkit writes goes to a temporary file in the destination folder first and is
renamed into place with :func:`os.replace`, which is atomic on POSIX and Windows. A folder of
files that belong together (``simulate --out``, ``reproduce --out``, one ``verify --out`` size)
is written into a hidden staging folder beside it and published by exchanging the two folders
in one ``renameat2(RENAME_EXCHANGE)`` where the system has it, else two renames, under a lock
on the parent folder: a reader sees the old set or the new one, never a mix, and two runs
publishing into the same folder one after the other leave one run's complete set. Files of the
old folder that the new run does not write are kept.

:func:`check_output` tests an output path *before* anything is computed (it creates and removes
one probe file), so a run that could not save its result refuses at once.

An output path that exists must be of the kind written there: a regular file for a file, a
folder for a folder. A symbolic link (``/dev/stdout`` too), a device node (``/dev/null``,
``/dev/full``), a FIFO or a socket is refused, never replaced and never written through:
:func:`check_output` refuses it before the run, and the same check runs again when the
temporary is created and just before it is renamed into place (the path may have changed while
the run computed).

>>> import tempfile, pathlib
>>> root = pathlib.Path(tempfile.mkdtemp())
>>> with outputs() as out:
...     folder = out.directory(root / "run")
...     _ = (folder / "a.txt").write_text("new")
>>> sorted(p.name for p in (root / "run").iterdir())
['a.txt']
>>> check_output(root / "run" / "a.txt", key="--plot", kind="folder")
Traceback (most recent call last):
...
fuzzynsb.errors.OutputError: ...a.txt: --plot: is a file (expected a folder that can be written)
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import errno
import fcntl
import os
import shutil
import stat
import tempfile
from collections.abc import Callable, Collection, Iterator
from contextlib import contextmanager
from pathlib import Path
from types import TracebackType
from typing import IO, Any, Literal

from fuzzynsb.errors import OutputError
from fuzzynsb.io.jsontext import json_text

__all__ = [
    "Outputs",
    "atomic_path",
    "check_output",
    "discard_staging",
    "outputs",
    "refuse_special",
    "write_bytes",
    "write_json",
    "write_text",
]

#: Temporary files and staging folders not yet published (removed by :func:`discard_staging`).
_PENDING: set[Path] = set()


def discard_staging() -> None:
    """Remove every temporary file and staging folder not yet published (before a hard exit)."""
    for path in list(_PENDING):
        _remove(path)
        _PENDING.discard(path)


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


#: What :func:`os.lstat` found, as the messages name it.
_NODE_NAMES: dict[int, str] = {
    stat.S_IFREG: "a file",
    stat.S_IFDIR: "a folder",
    stat.S_IFCHR: "a character device",
    stat.S_IFBLK: "a block device",
    stat.S_IFIFO: "a FIFO (named pipe)",
    stat.S_IFSOCK: "a socket",
    stat.S_IFLNK: "a symbolic link",
}

#: Link targets that are a standard stream (``/dev/stdout`` and the like).
_STREAMS = ("/proc/self/fd/", "/dev/fd/", "/dev/stdin", "/dev/stdout", "/dev/stderr", "/dev/tty")


def refuse_special(
    path: str | Path, *, key: str | None, kind: Literal["file", "folder"] = "file"
) -> None:
    """Refuse an existing ``path`` that is a link, or not a regular file (or folder) as wanted.

    A path that does not exist passes; so does one that cannot be examined (the write reports
    that itself). Nothing is followed: ``path`` itself is examined with :func:`os.lstat`.

    Parameters
    ----------
    path : str or Path
        The destination.
    key : str or None
        The option naming it, for the message.
    kind : {"file", "folder"}
        What will be written there.

    Raises
    ------
    OutputError
        If ``path`` is a symbolic link, a device node, a FIFO, a socket, or a file where a folder
        is written (or a folder where a file is).
    """
    dest = Path(path)
    try:
        mode = os.lstat(dest).st_mode
    except OSError:  # absent (or unreadable: the write itself says why)
        return
    want = "a file path" if kind == "file" else "a folder that can be written"
    node = stat.S_IFMT(mode)
    if node == stat.S_IFLNK:
        try:
            target = os.readlink(dest)
        except OSError:  # pragma: no cover - removed meanwhile
            target = "?"
        hint = (
            "; for output on standard output use --json where the command has it"
            if target.startswith(_STREAMS)
            else ""
        )
        raise OutputError(
            f"is a symbolic link (to {target}); outputs are never written through a link",
            file=dest,
            key=key,
            expected=f"{want}, not a link{hint}",
        )
    if node != (stat.S_IFREG if kind == "file" else stat.S_IFDIR):
        name = _NODE_NAMES.get(node, "not a regular file")
        raise OutputError(f"is {name}", file=dest, key=key, expected=want)


def _nearest_existing(path: Path) -> Path:
    p = path.absolute()
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def check_output(
    path: str | Path,
    *,
    key: str,
    kind: Literal["file", "folder"] = "file",
    suffixes: Collection[str] | None = None,
) -> Path:
    """Check that ``path`` can be written as a ``kind``, before any work is done.

    Parameters
    ----------
    path : str or Path
        The output path as given.
    key : str
        The option naming it (``--out``, ``--plot``), for the message.
    kind : {"file", "folder"}
        What will be written there.
    suffixes : collection of str, optional
        For a file, the accepted extensions (lower case, with the dot).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputError
        If ``path`` is of the wrong kind (a link, a device node, a FIFO or socket, a file for a
        folder or a folder for a file: see :func:`refuse_special`), has a wrong extension, or
        its folder cannot be written (read-only, not a folder, a pseudo file system such as
        ``/proc``).
    """
    dest = Path(path)
    want = "a file path" if kind == "file" else "a folder that can be written"
    refuse_special(dest, key=key, kind=kind)
    if kind == "file" and (dest.is_dir() or str(path).endswith(os.sep)):
        raise OutputError("is a folder", file=dest, key=key, expected=want)
    if suffixes is not None and dest.suffix.lower() not in suffixes:
        raise OutputError(
            f"unknown file extension {dest.suffix or '(none)'!r}",
            file=dest,
            key=key,
            expected="one of " + ", ".join(sorted(suffixes)),
        )
    if kind == "folder" and dest.exists() and not dest.is_dir():
        raise OutputError("is a file", file=dest, key=key, expected=want)
    # temporaries and staging folders go beside ``dest``: probe the folder that will hold them
    base = _nearest_existing(dest.parent)
    if not base.is_dir():
        raise OutputError(f"{base} is not a folder", file=dest, key=key, expected=want)
    try:
        fd, probe = tempfile.mkstemp(prefix=".fuzzynsb-probe.", dir=base)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise OutputError(
            f"cannot write in {base}: {exc.strerror or exc}", file=dest, key=key, expected=want
        ) from None
    if str(base).startswith(("/proc", "/sys")):  # pragma: no cover - probing fails there
        raise OutputError("a pseudo file system", file=dest, key=key, expected=want)
    return dest


def _make_parents(folder: Path, made: list[Path]) -> None:
    missing: list[Path] = []
    p = folder
    while not p.exists():
        missing.append(p)
        p = p.parent
    for d in reversed(missing):
        d.mkdir()
        made.append(d)


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _libc_renameat2() -> Callable[..., int] | None:
    name = ctypes.util.find_library("c")
    if name is None:  # pragma: no cover - not glibc/musl
        return None
    fn = getattr(ctypes.CDLL(name, use_errno=True), "renameat2", None)
    return None if fn is None else fn


_renameat2 = _libc_renameat2()


def _exchange(a: Path, b: Path) -> bool:
    """Swap folders ``a`` and ``b`` in one system call; ``False`` if the system cannot."""
    if _renameat2 is None:  # pragma: no cover
        return False
    rc = _renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (38, 22, 95):  # pragma: no cover - ENOSYS, EINVAL, EOPNOTSUPP: not supported
        return False
    raise OSError(err, os.strerror(err), str(b))


def _publish_folder(staging: Path, dest: Path, key: str | None) -> None:
    fd = os.open(dest.parent, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)  # one publisher at a time into this parent folder
        refuse_special(dest, key=key, kind="folder")  # it may have changed during the run
        if not os.path.lexists(dest):
            os.rename(staging, dest)
            return
        for entry in dest.iterdir():  # keep what the old folder has and the new run did not write
            if not (staging / entry.name).exists():
                if entry.is_dir() and not entry.is_symlink():
                    shutil.copytree(entry, staging / entry.name, symlinks=True)
                else:
                    shutil.copy2(entry, staging / entry.name, follow_symlinks=False)
        if _exchange(staging, dest):
            shutil.rmtree(staging)
            return
        old = Path(
            tempfile.mkdtemp(prefix=f".{dest.name}.old-", dir=dest.parent)
        )  # pragma: no cover
        os.rename(dest, old / dest.name)  # pragma: no cover
        os.rename(staging, dest)  # pragma: no cover
        shutil.rmtree(old)  # pragma: no cover
    finally:
        os.close(fd)


_RENAME_NOREPLACE = 1


def _publish_file(tmp: Path, dest: Path, key: str | None) -> None:
    """Rename ``tmp`` onto ``dest``, unless ``dest`` has become a link or special file.

    A new ``dest`` is created with ``renameat2(RENAME_NOREPLACE)``, which fails if anything
    appeared there meanwhile; only a ``dest`` that is, just now, a regular file is replaced.
    """
    if _renameat2 is not None:
        rc = _renameat2(
            _AT_FDCWD, os.fsencode(tmp), _AT_FDCWD, os.fsencode(dest), _RENAME_NOREPLACE
        )
        if rc == 0:
            return
        err = ctypes.get_errno()
        if err not in (errno.EEXIST, errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP):
            raise OSError(err, os.strerror(err), str(dest))
    refuse_special(dest, key=key, kind="file")
    os.replace(tmp, dest)


class Outputs:
    """The outputs of one run, published together when the ``with`` block succeeds.

    Use :func:`outputs`. :meth:`file` and :meth:`directory` hand out temporary paths beside
    their destinations; on success every folder is published (see the module) and every file
    renamed into place; on any exception (Ctrl-C too) every temporary, and every folder created
    for them, is removed and the destinations are left as they were. A write failure
    (:class:`OSError`: a full disk, a read-only file system) becomes an
    :class:`~fuzzynsb.errors.OutputError` naming the destination.
    """

    def __init__(self) -> None:
        self._files: list[tuple[Path, Path, str | None]] = []
        self._folders: list[tuple[Path, Path, str | None]] = []
        self._made: list[Path] = []

    def _temp_beside(self, dest: Path, key: str | None, folder: bool) -> Path:
        refuse_special(dest, key=key, kind="folder" if folder else "file")
        try:
            _make_parents(dest.parent, self._made)
            if folder:
                tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.staging-", dir=dest.parent))
            else:
                fd, name = tempfile.mkstemp(
                    prefix=f".{dest.name}.", suffix=dest.suffix, dir=dest.parent
                )
                os.close(fd)
                tmp = Path(name)
        except OSError as exc:
            raise _output_error(exc, dest, key) from None
        _PENDING.add(tmp)
        return tmp

    def file(self, path: str | Path, *, key: str | None = None) -> Path:
        """A temporary file (same extension) to write ``path``'s content into."""
        dest = Path(path)
        tmp = self._temp_beside(dest, key, folder=False)
        self._files.append((tmp, dest, key))
        return tmp

    def directory(self, path: str | Path, *, key: str | None = None) -> Path:
        """An empty staging folder to write the files of the folder ``path`` into."""
        dest = Path(path)
        tmp = self._temp_beside(dest, key, folder=True)
        self._folders.append((tmp, dest, key))
        return tmp

    def __enter__(self) -> Outputs:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if exc_type is None:
            try:
                self._publish()
            except BaseException:
                self._discard()
                raise
            return
        self._discard()
        if isinstance(exc, OSError) and not isinstance(exc, BrokenPipeError):
            dest, key = self._last()
            raise _output_error(exc, dest, key) from None

    def _last(self) -> tuple[Path | None, str | None]:
        entries = self._files + self._folders
        return (entries[-1][1], entries[-1][2]) if entries else (None, None)

    def _publish(self) -> None:
        mask = _umask()
        for tmp, dest, key in self._folders:
            try:
                os.chmod(tmp, 0o777 & ~mask)
                _publish_folder(tmp, dest, key)
            except OSError as exc:
                raise _output_error(exc, dest, key) from None
            _PENDING.discard(tmp)
        for tmp, dest, key in self._files:
            try:
                # mkstemp creates the file with mode 0600; give it the mode a plain open() would
                os.chmod(tmp, 0o666 & ~mask)
                _publish_file(tmp, dest, key)
            except OSError as exc:
                raise _output_error(exc, dest, key) from None
            _PENDING.discard(tmp)

    def _discard(self) -> None:
        for tmp, _, _ in self._files + self._folders:
            _remove(tmp)
            _PENDING.discard(tmp)
        for d in reversed(self._made):
            with contextlib.suppress(OSError):
                d.rmdir()  # only if still empty


def outputs() -> Outputs:
    """Start a set of outputs published together (see :class:`Outputs`)."""
    return Outputs()


def _output_error(exc: OSError, dest: Path | None, key: str | None) -> OutputError:
    return OutputError(
        f"cannot write: {exc.strerror or exc}", file=dest, key=key, expected="a writable path"
    )


@contextmanager
def atomic_path(path: str | Path, *, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it onto ``path``.

    On an exception the temporary file (and any folder made for it) is removed and ``path`` is
    left untouched. The parent folder is created if needed. ``suffix`` defaults to ``path``'s
    own suffix, so tools that infer a format from the extension (matplotlib, pillow) still do.
    """
    with outputs() as out:
        tmp = out.file(path)
        if suffix is not None and suffix != tmp.suffix:
            renamed = tmp.with_suffix(suffix)
            os.replace(tmp, renamed)
            _PENDING.discard(tmp)
            _PENDING.add(renamed)
            out._files[-1] = (renamed, Path(path), None)
            tmp = renamed
        yield tmp


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _write(path: str | Path, mode: str, writer: Callable[[IO[Any]], object]) -> Path:
    with atomic_path(path) as tmp, open(tmp, mode, encoding=None if "b" in mode else "utf-8") as fh:
        writer(fh)
    return Path(path)


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically."""
    return _write(path, "wb", lambda fh: fh.write(data))


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return _write(path, "w", lambda fh: fh.write(text))


def write_json(path: str | Path, obj: Any) -> Path:
    """Write ``obj`` as indented strict JSON (NaN and infinities as ``null``) atomically."""
    return write_text(path, json_text(obj, indent=2) + "\n")
