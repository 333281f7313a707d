"""Exceptions raised by fuzzynsb.

Every error the toolkit raises on purpose is a :class:`FuzzyNSBError`. Concrete errors also
subclass the builtin that fits (``ValueError`` for bad input, ``RuntimeError`` for a run that
cannot go on) and carry structured fields, so callers can react without parsing messages.
"""

from __future__ import annotations

from pathlib import Path

__all__ = [
    "FuzzyNSBError",
    "InputError",
    "OptimizationError",
    "RuleFileError",
    "ScenarioError",
    "SimulationError",
]


class FuzzyNSBError(Exception):
    """Base class of every error raised by fuzzynsb."""


class InputError(FuzzyNSBError, ValueError):
    """A problem with a user-supplied file or value.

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


class SimulationError(FuzzyNSBError, RuntimeError):
    """A simulation that cannot go on (non-finite state, a step that moves too far).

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
    """A solver failure (not an infeasible problem, which is a result, not an error)."""
