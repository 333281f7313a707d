"""The cut-balance bound over equilibria: its model is a relaxation, its checker is strict.

Independent references: the design's own float force (not the exact pieces) for the pair
bounds, equilibria found by least squares (:func:`fuzzynsb.theory.equilibria.find_equilibria`)
for the model, and forged certificates, one per condition, for the checker.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from fractions import Fraction as Q

import numpy as np
import pytest

from fuzzynsb.bounds.cutbalance import (
    CellCertificate,
    CutBalanceCertificate,
    EnumeratedCell,
    cell_failures,
    explain_cut_balance,
)
from fuzzynsb.bounds.cutbalance_search import certify_cut_balance, prove_cell
from fuzzynsb.bounds.cutmodel import (
    CellShape,
    combined_form,
    cut_matrices,
    cut_weights,
    pair_lower_bounds,
)
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.exhaustion import enumerate_cell
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.theory.equilibria import find_equilibria
from tests.reference import ball


@pytest.fixture(scope="module")
def weak() -> Design:
    return load_design("examples/weak.yaml")


@pytest.fixture(scope="module", params=["lp", "sdp-fast", "sdp"])
def cell(weak: Design, request: pytest.FixtureRequest) -> CellCertificate:
    """A proved cell from each programme (the linear one has no Gram part)."""
    got = prove_cell(weak, 5, CellShape(Q(40), Q(50), Q(4)), kinds=(request.param,))
    assert got is not None
    assert (len(got.gram[0]) == 0) == (request.param == "lp")
    return got


def test_combined_form_is_the_sum_of_the_cut_forms(weak: Design) -> None:
    """The prefix-sum form the checker uses equals the sum of the cut matrices, exactly."""
    r_lo, r_hi, width = Q(20), Q(25), Q(5, 2)
    mats, _, _ = cut_matrices(weak, 7, CellShape(r_lo, r_hi, width))
    rng = np.random.default_rng(1)
    lam = [Q(int(x), 97) for x in rng.integers(0, 50, len(mats))]
    n = len(mats[0])
    summed = [
        [sum((x * M[i][j] for x, M in zip(lam, mats, strict=True)), Q(0)) for j in range(n)]
        for i in range(n)
    ]
    assert combined_form(cut_weights(weak, 7, r_hi, width), lam) == summed


def _span(r_hi: Q, width: Q, b: int, c: int) -> tuple[float, float]:
    """The projected distances a pair in windows b < c can have (window 0: depth 0)."""
    lo_b, hi_b = (0.0, 0.0) if b == 0 else (float((b - 1) * width), float(b * width))
    lo_c, hi_c = float((c - 1) * width), float(min(c * width, 2 * r_hi))
    return max(lo_c - hi_b, 0.0), min(hi_c - lo_b, float(2 * r_hi))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["weak", "wiggly", "paper", "trapezoids"])
@pytest.mark.parametrize("dim", [2, 3])
def test_pair_bounds_are_below_every_pair_term(name: str, dim: int) -> None:
    """Robots placed at random within R of the centroid, the farthest at R along the first
    axis: every pair's cut term is at least the bound of its two windows."""
    design = load_design(f"examples/{name}.yaml")
    r_hi, width = Q(30), Q(3)
    C = pair_lower_bounds(design, r_hi, width)
    k_max = math.ceil(2 * r_hi / width)
    d = float(design.distance)
    rng = np.random.default_rng(0)
    seen = 0
    for radius in (30.0, 27.0, 20.0, 12.0):
        e = ball(rng, 600, dim, radius)
        e[0] = 0.0
        e[0, 0] = radius  # the farthest robot
        depth = radius - e[:, 0]
        window = np.minimum(depth // float(width) + 1, k_max).astype(int)
        window[0] = 0
        i, j = np.triu_indices(len(e), k=1)
        swap = window[i] > window[j]
        i, j = np.where(swap, j, i), np.where(swap, i, j)
        keep = window[i] < window[j]
        i, j = i[keep], j[keep]
        s = np.linalg.norm(e[i] - e[j], axis=1)
        terms = np.asarray(design.force(s - d), float) / s * (depth[j] - depth[i])
        bounds = np.array([float(C[(b, c)]) for b, c in zip(window[i], window[j], strict=True)])
        assert np.all(terms >= bounds - 1e-12)
        seen += len(terms)
    assert seen > 500_000


def _window_vector(e: np.ndarray, r_lo: Q, r_hi: Q, width: Q) -> tuple[np.ndarray, float]:
    radii = np.linalg.norm(e, axis=1)
    top = int(np.argmax(radii))
    R = float(radii[top])
    u = e[top] / R
    depth = R - e @ u
    k_max = math.ceil(2 * r_hi / width)
    v = np.zeros(k_max + 1)
    v[0] = 1.0
    for j, dj in enumerate(depth):
        if j != top:
            v[min(int(dj // float(width)) + 1, k_max)] += 1.0 / len(e)
    return v, R


@pytest.mark.slow
@pytest.mark.parametrize("dim", [1, 2])
def test_equilibria_satisfy_the_model(weak: Design, dim: int) -> None:
    """Every equilibrium found, placed in a cell around its radius, satisfies every cut."""
    res = find_equilibria(weak, robots=6, dim=dim, starts=4)
    assert res.status == "found"
    for eq in res.equilibria:
        p = np.array(eq.positions, float)
        e = p - p.mean(axis=0)
        R = float(np.linalg.norm(e, axis=1).max())
        r_lo, r_hi, width = (
            Q(R * 0.9).limit_denominator(1000),
            Q(R * 1.1).limit_denominator(1000),
            Q(3, 2),
        )
        mats, l_row, h_row = cut_matrices(weak, len(e), CellShape(r_lo, r_hi, width))
        v, _ = _window_vector(e, r_lo, r_hi, width)
        assert abs(np.dot(np.array(h_row, float), v)) < 1e-12
        assert np.dot(np.array(l_row, float), v) >= 0
        for M in mats:
            assert v @ np.array(M, float) @ v <= 1e-9


@pytest.mark.slow
def test_proved_cell_passes_and_excludes_no_equilibrium(
    weak: Design, cell: CellCertificate
) -> None:
    assert cell_failures(cell, weak, 5) == set()
    res = find_equilibria(weak, robots=5, dim=2, starts=4)
    assert all(not (40 <= eq.radius <= 50) for eq in res.equilibria)


def _gram_bumped(cell: CellCertificate) -> CellCertificate:
    """One more Gram column, 10 in the first row: W_00 drops by 100."""
    g = [(*r, Q(10) if i == 0 else Q(0)) for i, r in enumerate(cell.gram)]
    return dataclasses.replace(cell, gram=tuple(g))


FORGERIES = {
    "cell-shape": lambda c: dataclasses.replace(c, r_lo=c.r_hi + 1),
    "cell-size": lambda c: dataclasses.replace(c, lam=c.lam[:-1]),
    "lambda-sign": lambda c: dataclasses.replace(c, lam=(-c.lam[0] - 1, *c.lam[1:])),
    "tau-sign": lambda c: dataclasses.replace(c, tau=(Q(-1), *c.tau[1:])),
    "margin-sign": lambda c: dataclasses.replace(c, margin=Q(0)),
    "dominance": _gram_bumped,
}


@pytest.mark.parametrize("name", sorted(FORGERIES))
def test_checker_names_each_forged_cell(weak: Design, cell: CellCertificate, name: str) -> None:
    assert name in cell_failures(FORGERIES[name](cell), weak, 5)


def test_dominance_catches_a_margin_too_large(weak: Design, cell: CellCertificate) -> None:
    assert "dominance" in cell_failures(dataclasses.replace(cell, margin=Q(10**6)), weak, 5)


def test_dominance_catches_a_wider_cell(weak: Design, cell: CellCertificate) -> None:
    """The same numbers do not prove a cell reaching down to a smaller radius."""
    assert "dominance" in cell_failures(dataclasses.replace(cell, r_lo=Q(20)), weak, 5)


def _eventual(bound: Q, robots: int = 5) -> EventualCertificate:
    return EventualCertificate("proved", robots, bound, bound)


class _Start:
    status = "proved"
    robots = 5
    bound_exact = Q(50)


@pytest.mark.slow
def test_certificate_conditions(
    weak: Design, cell: CellCertificate, monkeypatch: pytest.MonkeyPatch
) -> None:
    import fuzzynsb.bounds.cutbalance as cb

    monkeypatch.setattr(cb, "check_eventual", lambda cert, force, start: True)
    ok = CutBalanceCertificate(5, "proved", Q(40), Q(50), (cell,))
    assert explain_cut_balance(ok, weak, _Start(), _eventual(Q(50))) == ()
    # the cells must reach the eventual bound, start at the stated bound, and be contiguous
    assert "start-eventual" in explain_cut_balance(ok, weak, _Start(), _eventual(Q(51)))
    assert "start-eventual" in explain_cut_balance(ok, weak, _Start(), _eventual(Q(50), 6))
    high = dataclasses.replace(ok, top=Q(51))
    assert "cell-cover" in explain_cut_balance(high, weak, _Start(), _eventual(Q(51)))
    low = dataclasses.replace(ok, bound=Q(39))
    assert "cell-cover" in explain_cut_balance(low, weak, _Start(), _eventual(Q(50)))
    upper = dataclasses.replace(cell, r_lo=Q(50), r_hi=Q(60))
    gap = dataclasses.replace(ok, cells=(cell, dataclasses.replace(upper, r_lo=Q(51))))
    assert "cell-cover" in explain_cut_balance(gap, weak, _Start(), _eventual(Q(50)))
    # and the eventual certificate itself must check
    monkeypatch.setattr(cb, "check_eventual", lambda cert, force, start: False)
    assert "start-eventual" in explain_cut_balance(ok, weak, _Start(), _eventual(Q(50)))
    assert explain_cut_balance(
        dataclasses.replace(ok, status="not-proved"), weak, _Start(), _eventual(Q(50))
    ) == ("status",)


@pytest.mark.parametrize("name", ["weak", "wiggly", "paper", "trapezoids"])
def test_line_pair_bounds_are_below_every_line_term(name: str) -> None:
    """On a line the pair term is F(delta - d): its bound against the float force."""
    design = load_design(f"examples/{name}.yaml")
    r_hi, width = Q(30), Q(3)
    C = pair_lower_bounds(design, r_hi, width, line=True)
    planar = pair_lower_bounds(design, r_hi, width)
    d = float(design.distance)
    rng = np.random.default_rng(2)
    for (b, c), bound in C.items():
        p, q = _span(r_hi, width, b, c)
        delta = np.concatenate([rng.uniform(max(p, 1e-9), q, 40), [max(p, 1e-9), q]])
        terms = np.asarray(design.force(delta - d), float)
        assert terms.min() >= float(bound) - 1e-12, (b, c)
        assert terms.min() <= float(bound) + 0.05, (b, c)  # and it is close to attained
        assert bound >= planar[(b, c)]  # never weaker than the projected bound


@pytest.mark.slow
def test_line_equilibria_satisfy_the_line_model(weak: Design) -> None:
    res = find_equilibria(weak, robots=6, dim=1, starts=4)
    assert res.status == "found"
    for eq in res.equilibria:
        e = np.array(eq.positions, float)
        e = e - e.mean(axis=0)
        R = float(np.abs(e).max())
        r_lo, r_hi, width = (
            Q(R * 0.9).limit_denominator(1000),
            Q(R * 1.1).limit_denominator(1000),
            Q(3, 2),
        )
        mats, _, _ = cut_matrices(weak, len(e), CellShape(r_lo, r_hi, width), line=True)
        v, _ = _window_vector(e, r_lo, r_hi, width)
        for M in mats:
            assert v @ np.array(M, float) @ v <= 1e-9


@pytest.mark.slow
def test_a_line_cell_holds_for_the_line_only() -> None:
    """The checker uses the model the certificate names: a line cell fails the planar check."""
    wiggly = load_design("examples/wiggly.yaml")
    cell = prove_cell(wiggly, 5, CellShape(Q(15), Q(16), Q(1)), line=True)
    assert cell is not None
    assert cell_failures(cell, wiggly, 5, line=True) == set()
    assert "dominance" in cell_failures(cell, wiggly, 5)
    assert prove_cell(wiggly, 5, CellShape(Q(15), Q(16), Q(1))) is None


def _brute_force(design: Design, robots: int, r_lo: Q, r_hi: Q, width: Q) -> list[tuple[int, ...]]:
    """Every count vector that satisfies the cell's model, from the cut matrices, exactly."""
    mats, l_row, h_row = cut_matrices(design, robots, CellShape(r_lo, r_hi, width))
    k_max = len(l_row) - 1
    found = []
    for combo in itertools.combinations_with_replacement(range(1, k_max + 1), robots - 1):
        counts = [1] + [0] * k_max
        for c in combo:
            counts[c] += 1
        v = [Q(1)] + [Q(x, robots) for x in counts[1:]]
        assert sum(a * b for a, b in zip(h_row, v, strict=True)) == 0
        if sum(a * b for a, b in zip(l_row, v, strict=True)) < 0:
            continue
        if all(
            sum(v[i] * M[i][j] * v[j] for i in range(k_max + 1) for j in range(k_max + 1)) <= 0
            for M in mats
        ):
            found.append(tuple(counts))
    return found


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "robots", "r_lo", "r_hi", "width", "verdict"),
    [
        ("weak", 4, Q(15), Q(16), Q(5, 2), "point"),
        ("weak", 4, Q(16), Q(17), Q(5, 2), "empty"),
        ("weak", 5, Q(16), Q(17), Q(3), "point"),
        ("wiggly", 4, Q(15), Q(16), Q(2), "point"),
        ("wiggly", 4, Q(16), Q(17), Q(2), "empty"),
        ("paper", 4, Q(12), Q(13), Q(2), "point"),
        ("paper", 4, Q(13), Q(14), Q(2), "empty"),
    ],
)
def test_enumeration_agrees_with_brute_force(
    name: str, robots: int, r_lo: Q, r_hi: Q, width: Q, verdict: str
) -> None:
    """The pruned search finds the model empty exactly when trying every vector does."""
    design = load_design(f"examples/{name}.yaml")
    every = _brute_force(design, robots, r_lo, r_hi, width)
    assert bool(every) == (verdict == "point")
    got = enumerate_cell(design, robots, CellShape(r_lo, r_hi, width), max_nodes=10**6)
    assert got.status == verdict
    assert got.point is None or got.point in every


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "robots", "dim"), [("weak", 5, 1), ("weak", 5, 2), ("wiggly", 4, 2)]
)
def test_no_cell_around_an_equilibrium_is_empty(name: str, robots: int, dim: int) -> None:
    """Soundness: the model of a cell around a real equilibrium's radius is never empty."""
    design = load_design(f"examples/{name}.yaml")
    res = find_equilibria(design, robots=robots, dim=dim, starts=4)
    assert res.status == "found"
    for eq in res.equilibria:
        r_lo, r_hi = (
            Q(eq.radius * 0.99).limit_denominator(100),
            Q(eq.radius * 1.01).limit_denominator(100),
        )
        for line in (False, True) if dim == 1 else (False,):
            got = enumerate_cell(
                design, robots, CellShape(r_lo, r_hi, Q(1)), line=line, max_nodes=10**6
            )
            assert got.status == "point", (eq.radius, line)


def test_enumerated_cells_are_checked(weak: Design) -> None:
    got = enumerate_cell(weak, 5, CellShape(Q(39, 2), Q(41, 2), Q(1)), max_nodes=10**6)
    assert got.status == "empty"
    cell = EnumeratedCell(Q(39, 2), Q(41, 2), Q(1), got.nodes)
    assert cell_failures(cell, weak, 5) == set()
    # too small a budget, a cell that holds an equilibrium (17.66), a malformed cell
    assert cell_failures(dataclasses.replace(cell, nodes=got.nodes // 2), weak, 5) == {
        "enumeration"
    }
    around = enumerate_cell(weak, 5, CellShape(Q(17), Q(18), Q(1)), max_nodes=10**6)
    assert around.status == "point"
    wide = EnumeratedCell(Q(17), Q(18), Q(1), 10**6)
    assert cell_failures(wide, weak, 5) == {"enumeration"}
    assert cell_failures(dataclasses.replace(cell, r_lo=Q(22)), weak, 5) == {"cell-shape"}


@pytest.mark.slow
def test_enumeration_extends_the_bound_for_small_swarms(weak: Design) -> None:
    """Below where the programmes stop, exhaustion proves more (weak, N = 3: the programmes
    stop at 17.19, the widest equilibrium is 9.76). The cells start from a stand-in bound."""
    ev = _eventual(Q(14), robots=3)
    assert certify_cut_balance(weak, ev, enumerate_nodes=0).status == "not-proved"
    got = certify_cut_balance(weak, ev)
    assert got.status == "proved" and got.bound is not None
    assert 9.76 < got.bound < 11
    assert all(isinstance(c, EnumeratedCell) for c in got.cells)
    assert all(not cell_failures(c, weak, 3) for c in got.cells)
    assert got.cells[-1].r_hi == Q(14)


def test_a_solver_that_gives_no_answer_leads_to_the_next(
    weak: Design, monkeypatch: pytest.MonkeyPatch
) -> None:
    """SCS failing (an error, an iteration limit) must not end the cell: Clarabel follows."""
    import fuzzynsb.bounds.cutbalance_search as search

    real = search._run
    monkeypatch.setattr(
        search, "_run", lambda prob, **opts: opts["solver"] != "SCS" and real(prob, **opts)
    )
    cell = prove_cell(weak, 5, CellShape(Q(40), Q(50), Q(4)), kinds=("sdp-fast", "sdp"))
    assert cell is not None and len(cell.gram[0]) > 0
    assert prove_cell(weak, 5, CellShape(Q(40), Q(50), Q(4)), kinds=("sdp-fast",)) is None


def test_enumeration_refuses_too_many_windows(weak: Design) -> None:
    with pytest.raises(ValueError, match="at most 400"):
        enumerate_cell(weak, 5, CellShape(Q(40), Q(50), Q(1, 5)), max_nodes=10)


@pytest.mark.slow
def test_narrower_windows_prove_lower_cells() -> None:
    """For a swarm a few ``d`` across the smallest window width binds (wiggly, N = 3: the
    programmes alone prove nothing below a stand-in bound of 8.2 with windows of ``d/10``, and
    go below 8 with ``d/20``), and every cell of the finer search passes the checker; the
    widest equilibrium found (7.27) stays below."""
    wiggly = load_design("examples/wiggly.yaml")
    ev = _eventual(Q(41, 5), robots=3)
    coarse = certify_cut_balance(wiggly, ev, enumerate_nodes=0, band_nodes=0)
    assert coarse.status == "not-proved"
    got = certify_cut_balance(wiggly, ev, min_width=0.05, enumerate_nodes=0, band_nodes=0)
    assert got.status == "proved" and got.bound is not None and got.bound < 8
    assert all(c.width == Q(1, 2) for c in got.cells)
    assert all(not cell_failures(c, wiggly, 3) for c in got.cells)
    widest = find_equilibria(wiggly, robots=3, dim=2, starts=4).worst_radius
    assert widest < got.bound


@pytest.mark.slow
def test_more_windows_prove_lower_cells() -> None:
    """For a swarm many window widths across the window count binds: with counts (8, 12) the
    programmes prove nothing below a stand-in bound of 20 (weak, N = 3); with
    ``max_windows=24`` the cells below try :math:`2R_b/24`-wide windows and prove a bound
    below 18, every cell passes the checker, and the widest equilibrium found stays below."""
    weak = load_design("examples/weak.yaml")
    ev = _eventual(Q(20), robots=3)
    opts = {"windows": (8, 12), "enumerate_nodes": 0, "band_nodes": 0}
    coarse = certify_cut_balance(weak, ev, max_windows=12, **opts)
    assert coarse.status == "not-proved"
    got = certify_cut_balance(weak, ev, max_windows=24, **opts)
    assert got.status == "proved" and got.bound is not None and got.bound < 18
    for c in got.cells:  # the width is 2 R_b / 24, rounded up to a short rational
        assert 2 * c.r_hi / 24 <= c.width <= 2 * c.r_hi / 24 * Q(1001, 1000)
        assert not cell_failures(c, weak, 3)
    widest = find_equilibria(weak, robots=3, dim=2, starts=4).worst_radius
    assert widest < got.bound


@pytest.mark.parametrize("count", [11, 401, 30.0, True, "90"])
def test_max_windows_is_validated(weak: Design, count: object) -> None:
    """An integer from the largest first count (here 12) to ``WINDOW_LIMIT``."""
    with pytest.raises(ValueError, match="max_windows"):
        certify_cut_balance(
            weak,
            _eventual(Q(14), robots=3),
            windows=(8, 12),
            max_windows=count,  # type: ignore[arg-type]
        )


@pytest.mark.parametrize("width", [0.01, 0.0, -1.0, 100.0, math.nan])
def test_window_width_is_validated(weak: Design, width: float) -> None:
    with pytest.raises(ValueError, match="min_width"):
        certify_cut_balance(weak, _eventual(Q(14), robots=3), min_width=width)


def test_the_force_is_validated_first() -> None:
    """The same F with negated numerators and denominators (negative denominators): both
    checkers name the force, before any pair bound is derived from it."""
    from fuzzynsb.bounds.cutbalance import (
        CutBalanceCertificate,
        EnumeratedCell,
        explain_cut_balance,
    )
    from fuzzynsb.bounds.farthest import certify_radius

    paper = load_design("examples/paper.yaml")
    assert paper.pieces is not None

    class Negated:
        distance_exact = paper.distance_exact
        pieces = tuple(
            dataclasses.replace(pc, p=-pc.p, q=-pc.q, r=-pc.r, s=-pc.s) for pc in paper.pieces
        )

    cell = EnumeratedCell(Q(20), Q(21), Q(1), 1000)
    cert = CutBalanceCertificate(3, "proved", Q(20), Q(21), (cell,))
    start = certify_radius(paper, robots=3)
    ev = EventualCertificate("proved", 3, start.bound_exact, Q(21))
    assert cell_failures(cell, Negated(), 3) == {"force"}
    assert explain_cut_balance(cert, Negated(), start, ev) == ("force",)
    assert "force" not in explain_cut_balance(cert, paper, start, ev)
