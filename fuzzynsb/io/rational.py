"""Exact rationals in JSON documents: written as ``"p/q"`` strings, read back through a Reader.

A certificate file (:mod:`fuzzynsb.bounds.certfile`) keeps every number of a proof exactly:
:func:`q_text` writes a :class:`~fractions.Fraction` as its ``str`` (``"3/4"``, ``"-2"``) and
:func:`read_q` reads it back with :meth:`fuzzynsb.io.validate.Reader.number`, so a malformed value
is an error naming the file, the key path and what was expected. No file I/O here.

>>> from fractions import Fraction
>>> from fuzzynsb.io.validate import Reader
>>> q_text(Fraction(-3, 4)), read_q(Reader(), ("x",), "-3/4")
('-3/4', Fraction(-3, 4))
>>> read_q(Reader(), ("x",), "three")
Traceback (most recent call last):
...
fuzzynsb.errors.InputError: x: got string 'three' (expected a rational such as "3/4")
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import Any

from fuzzynsb.io.limits import MAX_CERTIFICATE_ITEMS
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "RATIONAL",
    "q_list",
    "q_or_none",
    "q_text",
    "read_list",
    "read_q",
    "read_q_list",
    "read_q_or_none",
    "read_section",
]

#: The expectation named in errors about an exact number.
RATIONAL = 'a rational such as "3/4"'


def q_text(x: Fraction) -> str:
    """``x`` as ``"p/q"`` (``"p"`` when whole): what :func:`read_q` reads back exactly."""
    return str(x)


def q_or_none(x: Fraction | None) -> str | None:
    """:func:`q_text`, or ``None``."""
    return None if x is None else str(x)


def q_list(xs: Iterable[Fraction]) -> list[str]:
    """:func:`q_text` of each."""
    return [str(x) for x in xs]


def read_q(reader: Reader, path: KeyPath, value: object) -> Fraction:
    """The exact rational at ``path`` (a ``"p/q"`` string, or an integer)."""
    return reader.number(path, value, expected=RATIONAL)


def read_q_or_none(reader: Reader, path: KeyPath, value: object) -> Fraction | None:
    """:func:`read_q`, or ``None`` for ``null``."""
    return None if value is None else read_q(reader, path, value)


def read_q_list(
    reader: Reader, path: KeyPath, value: object, *, length: int | None = None
) -> tuple[Fraction, ...]:
    """A list of exact rationals (of ``length`` items if given)."""
    seq = read_list(reader, path, value, expected="a list of rationals")
    if length is not None and len(seq) != length:
        raise reader.fail(path, f"got {len(seq)} numbers", f"a list of {length} rationals")
    return tuple(read_q(reader, (*path, i), v) for i, v in enumerate(seq))


def read_list(
    reader: Reader, path: KeyPath, value: object, *, expected: str = "a list"
) -> Sequence[Any]:
    """A list of at most :data:`~fuzzynsb.io.limits.MAX_CERTIFICATE_ITEMS` items."""
    seq = reader.sequence(path, value, expected=expected)
    if len(seq) > MAX_CERTIFICATE_ITEMS:
        raise reader.fail(
            path, f"{len(seq):,} items", f"{expected} of at most {MAX_CERTIFICATE_ITEMS:,} items"
        )
    return seq


def read_section(
    reader: Reader, path: KeyPath, value: object, keys: Sequence[str]
) -> Mapping[str, Any]:
    """A mapping with exactly the keys ``keys`` (each required, no other)."""
    return reader.mapping(path, value, keys=keys, required=keys)
