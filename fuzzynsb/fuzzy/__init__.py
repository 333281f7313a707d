"""The fuzzy design: one SISO Mamdani controller for the force between two robots.

Holds membership functions in floats and exact rationals, the ``rules.yaml`` parser, the
compiled evaluator of ``F(u)`` with its exact piecewise description, the replica of
scikit-fuzzy's centroid engine, the paper's design constants (eqs. 5–7) and hypothesis
strategies that build valid designs.

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, numpy, scikit-fuzzy (and hypothesis
in :mod:`~fuzzynsb.fuzzy.strategies`).
"""
