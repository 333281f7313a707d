"""Tests of :mod:`fuzzynsb.fuzzy.transforms`: scaled designs and new output centres.

The scaled force laws are compared with ``numpy.interp`` through the scaled breakpoints and
with the original design evaluated at scaled arguments, not with the transform's own code.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from fuzzynsb.errors import InputError, OptimizationError
from fuzzynsb.fuzzy.design import load_design
from fuzzynsb.fuzzy.rules import load_rules, partition_spec
from fuzzynsb.fuzzy.transforms import scale_design, with_centers

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
U = np.array([-10, -6, -3, 0, 10, 25, 50], dtype=float)
A = np.array([-1, -0.6, -0.3, 0, 0.2, 0.5, 1], dtype=float)


@pytest.mark.parametrize("c", [3, 0.5])
def test_scale_design_against_interp(c: float) -> None:
    base = load_design(EXAMPLES / "paper.yaml")
    u = np.linspace(-40 * c, 80 * c, 1501)
    both = scale_design(base, 10 * c)
    assert both.distance == pytest.approx(10 * c)
    assert np.allclose(both.force(u), c * np.interp(u, c * U, A), atol=1e-12)
    inputs_only = scale_design(base, 10 * c, scale_output=False)
    assert np.allclose(inputs_only.force(u), np.interp(u, c * U, A), atol=1e-12)
    # trapezoids / full-form designs scale too
    trap = load_design(EXAMPLES / "trapezoids.yaml")
    scaled = scale_design(trap, trap.distance * c)
    grid = np.linspace(trap.universe[0], trap.universe[1], 777)
    assert np.allclose(scaled.force(c * grid), c * trap.force(grid), atol=1e-12)


def test_scale_design_same_distance_and_bad_distances() -> None:
    base = load_design(EXAMPLES / "paper.yaml")
    assert scale_design(base, base.distance) is base
    for bad in (0, -5, float("nan"), float("inf")):
        with pytest.raises(InputError):
            scale_design(base, bad)


def test_with_centers_full_form_translates_sets() -> None:
    spec = load_rules(EXAMPLES / "trapezoids.yaml")
    new = with_centers(spec, [Fraction(-2), Fraction(-1), Fraction(0), Fraction(1), Fraction(3)])
    assert new.centers_exact == (-2, -1, 0, 1, 3)
    old_pb, new_pb = spec.output.term("PB"), new.output.term("PB")
    shift = new_pb.peak_exact - old_pb.peak_exact
    assert new_pb.exact == tuple(x + shift for x in old_pb.exact)
    assert new.output.universe_exact[1] >= 3 and new.output.universe_exact[0] <= -2


def test_with_centers_partition_and_note() -> None:
    spec = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
    new = with_centers(spec, [Fraction(-1, 2), Fraction(0), Fraction(2)], note="tuned")
    assert new.partition is not None
    assert new.partition[1] == (Fraction(-1, 2), Fraction(0), Fraction(2))
    assert new.peaks_exact == spec.peaks_exact
    assert new.description == "tuned"
    with pytest.raises(OptimizationError):
        with_centers(spec, [Fraction(0), Fraction(1)])
