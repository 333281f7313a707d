"""Design optimisation: output centres that minimise the certified radius (cvxpy).

May import: everything below it (:mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`,
:mod:`fuzzynsb.fuzzy`, :mod:`fuzzynsb.bounds`, :mod:`fuzzynsb.swarm`,
:mod:`fuzzynsb.theory`), numpy, cvxpy.
"""
