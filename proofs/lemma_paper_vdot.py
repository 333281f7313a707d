"""The paper's conclusion V' < 0 outside sigma -- FALSE.

Statement
    Claim: V' < 0 whenever sum |e_i|^2 > sigma^2, sigma^2 = beta d/(2 N alpha).
Check
    The falsification engine's Lyapunov search finds configurations with sum|e|^2 > sigma^2 and
    V' >= 0 (paper.yaml, N = 30).

Run: ``python proofs/lemma_paper_vdot.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml, 30).
The definition lives in :mod:`fuzzynsb.lemmas` (``paper_vdot``) so ``fuzzynsb verify`` runs it
too.
"""

from __future__ import annotations

import sys

from fuzzynsb.lemmas import LemmaContext, LemmaResult, get_lemma, run_lemma

__all__ = ["LEMMA", "check"]

LEMMA = get_lemma("paper_vdot")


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
