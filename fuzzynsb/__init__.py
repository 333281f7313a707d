"""fuzzynsb: fuzzy-logic swarm control with null-space-based behavioural multitasking.

The public API is re-exported here explicitly; see ``__all__``: a design from any format
(:func:`load_design`), a scenario from a file or built in memory (:func:`load_scenario`,
:func:`make_scenario`), :func:`simulate`, :func:`verify_design` / :func:`verify_sizes` (with
their count budget :class:`Counts`), :func:`optimize_design`, and the errors. The names are
loaded lazily (:pep:`562`): ``import fuzzynsb`` imports nothing else, and ``fuzzynsb --help``
no numpy.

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
    from fuzzynsb.experiments.scenarios import make_scenario as make_scenario
    from fuzzynsb.formats.dispatch import load_design as load_design
    from fuzzynsb.formats.dispatch import write_design as write_design
    from fuzzynsb.optimize.options import OptimizeOptions as OptimizeOptions
    from fuzzynsb.optimize.search import optimize_design as optimize_design
    from fuzzynsb.swarm.scenario import load_scenario as load_scenario
    from fuzzynsb.swarm.simulate import simulate as simulate
    from fuzzynsb.theory.counts import Counts as Counts
    from fuzzynsb.theory.verify import verify_design as verify_design
    from fuzzynsb.theory.verify import verify_sizes as verify_sizes

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "load_design": "fuzzynsb.formats.dispatch",
    "write_design": "fuzzynsb.formats.dispatch",
    "load_scenario": "fuzzynsb.swarm.scenario",
    "make_scenario": "fuzzynsb.experiments.scenarios",
    "simulate": "fuzzynsb.swarm.simulate",
    "Counts": "fuzzynsb.theory.counts",
    "verify_design": "fuzzynsb.theory.verify",
    "verify_sizes": "fuzzynsb.theory.verify",
    "OptimizeOptions": "fuzzynsb.optimize.options",
    "optimize_design": "fuzzynsb.optimize.search",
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
