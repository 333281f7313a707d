"""Robustness: any structural mutation of a valid file gives a clean error or a valid result.

Bad input must never surface as a traceback. These properties replace a random node of the
bundled examples by a random value of a random type and check that the parsers either accept
the result or raise the documented :class:`~fuzzynsb.errors.InputError` subclass.
"""

from __future__ import annotations

import contextlib
import copy
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynsb.errors import RuleFileError, ScenarioError
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.optimize.options import options_from_spec
from fuzzynsb.swarm.scenario import load_scenario

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

ODD_VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.integers(-5, 5), max_size=4),
    st.dictionaries(st.sampled_from(["a", "u", "at", "x"]), st.integers(-3, 3), max_size=2),
    st.just([["trimf", 0, 1]]),
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, (*prefix, i))
    return out


def _mutate(data: Any, path: tuple[Any, ...], value: Any, delete: bool) -> Any:
    if not path:
        return value
    data = copy.deepcopy(data)
    node = data
    for k in path[:-1]:
        node = node[k]
    if delete and isinstance(node, dict):
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


RULE_DOCS = [
    yaml.safe_load((EXAMPLES / f"{n}.yaml").read_text()) for n in ("paper", "strong", "trapezoids")
]


@settings(max_examples=150)
@given(st.data())
def test_rules_mutations_never_crash(data: st.DataObject) -> None:
    doc = data.draw(st.sampled_from(RULE_DOCS))
    path = data.draw(st.sampled_from(_paths(doc)))
    mutated = _mutate(doc, path, data.draw(ODD_VALUES), data.draw(st.booleans()))
    with contextlib.suppress(RuleFileError):
        parse_rules(mutated)


OPTIMIZE_KEYS = ["robots", "dim", "objective", "max_force", "sign_margin", "digits", "solver", "x"]


@settings(max_examples=150)
@given(st.dictionaries(st.sampled_from(OPTIMIZE_KEYS), ODD_VALUES, max_size=3))
def test_optimize_section_mutations_never_crash(section: dict[str, Any]) -> None:
    spec = parse_rules({**RULE_DOCS[0], "optimize": section})
    with contextlib.suppress(RuleFileError):
        options = options_from_spec(spec)
        assert set(options) <= set(section)


SCENARIO = yaml.safe_load((EXAMPLES / "obstacles.yaml").read_text())


@pytest.mark.slow
@settings(max_examples=60)
@given(st.data())
def test_scenario_mutations_never_crash(tmp_path_factory: Any, data: st.DataObject) -> None:
    path = data.draw(st.sampled_from([p for p in _paths(SCENARIO) if p[:1] != ("rules",)]))
    mutated = _mutate(SCENARIO, path, data.draw(ODD_VALUES), data.draw(st.booleans()))
    folder = tmp_path_factory.mktemp("fuzz")
    (folder / "paper.yaml").write_text((EXAMPLES / "paper.yaml").read_text())
    target = folder / "scenario.yaml"
    target.write_text(yaml.safe_dump(mutated))
    with contextlib.suppress(ScenarioError, RuleFileError):
        load_scenario(target)


@pytest.mark.slow
@settings(max_examples=60)
@given(st.data())
def test_scenario_overrides_never_crash(tmp_path_factory: Any, data: st.DataObject) -> None:
    folder = tmp_path_factory.mktemp("fuzz")
    (folder / "paper.yaml").write_text((EXAMPLES / "paper.yaml").read_text())
    target = folder / "scenario.yaml"
    target.write_text(yaml.safe_dump(SCENARIO))
    key = data.draw(
        st.sampled_from(
            [
                "robots.count",
                "robots.dim",
                "time.dt",
                "gains.k_vo",
                "goal.at",
                "obstacles[0].at",
                "obstacles[9].at",
                "robots.init",
                "rules",
                "time",
                "x.y",
                "robots.count.z",
                "[0]",
            ]
        )
    )
    value = data.draw(
        st.sampled_from(
            ["1", "-1", "0", "abc", "[1, 2]", "{a: 1}", "", "null", ".nan", "1e9", "[", "3.5"]
        )
    )
    with contextlib.suppress(ScenarioError, RuleFileError):
        load_scenario(target, overrides=[f"{key}={value}"])


@pytest.mark.slow
@settings(max_examples=40)
@given(st.data())
def test_mutated_scenarios_run_or_exit_2_through_the_cli(
    tmp_path_factory: Any, data: st.DataObject
) -> None:
    # the whole command, not only the parser: a mutated scenario either runs (exit 0) or
    # stops with one error line (exit 2), also when the run itself has to stop
    import io

    from fuzzynsb.cli import main

    path = data.draw(st.sampled_from([p for p in _paths(SCENARIO) if p[:1] != ("rules",)]))
    mutated = _mutate(SCENARIO, path, data.draw(ODD_VALUES), data.draw(st.booleans()))
    folder = tmp_path_factory.mktemp("fuzzcli")
    (folder / "paper.yaml").write_text((EXAMPLES / "paper.yaml").read_text())
    target = folder / "scenario.yaml"
    target.write_text(yaml.safe_dump(mutated))
    with contextlib.suppress(ScenarioError, RuleFileError):
        if load_scenario(target).robots.count > 200:
            return  # valid, but too many robots for a quick run
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["simulate", str(target), "--set", "time.steps=3", "--json"])
    assert code in (0, 2), err.getvalue()
    if code == 2:
        lines = err.getvalue().splitlines()
        assert len(lines) == 1 and lines[0].startswith("fuzzynsb simulate: error: ")
    else:
        assert '"steps"' in out.getvalue()
