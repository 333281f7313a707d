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
paper_points.fcl | TERM PM := (10, 0) (25, 1) (50, 0); | TERM PM := sigm 2 25; | unsupported membership shape 'sigm'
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
paper_fuzzylite6.fcl | RULE 7 : if u is PB then f is PB | RULE 7 : if u is PB or u is PM then f is PB | RULE 7 | OR in a rule
paper_fuzzylite6.fcl | RULE 3 : if u is NS then f is NS | RULE 3 : if u is very NS then f is NS | hedge 'very'
paper_fuzzylite6.fcl | RULE 3 : if u is NS then f is NS | RULE 3 : if u is NS then f is NS and f is NM | second conclusion
paper_fuzzylite6.fcl | TERM PM := Triangle 10.000 25.000 50.000; | TERM PM := Sigmoid 25.000 0.500; | TERM PM | unsupported membership shape 'Sigmoid'
paper_fuzzylite6.fcl | TERM PM := Triangle 10.000 25.000 50.000; | TERM PM := Triangle 10.000 25.000 50.000 0.500; | height 0.500
paper_fuzzylite6.fcl | TERM PB := 1.000; | TERM PB := FUNCTION (u * 0.8); | TERM PB | FUNCTION term | first-order
paper_fuzzylite6.fcl | DEFAULT := nan; | DEFAULT := nan \| NC;\n  ENABLED : FALSE; | ENABLED | disabled
paper_fuzzylite6.fcl | RULEBLOCK rules | RULEBLOCK rules\n  ENABLED : FALSE; | ENABLED | disabled
paper_fuzzylite6.fcl | METHOD : COGS; | METHOD : COGSS; | METHOD : COGSS
paper_fuzzylite6.fcl | END_RULEBLOCK | END_RULEBLOCK\nRULEBLOCK more\n  RULE 1 : if u is PB then f is PB\nEND_RULEBLOCK | second RULEBLOCK
trapezoids_jfuzzylogic_range.fcl | TERM PB := TRAPE 15 30 40 40; | TERM PB := SIGM 2 30; | TERM PB | unsupported membership shape 'SIGM'
trapezoids_jfuzzylogic_range.fcl | TERM PS := TRAPE 0 5 15 25; | TERM PS := TRAPE 0 5 15 top; | 'top' is a name
trapezoids_jfuzzylogic_range.fcl | RULE 5 : IF u IS PB THEN f IS PB; | RULE 5 : IF u IS PB AND u IS PS THEN f IS PB; | AND in a rule
trapezoids_jfuzzylogic_range.fcl | RULE 5 : IF u IS PB THEN f IS PB; | RULE 5 : IF (u IS PB) THEN f IS PB; | parenthesised
trapezoids_jfuzzylogic_range.fcl | RULE 5 : IF u IS PB THEN f IS PB; | RULE 5 : IF u IS NOT PB THEN f IS PB; | NOT in a rule
trapezoids_jfuzzylogic_range.fcl | RULE 5 : IF u IS PB THEN f IS PB; | RULE 5 : IF u IS PB THEN f IS PB, f IS PS; | second conclusion
trapezoids_jfuzzylogic_range.fcl | 	u : REAL; RANGE := (-10 .. 40); | 	u : REAL; RANGE := (-10 .. 40);\n	v : REAL; | second input variable 'v'
trapezoids_jfuzzylogic_range.fcl | 	f : REAL; RANGE := (-0.95 .. 0.95); | 	f : REAL; RANGE := (-0.95 .. 0.95);\n	g : REAL; | second output variable 'g'
trapezoids_jfuzzylogic_range.fcl | METHOD : COGS; | METHOD : COGS;\n	METHOD : COG; | METHOD given twice
trapezoids_jfuzzylogic_range.fcl | ACT : MIN; | ACT : MIN;\n	ACT : PROD; | ACT given twice
trapezoids_jfuzzylogic_range.fcl | TERM NB := TRAPE -10 -10 -8 -4; | RANGE := (-10 .. 40);\n	TERM NB := TRAPE -10 -10 -8 -4; | RANGE given twice
trapezoids_jfuzzylogic_range.fcl | END_FUNCTION_BLOCK | END_FUNCTION_BLOCK\n\nFUNCTION_BLOCK second | second FUNCTION_BLOCK
trapezoids_jfuzzylogic_range.fcl | END_FUNCTION_BLOCK | END_FUNCTION_BLOCK\nEND_VAR | text after it
trapezoids_jfuzzylogic_range.fcl | TERM ZE := TRIAN -3 0 5; | TERM ZE := TRIAN -3 0 1e999; | TERM ZE | beyond
trapezoids_jfuzzylogic_range.fcl | TERM PB := 0.95; | TERM PB := 1e999; | TERM PB | beyond
trapezoids_jfuzzylogic_range.fcl | TERM PB := 0.95; | TERM PB := -9.5e15; | TERM PB | beyond
trapezoids_jfuzzylogic_range.fcl | /* a trapezoid with a one-point plateau */ | /* a trapezoid with a one-point plateau | '/*' never closed
trapezoids_jfuzzylogic_range.fcl | DEFAULT := 0; | DEFAULT := 0 \| 1; | DEFAULT | 'NC'
trapezoids_jfuzzylogic_range.fcl | DEFAULT := 0; | DEFAULT = 0; | DEFAULT | ':='
paper_octave.fis | NumRules = 7 | NumRules = 5 | NumRules=5 but 7 rule lines
paper_octave.fis | NumRules = 7 | NumRules = 1000000000 | NumRules=1000000000 but 7
paper_octave.fis | Name = 'paper' | Name = 'paper | unbalanced quotes
paper_octave.fis | Type = 'sugeno' | Type = sugeno' | unbalanced quotes
paper_octave.fis |  7, 7 (1) : 1 |  7 7 (1) : 1 | cannot read rule
paper_octave.fis |  7, 7 (1) : 1 |  7, 7 (1) : 1 junk | cannot read rule
paper_octave.fis |  7, 7 (1) : 1 |  7, 7, (1) : 1 | cannot read rule
paper_octave.fis |  7, 7 (1) : 1 |  7 6, 7 (1) : 1 | 2 input indices
paper_octave.fis |  7, 7 (1) : 1 |  7.2, 7 (1) : 1 | Octave's hedge
paper_octave.fis | MF7 = 'PB' : 'trimf', [25 50 50] | MF7 = 'PB' : 'sigmf', [2 50] | 'sigmf'
paper_matlab.fis | AndMethod='prod' | AndMethod='prod'\nAndMethod='min' | AndMethod given twice
trapezoids_fuzzylite.fll | enabled: true\n  conjunction: none | enabled: false\n  conjunction: none | RuleBlock enabled | disabled rule block
trapezoids_fuzzylite.fll | defuzzifier: WeightedAverage TakagiSugeno | defuzzifier: WeightedAverage TakagiSugeno\n  defuzzifier: Centroid 100 | defuzzifier given twice
trapezoids_fuzzylite.fll | term: PB Trapezoid 15.000 30.000 40.000 40.000 | term: PB Sigmoid 30.000 0.500 | unsupported membership shape 'Sigmoid'
"""


def _text(cell: str) -> str:
    r"""A table cell: ``\n`` is a new line, ``\|`` a bar (cells are split on `` | ``)."""
    return cell.replace("\\n", "\n").replace("\\|", "|")


CASES = [
    (_text(name), _text(old), "" if new == "-" else _text(new), [_text(w) for w in words])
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


@pytest.mark.parametrize(
    ("fmt", "text"),
    [
        ("fcl", "FUNCTION_BLOCK x\n" + "a" * 100_000 + "\n"),
        ("fcl", "FUNCTION_BLOCK x\nVAR_INPUT\n  u\x00\x1b[2J : REAL;\nEND_VAR\n"),
        ("fis", "[System]\nName='x'\n" + "MF1" + "=" * 50_000 + "\x00\n"),
        ("fll", "Engine: x\n" + "\x00z" * 10_000 + "\n"),
        ("fll", (DATA / "paper.fll").read_text().replace("WeightedAverage", "W\x1b[2J" * 300)),
    ],
)
def test_message_is_short_and_escaped(fmt: str, text: str, tmp_path: Path) -> None:
    from fuzzynsb.formats.draft import MAX_QUOTE

    path = tmp_path / f"x.{fmt}"
    path.write_text(text)
    with pytest.raises(RuleFileError) as info:
        load_spec(path, distance=Fraction(10))
    message = str(info.value)
    assert len(message) < len(str(path)) + 3 * MAX_QUOTE + 40
    assert not any(ord(c) < 32 or ord(c) == 127 for c in message), repr(message)
