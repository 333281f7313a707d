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

from fuzzynsb.fuzzy.constants import DesignConstants, derive_constants
from fuzzynsb.fuzzy.design import Design, build_design, load_design
from fuzzynsb.fuzzy.membership import Term
from fuzzynsb.fuzzy.rules import load_rules, parse_rules, partition_spec
from fuzzynsb.fuzzy.spec import RuleSpec, Variable, spec_to_dict, spec_to_yaml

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
