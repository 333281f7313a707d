"""Tests of fuzzynsb.fuzzy.centroid against scikit-fuzzy's own ControlSystemSimulation.

Every expected value comes from ``skfuzzy.control.ControlSystemSimulation`` run on a
ControlSystem built here, with the same sampled membership functions.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import pytest
import skfuzzy as fuzz
from hypothesis import given
from hypothesis import strategies as st
from numpy.typing import NDArray
from skfuzzy import control as ctrl

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.centroid import CentroidSystem, compile_centroid, uncovered_inputs

TOL = 1e-9
Arr = NDArray[np.float64]


class Pair:
    """A scikit-fuzzy simulation and the same system for :func:`compile_centroid`."""

    def __init__(
        self, x: Arr, inputs: Sequence[Arr], y: Arr, outputs: Sequence[Arr], rules: Sequence[int]
    ) -> None:
        u = ctrl.Antecedent(x, "u")
        f = ctrl.Consequent(y, "f")
        for k, mf in enumerate(inputs):
            u[f"b{k}"] = mf
        for k, mf in enumerate(outputs):
            f[f"a{k}"] = mf
        system = ctrl.ControlSystem(
            [ctrl.Rule(u[f"b{k}"], f[f"a{r}"]) for k, r in enumerate(rules)]
        )
        self.sim = ctrl.ControlSystemSimulation(system)
        self.system = CentroidSystem(x, np.array(inputs), tuple(rules), y, np.array(outputs))
        self.x = x

    def skfuzzy(self, values: Sequence[float] | Arr) -> Arr:
        out = []
        for v in np.asarray(values, dtype=float).ravel():
            self.sim.input["u"] = float(v)
            self.sim.compute()
            out.append(self.sim.output["f"])
        return np.array(out)


def _tri(x: Arr, a: float, b: float, c: float) -> Arr:
    return np.asarray(fuzz.trimf(x, [a, b, c]), dtype=float)


def paper(points_in: int, points_out: int) -> Pair:
    """The design of ``examples/paper.yaml``: input partition of unity, triangular outputs."""
    x = np.linspace(-10, 50, points_in)
    y = np.linspace(-1, 1, points_out)
    peaks = [-10, -10, -6, -3, 0, 10, 25, 50, 50]
    cents = [-1.4, -1, -0.6, -0.3, 0, 0.2, 0.5, 1, 1.5]
    ins = [_tri(x, *peaks[k : k + 3]) for k in range(7)]
    outs = [_tri(y, *cents[k : k + 3]) for k in range(7)]
    return Pair(x, ins, y, outs, range(7))


def gaussian(points_out: int) -> Pair:
    x = np.linspace(-10, 50, 121)
    y = np.linspace(-1, 1, points_out)
    ins = [fuzz.gaussmf(x, m, s) for m, s in [(-10, 2.5), (-4, 2), (0, 3), (12, 6), (50, 15)]]
    outs = [fuzz.gaussmf(y, m, s) for m, s in [(-1, 0.25), (-0.4, 0.15), (0, 0.1), (0.35, 0.15)]]
    outs.append(fuzz.gaussmf(y, 1, 0.25))
    return Pair(x, ins, y, outs, range(5))


def mixed() -> Pair:
    """Trapezoids, triangles and gaussians; two input terms share an output term."""
    x = np.linspace(0, 10, 101)
    y = np.linspace(0, 1, 101)
    ins = [
        fuzz.trapmf(x, [0, 0, 2, 4]),
        _tri(x, 2, 4, 6),
        fuzz.gaussmf(x, 5, 1.5),
        fuzz.trapmf(x, [4, 6, 7, 9]),
        _tri(x, 7, 10, 10),
    ]
    outs = [
        fuzz.trapmf(y, [0, 0, 0.2, 0.4]),
        _tri(y, 0.2, 0.5, 0.8),
        fuzz.gaussmf(y, 0.7, 0.1),
        fuzz.trapmf(y, [0.6, 0.8, 1, 1]),
        _tri(y, 0.0, 0.1, 0.3),  # named by no rule: scikit-fuzzy ignores it
    ]
    return Pair(x, ins, y, outs, [0, 1, 1, 3, 2])


def coarse() -> Pair:
    """Few output points: several crossing points often fall in one output segment."""
    x = np.linspace(0, 10, 41)
    y = np.linspace(0, 1, 11)
    ins = [_tri(x, 0, 0, 5), _tri(x, 0, 5, 10), _tri(x, 5, 10, 10), _tri(x, 2, 6, 9)]
    outs = [_tri(y, 0, 0, 0.6), _tri(y, 0.3, 0.5, 0.7), _tri(y, 0.4, 1, 1)]
    return Pair(x, ins, y, outs, [0, 1, 2, 2])


PAIRS: dict[str, Callable[[], Pair]] = {
    "paper-601x201": lambda: paper(601, 201),
    "paper-61x1001": lambda: paper(61, 1001),
    "gaussian-101": lambda: gaussian(101),
    "gaussian-1001": lambda: gaussian(1001),
    "mixed": mixed,
    "coarse": coarse,
}
_CACHE: dict[str, tuple[Pair, Callable[[Any], Arr]]] = {}


def get(name: str) -> tuple[Pair, Callable[[Any], Arr]]:
    if name not in _CACHE:
        pair = PAIRS[name]()
        _CACHE[name] = (pair, compile_centroid(pair.system))
    return _CACHE[name]


def _special_inputs(pair: Pair) -> Arr:
    x = pair.x
    peaks = x[np.argmax(pair.system.input_mfs, axis=1)]
    lo, hi = x[0], x[-1]
    span = hi - lo
    nodes = x[:: max(1, x.size // 40)]
    outside = [lo - 1.0, hi + 1.0, lo - 1e-9, hi + 1e-9, lo + 1e-12, hi - 1e-12]
    return np.concatenate([nodes, peaks, [lo, hi], outside, lo + span * np.array([0.3, 0.71])])


@pytest.mark.parametrize("name", list(PAIRS))
def test_fixed_inputs_match_skfuzzy(name: str) -> None:
    pair, f = get(name)
    u = _special_inputs(pair)
    np.testing.assert_allclose(f(u), pair.skfuzzy(u), rtol=0, atol=TOL)


@pytest.mark.parametrize("name", list(PAIRS))
@given(data=st.data())
def test_random_inputs_match_skfuzzy(name: str, data: st.DataObject) -> None:
    pair, f = get(name)
    lo, hi = float(pair.x[0]), float(pair.x[-1])
    margin = 0.1 * (hi - lo)
    u = np.array(
        data.draw(st.lists(st.floats(lo - margin, hi + margin), min_size=1, max_size=8), label="u")
    )
    np.testing.assert_allclose(f(u), pair.skfuzzy(u), rtol=0, atol=TOL)


@pytest.mark.slow
def test_dense_grid_coarse_system() -> None:
    pair, f = get("coarse")
    u = np.linspace(-0.5, 10.5, 1201)
    np.testing.assert_allclose(f(u), pair.skfuzzy(u), rtol=0, atol=TOL)


@st.composite
def systems(draw: st.DrawFn) -> Pair:
    """Random covered systems: a triangular partition (or gaussians) and random outputs."""
    n_in = draw(st.sampled_from([11, 31, 101]))
    n_out = draw(st.sampled_from([11, 51, 101, 201]))
    x = np.linspace(0.0, 1.0, n_in)
    y = np.linspace(-1.0, 1.0, n_out)
    k = draw(st.integers(2, 6))
    if draw(st.booleans()):
        cuts = sorted(draw(st.lists(st.floats(0.05, 0.95), min_size=k - 2, max_size=k - 2)))
        peaks = [0.0, 0.0, *cuts, 1.0, 1.0]
        ins = [_tri(x, *peaks[j : j + 3]) for j in range(k)]
    else:
        ins = [fuzz.gaussmf(x, draw(st.floats(0, 1)), draw(st.floats(0.1, 0.5))) for _ in range(k)]
    n_terms = draw(st.integers(1, 5))
    outs = []
    for _ in range(n_terms):
        shape = draw(st.sampled_from(["tri", "trap", "gauss"]))
        pts = sorted(draw(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4)))
        if pts[3] - pts[0] < 0.05:
            pts = [pts[0] - 0.05, pts[1], pts[2], pts[0] + 0.05]
        if shape == "tri":
            outs.append(_tri(y, pts[0], pts[1], pts[3]))
        elif shape == "trap":
            outs.append(np.asarray(fuzz.trapmf(y, pts), dtype=float))
        else:
            outs.append(fuzz.gaussmf(y, pts[1], draw(st.floats(0.05, 0.6))))
    rules = [draw(st.integers(0, n_terms - 1)) for _ in range(k)]
    return Pair(x, ins, y, outs, rules)


@pytest.mark.slow
@given(pair=systems(), data=st.data())
def test_random_systems_match_skfuzzy(pair: Pair, data: st.DataObject) -> None:
    bad = uncovered_inputs(pair.system)
    if bad.size:  # an output set too narrow for its grid leaves some input without output
        with pytest.raises(KeyError):
            pair.skfuzzy(bad[:1])
        with pytest.raises(RuleFileError):
            compile_centroid(pair.system)
        return
    f = compile_centroid(pair.system)
    drawn = data.draw(st.lists(st.floats(-0.2, 1.2), min_size=1, max_size=6), label="u")
    u = np.concatenate([drawn, [0.0, 0.5, 1.0]])
    np.testing.assert_allclose(f(u), pair.skfuzzy(u), rtol=0, atol=TOL)


def test_shapes_are_preserved() -> None:
    pair, f = get("paper-601x201")
    assert f(3.0).shape == ()
    assert f([1.0, 2.0]).shape == (2,)
    grid = np.linspace(-20, 60, 12).reshape(3, 4)
    out = f(grid)
    assert out.shape == (3, 4)
    assert out.dtype == np.float64
    np.testing.assert_allclose(out.ravel(), pair.skfuzzy(grid.ravel()), rtol=0, atol=TOL)
    assert f(np.empty((0, 2))).shape == (0, 2)


def test_large_chunked_input_equals_elementwise() -> None:
    _, f = get("mixed")
    u = np.random.default_rng(0).uniform(-1, 11, 200_003)
    out = f(u)
    picks = np.r_[0:5, 65_530:65_540, 199_998:200_003]
    np.testing.assert_array_equal(out[picks], np.array([f(v) for v in u[picks]]))


def test_saturation_and_nan() -> None:
    pair, f = get("paper-601x201")
    inf_out = f(np.array([-np.inf, np.inf]))
    np.testing.assert_allclose(inf_out, pair.skfuzzy([-10.0, 50.0]), rtol=0, atol=TOL)
    assert np.isnan(f(np.nan))
    assert np.isnan(pair.skfuzzy([np.nan])[0])


def test_tiny_total_membership_uses_eps_like_skfuzzy() -> None:
    """Far from every gaussian input set the area is below machine epsilon."""
    x = np.linspace(0, 10, 101)
    y = np.linspace(0, 1, 51)
    ins = [fuzz.gaussmf(x, 0, 0.5), fuzz.gaussmf(x, 1, 0.5)]
    outs = [_tri(y, 0, 0.2, 0.4), _tri(y, 0.5, 0.7, 1)]
    pair = Pair(x, ins, y, outs, [0, 1])
    u = np.array([3.0, 5.0, 6.0, 10.0])
    expected = pair.skfuzzy(u)
    assert expected[2] < 1e-3  # skfuzzy's max(area, eps) makes the "centroid" collapse
    np.testing.assert_allclose(compile_centroid(pair.system)(u), expected, rtol=0, atol=TOL)


def test_uncovered_system_is_refused() -> None:
    x = np.linspace(0, 10, 11)
    y = np.linspace(0, 1, 11)
    ins = [_tri(x, 0, 0, 4), _tri(x, 6, 10, 10)]
    outs = [_tri(y, 0, 0.2, 0.5), _tri(y, 0.5, 0.8, 1)]
    pair = Pair(x, ins, y, outs, [0, 1])
    with pytest.raises(KeyError):  # scikit-fuzzy: no output at all for u = 5
        pair.skfuzzy([5.0])
    assert uncovered_inputs(pair.system).tolist() == [4.0, 5.0, 6.0]
    with pytest.raises(RuleFileError, match="no rule"):
        compile_centroid(pair.system)


def test_rule_to_empty_output_term_does_not_cover() -> None:
    x = np.linspace(0, 1, 5)
    y = np.linspace(0, 1, 5)
    ins = [_tri(x, 0, 0, 1), _tri(x, 0, 1, 1)]
    outs = [_tri(y, 0, 0.5, 1), np.zeros(5)]
    system = CentroidSystem(x, np.array(ins), (0, 1), y, np.array(outs))
    assert uncovered_inputs(system).tolist() == [1.0]


@pytest.mark.parametrize(
    ("change", "key"),
    [
        ({"input_universe": np.array([0.0, 0.0, 1.0])}, "input_universe"),
        ({"output_universe": np.array([0.0, np.nan, 1.0])}, "output_universe"),
        ({"input_mfs": np.ones((2, 4))}, "input_mfs"),
        ({"output_mfs": -np.ones((1, 3))}, "output_mfs"),
        ({"rule_output": (0,)}, "rule_output"),
        ({"rule_output": (0, 5)}, "rule_output"),
    ],
)
def test_malformed_systems(change: dict[str, Any], key: str) -> None:
    x = np.linspace(0.0, 1.0, 3)
    base: dict[str, Any] = {
        "input_universe": x,
        "input_mfs": np.array([[1.0, 0.5, 0.0], [0.0, 0.5, 1.0]]),
        "rule_output": (0, 0),
        "output_universe": x,
        "output_mfs": np.array([[0.0, 1.0, 0.0]]),
    }
    base.update(change)
    with pytest.raises(RuleFileError) as info:
        compile_centroid(CentroidSystem(**base))
    assert info.value.key == key
