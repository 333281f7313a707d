"""Tests of fuzzynsb.theory.paper against independent hand computations and brute force."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from fuzzynsb.fuzzy.design import build_design
from fuzzynsb.fuzzy.rules import partition_spec
from fuzzynsb.theory.paper import (
    diameter,
    max_radius,
    paper_bound,
    paper_constants,
    reading_values,
    sum_sq,
    vdot,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_constants_paper_design(paper) -> None:  # type: ignore[no-untyped-def]
    c = paper_constants(paper)
    # by hand: attraction slopes 0.2/10, 0.3/15, 0.5/25 -> all 1/50; A_min = -1
    assert c.exact is not None
    assert c.exact["G_amin"] == Fraction(1, 50)
    assert c.exact["alpha"] == Fraction(1, 50)
    assert c.exact["beta"] == Fraction(10)


@pytest.mark.parametrize(
    ("robots", "sigma"),
    # Table 1 rows that reproduce (N = 10, 20 with d = 10, alpha = 0.02), and the paper design
    [(10, 15.81), (30, 9.13), (100, 5.00)],
)
def test_sigma_values(paper, robots: int, sigma: float) -> None:  # type: ignore[no-untyped-def]
    b = paper_bound(paper, robots)
    assert b.sigma == pytest.approx(sigma, abs=5e-3)
    # sigma^2 = |A_min| d^2 / (2 N alpha) computed here by hand
    assert b.sigma_sq_exact == Fraction(1 * 100, 1) / (2 * robots * Fraction(1, 50))


# Table 1 of the paper, as printed: (N, sigma_s*, alpha, beta, sigma).
TABLE1 = [
    (10, 10, "0.02", "9.74", 15.61),
    (10, 30, "0.02", "25.37", 43.62),
    (20, 10, "0.02", "8.40", 10.25),
    (20, 30, "0.02", "25.33", 30.82),
    (30, 10, "0.02", "8.23", 8.77),
    (30, 30, "0.02", "25.25", 25.23),
]


@pytest.mark.parametrize(("robots", "dist", "alpha", "beta", "printed"), TABLE1)
def test_sigma_against_table1(
    robots: int, dist: int, alpha: str, beta: str, printed: float
) -> None:
    """Designs with the Table's constants (|A_min| = beta / d, attraction slope alpha).

    The four N = 10, 20 rows reproduce to the printed precision; the two N = 30 rows do not
    (8.77 and 25.23 printed, 8.28 and 25.12 from the formula).
    """
    a_min = -Fraction(beta) / dist
    top = Fraction(alpha) * 50  # one attraction segment of slope alpha on [0, 50]
    des = build_design(partition_spec([-dist, 0, 50], [a_min, 0, top], distance=dist))
    b = paper_bound(des, robots)
    assert b.constants.exact is not None and b.constants.exact["alpha"] == Fraction(alpha)
    if robots < 30:
        assert b.sigma == pytest.approx(printed, abs=0.006)
    else:
        assert abs(b.sigma - printed) > 0.1


def test_alpha_is_abs_amin_when_smaller() -> None:
    # attraction slope 1 > |A_min| = 0.5: alpha = 0.5
    d = build_design(partition_spec([-10, 0, 1], [-0.5, 0, 1], distance=10))
    c = paper_constants(d)
    assert c.alpha == pytest.approx(0.5)


def _brute(p: np.ndarray) -> tuple[float, float, float]:
    c = p.sum(axis=0) / len(p)
    ss = sum(float(np.dot(x - c, x - c)) for x in p)
    mr = max(math.dist(x, c) for x in p)
    dia = max(math.dist(a, b) for a, b in itertools.combinations(p, 2))
    return ss, mr, dia


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_readings_vs_brute_force(dim: int) -> None:
    rng = np.random.default_rng(dim)
    p = rng.normal(size=(17, dim)) * 5
    ss, mr, dia = _brute(p)
    assert sum_sq(p) == pytest.approx(ss)
    assert max_radius(p) == pytest.approx(mr)
    assert diameter(p) == pytest.approx(dia)
    vals = reading_values(p, mr)
    assert vals["max_radius"][2] is True
    assert vals["sum_sq"][1] == pytest.approx(mr * mr)


def test_vdot_double_sum_reference(paper) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(3)
    p = rng.uniform(0, 40, size=(9, 2))
    ref = 0.0
    for i in range(9):
        for j in range(9):
            if i != j:
                s = math.dist(p[i], p[j])
                ref += -0.5 * float(np.interp(s - 10, paper.peaks, paper.centers)) * s
    assert vdot(p, paper.force, paper.distance) == pytest.approx(ref)


def test_alpha_and_beta_have_one_owner(monkeypatch: pytest.MonkeyPatch) -> None:
    """theory.paper takes alpha and beta from fuzzy.constants: a changed definition there
    reaches the paper's sigma (for a Design and for a duck-typed stand-in alike)."""
    from types import SimpleNamespace

    from fuzzynsb.fuzzy import constants
    from fuzzynsb.theory import paper as paper_module

    design = build_design(partition_spec([-10, -5, 0, 10, 50], [-1, -0.5, 0, 0.2, 1], distance=10))
    stand_in = SimpleNamespace(
        distance=10.0, peaks=(-10, -5, 0, 10, 50), centers=(-1, -0.5, 0, 0.2, 1)
    )
    exact = constants.derive_constants(design).exact
    assert exact is not None
    # eq. (7) by hand: G_amin = min(0.2/10, 0.8/40) = 1/50, A_min = -1, d = 10
    assert exact.alpha == Fraction(1, 50) and exact.beta == 10
    for des in (design, stand_in):
        c = paper_constants(des)
        assert c.exact is not None
        assert (c.exact["alpha"], c.exact["beta"]) == (exact.alpha, exact.beta)
    monkeypatch.setattr(constants, "paper_alpha", lambda g, a: g / 2)
    monkeypatch.setattr(paper_module, "paper_alpha", lambda g, a: g / 2)
    for des in (design, stand_in):
        c = paper_constants(des)
        assert c.exact is not None and c.exact["alpha"] == Fraction(1, 100)
