"""In-process tests of ``fuzzynsb simulate``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fuzzynsb.cli import main

RULES = "distance: 10\npartition: {u: [-10, -6, -3, 0, 10, 25, 50], a: [-1, -0.6, -0.3, 0, 0.2, 0.5, 1]}\n"
SCENARIO = """\
rules: rules.yaml
robots: {count: 6, init: {box: [[0, 0], [30, 30]]}, seed: 2}
obstacles: [{at: [60, 50], safe_distance: 12}]
goal: {at: [100, 100], tolerance: 20}
gains: {k_vo: -1.0, k_vg: 0.05}
time: {dt: 0.05, steps: 120, save_every: 10}
"""


@pytest.fixture
def scen(tmp_path: Path) -> Path:
    (tmp_path / "rules.yaml").write_text(RULES)
    path = tmp_path / "scenario.yaml"
    path.write_text(SCENARIO)
    return path


@pytest.mark.slow
def test_out_dir(scen: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main(["simulate", str(scen), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "final max radius" in text and str(out) in text
    assert sorted(p.name for p in out.iterdir()) == [
        "metrics.json",
        "radius.png",
        "trajectories.png",
        "trajectory.npz",
    ]
    metrics = json.loads((out / "metrics.json").read_text())
    for key in (
        "final_max_radius",
        "final_nearest_radius",
        "final_rms_radius",
        "sum_sq",
        "min_pair_distance",
        "min_obstacle_clearance",
        "reached_goal",
        "steps",
        "converged",
    ):
        assert key in metrics
    assert metrics["steps"] == 120 and metrics["scenario"]["robots"]["count"] == 6
    with np.load(out / "trajectory.npz") as z:
        assert z["positions"].shape == (13, 6, 2)
        assert z["frame_steps"].tolist() == list(range(0, 121, 10))
        np.testing.assert_allclose(z["frame_times"], z["frame_steps"] * 0.05)
        resolved = json.loads(str(z["scenario"]))
        assert resolved["goal"] == {"at": [100.0, 100.0], "tolerance": 20.0}
        final = z["positions"][-1]
    c = final.mean(axis=0)
    assert metrics["final_max_radius"] == pytest.approx(np.linalg.norm(final - c, axis=1).max())
    for png in ("radius.png", "trajectories.png"):
        with Image.open(out / png) as im:
            assert im.format == "PNG" and im.size[0] > 100


def test_json_and_set(scen: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        ["simulate", str(scen), "--set", "robots.count=9", "--set", "time.steps=30", "--json"]
    )
    assert code == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["robots"] == 9 and metrics["steps"] == 30


def test_animate(scen: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    gif = tmp_path / "anim" / "swarm.gif"
    assert main(["simulate", str(scen), "--set", "time.steps=40", "--animate", str(gif)]) == 0
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames >= 3
    assert [p.name for p in gif.parent.iterdir()] == ["swarm.gif"]  # no temporaries left


@pytest.mark.slow
def test_3d_outputs(scen: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = [
        "simulate", str(scen), "--set", "robots.dim=3", "--set", "robots.init.box=[[0,0,0],[30,30,30]]",
        "--set", "obstacles[0].at=[60, 50, 50]", "--set", "goal.at=[100, 100, 100]",
        "--set", "time.steps=30", "--out", str(tmp_path / "o3"), "--animate", str(tmp_path / "a.gif"),
    ]  # fmt: skip
    assert main(args) == 0
    with np.load(tmp_path / "o3" / "trajectory.npz") as z:
        assert z["positions"].shape[2] == 3


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--set", "time.dt=0"], "time.dt: got 0 (from --set) (expected a number > 0)"),
        (["--set", "robots.dim=4"], "robots.dim"),
        (["--set", "nonsense"], "KEY=VALUE"),
        (["--set", "goal.at=[61, 50]"], "inside its safe distance"),
        (["--set", "obstacles[0].at=[1, 2, 3]"], "3 coordinates"),
        (["--set", "time.dt=20", "--set", "gains.k_vo=-0.05"], "step 0: robot"),
    ],
)
def test_errors_exit_2_without_traceback(
    scen: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    out = tmp_path / "bad"
    assert main(["simulate", str(scen), "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("fuzzynsb simulate: error: ")
    assert message in err and "Traceback" not in err
    assert not out.exists()  # nothing half-written


def test_bad_file_line_number(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "rules.yaml").write_text(RULES)
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.replace("tolerance: 20", "tolerance: -2"))
    assert main(["simulate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:4: goal.tolerance: got -2" in err


def test_rules_error_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("rules: missing.yaml\n")
    assert main(["simulate", str(path)]) == 2
    assert "missing.yaml" in capsys.readouterr().err


def test_help_lists_simulate(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "--help"]) == 0
    assert "--set KEY=VALUE" in capsys.readouterr().out


@pytest.mark.slow
def test_1d_outputs(scen: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = [
        "simulate", str(scen), "--set", "robots.dim=1", "--set", "robots.init.box=[[0],[30]]",
        "--set", "obstacles[0].at=[60]", "--set", "goal.at=[100]", "--set", "time.steps=30",
        "--out", str(tmp_path / "o1"), "--animate", str(tmp_path / "a1.gif"),
    ]  # fmt: skip
    assert main(args) == 0
    assert (tmp_path / "o1" / "trajectories.png").stat().st_size > 0
    with Image.open(tmp_path / "a1.gif") as im:
        assert im.format == "GIF"


def test_animation_view_holds_goal_and_safe_circles(scen: Path) -> None:
    from fuzzynsb.plotting.simulation import view_limits
    from fuzzynsb.swarm.scenario import load_scenario
    from fuzzynsb.swarm.simulate import simulate

    result = simulate(load_scenario(scen, overrides=["time.steps=5"]))
    lo, hi = view_limits(result)
    # goal (100, 100) with tolerance 20, obstacle (60, 50) with safe distance 12, robots in
    # [0, 30]^2 moving less than 1 in five steps: the whole of each circle is in view
    assert hi[0] >= 120 and hi[1] >= 120
    assert lo[0] <= min(48, result.frames[..., 0].min())
    assert lo[1] <= min(38, result.frames[..., 1].min())
