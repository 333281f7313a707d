"""A sound V-based statement.

Statement
    V' < 0 whenever sum |e_i|^2 > B(N) (B grows like N^2).
Check
    Exact rational constants from the pieces of F; see fuzzynsb.bounds.vbound.VdotBound.

Run: ``python proofs/lemma_vdot_sum_squares.py [RULES.yaml] [N]`` (defaults:
examples/paper.yaml, 30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``vdot_sum_squares``) so ``fuzzynsb verify``
runs it too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("vdot_sum_squares")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("vdot_sum_squares"))
