"""The paper's step to eq. (18) -- FALSE.

Statement
    Claim: g(s) = F(s - d)/s >= G_amin for every s > d.
Check
    Exact counterexample: on the attraction side F(u) >= G_amin u only gives g(s) >= G_amin (s -
    d)/s < G_amin; e.g. paper.yaml: g(15) = 1/150 < 1/50.

Run: ``python proofs/lemma_paper_eq18.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml, 30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``paper_eq18``) so ``fuzzynsb verify`` runs
it
too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("paper_eq18")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("paper_eq18"))
