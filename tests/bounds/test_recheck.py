"""Tests of fuzzynsb.bounds.recheck: the sympy re-check of a radius certificate."""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import pytest
import sympy as sp

from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.recheck import force_pieces_in_s, recheck_certificate
from fuzzynsb.fuzzy.design import Piece


def test_pieces_in_s_match_force(paper) -> None:  # type: ignore[no-untyped-def]
    pieces = force_pieces_in_s(paper)
    s_sym = sp.Symbol("s", real=True)
    for s in [0.5, 3.0, 9.9, 10.0, 17.0, 44.0, 60.0, 75.0, 300.0]:
        pc = next(p for p in pieces if p.a <= s and (p.b is None or s <= p.b))
        val = float((pc.num / pc.den).subs(s_sym, s)) if pc.num.free_symbols else float(pc.num)
        assert val == pytest.approx(float(paper.force(s - 10.0)))


def test_recheck_accepts_and_rejects(paper) -> None:  # type: ignore[no-untyped-def]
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


def test_recheck_rejects_pieces_with_a_gap(paper) -> None:  # type: ignore[no-untyped-def]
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
