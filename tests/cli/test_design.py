"""``fuzzynsb design`` in-process: reports, JSON, plot, exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fuzzynsb.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
KEYS = {
    "nf",
    "distance",
    "defuzzify",
    "peaks",
    "centers",
    "A_min",
    "A_max",
    "G_amin",
    "G_amax",
    "G_rmin",
    "G_rmax",
    "alpha",
    "beta",
    "exact",
    "conditions",
}
CONDITIONS = {
    "zero_at_zero",
    "attraction_positive",
    "repulsion_negative",
    "monotone",
    "partition_of_unity",
    "covered",
}


def test_report(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", str(EXAMPLES / "paper.yaml")]) == 0
    out = capsys.readouterr().out
    assert "G_amin" in out and "1/50" in out and "exact rational arithmetic" in out
    assert "Result: valid design" in out


def test_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", str(EXAMPLES / "paper.yaml"), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) >= KEYS
    assert set(data["conditions"]) == CONDITIONS
    assert all(isinstance(v, bool) for v in data["conditions"].values())
    assert data["exact"]["G_amin"] == "1/50"
    assert data["nf"] == 3 and data["peaks"][3] == 0.0


@pytest.mark.slow
def test_plot_is_written_atomically(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sub" / "force.png"
    assert main(["design", str(EXAMPLES / "nf2.yaml"), "--plot", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == ["force.png"]  # no temp file left


def test_eq4_violation_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text("distance: 10\npartition: {u: [-10, 0, 10], a: [-1, 0.1, 1]}\n")
    assert main(["design", str(p)]) == 1
    out = capsys.readouterr().out
    assert "FAIL  F(0) = 0" in out and "violates eq. (4): zero_at_zero" in out
    assert main(["design", str(p), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["conditions"]["zero_at_zero"] is False


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        ("distance: 10\npartition: {u: [-10, 0], a: [-1, 0]}\n", "odd number"),
        ("distance: [\n", "invalid YAML"),
        (
            "distance: 10\npartition: {u: [-10, 0, 10], a: [-1, 0, 1]}\nextra: 1\n",
            "unknown key 'extra'",
        ),
    ],
)
def test_invalid_input_exits_2_without_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str, fragment: str
) -> None:
    p = tmp_path / "r.yaml"
    p.write_text(content)
    assert main(["design", str(p)]) == 2
    err = capsys.readouterr().err
    assert fragment in err and str(p) in err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_missing_file_and_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["design", str(tmp_path / "none.yaml")]) == 2
    assert "file not found" in capsys.readouterr().err
    assert main(["design"]) == 2
    assert main(["nosuchcommand"]) == 2
    assert main(["--version"]) == 0


@pytest.mark.parametrize(
    ("argv", "kind"),
    [
        (["simulate", str(EXAMPLES / "paper.yaml")], "this is a rules file"),
        (["simulate", str(EXAMPLES / "strong.yaml")], "this is a rules file"),
        (["design", str(EXAMPLES / "aggregation.yaml")], "this is a scenario file"),
        (["verify", str(EXAMPLES / "obstacles.yaml"), "--robots", "2"], "this is a scenario file"),
    ],
)
def test_a_file_of_the_other_kind_is_named(
    argv: list[str], kind: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A rules file where a scenario is wanted (and the reverse) says what it is, in one line."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and kind in err[0] and Path(argv[1]).name in err[0], err
