"""The paper's theorem -- FALSE at N = 30.

Statement
    Claim: the swarm ends inside sigma (sum of squares, largest radius, or diameter).
Check
    The engine simulates to convergence from adversarial and random starts and finds final
    states outside sigma under all three readings (paper.yaml, N = 30).

Run: ``python proofs/lemma_paper_sigma.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml,
30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``paper_sigma``) so ``fuzzynsb verify`` runs
it
too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("paper_sigma")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("paper_sigma"))
