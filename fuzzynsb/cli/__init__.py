"""Command-line interface: ``fuzzynsb <command> ...``.

Each subcommand lives in its own module under :mod:`fuzzynsb.cli` and exposes
``register(subparsers)``, which adds its parser with :func:`fuzzynsb.cli.commands.add_command`
(that module holds every command's help texts) and so sets ``func`` (a callable taking the
parsed namespace and returning an exit code). A command's module is imported only when that
command is parsed (or its help or the documentation needs its arguments): ``fuzzynsb --help``
imports neither numpy nor any command. The CLI may import every other subpackage; nothing
imports it. Exit codes are shared by every command and defined in :mod:`fuzzynsb.errors`
(:func:`fuzzynsb.errors.exit_code`):

* 0 -- success;
* 1 -- a valid input whose result is negative (a design violating eq. (4), a bound not proved,
  an infeasible optimisation);
* 2 -- invalid input (the message names the file, line, key and what was expected), a usage
  error, an input over a resource limit, an output path that cannot be written, a run that
  cannot go on, or a solver failure: one error line, no traceback;
* 130 -- interrupted (Ctrl-C): nothing of the run is left behind;
* 143 -- ended by SIGTERM (``kill PID``), handled as Ctrl-C is: nothing is left behind;
* 141 -- the reader of the output went away (``fuzzynsb ... | head``): quietly, no message.

The environment is checked when a command is loaded, before its libraries are imported: a
``NUMBA_NUM_THREADS`` that is not a whole number in 1 .. :data:`~fuzzynsb.io.limits.MAX_THREADS`
or an ``MPLBACKEND`` that matplotlib does not know is one error line (exit 2). A closed standard
output or error (``>&-``) is treated as ``/dev/null``; text the terminal's encoding cannot show
(``PYTHONIOENCODING=ascii``) is printed with backslash escapes; a standard output that fails
otherwise (``> /dev/full``) is one error line, exit 2.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import io
import os
import signal
import sys
import threading
from collections.abc import Sequence
from types import FrameType
from typing import TYPE_CHECKING, Any, NoReturn

from fuzzynsb import __version__
from fuzzynsb.cli.commands import COMMAND_TEXT
from fuzzynsb.errors import (
    EXIT_ERROR,
    EXIT_INTERRUPTED,
    EXIT_TERMINATED,
    FuzzyNSBError,
    InputError,
    OutputError,
    Terminated,
    exit_code,
    message_line,
)
from fuzzynsb.io.atomic import discard_staging
from fuzzynsb.io.limits import MAX_THREADS

__all__ = ["COMMANDS", "build_parser", "main"]

#: Subcommand modules, in the order ``--help`` lists them.
COMMANDS: tuple[str, ...] = tuple(COMMAND_TEXT)

#: Seconds between Ctrl-C (or SIGTERM) and a forced exit if the run does not unwind by itself.
INTERRUPT_GRACE = 1.0

#: The line each signal leaves on stderr, and its exit code.
_SIGNALS: dict[int, tuple[str, int]] = {
    signal.SIGINT: ("fuzzynsb: interrupted", EXIT_INTERRUPTED),
    signal.SIGTERM: ("fuzzynsb: terminated", EXIT_TERMINATED),
}
_said: list[str] = []  # the signal line, once printed
_say_lock = threading.Lock()


class _Parser(argparse.ArgumentParser):
    """An argparse parser whose usage errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> NoReturn:
        text = message_line(f"{self.prog}: error: {message} (see {self.prog} --help)")
        self.exit(EXIT_ERROR, text + "\n")


class _CommandParser(_Parser):
    """A subcommand's parser whose arguments are added when first needed.

    The command's module (``fuzzynsb.cli.<name>``) is imported, and its ``register`` run
    against this parser, the first time anything reads the parser's actions: parsing its
    arguments, printing its help, or the documentation's CLI reference. Defaults set on it
    before that (``set_defaults``) are kept.
    """

    _lazy_module: str | None = None

    @property
    def _actions(self) -> list[argparse.Action]:
        module, self._lazy_module = self._lazy_module, None
        if module is not None:
            _check_environment()  # before the command's libraries are imported
            earlier = dict(self._defaults)  # set_defaults before the load wins over register's
            importlib.import_module(module).register(_Attach(self))
            self._defaults.update(earlier)
        return self._loaded_actions

    @_actions.setter
    def _actions(self, value: list[argparse.Action]) -> None:
        self._loaded_actions = value


if TYPE_CHECKING:
    _SubParsers = argparse._SubParsersAction[argparse.ArgumentParser]
else:  # not subscriptable at run time
    _SubParsers = argparse._SubParsersAction


class _Attach(_SubParsers):
    """What a command's ``register`` receives: ``add_parser`` hands back the existing parser."""

    def __init__(self, parser: _CommandParser) -> None:  # no super(): a stand-in
        self._parser = parser

    def add_parser(self, name: str, **kwargs: Any) -> argparse.ArgumentParser:
        return self._parser


def build_parser() -> argparse.ArgumentParser:
    """Build the full argument parser (also used to generate the CLI reference in the docs).

    The subcommands' arguments are added lazily (see :class:`_CommandParser`), so building the
    parser imports no command module.
    """
    parser = _Parser(
        prog="fuzzynsb",
        description="Fuzzy swarm control with NSB multitasking, and a verifier for its theorem.",
    )
    parser.add_argument("--version", action="version", version=f"fuzzynsb {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_CommandParser)
    sub.required = True
    for name in COMMANDS:
        text = COMMAND_TEXT[name]
        child = sub.add_parser(name, help=text.help, description=text.description)
        child._lazy_module = f"fuzzynsb.cli.{name}"
    return parser


#: matplotlib's built-in backends (``MPLBACKEND``); any other name is checked by matplotlib.
_BACKEND_NAMES = (
    "agg cairo gtk3agg gtk3cairo gtk4agg gtk4cairo macosx nbagg notebook pdf pgf ps qt5agg "
    "qt5cairo qtagg qtcairo svg template tkagg tkcairo webagg wx wxagg wxcairo"
)
_BACKENDS = frozenset(_BACKEND_NAMES.split())


def _check_environment() -> None:
    """Refuse environment variables the libraries would crash on, before importing them."""
    threads = os.environ.get("NUMBA_NUM_THREADS")
    if threads is not None:
        text = threads.strip()
        if not (text.isdigit() and len(text) <= 6 and 1 <= int(text) <= MAX_THREADS):
            raise InputError(
                f"got {threads[:40]!r}",
                key="environment variable NUMBA_NUM_THREADS",
                expected=f"a whole number from 1 to {MAX_THREADS}, or the variable unset",
            )
    backend = os.environ.get("MPLBACKEND")
    if backend and backend.lower() not in _BACKENDS and not backend.startswith("module://"):
        try:
            import matplotlib  # noqa: F401  (it validates MPLBACKEND on import)
        except ValueError:
            raise InputError(
                f"{backend[:40]!r} is not a matplotlib backend",
                key="environment variable MPLBACKEND",
                expected="a backend such as agg (fuzzynsb draws only to files), or the variable "
                "unset",
            ) from None


class _Stdout(io.TextIOBase):
    """Standard output whose write failures (a full disk, a bad descriptor) are errors.

    A failed write or flush raises :class:`~fuzzynsb.errors.OutputError` (exit 2, one line);
    after it, nothing more is written. A closed pipe stays a :class:`BrokenPipeError` (141).
    """

    def __init__(self, stream: io.TextIOBase) -> None:
        super().__init__()
        self._stream = stream
        self._failed = False

    def _guard(self, action: Any, *args: Any) -> Any:
        if self._failed:
            return None
        try:
            return action(*args)
        except BrokenPipeError:
            raise
        except OSError as exc:
            self._failed = True
            raise OutputError(
                f"cannot write to standard output: {exc.strerror or exc}",
                expected="a standard output that can be written",
            ) from None

    def write(self, text: str) -> int:
        written = self._guard(self._stream.write, text)
        return len(text) if written is None else int(written)

    def flush(self) -> None:
        self._guard(self._stream.flush)

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self._stream.fileno()

    def isatty(self) -> bool:
        return self._stream.isatty()

    @property
    def encoding(self) -> str:  # type: ignore[override]
        return self._stream.encoding

    @property
    def errors(self) -> str | None:  # type: ignore[override]
        return self._stream.errors


def _open_streams() -> None:
    """Standard streams that cannot crash the program (see the module)."""
    for fd, name in ((0, "stdin"), (1, "stdout"), (2, "stderr")):
        try:
            os.fstat(fd)
        except OSError:  # closed (``>&-``): /dev/null, so no file opened later becomes fd 0-2
            devnull = os.open(os.devnull, os.O_RDONLY if fd == 0 else os.O_WRONLY)
            if devnull != fd:
                os.dup2(devnull, fd)
                os.close(devnull)
            mode = "r" if fd == 0 else "w"
            setattr(sys, name, open(fd, mode, closefd=False, errors="backslashreplace"))  # noqa: SIM115
    for stream in (sys.stdout, sys.stderr):
        if isinstance(stream, io.TextIOWrapper):
            stream.reconfigure(errors="backslashreplace")
    if isinstance(sys.stdout, io.TextIOWrapper):
        sys.stdout = _Stdout(sys.stdout)


def _say_error(line: str) -> None:
    """Print an error line on stderr, bounded and escaped (:func:`~fuzzynsb.errors.message_line`).

    A standard error that cannot be written cannot be told anything.
    """
    with contextlib.suppress(OSError, ValueError):
        print(message_line(line), file=sys.stderr)


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_ERROR
    except InputError as exc:  # the environment, checked when a command is loaded
        _say_error(f"fuzzynsb: error: {exc}")
        return exit_code(exc)
    try:
        code: int = args.func(args)
        sys.stdout.flush()  # a closed pipe or a full disk shows here, not at interpreter exit
    except FuzzyNSBError as exc:
        _say_error(f"fuzzynsb {args.command}: error: {exc}")
        return exit_code(exc)
    return code


def _say(line: str) -> None:
    """Print the signal line on stderr, once per process."""
    with _say_lock:
        if _said:
            return
        _said.append(line)
    with contextlib.suppress(OSError, ValueError):
        print(line, file=sys.stderr)


def _quit_now(code: int, line: str | None = None) -> NoReturn:
    """Remove staging folders, flush and end the process at once (lingering threads too)."""
    discard_staging()
    if line is not None:
        _say(line)
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # a closed pipe: nothing more to say
            stream.flush()
    os._exit(code)


def _on_signal(signum: int, frame: FrameType | None) -> None:
    """First Ctrl-C or SIGTERM: unwind, and force the exit if that stalls.

    Raises :class:`KeyboardInterrupt` for SIGINT and :class:`~fuzzynsb.errors.Terminated` (a
    subclass) for SIGTERM, so everything that cleans up after Ctrl-C cleans up after both. A
    second signal of either kind, or :data:`INTERRUPT_GRACE` seconds without unwinding, ends
    the process at once with the first signal's code.
    """
    line, code = _SIGNALS[signum]
    timer = threading.Timer(INTERRUPT_GRACE, _quit_now, (code, line))
    timer.daemon = True
    timer.start()
    for other in _SIGNALS:
        signal.signal(other, lambda s, f: _quit_now(code, line))
    raise Terminated if signum == signal.SIGTERM else KeyboardInterrupt


def _silence_stdout() -> None:
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # no real stdout (a test's capture): nothing to redirect
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI with ``argv`` (default: ``sys.argv[1:]``) and return the exit code.

    Usage errors and every :class:`~fuzzynsb.errors.FuzzyNSBError` are one line on stderr;
    Ctrl-C returns 130, SIGTERM 143 (run as the program) and a closed output pipe 141 (see
    :mod:`fuzzynsb.errors`). Run as the program (``argv`` omitted, in the main thread), an
    interrupted or terminated run ends the process with :func:`os._exit` once the staging
    folders are removed, so worker threads still draining their queues cannot hold it; so does
    a signal that has not unwound within :data:`INTERRUPT_GRACE` seconds.
    """
    program = argv is None and threading.current_thread() is threading.main_thread()
    if program:
        _open_streams()
        for signum in _SIGNALS:
            signal.signal(signum, _on_signal)
    try:
        return _run(argv)
    except KeyboardInterrupt as exc:
        code = exit_code(exc)
        line = _SIGNALS[signal.SIGTERM if code == EXIT_TERMINATED else signal.SIGINT][0]
        if program:
            _say(line)
        else:
            print(line, file=sys.stderr)
    except BrokenPipeError as exc:  # e.g. `fuzzynsb design x.yaml --json | head -c 100`
        _silence_stdout()
        code = exit_code(exc)
    if program:  # end here: worker threads and interpreter shutdown may not be quick
        _quit_now(code)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
