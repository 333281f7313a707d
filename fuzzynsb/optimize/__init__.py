"""Design optimisation: output centres that minimise the certified radius (cvxpy).

May import: everything below it (:mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`,
:mod:`fuzzynsb.fuzzy`, :mod:`fuzzynsb.bounds`, :mod:`fuzzynsb.swarm`,
:mod:`fuzzynsb.theory`), numpy, cvxpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.optimize.constraints import ConstraintCheck as ConstraintCheck
    from fuzzynsb.optimize.constraints import Constraints as Constraints
    from fuzzynsb.optimize.constraints import check_constraints as check_constraints
    from fuzzynsb.optimize.constraints import resolve_constraints as resolve_constraints
    from fuzzynsb.optimize.model import force_weights as force_weights
    from fuzzynsb.optimize.options import CONSTRAINT_NAMES as CONSTRAINT_NAMES
    from fuzzynsb.optimize.options import OBJECTIVES as OBJECTIVES
    from fuzzynsb.optimize.options import Objective as Objective
    from fuzzynsb.optimize.options import OptimizeOptions as OptimizeOptions
    from fuzzynsb.optimize.options import options_from_spec as options_from_spec
    from fuzzynsb.optimize.results import DesignSummary as DesignSummary
    from fuzzynsb.optimize.results import OptimizeResult as OptimizeResult
    from fuzzynsb.optimize.results import certified_bound as certified_bound
    from fuzzynsb.optimize.results import summarize as summarize
    from fuzzynsb.optimize.search import optimize_design as optimize_design

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "ConstraintCheck": "fuzzynsb.optimize.constraints",
    "Constraints": "fuzzynsb.optimize.constraints",
    "check_constraints": "fuzzynsb.optimize.constraints",
    "resolve_constraints": "fuzzynsb.optimize.constraints",
    "force_weights": "fuzzynsb.optimize.model",
    "CONSTRAINT_NAMES": "fuzzynsb.optimize.options",
    "OBJECTIVES": "fuzzynsb.optimize.options",
    "Objective": "fuzzynsb.optimize.options",
    "OptimizeOptions": "fuzzynsb.optimize.options",
    "options_from_spec": "fuzzynsb.optimize.options",
    "DesignSummary": "fuzzynsb.optimize.results",
    "OptimizeResult": "fuzzynsb.optimize.results",
    "certified_bound": "fuzzynsb.optimize.results",
    "summarize": "fuzzynsb.optimize.results",
    "optimize_design": "fuzzynsb.optimize.search",
}

__all__ = [
    "CONSTRAINT_NAMES",
    "OBJECTIVES",
    "ConstraintCheck",
    "Constraints",
    "DesignSummary",
    "Objective",
    "OptimizeOptions",
    "OptimizeResult",
    "certified_bound",
    "check_constraints",
    "force_weights",
    "optimize_design",
    "options_from_spec",
    "resolve_constraints",
    "summarize",
]

__getattr__, __dir__ = lazy_exports("fuzzynsb.optimize", _EXPORTS, globals(), __all__)
