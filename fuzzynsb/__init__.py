"""fuzzynsb: fuzzy-logic swarm control with null-space-based behavioural multitasking.

The public API is re-exported here explicitly; see ``__all__``.
"""

from __future__ import annotations

__version__ = "0.1.0"

from fuzzynsb.errors import (
    FuzzyNSBError,
    InputError,
    OptimizationError,
    RuleFileError,
    ScenarioError,
    SimulationError,
)

__all__ = [
    "FuzzyNSBError",
    "InputError",
    "OptimizationError",
    "RuleFileError",
    "ScenarioError",
    "SimulationError",
    "__version__",
]
