"""fuzzynsb: fuzzy-logic swarm control with null-space-based behavioural multitasking.

The public API is re-exported here explicitly; see ``__all__``. The names are loaded lazily
(:pep:`562`): ``import fuzzynsb`` imports nothing else, and ``fuzzynsb --help`` no numpy.

>>> import fuzzynsb
>>> fuzzynsb.InputError.__module__
'fuzzynsb.errors'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

__version__ = "0.1.0"

# Explicit re-exports (``import X as X``) for type checkers and IDEs; at run time see __getattr__.
if TYPE_CHECKING:
    from fuzzynsb.errors import FuzzyNSBError as FuzzyNSBError
    from fuzzynsb.errors import InputError as InputError
    from fuzzynsb.errors import LimitError as LimitError
    from fuzzynsb.errors import OptimizationError as OptimizationError
    from fuzzynsb.errors import OutputError as OutputError
    from fuzzynsb.errors import RuleFileError as RuleFileError
    from fuzzynsb.errors import ScenarioError as ScenarioError
    from fuzzynsb.errors import SimulationError as SimulationError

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

__all__ = [*_EXPORTS, "__version__"]


__getattr__, __dir__ = lazy_exports("fuzzynsb", _EXPORTS, globals(), __all__)
