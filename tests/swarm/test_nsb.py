"""Tests of fuzzynsb.swarm.nsb against a per-robot reference built on numpy.linalg.pinv."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fuzzynsb.errors import InputError
from fuzzynsb.swarm.nsb import (
    DEFAULT_RCOND,
    NULL_RCOND,
    nsb_velocity,
    obstacle_rows,
    pinv_and_null_projector,
)

U = [-10.0, -6.0, -3.0, 0.0, 10.0, 25.0, 50.0]
A = [-1.0, -0.6, -0.3, 0.0, 0.2, 0.5, 1.0]
D = 10.0


def force(u: np.ndarray) -> np.ndarray:
    return np.interp(u, U, A)


def zero_force(u: np.ndarray) -> np.ndarray:
    return np.zeros_like(u)


def reference_nsb(p, obstacles, safe, goal, tol, k_vo, k_vg, rcond=DEFAULT_RCOND):
    """Robot by robot: stack the active rows, numpy's pinv, the paper's formula (``docs/nsb.rst``)."""
    n_rob, dim = p.shape
    eye = np.eye(dim)
    out = np.zeros_like(p)
    for i in range(n_rob):
        vs = np.zeros(dim)
        for j in range(n_rob):
            if j != i:
                diff = p[j] - p[i]
                s = np.linalg.norm(diff)
                vs += np.interp(s - D, U, A) * diff / s
        rows, errs = [], []
        for o, sd in zip(obstacles, safe, strict=True):
            dist = np.linalg.norm(p[i] - o)
            if dist < sd:
                rows.append((p[i] - o) / dist)
                errs.append(dist - sd)
        vg = np.zeros(dim)
        grow = None
        if goal is not None and np.linalg.norm(goal - p[i]) > tol:
            grow = (goal - p[i]) / np.linalg.norm(goal - p[i])
            vg = k_vg * (goal - p[i])
        if rows:
            jo = np.array(rows)
            jop = np.linalg.pinv(jo, rcond=rcond)
            vo = k_vo * jop @ np.array(errs)
            no = eye - jop @ jo
        else:
            vo = np.zeros(dim)
            no = eye
        og = rows + ([grow] if grow is not None else [])
        if og:
            jog = np.array(og)
            nog = eye - np.linalg.pinv(jog, rcond=NULL_RCOND) @ jog
        else:
            nog = eye
        out[i] = vo + no @ vg + nog @ vs
    return out


def test_pinv_matches_numpy_on_varied_stacks() -> None:
    rng = np.random.default_rng(0)
    mats = [
        np.zeros((3, 2)),  # no active rows
        np.array([[0.6, 0.8], [0.0, 0.0]]),  # one row
        np.array([[1.0, 0.0], [0.0, 1.0]]),  # two independent
        np.array([[1.0, 0.0], [1.0, 0.0]]),  # parallel
        np.array([[1.0, 0.0], [-1.0, 0.0]]),  # anti-parallel
        rng.normal(size=(2, 2)),
    ]
    mats += [rng.normal(size=(4, 2)), rng.normal(size=(5, 3)), rng.normal(size=(1, 3))]
    for j in mats:
        pinv, nul = pinv_and_null_projector(j[None])
        np.testing.assert_allclose(pinv[0], np.linalg.pinv(j, rcond=DEFAULT_RCOND), atol=1e-12)
        np.testing.assert_allclose(nul[0], np.eye(j.shape[1]) - np.linalg.pinv(j) @ j, atol=1e-12)


@given(
    arrays(
        np.float64,
        st.tuples(st.integers(1, 6), st.integers(1, 3)),
        elements=st.floats(-5, 5, allow_nan=False),
    )
)
def test_pinv_penrose_conditions(j: np.ndarray) -> None:
    pinv, nul = pinv_and_null_projector(j[None])
    x = pinv[0]
    s = np.linalg.svd(j, compute_uv=False)
    if s.size and s.max() > 0 and s[s > 0].min() <= 2 * DEFAULT_RCOND * s.max():
        return  # truncation on purpose: the Penrose identities hold for the truncated J only
    scale = 1.0 + float(np.abs(j).max()) * (1.0 + float(np.abs(x).max()))
    np.testing.assert_allclose(j @ x @ j, j, atol=1e-9 * scale**2)
    np.testing.assert_allclose(x @ j @ x, x, atol=1e-9 * scale**2)
    np.testing.assert_allclose((j @ x).T, j @ x, atol=1e-9 * scale**2)
    np.testing.assert_allclose((x @ j).T, x @ j, atol=1e-9 * scale**2)
    np.testing.assert_allclose(nul[0] @ nul[0], nul[0], atol=1e-9 * scale**2)


def one_robot(p, obstacles, safe, goal=None, tol=0.0, k_vo=-1.0, k_vg=0.1, f=zero_force):
    return nsb_velocity(
        np.array([p], dtype=float),
        f,
        D,
        obstacles=np.array(obstacles, dtype=float).reshape(-1, len(p)),
        safe_distances=np.array(safe, dtype=float),
        goal=None if goal is None else np.array(goal),
        goal_tolerance=tol,
        k_vo=k_vo,
        k_vg=k_vg,
    )


def test_zero_active_obstacles() -> None:
    r = one_robot([0.0, 0.0], [[100.0, 0.0]], [10.0], goal=[0.0, 30.0])
    assert not r.obstacle_active.any()
    np.testing.assert_allclose(r.velocity, [[0.0, 3.0]])  # k_vg (p_g - p)


def test_one_active_obstacle_pushes_out_and_blocks_inward_goal() -> None:
    # robot 4 units right of the obstacle (safe 10): error -6, negative gain pushes +x
    r = one_robot([4.0, 0.0], [[0.0, 0.0]], [10.0], goal=[-50.0, 20.0], k_vo=-0.5)
    assert r.obstacle_active.tolist() == [[True]]
    np.testing.assert_allclose(r.v_o, [[3.0, 0.0]])
    # N_o removes the goal's radial (x) part; the swarm is off (2-D, obstacle + goal)
    np.testing.assert_allclose(r.velocity, [[3.0, 0.1 * 20.0]])


def test_negative_gain_increases_distance() -> None:
    rng = np.random.default_rng(4)
    for _ in range(20):
        p = rng.uniform(-5, 5, 2)
        r = one_robot(list(p), [[0.0, 0.0]], [8.0], goal=[30.0, -30.0], k_vo=-1.0, k_vg=0.2)
        moved = p + 1e-4 * r.velocity[0]
        assert np.linalg.norm(moved) > np.linalg.norm(p)
    # the paper's printed (p_o - p_i) convention would pull in: check positive gain does
    r = one_robot([3.0, 0.0], [[0.0, 0.0]], [8.0], k_vo=+1.0)
    assert r.velocity[0, 0] < 0


def test_two_active_obstacles_2d_exact_inverse() -> None:
    obs = [[0.0, -6.0], [6.0, 0.0]]
    r = one_robot([0.0, 0.0], obs, [10.0, 8.0], goal=[-40.0, 40.0], k_vo=-1.0)
    # J = [[0, 1], [-1, 0]], errors (-4, -2): J v = k * err exactly; N_o = 0 so goal is off
    jac = np.array([[0.0, 1.0], [-1.0, 0.0]])
    np.testing.assert_allclose(jac @ r.velocity[0], [4.0, 2.0])
    np.testing.assert_allclose(r.velocity, [[-2.0, 4.0]])
    assert r.status == "swarm-off"


def test_parallel_rows_average() -> None:
    # both obstacles straight left of the robot: identical rows (+x), errors -3 and -5
    r = one_robot([0.0, 0.0], [[-7.0, 0.0], [-5.0, 0.0]], [10.0, 10.0], k_vo=-1.0)
    np.testing.assert_allclose(r.v_o, [[4.0, 0.0]])
    # anti-parallel rows: obstacles on both sides, errors -3 (left) and -5 (right)
    r = one_robot([0.0, 0.0], [[-7.0, 0.0], [5.0, 0.0]], [10.0, 10.0], k_vo=-1.0)
    np.testing.assert_allclose(r.v_o, [[-1.0, 0.0]])
    assert np.all(np.isfinite(r.velocity))


def test_more_active_obstacles_than_dimensions_least_squares() -> None:
    obs = [[3.0, 0.0], [0.0, 4.0], [-2.0, -2.0]]
    safe = [10.0, 9.0, 6.0]
    p = np.array([0.5, 0.2])
    r = one_robot(list(p), obs, safe, k_vo=-2.0)
    rows = np.array([(p - o) / np.linalg.norm(p - o) for o in np.array(obs)])
    errs = np.array([np.linalg.norm(p - o) - s for o, s in zip(np.array(obs), safe, strict=True)])
    lsq = np.linalg.lstsq(rows, errs, rcond=None)[0]
    np.testing.assert_allclose(r.v_o[0], -2.0 * lsq, atol=1e-12)


def test_one_dimension_and_three_dimensions() -> None:
    r = nsb_velocity(
        np.array([[2.0]]),
        zero_force,
        D,
        obstacles=np.array([[0.0]]),
        safe_distances=np.array([5.0]),
        goal=np.array([-20.0]),
        k_vo=-1.0,
        k_vg=1.0,
    )
    np.testing.assert_allclose(r.velocity, [[3.0]])  # obstacle wins, goal projected away
    r = one_robot([1.0, 2.0, 2.0], [[0.0, 0.0, 0.0]], [6.0], goal=[0.0, 0.0, -30.0])
    np.testing.assert_allclose(r.v_o, [[1.0, 2.0, 2.0]])  # error -3 along (1,2,2)/3


def test_robot_on_obstacle_centre_is_finite() -> None:
    r = one_robot([0.0, 0.0], [[0.0, 0.0]], [5.0])
    np.testing.assert_allclose(r.v_o, [[5.0, 0.0]])
    rows, errs, _active = obstacle_rows(np.zeros((1, 2)), np.zeros((1, 2)), np.array([5.0]))
    assert rows.tolist() == [[[1.0, 0.0]]] and errs.tolist() == [[-5.0]]


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_swarm_against_reference(dim: int) -> None:
    rng = np.random.default_rng(10 + dim)
    p = rng.uniform(0, 40, (25, dim))
    obstacles = rng.uniform(0, 40, (6, dim))
    safe = rng.uniform(4, 12, 6)
    goal = rng.uniform(0, 40, dim)
    r = nsb_velocity(
        p,
        force,
        D,
        obstacles=obstacles,
        safe_distances=safe,
        goal=goal,
        goal_tolerance=5.0,
        k_vo=-1.3,
        k_vg=0.07,
        chunk=4,
    )
    ref = reference_nsb(p, obstacles, safe, goal, 5.0, -1.3, 0.07)
    assert r.obstacle_active.any()
    np.testing.assert_allclose(r.velocity, ref, atol=1e-10)


def test_no_tasks_is_pure_aggregation() -> None:
    rng = np.random.default_rng(3)
    p = rng.uniform(0, 40, (10, 2))
    r = nsb_velocity(p, force, D)
    np.testing.assert_allclose(r.velocity, reference_nsb(p, [], [], None, 0.0, -1.0, 0.0))
    np.testing.assert_array_equal(r.velocity, r.v_s)
    assert r.min_pair_distance == pytest.approx(
        min(math.dist(a, b) for i, a in enumerate(p) for b in p[i + 1 :])
    )


def test_goal_off_within_tolerance() -> None:
    r = one_robot([1.0, 1.0], [], [], goal=[0.0, 0.0], tol=2.0)
    assert not r.goal_active[0]
    np.testing.assert_array_equal(r.velocity, 0.0)


def test_errors() -> None:
    with pytest.raises(InputError):
        nsb_velocity(np.zeros(2), force, D)
    with pytest.raises(InputError):
        nsb_velocity(np.zeros((1, 2)), force, D, obstacles=np.zeros((1, 2)))
    with pytest.raises(InputError):
        pinv_and_null_projector(np.zeros((2, 2)))


def test_one_dimension_goal_switches_the_swarm_off() -> None:
    # in 1-D the goal row spans the line: N_og = 0, so only the goal moves the robots
    p = np.array([[0.0], [3.0], [40.0]])
    r = nsb_velocity(p, force, D, goal=np.array([100.0]), goal_tolerance=1.0, k_vg=0.1)
    assert r.status == "swarm-off"
    np.testing.assert_allclose(r.velocity, 0.1 * (100.0 - p))
    np.testing.assert_allclose(
        r.velocity, reference_nsb(p, [], [], np.array([100.0]), 1.0, -1, 0.1)
    )
    # no robot outside the tolerance: the swarm task is back
    r = nsb_velocity(p, force, D, goal=np.array([3.0]), goal_tolerance=50.0, k_vg=0.1)
    assert r.status == "ok"


def test_nearly_parallel_rows_are_not_amplified() -> None:
    # two overlapping discs, the robot inside both; their rows are 0.17 degrees apart
    p = [10.0, 0.0]
    obs = [[0.0, 0.0], [0.0, 0.03]]
    safe = [10.6, 10.2]
    rows = np.array([(np.array(p) - o) / np.linalg.norm(np.array(p) - o) for o in np.array(obs)])
    pairs = zip(np.array(obs), safe, strict=True)
    errs = np.array([np.linalg.norm(np.array(p) - o) - s for o, s in pairs])
    assert np.degrees(np.arccos(rows[0] @ rows[1])) < 0.2
    # the exact inverse would throw the robot sideways at a speed of hundreds
    assert np.linalg.norm(np.linalg.solve(rows, -1.0 * errs)) > 100
    r = one_robot(p, obs, safe, k_vo=-1.0)
    # treated as one obstacle: pushed out along +x by the mean error, (0.6 + 0.2) / 2
    np.testing.assert_allclose(r.v_o[0], [0.4, 0.0], atol=2e-3)
    assert np.linalg.norm(r.v_o[0]) <= np.linalg.norm(errs) / DEFAULT_RCOND
