"""Tests of fuzzynsb.swarm.scenario: parsing, defaults, every validation error, --set overrides."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from fuzzynsb.errors import RuleFileError, ScenarioError
from fuzzynsb.swarm.overrides import apply_overrides, parse_override
from fuzzynsb.swarm.scenario import load_scenario

RULES = "distance: 10\npartition: {u: [-10, -6, -3, 0, 10, 25, 50], a: [-1, -0.6, -0.3, 0, 0.2, 0.5, 1]}\n"

BASE = """\
rules: rules.yaml
robots:
  count: 5
  dim: 2
  init: {box: [[0, 0], [20, 20]]}
  seed: 1
obstacles:
  - {at: [200, 220], safe_distance: 25}
goal: {at: [450, 450], tolerance: 5}
gains: {k_vo: -1.0, k_vg: 0.02}
time: {dt: 0.05, steps: 100}
"""


def write(tmp_path: Path, text: str, rules: str = RULES) -> Path:
    (tmp_path / "rules.yaml").write_text(rules)
    path = tmp_path / "scenario.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def test_full_scenario(tmp_path: Path) -> None:
    sc = load_scenario(write(tmp_path, BASE))
    assert sc.rules == tmp_path / "rules.yaml"
    assert sc.design.distance == 10.0
    assert (sc.robots.count, sc.robots.dim, sc.robots.seed) == (5, 2, 1)
    assert sc.robots.box == ((0.0, 0.0), (20.0, 20.0))
    assert sc.obstacles[0].at == (200.0, 220.0) and sc.obstacles[0].safe_distance == 25.0
    assert sc.goal is not None and sc.goal.at == (450.0, 450.0) and sc.goal.tolerance == 5.0
    assert (sc.gains.k_vo, sc.gains.k_vg) == (-1.0, 0.02)
    assert (sc.time.dt, sc.time.steps, sc.time.save_every) == (0.05, 100, 1)
    assert sc.time.max_travel == 10.0  # defaults to d
    p = sc.initial_positions()
    assert p.shape == (5, 2) and np.all((p >= 0) & (p <= 20))
    expected = np.random.default_rng(1).random((5, 2)) * 20
    np.testing.assert_array_equal(p, expected)
    np.testing.assert_array_equal(sc.initial_positions(), p)  # same seed, same robots
    assert sc.data["time"]["steps"] == 100 and sc.data["rules"] == "rules.yaml"


def test_defaults(tmp_path: Path) -> None:
    sc = load_scenario(write(tmp_path, "rules: rules.yaml\n"))
    assert (sc.robots.count, sc.robots.dim, sc.robots.seed) == (20, 2, 0)
    assert sc.robots.box == ((0.0, 0.0), (100.0, 100.0))
    assert sc.obstacles == () and sc.goal is None
    assert (sc.gains.k_vo, sc.gains.k_vg) == (-1.0, 0.02)
    assert (sc.time.dt, sc.time.steps, sc.time.save_every, sc.time.tol) == (0.05, 5000, 25, 1e-6)


def test_explicit_positions_and_dims(tmp_path: Path) -> None:
    text = "rules: rules.yaml\nrobots:\n  dim: 3\n  init: {positions: [[0, 0, 0], [11, 0, 0]]}\n"
    sc = load_scenario(write(tmp_path, text))
    assert sc.robots.count == 2
    np.testing.assert_array_equal(sc.initial_positions(), [[0, 0, 0], [11, 0, 0]])
    text = "rules: rules.yaml\nrobots:\n  dim: 1\n  init: {positions: [0, [12]]}\n"
    assert load_scenario(write(tmp_path, text)).initial_positions().tolist() == [[0.0], [12.0]]


def test_rules_relative_to_scenario_file(tmp_path: Path) -> None:
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "r.yaml").write_text(RULES)
    path = tmp_path / "s.yaml"
    path.write_text("rules: sub/r.yaml\n")
    assert load_scenario(path).rules == sub / "r.yaml"


def test_examples_load() -> None:
    root = Path(__file__).resolve().parents[2] / "examples"
    for name in ("aggregation.yaml", "obstacles.yaml", "3d.yaml"):
        sc = load_scenario(root / name)
        assert sc.robots.count > 1
    assert load_scenario(root / "3d.yaml").dim == 3


# (replacement of a line of BASE, or full text), expected key, text in the message
CASES: list[tuple[str, str, str, str]] = [
    ("rules: rules.yaml", "rules: 3", "rules", "path to a rules file"),
    ("rules: rules.yaml", "rule: rules.yaml", "rule", "unknown key"),
    ("  count: 5", "  count: 0", "robots.count", "integer from 1 to"),
    ("  count: 5", "  count: true", "robots.count", "boolean"),
    ("  count: 5", "  count: 2.5", "robots.count", "integer from 1 to"),
    ("  count: 5", "  count: 10000000000", "robots.count", "integer from 1 to 1,000,000"),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {box: [[0, 0], [20, 1.0e+200]]}",
        "robots.init.box[1][1]",
        "beyond",
    ),
    ("  count: 5", "  number: 5", "robots.number", "unknown key"),
    ("  dim: 2", "  dim: 4", "robots.dim", "1, 2 or 3"),
    ("  dim: 2", "  dim: 0", "robots.dim", "1, 2 or 3"),
    ("  seed: 1", "  seed: -1", "robots.seed", "integer from 0 to 4,294,967,295"),
    ("  seed: 1", "  seed: 4294967296", "robots.seed", "integer from 0 to 4,294,967,295"),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {box: [[0, 0]]}",
        "robots.init.box",
        "two corners",
    ),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {box: [[0, 0], [20, 20, 3]]}",
        "robots.init.box[1]",
        "3 coordinates",
    ),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {box: [[0, 30], [20, 20]]}",
        "robots.init.box",
        "low < high",
    ),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {box: [[0, 0], [20, 20]], positions: [[1, 1]]}",
        "robots.init",
        "exactly one",
    ),
    ("  init: {box: [[0, 0], [20, 20]]}", "  init: {grid: 3}", "robots.init.grid", "unknown key"),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {positions: [[0, 0], [1, 1]]}",
        "robots.count",
        "2 positions",
    ),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {positions: [[0, 0], [1]]}",
        "robots.init.positions[1]",
        "1 coordinates",
    ),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {positions: []}",
        "robots.init.positions",
        "non-empty",
    ),
    (
        "  init: {box: [[0, 0], [20, 20]]}",
        "  init: {box: [[0, 0], [20, .nan]]}",
        "robots.init.box[1][1]",
        "finite",
    ),
    (
        "  - {at: [200, 220], safe_distance: 25}",
        "  - {at: [200, 220, 5], safe_distance: 25}",
        "obstacles[0].at",
        "3 coordinates",
    ),
    (
        "  - {at: [200, 220], safe_distance: 25}",
        "  - {at: [200, 220], safe_distance: 0}",
        "obstacles[0].safe_distance",
        "> 0",
    ),
    (
        "  - {at: [200, 220], safe_distance: 25}",
        "  - {at: [200, 220]}",
        "obstacles[0].safe_distance",
        "missing",
    ),
    (
        "  - {at: [200, 220], safe_distance: 25}",
        "  - {at: [200, 220], safe_distance: 25, r: 1}",
        "obstacles[0].r",
        "unknown key",
    ),
    ("  - {at: [200, 220], safe_distance: 25}", "  first: {at: [200, 220]}", "obstacles", "a list"),
    (
        "goal: {at: [450, 450], tolerance: 5}",
        "goal: {at: [450], tolerance: 5}",
        "goal.at",
        "1 coordinates",
    ),
    ("goal: {at: [450, 450], tolerance: 5}", "goal: {tolerance: 5}", "goal.at", "missing"),
    (
        "goal: {at: [450, 450], tolerance: 5}",
        "goal: {at: [450, 450], tolerance: -1}",
        "goal.tolerance",
        ">= 0",
    ),
    (
        "goal: {at: [450, 450], tolerance: 5}",
        "goal: {at: [210, 210], tolerance: 5}",
        "goal.at",
        "inside its safe distance",
    ),
    ("gains: {k_vo: -1.0, k_vg: 0.02}", "gains: {k_vo: 1.0, k_vg: 0.02}", "gains.k_vo", "negative"),
    ("gains: {k_vo: -1.0, k_vg: 0.02}", "gains: {k_vo: -1.0, k_vg: -0.02}", "gains.k_vg", ">= 0"),
    (
        "gains: {k_vo: -1.0, k_vg: 0.02}",
        "gains: {k_vo: -50.0, k_vg: 0.02}",
        "gains.k_vo",
        "k_vo * dt > -2",
    ),
    (
        "gains: {k_vo: -1.0, k_vg: 0.02}",
        "gains: {k_vo: -1.0, k_vg: 45}",
        "gains.k_vg",
        "k_vg * dt < 2",
    ),
    ("gains: {k_vo: -1.0, k_vg: 0.02}", "gains: {k_vo: abc}", "gains.k_vo", "string"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: 0, steps: 100}", "time.dt", "> 0"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: -0.1, steps: 100}", "time.dt", "> 0"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: fast, steps: 100}", "time.dt", "string"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: 0.05, steps: -1}", "time.steps", ">= 0"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: 0.05, save_every: 0}", "time.save_every", ">= 1"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: 0.05, tol: -1}", "time.tol", ">= 0"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: 0.05, max_travel: 0}", "time.max_travel", "> 0"),
    ("time: {dt: 0.05, steps: 100}", "time: {dt: 0.05, step: 100}", "time.step", "unknown key"),
    ("time: {dt: 0.05, steps: 100}", "time: [0.05]", "time", "mapping"),
]


def _line_of(text: str, needle: str) -> int:
    for i, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(needle)


@pytest.mark.parametrize(("old", "new", "key", "message"), CASES)
def test_validation_errors(tmp_path: Path, old: str, new: str, key: str, message: str) -> None:
    assert old in BASE
    text = BASE.replace(old, new)
    path = write(tmp_path, text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    err = info.value
    assert err.key == key
    assert message in str(err)
    assert err.file == str(path)
    assert err.line is not None and err.line <= len(text.splitlines())


def test_error_line_numbers(tmp_path: Path) -> None:
    text = BASE.replace("time: {dt: 0.05, steps: 100}", "time:\n  steps: 100\n  dt: -1")
    with pytest.raises(ScenarioError) as info:
        load_scenario(write(tmp_path, text))
    assert info.value.line == _line_of(text, "dt: -1")
    assert str(info.value).startswith(f"{tmp_path / 'scenario.yaml'}:{info.value.line}: time.dt")


def test_robot_starting_inside_obstacle(tmp_path: Path) -> None:
    text = BASE.replace("{at: [200, 220], safe_distance: 25}", "{at: [10, 10], safe_distance: 5}")
    with pytest.raises(
        ScenarioError, match=r"robot \d+ starts at .* inside its safe distance 5 .*seed 1"
    ):
        load_scenario(write(tmp_path, text))
    text = BASE.replace("init: {box: [[0, 0], [20, 20]]}", "init: {positions: [[0,0],[199,210]]}")
    text = text.replace("count: 5", "count: 2")
    with pytest.raises(ScenarioError) as info:
        load_scenario(write(tmp_path, text))
    assert info.value.key == "robots.init.positions[1]"
    assert "robot 1 starts at (199, 210)" in str(info.value)


@pytest.mark.parametrize(
    ("text", "message"),
    [("", "rules: missing"), ("- 1\n- 2\n", "mapping"), ("rules: [1\n", "invalid YAML")],
)
def test_bad_documents(tmp_path: Path, text: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message.replace("[", r"\[")):
        load_scenario(write(tmp_path, text))


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="file not found"):
        load_scenario(tmp_path / "nope.yaml")


def test_rules_errors_propagate(tmp_path: Path) -> None:
    path = write(tmp_path, BASE, rules="distance: -3\npartition: {u: [-1, 0, 1], a: [-1, 0, 1]}\n")
    with pytest.raises(RuleFileError) as info:
        load_scenario(path)
    assert not isinstance(info.value, ScenarioError)
    path = write(tmp_path, BASE.replace("rules.yaml", "missing.yaml"))
    with pytest.raises(RuleFileError, match="file not found"):
        load_scenario(path)


def test_overrides(tmp_path: Path) -> None:
    path = write(tmp_path, BASE)
    sc = load_scenario(
        path,
        overrides=[
            "gains.k_vg=0.05",
            "robots.count=40",
            "obstacles[0].safe_distance=30",
            "time.dt=1e-2",
            "robots.init.box=[[0, 0], [50, 50]]",
        ],
    )
    assert sc.gains.k_vg == 0.05 and sc.robots.count == 40
    assert sc.obstacles[0].safe_distance == 30.0 and sc.time.dt == 0.01
    assert sc.robots.box == ((0.0, 0.0), (50.0, 50.0))
    assert sc.initial_positions().shape == (40, 2)
    assert sc.data["robots"]["count"] == 40
    assert load_scenario(path, overrides=["goal=null"]).goal is None
    assert load_scenario(path, overrides=["obstacles=[]"]).obstacles == ()
    sc = load_scenario(write(tmp_path, "rules: rules.yaml\n"), overrides=["goal.at=[5, 5]"])
    assert sc.goal is not None and sc.goal.at == (5.0, 5.0)


def test_override_validation_mentions_set(tmp_path: Path) -> None:
    path = write(tmp_path, BASE)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path, overrides=["time.dt=0"])
    assert info.value.key == "time.dt" and info.value.line is None
    assert "(from --set)" in str(info.value)
    with pytest.raises(ScenarioError, match="unknown key 'colour'"):
        load_scenario(path, overrides=["robots.colour=red"])


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("gains.k_vg", "KEY=VALUE"),
        ("=3", "KEY=VALUE"),
        ("gains..k=3", "KEY=VALUE"),
        ("obstacles[3].at=[1, 2]", "no list item obstacles[3]"),
        ("gains.k_vg=[1", "bad value"),
        ("gains.k_vo.x=1", "not a mapping"),
    ],
)
def test_bad_overrides(tmp_path: Path, override: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message.replace("[", r"\[")):
        load_scenario(write(tmp_path, BASE), overrides=[override])


def test_parse_override_types() -> None:
    assert parse_override("a.b=3") == (("a", "b"), 3)
    assert parse_override("a=0.5") == (("a",), 0.5)
    assert parse_override("a=[1, 2]") == (("a",), [1, 2])
    assert parse_override("a={x: 1}") == (("a",), {"x": 1})
    assert parse_override("a=yes") == (("a",), True)
    data, touched = apply_overrides(None, ["x.y=1"])
    assert data == {"x": {"y": 1}} and touched == {("x", "y")}


def test_odd_documents_give_clean_errors(tmp_path: Path) -> None:
    # a NUL byte in the rules path (YAML escape): an error on the rules key, not a ValueError
    path = write(tmp_path, 'rules: "rules\\0.yaml"\n')
    with pytest.raises(ScenarioError, match="NUL") as info:
        load_scenario(path)
    assert info.value.key == "rules" and info.value.line == 1
    # nesting deeper than the YAML parser's recursion: the scenario, then the rules file
    path = write(tmp_path, "rules: rules.yaml\nrobots: " + "[" * 3000 + "]" * 3000 + "\n")
    with pytest.raises(ScenarioError, match="nested too deeply"):
        load_scenario(path)
    path = write(tmp_path, "rules: rules.yaml\n", rules="distance: " + "[" * 3000 + "]" * 3000)
    with pytest.raises(RuleFileError, match="nested too deeply"):
        load_scenario(path)
    with pytest.raises(ScenarioError, match="nested too deeply"):
        load_scenario(path, overrides=["robots=" + "[" * 3000 + "]" * 3000])
    # non-string keys are shown as YAML writes them
    with pytest.raises(ScenarioError, match="unknown key null") as info:
        load_scenario(write(tmp_path, "rules: rules.yaml\nnull: 3\n"))
    assert info.value.key == "null"


def test_override_next_to_file_value_is_named(tmp_path: Path) -> None:
    # --set robots.init.positions adds to the file's robots.init, which has a box already
    with pytest.raises(ScenarioError, match=r"exactly one .*after --set robots\.init\.positions"):
        load_scenario(write(tmp_path, BASE), overrides=["robots.init.positions=[[0, 0]]"])
    # the whole mapping replaced works
    sc = load_scenario(
        write(tmp_path, BASE), overrides=["robots.init={positions: [[0, 0]]}", "robots.count=1"]
    )
    assert sc.robots.count == 1 and sc.robots.box is None


def test_long_override_is_shortened_in_messages(tmp_path: Path) -> None:
    bad = "gains.k_vg=[" + "1, " * 500
    with pytest.raises(ScenarioError) as info:
        load_scenario(write(tmp_path, BASE), overrides=[bad])
    assert " ... " in str(info.value) and len(str(info.value)) < 400


def _documented_defaults() -> dict[str, str]:
    """``key -> default`` cells of the key table of docs/scenario.rst."""
    text = (Path(__file__).resolve().parents[2] / "docs" / "scenario.rst").read_text("utf-8")
    rows = text.split("   * - ")[1:]
    out = {}
    for row in rows:
        cells = [c.strip() for c in row.split("\n     - ")]
        if len(cells) >= 3 and cells[0].startswith("``"):
            out[cells[0].strip("`")] = " ".join(cells[2].split())
    return out


def test_reference_page_documents_every_key_and_default(tmp_path: Path) -> None:
    import fuzzynsb.swarm.scenario as scn

    documented = _documented_defaults()
    keys = {*scn._TOP_KEYS}
    keys |= {f"robots.{k}" for k in scn._ROBOT_KEYS} | {f"robots.init.{k}" for k in scn._INIT_KEYS}
    keys |= {f"obstacles[i].{k}" for k in scn._OBSTACLE_KEYS}
    keys |= {f"goal.{k}" for k in scn._GOAL_KEYS} | {f"gains.{k}" for k in scn._GAIN_KEYS}
    keys |= {f"time.{k}" for k in scn._TIME_KEYS}
    assert keys <= set(documented), keys - set(documented)
    # the numeric defaults on the page are the parser's: a file with only the rules key,
    # and a goal without a tolerance
    sc = load_scenario(write(tmp_path, "rules: rules.yaml\ngoal: {at: [500, 500]}\n"))
    parsed = {
        "robots.count": sc.robots.count,
        "robots.dim": sc.robots.dim,
        "robots.seed": sc.robots.seed,
        "goal.tolerance": sc.goal.tolerance if sc.goal else None,
        "gains.k_vo": sc.gains.k_vo,
        "gains.k_vg": sc.gains.k_vg,
        "time.dt": sc.time.dt,
        "time.steps": sc.time.steps,
        "time.tol": sc.time.tol,
    }
    for key, value in parsed.items():
        cell = documented[key].split()[0].strip("`")
        assert float(cell) == value, (key, cell, value)
    assert sc.time.save_every == max(1, 5000 // 200)  # "max(1, steps // 200)"
    assert "max(1, steps // 200)" in documented["time.save_every"]
    assert sc.time.max_travel == sc.design.distance  # "d of the rules file"
    assert sc.robots.box == ((0.0, 0.0), (100.0, 100.0))  # "[[0, ...], [100, ...]]"
