"""Property-based suite (hypothesis) over built-valid random designs (fuzzynsb.fuzzy.strategies).

Profiles ``ci`` (default, derandomised, bounded) and ``thorough`` come from tests/conftest.py;
the slow simulation property lowers its count with ``@settings(max_examples=_n(k))``: ``k``
under ``ci`` (25 examples), proportionally more under ``thorough`` (1000: 40 k), never above
the profile's own count; the other properties use the profile's count.

Independent references: the farthest-robot velocities are computed with a numpy eq. (8)
written here and the force by eq. (3) (centre-average) from the sets' parameters, with
membership formulas written here. The designs are of every kind the strategies build
(``DESIGN_KINDS``: monotone partitions of unity, non-monotone centres, and overlapping
trapezoids, where F is linear-fractional).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import event, example, given, settings
from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument

from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.vbound import vdot_sum_sq_bound
from fuzzynsb.fuzzy.design import build_design, load_design
from fuzzynsb.fuzzy.rules import partition_spec
from fuzzynsb.fuzzy.strategies import DESIGN_KINDS, designs
from fuzzynsb.swarm.dynamics import aggregate, aggregation_velocity
from fuzzynsb.theory.counts import Counts
from fuzzynsb.theory.falsify import falsify_paper
from fuzzynsb.theory.results import SearchBudget
from fuzzynsb.theory.simulation import simulation_dt

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

robots_st = st.integers(2, 40)


def _n(ci_examples: int) -> int:
    """Examples for a slow property: ``ci_examples`` under ``ci``, scaled with the profile."""
    try:
        base = settings.default.max_examples  # type: ignore[union-attr]
    except (AttributeError, InvalidArgument):  # pragma: no cover - no profile loaded
        base = 25
    return max(1, min(base, ci_examples * base // 25))


def _membership_ref(params: tuple[float, ...], x: np.ndarray) -> np.ndarray:
    """trimf (a, b, c) / trapmf (a, b, c, d) by their textbook formula; shoulders allowed."""
    a, b, c, d = (params[0], params[1], params[1], params[2]) if len(params) == 3 else params
    with np.errstate(divide="ignore", invalid="ignore"):
        left = np.where(x >= b, 1.0, np.where(b > a, (x - a) / (b - a), 0.0))
        right = np.where(x <= c, 1.0, np.where(d > c, (d - x) / (d - c), 0.0))
    return np.clip(np.minimum(left, right), 0.0, 1.0)


def _force_ref(design: Any, u: np.ndarray) -> np.ndarray:
    """Eq. (3), centre-average: F = sum mu_k a_k / sum mu_k, constant outside the universe.

    Written from the sets' parameters alone (not from ``design.pieces``); for a partition of
    unity it is the interpolation through (u_k, a_k)."""
    lo, hi = design.universe
    x = np.clip(np.asarray(u, dtype=float), lo, hi)
    mus = [_membership_ref(t.params, x) for t in design.spec.input.terms]
    num = sum(m * a for m, a in zip(mus, design.centers, strict=True))
    return np.asarray(num / sum(mus), dtype=float)


def _velocity_ref(design: Any, p: np.ndarray) -> np.ndarray:
    """Eq. (8), written independently of fuzzynsb.swarm.dynamics: v_i = sum_j g(s_ij) (p_j - p_i)."""
    diff = p[None, :, :] - p[:, None, :]
    s = np.linalg.norm(diff, axis=2)
    np.fill_diagonal(s, 1.0)
    w = _force_ref(design, s - design.distance) / s
    np.fill_diagonal(w, 0.0)
    return np.einsum("ij,ijk->ik", w, diff)


def _two_clusters(robots: int, dim: int, k: int, eps: float) -> np.ndarray:
    """Robot 0 at radius 1 with k - 1 robots just inside it on its ray, the rest in a tiny
    cluster on the far side, centroid at the origin (extremal for the farthest-robot bound)."""
    p = np.zeros((robots, dim))
    p[:k, 0] = 1.0 - eps * np.arange(k)
    spread = eps * np.linspace(-1.0, 1.0, robots - k)
    p[k:, dim - 1] = spread  # along the ray itself in dimension 1
    p[k:, 0] += -p[:k, 0].sum() / (robots - k) - (spread.mean() if dim == 1 else 0.0)
    return p


dims_st = st.integers(1, 3)
seeds_st = st.integers(0, 2**31 - 1)


def _offsets(p: np.ndarray) -> np.ndarray:
    return p - p.mean(axis=0)


def _radius(p: np.ndarray) -> float:
    e = _offsets(p)
    return float(np.sqrt(np.max(np.sum(e * e, axis=1))))


def _v(p: np.ndarray) -> float:
    e = _offsets(p)
    return 0.5 * float(np.sum(e * e))


def _vdot_closed(p: np.ndarray, design: Any) -> float:
    """-1/2 sum_i sum_{j != i} F(s_ij - d) s_ij by an explicit double loop."""
    total = 0.0
    for i in range(len(p)):
        for j in range(len(p)):
            if i != j:
                s = float(np.linalg.norm(p[j] - p[i]))
                total += float(design.force(np.array(s - design.distance))) * s
    return -0.5 * total


# found by the thorough profile: N = 2 converges to the equilibrium s = d, i.e. R = R* = d/2
_N2_AT_RSTAR = build_design(
    partition_spec(
        ["-1", "-1/2", "0", "1/2", "3/4"], ["-1/4", "-1/8", "0", "1/24", "1/4"], distance=1
    )
)


@pytest.mark.slow
@settings(max_examples=_n(8))
@given(design=designs(kinds=DESIGN_KINDS), robots=robots_st, dim=dims_st, seed=seeds_st)
@example(design=_N2_AT_RSTAR, robots=2, dim=2, seed=0)
def test_simulated_radius_within_certified(design: Any, robots: int, dim: int, seed: int) -> None:
    cert = certify_radius(design, robots=robots, dim=dim)
    if cert.status != "proved" or cert.bound is None:
        event("not proved")
        return
    r_star = float(cert.bound)
    rng = np.random.default_rng(seed)
    p0 = rng.uniform(-1.0, 1.0, size=(robots, dim)) * rng.uniform(0.2, 3.0) * r_star
    r0 = _radius(p0)
    dt = simulation_dt(design, robots)
    run = aggregate(p0, design.force, design.distance, dt=dt, max_steps=20000, tol=1e-7)
    r_end = _radius(run.positions)
    if run.converged:
        event("converged")
        # an equilibrium cannot have R >= R*: there every farthest robot moves inward. A
        # converged run is only within tol of an equilibrium, which may sit exactly at R*
        # (N = 2: R* = d/2); a final state a hair above R* must then be moving inward.
        if r_end > r_star * (1 + 1e-9):
            assert r_end - r_star <= 1e-3 * design.distance
            e = _offsets(run.positions)
            v = _velocity_ref(design, e)
            r = np.sqrt(np.sum(e * e, axis=1))
            far = np.flatnonzero(r >= r.max() * (1 - 1e-12))
            assert all(float(np.dot(e[i], v[i])) < 0 for i in far)
    else:
        event("not converged")
        # R(t) <= max(R(0), R*) along the flow, up to one Euler step of travel
        assert r_end <= max(r0, r_star) + dt * robots * 2 * max(map(abs, design.centers))


@pytest.mark.slow
@settings(max_examples=_n(6))
@given(
    design=designs(kinds=DESIGN_KINDS),
    robots=st.integers(3, 10),
    dim=dims_st,
    seed=seeds_st,
    start=st.sampled_from(["random", "line", "two-cluster"]),
)
def test_converged_radius_within_eventual(
    design: Any, robots: int, dim: int, seed: int, start: str
) -> None:
    """Converged swarms from random, line and two-cluster starts end inside the certified
    eventual radius (an equilibrium is where solutions end up)."""
    from fuzzynsb.bounds.check import check_certificate
    from fuzzynsb.bounds.eventual import check_eventual
    from fuzzynsb.bounds.eventual_search import certify_eventual

    cert = certify_radius(design, robots=robots, dim=dim)
    if cert.status != "proved" or not check_certificate(cert, design):
        event("R* not proved")
        return
    ev = certify_eventual(design, cert)
    if ev.status != "proved" or ev.bound is None:
        event("eventual not proved")
        return
    assert check_eventual(ev, design, cert)
    assert cert.bound_exact is not None and ev.bound <= cert.bound_exact
    rng = np.random.default_rng(seed)
    r_star = float(cert.bound_exact or 1)
    p0 = np.zeros((robots, dim))
    if start == "random":
        p0 = rng.uniform(-1.0, 1.0, size=(robots, dim)) * r_star
    elif start == "line":
        p0[:, 0] = np.linspace(-r_star, r_star, robots)
    else:
        half = robots // 2
        p0[:half, 0] = -r_star / 2 + rng.normal(0, 0.01 * r_star, half)
        p0[half:, 0] = r_star / 2 + rng.normal(0, 0.01 * r_star, robots - half)
    dt = simulation_dt(design, robots)
    run = aggregate(p0, design.force, design.distance, dt=dt, max_steps=20000, tol=1e-7)
    if not run.converged:
        event("not converged")
        return
    event("converged")
    assert _radius(run.positions) <= float(ev.bound) + 1e-3 * float(design.distance)


@pytest.mark.slow
@given(design=designs(kinds=DESIGN_KINDS), robots=robots_st, dim=dims_st, seed=seeds_st)
def test_farthest_robot_moves_inward(design: Any, robots: int, dim: int, seed: int) -> None:
    cert = certify_radius(design, robots=robots, dim=dim)
    if cert.status != "proved" or cert.bound is None:
        event("not proved")
        return
    rng = np.random.default_rng(seed)
    speed = float(cert.inward_speed) if cert.inward_speed is not None else 0.0
    shapes: list[tuple[np.ndarray, float]] = []
    for k in range(6):
        if k % 3 == 2 and dim >= 2:  # a regular polygon: every robot is a farthest robot
            th = 2 * math.pi * np.arange(robots) / robots
            p = np.zeros((robots, dim))
            p[:, 0], p[:, 1] = np.cos(th), np.sin(th)
        elif k % 3 == 1:  # a tight cluster plus one far robot
            p = rng.normal(scale=0.01, size=(robots, dim))
            p[0] += 1.0
        else:
            p = rng.normal(size=(robots, dim))
        shapes.append((p, float(rng.uniform(1.0001, 4.0))))
    # the extremal two-cluster family, just above R* (where the bound is tight)
    for k in sorted({1, max(1, robots // 2), robots - 1}):
        for eps in (1e-4, 1e-2):
            shapes.append((_two_clusters(robots, dim, k, eps), 1.0 + 1e-6))
    checked = 0
    for p, factor in shapes:
        e = _offsets(p)
        e = e * (float(cert.bound) * factor / _radius(p))
        v = _velocity_ref(design, e)
        r = np.sqrt(np.sum(e * e, axis=1))
        far = np.flatnonzero(r >= r.max() * (1 - 1e-12))
        for i in far:
            radial = float(np.dot(e[i] / r[i], v[i]))
            assert radial < 0
            assert radial <= -speed * (1 - 1e-9) + 1e-9
            checked += 1
    assert checked >= len(shapes)


@given(design=designs(kinds=DESIGN_KINDS), robots=st.integers(3, 30), seed=seeds_st)
def test_vdot_negative_where_v_statement_says(design: Any, robots: int, seed: int) -> None:
    b = vdot_sum_sq_bound(design, robots)
    if b.status != "proved" or b.bound_sum_sq is None:
        event("V statement not proved")
        return
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(robots, 2))
    p[: robots // 2] *= 0.01  # half the swarm in a tight (repulsive) cluster
    e = _offsets(p)
    e *= math.sqrt(float(b.bound_sum_sq) * rng.uniform(1.0001, 2.0) / float(np.sum(e * e)))
    assert _vdot_closed(e, design) < 0


@pytest.mark.slow
@given(design=designs(kinds=DESIGN_KINDS), robots=robots_st, dim=dims_st, seed=seeds_st)
def test_vdot_identity_vs_finite_difference(design: Any, robots: int, dim: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    d = design.distance
    p0 = rng.uniform(0, 2 * d * robots ** (1 / dim), size=(robots, dim))
    run = aggregate(p0, design.force, d, dt=simulation_dt(design, robots), max_steps=25, tol=0.0)
    p = run.positions
    v = aggregation_velocity(p, design.force, d)
    h = 1e-5 * d / max(float(np.max(np.abs(v))), 1e-12)
    fd = (_v(p + h * v) - _v(p - h * v)) / (2 * h)
    closed = _vdot_closed(p, design)
    scale = max(abs(closed), float(np.sum(np.abs(v) ** 2)), 1e-9)
    assert abs(fd - closed) <= 1e-5 * scale


def test_paper_sigma_falsified_at_30() -> None:
    """Regression test of the erratum: the engine itself finds the counterexample."""
    design = load_design(EXAMPLES / "paper.yaml")
    res = falsify_paper(design, 30, 2, budget=SearchBudget(Counts(100, 6, 1000, 1), seed=0))
    sigma = math.sqrt(1.0 * 10.0**2 / (2 * 30 * 0.02))
    for name in ("sum_sq", "max_radius", "diameter"):
        cx = res.readings[name].counterexample
        assert res.readings[name].status == "falsified"
        pts = np.array(cx.final_positions if cx.final_positions is not None else cx.positions)
        if name == "max_radius":
            assert _radius(pts) > sigma
        elif name == "diameter":
            diam = max(float(np.linalg.norm(a - b)) for a in pts for b in pts)
            assert diam > sigma
        else:
            assert 2 * _v(pts) > sigma**2
