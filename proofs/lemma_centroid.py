"""Centroid invariance, eq. (10).

Statement
    sum_i p_i' = sum_i sum_{j!=i} F(s_ij - d)(p_j - p_i)/s_ij = 0: the pair terms are
    antisymmetric.
Check
    Checked by exact sympy simplification for N = 2..5, n = 2, F an undefined function.

Run: ``python proofs/lemma_centroid.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml, 30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``centroid``) so ``fuzzynsb verify`` runs it
too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("centroid")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("centroid"))
