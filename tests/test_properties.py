"""Property-based suite (hypothesis) over built-valid random designs (fuzzynsb.strategies).

Profiles ``ci`` (default, derandomised, bounded) and ``thorough`` come from tests/conftest.py;
the slow simulation properties lower their example counts with ``@settings``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import event, given, settings
from hypothesis import strategies as st

from fuzzynsb.certify import certify_radius
from fuzzynsb.falsify import falsify_paper, simulation_dt
from fuzzynsb.fis import load_design
from fuzzynsb.strategies import designs
from fuzzynsb.swarm import aggregate, aggregation_velocity
from fuzzynsb.symbolic import vdot_sum_sq_bound

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

robots_st = st.integers(2, 40)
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


@settings(max_examples=8)
@given(design=designs(), robots=robots_st, dim=dims_st, seed=seeds_st)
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
        # an equilibrium cannot have R >= R*: there every farthest robot moves inward
        assert r_end <= r_star * (1 + 1e-6)
    else:
        event("not converged")
        # R(t) <= max(R(0), R*) along the flow, up to one Euler step of travel
        assert r_end <= max(r0, r_star) + dt * robots * 2 * max(map(abs, design.centers))


@settings(max_examples=15)
@given(design=designs(), robots=robots_st, dim=dims_st, seed=seeds_st)
def test_farthest_robot_moves_inward(design: Any, robots: int, dim: int, seed: int) -> None:
    cert = certify_radius(design, robots=robots, dim=dim)
    if cert.status != "proved" or cert.bound is None:
        event("not proved")
        return
    rng = np.random.default_rng(seed)
    speed = float(cert.inward_speed) if cert.inward_speed is not None else 0.0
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
        e = _offsets(p)
        scale = float(cert.bound) * rng.uniform(1.0001, 4.0) / _radius(p)
        e = e * scale
        v = aggregation_velocity(e, design.force, design.distance)
        r = np.sqrt(np.sum(e * e, axis=1))
        far = np.flatnonzero(r >= r.max() * (1 - 1e-12))
        for i in far:
            radial = float(np.dot(e[i] / r[i], v[i]))
            assert radial < 0
            assert radial <= -speed * (1 - 1e-9) + 1e-9


@settings(max_examples=15)
@given(design=designs(), robots=st.integers(3, 30), seed=seeds_st)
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


@settings(max_examples=15)
@given(design=designs(), robots=robots_st, dim=dims_st, seed=seeds_st)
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
    res = falsify_paper(design, 30, 2, budget=2.0, seed=0)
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
