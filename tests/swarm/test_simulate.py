"""Tests of the simulation engine against an independently written per-robot stepper."""

from __future__ import annotations

import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynsb.errors import SimulationError
from fuzzynsb.swarm.nsb import DEFAULT_RCOND, NULL_RCOND
from fuzzynsb.swarm.scenario import Scenario, load_scenario
from fuzzynsb.swarm.simulate import obstacle_clearance, simulate

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
U = [-10.0, -6.0, -3.0, 0.0, 10.0, 25.0, 50.0]
A = [-1.0, -0.6, -0.3, 0.0, 0.2, 0.5, 1.0]
RULES = f"distance: 10\npartition: {{u: {U}, a: {A}}}\n"


def scenario(tmp_path: Path, text: str, overrides: list[str] | None = None) -> Scenario:
    (tmp_path / "rules.yaml").write_text(RULES)
    path = tmp_path / "scenario.yaml"
    path.write_text("rules: rules.yaml\n" + text)
    return load_scenario(path, overrides=overrides or [])


def reference_step(p: np.ndarray, sc: Scenario) -> np.ndarray:
    """One Euler step, robot by robot: stacked active rows and numpy.linalg.pinv."""
    dim = p.shape[1]
    eye = np.eye(dim)
    new = p.copy()
    for i in range(len(p)):
        vs = np.zeros(dim)
        for j in range(len(p)):
            if j != i:
                diff = p[j] - p[i]
                s = math.sqrt(float(diff @ diff))
                vs += np.interp(s - 10.0, U, A) * diff / s
        rows, errs = [], []
        for o in sc.obstacles:
            dist = float(np.linalg.norm(p[i] - np.array(o.at)))
            if dist < o.safe_distance:
                rows.append((p[i] - np.array(o.at)) / dist)
                errs.append(dist - o.safe_distance)
        vg = np.zeros(dim)
        og = list(rows)
        if sc.goal is not None:
            to_goal = np.array(sc.goal.at) - p[i]
            if np.linalg.norm(to_goal) > sc.goal.tolerance:
                vg = sc.gains.k_vg * to_goal
                og.append(to_goal / np.linalg.norm(to_goal))
        vo, no = np.zeros(dim), eye
        if rows:
            jo = np.array(rows)
            jp = np.linalg.pinv(jo, rcond=DEFAULT_RCOND)
            vo, no = sc.gains.k_vo * jp @ np.array(errs), eye - jp @ jo
        nog = eye
        if og:
            jog = np.array(og)
            nog = eye - np.linalg.pinv(jog, rcond=NULL_RCOND) @ jog
        new[i] = p[i] + (vo + no @ vg + nog @ vs) * sc.time.dt
    return new


def test_centroid_invariant_in_pure_aggregation(tmp_path: Path) -> None:
    sc = scenario(
        tmp_path,
        "robots: {count: 15, init: {box: [[0, 0], [80, 80]]}, seed: 3}\n"
        "time: {dt: 0.05, steps: 400, save_every: 1}\n",
    )
    r = simulate(sc)
    c0 = sc.initial_positions().mean(axis=0)
    assert np.abs(r.frames.mean(axis=1) - c0).max() < 1e-10
    assert r.lyapunov[-1] < r.lyapunov[0]


def test_steps_agree_with_reference(tmp_path: Path) -> None:
    sc = scenario(
        tmp_path,
        "robots: {count: 12, init: {box: [[0, 0], [40, 40]]}, seed: 2}\n"
        "obstacles:\n  - {at: [55, 30], safe_distance: 14}\n  - {at: [45, 60], safe_distance: 18}\n"
        "goal: {at: [120, 110], tolerance: 5}\n"
        "gains: {k_vo: -2.0, k_vg: 0.3}\n"
        "time: {dt: 0.05, steps: 60, save_every: 1, tol: 0}\n",
    )
    r = simulate(sc)
    assert r.steps == 60 and r.frames.shape == (61, 12, 2)
    touched = False
    for k in range(60):
        ref = reference_step(r.frames[k], sc)
        np.testing.assert_allclose(r.frames[k + 1], ref, rtol=0, atol=1e-10)
        touched |= obstacle_clearance(r.frames[k], sc.obstacle_centers, sc.safe_distances) < 0
    assert touched, "the fixture should make some robot use the obstacle task"


@pytest.mark.slow
def test_obstacle_example_clearance_and_goal() -> None:
    sc = load_scenario(EXAMPLES / "obstacles.yaml", overrides=["time.save_every=1"])
    r = simulate(sc)
    step = np.linalg.norm(np.diff(r.frames, axis=0), axis=2).max()
    # no robot ever enters a safe distance by more than one step's travel
    assert r.min_clearance.min() >= -step
    assert r.min_clearance.min() < 0.5  # and the obstacles were really in the way
    # robots reach the goal region
    m = r.metrics()
    assert m["reached_goal"] == 1.0
    dist = np.linalg.norm(r.final_positions - np.array(sc.goal.at), axis=1)
    assert dist.max() <= sc.goal.tolerance
    # independent recomputation of the clearance over the run
    cl = min(
        math.dist(p, o.at) - o.safe_distance for f in r.frames for p in f for o in sc.obstacles
    )
    assert m["min_obstacle_clearance"] == pytest.approx(cl, abs=1e-12)
    # the report flags what the recomputation found: a robot inside a safe circle, and the
    # run's end at time.steps without settling
    assert (cl < 0) == any("inside an obstacle's safe distance" in w for w in m["warnings"])
    assert (r.status == "max-steps") == any("max-steps" in w for w in m["warnings"])


def test_same_seed_same_result(tmp_path: Path) -> None:
    text = (
        "robots: {count: 10, seed: 7}\nobstacles: [{at: [150, 150], safe_distance: 20}]\n"
        "goal: {at: [200, 200], tolerance: 20}\ntime: {dt: 0.05, steps: 200}\n"
    )
    a = simulate(scenario(tmp_path, text))
    b = simulate(scenario(tmp_path, text))
    np.testing.assert_array_equal(a.frames, b.frames)
    assert a.metrics() == b.metrics()
    c = simulate(scenario(tmp_path, text, ["robots.seed=8"]))
    assert not np.array_equal(a.frames[0], c.frames[0])


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_dimensions(tmp_path: Path, dim: int) -> None:
    lo, hi = [0] * dim, [40] * dim
    text = (
        f"robots: {{count: 6, dim: {dim}, init: {{box: [{lo}, {hi}]}}, seed: 1}}\n"
        f"obstacles: [{{at: {[70] * dim}, safe_distance: 10}}]\n"
        f"goal: {{at: {[120] * dim}, tolerance: 15}}\n"
        "time: {dt: 0.05, steps: 300, save_every: 1}\n"
    )
    sc = scenario(tmp_path, text)
    r = simulate(sc)
    assert r.frames.shape == (301, 6, dim)
    assert np.all(np.isfinite(r.frames))
    # one explicit check of the engine per dimension
    np.testing.assert_allclose(r.frames[1], reference_step(r.frames[0], sc), atol=1e-10)
    step = np.linalg.norm(np.diff(r.frames, axis=0), axis=2).max()
    assert r.min_clearance.min() >= -step


def test_metrics_independent(tmp_path: Path) -> None:
    sc = scenario(
        tmp_path,
        "robots: {count: 8, seed: 4}\ngoal: {at: [60, 60], tolerance: 30}\n"
        "time: {dt: 0.05, steps: 50, save_every: 1}\n",
    )
    r = simulate(sc)
    m = r.metrics()
    p = r.final_positions
    c = [sum(q[k] for q in p) / len(p) for k in range(2)]
    radii = [math.dist(q, c) for q in p]
    assert m["final_max_radius"] == pytest.approx(max(radii))
    assert m["final_nearest_radius"] == pytest.approx(min(radii))
    assert m["sum_sq"] == pytest.approx(sum(x * x for x in radii))
    assert m["final_rms_radius"] == pytest.approx(math.sqrt(sum(x * x for x in radii) / 8))
    brute = min(math.dist(a, b) for f in r.frames for a, b in itertools.combinations(f, 2))
    assert m["min_pair_distance"] == pytest.approx(brute, rel=1e-12)
    assert m["reached_goal"] == pytest.approx(sum(math.dist(q, (60, 60)) <= 30 for q in p) / 8)
    assert m["min_obstacle_clearance"] is None
    assert m["steps"] == 50 and m["converged"] is False and m["status"] == "max-steps"


def test_converged_status(tmp_path: Path) -> None:
    sc = scenario(
        tmp_path,
        "robots: {init: {positions: [[0, 0], [12, 0]]}}\ntime: {dt: 0.1, steps: 5000, tol: 1e-3}\n",
    )
    r = simulate(sc)
    assert r.status == "converged" and r.converged and r.steps < 5000
    # each robot's speed is |F(s - d)| = 0.02 |s - d| near s = d: stops once below 1e-3 * d
    gap = math.dist(*r.final_positions) - 10.0
    assert 0 < gap < 0.5
    assert 0.02 * gap == pytest.approx(r.final_max_speed, rel=1e-9)
    assert r.frame_steps[-1] == r.steps
    assert r.metrics()["warnings"] == []  # converged, no obstacles, no safety task


def test_too_large_step_stops_with_step_and_hint(tmp_path: Path) -> None:
    sc = scenario(
        tmp_path,
        "robots: {count: 10, init: {box: [[0, 0], [500, 500]]}}\n"
        "gains: {k_vo: -0.1}\ntime: {dt: 5, steps: 10}\n",
    )
    with pytest.raises(SimulationError, match=r"^step 0: robot \d+ would move .*smaller dt"):
        simulate(sc)


def test_non_finite_velocity_stops(tmp_path: Path) -> None:
    sc = scenario(tmp_path, "robots: {count: 3}\ntime: {steps: 5}\n")

    class NanDesign:
        distance = 10.0

        def force(self, u: np.ndarray) -> np.ndarray:
            return np.full_like(u, np.nan)

    bad = dataclasses.replace(sc, design=NanDesign())
    # blamed on the rules file (the force law), not on dt
    with pytest.raises(SimulationError, match=r"step 0: velocity is not finite: the rules file "):
        simulate(bad)


def test_progress_callback(tmp_path: Path) -> None:
    sc = scenario(tmp_path, "robots: {count: 3}\ntime: {steps: 7, tol: 0}\n")
    calls: list[int] = []
    simulate(sc, progress=calls.append)
    assert calls == [1] * 7


def test_overlapping_obstacles_do_not_throw_robots(tmp_path: Path) -> None:
    # two safe discs whose centres are 0.13 apart; with a cut-off of 1e-3 on the
    # pseudo-inverse this run stopped at step 83 (a robot would have jumped 26.6)
    sc = scenario(
        tmp_path,
        "robots: {count: 8, init: {box: [[0, 0], [20, 20]]}, seed: 61}\n"
        "obstacles:\n  - {at: [50, 50], safe_distance: 15}\n"
        "  - {at: [49.9586, 49.8739], safe_distance: 14.5423}\n"
        "goal: {at: [100, 100], tolerance: 20}\n"
        "gains: {k_vo: -6.0445, k_vg: 0.1}\n"
        "time: {dt: 0.05, steps: 800, save_every: 1, tol: 0}\n",
    )
    r = simulate(sc)
    step = np.linalg.norm(np.diff(r.frames, axis=0), axis=2).max()
    assert r.steps == 800 and step < 2.0
    assert r.min_clearance.min() >= -step
    assert r.min_clearance.min() < 0  # the discs were in the way


@pytest.mark.slow
@settings(max_examples=15, deadline=None)
@given(
    dim=st.integers(1, 3),
    robots=st.integers(1, 6),
    seed=st.integers(0, 10**6),
    n_obstacles=st.integers(1, 4),
    k_vo=st.floats(-8.0, -0.2),
    k_vg=st.floats(0.01, 0.5),
)
def test_no_robot_enters_a_safe_distance_by_more_than_one_step(
    dim: int, robots: int, seed: int, n_obstacles: int, k_vo: float, k_vg: float
) -> None:
    from fuzzynsb.errors import ScenarioError
    from fuzzynsb.experiments import make_scenario, paper_design

    rng = np.random.default_rng(seed)
    obstacles = [
        (rng.uniform(20, 70, dim).tolist(), float(rng.uniform(3, 20))) for _ in range(n_obstacles)
    ]
    goal = (rng.uniform(90, 110, dim).tolist(), float(rng.uniform(0, 10)))
    try:
        sc = make_scenario(
            paper_design(), robots=robots, seed=seed, box=([0] * dim, [15] * dim), dt=0.05,
            steps=300, save_every=1, obstacles=obstacles, goal=goal, k_vo=k_vo, k_vg=k_vg,
        )  # fmt: skip
    except ScenarioError:
        return  # a robot or the goal inside a safe distance: not a valid start
    r = simulate(sc)
    travel = np.linalg.norm(np.diff(r.frames, axis=0), axis=2)  # (steps, robots)
    # per robot: its smallest clearance over the run against its own largest step
    diff = r.frames[:, :, None, :] - sc.obstacle_centers[None, None, :, :]
    clearance = np.linalg.norm(diff, axis=3) - sc.safe_distances  # (frames, robots, obstacles)
    worst = clearance.min(axis=(0, 2))
    biggest = travel.max(axis=0) if travel.size else np.zeros(robots)
    assert np.all(worst >= -biggest - 1e-9)


def test_pure_aggregation_is_the_hand_written_euler_loop(tmp_path: Path) -> None:
    """Without obstacles and goal every saved frame equals a loop written here, bit for bit."""
    from fuzzynsb.swarm.dynamics import pair_field

    sc = scenario(
        tmp_path,
        "robots: {count: 6, dim: 2, seed: 4, init: {box: [[0, 0], [40, 40]]}}\n"
        "time: {dt: 0.05, steps: 120, save_every: 40}\n",
    )
    res = simulate(sc)
    p = sc.initial_positions()
    mine = [p.copy()]
    for k in range(1, 121):
        v, _ = pair_field(p, sc.design.force, sc.design.distance)
        p = p + v * 0.05
        if k % 40 == 0:
            mine.append(p.copy())
    assert res.steps == 120 and res.frame_steps.tolist() == [0, 40, 80, 120]
    np.testing.assert_array_equal(res.frames, np.stack(mine))
