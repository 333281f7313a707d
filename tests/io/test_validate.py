"""The shared validation layer: API checks and the document Reader."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from fuzzynsb.errors import InputError, RuleFileError, ScenarioError
from fuzzynsb.io.validate import Reader, dimension, integer, positive_number, robot_count
from fuzzynsb.io.yamldoc import parse_yaml_text


def _reader(text: str, error: type[InputError] = RuleFileError) -> tuple[Reader, object]:
    doc = parse_yaml_text(text, Path("f.yaml"), error=error)
    return Reader.of(doc, error=error), doc.data


# --------------------------------------------------------------------------- API checks


def test_api_checks_keep_their_messages() -> None:
    assert robot_count(2) == 2 and dimension(1) == 1 and integer(7, key="k") == 7
    assert positive_number(3, key="x") == 3.0
    with pytest.raises(InputError, match="robots must be an integer >= 2, got 1") as info:
        robot_count(1)
    assert info.value.key == "robots"
    with pytest.raises(InputError, match="dim must be an integer from 1 to 3, got 4"):
        dimension(4)
    with pytest.raises(InputError, match="robots must be an integer >= 2, got True"):
        robot_count(True)
    with pytest.raises(InputError, match="--dt: dt must be a finite number > 0, got nan"):
        positive_number(float("nan"), key="--dt")


# --------------------------------------------------------------------------- numbers


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("0.1", Fraction(1, 10)),
        ("1e-3", Fraction(1, 1000)),  # a string for PyYAML's YAML 1.1 resolver
        ("1.5e3", Fraction(1500)),
        ("-2E+2", Fraction(-200)),
        ("'1/3'", Fraction(1, 3)),
        ("7", Fraction(7)),
        ("0x10", Fraction(16)),  # YAML 1.1 hexadecimal integer
        ("0.30000000000000004", Fraction(30000000000000004, 10**17)),
    ],
)
def test_numbers_are_exact_as_written(text: str, expected: Fraction) -> None:
    reader, data = _reader(f"x: {text}\n")
    assert isinstance(data, dict)
    assert reader.number(("x",), data["x"]) == expected
    assert float(reader.number(("x",), data["x"])) == float(expected)


def test_without_literal_text_a_float_is_its_shortest_repr() -> None:
    assert Reader().number(("x",), 0.1) == Fraction(1, 10)
    assert Reader().number(("x",), Fraction(2, 7)) == Fraction(2, 7)


def test_text_that_does_not_denote_the_float_is_ignored() -> None:
    # a reader whose literal text disagrees with the value (e.g. a replaced value): the value wins
    reader = Reader(raw={("x",): "0.5"})
    assert reader.number(("x",), 0.25) == Fraction(1, 4)


@given(st.fractions(max_denominator=10**6))
def test_rational_strings_round_trip(x: Fraction) -> None:
    text = f"{x.numerator}/{x.denominator}"
    assert Reader().number(("x",), text) == x


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("true", "got boolean True"),
        ("null", "got null"),
        (".nan", "non-finite"),
        ("-.inf", "non-finite"),
        ("'inf'", "non-finite"),
        ("ten", "got string 'ten'"),
        ("[1, 2]", "got list"),
        ("{a: 1}", "got mapping"),
        ("1e400", "beyond the range of floats"),
        ("1e99999", "exponent out of range"),
        ("'1/0'", "got string '1/0'"),
    ],
)
def test_not_numbers(text: str, fragment: str) -> None:
    reader, data = _reader(f"a:\n  x: {text}\n")
    assert isinstance(data, dict)
    with pytest.raises(RuleFileError) as info:
        reader.number(("a", "x"), data["a"]["x"])
    err = info.value
    assert fragment in str(err)
    assert (err.file, err.line, err.key, err.expected) == ("f.yaml", 2, "a.x", "a finite number")


def test_bounds_and_their_expectations() -> None:
    r = Reader()
    assert r.number(("x",), 0, at_least=0) == 0
    for kwargs, bad, want in [
        ({"above": 0}, 0, "a number > 0"),
        ({"at_least": 0}, -1, "a number >= 0"),
        ({"below": 0}, 0, "a number < 0"),
        ({"above": 0, "below": 1}, 1, "a number > 0 and < 1"),
    ]:
        with pytest.raises(InputError) as info:
            r.number(("x",), bad, **kwargs)  # type: ignore[arg-type]
        assert info.value.expected == want and f"got {bad}" in str(info.value)
    with pytest.raises(InputError) as info:
        r.number(("x",), "abc", above=0)
    assert info.value.expected == "a finite number > 0"
    with pytest.raises(InputError, match="beyond"):
        Reader(magnitude=1e100).number(("x",), -1e101)


# --------------------------------------------------------------------------- integers, lists


def test_integers() -> None:
    r = Reader()
    assert r.integer(("n",), 5) == 5
    assert r.integer(("n",), 5.0) == 5 and r.integer(("n",), "1e3") == 1000
    for bad, fragment in [(2.5, "got 2.5"), (True, "boolean"), ("x", "string"), (0, "got 0")]:
        with pytest.raises(InputError, match=fragment) as info:
            r.integer(("n",), bad, minimum=1, maximum=10**6)
        assert info.value.expected == "an integer from 1 to 1,000,000"
    with pytest.raises(InputError) as info:
        r.integer(("n",), 20, maximum=10)
    assert info.value.expected == "an integer <= 10"


def test_lists_of_numbers() -> None:
    r = Reader()
    assert r.numbers(("p",), [1, "1/2"], length=2) == (Fraction(1), Fraction(1, 2))
    assert r.numbers(("p",), 3, length=1, scalar=True) == (Fraction(3),)
    with pytest.raises(InputError, match="got 3 coordinates") as info:
        r.numbers(("p",), [1, 2, 3], length=2, noun="coordinates")
    assert info.value.expected == "a list of 2 finite numbers"
    with pytest.raises(InputError) as info:
        r.numbers(("p",), [1, "x"], length=2)
    assert info.value.key == "p[1]"
    with pytest.raises(InputError, match="got string"):
        r.numbers(("p",), "1, 2")


# --------------------------------------------------------------------------- mappings


def test_mapping_keys() -> None:
    reader, data = _reader("a: 1\nb: {c: 2}\n")
    assert reader.mapping((), data, keys=("a", "b"), required=("a",)) == data
    with pytest.raises(RuleFileError) as info:
        reader.mapping((), data, keys=("a",))
    assert (info.value.key, info.value.line, info.value.expected) == ("b", 2, "one of a")
    assert "unknown key 'b'" in str(info.value)
    with pytest.raises(RuleFileError, match="missing key 'z'") as info:
        reader.mapping((), data, required=("z",))
    assert info.value.key is None and info.value.expected == "a 'z' entry"
    with pytest.raises(RuleFileError, match="got list"):
        reader.mapping(("b",), [1], keys=("c",))
    err = reader.missing(("b", "d"), "a d")
    assert (err.key, err.line, err.message) == ("b.d", 2, "missing key 'd'")


def test_non_string_keys_are_shown_as_yaml_writes_them() -> None:
    reader, data = _reader("null: 1\n")
    with pytest.raises(RuleFileError, match="unknown key null") as info:
        reader.mapping((), data, keys=("a",))
    assert info.value.key == "null"


def test_choice_and_string() -> None:
    r = Reader()
    assert r.choice(("m",), "b", ("a", "b")) == "b"
    with pytest.raises(InputError, match="got 'c'") as info:
        r.choice(("m",), "c", ("a", "b"))
    assert info.value.expected == "one of a, b"
    assert r.string(("s",), "x", nonempty=True) == "x"
    with pytest.raises(InputError, match="got string"):
        r.string(("s",), "  ", nonempty=True)
    with pytest.raises(InputError, match="got int"):
        r.string(("s",), 3)


# --------------------------------------------------------------------------- overrides


def test_overridden_values_have_no_line_and_say_so() -> None:
    doc = parse_yaml_text("t:\n  dt: 0.1\n  n: 3\n", Path("s.yaml"), error=ScenarioError)
    reader = Reader.of(doc, error=ScenarioError, overridden={("t", "dt")})
    assert reader.line(("t", "dt")) is None and reader.line(("t", "n")) == 3
    assert reader.text(("t", "dt")) is None and reader.text(("t", "n")) == "3"
    err = reader.fail(("t", "dt"), "got 0")
    assert isinstance(err, ScenarioError) and err.line is None
    assert err.message == "got 0 (from --set)"
    err = reader.fail(("t",), "bad")
    assert err.line == 2 and err.message == "bad (after --set t.dt)"


def test_integer_refuses_booleans() -> None:
    """``True`` is an ``int`` to Python but not a count: refused, as 1 is accepted."""
    from fuzzynsb.io.validate import integer

    assert integer(1, key="--robots", minimum=1) == 1
    for value in (True, False):
        with pytest.raises(InputError, match="robots must be"):
            integer(value, key="--robots", minimum=0)
