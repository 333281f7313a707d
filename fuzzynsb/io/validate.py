"""Checks of values handed to the API or the command line, written once and shared.

Every check raises :class:`~fuzzynsb.errors.InputError` naming the key and what was expected,
so the command line reports it as one line with exit code 2.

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
"""

from __future__ import annotations

import math

from fuzzynsb.errors import InputError

__all__ = ["dimension", "integer", "positive_number", "robot_count"]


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
    if minimum is not None and maximum is not None:
        want = f"an integer from {minimum} to {maximum}"
    elif minimum is not None:
        want = f"an integer >= {minimum}"
    elif maximum is not None:
        want = f"an integer <= {maximum}"
    else:
        want = "an integer"
    raise InputError(f"{key.lstrip('-')} must be {want}, got {value!r}", key=key)


def robot_count(value: object, *, key: str = "robots") -> int:
    """A number of robots: an integer ``>= 2``."""
    return integer(value, key=key, minimum=2)


def dimension(value: object, *, key: str = "dim") -> int:
    """A spatial dimension: 1, 2 or 3."""
    return integer(value, key=key, minimum=1, maximum=3)


def positive_number(value: object, *, key: str) -> float:
    """A finite number ``> 0`` (``bool`` refused)."""
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or not math.isfinite(value)
        or value <= 0
    ):
        raise InputError(f"{key.lstrip('-')} must be a finite number > 0, got {value!r}", key=key)
    return float(value)
