"""``fuzzynsb convert`` and ``fuzzynsb optimize -o best.fis``."""

from __future__ import annotations

from pathlib import Path

import pytest

from fuzzynsb.cli import main
from fuzzynsb.formats import load_design, load_spec
from fuzzynsb.fuzzy.design import load_design as load_yaml_design

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_convert_reports_and_writes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "paper.fcl"
    assert main(["convert", str(EXAMPLES / "paper.yaml"), str(out)]) == 0
    assert capsys.readouterr().out.strip().endswith("paper.fcl (fcl)")
    text = out.read_text()
    assert text.startswith("(* fuzzynsb: distance=10 *)") and "METHOD : COGS;" in text
    assert main(["convert", str(tmp_path / "missing.fis"), str(tmp_path / "x.yaml")]) == 2
    assert "missing.fis: file not found" in capsys.readouterr().err
    assert main(["convert", str(EXAMPLES / "paper.yaml"), str(out), "--to", "xls"]) == 2


@pytest.mark.slow
def test_optimize_writes_the_users_format(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = tmp_path / "paper.fis"
    assert main(["convert", str(EXAMPLES / "paper.yaml"), str(src)]) == 0
    best_fis, best_yaml = tmp_path / "best.fis", tmp_path / "best.yaml"
    assert main(["optimize", str(src), "--robots", "10", "-o", str(best_fis)]) == 0
    assert (
        main(["optimize", str(EXAMPLES / "paper.yaml"), "--robots", "10", "-o", str(best_yaml)])
        == 0
    )
    capsys.readouterr()
    text = best_fis.read_text()
    assert "[System]" in text and "Type='sugeno'" in text
    a, b = load_design(best_fis), load_yaml_design(best_yaml)
    assert a.pieces == b.pieces and a.distance_exact == b.distance_exact == 10
    assert load_spec(best_fis).centers_exact == b.spec.centers_exact


@pytest.mark.slow
def test_verify_replays_of_a_fis_without_distance_load(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from fuzzynsb.swarm.scenario import load_scenario

    fis = Path(__file__).resolve().parent / "data" / "paper_matlab.fis"
    out = tmp_path / "v"
    argv = [
        "verify",
        str(fis),
        "--distance",
        "10",
        "--robots",
        "2",
        "--runs",
        "2",
        "--steps",
        "2000",
    ]
    assert main([*argv, "--out", str(out), "--json"]) in (0, 1)
    capsys.readouterr()
    replays = sorted((out / "N2").glob("*.yaml"))
    assert replays
    for path in replays:  # the scenario carries distance: the .fis has none
        assert load_scenario(path).design.distance_exact == 10


@pytest.mark.parametrize("ext", ["fis", "fcl", "fll"])
def test_names_that_the_format_cannot_hold(
    ext: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = tmp_path / "odd.yaml"
    text = (EXAMPLES / "paper.yaml").read_text()
    src.write_text(text.replace("PM:", "'P M':").replace("[PM, PM]", "['P M', 'P M']"))
    assert main(["design", str(src)]) == 0  # a valid rules.yaml
    out = tmp_path / f"odd.{ext}"
    capsys.readouterr()
    assert main(["convert", str(src), str(out)]) == 2
    assert "term name 'P M' cannot be written" in capsys.readouterr().err
    assert not out.exists()
