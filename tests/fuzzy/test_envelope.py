"""Tests of fuzzynsb.fuzzy.envelope: the certified lower envelope of a centroid design.

The envelope is compared with scikit-fuzzy's own ``ControlSystemSimulation`` (an independent
computation of F), on the bundled Gaussian design and on random sampled systems; every
condition of its checker is shown live by a mutation that only it catches.
"""

from __future__ import annotations

import dataclasses
import itertools
from fractions import Fraction

import numpy as np
import pytest
import skfuzzy as fuzz
from hypothesis import given
from hypothesis import strategies as st
from skfuzzy import control as ctrl

from fuzzynsb.fuzzy.centroid import CentroidSystem, uncovered_inputs
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.fuzzy.envelope import (
    LowerEnvelope,
    envelope_failures,
    exact_system,
    interval_bound,
    interval_floor,
    lower_envelope,
)
from tests.reference import skfuzzy_outputs

#: Every test here builds or reads certificates of real searches (module fixtures): not in the
#: quick subset (``-m "not slow"``).
pytestmark = pytest.mark.slow

Q = Fraction


@pytest.fixture(scope="module")
def gaussian() -> Design:
    return load_design("examples/gaussian.yaml")


@pytest.fixture(scope="module")
def env(gaussian: Design) -> LowerEnvelope:
    return lower_envelope(gaussian)


def _skfuzzy(design: Design, values: np.ndarray) -> np.ndarray:
    return skfuzzy_outputs(ctrl.ControlSystemSimulation(design.control_system()), values)


@pytest.mark.slow
def test_envelope_checks_and_is_below_scikit_fuzzy(gaussian: Design, env: LowerEnvelope) -> None:
    assert envelope_failures(env, gaussian) == set()
    rng = np.random.default_rng(0)
    u = np.concatenate([rng.uniform(-10, 50, 80), [-10.0, -0.05, 0.0, 0.05, 50.0]])
    sk = _skfuzzy(gaussian, u)
    lo = np.array([float(env.force_exact(Q(float(x)))) for x in u])
    assert np.all(lo <= sk + 1e-12)


@pytest.mark.slow
def test_triangular_centroid_design(tmp_path: object) -> None:
    """The paper's sets under centroid defuzzification: certified and below scikit-fuzzy."""
    import yaml

    from fuzzynsb.fuzzy.design import build_design
    from fuzzynsb.fuzzy.rules import parse_rules

    with open("examples/paper.yaml") as fh:
        data = yaml.safe_load(fh)
    data["defuzzify"] = "centroid"
    design = build_design(parse_rules(data))
    low = lower_envelope(design)
    assert envelope_failures(low, design) == set()
    u = np.random.default_rng(1).uniform(-12, 52, 60)
    lo = np.array([float(low.force_exact(Q(float(x)))) for x in u])
    assert np.all(lo <= _skfuzzy(design, u) + 1e-12)
    assert low.gap(design, samples=4001) < 0.05


@pytest.mark.slow
def test_envelope_is_close_to_f(gaussian: Design, env: LowerEnvelope) -> None:
    # measured 0.0197 (the band loses about half an output spacing, the chords 1/250 more)
    u = np.linspace(-12.0, 55.0, 20_001)
    knots = [float(env.nodes[k]) for k in env.knots]
    lo = np.interp(u, knots, [float(v) for v in env.values])
    gap = gaussian.force(u) - lo
    assert gap.min() >= -1e-12
    assert gap.max() < 0.03
    assert env.gap(gaussian) == pytest.approx(float(gap.max()), abs=1e-3)
    assert len(env.pieces) < 60


def test_pieces_are_continuous_and_cover_the_universe(env: LowerEnvelope) -> None:
    pcs = env.pieces
    assert pcs[0].lo == Q(-10) and pcs[-1].hi == Q(50)
    for a, b in itertools.pairwise(pcs):
        assert a.hi == b.lo and a(a.hi) == b(b.lo)


@pytest.mark.slow
def test_raised_floor_fails_band(gaussian: Design, env: LowerEnvelope) -> None:
    floors = list(env.floors)
    j = 300  # u in [20, 20.1]
    floors[j] += Q(1, 50)
    bad = dataclasses.replace(env, floors=tuple(floors))
    assert envelope_failures(bad, gaussian) == {"band"}


@pytest.mark.slow
def test_raised_knot_fails_below(gaussian: Design, env: LowerEnvelope) -> None:
    values = list(env.values)
    values[len(values) // 2] += Q(1, 10)
    bad = dataclasses.replace(env, values=tuple(values))
    assert envelope_failures(bad, gaussian) == {"below"}


@pytest.mark.parametrize(
    "change",
    [
        lambda e: {"nodes": e.nodes[:-1], "floors": e.floors[:-1]},
        lambda e: {"floors": e.floors[:-1]},
        lambda e: {"knots": e.knots[:-1], "values": e.values[:-1]},
        lambda e: {"values": e.values[:-1]},
    ],
)
def test_broken_cover(gaussian: Design, env: LowerEnvelope, change: object) -> None:
    bad = dataclasses.replace(env, **change(env))  # type: ignore[operator]
    assert envelope_failures(bad, gaussian) == {"cover"}


def test_other_design_or_distance_fails_kind(gaussian: Design, env: LowerEnvelope) -> None:
    assert envelope_failures(dataclasses.replace(env, distance_exact=Q(9)), gaussian) == {"kind"}
    assert envelope_failures(env, load_design("examples/paper.yaml")) == {"kind"}
    with pytest.raises(ValueError, match="not centroid"):
        lower_envelope(load_design("examples/paper.yaml"))


def test_tiny_output_fails_mass() -> None:
    # one rule, its input set nearly zero: the band's area is below 2^-52
    x = np.linspace(0.0, 1.0, 3)
    y = np.linspace(-1.0, 1.0, 5)
    system = CentroidSystem(x, np.array([[1e-17, 1e-17, 1e-17]]), (0,), y, np.ones((1, 5)))
    ex = exact_system(system)
    assert "mass" in interval_bound(ex, Q(0), Q(1), Q(-1))
    with pytest.raises(ValueError, match="may be empty"):
        interval_floor(ex, Q(0), Q(1))
    big = CentroidSystem(x, np.array([[1e-3, 1e-3, 1e-3]]), (0,), y, np.ones((1, 5)))
    assert interval_bound(exact_system(big), Q(0), Q(1), Q(-1)) == set()


def _sim(system: CentroidSystem) -> ctrl.ControlSystemSimulation:
    u = ctrl.Antecedent(system.input_universe, "u")
    f = ctrl.Consequent(system.output_universe, "f")
    for k, mf in enumerate(system.input_mfs):
        u[f"b{k}"] = mf
    for k, mf in enumerate(system.output_mfs):
        f[f"a{k}"] = mf
    rules = [ctrl.Rule(u[f"b{k}"], f[f"a{r}"]) for k, r in enumerate(system.rule_output)]
    return ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))


@st.composite
def systems(draw: st.DrawFn) -> CentroidSystem:
    """Sampled systems with Gaussian input sets (which cover) and random output sets.

    Output sets span several output cells and input sets never fall below about 1e-4: Lemma
    E's band needs some area below every cut (a set narrower than its grid has none).
    """
    x = np.linspace(0.0, 1.0, draw(st.sampled_from([11, 21, 51])))
    y = np.linspace(-1.0, 1.0, draw(st.sampled_from([51, 101])))
    k = draw(st.integers(2, 4))
    ins = [fuzz.gaussmf(x, draw(st.floats(0, 1)), draw(st.floats(0.25, 0.5))) for _ in range(k)]
    outs = []
    for _ in range(draw(st.integers(1, 3))):
        centre = draw(st.floats(-1.0, 1.0))
        width = draw(st.floats(0.1, 0.6))
        if draw(st.booleans()):
            outs.append(fuzz.gaussmf(y, centre, width))
        else:
            outs.append(np.asarray(fuzz.trimf(y, [centre - width, centre, centre + width])))
    rules = tuple(draw(st.integers(0, len(outs) - 1)) for _ in range(k))
    return CentroidSystem(x, np.array(ins), rules, y, np.array(outs))


@pytest.mark.slow
@given(system=systems(), data=st.data())
def test_floor_holds_for_scikit_fuzzy(system: CentroidSystem, data: st.DataObject) -> None:
    if uncovered_inputs(system).size:
        return  # scikit-fuzzy has no output somewhere: nothing to bound
    ex = exact_system(system)
    cells = len(ex.x) - 1
    i = data.draw(st.integers(0, cells - 1), label="cell")
    j = data.draw(st.integers(i + 1, min(cells, i + 4)), label="end")
    u1, u2 = ex.x[i], ex.x[j]
    m = interval_floor(ex, u1, u2)
    assert interval_bound(ex, u1, u2, m) == set()
    sim = _sim(system)
    t = np.array(data.draw(st.lists(st.floats(0, 1), min_size=1, max_size=4), label="t"))
    assert np.all(skfuzzy_outputs(sim, float(u1) + t * float(u2 - u1)) >= float(m) - 1e-9)
