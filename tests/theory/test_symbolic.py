"""Tests of fuzzynsb.theory.symbolic: identities and the paper's sigma."""

from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

import pytest
import sympy as sp

from fuzzynsb.theory.symbolic import (
    centroid_invariance,
    paper_sigma_exact,
    paper_sigma_expr,
    sum_squares_identity,
    vdot_identity,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.slow
@pytest.mark.parametrize("robots", [2, 3, 4, 5])
def test_identities_hold(robots: int) -> None:
    assert centroid_invariance(robots).status == "holds"
    assert vdot_identity(robots).status == "holds"
    assert sum_squares_identity(robots).status == "holds"


def test_identity_latex_parses() -> None:
    assert "s_{ij}" in vdot_identity(2).latex


def test_sigma_expr_matches_float() -> None:
    expr, sym = paper_sigma_expr()
    val = expr.subs({sym["A_min"]: -0.8, sym["d"]: 7, sym["N"]: 12, sym["alpha"]: 0.03})
    assert float(val) == pytest.approx(7 * math.sqrt(0.8 / (2 * 12 * 0.03)))
    exact, tex = paper_sigma_exact(Fraction(-1), Fraction(10), 30, Fraction(1, 50))
    assert exact == 5 * sp.sqrt(30) / 3
    assert "sqrt" in tex
