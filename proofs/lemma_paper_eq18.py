"""The paper's step to eq. (18) -- FALSE.

Statement
    Claim: g(s) = F(s - d)/s >= G_amin for every s > d.
Check
    Exact counterexample: on the attraction side F(u) >= G_amin u only gives g(s) >= G_amin (s -
    d)/s < G_amin; e.g. paper.yaml: g(15) = 1/150 < 1/50.

Run: ``python proofs/lemma_paper_eq18.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml, 30).
The definition lives in :mod:`fuzzynsb.lemmas` (``paper_eq18``) so ``fuzzynsb verify`` runs it
too.
"""

from __future__ import annotations

import sys

from fuzzynsb.lemmas import LemmaContext, LemmaResult, get_lemma, run_lemma

__all__ = ["LEMMA", "check"]

LEMMA = get_lemma("paper_eq18")


def check(
    design: object, *, robots: int = 30, dim: int = 2, budget: float = 3.0, seed: int = 0
) -> LemmaResult:
    """Run the obligation for ``design``."""
    return run_lemma(LEMMA, LemmaContext(design, robots, dim, budget, seed))


if __name__ == "__main__":  # pragma: no cover
    from fuzzynsb.fis import load_design

    path = sys.argv[1] if len(sys.argv) > 1 else "examples/paper.yaml"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    res = check(load_design(path), robots=n)
    print(f"{res.name}: {res.status} (documented: {res.expected})\n  {res.detail}")
    sys.exit(0 if res.status == res.expected else 1)
