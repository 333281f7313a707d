"""Exhaustion in the banded model: its pair bounds hold, its search is complete, its cells
are checked.

Independent references: the design's own float force at random placements of robots in the
plane and in space (for the pair bounds), trying every assignment of states (for the pruned
search), and equilibria found by least squares (a cell around one is never proved).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from fractions import Fraction as Q

import numpy as np
import pytest

from fuzzynsb.bounds.cutbalance import BandedCell, cell_failures
from fuzzynsb.bounds.cutbalance_search import certify_cut_balance
from fuzzynsb.bounds.cutmodel import (
    BandState,
    CellShape,
    band_states,
    banded_pair_bounds,
    model_rows,
    pair_lower_bounds,
)
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.exhaustion import enumerate_banded, enumerate_cell
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.theory.equilibria import find_equilibria
from tests.reference import ball


@pytest.fixture(scope="module")
def wiggly() -> Design:
    return load_design("examples/wiggly.yaml")


def _state_of(
    states: tuple[BandState, ...], depth: float, lateral: float, width: float, windows: int
) -> int:
    """The state holding a robot at ``depth`` and distance ``lateral`` from the axis."""
    window = min(int(depth // width) + 1, windows)
    for i, st in enumerate(states):
        if st.window == window and float(st.y_lo) <= lateral <= float(st.y_hi):
            return i
    raise AssertionError(f"no state for depth {depth}, lateral {lateral}")


@pytest.mark.slow
@pytest.mark.parametrize("name", ["wiggly", "weak", "paper"])
@pytest.mark.parametrize("dim", [2, 3])
def test_banded_bounds_are_below_every_pair_term(name: str, dim: int) -> None:
    """Robots at random within R of the centroid, the farthest at R on the first axis: every
    pair's cut term is at least the banded bound of its two states (float force), and every
    banded bound is at least the window bound of its two windows (exact)."""
    design = load_design(f"examples/{name}.yaml")
    r_hi, width, band = Q(20), Q(2), Q(3, 2)
    states, B = banded_pair_bounds(design, r_hi, width, band)
    C = pair_lower_bounds(design, r_hi, width)
    assert all(B[i, j] >= C[states[i].window, states[j].window] for i, j in B)
    assert any(B[i, j] > C[states[i].window, states[j].window] for i, j in B)
    windows = math.ceil(2 * r_hi / width)
    d = float(design.distance)
    rng = np.random.default_rng(3)
    seen = 0
    for radius in (20.0, 17.0, 11.0):
        e = ball(rng, 250, dim, radius)
        e[0] = 0.0
        e[0, 0] = radius
        depth = radius - e[:, 0]
        lateral = np.linalg.norm(e[:, 1:], axis=1)
        state = [0] + [
            _state_of(states, depth[k], lateral[k], float(width), windows) for k in range(1, len(e))
        ]
        for a, b in itertools.combinations(range(len(e)), 2):
            i, j = (a, b) if state[a] <= state[b] else (b, a)
            if states[state[i]].window == states[state[j]].window:
                continue
            s = float(np.linalg.norm(e[i] - e[j]))
            term = float(design.force(np.array([s - d]))[0]) / s * (depth[j] - depth[i])
            assert term >= float(B[state[i], state[j]]) - 1e-12
            seen += 1
    assert seen > 50_000


def _brute_force(design: Design, robots: int, cell: CellShape, band: Q) -> list[tuple[int, ...]]:
    """Every multiset of states (exact arithmetic) that meets the count, centroid and cuts."""
    states, B = banded_pair_bounds(design, cell.r_hi, cell.width, band)
    l_row, _ = model_rows(robots, cell)
    found = []
    for combo in itertools.combinations_with_replacement(range(1, len(states)), robots - 1):
        chosen = (0, *combo)
        if sum(l_row[states[i].window] for i in combo) < robots * cell.r_lo:
            continue
        ok = True
        for a in range(cell.windows):
            cut = sum(
                (
                    B[i, j]
                    for i in chosen
                    for j in chosen
                    if states[i].window <= a < states[j].window
                ),
                Q(0),
            )
            if cut > 0:
                ok = False
                break
        if ok:
            counts = [0] * len(states)
            for i in chosen:
                counts[i] += 1
            found.append(tuple(counts))
    return found


@pytest.mark.slow
@pytest.mark.parametrize(
    ("r_lo", "r_hi", "verdict"),
    [(Q(15), Q(16), "empty"), (Q(14), Q(15), "point"), (Q(12), Q(13), "point")],
)
def test_banded_search_agrees_with_brute_force(
    wiggly: Design, r_lo: Q, r_hi: Q, verdict: str
) -> None:
    """The pruned search finds the banded model empty exactly when trying every multiset of
    states does (wiggly, four robots, coarse windows and bands)."""
    cell, band = CellShape(r_lo, r_hi, Q(2)), Q(3)
    every = _brute_force(wiggly, 4, cell, band)
    got = enumerate_banded(wiggly, 4, cell, band, max_nodes=10**6)
    assert got.status == verdict
    assert bool(every) == (verdict == "point")
    assert got.point is None or got.point in every
    # the window model of the same cell has points: the bands are what proves it
    assert enumerate_cell(wiggly, 4, cell, max_nodes=10**6).status == "point"


@pytest.mark.slow
@pytest.mark.parametrize(("name", "robots", "dim"), [("wiggly", 5, 2), ("wiggly", 4, 3)])
def test_no_banded_cell_around_an_equilibrium_is_empty(name: str, robots: int, dim: int) -> None:
    """Soundness: the banded model of a cell around a real equilibrium's radius is not empty."""
    design = load_design(f"examples/{name}.yaml")
    res = find_equilibria(design, robots=robots, dim=dim, starts=4)
    assert res.status == "found"
    for eq in res.equilibria:
        cell = CellShape(
            Q(eq.radius * 0.99).limit_denominator(100),
            Q(eq.radius * 1.01).limit_denominator(100),
            Q(1),
        )
        got = enumerate_banded(design, robots, cell, Q(3, 2), max_nodes=10**6)
        assert got.status == "point", eq.radius


def test_band_states_cover_every_lateral_distance() -> None:
    r_hi, width, band = Q(15), Q(1), Q(3, 2)
    states = band_states(r_hi, width, band)
    assert states[0].window == 0 and states[0].y_hi == 0
    for c in range(1, math.ceil(2 * r_hi / width) + 1):
        mine = [s for s in states if s.window == c]
        assert mine[0].y_lo == 0
        assert all(a.y_hi == b.y_lo for a, b in itertools.pairwise(mine))
        depths = [
            (c - 1) * width,
            min(c * width, 2 * r_hi),
            min(max(r_hi, (c - 1) * width), c * width),
        ]
        widest = max(float(x * (2 * r_hi - x)) ** 0.5 for x in depths)
        assert float(mine[-1].y_hi) >= widest
    with pytest.raises(ValueError, match="positive"):
        band_states(r_hi, width, Q(0))


@pytest.mark.slow
def test_banded_cells_are_checked(wiggly: Design) -> None:
    shape = CellShape(Q(15), Q(31, 2), Q(1))
    assert enumerate_cell(wiggly, 5, shape, max_nodes=10**6).status == "point"
    got = enumerate_banded(wiggly, 5, shape, Q(3, 2), max_nodes=10**6)
    assert got.status == "empty"
    cell = BandedCell(shape.r_lo, shape.r_hi, shape.width, Q(3, 2), got.nodes)
    assert cell_failures(cell, wiggly, 5) == set()
    assert cell_failures(dataclasses.replace(cell, nodes=got.nodes // 2), wiggly, 5) == {
        "enumeration"
    }
    # the equilibrium of 9.99 lies in this cell; a line certificate may not use bands
    wide = BandedCell(Q(9), Q(11), Q(1), Q(3, 2), 10**6)
    assert cell_failures(wide, wiggly, 5) == {"enumeration"}
    assert cell_failures(cell, wiggly, 5, line=True) == {"band"}
    assert cell_failures(dataclasses.replace(cell, band=Q(0)), wiggly, 5) == {"band"}
    assert cell_failures(dataclasses.replace(cell, r_lo=Q(16)), wiggly, 5) == {"cell-shape"}


@pytest.mark.slow
def test_bands_extend_the_bound_off_a_line(wiggly: Design) -> None:
    """Below where the window model stops, the banded model proves more (wiggly, N = 5, from
    a stand-in eventual bound of 16)."""
    ev = EventualCertificate("proved", 5, Q(16), Q(16))
    plain = certify_cut_balance(wiggly, ev, band_nodes=0)
    got = certify_cut_balance(wiggly, ev)
    assert plain.status == got.status == "proved"
    assert plain.bound is not None and got.bound is not None
    assert got.bound < plain.bound - 1
    assert got.bound > 9.99
    assert any(isinstance(c, BandedCell) for c in got.cells)
    assert all(not cell_failures(c, wiggly, 5) for c in got.cells)
    assert (
        certify_cut_balance(wiggly, ev, line=True).cells
        == certify_cut_balance(wiggly, ev, line=True, band_nodes=0).cells
    )


@pytest.mark.parametrize(
    "kwargs", [{"band": 1e-9}, {"band": -1.0}, {"band": math.inf}, {"band_nodes": -1}]
)
def test_band_options_are_validated(wiggly: Design, kwargs: dict[str, float]) -> None:
    for ev in (
        EventualCertificate("proved", 5, Q(16), Q(16)),
        EventualCertificate("not-proved", 5, None, Q(16)),  # refused before anything else
    ):
        with pytest.raises(ValueError, match="band"):
            certify_cut_balance(wiggly, ev, **kwargs)  # type: ignore[arg-type]


@pytest.mark.slow
@pytest.mark.parametrize("line", [True, False])
def test_a_known_equilibrium_is_never_excluded(line: bool) -> None:
    """weak.yaml, N = 3: robots at -R, 0, R with R = 205/21 (about 9.7619) are an equilibrium
    (every robot's field vanishes, checked here with the float force). Its farthest robot has a
    robot at depth 2R, in the deepest window, so every cell around R must read "point": an
    enumerator that never fills the deepest window would call it empty."""
    from pathlib import Path

    from fuzzynsb.bounds.cutmodel import CellShape
    from fuzzynsb.fuzzy.design import load_design

    weak = load_design(Path(__file__).resolve().parents[2] / "examples" / "weak.yaml")
    r = Q(205, 21)
    x = np.array([-float(r), 0.0, float(r)])
    for i in range(3):
        pull = sum(
            float(weak.force(np.array([abs(x[j] - x[i]) - float(weak.distance)]))[0])
            * np.sign(x[j] - x[i])
            for j in range(3)
            if j != i
        )
        assert abs(pull) < 1e-12
    for width in (Q(2), Q(1, 2), Q(1, 10)):
        cell = CellShape(Q(97, 10), Q(98, 10), width)
        assert cell.r_lo <= r <= cell.r_hi
        got = enumerate_cell(weak, 3, cell, line=line, max_nodes=10**6)
        assert got.status == "point", (width, got)
