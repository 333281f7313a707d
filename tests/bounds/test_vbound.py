"""Tests of fuzzynsb.bounds.vbound: the V-based bound, against brute-force sampling."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from fuzzynsb.bounds.vbound import vdot_sum_sq_bound


@pytest.mark.slow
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
