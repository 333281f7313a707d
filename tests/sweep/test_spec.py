"""SWEEP.yaml validation: every problem is one line naming the file, the line and the key."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from fuzzynsb.cli import main
from fuzzynsb.errors import InputError, LimitError
from fuzzynsb.io.limits import MAX_MAGNITUDE, MAX_SEED, MAX_SWEEP_POINTS, MAX_VERIFY_ROBOTS
from fuzzynsb.sweep.spec import load_sweep, point_count
from tests.sweep.conftest import EXAMPLES, write

STRONG = EXAMPLES / "strong.yaml"


def test_axes_in_file_order(tmp_path: Path, box_scenario: Path) -> None:
    f = write(
        tmp_path / "s.yaml",
        f"task: simulate\nscenario: {box_scenario.name}\nrepeat: 2\n"
        "grid:\n  gains.k_vg: [0.01, 0.1]\n  robots: [3, 5]\n  partition.a[4]: [0.4]\n"
        f"  rules: [{STRONG}]\n",
    )
    spec = load_sweep(f)
    assert [(a.key, a.kind) for a in spec.axes] == [
        ("gains.k_vg", "scenario"),
        ("robots", "special"),
        ("partition.a[4]", "design"),
        ("rules", "rules"),
    ]
    assert spec.scenario == tmp_path / "box.yaml"
    assert spec.axes[0].texts == ("0.01", "0.1")
    assert spec.repeat == 2


@pytest.mark.parametrize(
    ("body", "line", "key", "fragment"),
    [
        ("grid:\n  speed: [1, 2]\n", 4, "grid.speed", "unknown grid key 'speed'"),
        ("grid:\n  robots: [3, x]\n", 4, "grid.robots[1]", "got string 'x'"),
        ("grid:\n  robots: [1]\n", 4, "grid.robots[0]", "integer from 2"),
        ("grid:\n  dim: [4]\n", 4, "grid.dim[0]", "from 1 to 3"),
        ("grid:\n  robots: []\n", 4, "grid.robots", "non-empty list"),
        ("grid:\n  robots: 5\n", 4, "grid.robots", "non-empty list"),
        ("grid:\n  robots: [3, 3]\n", 4, "grid.robots", "listed twice"),
        ("grid:\n  partition.a[9]: [1]\n", 4, "grid.partition.a[9][0]", "no list item"),
        ("grid:\n  gains.k_vg: [1]\n", 4, "grid.gains.k_vg", "unknown grid key"),
        ("repeat: 0\ngrid: {robots: [3]}\n", 3, "repeat", "integer from 1"),
        ("repeat: 2\ngrid: {seed: [1]}\n", 3, "repeat", "either repeat or grid.seed"),
        ("counts: {runs: 0}\ngrid: {robots: [3]}\n", 3, "counts.runs", "integer from 1"),
        ("grid: {}\n", 3, "grid", "at least one key"),
        ("bogus: 1\ngrid: {robots: [3]}\n", 3, "bogus", "unknown key"),
    ],
)
def test_bad_sweep_files(tmp_path: Path, body: str, line: int, key: str, fragment: str) -> None:
    f = write(tmp_path / "s.yaml", f"task: certify\nrules: {STRONG}\n" + body)
    with pytest.raises(InputError) as info:
        load_sweep(f)
    err = info.value
    assert (err.file, err.line, err.key) == (str(f), line, key)
    assert fragment in str(err)
    assert "\n" not in str(err)


@pytest.mark.parametrize(
    ("head", "key", "fragment"),
    [
        ("task: simulate\nrules: r.yaml\n", "rules", "needs a scenario"),
        ("task: verify\nscenario: s.yaml\n", "scenario", "needs a design"),
        ("task: run\nrules: r.yaml\n", "task", "one of verify, certify, simulate"),
        ("task: certify\n", None, "exactly one base"),
    ],
)
def test_task_and_base(tmp_path: Path, head: str, key: str | None, fragment: str) -> None:
    f = write(tmp_path / "s.yaml", head + "grid: {robots: [3]}\n")
    with pytest.raises(InputError, match=fragment) as info:
        load_sweep(f)
    assert info.value.key == key


def test_cli_bad_file_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = write(tmp_path / "s.yaml", f"task: certify\nrules: {STRONG}\ngrid:\n  speed: [1]\n")
    assert main(["sweep", str(f), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert f"{f}:4: grid.speed: unknown grid key 'speed'" in err[0]
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("task", "grid", "key"),
    [
        ("verify", f"{{robots: [{MAX_VERIFY_ROBOTS + 1}]}}", "grid.robots"),
        ("certify", f"{{robots: [{MAX_MAGNITUDE + 1}]}}", "grid.robots[0]"),
        ("certify", f"{{seed: [{MAX_SEED + 1}]}}", "grid.seed[0]"),
        ("certify", "{seed: [1e100]}", "grid.seed[0]"),
    ],
)
def test_values_over_the_command_line_limits(
    tmp_path: Path, task: str, grid: str, key: str
) -> None:
    f = write(tmp_path / "s.yaml", f"task: {task}\nrules: {STRONG}\ngrid: {grid}\n")
    with pytest.raises(InputError) as info:
        load_sweep(f)
    assert (info.value.file, info.value.line, info.value.key) == (str(f), 3, key)


def test_point_count_checked_before_the_values(tmp_path: Path) -> None:
    # 400 x 300 values (one of them invalid) times repeat 1: refused for its size first
    a = ", ".join(["x", *(str(i) for i in range(399))])
    d = ", ".join(str(10 + i) for i in range(300))
    f = write(
        tmp_path / "s.yaml",
        f"task: certify\nrules: {STRONG}\ngrid:\n  partition.a[4]: [{a}]\n  distance: [{d}]\n",
    )
    with pytest.raises(LimitError, match=f"120000 points is over the limit of {MAX_SWEEP_POINTS}"):
        load_sweep(f)
    ok = write(
        tmp_path / "ok.yaml",
        f"task: certify\nrules: {STRONG}\nrepeat: 5\ngrid: {{robots: [3, 4]}}\n",
    )
    assert point_count(load_sweep(ok)) == 10


def test_base_must_be_a_regular_file(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "fifo.yaml")
    f = write(tmp_path / "s.yaml", "task: certify\nrules: fifo.yaml\ngrid: {robots: [3]}\n")
    with pytest.raises(InputError, match="not a regular file") as info:
        load_sweep(f)  # returns at once: the FIFO is not opened
    assert (info.value.line, info.value.key) == (2, "rules")
