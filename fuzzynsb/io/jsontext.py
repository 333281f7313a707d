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
from typing import Any

__all__ = ["finite_or_none", "json_text"]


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
