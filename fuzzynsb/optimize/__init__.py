"""Design optimisation: output centres that minimise the certified radius (cvxpy).

May import: everything below it (:mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`,
:mod:`fuzzynsb.fuzzy`, :mod:`fuzzynsb.bounds`, :mod:`fuzzynsb.swarm`,
:mod:`fuzzynsb.theory`), numpy, cvxpy.
"""

from __future__ import annotations

from fuzzynsb.optimize.constraints import (
    ConstraintCheck,
    Constraints,
    check_constraints,
    resolve_constraints,
)
from fuzzynsb.optimize.model import force_weights
from fuzzynsb.optimize.options import (
    CONSTRAINT_NAMES,
    OBJECTIVES,
    Objective,
    OptimizeOptions,
    options_from_spec,
)
from fuzzynsb.optimize.results import DesignSummary, OptimizeResult, certified_bound, summarize
from fuzzynsb.optimize.search import optimize_design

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
