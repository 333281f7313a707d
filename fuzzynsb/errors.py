"""Exceptions raised by fuzzynsb, and the exit codes of the command line.

Every error the toolkit raises on purpose is a :class:`FuzzyNSBError`. Concrete errors also
subclass the builtin that fits (``ValueError`` for bad input, ``RuntimeError`` for a run that
cannot go on) and carry structured fields, so callers can react without parsing messages.

Exit codes are defined here once, and :func:`exit_code` is the one place that maps an exception
to one (the command line's ``main`` uses nothing else):

* ``0`` -- success;
* :data:`EXIT_NEGATIVE` (1) -- a valid input whose result is negative (a design violating
  eq. (4), a bound not proved, an infeasible optimisation). That is a *result*, returned by a
  command, never raised;
* :data:`EXIT_ERROR` (2) -- every :class:`FuzzyNSBError` (its :attr:`~FuzzyNSBError.exit_code`):
  invalid input (:class:`InputError`, :class:`RuleFileError`, :class:`ScenarioError`, and
  argparse's usage errors), a simulation that cannot go on (:class:`SimulationError`) or a
  solver failure (:class:`OptimizationError`);
* :data:`EXIT_INTERRUPTED` (130) -- interrupted with Ctrl-C (SIGINT);
* :data:`EXIT_TERMINATED` (143) -- ended by SIGTERM (``kill PID``): 128 + SIGTERM. The command
  line turns SIGTERM into :class:`Terminated`, a :class:`KeyboardInterrupt`, so a run unwinds
  from it exactly as from Ctrl-C;
* :data:`EXIT_BROKEN_PIPE` (141) -- the reader of the output went away (``| head``): 128 +
  SIGPIPE, as shells report a program ended by a closed pipe. Not a negative result.

An output path that cannot be written is an :class:`OutputError`, and an input over one of the
resource limits of :mod:`fuzzynsb.io.limits` a :class:`LimitError`: both are input errors (2).

An error is printed as one line through :func:`message_line`: whitespace collapsed, control
characters escaped (no raw NUL or terminal escape reaches the screen), every quoted value or
unbroken word longer than :data:`MAX_QUOTED` characters cut in the middle, and the line at most
:data:`MAX_MESSAGE` characters.

>>> exit_code(ScenarioError("bad")), exit_code(OptimizationError("solver failed"))
(2, 2)
>>> exit_code(KeyboardInterrupt()), exit_code(Terminated()), exit_code(BrokenPipeError())
(130, 143, 141)
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import ClassVar, Final

__all__ = [
    "EXIT_BROKEN_PIPE",
    "EXIT_ERROR",
    "EXIT_INTERRUPTED",
    "EXIT_NEGATIVE",
    "EXIT_TERMINATED",
    "MAX_MESSAGE",
    "MAX_QUOTED",
    "CertificateFileError",
    "FuzzyNSBError",
    "InputError",
    "LimitError",
    "OptimizationError",
    "OutputError",
    "RuleFileError",
    "ScenarioError",
    "SimulationError",
    "Terminated",
    "exit_code",
    "message_line",
]

#: A valid input with a negative result (returned by a command, not raised).
EXIT_NEGATIVE: Final = 1
#: An error: invalid input, a run that cannot go on, a solver failure.
EXIT_ERROR: Final = 2
#: Interrupted (Ctrl-C): 128 + SIGINT, as shells report it.
EXIT_INTERRUPTED: Final = 130
#: Ended by SIGTERM (``kill PID``): 128 + SIGTERM, as shells report it.
EXIT_TERMINATED: Final = 143
#: The output pipe was closed by its reader: 128 + SIGPIPE, as shells report it.
EXIT_BROKEN_PIPE: Final = 141


#: Longest quoted value or unbroken word an error line shows (longer: cut in the middle).
MAX_QUOTED: Final = 200
#: Longest error line printed (longer: cut in the middle).
MAX_MESSAGE: Final = 1000

# a quoted value (as repr writes it) or a word; a quote left open is taken as a word
_TOKEN = re.compile(r"""'(?:[^'\\]|\\.)*'|"(?:[^"\\]|\\.)*"|\S+""")


def _middle(text: str, limit: int) -> str:
    """``text`` with its middle replaced by `` ... ``: at most ``limit`` characters."""
    if len(text) <= limit:
        return text
    head = (limit - 5) // 2
    return text[:head] + " ... " + text[len(text) - (limit - 5 - head) :]


def message_line(text: str) -> str:
    r"""``text`` as one printable line of bounded length (see the module).

    >>> print(message_line("bad key 'a\x00b'  and\n\x1b[31m red"))
    bad key 'a\x00b' and \x1b[31m red
    >>> line = message_line("got '" + "9" * 5000 + "' (expected a number)")
    >>> len(line), line[-30:]
    (224, "999999999' (expected a number)")
    """
    text = _middle(text, 100 * MAX_MESSAGE)  # bounds the work below
    text = "".join(c if c.isprintable() or c.isspace() else repr(c)[1:-1] for c in text)
    text = " ".join(text.split())
    text = _TOKEN.sub(lambda m: _middle(m.group(0), MAX_QUOTED), text)
    return _middle(text, MAX_MESSAGE)


class FuzzyNSBError(Exception):
    """Base class of every error raised by fuzzynsb.

    Attributes
    ----------
    exit_code:
        Exit code of the command line when this error stops a command.
    """

    exit_code: ClassVar[int] = EXIT_ERROR


class InputError(FuzzyNSBError, ValueError):
    """A problem with a user-supplied file or value (exit code :data:`EXIT_ERROR`).

    Parameters
    ----------
    message:
        What is wrong and what was expected.
    file:
        The file in question, if any.
    line:
        1-based line number in ``file`` where YAML gives one.
    key:
        Dotted key path of the offending value (``input.terms.NB``), if any.
    expected:
        A short description of what was expected.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | Path | None = None,
        line: int | None = None,
        key: str | None = None,
        expected: str | None = None,
    ) -> None:
        self.message = message
        self.file = None if file is None else str(file)
        self.line = line
        self.key = key
        self.expected = expected
        super().__init__(self._format())

    def _format(self) -> str:
        where = ""
        if self.file is not None:
            where = self.file
            if self.line is not None:
                where += f":{self.line}"
            where += ": "
        key = f"{self.key}: " if self.key else ""
        text = f"{where}{key}{self.message}"
        if self.expected:
            text += f" (expected {self.expected})"
        return text


class RuleFileError(InputError):
    """An invalid ``rules.yaml`` design file."""


class ScenarioError(InputError):
    """An invalid ``scenario.yaml`` file or ``--set`` override."""


class CertificateFileError(InputError):
    """A certificate file (``certificate.json``) that cannot be read, is malformed, or is not
    about the design it is checked against (exit 2)."""


class OutputError(InputError):
    """An output path that cannot be written (wrong kind, read-only, full; exit 2)."""


class LimitError(InputError):
    """A valid input whose run would exceed a resource limit (memory or work; exit 2).

    The message gives the estimate, the limit and how to go further (see
    :mod:`fuzzynsb.io.limits`).
    """


class SimulationError(FuzzyNSBError, RuntimeError):
    """A simulation that cannot go on (non-finite state, a step that moves too far).

    Exit code :data:`EXIT_ERROR`: the scenario asked for a run that cannot be done as given.

    Parameters
    ----------
    message:
        What happened and what to try.
    step:
        The step index at which it happened, if known.
    """

    def __init__(self, message: str, *, step: int | None = None) -> None:
        self.message = message
        self.step = step
        super().__init__(message if step is None else f"step {step}: {message}")


class OptimizationError(FuzzyNSBError, RuntimeError):
    """A solver failure (not an infeasible problem, which is a result, not an error).

    Exit code :data:`EXIT_ERROR`, as for invalid input: there is no result to report.
    """


class Terminated(KeyboardInterrupt):
    """SIGTERM received: unwinds like Ctrl-C (a :class:`KeyboardInterrupt`), exit 143.

    Deliberately not a :class:`FuzzyNSBError` (nor an :class:`Exception`): nothing that handles
    errors may catch it, and everything that cleans up after Ctrl-C cleans up after it too.
    """


def exit_code(exc: BaseException) -> int:
    """The command line's exit code for ``exc``.

    Parameters
    ----------
    exc:
        A :class:`FuzzyNSBError` (its :attr:`~FuzzyNSBError.exit_code`), a
        :class:`Terminated` (:data:`EXIT_TERMINATED`), any other :class:`KeyboardInterrupt`
        (:data:`EXIT_INTERRUPTED`) or a :class:`BrokenPipeError` (the reader of the output went
        away: :data:`EXIT_BROKEN_PIPE`, the output is incomplete).

    Raises
    ------
    TypeError
        For any other exception: it is a bug, and must surface as a traceback.
    """
    if isinstance(exc, FuzzyNSBError):
        return exc.exit_code
    if isinstance(exc, Terminated):
        return EXIT_TERMINATED
    if isinstance(exc, KeyboardInterrupt):
        return EXIT_INTERRUPTED
    if isinstance(exc, BrokenPipeError):
        return EXIT_BROKEN_PIPE
    raise TypeError(f"no exit code for {type(exc).__name__}")
