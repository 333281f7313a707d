"""The corrected bound R*(N) (theory notes section 5).

Statement
    Whenever max_i |e_i| >= R*(N), every farthest robot moves inward at a certified speed.
Check
    fuzzynsb.certify.certify_radius builds the certificate; check_certificate and
    fuzzynsb.symbolic.recheck_certificate (sympy, independent) re-check it exactly.

Run: ``python proofs/lemma_farthest_robot.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml,
30).
The definition lives in :mod:`fuzzynsb.lemmas` (``farthest_robot``) so ``fuzzynsb verify`` runs
it too.
"""

from __future__ import annotations

import sys

from fuzzynsb.lemmas import LemmaContext, LemmaResult, get_lemma, run_lemma

__all__ = ["LEMMA", "check"]

LEMMA = get_lemma("farthest_robot")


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
