"""fuzzynsb: fuzzy-logic swarm control with null-space-based behavioural multitasking.

The public API is re-exported here explicitly; see ``__all__``. The names are loaded lazily
(:pep:`562`): ``import fuzzynsb`` imports nothing else, and ``fuzzynsb --help`` no numpy.

>>> import fuzzynsb
>>> fuzzynsb.InputError.__module__
'fuzzynsb.errors'
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

if TYPE_CHECKING:  # for type checkers and IDEs; at run time see __getattr__
    from fuzzynsb.errors import (
        FuzzyNSBError,
        InputError,
        LimitError,
        OptimizationError,
        OutputError,
        RuleFileError,
        ScenarioError,
        SimulationError,
    )

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "FuzzyNSBError": "fuzzynsb.errors",
    "InputError": "fuzzynsb.errors",
    "LimitError": "fuzzynsb.errors",
    "OptimizationError": "fuzzynsb.errors",
    "OutputError": "fuzzynsb.errors",
    "RuleFileError": "fuzzynsb.errors",
    "ScenarioError": "fuzzynsb.errors",
    "SimulationError": "fuzzynsb.errors",
}

__all__ = [
    "FuzzyNSBError",
    "InputError",
    "LimitError",
    "OptimizationError",
    "OutputError",
    "RuleFileError",
    "ScenarioError",
    "SimulationError",
    "__version__",
]


def __getattr__(name: str) -> Any:
    """Load an exported name on first use (:pep:`562`)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'fuzzynsb' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
