"""Certified bounds on the swarm's size, in exact rational arithmetic.

Holds the exact polynomial tools (Sturm sequences, Bernstein subdivision), the search and
the independent check of the farthest-robot certificate :math:`R^*(N)`. Nothing here is
reported as proved unless an exact check has passed.

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, :mod:`fuzzynsb.fuzzy`, numpy, sympy.
"""
