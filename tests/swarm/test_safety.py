"""The collision filter of fuzzynsb.swarm.safety against independent solvers, and the safe
distance and obstacle clearance of whole runs with every option on (random fields:
tests/swarm/test_options.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import linprog, nnls

from fuzzynsb.swarm.safety import collision_filter, least_distance
from fuzzynsb.swarm.scenario import load_scenario
from fuzzynsb.swarm.simulate import simulate
from tests.swarm.test_options import pair_gaps

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ALL = [
    "robots.safe_distance=2",
    "goal.task=centroid",
    "nsb.hysteresis=0.2",
    "nsb.escape=true",
    "time.adaptive=true",
]


def lattice(rng: np.random.Generator, robots: int, spacing: float, columns: int) -> np.ndarray:
    """Jittered lattice: neighbours at least ``spacing / 2`` apart (jitter below a quarter)."""
    cells = np.array([(i % columns, i // columns) for i in range(robots)], dtype=float)
    return spacing * cells + rng.uniform(0, spacing / 4, (robots, 2))


def constraints(p, obstacles, safe_obstacles, safe, alpha):
    """Every barrier inequality ``g . v >= h`` (all pairs, all obstacles), loop by loop."""
    n, dim = p.shape
    g, h = [], []
    for i in range(n):
        for j in range(i + 1, n):
            u = (p[i] - p[j]) / np.linalg.norm(p[i] - p[j])
            row = np.zeros(n * dim)
            row[i * dim : (i + 1) * dim] = u
            row[j * dim : (j + 1) * dim] = -u
            g.append(row)
            h.append(-alpha * (np.linalg.norm(p[i] - p[j]) - safe))
        for o, s in zip(obstacles, safe_obstacles, strict=True):
            r = (p[i] - o) / np.linalg.norm(p[i] - o)
            row = np.zeros(n * dim)
            row[i * dim : (i + 1) * dim] = r
            g.append(row)
            h.append(-alpha * (np.linalg.norm(p[i] - o) - s))
    return np.array(g), np.array(h)


def kkt_residual(g: np.ndarray, h: np.ndarray, x: np.ndarray, x0: np.ndarray) -> float:
    """How far ``x - x0`` is from a non-negative combination of the rows tight at ``x``.

    Zero (with ``g x >= h``) certifies that ``x`` is the projection of ``x0`` onto the set.
    """
    tight = g @ x - h <= 1e-7
    change = x - x0
    if not tight.any():
        return float(np.linalg.norm(change))
    return float(nnls(g[tight].T, change)[1]) / (1 + float(np.linalg.norm(change)))


def test_least_distance_against_linprog_and_kkt() -> None:
    rng = np.random.default_rng(3)
    outcomes = set()
    for _ in range(40):
        g = rng.normal(size=(6, 3))
        h = rng.normal(size=6) + 0.5  # 0 need not be feasible, nor any point
        x = least_distance(g, h)
        feasible = linprog(np.zeros(3), A_ub=-g, b_ub=-h, bounds=[(None, None)] * 3).status == 0
        outcomes.add(feasible)
        if not feasible:
            assert x is None
            continue
        assert x is not None
        assert np.all(g @ x >= h - 1e-9)
        assert kkt_residual(g, h, x, np.zeros(3)) <= 1e-7
    assert outcomes == {True, False}


def test_collision_filter_is_the_least_squares_projection() -> None:
    """KKT on every pair and obstacle (the filter leaves out the far ones): feasible, and the
    change is a non-negative combination of the rows of the bounds that hold with equality,
    which makes it the projection (a convex problem)."""
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(40):
        n = int(rng.integers(2, 9))
        p = lattice(rng, n, 2.6, 3)
        obs = rng.uniform(-4, 12, (2, 2))
        safe_o = np.array([1.0, 1.5])
        if (np.linalg.norm(p[:, None] - obs[None], axis=2) - safe_o).min() < 0:
            continue
        v = rng.normal(0, 15, (n, 2))
        alpha = 20.0
        got = collision_filter(
            p, v, rate=alpha, robot_safe_distance=2.0, obstacles=obs, safe_distances=safe_o
        )
        g, h = constraints(p, obs, safe_o, 2.0, alpha)
        x = got.reshape(-1)
        assert np.all(g @ x >= h - 1e-9)
        assert kkt_residual(g, h, x, v.reshape(-1)) <= 1e-7
        checked += int(np.any(x != v.reshape(-1)))
    assert checked >= 10


@given(robots=st.integers(2, 25), seed=st.integers(0, 10_000), dt=st.floats(0.01, 0.2))
def test_one_filtered_step_keeps_every_distance(robots: int, seed: int, dt: float) -> None:
    """One Euler step of length dt with the rate 1 / dt, distances measured after it."""
    rng = np.random.default_rng(seed)
    p = lattice(rng, robots, 2.8, 5)
    obs = rng.uniform(-5, 15, (4, 2))
    safe_o = rng.uniform(0.5, 2.0, 4)
    keep = (np.linalg.norm(p[:, None] - obs[None], axis=2) - safe_o).min(axis=1) >= 0
    p = p[keep]
    v = rng.normal(0, 40, p.shape)
    w = collision_filter(
        p, v, rate=1 / dt, robot_safe_distance=2.0, obstacles=obs, safe_distances=safe_o
    )
    q = p + w * dt
    if len(q) > 1:
        assert pair_gaps(q[None])[0] >= 2.0 - 1e-9
    assert (np.linalg.norm(q[:, None] - obs[None], axis=2) - safe_o).min() >= -1e-9


@pytest.mark.slow
@pytest.mark.parametrize("robots", [40])
def test_all_options_on_the_obstacle_field(robots: int) -> None:
    over = [f"robots.count={robots}", "time.steps=3600", "time.save_every=1", *ALL]
    run = simulate(load_scenario(EXAMPLES / "obstacles.yaml", overrides=over))
    first = pair_gaps(run.frames[:1])[0]
    assert first > 2  # the seed's start keeps the safe distance
    assert pair_gaps(run.frames).min() >= 2 - 1e-9
    assert run.min_clearance.min() >= -1e-9
    assert run.metrics()["arrival_time"] is not None


def test_a_push_out_does_not_push_into_an_obstacle() -> None:
    """Standing robots 1.9 apart (inside r_s = 2) next to an obstacle 0.01 away: the push-out
    is faster than any nominal speed, so the obstacle must be taken in afterwards."""
    p = np.array([[0.0, 0.0], [1.9, 0.0]])
    obs, safe_o = np.array([[3.91, 0.0]]), np.array([2.0])  # robot 1's clearance is 0.01
    dt = 0.05
    w = collision_filter(
        p,
        np.zeros_like(p),
        rate=1 / dt,
        robot_safe_distance=2.0,
        obstacles=obs,
        safe_distances=safe_o,
    )
    q = p + w * dt
    assert np.linalg.norm(q[1] - obs[0]) - 2.0 >= -1e-12  # not pushed in
    assert np.linalg.norm(q[0] - q[1]) >= 2.0 - 1e-12  # robot 0 moves for both
