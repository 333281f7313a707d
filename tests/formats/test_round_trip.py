"""Round trips ``yaml -> fis|fcl|fll -> yaml`` keep ``design --json``, exactly.

Over the bundled examples through the command line, and as a hypothesis property over the
designs of :func:`fuzzynsb.fuzzy.strategies.designs` (all kinds: partitions of unity,
non-monotone and linear-fractional trapezoid designs, with rationals such as 1/3 that no
decimal writes: the ``fuzzynsb:`` comment keeps them).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from hypothesis import given

from fuzzynsb.cli import main
from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats import design_text, load_spec, parse_design
from fuzzynsb.fuzzy.constants import derive_constants
from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.spec import spec_to_yaml
from fuzzynsb.fuzzy.strategies import DESIGN_KINDS, designs

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
FORMATS = ("fis", "fcl", "fll")
NAMES = ("paper", "strong", "nf2", "weak", "wiggly", "trapezoids", "gaussian")


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, object]:
    code = main(["design", *argv, "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code in (0, 1)
    out.pop("rules")
    return out


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("name", NAMES)
def test_cli_round_trip_keeps_design_json(
    name: str, fmt: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = EXAMPLES / f"{name}.yaml"
    if not src.exists():
        pytest.skip(f"no examples/{name}.yaml")
    mid, back = tmp_path / f"d.{fmt}", tmp_path / "back.yaml"
    assert main(["convert", str(src), str(mid)]) == 0
    assert main(["convert", str(mid), str(back)]) == 0
    capsys.readouterr()
    want = _json(capsys, str(src))
    assert _json(capsys, str(mid)) == want
    assert _json(capsys, str(back)) == want


def _same(a: Design, b: Design) -> None:
    assert derive_constants(a).to_dict() == derive_constants(b).to_dict()
    assert a.pieces == b.pieces
    assert a.spec.input == b.spec.input
    assert a.spec.rules == b.spec.rules


@pytest.mark.slow
@given(designs(kinds=DESIGN_KINDS))
def test_round_trip_property(design: Design) -> None:
    for fmt in FORMATS:
        text = design_text(design.spec, fmt)
        once = parse_design(text, fmt)
        _same(build_design(once), design)
        # and back to rules.yaml
        again = parse_rules(yaml.safe_load(spec_to_yaml(once)))
        _same(build_design(again), design)
        # a second export is the same text: nothing drifts
        assert design_text(once, fmt) == text


def test_distance_option_overrides_and_is_required(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = Path(__file__).resolve().parent / "data"
    code = main(["design", str(data / "paper_matlab.fis")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "paper_matlab.fis: distance:" in err and "--distance" in err
    got = _json(capsys, str(data / "paper_matlab.fis"), "--distance", "10")
    assert got == _json(capsys, str(EXAMPLES / "paper.yaml"))
    # it overrides a yaml file's own distance too
    d8 = _json(capsys, str(EXAMPLES / "paper.yaml"), "--distance", "8")
    assert d8["exact"]["distance"] == "8"  # type: ignore[index]
    assert main(["design", str(EXAMPLES / "paper.yaml"), "--distance", "-1"]) == 2
    assert "--distance" in capsys.readouterr().err


def test_format_option_for_a_misleading_extension(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (Path(__file__).resolve().parent / "data" / "paper.fll").read_text()
    odd = tmp_path / "paper.txt"
    odd.write_text(text)
    assert main(["design", str(odd), "--distance", "10"]) == 2  # read as yaml: not a mapping
    capsys.readouterr()
    assert _json(capsys, str(odd), "--format", "fll", "--distance", "10") == _json(
        capsys, str(EXAMPLES / "paper.yaml")
    )
    assert (
        main(
            [
                "convert",
                str(odd),
                str(tmp_path / "x.out"),
                "--format",
                "fll",
                "--distance",
                "10",
                "--to",
                "fcl",
            ]
        )
        == 0
    )
    assert load_spec(tmp_path / "x.out", format="fcl").distance_exact == 10


def test_scenario_rules_in_another_format(tmp_path: Path) -> None:
    from fuzzynsb.swarm.scenario import load_scenario

    data = Path(__file__).resolve().parent / "data"
    scen = tmp_path / "s.yaml"
    scen.write_text(f"rules: {data / 'paper_points.fcl'}\ndistance: 10\nrobots: {{count: 3}}\n")
    assert load_scenario(scen).design.distance_exact == 10
    scen.write_text(f"rules: {data / 'paper_points.fcl'}\nrobots: {{count: 3}}\n")
    with pytest.raises(RuleFileError, match=r"paper_points\.fcl: distance: .*--distance"):
        load_scenario(scen)
