"""Lazy re-exports for a package's ``__init__`` (:pep:`562`), written once.

A package lists where each public name lives; the name is imported on first use, so importing
the package imports nothing else (``fuzzynsb --help`` imports no numpy).

>>> getattr_, dir_ = lazy_exports("demo", {"sqrt": "math"}, {}, ["sqrt"])
>>> getattr_("sqrt")(4.0)
2.0
>>> dir_()
['sqrt']
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping, MutableMapping, Sequence
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str,
    exports: Mapping[str, str],
    namespace: MutableMapping[str, Any],
    names: Sequence[str],
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A module ``__getattr__`` and ``__dir__`` that import ``exports`` on first use.

    Parameters
    ----------
    package:
        The package's name, for the error message.
    exports:
        Each lazily exported name and the full name of the module that defines it.
    namespace:
        The package's ``globals()``: a loaded name is stored there, so it is imported once.
    names:
        The package's ``__all__``.
    """

    def getattr_(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value

    def dir_() -> list[str]:
        return sorted(set(namespace) | set(names))

    return getattr_, dir_
