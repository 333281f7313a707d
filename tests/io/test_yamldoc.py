"""The YAML budget: values counted with aliases expanded, depth, huge integers, early refusal."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

import fuzzynsb.io.yamldoc as yamldoc
from fuzzynsb.errors import InputError
from fuzzynsb.io.yamldoc import load_value, parse_yaml_text

DOCS = [
    "a: 1\nb: [1, 2, 3]\n",
    "a: &x [1, 2, {c: 3}]\nb: *x\nc: [*x, *x]\n",
    "a: &x [1, 2]\nb: &y [*x, *x, *x]\nc: [*y, *y]\n",
    "- []\n- {}\n- [[], [[]]]\n",
    "k: &s scalar\nl: [*s, *s, *s]\n",
    "a: [[[[[1]]]]]\nb: &d [[[2]]]\nc: [[*d]]\n",
]


def _count(obj: Any) -> int:
    """Values of a loaded document (keys too), shared objects counted at every use."""
    if isinstance(obj, dict):
        return 1 + sum(_count(k) + _count(v) for k, v in obj.items())
    if isinstance(obj, list):
        return 1 + sum(_count(v) for v in obj)
    return 1


def _depth(obj: Any) -> int:
    """The most collections around any value of a loaded document."""
    children = list(obj.values()) if isinstance(obj, dict) else obj if isinstance(obj, list) else []
    return 1 + max(_depth(c) for c in children) if children else 0


@pytest.mark.parametrize("text", DOCS)
def test_the_count_is_the_expanded_size(monkeypatch: pytest.MonkeyPatch, text: str) -> None:
    size = _count(yaml.safe_load(text))
    monkeypatch.setattr(yamldoc, "MAX_DOCUMENT_NODES", size)
    assert parse_yaml_text(text, Path("d.yaml")).data == yaml.safe_load(text)
    monkeypatch.setattr(yamldoc, "MAX_DOCUMENT_NODES", size - 1)
    with pytest.raises(InputError, match=f"more than {size - 1} values") as err:
        parse_yaml_text(text, Path("d.yaml"))
    assert ("once aliases are expanded" in str(err.value)) == ("*" in text)


@pytest.mark.parametrize("text", DOCS)
def test_the_depth_counts_through_aliases(monkeypatch: pytest.MonkeyPatch, text: str) -> None:
    depth = _depth(yaml.safe_load(text))
    monkeypatch.setattr(yamldoc, "MAX_DOCUMENT_DEPTH", depth)
    parse_yaml_text(text, Path("d.yaml"))
    monkeypatch.setattr(yamldoc, "MAX_DOCUMENT_DEPTH", depth - 1)
    with pytest.raises(InputError, match="nested too deeply"):
        parse_yaml_text(text, Path("d.yaml"))


@pytest.mark.slow
def test_a_large_alias_free_file_is_refused_early_and_says_so() -> None:
    rows = 2 * yamldoc.MAX_DOCUMENT_NODES  # twice the budget (12 MB), no alias anywhere
    text = "x:\n" + "  - 1\n" * rows
    with pytest.raises(InputError) as err:
        parse_yaml_text(text, Path("big.yaml"))
    message = str(err.value)
    assert "alias" not in message and f"more than {yamldoc.MAX_DOCUMENT_NODES} values" in message
    # the line where the count ran out: the root mapping, its key, the list, then one per row
    assert message.startswith(f"big.yaml:{yamldoc.MAX_DOCUMENT_NODES - 1}:")


@pytest.mark.parametrize(
    ("value", "refused"),
    [
        ("7" * 5000, True),
        ("-" + "7" * 5000, True),
        ("0x" + "f" * 5000, True),
        ("!!int " + "1" * 5000, True),
        ("'" + "7" * 5000 + "'", False),  # a quoted string
        ("a" * 5000, False),  # a plain string
        ("0." + "7" * 5000, False),  # a float: no digit limit
        ("7" * 4000, False),
    ],
)
def test_huge_integers_are_refused_with_their_line(value: str, refused: bool) -> None:
    text = f"a: 1\nb: {value}\n"
    if refused:
        with pytest.raises(
            InputError, match=r"d\.yaml:2: invalid YAML: an integer \d+ characters long"
        ):
            parse_yaml_text(text, Path("d.yaml"))
        with pytest.raises(yaml.YAMLError, match="an integer"):
            load_value(value)
    else:
        assert parse_yaml_text(text, Path("d.yaml")).data["b"] == yaml.safe_load(text)["b"]
        assert load_value(value) == yaml.safe_load(value)


def test_recursive_alias_and_undefined_alias() -> None:
    with pytest.raises(InputError, match="nested too deeply"):
        parse_yaml_text("a: &r [1, *r]\n", Path("d.yaml"))
    with pytest.raises(InputError, match=r"d\.yaml:1: invalid YAML: found undefined alias"):
        parse_yaml_text("a: *nowhere\n", Path("d.yaml"))
