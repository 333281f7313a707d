"""The Lyapunov derivative, eq. (14).

Statement
    With V = 1/2 sum |e_i|^2, V' = -1/2 sum_i sum_{j!=i} F(s_ij - d) s_ij.
Check
    grad V . p' computed symbolically (centroid not assumed fixed), coefficients of each F(S_ij
    - d) reduced with S_ij^2 = |p_j - p_i|^2.

Run: ``python proofs/lemma_vdot_identity.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml,
30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``vdot_identity``) so ``fuzzynsb verify``
runs
it too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("vdot_identity")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("vdot_identity"))
