"""The convergence theorem: the paper's bound, its falsification, and verification.

Holds the paper's :math:`\\sigma` and its three readings, the sympy identities of the
Lyapunov argument, the search for counterexamples, the registry of proof obligations and the
orchestration of ``fuzzynsb verify``.

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, :mod:`fuzzynsb.fuzzy`,
:mod:`fuzzynsb.bounds`, :mod:`fuzzynsb.swarm`, numpy, sympy.
"""
