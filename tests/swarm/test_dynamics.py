"""Tests of fuzzynsb.swarm.dynamics against a separately written per-robot reference."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fuzzynsb.errors import InputError, SimulationError
from fuzzynsb.swarm.dynamics import (
    aggregate,
    aggregation_velocity,
    euler,
    min_pair_distance,
    pair_field,
    swarm_shape,
)

U = [-10.0, -6.0, -3.0, 0.0, 10.0, 25.0, 50.0]
A = [-1.0, -0.6, -0.3, 0.0, 0.2, 0.5, 1.0]
D = 10.0


def force(u: np.ndarray) -> np.ndarray:
    return np.interp(u, U, A)


def force_scalar(u: float) -> float:
    """Piecewise-linear interpolation written out by hand (independent of np.interp)."""
    if u <= U[0]:
        return A[0]
    if u >= U[-1]:
        return A[-1]
    for k in range(len(U) - 1):
        if U[k] <= u <= U[k + 1]:
            t = (u - U[k]) / (U[k + 1] - U[k])
            return A[k] + t * (A[k + 1] - A[k])
    raise AssertionError("unreachable")


def reference_velocity(p: list[list[float]]) -> list[list[float]]:
    """Eq. (8) robot by robot, pair by pair, in plain Python (the paper's loop as it reads)."""
    n = len(p)
    dim = len(p[0])
    out = []
    for i in range(n):
        v = [0.0] * dim
        for j in range(n):
            if i == j:
                continue
            diff = [p[j][k] - p[i][k] for k in range(dim)]
            s = math.sqrt(sum(x * x for x in diff))
            f = force_scalar(s - D)
            if s == 0.0:  # documented rule: direction sign(j - i) e_1
                v[0] += f * (1.0 if j > i else -1.0)
                continue
            for k in range(dim):
                v[k] += f * diff[k] / s
        out.append(v)
    return out


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("chunk", [None, 1, 3, 64])
def test_matches_reference(dim: int, chunk: int | None) -> None:
    rng = np.random.default_rng(dim)
    p = rng.uniform(-40, 40, (17, dim)) + 1000.0  # far from the origin on purpose
    got = aggregation_velocity(p, force, D, chunk=chunk)
    ref = np.array(reference_velocity(p.tolist()))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * max(1.0, np.abs(ref).max()))


positions_2d = arrays(
    np.float64,
    st.tuples(st.integers(2, 12), st.just(2)),
    elements=st.floats(-100, 100, allow_nan=False, width=64),
)


@given(p=positions_2d)
def test_property_reference_and_centroid(p: np.ndarray) -> None:
    got = aggregation_velocity(p, force, D, chunk=5)
    ref = np.array(reference_velocity(p.tolist()))
    scale = max(1.0, float(np.abs(ref).max()))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9 * scale * len(p))
    # antisymmetric pair terms: the centroid does not move (to rounding)
    assert np.all(np.abs(got.sum(axis=0)) <= 1e-9 * scale * len(p))


def test_coincident_robots_deterministic_and_finite() -> None:
    p = np.array([[5.0, 5.0], [5.0, 5.0], [5.0, 5.0], [30.0, 5.0]])
    v1 = aggregation_velocity(p, force, D)
    v2 = aggregation_velocity(p, force, D, chunk=1)
    assert np.all(np.isfinite(v1))
    np.testing.assert_array_equal(v1, v2)
    np.testing.assert_allclose(v1, np.array(reference_velocity(p.tolist())), atol=1e-12)
    # robot 0 goes to -x, robot 2 to +x relative to robot 1
    assert v1[0, 0] < v1[1, 0] < v1[2, 0]
    np.testing.assert_allclose(v1.sum(axis=0), 0.0, atol=1e-12)


def test_coincident_robots_separate() -> None:
    p = np.zeros((2, 2))
    run = aggregate(p, force, D, dt=0.1, max_steps=3000, tol=1e-4)
    assert run.converged
    assert abs(np.linalg.norm(run.positions[1] - run.positions[0]) - D) < 1e-2


def test_nearly_coincident_accuracy() -> None:
    p = np.array([[1000.0, 1000.0], [1000.0 + 1e-11, 1000.0], [1020.0, 1000.0]])
    got = aggregation_velocity(p, force, D)
    # exact directions: robots 0 and 1 push each other with full repulsion F(-d) = -1
    np.testing.assert_allclose(got, np.array(reference_velocity(p.tolist())), atol=1e-9)


def test_one_and_zero_robots() -> None:
    np.testing.assert_array_equal(aggregation_velocity(np.zeros((1, 2)), force, D), 0.0)
    v, smin = pair_field(np.zeros((0, 3)), force, D)
    assert v.shape == (0, 3) and smin == math.inf


def test_min_pair_distance_brute_force() -> None:
    rng = np.random.default_rng(5)
    p = rng.uniform(0, 50, (23, 3))
    brute = min(math.dist(a, b) for a, b in itertools.combinations(p.tolist(), 2))
    assert min_pair_distance(p, chunk=4) == pytest.approx(brute, rel=1e-14)
    assert pair_field(p, force, D, chunk=7)[1] == pytest.approx(brute, rel=1e-14)


def test_swarm_shape_by_hand() -> None:
    p = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0], [4.0, 4.0], [2.0, 2.0]])
    sh = swarm_shape(p)
    assert sh.centroid == (2.0, 2.0)
    assert sh.max_radius == pytest.approx(math.sqrt(8))
    assert sh.nearest_radius == 0.0
    assert sh.sum_sq == pytest.approx(32.0)
    assert sh.rms_radius == pytest.approx(math.sqrt(32 / 5))
    assert sh.lyapunov == pytest.approx(16.0)


def test_lyapunov_derivative_identity() -> None:
    # dV/dt = sum_i e_i . v_i must equal -1/2 sum_{i != j} F(s_ij - d) s_ij (eq. 14)
    rng = np.random.default_rng(11)
    p = rng.uniform(0, 60, (15, 2))
    v = aggregation_velocity(p, force, D)
    e = p - p.mean(axis=0)
    lhs = float(np.sum(e * v))
    rhs = 0.0
    for i, j in itertools.permutations(range(15), 2):
        s = math.dist(p[i], p[j])
        rhs -= 0.5 * force_scalar(s - D) * s
    assert lhs == pytest.approx(rhs, rel=1e-10)


@pytest.mark.slow
def test_aggregate_keeps_centroid_and_converges() -> None:
    rng = np.random.default_rng(2)
    p0 = rng.uniform(0, 80, (12, 2))
    run = aggregate(p0, force, D, dt=0.05, max_steps=20000, tol=1e-5)
    assert run.status == "converged" and run.converged
    np.testing.assert_allclose(run.positions.mean(axis=0), p0.mean(axis=0), atol=1e-9)
    assert run.max_speed < 1e-5 * D
    assert run.time == pytest.approx(run.steps * 0.05)
    # speed re-measured independently at the final positions
    ref = np.array(reference_velocity(run.positions.tolist()))
    assert np.linalg.norm(ref, axis=1).max() == pytest.approx(run.max_speed, rel=1e-6)


def test_aggregate_max_steps() -> None:
    p0 = np.array([[0.0, 0.0], [40.0, 0.0]])
    run = aggregate(p0, force, D, dt=0.01, max_steps=3)
    assert run.status == "max-steps" and not run.converged and run.steps == 3
    # three explicit Euler steps by hand: each robot moves F(s - d) dt along the line
    x = 40.0
    for _ in range(3):
        x -= 2 * force_scalar(x - D) * 0.01
    assert run.positions[1, 0] - run.positions[0, 0] == pytest.approx(x, rel=1e-14)


def test_aggregate_errors() -> None:
    p0 = np.array([[0.0, 0.0], [400.0, 0.0]])
    with pytest.raises(SimulationError, match=r"step 0: .*smaller dt"):
        aggregate(p0, force, D, dt=50.0, max_steps=10)
    with pytest.raises(SimulationError, match="not finite"):
        aggregate(np.array([[0.0, np.nan], [1.0, 1.0]]), force, D, dt=0.1, max_steps=1)
    with pytest.raises(SimulationError, match="not finite"):
        aggregate(p0, lambda u: np.full_like(u, np.nan), D, dt=0.1, max_steps=1)
    with pytest.raises(InputError):
        aggregate(p0, force, D, dt=0.0, max_steps=1)
    with pytest.raises(InputError):
        aggregate(p0, force, -1.0, dt=0.1, max_steps=1)
    with pytest.raises(InputError):
        aggregation_velocity(np.zeros(3), force, D)
    with pytest.raises(InputError):
        aggregation_velocity(p0, force, D, chunk=0)


def test_threads_do_not_change_the_result() -> None:
    rng = np.random.default_rng(9)
    p = rng.uniform(0, 300, (400, 2))
    p[7] = p[3]  # a coincident pair, handled in the slow path of some block
    one, m1 = pair_field(p, force, D, chunk=9, workers=1)
    for w in (2, 3, None):
        other, m2 = pair_field(p, force, D, chunk=9, workers=w)
        np.testing.assert_array_equal(one, other)
        assert m1 == m2 == 0.0
    with pytest.raises(InputError):
        pair_field(p, force, D, workers=0)


@pytest.mark.parametrize("chunk", [1, 4, None])
def test_many_coincident_and_near_coincident_robots(chunk: int | None) -> None:
    # clusters of identical robots and near-duplicates spread over several blocks: every row
    # takes the exact-difference path, which must still match the per-robot reference
    rng = np.random.default_rng(21)
    centres = rng.uniform(0, 30, (3, 2))
    p = np.repeat(centres, 5, axis=0)
    p[::4] += rng.uniform(-1e-9, 1e-9, p[::4].shape)
    p = np.vstack([p, rng.uniform(0, 30, (4, 2))])
    rng.shuffle(p)
    got, smin = pair_field(p, force, D, chunk=chunk)
    ref = np.array(reference_velocity(p.tolist()))
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9)
    assert smin == min(math.dist(a, b) for a, b in itertools.combinations(p.tolist(), 2))
    np.testing.assert_allclose(got.sum(axis=0), 0.0, atol=1e-9)


def test_euler_by_hand_and_errors_name_the_step() -> None:
    """v = -p with dt = 1/2 halves the positions each step (exact in binary floating point)."""
    seen: list[tuple[int, list[float]]] = []
    p0 = np.array([[8.0], [-4.0]])
    run = euler(
        p0,
        lambda p, k: -p,
        dt=0.5,
        max_steps=3,
        threshold=0.0,
        max_travel=10.0,
        after_step=lambda k, p: seen.append((k, p[:, 0].tolist())),
    )
    assert run.positions.tolist() == [[1.0], [-0.5]] and p0.tolist() == [[8.0], [-4.0]]
    assert seen == [(1, [4.0, -2.0]), (2, [2.0, -1.0]), (3, [1.0, -0.5])]
    assert (run.steps, run.time, run.status, run.max_speed) == (3, 1.5, "max-steps", 1.0)
    # converged as soon as the speed is below the threshold, before any further step
    run = euler(p0, lambda p, k: -p, dt=0.5, max_steps=99, threshold=2.5, max_travel=10.0)
    assert run.status == "converged" and run.steps == 2

    def nan_at_two(p: np.ndarray, k: int) -> np.ndarray:
        return np.full_like(p, np.nan) if k == 2 else -p

    with pytest.raises(SimulationError, match=r"^step 2: velocity is not finite"):
        euler(p0, nan_at_two, dt=0.5, max_steps=9, threshold=0.0, max_travel=10.0)
    with pytest.raises(SimulationError, match=r"^step 0: robot 0 would move 4 .* max_travel = 3"):
        euler(p0, lambda p, k: -p, dt=0.5, max_steps=9, threshold=0.0, max_travel=3.0)
