"""Strict JSON text: what every ``--json`` and every ``.json`` file of the toolkit is.

JSON has no NaN or infinity, and strict parsers reject Python's bare ``NaN`` / ``Infinity``.
:func:`json_text` writes ``null`` for every non-finite float (a value that is not defined or not
bounded, e.g. an undefined ratio) and then serialises with ``allow_nan=False``, so a non-finite
number that escaped would fail here rather than in the reader's parser.

>>> json_text({"ratio": float("nan"), "bound": float("inf"), "values": (1.5, -float("inf"))})
'{"ratio": null, "bound": null, "values": [1.5, null]}'
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from fuzzynsb.errors import InputError

__all__ = ["finite_or_none", "json_text", "read_json"]


def finite_or_none(obj: Any) -> Any:
    """``obj`` with every non-finite float (at any depth) replaced by ``None``."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_or_none(v) for v in obj]
    return obj


def json_text(obj: Any, *, indent: int | None = None) -> str:
    """``obj`` as strict JSON text: non-finite floats become ``null``."""
    return json.dumps(finite_or_none(obj), indent=indent, allow_nan=False)


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON")


def read_json(
    path: str | Path, *, max_bytes: int, error: type[InputError] = InputError, what: str = "JSON"
) -> Any:
    """The value of the strict JSON file ``path``, of at most ``max_bytes`` bytes.

    An unreadable file, one too large, text that is not UTF-8, invalid or non-strict JSON
    (``NaN``, ``Infinity``) or nesting too deep to parse raise ``error`` naming the file and,
    for a syntax error, its line.
    """
    p = Path(path)
    want = f"a {what} file of at most {max_bytes:,} bytes"
    try:
        with p.open("rb") as fh:
            data = fh.read(max_bytes + 1)
    except OSError as exc:
        raise error(f"cannot read: {exc.strerror or exc}", file=p, expected=want) from None
    if len(data) > max_bytes:
        raise error(f"larger than {max_bytes:,} bytes", file=p, expected=want)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise error("not UTF-8 text", file=p, expected=want) from None
    try:
        return json.loads(text, parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise error(f"invalid JSON: {exc.msg}", file=p, line=exc.lineno, expected=want) from None
    except ValueError as exc:
        raise error(f"invalid JSON: {exc}", file=p, expected=want) from None
    except RecursionError:
        raise error("invalid JSON: nested too deeply", file=p, expected=want) from None
