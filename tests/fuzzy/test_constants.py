"""Derived constants against brute force on dense grids, exact against float."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzynsb.fuzzy.constants import derive_constants
from fuzzynsb.fuzzy.design import Design, build_design, load_design
from fuzzynsb.fuzzy.rules import partition_spec
from fuzzynsb.fuzzy.spec import RuleSpec
from fuzzynsb.fuzzy.strategies import designs, partition_points

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def brute(design: Design) -> dict[str, float]:
    """Constants from F alone, sampled on a dense grid: no use of the peaks' formula."""
    lo, hi = design.universe
    grid = np.unique(np.concatenate([np.linspace(lo, hi, 200001), np.array(design.peaks)]))
    f = design.force(grid)
    peaks = design.peaks
    nf = design.nf
    slopes = []
    for k in range(2 * nf):
        # secant slope of F across the segment [u_k, u_{k+1}] measured from samples of F
        a, b = peaks[k], peaks[k + 1]
        slopes.append((float(design.force(b)) - float(design.force(a))) / (b - a))
    return {
        "A_min": float(f.min()),
        "A_max": float(f.max()),
        "G_rmin": min(slopes[:nf]),
        "G_rmax": max(slopes[:nf]),
        "G_amin": min(slopes[nf:]),
        "G_amax": max(slopes[nf:]),
    }


@pytest.mark.parametrize("name", ["paper", "strong", "nf2", "trapezoids"])
def test_constants_match_brute_force(name: str) -> None:
    design = load_design(EXAMPLES / f"{name}.yaml")
    c = derive_constants(design)
    assert c.status == "exact" and c.exact is not None
    for key, value in brute(design).items():
        assert getattr(c, key) == pytest.approx(value, abs=1e-9), key
    assert c.alpha == pytest.approx(min(c.G_amin, abs(c.A_min)))
    assert c.beta == pytest.approx(abs(c.A_min) * design.distance)


@given(designs())
def test_random_designs_brute_force_and_exact_agree(design: Design) -> None:
    c = derive_constants(design)
    b = brute(design)
    for key, value in b.items():
        assert getattr(c, key) == pytest.approx(value, abs=1e-9), key
    assert c.exact is not None
    for key in ("A_min", "A_max", "G_amin", "G_amax", "G_rmin", "G_rmax", "alpha", "beta"):
        assert float(getattr(c.exact, key)) == getattr(c, key)
    # the designs are built valid: every condition holds
    assert c.conditions.eq4 and c.conditions.monotone and c.conditions.partition_of_unity


def test_paper_design_values_as_exact_strings() -> None:
    c = derive_constants(load_design(EXAMPLES / "paper.yaml"))
    ex = c.to_dict()["exact"]
    # G_amin = 0.2/10 = 1/50 is what Table 1 of the paper uses (alpha = 0.02)
    assert ex["G_amin"] == "1/50" and ex["alpha"] == "1/50" and ex["beta"] == "10"


def grid_conditions(design: Design) -> dict[str, bool]:
    d = design.distance
    lo, hi = design.universe
    u = np.linspace(lo, hi, 400001)
    f = design.force(u)
    pos = u > 0
    rep = (u > -d) & (u < 0)
    return {
        "zero_at_zero": abs(float(design.force(0.0))) < 1e-12,
        "attraction_positive": bool(np.all(f[pos] > 0)),
        "repulsion_negative": bool(np.all(f[rep] < 0)),
        "monotone": bool(np.all(np.diff(f) >= -1e-12)),
    }


@given(
    partition_points(nf=st.integers(1, 3)),
    st.integers(0, 6),
    st.sampled_from([Fraction(-1, 2), Fraction(1, 10), Fraction(3, 2)]),
)
def test_conditions_match_grid_on_mutated_designs(
    pts: tuple[list[Fraction], list[Fraction], Fraction], k: int, shift: Fraction
) -> None:
    u, a, d = pts
    a = list(a)
    k = k % len(a)
    a[k] = a[k] + shift  # may break a sign condition or monotonicity, or not
    design = build_design(partition_spec(u, a, distance=d))
    c = derive_constants(design).conditions
    g = grid_conditions(design)
    for key, value in g.items():
        assert getattr(c, key) == value, (key, a)


def test_condition_failures_are_detected() -> None:
    u = [-10, -6, -3, 0, 10, 25, 50]
    bad_zero = derive_constants(
        build_design(partition_spec(u, [-1, -0.6, -0.3, 0.1, 0.2, 0.5, 1], distance=10))
    )
    assert not bad_zero.conditions.zero_at_zero and not bad_zero.conditions.eq4
    bad_rep = derive_constants(
        build_design(partition_spec(u, [-1, -0.6, 0.3, 0, 0.2, 0.5, 1], distance=10))
    )
    assert not bad_rep.conditions.repulsion_negative and not bad_rep.conditions.monotone
    bad_att = derive_constants(
        build_design(partition_spec(u, [-1, -0.6, -0.3, 0, -0.2, 0.5, 1], distance=10))
    )
    assert not bad_att.conditions.attraction_positive
    assert "G_amin <= 0" in " ".join(bad_att.warnings)


def test_numeric_path_for_gaussians(gaussian_center_average: RuleSpec) -> None:
    design = build_design(gaussian_center_average)
    c = derive_constants(design)
    assert c.status == "numeric" and c.exact is None
    assert c.to_dict()["exact"] is False
    assert any("numerically" in w for w in c.warnings)
    b = brute(design)
    assert c.A_min == pytest.approx(b["A_min"], abs=1e-6)
    assert c.A_max == pytest.approx(b["A_max"], abs=1e-6)
    assert not c.conditions.partition_of_unity
