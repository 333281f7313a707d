"""The compiled evaluator against independent computations (scikit-fuzzy, exact rationals)."""

from __future__ import annotations

import itertools
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import skfuzzy
from hypothesis import given
from hypothesis import strategies as st

from fuzzynsb.fuzzy.design import Design, build_design, load_design, membership
from fuzzynsb.fuzzy.membership import Term
from fuzzynsb.fuzzy.rules import load_rules, parse_rules
from fuzzynsb.fuzzy.spec import RuleSpec, spec_to_dict
from fuzzynsb.fuzzy.strategies import designs

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SKF = {"trimf": skfuzzy.trimf, "trapmf": skfuzzy.trapmf, "gaussmf": skfuzzy.gaussmf}


def skf_membership(term: Term, x: np.ndarray) -> np.ndarray:
    fn = SKF[term.shape]
    flat = x.reshape(-1)
    out = fn(flat, *term.params) if term.shape == "gaussmf" else fn(flat, list(term.params))
    return np.asarray(out).reshape(x.shape)


def eq3_reference(spec: RuleSpec, u: np.ndarray) -> np.ndarray:
    """Eq. (3) written out with scikit-fuzzy's own membership functions."""
    lo, hi = spec.input.universe
    x = np.clip(u, lo, hi)
    num = np.zeros_like(x)
    den = np.zeros_like(x)
    for t in spec.input.terms:
        m = skf_membership(t, x)
        num += float(spec.consequent(t.name).peak_exact) * m
        den += m
    return num / den


@pytest.mark.parametrize(
    "term",
    [
        Term("t", "trimf", (-1.0, 0.5, 2.0), ()),
        Term("t", "trimf", (-1.0, -1.0, 2.0), ()),
        Term("t", "trimf", (-1.0, 2.0, 2.0), ()),
        Term("t", "trapmf", (-1.0, 0.0, 1.0, 3.0), ()),
        Term("t", "trapmf", (-1.0, -1.0, 1.0, 3.0), ()),
        Term("t", "trapmf", (-1.0, 0.0, 3.0, 3.0), ()),
        Term("t", "gaussmf", (0.3, 0.7), ()),
    ],
)
def test_membership_matches_scikit_fuzzy(term: Term) -> None:
    x = np.concatenate([np.linspace(-2, 4, 1201), np.array(term.params)])
    np.testing.assert_array_equal(membership(term, x), skf_membership(term, x))
    grid = x.reshape(-1, 1)  # any shape
    np.testing.assert_array_equal(membership(term, grid), skf_membership(term, grid))


@given(designs(), st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=50))
def test_center_average_is_interpolation_for_partitions(design: Design, xs: list[float]) -> None:
    u = np.array(xs + list(design.peaks))
    got = design.force(u)
    # piecewise-linear interpolation through (u_k, a_k), constant outside: an independent formula
    expect = np.interp(u, design.peaks, design.centers)
    np.testing.assert_allclose(got, expect, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got, eq3_reference(design.spec, u), rtol=0, atol=1e-12)


@given(designs(), st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=50))
def test_force_within_a_min_a_max(design: Design, xs: list[float]) -> None:
    f = design.force(np.array(xs))
    assert np.all(f >= min(design.centers) - 1e-12)
    assert np.all(f <= max(design.centers) + 1e-12)


@pytest.mark.parametrize("name", ["paper", "nf2", "trapezoids"])
def test_center_average_matches_eq3_reference(name: str) -> None:
    design = load_design(EXAMPLES / f"{name}.yaml")
    lo, hi = design.universe
    rng = np.random.default_rng(0)
    u = np.concatenate([rng.uniform(lo - 20, hi + 20, 5000), np.array(design.peaks)])
    np.testing.assert_allclose(design.force(u), eq3_reference(design.spec, u), rtol=0, atol=1e-12)


def test_gaussian_center_average_uses_direct_eq3(gaussian_center_average: RuleSpec) -> None:
    spec = gaussian_center_average
    design = build_design(spec)
    assert design.pieces is None and "gaussmf" in design.pieces_reason
    u = np.linspace(-30, 60, 777)
    np.testing.assert_allclose(design.force(u), eq3_reference(spec, u), rtol=0, atol=1e-13)


def exact_eq3(spec: RuleSpec, x: Fraction) -> Fraction:
    """Eq. (3) in exact rationals, with memberships written independently here."""

    def mu(t: Term, v: Fraction) -> Fraction:
        p = t.exact
        if t.shape == "trimf":
            a, b, c = p
            if v == b:
                return Fraction(1)
            if a < v < b:
                return (v - a) / (b - a)
            if b < v < c:
                return (c - v) / (c - b)
            return Fraction(0)
        a, b, c, d = p
        if v < a or v > d:
            return Fraction(0)
        if b <= v <= c:
            return Fraction(1)
        return (v - a) / (b - a) if v < b else (d - v) / (d - c)

    lo, hi = spec.input.universe_exact
    v = min(max(x, lo), hi)
    mus = [mu(t, v) for t in spec.input.terms]
    num = sum((c * m for c, m in zip(spec.centers_exact, mus, strict=True)), Fraction(0))
    return num / sum(mus, Fraction(0))


@pytest.mark.parametrize("name", ["paper", "strong", "nf2", "trapezoids"])
def test_exact_pieces_equal_exact_eq3(name: str) -> None:
    design = load_design(EXAMPLES / f"{name}.yaml")
    assert design.pieces is not None
    rng = np.random.default_rng(1)
    lo, hi = design.universe
    pts = [Fraction(int(k), 7) for k in rng.integers(int(7 * (lo - 5)), int(7 * (hi + 5)), 300)]
    pts += [Fraction(p) for p in design.peaks]
    for x in pts:
        assert design.force_exact(x) == exact_eq3(design.spec, x)
    # pieces are contiguous, cover the universe and have positive denominators
    pcs = design.pieces
    assert pcs[0].lo == design.spec.input.universe_exact[0]
    assert pcs[-1].hi == design.spec.input.universe_exact[1]
    for a, b in itertools.pairwise(pcs):
        assert a.hi == b.lo
    for pc in pcs:
        assert pc.r * pc.lo + pc.s > 0 and pc.r * pc.hi + pc.s > 0


def test_saturation_outside_universe() -> None:
    design = load_design(EXAMPLES / "paper.yaml")
    lo, hi = design.universe
    below = design.force(np.array([lo - 1e6, lo - 1, lo]))
    above = design.force(np.array([hi, hi + 1, hi + 1e6]))
    assert np.all(below == design.force(lo)) and np.all(above == design.force(hi))


def test_shapes_are_preserved() -> None:
    design = load_design(EXAMPLES / "paper.yaml")
    assert design.force(3.0).shape == ()
    assert design.force(np.zeros((4, 5, 2))).shape == (4, 5, 2)
    assert design.gain(np.ones((3, 3))).shape == (3, 3)
    s = np.array([5.0, 10.0, 30.0])
    np.testing.assert_allclose(design.gain(s), design.force(s - 10.0) / s)


def test_discontinuous_design_has_no_exact_pieces() -> None:
    # ZE is a right shoulder starting at 0: F jumps at 0 => no exact description
    spec = parse_rules(
        {
            "distance": 5,
            "input": {
                "universe": [-5, 10],
                "terms": {
                    "N": ["trimf", -5, -5, 0],
                    "Z": ["trimf", 0, 0, 5],
                    "P": ["trimf", 0, 10, 10],
                },
            },
            "output": {
                "universe": [-1, 1],
                "terms": {
                    "N": ["trimf", -1, -1, 0],
                    "Z": ["trimf", -0.5, 0, 0.5],
                    "P": ["trimf", 0, 1, 1],
                },
            },
            "rules": [["N", "N"], ["Z", "Z"], ["P", "P"]],
        }
    )
    design = build_design(spec)
    assert design.pieces is None and "discontinuous" in design.pieces_reason
    with pytest.raises(ValueError, match="no exact description"):
        design.force_exact(Fraction(1))
    u = np.linspace(-5, 10, 301)
    np.testing.assert_allclose(design.force(u), eq3_reference(spec, u), rtol=0, atol=1e-13)


def test_control_system_builds_and_runs() -> None:
    from skfuzzy import control as ctrl

    spec = load_rules(EXAMPLES / "paper.yaml")
    system = build_design(spec).control_system()
    assert len(list(system.rules)) == 7
    sim = ctrl.ControlSystemSimulation(system)
    sim.input["u"] = 5.0
    sim.compute()
    assert -1.0 <= sim.output["f"] <= 1.0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["gaussian", "paper"])
def test_centroid_design_matches_control_system_simulation(name: str) -> None:
    """``defuzzify: centroid`` through Design equals scikit-fuzzy's own engine within 1e-9."""
    from skfuzzy import control as ctrl

    spec = load_rules(EXAMPLES / f"{name}.yaml")
    if spec.defuzzify != "centroid":
        data = spec_to_dict(spec)
        data["defuzzify"] = "centroid"
        spec = parse_rules(data)
    design = build_design(spec)
    sim = ctrl.ControlSystemSimulation(design.control_system())
    lo, hi = design.universe
    rng = np.random.default_rng(2)
    xs = np.concatenate([rng.uniform(lo - 5, hi + 5, 150), np.array(design.peaks), [lo, hi]])
    ref = []
    for x in xs:
        sim.input["u"] = float(x)
        sim.compute()
        ref.append(sim.output["f"])
    np.testing.assert_allclose(design.force(xs), np.array(ref), rtol=0, atol=1e-9)
    assert design.pieces is None and "centroid" in design.pieces_reason
