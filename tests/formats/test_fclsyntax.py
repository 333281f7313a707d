"""FCL as jFuzzyLogic and fuzzylite write it: what is read alike, and which refusal comes first.

Each accepted edit changes how a fixture is written, not the controller: the design read must
equal the unedited fixture's. The refusals check the order the module promises -- the file's
structure first, then the first unsupported construct by line -- and the command line's one
line and exit code 2.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from fuzzynsb.cli import main
from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats import load_spec
from fuzzynsb.formats.fclsyntax import MAX_TOKENS

DATA = Path(__file__).resolve().parent / "data"

#: fixture, old text, new text: the same controller written another way
SAME = [
    # a ';' left out in the middle of a file of ';'-terminated rules (fuzzylite reads it)
    ("paper_points.fcl", "RULE 3 : IF u IS NS THEN f IS NS;", "RULE 3 : IF u IS NS THEN f IS NS"),
    ("paper_points.fcl", "DEFAULT := 0;", "DEFAULT := nan | NC;\n    LOCK : PREVIOUS | RANGE;"),
    ("paper_points.fcl", "ACT : MIN;", "ACT : MIN;\n    ENABLED : TRUE;"),
    ("paper_points.fcl", "FUNCTION_BLOCK paper", "/* C */ FUNCTION_BLOCK paper # fuzzylite's\n"),
    ("paper_points.fcl", "    AND : MIN;\n", "    AND : MIN; (* across\n lines *) OR : MAX;\n"),
    ("paper_points.fcl", "RULE 2 : IF", "RULE 2 : if"),
    ("paper_points.fcl", "RULE 2 : IF u IS NM", "RULE r2 : IF u IS NM"),
    # a rule over two lines (jFuzzyLogic), and fuzzylite's rule without its name
    (
        "trapezoids_jfuzzylogic_range.fcl",
        "RULE 1 : IF u IS NB THEN f IS NB;",
        "RULE 1 : IF u IS NB\n\t\tTHEN f IS NB;",
    ),
    ("paper_fuzzylite6.fcl", "RULE 4 : if u is ZE", "RULE if u is ZE"),
    ("paper_fuzzylite6.fcl", "then f is NB\n", "then f is NB with 1.000\n"),
    ("paper_fuzzylite6.fcl", "-10.000 -10.000 -6.000;", "-10.000 -10.000 -6.000 1.000;"),
    ("paper_fuzzylite6.fcl", "  RANGE := (-1.000 .. 1.000);\n", "  RANGE := (-1.000 .. 1.000)\n"),
    # the RANGE in the FUZZIFY block instead of after the declaration
    (
        "trapezoids_jfuzzylogic_range.fcl",
        "u : REAL; RANGE := (-10 .. 40);\n",
        "u : REAL;\n",
        "END_FUZZIFY",
        "\tRANGE := (-10 .. 40);\nEND_FUZZIFY",
    ),
]


@pytest.mark.parametrize(("name", "edits"), [(case[0], case[1:]) for case in SAME])
def test_written_another_way_reads_the_same(
    name: str, edits: tuple[str, ...], tmp_path: Path
) -> None:
    text = (DATA / name).read_text()
    for old, new in zip(edits[::2], edits[1::2], strict=True):
        assert text.count(old) == 1
        text = text.replace(old, new)
    path = tmp_path / name
    path.write_text(text)
    got, want = load_spec(path, distance=10), load_spec(DATA / name, distance=10)
    assert replace(got, source=None) == replace(want, source=None)


def _refusal(text: str, tmp_path: Path) -> RuleFileError:
    path = tmp_path / "x.fcl"
    path.write_text(text)
    with pytest.raises(RuleFileError) as info:
        load_spec(path, distance=10)
    return info.value


def _line(text: str, snippet: str) -> int:
    return text[: text.index(snippet)].count("\n") + 1


def test_first_unsupported_construct_by_line(tmp_path: Path) -> None:
    text = (DATA / "trapezoids_jfuzzylogic_range.fcl").read_text()
    text = text.replace("RULE 5 : IF u IS PB THEN", "RULE 5 : IF u IS PB OR u IS PS THEN")
    text = text.replace("TRAPE 15 30 40 40", "SIGM 2 30")
    err = _refusal(text, tmp_path)
    assert err.line == _line(text, "SIGM") and "'SIGM'" in str(err)
    # the rule comes first once the shape is gone
    text = text.replace("SIGM 2 30", "TRAPE 15 30 40 40")
    err = _refusal(text, tmp_path)
    assert err.line == _line(text, "OR u IS PS") and "OR in a rule" in str(err)


def test_structure_is_read_before_refusing(tmp_path: Path) -> None:
    # a syntax error after an unsupported shape: the file's text is broken, that comes first
    text = (DATA / "trapezoids_jfuzzylogic_range.fcl").read_text()
    text = text.replace("TRAPE 15 30 40 40", "SIGM 2 30").replace("METHOD : COGS", "METHOD COGS")
    err = _refusal(text, tmp_path)
    assert err.line == _line(text, "METHOD COGS") and "found 'COGS'" in str(err)


def test_first_order_tsk_file_named_for_its_function_terms(tmp_path: Path) -> None:
    """jFuzzyLogic's FUNCTION terms (output = expression of the inputs), one input."""
    text = (DATA / "trapezoids_jfuzzylogic_range.fcl").read_text()
    assert "TERM NS := -0.5;" in text and "TERM PS := 0.4;" in text
    text = text.replace("TERM NS := -0.5;", "TERM NS := FUNCTION (u * 0.8) + 2 ^ (u / 3);")
    text = text.replace("TERM PS := 0.4;", "TERM PS := FUNCTION u % 2 - SIN(u);")
    err = _refusal(text, tmp_path)
    assert "FUNCTION term" in str(err) and "first-order" in str(err)
    assert err.line == _line(text, ":= FUNCTION")


def test_rule_without_semicolon_mid_file_is_not_read_as_extra_words(tmp_path: Path) -> None:
    text = (DATA / "paper_points.fcl").read_text()
    text = text.replace("RULE 2 : IF u IS NM THEN f IS NM;", "RULE 2 : IF u IS NM THEN f IS NM")
    text = text.replace(
        "RULE 3 : IF u IS NS THEN f IS NS;", "RULE 3 : IF u IS NS OR u IS NM THEN f IS NS;"
    )
    err = _refusal(text, tmp_path)
    assert err.line == _line(text, "RULE 3") and "OR in a rule" in str(err)


@pytest.mark.parametrize(
    ("old", "new", "words"),
    [
        ("TRAPE 15 30 40 40", "SIGM 2 30", "TERM PB: unsupported membership shape 'SIGM'"),
        ("METHOD : COGS;", "METHOD : MM;", "METHOD : MM"),
    ],
)
def test_cli_one_line_exit_2(
    old: str, new: str, words: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (DATA / "trapezoids_jfuzzylogic_range.fcl").read_text().replace(old, new)
    path = tmp_path / "z.fcl"
    path.write_text(text)
    assert main(["design", str(path), "--distance", "10"]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1
    assert err[0].startswith(f"fuzzynsb design: error: {path}:{_line(text, new)}: ")
    assert words in err[0]


@pytest.mark.slow
def test_token_limit(tmp_path: Path) -> None:
    text = "FUNCTION_BLOCK x\n" + "TERM t := 1;\n" * (MAX_TOKENS // 5 + 1)
    err = _refusal(text, tmp_path)
    assert f"more than {MAX_TOKENS}" in str(err)
