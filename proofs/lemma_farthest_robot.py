"""The corrected bound R*(N) (docs/certificate.rst).

Statement
    Whenever max_i |e_i| >= R*(N), every farthest robot moves inward at a certified speed.
Check
    fuzzynsb.bounds.farthest.certify_radius builds the certificate;
    fuzzynsb.bounds.check.check_certificate and fuzzynsb.bounds.recheck.recheck_certificate
    (sympy, independent) re-check it exactly.

Run: ``python proofs/lemma_farthest_robot.py [RULES.yaml] [N]`` (defaults: examples/paper.yaml,
30).
The definition lives in :mod:`fuzzynsb.theory.lemmas` (``farthest_robot``) so ``fuzzynsb verify``
runs
it too.
"""

from __future__ import annotations

import sys

from fuzzynsb.theory.lemmas import obligation, obligation_main

__all__ = ["LEMMA", "check"]

LEMMA, check = obligation("farthest_robot")

if __name__ == "__main__":  # pragma: no cover
    sys.exit(obligation_main("farthest_robot"))
