"""The NSB options (safety, centroid goal, hysteresis, escape, adaptive steps) against the
paper's composition and independent computations."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynsb.cli import main
from fuzzynsb.errors import ScenarioError, SimulationError
from fuzzynsb.swarm.activation import hysteresis_obstacle_rows
from fuzzynsb.swarm.multitask import multitask_velocity
from fuzzynsb.swarm.nsb import nsb_velocity, obstacle_rows
from fuzzynsb.swarm.safety import neighbour_rows
from fuzzynsb.swarm.scenario import load_scenario
from fuzzynsb.swarm.simulate import simulate
from tests.reference import euler
from tests.swarm.test_simulate import A, U, scenario

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def obstacle_lines(centres: list[np.ndarray] | np.ndarray, safe: float) -> str:
    """The ``obstacles:`` section of a scenario for these centres (empty for none)."""
    items = [f"  - {{at: {list(map(float, c))}, safe_distance: {safe}}}\n" for c in centres]
    return ("obstacles:\n" if items else "") + "".join(items)


def largest_step(frames: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(frames, axis=0), axis=2).max())


def pair_gaps(frames: np.ndarray) -> np.ndarray:
    """Smallest robot-robot distance of every frame, by brute force."""
    gaps = np.linalg.norm(frames[:, :, None] - frames[:, None], axis=3)
    n = frames.shape[1]
    gaps[:, np.arange(n), np.arange(n)] = np.inf
    return gaps.min(axis=(1, 2))


# ----------------------------------------------------------------------------- paper's mode


@pytest.mark.slow
def test_explicit_defaults_are_the_papers_run_bit_for_bit() -> None:
    base = ["time.steps=400", "time.save_every=1"]
    paper = simulate(load_scenario(EXAMPLES / "obstacles.yaml", overrides=base))
    same = ["goal.task=robots", "nsb.hysteresis=0", "nsb.escape=false", "time.adaptive=true"]
    other = simulate(load_scenario(EXAMPLES / "obstacles.yaml", overrides=[*base, *same]))
    assert np.array_equal(paper.frames, other.frames)  # adaptive never had to split here
    assert other.substeps is not None and other.substeps.total == other.steps
    assert paper.metrics()["goal_switches"] == other.metrics()["goal_switches"]


def test_multitask_without_options_matches_nsb_velocity() -> None:
    rng = np.random.default_rng(4)
    p = rng.uniform(0, 60, (12, 2))
    obs, safe = np.array([[30.0, 30.0], [10.0, 50.0]]), np.array([12.0, 9.0])
    f = lambda u: np.interp(u, U, A)  # noqa: E731
    kw = dict(obstacles=obs, safe_distances=safe, goal=np.array([80.0, 80.0]), k_vg=0.05)
    a = nsb_velocity(p, f, 10.0, **kw)
    b = multitask_velocity(p, f, 10.0, **kw)
    np.testing.assert_allclose(b.velocity, a.velocity, atol=1e-12)
    assert np.array_equal(a.obstacle_active, b.obstacle_active)


# ----------------------------------------------------------------------------- safety


def test_neighbour_rows_against_brute_force() -> None:
    rng = np.random.default_rng(0)
    p = rng.uniform(0, 10, (25, 2))
    rows, errors = neighbour_rows(p, 2.0)
    for i in range(len(p)):
        want = sorted(
            (round(float(np.linalg.norm(p[i] - p[j])) - 2.0, 12), j)
            for j in range(len(p))
            if j != i and np.linalg.norm(p[i] - p[j]) < 2.0
        )
        got = [e for e in errors[i] if e != 0]
        assert sorted(round(float(e), 12) for e in got) == [w for w, _ in want]
        for row, err in zip(rows[i], errors[i], strict=True):
            if err != 0:
                j = min(want, key=lambda w: abs(w[0] - err))[1]
                np.testing.assert_allclose(row, (p[i] - p[j]) / np.linalg.norm(p[i] - p[j]))


@pytest.mark.slow
@settings(max_examples=16)
@given(
    robots=st.integers(3, 12),
    seed=st.integers(0, 10_000),
    n_obstacles=st.integers(0, 4),
    safe=st.floats(1.0, 3.0),
    every=st.booleans(),
)
def test_safe_distance_respected_up_to_one_step(
    tmp_path_factory: pytest.TempPathFactory,
    robots: int,
    seed: int,
    n_obstacles: int,
    safe: float,
    every: bool,
) -> None:
    """Random obstacle fields across the way and swarm sizes; safety alone or every option."""
    rng = np.random.default_rng(seed)
    # start apart (the task only guards what it was given) and far from every obstacle: a
    # jittered lattice of spacing 2 safe, jitter below safe / 2, inside [0, 30]^2
    cells = np.array([(i % 4, i // 4) for i in range(robots)], dtype=float)
    start = 2 * safe * cells + rng.uniform(0, safe / 2, (robots, 2))
    centres = rng.uniform(60, 140, (n_obstacles, 2))
    task, adaptive = ("centroid", "true") if every else ("robots", "false")
    text = (
        f"robots: {{init: {{positions: {start.tolist()}}}, safe_distance: {safe}}}\n"
        + obstacle_lines(centres, 10)
        + f"goal: {{at: [200, 200], tolerance: 10, task: {task}}}\n"
        + f"nsb: {{hysteresis: {0.2 if every else 0}, escape: {str(every).lower()}}}\n"
        + "gains: {k_vo: -1.0, k_vg: 0.05}\n"
        + f"time: {{dt: 0.05, steps: 250, save_every: 1, tol: 0, adaptive: {adaptive}}}\n"
    )
    sc = scenario(tmp_path_factory.mktemp("safe"), text)
    run = simulate(sc)
    step = largest_step(run.frames)
    # the collision filter keeps every distance (tests/swarm/test_safety.py: exactly)
    assert pair_gaps(run.frames).min() >= safe - step
    if n_obstacles:
        assert run.min_clearance.min() >= -step


@pytest.mark.slow
def test_safety_keeps_the_swarm_apart_past_the_obstacles() -> None:
    over = ["robots.count=20", "time.steps=3000", "time.dt=0.1", "time.save_every=1"]
    paper = simulate(load_scenario(EXAMPLES / "obstacles.yaml", overrides=over))
    safe = simulate(
        load_scenario(EXAMPLES / "obstacles.yaml", overrides=[*over, "robots.safe_distance=2"])
    )
    assert pair_gaps(paper.frames).min() < 0.5
    assert pair_gaps(safe.frames).min() >= 2 - 2 * largest_step(safe.frames)
    assert safe.metrics()["reached_goal"] == 1.0
    assert pair_gaps(safe.frames).min() >= 2 - 1e-9 and safe.min_clearance.min() >= -1e-9


# ----------------------------------------------------------------------------- centroid goal


def test_centroid_task_velocity_is_the_exact_null_space_projection() -> None:
    """Against the full (N n)-dimensional NSB with numpy.linalg.pinv."""
    rng = np.random.default_rng(7)
    p = rng.uniform(0, 40, (6, 2))
    p[0] = [52.0, 20.0]  # inside the obstacle below
    obs, safe = np.array([[60.0, 20.0]]), np.array([10.0])
    f = lambda u: np.interp(u, U, A)  # noqa: E731
    goal = np.array([100.0, 90.0])
    r = multitask_velocity(
        p, f, 10.0, obstacles=obs, safe_distances=safe, goal=goal, goal_task="centroid", k_vg=0.1
    )
    n, dim = p.shape
    rows = []
    for i in range(n):
        d = p[i] - obs[0]
        if np.linalg.norm(d) < safe[0]:
            row = np.zeros(n * dim)
            row[i * dim : (i + 1) * dim] = d / np.linalg.norm(d)
            rows.append((row, np.linalg.norm(d) - safe[0]))
    jo = np.array([row for row, _ in rows])
    err = np.array([e for _, e in rows])
    jc = np.hstack([np.eye(dim)] * n) / n
    big_eye = np.eye(n * dim)
    n_o = big_eye - np.linalg.pinv(jo) @ jo
    jog = np.vstack([jo, jc])
    n_og = big_eye - np.linalg.pinv(jog) @ jog
    v_o = -1.0 * np.linalg.pinv(jo) @ err
    v_g = np.linalg.pinv(jc) @ (0.1 * (goal - p.mean(axis=0)))
    v_s = r.v_s.reshape(-1)
    want = v_o + n_o @ v_g + n_og @ v_s
    np.testing.assert_allclose(r.velocity.reshape(-1), want, atol=1e-9)


@pytest.mark.slow
@settings(max_examples=8)
@given(robots=st.integers(2, 10), seed=st.integers(0, 10_000), n_obstacles=st.integers(0, 4))
def test_centroid_goal_reached_when_reachable(
    tmp_path_factory: pytest.TempPathFactory, robots: int, seed: int, n_obstacles: int
) -> None:
    """Obstacles off the corridor of the straight path: the centroid must arrive."""
    rng = np.random.default_rng(seed)
    centres = []
    while len(centres) < n_obstacles:
        c = rng.uniform(0, 300, 2)
        off = abs(c[0] - c[1]) / math.sqrt(2)  # distance to the diagonal start -> goal
        if off > 60 and np.linalg.norm(c - 300) > 40:
            centres.append(c)
    text = (
        f"robots: {{count: {robots}, seed: {seed}, init: {{box: [[0, 0], [30, 30]]}}}}\n"
        + obstacle_lines(centres, 15)
        + "goal: {at: [300, 300], tolerance: 3, task: centroid}\n"
        + "nsb: {hysteresis: 0.2, escape: true}\n"
        + "gains: {k_vo: -1.0, k_vg: 0.2}\n"
        + "time: {dt: 0.1, steps: 600}\n"
    )
    run = simulate(scenario(tmp_path_factory.mktemp("cg"), text))
    m = run.metrics()
    assert m["arrival_time"] is not None
    assert m["centroid_goal_distance"] <= 3 * 1.2
    brute = np.linalg.norm(run.final_positions.mean(axis=0) - 300.0)
    assert m["centroid_goal_distance"] == pytest.approx(brute)


# ----------------------------------------------------------------------------- hysteresis


def test_hysteresis_rows_reduce_to_the_papers() -> None:
    rng = np.random.default_rng(1)
    p = rng.uniform(0, 50, (30, 2))
    obs, safe = np.array([[25.0, 25.0]]), np.array([15.0])
    a = obstacle_rows(p, obs, safe)
    b = hysteresis_obstacle_rows(p, obs, safe, np.ones((30, 1), dtype=bool), 0.0)
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x, y)
    # in the band, a robot that was on stays on with a zero error
    q = np.array([[25.0 + 16.0, 25.0]])
    rows, err, on = hysteresis_obstacle_rows(q, obs, safe, np.array([[True]]), 0.1)
    assert on.tolist() == [[True]] and err.tolist() == [[0.0]] and rows[0, 0].tolist() == [1, 0]
    _, _, off = hysteresis_obstacle_rows(q, obs, safe, np.array([[False]]), 0.1)
    assert off.tolist() == [[False]]


#: The obstacle scenario, small: 10 robots, 2500 steps, every frame kept.
HYSTERESIS_RUN = ["robots.count=10", "time.steps=2500", "time.dt=0.1", "time.save_every=1"]


@pytest.fixture(scope="module")
def hysteresis_run() -> tuple[Any, Any]:
    """The obstacle scenario with hysteresis 0.2, run once for the tests below."""
    over = [*HYSTERESIS_RUN, "nsb.hysteresis=0.2"]
    sc = load_scenario(EXAMPLES / "obstacles.yaml", overrides=over)
    return sc, simulate(sc)


@pytest.mark.slow
def test_hysteresis_cuts_switches_without_losing_clearance(
    hysteresis_run: tuple[Any, Any],
) -> None:
    paper = simulate(load_scenario(EXAMPLES / "obstacles.yaml", overrides=HYSTERESIS_RUN))
    paper_m, hyst = paper.metrics(), hysteresis_run[1].metrics()
    assert hyst["goal_switches"] * 20 < paper_m["goal_switches"]
    assert hyst["obstacle_switches"] * 2 < paper_m["obstacle_switches"]
    assert hyst["min_obstacle_clearance"] >= paper_m["min_obstacle_clearance"] - 0.05


@pytest.mark.slow
def test_hysteresis_goal_task_off_only_within_the_tolerance(
    hysteresis_run: tuple[Any, Any],
) -> None:
    """Robots mode: a robot whose goal task is off is within the tolerance, so all arrive."""
    sc, run = hysteresis_run
    m = run.metrics()
    assert m["arrival_time"] is not None and m["reached_goal"] == 1.0
    dist = np.linalg.norm(run.frames - np.array(sc.goal.at), axis=2)
    inside = np.all(dist <= 25.0, axis=1)
    assert run.frame_times[np.argmax(inside)] == pytest.approx(m["arrival_time"])
    # once arrived the robots stay: the goal task pulls back whoever leaves the tolerance
    assert inside[np.argmax(inside) :].mean() > 0.9


# ----------------------------------------------------------------------------- deadlock


@pytest.mark.slow
def test_goal_behind_obstacle_deadlock_reported_and_escaped() -> None:
    one = [
        "robots={init: {positions: [[0, 0]]}}",
        "goal={at: [200, 0], tolerance: 5}",
        "obstacles=[{at: [100, 0], safe_distance: 20}]",
        "time.steps=20000",
    ]
    stuck = simulate(load_scenario(EXAMPLES / "obstacles.yaml", overrides=one))
    assert stuck.status == "deadlock" and stuck.metrics()["status"] == "deadlock"
    np.testing.assert_allclose(stuck.final_positions, [[80.0, 0.0]], atol=1e-3)
    free = simulate(load_scenario(EXAMPLES / "obstacles.yaml", overrides=[*one, "nsb.escape=true"]))
    m = free.metrics()
    assert m["reached_goal"] == 1.0 and m["arrival_time"] is not None
    assert free.status != "deadlock" and free.min_clearance.min() >= -largest_step(free.frames)


# ----------------------------------------------------------------------------- adaptive steps


def test_adaptive_steps_agree_with_a_fine_reference_integrator(tmp_path: Path) -> None:
    text = (
        "robots: {count: 40, init: {box: [[0, 0], [500, 500]]}, seed: 3}\n"
        "time: {dt: 0.5, steps: 4, tol: 0, adaptive: true, max_travel: 0.5}\n"
    )
    sc = scenario(tmp_path, text)
    with pytest.raises(SimulationError, match=r"time\.adaptive: true"):
        simulate(scenario(tmp_path, text, ["time.adaptive=false"]))
    run = simulate(sc)
    assert run.substeps is not None and run.substeps.most > 1
    assert run.frame_steps.tolist() == [0, 1, 2, 3, 4]  # outputs stay on the dt grid
    fine, _ = euler(sc.design, sc.initial_positions(), dt=1e-3, steps=2000, tol=0)
    moved = np.abs(fine - sc.initial_positions()).max()
    assert moved > 50 and np.abs(run.final_positions - fine).max() < 0.01


def test_substep_budget_blames_its_key(tmp_path: Path) -> None:
    text = (
        "robots: {count: 20, init: {box: [[0, 0], [500, 500]]}}\n"
        "time: {dt: 1, steps: 2, adaptive: true, max_travel: 0.01, max_substeps: 5}\n"
    )
    with pytest.raises(SimulationError, match=r"time.max_substeps \(.*line 3\) = 5 sub-steps"):
        simulate(scenario(tmp_path, text))


# ----------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    ("text", "key", "expected"),
    [
        ("robots: {safe_distance: -1}\n", "robots.safe_distance", "> 0"),
        ("goal: {at: [9, 9], task: swarm}\n", "goal.task", "robots, centroid"),
        ("nsb: {hysteresis: 1}\n", "nsb.hysteresis", "[0, 1)"),
        ("nsb: {escape: 1}\n", "nsb.escape", "true or false"),
        ("nsb: {flag: 1}\n", "nsb.flag", "unknown key"),
        ("time: {adaptive: yes please}\n", "time.adaptive", "true or false"),
        ("time: {max_substeps: 0}\n", "time.max_substeps", "from 1 to 100,000"),
        (
            "robots: {init: {positions: [[1, 2], [3, 4], [1, 2]]}}\n",
            "robots.init.positions[2]",
            "distinct",
        ),
    ],
)
def test_option_validation(tmp_path: Path, text: str, key: str, expected: str) -> None:
    with pytest.raises(ScenarioError) as err:
        scenario(tmp_path, text)
    assert err.value.key == key and err.value.line == 2
    assert expected in str(err.value)


def test_stability_bound_only_for_existing_tasks(tmp_path: Path) -> None:
    # no obstacles: a large dt is not blamed on gains.k_vo (the run itself is then refused
    # naming time.dt, or runs with time.adaptive)
    sc = scenario(tmp_path, "robots: {count: 5}\ngains: {k_vo: -50}\ntime: {dt: 0.1, steps: 3}\n")
    assert simulate(sc).steps == 3
    with pytest.raises(ScenarioError, match="k_vo"):
        scenario(
            tmp_path,
            "obstacles: [{at: [500, 500], safe_distance: 5}]\ngains: {k_vo: -50}\ntime: {dt: 0.1}\n",
        )


# ----------------------------------------------------------------------------- command line


def test_simulate_prints_the_new_metrics(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["simulate", str(EXAMPLES / "nsb_options.yaml"), "--set", "time.steps=50"]
    assert main(args) == 0
    out = capsys.readouterr().out
    for label in ("final centroid distance to goal", "arrival time", "goal task switches"):
        assert label in out
    assert "sub-steps (adaptive)" in out
