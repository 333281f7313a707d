"""Tests of fuzzynsb.theory.symbolic: identities, sigma, V-based bound, certificate re-check."""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from fuzzynsb.theory.symbolic import (
    centroid_invariance,
    force_pieces_in_s,
    paper_sigma_exact,
    paper_sigma_expr,
    recheck_certificate,
    sum_squares_identity,
    vdot_identity,
    vdot_sum_sq_bound,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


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


def test_pieces_in_s_match_force(paper) -> None:  # type: ignore[no-untyped-def]
    pieces = force_pieces_in_s(paper)
    s_sym = sp.Symbol("s", real=True)
    for s in [0.5, 3.0, 9.9, 10.0, 17.0, 44.0, 60.0, 75.0, 300.0]:
        pc = next(p for p in pieces if p.a <= s and (p.b is None or s <= p.b))
        val = float((pc.num / pc.den).subs(s_sym, s)) if pc.num.free_symbols else float(pc.num)
        assert val == pytest.approx(float(paper.force(s - 10.0)))


def test_vdot_bound_sound_on_samples(paper) -> None:  # type: ignore[no-untyped-def]
    """Brute force: sampled configurations above the bound have V' < 0."""
    rng = np.random.default_rng(0)
    for robots in (3, 10, 30):
        b = vdot_sum_sq_bound(paper, robots)
        assert b.status == "proved" and b.bound_sum_sq is not None
        bound = float(b.bound_sum_sq)
        for _ in range(200):
            shape = rng.choice(["gauss", "cluster+far", "line"])
            if shape == "gauss":
                p = rng.normal(size=(robots, 2))
            elif shape == "line":
                p = np.zeros((robots, 2))
                p[:, 0] = np.sort(rng.uniform(size=robots))
            else:
                p = rng.normal(scale=0.01, size=(robots, 2))
                p[0] += rng.normal(size=2)
            e = p - p.mean(axis=0)
            e *= math.sqrt(bound * rng.uniform(1.0001, 3.0) / float(np.sum(e * e)))
            ss = 0.0
            for i in range(robots):
                for j in range(i + 1, robots):
                    s = float(np.linalg.norm(e[i] - e[j]))
                    ss += float(np.interp(s - 10, paper.peaks, paper.centers)) * s
            assert -ss < 0  # V' = -sum_{i<j} F(s-d) s


def test_recheck_accepts_and_rejects(paper) -> None:  # type: ignore[no-untyped-def]
    from fuzzynsb.bounds.farthest import certify_radius

    cert = certify_radius(paper, robots=30, dim=2)
    assert cert.status == "proved"
    assert recheck_certificate(cert, paper).status == "holds"
    # tampering: a steeper supporting line than the force allows must be rejected
    cell = cert.cells[0]
    bad_cell = dataclasses.replace(
        cell, kappa=cell.kappa * 3, margin=29 * cell.alpha + 30 * cell.kappa * 3
    )
    bad = dataclasses.replace(cert, cells=(bad_cell, *cert.cells[1:]))
    assert recheck_certificate(bad, paper).status == "fails"
    # a claimed bound below what the cover starts at is rejected
    low = dataclasses.replace(cert, bound_exact=Fraction(1), bound=1.0)
    assert recheck_certificate(low, paper).status == "fails"


def _scaled_pieces(design, k: Fraction):  # type: ignore[no-untyped-def]
    """The same F with every other piece written as (k p u + k q) / (k r u + k s)."""
    from fuzzynsb.fuzzy.design import Piece

    class Scaled:
        distance_exact = design.distance_exact
        pieces = tuple(
            Piece(pc.lo, pc.hi, m * pc.p, m * pc.q, m * pc.r, m * pc.s)
            for i, pc in enumerate(design.pieces)
            for m in [k if i % 2 == 0 else Fraction(1)]
        )

    return Scaled()


def test_vdot_bound_depends_on_f_not_on_its_representation(paper) -> None:  # type: ignore[no-untyped-def]
    """(p u + q)/s with s != 1 is the same force: the statement must not change."""
    for robots in (3, 30):
        ref = vdot_sum_sq_bound(paper, robots)
        for k in (Fraction(2), Fraction(1, 3)):
            other = vdot_sum_sq_bound(_scaled_pieces(paper, k), robots)
            assert other.status == ref.status == "proved"
            assert other.bound_sum_sq == ref.bound_sum_sq


def test_recheck_rejects_pieces_with_a_gap(paper) -> None:  # type: ignore[no-untyped-def]
    from fuzzynsb.bounds.farthest import certify_radius
    from fuzzynsb.fuzzy.design import Piece

    cert = certify_radius(paper, robots=10)
    pcs = list(paper.pieces)
    first = pcs[0]
    # drop the first quarter of the first piece's range: F is undescribed there
    cut = first.lo + (first.hi - first.lo) / 4

    class Gap:
        distance_exact = paper.distance_exact
        pieces = (
            Piece(first.lo, cut, first.p, first.q, first.r, first.s),
            Piece(cut + Fraction(1, 10**6), first.hi, first.p, first.q, first.r, first.s),
            *pcs[1:],
        )

    res = recheck_certificate(cert, Gap())
    assert res.status == "fails" and "contiguous" in " ".join(res.failures)
