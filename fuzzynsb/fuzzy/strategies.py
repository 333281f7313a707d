"""Hypothesis strategies that *build* valid designs (no filtering), for your own tests.

Every drawn design satisfies eq. (4) by construction: breakpoints are sorted with the middle
one at 0 and the first at or below ``-d``; centres are negative and increasing on the
repulsion side, zero in the middle, positive and increasing on the attraction side. All numbers
are small rationals, so the designs have exact descriptions.

Examples
--------
>>> from hypothesis import given
>>> @given(designs())
... def test_force_is_bounded(design):
...     ...
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st
from numpy.typing import NDArray

from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import partition_spec
from fuzzynsb.fuzzy.spec import RuleSpec

__all__ = ["configurations", "designs", "partition_points", "partition_specs"]


def _increasing(weights: Sequence[int], start: Fraction, stop: Fraction) -> list[Fraction]:
    """Points strictly between ``start`` and ``stop`` at the cumulative ``weights`` (excl. last)."""
    total = sum(weights)
    out: list[Fraction] = []
    acc = 0
    for w in weights[:-1]:
        acc += w
        out.append(start + (stop - start) * Fraction(acc, total))
    return out


@st.composite
def partition_points(
    draw: st.DrawFn,
    *,
    nf: st.SearchStrategy[int] | None = None,
    distance: st.SearchStrategy[Fraction] | None = None,
) -> tuple[list[Fraction], list[Fraction], Fraction]:
    """Draw ``(u, a, d)`` for a valid monotone partition design with exact rationals."""
    n = draw(nf if nf is not None else st.integers(1, 4))
    d = draw(distance if distance is not None else st.integers(2, 60).map(lambda k: Fraction(k, 2)))
    # input breakpoints: u_1 <= -d < ... < 0 < ... < beta_b
    extra = draw(st.sampled_from([Fraction(0), Fraction(1, 4), Fraction(1, 2), Fraction(1)]))
    u1 = -d * (1 + extra)
    rep_w = draw(st.lists(st.integers(1, 6), min_size=n, max_size=n))
    att_w = draw(st.lists(st.integers(1, 8), min_size=n, max_size=n))
    u_rep = [u1, *_increasing(rep_w, u1, Fraction(0))]
    step = d / 4
    u_att: list[Fraction] = []
    acc = Fraction(0)
    for w in att_w:
        acc += w * step
        u_att.append(acc)
    u = [*u_rep, Fraction(0), *u_att]
    # centres: negative increasing, 0, positive increasing
    a_min = draw(st.integers(1, 8).map(lambda k: Fraction(k, 4)))
    a_max = draw(st.integers(1, 12).map(lambda k: Fraction(k, 4)))
    ra = draw(st.lists(st.integers(1, 5), min_size=n, max_size=n))
    aa = draw(st.lists(st.integers(1, 5), min_size=n, max_size=n))
    a_rep = [-a_min, *_increasing(ra, -a_min, Fraction(0))]
    a_att = [*_increasing(aa, Fraction(0), a_max), a_max]
    a = [*a_rep, Fraction(0), *a_att]
    return u, a, d


@st.composite
def partition_specs(
    draw: st.DrawFn,
    *,
    nf: st.SearchStrategy[int] | None = None,
    distance: st.SearchStrategy[Fraction] | None = None,
) -> RuleSpec:
    """Draw a validated partition-of-unity :class:`~fuzzynsb.fuzzy.spec.RuleSpec`."""
    u, a, d = draw(partition_points(nf=nf, distance=distance))
    return partition_spec(u, a, distance=d)


@st.composite
def designs(
    draw: st.DrawFn,
    *,
    nf: st.SearchStrategy[int] | None = None,
    distance: st.SearchStrategy[Fraction] | None = None,
) -> Design:
    """Draw a compiled :class:`~fuzzynsb.fuzzy.design.Design` (centre-average, exact pieces)."""
    return build_design(draw(partition_specs(nf=nf, distance=distance)))


@st.composite
def configurations(
    draw: st.DrawFn, *, robots: int, dim: int, scale: float = 10.0
) -> NDArray[np.float64]:
    """Draw ``(robots, dim)`` uniform positions in a box of side ``scale*robots**(1/dim)``."""
    side = scale * robots ** (1.0 / dim)
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0.0, side, size=(robots, dim))
    return np.asarray(pts, dtype=np.float64)
