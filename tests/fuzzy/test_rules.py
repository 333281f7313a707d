"""Parsing and validation of rules.yaml: every error names its file, line, key and expectation."""

from __future__ import annotations

import copy
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
import yaml

from fuzzynsb.errors import FuzzyNSBError, RuleFileError
from fuzzynsb.fuzzy.rules import load_rules, parse_rules, partition_spec
from fuzzynsb.fuzzy.spec import spec_to_yaml

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def base() -> dict[str, Any]:
    data = yaml.safe_load((EXAMPLES / "paper.yaml").read_text())
    data.pop("description", None)
    return data


def write(tmp_path: Path, data: Any, name: str = "rules.yaml") -> Path:
    p = tmp_path / name
    p.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return p


def test_paper_example_loads() -> None:
    spec = load_rules(EXAMPLES / "paper.yaml")
    assert spec.nf == 3
    assert spec.distance_exact == 10
    assert spec.input.names == ("NB", "NM", "NS", "ZE", "PS", "PM", "PB")
    assert spec.centers_exact == tuple(
        Fraction(x) for x in ("-1", "-0.6", "-0.3", "0", "0.2", "0.5", "1")
    )
    assert spec.peaks_exact == tuple(Fraction(x) for x in (-10, -6, -3, 0, 10, 25, 50))


def test_numbers_are_read_exactly_as_written(tmp_path: Path) -> None:
    data = base()
    data["output"]["terms"]["PS"] = ["trimf", 0, 0.1, 0.5]
    spec = load_rules(write(tmp_path, data))
    assert spec.consequent("PS").peak_exact == Fraction(1, 10)  # not the double nearest 0.1
    # rational strings are exact too
    data["output"]["terms"]["PS"] = ["trimf", 0, "1/3", 0.5]
    spec = load_rules(write(tmp_path, data))
    assert spec.consequent("PS").peak_exact == Fraction(1, 3)


def test_partition_shorthand_generates_partition_of_unity() -> None:
    spec = partition_spec(
        [-10, -6, -3, 0, 10, 25, 50], [-1, -0.6, -0.3, 0, 0.2, 0.5, 1], distance=10
    )
    assert spec.form == "partition"
    assert spec.input.universe == (-10.0, 50.0)
    assert spec.rules == tuple((f"B{k}", f"A{k}") for k in range(1, 8))
    assert [t.params for t in spec.input.terms[:2]] == [(-10.0, -10.0, -6.0), (-10.0, -6.0, -3.0)]
    assert spec.centers_exact[1] == Fraction(-3, 5)


@pytest.mark.parametrize("name", ["paper", "strong", "nf2", "trapezoids", "gaussian"])
def test_examples_round_trip_through_yaml(tmp_path: Path, name: str) -> None:
    spec = load_rules(EXAMPLES / f"{name}.yaml")
    again = load_rules(write(tmp_path, spec_to_yaml(spec)))
    assert again.input == spec.input
    assert again.output == spec.output
    assert again.rules == spec.rules
    assert again.distance_exact == spec.distance_exact


def _set(data: dict[str, Any], path: tuple[Any, ...], value: Any) -> None:
    node = data
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value


def _del(data: dict[str, Any], path: tuple[Any, ...]) -> None:
    node = data
    for k in path[:-1]:
        node = node[k]
    del node[path[-1]]


MUTATIONS: list[tuple[str, Any, str, str]] = [
    # (id, mutation, key named in the error, message fragment)
    ("unknown-top-key", lambda d: _set(d, ("distanse",), 3), "distanse", "unknown key"),
    ("missing-distance", lambda d: _del(d, ("distance",)), "", "missing key 'distance'"),
    ("distance-text", lambda d: _set(d, ("distance",), "ten"), "distance", "finite number"),
    ("distance-bool", lambda d: _set(d, ("distance",), True), "distance", "finite number"),
    ("distance-negative", lambda d: _set(d, ("distance",), -1), "distance", "> 0"),
    ("distance-inf", lambda d: _set(d, ("distance",), float("inf")), "distance", "non-finite"),
    (
        "param-nan",
        lambda d: _set(d, ("input", "terms", "NB", 1), float("nan")),
        "input.terms.NB[1]",
        "non-finite",
    ),
    (
        "defuzzify",
        lambda d: _set(d, ("defuzzify",), "mom"),
        "defuzzify",
        "center-average or centroid",
    ),
    (
        "unknown-shape",
        lambda d: _set(d, ("input", "terms", "NB", 0), "trimff"),
        "input.terms.NB[0]",
        "unknown shape",
    ),
    (
        "param-count",
        lambda d: _set(d, ("input", "terms", "NB"), ["trimf", -10, -6]),
        "input.terms.NB",
        "takes 3 parameters",
    ),
    (
        "unsorted",
        lambda d: _set(d, ("input", "terms", "NB"), ["trimf", -6, -10, -10]),
        "input.terms.NB",
        "not sorted",
    ),
    (
        "gauss-sigma",
        lambda d: _set(d, ("input", "terms", "NB"), ["gaussmf", -10, 0]),
        "input.terms.NB[2]",
        "sigma > 0",
    ),
    ("terms-type", lambda d: _set(d, ("input", "terms"), [1, 2]), "input.terms", "mapping"),
    (
        "universe-len",
        lambda d: _set(d, ("input", "universe"), [-10]),
        "input.universe",
        "two numbers",
    ),
    (
        "universe-order",
        lambda d: _set(d, ("input", "universe"), [50, -10]),
        "input.universe",
        "low < high",
    ),
    ("universe-contains", lambda d: _set(d, ("distance",), 20), "input.universe", "[-distance, 0]"),
    ("unknown-var-key", lambda d: _set(d, ("output", "colour"), 1), "output.colour", "unknown key"),
    (
        "peaks-order",
        lambda d: _set(d, ("input", "terms", "NS"), ["trimf", -10, -7, 0]),
        "input.terms.NS",
        "increasing order",
    ),
    (
        "zero-middle",
        lambda d: _set(d, ("input", "terms", "ZE"), ["trimf", -3, 1, 10]),
        "input.terms.ZE",
        "peak at u = 0",
    ),
    (
        "rule-unknown-in",
        lambda d: _set(d, ("rules", 0), ["XX", "NB"]),
        "rules[0][0]",
        "unknown input term",
    ),
    (
        "rule-unknown-out",
        lambda d: _set(d, ("rules", 0), ["NB", "XX"]),
        "rules[0][1]",
        "unknown output term",
    ),
    ("rule-shape", lambda d: _set(d, ("rules", 0), ["NB"]), "rules[0]", "pair"),
    (
        "rule-duplicate",
        lambda d: _set(d, ("rules", 1), ["NB", "NM"]),
        "rules[1][0]",
        "already has a rule",
    ),
    (
        "no-rule-fires",
        lambda d: (
            _set(d, ("input", "terms", "NM"), ["trimf", -10, -6, -5]),
            _set(d, ("input", "terms", "NS"), ["trimf", -4, -3, 0]),
        ),
        "input.terms",
        "no rule fires",
    ),
    (
        "single-point-gap",
        lambda d: (
            _set(d, ("input", "terms", "NM"), ["trimf", -10, -6, -4]),
            _set(d, ("input", "terms", "NS"), ["trimf", -4, -3, 0]),
        ),
        "input.terms",
        "no rule fires at u = -4",
    ),
    ("missing-rules", lambda d: _del(d, ("rules",)), "", "missing key 'rules'"),
    (
        "partition-and-input",
        lambda d: _set(d, ("partition",), {"u": [-10, 0, 10], "a": [-1, 0, 1]}),
        "input",
        "together with 'partition'",
    ),
]


@pytest.mark.parametrize(
    ("mutate", "key", "fragment"), [m[1:] for m in MUTATIONS], ids=[m[0] for m in MUTATIONS]
)
def test_each_validation_error_names_its_key(
    tmp_path: Path, mutate: Any, key: str, fragment: str
) -> None:
    data = copy.deepcopy(base())
    mutate(data)
    path = write(tmp_path, data)
    with pytest.raises(RuleFileError) as info:
        load_rules(path)
    err = info.value
    assert isinstance(err, FuzzyNSBError) and isinstance(err, ValueError)
    assert err.file == str(path)
    assert (err.key or "") == key
    assert fragment in str(err)
    assert str(path) in str(err)
    assert err.line is not None and err.line >= 1


def test_line_numbers_point_at_the_value(tmp_path: Path) -> None:
    text = (
        (EXAMPLES / "paper.yaml")
        .read_text()
        .replace("PM: [trimf, 10, 25, 50]", "PM: [trimf, 10, 25]")
    )
    lineno = next(i for i, line in enumerate(text.splitlines(), 1) if "PM: [trimf, 10, 25]" in line)
    with pytest.raises(RuleFileError) as info:
        load_rules(write(tmp_path, text))
    assert info.value.line == lineno
    assert f"rules.yaml:{lineno}: input.terms.PM: trimf takes 3 parameters" in str(info.value)


def test_input_term_without_rule(tmp_path: Path) -> None:
    data = base()
    data["rules"] = data["rules"][:-1]
    with pytest.raises(RuleFileError, match="'PB' has no rule"):
        load_rules(write(tmp_path, data))


def test_even_number_of_terms(tmp_path: Path) -> None:
    data = base()
    del data["input"]["terms"]["PB"]
    data["rules"] = data["rules"][:-1]
    with pytest.raises(RuleFileError, match="odd number") as info:
        load_rules(write(tmp_path, data))
    assert info.value.key == "input.terms"


def test_bad_yaml_reports_line(tmp_path: Path) -> None:
    p = write(tmp_path, "distance: 10\ninput: [1, 2\n")
    with pytest.raises(RuleFileError, match="invalid YAML") as info:
        load_rules(p)
    assert info.value.line is not None


def test_duplicate_key(tmp_path: Path) -> None:
    p = write(tmp_path, "distance: 10\ndistance: 11\n")
    with pytest.raises(RuleFileError, match="duplicate key") as info:
        load_rules(p)
    assert info.value.line == 2


@pytest.mark.parametrize("content", [None, "just text", "- 1\n- 2\n"])
def test_not_a_mapping(tmp_path: Path, content: str | None) -> None:
    p = tmp_path / "r.yaml"
    p.write_text(content or "")
    with pytest.raises(RuleFileError, match="mapping"):
        load_rules(p)


def test_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(RuleFileError, match="file not found"):
        load_rules(tmp_path / "nope.yaml")
    with pytest.raises(RuleFileError, match="directory"):
        load_rules(tmp_path)
    p = tmp_path / "bin.yaml"
    p.write_bytes(b"\xff\xfe\x00bad")
    with pytest.raises(RuleFileError, match="cannot read"):
        load_rules(p)


@pytest.mark.parametrize(
    ("partition", "fragment"),
    [
        ({"u": [-10, 0, 10], "a": [-1, 0]}, "equal length"),
        ({"u": [-10, 0, 10, 20], "a": [-1, 0, 1, 2]}, "odd number"),
        ({"u": [-10, 5, 0], "a": [-1, 0, 1]}, "strictly increasing"),
        ({"u": [-10, 1, 10], "a": [-1, 0, 1]}, "peak at u = 0"),
        ({"u": [-10, 0, 10]}, "missing key 'a'"),
        ({"u": [-10, 0, 10], "a": [-1, 0, 1], "x": 1}, "unknown key"),
    ],
)
def test_partition_errors(partition: dict[str, Any], fragment: str) -> None:
    with pytest.raises(RuleFileError, match=None) as info:
        parse_rules({"distance": 10, "partition": partition})
    assert fragment in str(info.value)
    assert (info.value.key or "").startswith("partition")


def test_deeply_nested_yaml_is_a_clean_error(tmp_path: Path) -> None:
    p = write(tmp_path, "distance: " + "[" * 3000 + "]" * 3000 + "\n")
    with pytest.raises(RuleFileError, match="nested too deeply"):
        load_rules(p)


def test_nul_in_path_is_a_clean_error() -> None:
    with pytest.raises(RuleFileError, match="cannot read"):
        load_rules("a\0b.yaml")
