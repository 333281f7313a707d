"""The cut-balance bound over equilibria: its model is a relaxation, its checker is strict.

Independent references: the design's own float force (not the exact pieces) for the pair
bounds, equilibria found by least squares (:func:`fuzzynsb.theory.equilibria.find_equilibria`)
for the model, and forged certificates, one per condition, for the checker.
"""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction as Q

import numpy as np
import pytest

from fuzzynsb.bounds.cutbalance import (
    CellCertificate,
    CutBalanceCertificate,
    cell_failures,
    cut_matrices,
    explain_cut_balance,
    pair_lower_bounds,
)
from fuzzynsb.bounds.cutbalance_search import prove_cell
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.theory.equilibria import find_equilibria


@pytest.fixture(scope="module")
def weak() -> Design:
    return load_design("examples/weak.yaml")


@pytest.fixture(scope="module")
def cell(weak: Design) -> CellCertificate:
    got = prove_cell(weak, 5, Q(40), Q(50), Q(4))
    assert got is not None
    return got


@pytest.mark.parametrize("name", ["weak", "wiggly", "paper", "trapezoids"])
def test_pair_bounds_are_below_every_pair_term(name: str) -> None:
    design = load_design(f"examples/{name}.yaml")
    r_hi, width = Q(30), Q(3)
    C = pair_lower_bounds(design, r_hi, width)
    k_max = math.ceil(2 * r_hi / width)
    lo = [0.0] + [float((c - 1) * width) for c in range(1, k_max + 1)]
    hi = [0.0] + [float(min(c * width, 2 * r_hi)) for c in range(1, k_max + 1)]
    d = float(design.distance)
    rng = np.random.default_rng(0)
    for (b, c), bound in C.items():
        p, q = max(lo[c] - hi[b], 0.0), min(hi[c] - lo[b], float(2 * r_hi))
        delta = rng.uniform(max(p, 1e-9), q, 40)
        s = delta + rng.uniform(0, 1, 40) * (float(2 * r_hi) - delta)
        terms = np.asarray(design.force(s - d), float) / s * delta
        assert terms.min() >= float(bound) - 1e-12, (b, c)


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
        mats, l_row, h_row = cut_matrices(weak, len(e), r_lo, r_hi, width)
        v, _ = _window_vector(e, r_lo, r_hi, width)
        assert abs(np.dot(np.array(h_row, float), v)) < 1e-12
        assert np.dot(np.array(l_row, float), v) >= 0
        for M in mats:
            assert v @ np.array(M, float) @ v <= 1e-9


def test_proved_cell_passes_and_excludes_no_equilibrium(
    weak: Design, cell: CellCertificate
) -> None:
    assert cell_failures(cell, weak, 5) == set()
    res = find_equilibria(weak, robots=5, dim=2, starts=4)
    assert all(not (40 <= eq.radius <= 50) for eq in res.equilibria)


def _gram_bumped(cell: CellCertificate) -> CellCertificate:
    g = [list(r) for r in cell.gram]
    g[0][0] += 10
    return dataclasses.replace(cell, gram=tuple(tuple(r) for r in g))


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
