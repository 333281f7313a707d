"""``--set KEY=VALUE`` overrides of a scenario, applied before validation.

Keys are dotted paths with ``[i]`` for list items (``obstacles[0].at``); values are read as
YAML (``[1, 2]``, ``{x: 1}``, ``null``, ``1e-3``). :func:`apply_overrides` applies them to a copy
of the parsed document and returns the key paths it set, so that the scenario parser
(:mod:`fuzzynsb.swarm.scenario`) validates overridden values exactly like the file's and says
``(from --set)`` instead of a line number. Every problem raises
:class:`~fuzzynsb.errors.ScenarioError`.

Examples
--------
>>> data, touched = apply_overrides({"gains": {"k_vo": -1}}, ["gains.k_vg=0.05", "robots.count=4"])
>>> data
{'gains': {'k_vo': -1, 'k_vg': 0.05}, 'robots': {'count': 4}}
>>> sorted(touched)
[('gains', 'k_vg'), ('robots', 'count')]
"""

from __future__ import annotations

import copy
import re
from collections.abc import Iterable
from typing import Any

import yaml

from fuzzynsb.errors import ScenarioError
from fuzzynsb.io.yamldoc import KeyPath, format_key, load_value

__all__ = ["apply_overrides", "parse_override"]

#: Most digits of a list index in a key (more than any list a document can hold).
_INDEX_DIGITS = 9

_KEY_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\[\d+\])*(\.[A-Za-z_][A-Za-z0-9_]*(\[\d+\])*)*$")


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One line for a YAML error in an override value: the problem and its column."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem:
        mark = exc.problem_mark
        return exc.problem + ("" if mark is None else f" at column {mark.column + 1} of the value")
    return " ".join(str(exc).split())


def _short(text: str, limit: int = 80) -> str:
    """``repr`` of an override, shortened in the middle when long."""
    if len(text) <= limit:
        return repr(text)
    return repr(text[: limit // 2] + " ... " + text[-limit // 4 :])


def parse_override(text: str) -> tuple[KeyPath, Any]:
    """Split ``KEY=VALUE`` into a key path and a YAML-typed value.

    >>> parse_override("obstacles[1].at=[3, 4]")
    (('obstacles', 1, 'at'), [3, 4])
    >>> parse_override("goal=null")
    (('goal',), None)
    """
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not _KEY_RE.match(key):
        raise ScenarioError(
            f"bad override {_short(text)}",
            key="--set",
            expected="KEY=VALUE with a dotted key such as gains.k_vg=0.05 or obstacles[0].at=[1,2]",
        )
    path: list[str | int] = []
    for part in key.split("."):
        name, *idx = part.split("[")
        path.append(name)
        for i in idx:
            digits = i.rstrip("]")
            if len(digits) > _INDEX_DIGITS:  # no list is that long (and int() has a limit)
                raise ScenarioError(
                    f"list index of {len(digits)} digits in override {_short(text)}",
                    key="--set",
                    expected="an index of an existing list item",
                )
            path.append(int(digits))
    try:
        parsed = load_value(value) if value.strip() else None
    except (yaml.YAMLError, RecursionError) as exc:
        reason = "nested too deeply" if isinstance(exc, RecursionError) else _yaml_problem(exc)
        raise ScenarioError(
            f"bad value in override {_short(text)}: {reason}",
            key=key,
            expected="a YAML value (number, list, mapping, null)",
        ) from None
    return tuple(path), parsed


def apply_overrides(data: Any, overrides: Iterable[str]) -> tuple[dict[str, Any], set[KeyPath]]:
    """Apply ``KEY=VALUE`` overrides to a copy of ``data``; return it and the paths set.

    Missing mappings along the path are created; list indices must exist.
    """
    root: Any = {} if data is None else copy.deepcopy(data)
    if not isinstance(root, dict):
        raise ScenarioError("the scenario must be a mapping", expected="a YAML mapping")
    touched: set[KeyPath] = set()
    for text in overrides:
        path, value = parse_override(text)
        node: Any = root
        for depth, part in enumerate(path[:-1]):
            nxt = path[depth + 1]
            here = format_key(path[: depth + 1])
            if isinstance(part, int):
                if not isinstance(node, list) or not 0 <= part < len(node):
                    raise ScenarioError(
                        f"override {_short(text)}: no list item {here}",
                        key=here,
                        expected="an index of an existing list item",
                    )
                node = node[part]
                continue
            if not isinstance(node, dict):
                raise ScenarioError(
                    f"override {_short(text)}: {here} is inside a non-mapping", key=here
                )
            if node.get(part) is None:
                if isinstance(nxt, int):
                    raise ScenarioError(
                        f"override {_short(text)}: no list at {here}",
                        key=here,
                        expected="an index of an existing list item",
                    )
                node[part] = {}
            node = node[part]
        last = path[-1]
        if isinstance(last, int):
            if not isinstance(node, list) or not 0 <= last < len(node):
                raise ScenarioError(
                    f"override {_short(text)}: no list item {format_key(path)}",
                    key=format_key(path),
                    expected="an index of an existing list item",
                )
            node[last] = value
        else:
            if not isinstance(node, dict):
                raise ScenarioError(
                    f"override {_short(text)}: {format_key(path[:-1])} is not a mapping",
                    key=format_key(path),
                )
            node[last] = value
        touched.add(path)
    return root, touched
