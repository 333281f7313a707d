"""What fuzzynsb cannot represent is refused: one error naming the file, the line, the construct.

Each case edits one line of a fixture; the error must carry that line (counted here from the
edited text, independently of the parser) and name the construct.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from fuzzynsb.cli import main
from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats import load_spec

DATA = Path(__file__).resolve().parent / "data"

#: fixture | old text | new text ("-": removed) | words the message must contain ...
_TABLE = r"""
paper_matlab.fis | NumInputs=1 | NumInputs=2 | NumInputs | one input
paper_matlab.fis | MF7='PB':'constant',[1] | MF7='PB':'linear',[0.1 1] | first-order
paper_matlab.fis | 7, 7 (1) : 1 | 7, 7 (1) : 2 | OR
paper_matlab.fis | 7, 7 (1) : 1 | -7, 7 (1) : 1 | NOT
paper_matlab.fis | 7, 7 (1) : 1 | 7, 7 (0.5) : 1 | weight 0.5
paper_matlab.fis | MF6='PM':'trimf',[10 25 50] | MF6='PM':'gbellmf',[10 2 25] | gbellmf
paper_matlab.fis | DefuzzMethod='wtaver' | DefuzzMethod='wtsum' | wtsum | wtaver
gaussian_mamdani.fis | DefuzzMethod='centroid' | DefuzzMethod='bisector' | bisector
gaussian_mamdani.fis | AggMethod='max' | AggMethod='sum' | AggMethod
paper_matlab.fis | 7, 7 (1) : 1 | 6, 7 (1) : 1 | already has a rule
paper_matlab.fis | 7, 7 (1) : 1 | 0, 7 (1) : 1 | term index 0 | from 1 to 7
paper_matlab.fis | 7, 7 (1) : 1 | 7, 0 (1) : 1 | term index 0 | from 1 to 7
paper_points.fcl | RULE 7 : IF u IS PB THEN f IS PB; | RULE 7 : IF u IS PB OR u IS PM THEN f IS PB; | OR
paper_points.fcl | RULE 7 : IF u IS PB THEN f IS PB; | RULE 7 : IF u IS NOT PB THEN f IS PB; | NOT
paper_points.fcl | RULE 7 : IF u IS PB THEN f IS PB; | RULE 7 : IF u IS very PB THEN f IS PB; | hedge
paper_points.fcl | RULE 7 : IF u IS PB THEN f IS PB; | RULE 7 : IF u IS PB THEN f IS PB WITH 0.5; | weight
paper_points.fcl | TERM PM := (10, 0) (25, 1) (50, 0); | TERM PM := sigm 2 25; | unknown membership shape 'sigm'
paper_points.fcl | TERM PM := (10, 0) (25, 1) (50, 0); | TERM PM := (10, 0) (25, 0.5) (50, 0); | not a triangle
paper_points.fcl | METHOD : COGS; | METHOD : COA; | COA
paper_points.fcl |     u : REAL; |     u : REAL;\n    v : REAL; | second input
paper_points.fcl | RULE 7 : IF u IS PB THEN f IS PB; | - | 'PB' has no rule
paper.fll | term: PB Constant 1.000 | term: PB Linear 0.1 1.000 | Takagi-Sugeno
paper.fll | rule: if u is PB then f is PB | rule: if u is PB or u is PM then f is PB | OR
paper.fll | rule: if u is PB then f is PB | rule: if u is very PB then f is PB | hedge
paper.fll | rule: if u is PB then f is PB | rule: if u is PB then f is PB with 0.5 | weight
paper.fll | term: PM Triangle 10.000 25.000 50.000 | term: PM Bell 25 10 2 | Bell
paper.fll | defuzzifier: WeightedAverage TakagiSugeno | defuzzifier: WeightedSum | WeightedSum
"""
CASES = [
    (name, old.replace("\\n", "\n"), "" if new == "-" else new.replace("\\n", "\n"), words)
    for name, old, new, *words in (line.split(" | ") for line in _TABLE.strip().splitlines())
]


@pytest.mark.parametrize(("name", "old", "new", "words"), CASES)
def test_refused_with_line_and_construct(
    name: str, old: str, new: str, words: list[str], tmp_path: Path
) -> None:
    text = (DATA / name).read_text()
    assert text.count(old) == 1
    edited = text.replace(old, new)
    before = text[: text.index(old)]
    # the line of the edit (the edit's first line; a removed rule: its block's line is named)
    line = before.count("\n") + 1
    path = tmp_path / name
    path.write_text(edited)
    with pytest.raises(RuleFileError) as info:
        load_spec(path, distance=Fraction(10))
    err = info.value
    message = str(err)
    assert "\n" not in message
    assert message.startswith(f"{path}:")
    for w in words:
        assert w in message, message
    if new:  # an edited line is named exactly
        assert err.line is not None
        assert line <= err.line <= line + new.count("\n"), (err.line, line, message)
    else:
        assert err.line is not None


def test_cli_refusal_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = (DATA / "paper_matlab.fis").read_text().replace("7, 7 (1) : 1", "7, 7 (1) : 2")
    path = tmp_path / "or.fis"
    path.write_text(text)
    assert main(["design", str(path), "--distance", "10"]) == 2
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert len(lines) == 1
    n = text.splitlines().index("7, 7 (1) : 2") + 1
    assert lines[0].startswith(f"fuzzynsb design: error: {path}:{n}: [Rules]: connection 2 (OR)")
