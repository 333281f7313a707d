"""Sum of squared pair distances.

Statement
    sum_{i<j} s_ij^2 = N sum_i |e_i|^2.
Check
    Exact polynomial expansion for N = 2..5, n = 2.

Run: ``python proofs/lemma_sum_squares.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml,
30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``sum_squares``) so ``fuzzynsb verify`` runs
it
too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("sum_squares")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("sum_squares"))
