"""The paper's conclusion V' < 0 outside sigma -- FALSE.

Statement
    Claim: V' < 0 whenever sum |e_i|^2 > sigma^2, sigma^2 = beta d/(2 N alpha).
Check
    The falsification engine's Lyapunov search finds configurations with sum|e|^2 > sigma^2 and
    V' >= 0 (paper.yaml, N = 30).

Run: ``python proofs/lemma_paper_vdot.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml, 30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``paper_vdot``) so ``fuzzynsb verify`` runs
it
too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("paper_vdot")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("paper_vdot"))
