"""The fuzzy design: one SISO Mamdani controller for the force between two robots.

Holds fuzzy sets and their membership functions in floats and exact rationals
(:mod:`~fuzzynsb.fuzzy.membership`), the validated design (:mod:`~fuzzynsb.fuzzy.spec`) and the
``rules.yaml`` parser (:mod:`~fuzzynsb.fuzzy.rules`, with the ``partition:`` shorthand in
:mod:`~fuzzynsb.fuzzy.partition`), the compiled evaluator of ``F(u)`` with its exact piecewise
description (:mod:`~fuzzynsb.fuzzy.design`), the replica of scikit-fuzzy's centroid engine
(:mod:`~fuzzynsb.fuzzy.centroid`) with its certified lower envelope
(:mod:`~fuzzynsb.fuzzy.envelope`), the paper's design constants, eqs. 5–7
(:mod:`~fuzzynsb.fuzzy.constants`) and hypothesis strategies that build valid designs
(:mod:`~fuzzynsb.fuzzy.strategies`, not imported here: it needs hypothesis).

The names most programs need are re-exported here (the membership functions are not: their
name is the module's):

>>> from fuzzynsb.fuzzy import build_design, derive_constants, partition_spec
>>> design = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
>>> derive_constants(design).conditions.eq4
True

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, numpy, scikit-fuzzy (and hypothesis
in :mod:`~fuzzynsb.fuzzy.strategies`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.fuzzy.constants import DesignConstants as DesignConstants
    from fuzzynsb.fuzzy.constants import derive_constants as derive_constants
    from fuzzynsb.fuzzy.design import Design as Design
    from fuzzynsb.fuzzy.design import build_design as build_design
    from fuzzynsb.fuzzy.design import load_design as load_design
    from fuzzynsb.fuzzy.membership import Term as Term
    from fuzzynsb.fuzzy.rules import load_rules as load_rules
    from fuzzynsb.fuzzy.rules import parse_rules as parse_rules
    from fuzzynsb.fuzzy.rules import partition_spec as partition_spec
    from fuzzynsb.fuzzy.spec import RuleSpec as RuleSpec
    from fuzzynsb.fuzzy.spec import Variable as Variable
    from fuzzynsb.fuzzy.spec import spec_to_dict as spec_to_dict
    from fuzzynsb.fuzzy.spec import spec_to_yaml as spec_to_yaml

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "DesignConstants": "fuzzynsb.fuzzy.constants",
    "derive_constants": "fuzzynsb.fuzzy.constants",
    "Design": "fuzzynsb.fuzzy.design",
    "build_design": "fuzzynsb.fuzzy.design",
    "load_design": "fuzzynsb.fuzzy.design",
    "Term": "fuzzynsb.fuzzy.membership",
    "load_rules": "fuzzynsb.fuzzy.rules",
    "parse_rules": "fuzzynsb.fuzzy.rules",
    "partition_spec": "fuzzynsb.fuzzy.rules",
    "RuleSpec": "fuzzynsb.fuzzy.spec",
    "Variable": "fuzzynsb.fuzzy.spec",
    "spec_to_dict": "fuzzynsb.fuzzy.spec",
    "spec_to_yaml": "fuzzynsb.fuzzy.spec",
}

__all__ = [
    "Design",
    "DesignConstants",
    "RuleSpec",
    "Term",
    "Variable",
    "build_design",
    "derive_constants",
    "load_design",
    "load_rules",
    "parse_rules",
    "partition_spec",
    "spec_to_dict",
    "spec_to_yaml",
]

__getattr__, __dir__ = lazy_exports("fuzzynsb.fuzzy", _EXPORTS, globals(), __all__)
