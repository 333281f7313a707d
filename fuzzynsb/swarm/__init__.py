"""The swarm: pair dynamics (eq. 8), the NSB composition and the simulation engine.

Holds the vectorised pair field and pure aggregation, the null-space-based composition of the
obstacle, goal and swarm tasks, the ``scenario.yaml`` parser and the step loop with its
metrics.

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, :mod:`fuzzynsb.fuzzy`,
:mod:`fuzzynsb.bounds`, numpy.
"""
