"""Checks of input values, written once and shared by every parser and the API.

Two layers, one set of rules:

* plain functions for values handed to the API or the command line (:func:`robot_count`,
  :func:`dimension`, :func:`integer`, :func:`positive_number`), which raise
  :class:`~fuzzynsb.errors.InputError` naming the key;
* a :class:`Reader` bound to one document (a ``rules.yaml`` or ``scenario.yaml``, or a plain
  mapping), whose typed reads raise the document's error class (``RuleFileError``,
  ``ScenarioError``) with the file, the line, the key path and what was expected.

Numbers are read the same way everywhere: integers, floats, :class:`~fractions.Fraction` and
numeric strings (``"1/3"``, and ``1e-3``, which PyYAML's YAML 1.1 resolver leaves as a string),
exactly as written when the literal text of the value is known (``0.1`` is 1/10, not the
nearest double). Booleans, ``null`` and non-finite numbers are never numbers.

Examples
--------
>>> robot_count(30)
30
>>> robot_count(1)
Traceback (most recent call last):
...
fuzzynsb.errors.InputError: robots: robots must be an integer >= 2, got 1
>>> dimension(3)
3
>>> r = Reader()
>>> r.number(("x",), "1e-3"), r.number(("x",), 0.1, above=0)
(Fraction(1, 1000), Fraction(1, 10))
>>> r.integer(("steps",), -1, minimum=0)
Traceback (most recent call last):
...
fuzzynsb.errors.InputError: steps: got -1 (expected an integer >= 0)
"""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

from fuzzynsb.errors import InputError
from fuzzynsb.io.limits import MAX_SEED
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, format_key, line_of

__all__ = [
    "Reader",
    "dimension",
    "integer",
    "number",
    "positive_number",
    "robot_count",
    "seed",
    "type_name",
]


def integer(
    value: object, *, key: str, minimum: int | None = None, maximum: int | None = None
) -> int:
    """``value`` if it is an ``int`` (not a ``bool``) within ``[minimum, maximum]``."""
    if (
        isinstance(value, int)
        and not isinstance(value, bool)
        and (minimum is None or value >= minimum)
        and (maximum is None or value <= maximum)
    ):
        return value
    want = _integer_expectation(minimum, maximum, group=False)
    raise InputError(f"{key.lstrip('-')} must be {want}, got {value!r}", key=key)


def robot_count(value: object, *, key: str = "robots") -> int:
    """A number of robots: an integer ``>= 2``."""
    return integer(value, key=key, minimum=2)


def dimension(value: object, *, key: str = "dim") -> int:
    """A spatial dimension: 1, 2 or 3."""
    return integer(value, key=key, minimum=1, maximum=3)


def seed(value: object, *, key: str = "seed") -> int:
    """A random seed: an integer from 0 to :data:`~fuzzynsb.io.limits.MAX_SEED` (everywhere).

    >>> seed(2**32)
    Traceback (most recent call last):
    ...
    fuzzynsb.errors.InputError: seed: seed must be an integer from 0 to 4294967295, got 4294967296
    """
    return integer(value, key=key, minimum=0, maximum=MAX_SEED)


def number(
    value: object, *, key: str, above: float | None = None, below: float | None = None
) -> float:
    """A finite number (``bool`` refused), ``> above`` and ``< below`` where given.

    >>> number(1.1, key="--cell-ratio", above=1, below=1.25)
    1.1
    """
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or (above is not None and value <= above)
        or (below is not None and value >= below)
    ):
        want = "a finite number" + _bounds_text(above, None, below)
        raise InputError(f"{key.lstrip('-')} must be {want}, got {value!r}", key=key)
    return float(value)


def positive_number(value: object, *, key: str) -> float:
    """A finite number ``> 0`` (``bool`` refused)."""
    return number(value, key=key, above=0)


def type_name(value: object) -> str:
    """The YAML name of ``value``'s type (``null``, ``boolean``, ``string``, ``mapping``...).

    >>> type_name(None), type_name(True), type_name({}), type_name([]), type_name(2.5)
    ('null', 'boolean', 'mapping', 'list', 'float')
    """
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, str):
        return "string"
    if isinstance(value, Mapping):
        return "mapping"
    if isinstance(value, Sequence):
        return "list"
    return type(value).__name__


def _integer_expectation(minimum: int | None, maximum: int | None, *, group: bool = True) -> str:
    fmt = "{:,}" if group else "{}"
    if minimum is not None and maximum is not None:
        return f"an integer from {fmt.format(minimum)} to {fmt.format(maximum)}"
    if minimum is not None:
        return f"an integer >= {fmt.format(minimum)}"
    if maximum is not None:
        return f"an integer <= {fmt.format(maximum)}"
    return "an integer"


def _key_text(key: object) -> str:
    """A mapping key as YAML writes it (``null``, ``true``, ``3``, ``name``)."""
    if isinstance(key, str):
        return key
    if key is None:
        return "null"
    if isinstance(key, bool):
        return "true" if key else "false"
    return str(key)


_NON_FINITE = {"inf", "infinity", "nan", ".inf", ".nan"}
_FLOAT_MAX = Fraction(sys.float_info.max)
#: Exponent digits of a numeric string (``1e-3``): four or more would build huge integers.
_EXPONENT = re.compile(r"[eE][-+]?(\d+)$")


def _short(value: object, limit: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


@dataclass(frozen=True)
class Reader:
    """Typed reads of the values of one document, with errors that say where and what.

    Every read takes the key path of the value (for the message and the line) and the value
    itself, and either returns it converted or raises ``error`` naming the file, the line, the
    key path and the expectation.

    Attributes
    ----------
    source:
        The file named in errors, if any.
    lines:
        1-based line of each key path (:attr:`~fuzzynsb.io.yamldoc.YamlDocument.lines`).
    raw:
        Literal text of each scalar (:attr:`~fuzzynsb.io.yamldoc.YamlDocument.raw`): numbers
        are read exactly from it.
    error:
        The :class:`~fuzzynsb.errors.InputError` subclass raised.
    overridden:
        Key paths whose values were replaced after the document was read (``--set``): values
        at or below them have no line and no literal text, and their errors say so.
    magnitude:
        Largest absolute value of any number of the document, if limited.
    """

    source: Path | None = None
    lines: Mapping[KeyPath, int] = field(default_factory=dict, repr=False)
    raw: Mapping[KeyPath, str] = field(default_factory=dict, repr=False)
    error: type[InputError] = InputError
    overridden: Collection[KeyPath] = ()
    magnitude: float | None = None

    @classmethod
    def of(
        cls,
        doc: YamlDocument | None,
        *,
        source: str | Path | None = None,
        error: type[InputError] = InputError,
        overridden: Collection[KeyPath] = (),
        magnitude: float | None = None,
    ) -> Reader:
        """A reader of ``doc`` (``None``: a plain mapping, without lines or literal text)."""
        src = Path(source) if source is not None else (None if doc is None else doc.path)
        return cls(
            source=src,
            lines={} if doc is None else doc.lines,
            raw={} if doc is None else doc.raw,
            error=error,
            overridden=overridden,
            magnitude=magnitude,
        )

    # ----------------------------------------------------------------- locations and errors

    def is_overridden(self, path: KeyPath) -> bool:
        """Whether the value at ``path`` (or one of its ancestors) was overridden."""
        return any(tuple(path[: len(t)]) == tuple(t) for t in self.overridden)

    def line(self, path: KeyPath) -> int | None:
        """Line of ``path``, or of its nearest ancestor that has one (``None`` if overridden)."""
        return None if self.is_overridden(path) else line_of(self.lines, path)

    def text(self, path: KeyPath) -> str | None:
        """Literal source text of the scalar at ``path``, if known and not overridden."""
        if self.is_overridden(path):
            return None
        return self.raw.get(tuple(path))

    def fail(self, path: KeyPath, message: str, expected: str | None = None) -> InputError:
        """The error (to ``raise``) for the value at ``path``."""
        if self.is_overridden(path):
            message += " (from --set)"
        else:
            inner = sorted(format_key(t) for t in self.overridden if tuple(t[: len(path)]) == path)
            if inner:  # e.g. --set robots.init.positions=... next to the file's robots.init.box
                message += " (after --set " + ", ".join(inner) + ")"
        return self.error(
            message,
            file=self.source,
            line=self.line(path),
            key=format_key(path) or None,
            expected=expected,
        )

    def missing(self, path: KeyPath, expected: str | None = None) -> InputError:
        """The error for a required key ``path[-1]`` absent from the mapping at ``path[:-1]``."""
        return self.fail(path, f"missing key {path[-1]!r}", expected or f"a {path[-1]!r} entry")

    # ----------------------------------------------------------------- structure

    def mapping(
        self,
        path: KeyPath,
        value: object,
        *,
        keys: Iterable[str] | None = None,
        required: Iterable[str] = (),
        expected: str | None = None,
    ) -> Mapping[str, Any]:
        """A mapping whose keys are among ``keys`` (any, if ``None``) and include ``required``.

        An unknown key is reported at its own path, a missing one at the mapping's.
        """
        allowed = None if keys is None else tuple(keys)
        if not isinstance(value, Mapping):
            want = expected or (
                "a mapping" if allowed is None else "a mapping with keys " + ", ".join(allowed)
            )
            raise self.fail(path, f"got {type_name(value)}", want)
        if allowed is not None:
            for k in value:
                if not isinstance(k, str) or k not in allowed:
                    name = _key_text(k)
                    shown = repr(k) if isinstance(k, str) else name
                    raise self.fail(
                        (*path, name), f"unknown key {shown}", "one of " + ", ".join(allowed)
                    )
        for k in required:
            if k not in value:
                raise self.fail(path, f"missing key {k!r}", f"a {k!r} entry")
        return value

    def sequence(self, path: KeyPath, value: object, *, expected: str = "a list") -> Sequence[Any]:
        """A list (a string is not one)."""
        if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
            raise self.fail(path, f"got {type_name(value)}", expected)
        return value

    # ----------------------------------------------------------------- scalars

    def number(
        self,
        path: KeyPath,
        value: object,
        *,
        above: float | None = None,
        at_least: float | None = None,
        below: float | None = None,
        expected: str | None = None,
    ) -> Fraction:
        """A finite number, exactly as written, within the given bounds.

        Parameters
        ----------
        above, at_least, below:
            Bounds: the value must be ``> above``, ``>= at_least`` and ``< below``.
        expected:
            The expectation named in errors (default: ``a finite number > 0`` for a value that
            is no number, ``a number > 0`` for one out of bounds, and the like).
        """
        bounds = _bounds_text(above, at_least, below)
        x = self._fraction(path, value, expected or "a finite number" + bounds)
        want = expected or ("a number" + bounds if bounds else "a finite number")
        if self.magnitude is not None and abs(x) > self.magnitude:
            raise self.fail(path, f"got {value!r}, beyond +-{self.magnitude:g}", want)
        if (
            (above is not None and not x > above)
            or (at_least is not None and not x >= at_least)
            or (below is not None and not x < below)
        ):
            raise self.fail(path, f"got {float(x):g}", want)
        return x

    def numbers(
        self,
        path: KeyPath,
        value: object,
        *,
        length: int | None = None,
        noun: str = "numbers",
        scalar: bool = False,
        expected: str | None = None,
    ) -> tuple[Fraction, ...]:
        """A list of finite numbers (of ``length`` items if given), exactly as written.

        With ``scalar``, a bare number stands for a list of one.
        """
        if length is None:
            want = expected or "a list of numbers"
        else:
            want = expected or f"a list of {length} finite number{'s' if length != 1 else ''}"
        if scalar and _is_number(value):
            return (self.number(path, value, expected=want),)
        seq = self.sequence(path, value, expected=want)
        if length is not None and len(seq) != length:
            raise self.fail(path, f"got {len(seq)} {noun}", want)
        return tuple(self.number((*path, i), v, expected=want) for i, v in enumerate(seq))

    def integer(
        self,
        path: KeyPath,
        value: object,
        *,
        minimum: int | None = None,
        maximum: int | None = None,
        expected: str | None = None,
    ) -> int:
        """An integer in ``[minimum, maximum]`` (an integral number such as ``1e3`` counts)."""
        want = expected or _integer_expectation(minimum, maximum)
        x = self._fraction(path, value, want)
        if x.denominator != 1:
            raise self.fail(path, f"got {value!r}", want)
        n = int(x)
        if (minimum is not None and n < minimum) or (maximum is not None and n > maximum):
            shown = f"{n:,}"
            raise self.fail(path, f"got {shown if len(shown) <= 40 else f'{n:.3e}'}", want)
        return n

    def choice(
        self, path: KeyPath, value: object, options: Sequence[str], *, expected: str | None = None
    ) -> str:
        """One of the strings ``options``."""
        if not isinstance(value, str) or value not in options:
            raise self.fail(path, f"got {value!r}", expected or "one of " + ", ".join(options))
        return value

    def string(
        self, path: KeyPath, value: object, *, nonempty: bool = False, expected: str = "a string"
    ) -> str:
        """A string (not blank, with ``nonempty``)."""
        if not isinstance(value, str) or (nonempty and not value.strip()):
            raise self.fail(path, f"got {type_name(value)}", expected)
        return value

    # ----------------------------------------------------------------- helpers

    def _fraction(self, path: KeyPath, value: object, want: str) -> Fraction:
        x = self._parse(path, value, want)
        if abs(x) > _FLOAT_MAX:
            raise self.fail(path, f"got {_short(value)}, beyond the range of floats", want)
        return x

    def _parse(self, path: KeyPath, value: object, want: str) -> Fraction:
        if isinstance(value, bool) or value is None:
            raise self.fail(path, f"got {type_name(value)} {value!r}", want)
        if isinstance(value, Fraction):
            return value
        if isinstance(value, int):
            return Fraction(value)
        if isinstance(value, float):
            if not math.isfinite(value):
                raise self.fail(path, f"got non-finite number {value!r}", want)
            text = self.text(path)
            try:
                exact = Fraction(text.strip()) if text is not None else Fraction(repr(value))
            except (ValueError, ZeroDivisionError):
                exact = Fraction(repr(value))
            if float(exact) != value:  # the text did not denote this float: trust the float
                exact = Fraction(repr(value))
            return exact
        if isinstance(value, str):
            text = value.strip()
            exponent = _EXPONENT.search(text)
            if exponent is not None and len(exponent.group(1).lstrip("0")) > 3:
                raise self.fail(path, f"got {_short(value)}, an exponent out of range", want)
            try:
                return Fraction(text)
            except (ValueError, ZeroDivisionError):
                if text.lower().lstrip("+-") in _NON_FINITE:
                    raise self.fail(path, f"got non-finite number {value!r}", want) from None
                raise self.fail(path, f"got string {value!r}", want) from None
        raise self.fail(path, f"got {type_name(value)}", want)


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float, Fraction)) and not isinstance(value, bool)


def _bounds_text(above: float | None, at_least: float | None, below: float | None) -> str:
    parts = []
    if above is not None:
        parts.append(f"> {above:g}")
    if at_least is not None:
        parts.append(f">= {at_least:g}")
    if below is not None:
        parts.append(f"< {below:g}")
    return " " + " and ".join(parts) if parts else ""
