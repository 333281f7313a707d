"""Read and validate a ``SWEEP.yaml`` parameter study into a :class:`SweepSpec`.

A sweep names a base (a ``rules:`` design file, or a ``scenario:`` file for ``task:
simulate``), a task and a ``grid:`` whose Cartesian product is swept (``docs/sweep.rst``)::

    task: certify            # verify | certify | simulate
    rules: paper.yaml        # relative to this file
    grid:
      robots: [5, 10, 20]
      dim: [2, 3]
      distance: [10, 30]     # the design scaled to this distance
      partition.a[4]: [0.2, 0.3]

Every value is read by :class:`fuzzynsb.io.validate.Reader`; every problem raises
:class:`~fuzzynsb.errors.InputError` naming the file, the line, the key and what was expected
(exit code 2 on the command line).

Examples
--------
>>> from fuzzynsb.io.yamldoc import parse_yaml_text
>>> from pathlib import Path
>>> text = "task: certify\\nrules: r.yaml\\ngrid: {robots: [3, 4]}\\n"
>>> doc = parse_yaml_text(text, Path("s.yaml"))
>>> spec = parse_sweep(doc)
>>> spec.task, [(a.key, a.values) for a in spec.axes]
('certify', [('robots', (3, 4))])
>>> parse_sweep(parse_yaml_text("task: certify\\nrules: r.yaml\\ngrid: {speed: [1]}\\n",
...     Path("s.yaml")))
Traceback (most recent call last):
...
fuzzynsb.errors.InputError: s.yaml:3: grid.speed: unknown grid key 'speed' (expected ...)
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, cast

from fuzzynsb.errors import InputError, ScenarioError
from fuzzynsb.fuzzy.rules import TOP_KEYS as RULES_KEYS
from fuzzynsb.io.limits import (
    MAX_COUNTS,
    MAX_MAGNITUDE,
    MAX_SEED,
    MAX_SWEEP_POINTS,
    check_count,
    check_verify_robots,
)
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, load_yaml
from fuzzynsb.swarm.overrides import apply_overrides, parse_override
from fuzzynsb.swarm.scenario import MAX_ROBOTS

__all__ = [
    "SCENARIO_KEYS",
    "SPECIAL_KEYS",
    "TASKS",
    "Axis",
    "SweepSpec",
    "load_sweep",
    "parse_sweep",
    "point_count",
]

Task = Literal["verify", "certify", "simulate"]
AxisKind = Literal["special", "rules", "design", "scenario"]

#: The tasks a sweep can run for each point.
TASKS: tuple[str, ...] = ("verify", "certify", "simulate")
#: Grid keys with a fixed meaning: swarm size, dimension, seed, the wall-clock cap of verify's
#: search, design distance.
SPECIAL_KEYS: tuple[str, ...] = ("robots", "dim", "seed", "time_limit", "distance")
#: First parts of scenario key paths (``gains.k_vg``, ``robots.count``, ...).
SCENARIO_KEYS: tuple[str, ...] = ("robots", "obstacles", "goal", "gains", "time")

_TOP = ("description", "task", "rules", "scenario", "grid", "repeat", "time_limit", "counts")
_DESIGN_KEYS = tuple(k for k in RULES_KEYS if k not in ("description", "optimize", "distance"))


@dataclass(frozen=True)
class Axis:
    """One grid key and its values.

    Attributes
    ----------
    key:
        The key as written (``robots``, ``gains.k_vg``, ``partition.a[4]``, ``rules``).
    kind:
        ``"special"`` (:data:`SPECIAL_KEYS`), ``"rules"`` (a list of design files),
        ``"design"`` (a key path of the rules file) or ``"scenario"`` (a key path of the
        scenario file, as ``--set`` takes it).
    values:
        The values, as read (numbers, strings, lists); ``rules`` values are resolved paths.
    texts:
        Each value's text, exactly as written in the file (what the content hash and the
        overrides use).
    """

    key: str
    kind: AxisKind
    values: tuple[Any, ...]
    texts: tuple[str, ...]


@dataclass(frozen=True)
class SweepSpec:
    """A validated parameter study.

    Built by :func:`parse_sweep` (every value checked), expanded by
    :func:`fuzzynsb.sweep.points.expand`.

    Attributes
    ----------
    path:
        The sweep file.
    task:
        ``"verify"``, ``"certify"`` (bounds only, no search) or ``"simulate"``.
    rules, scenario:
        The base: a rules file, or (``simulate`` only) a scenario file; resolved paths.
    axes:
        The grid, in file order (the first key varies slowest).
    repeat:
        Seeds ``0 .. repeat-1`` per point when the grid has no ``seed`` (else ``None``).
    time_limit:
        An optional wall-clock cap, in seconds, on the falsification search of ``verify``
        when the grid has no ``time_limit`` (``None``: none; the search stops on counts).
    counts:
        The counts of ``verify``'s search that differ from
        :func:`~fuzzynsb.theory.counts.default_counts` of each point's size (``None``: those
        defaults).
    description:
        Free text.
    """

    path: Path
    task: Task
    rules: Path | None
    scenario: Path | None
    axes: tuple[Axis, ...]
    repeat: int | None = None
    time_limit: float | None = None
    counts: dict[str, int] | None = None
    description: str = ""


def _key_path(reader: Reader, where: KeyPath, key: str) -> KeyPath:
    try:
        path, _ = parse_override(f"{key}=null")
    except ScenarioError:
        raise reader.fail(
            where, f"bad grid key {key!r}", "a dotted key such as gains.k_vg or partition.a[4]"
        ) from None
    return path


def _kind(reader: Reader, where: KeyPath, key: str, task: str, base: str) -> AxisKind:
    if key in SPECIAL_KEYS:
        return "special"
    if key == "rules":
        return "rules"
    head = _key_path(reader, where, key)[0]
    if head in _DESIGN_KEYS:
        return "design"
    if head in SCENARIO_KEYS and base == "scenario":
        return "scenario"
    known = [*SPECIAL_KEYS, "rules", *(f"{k}..." for k in _DESIGN_KEYS)]
    if task == "simulate":
        known += [f"{k}..." for k in SCENARIO_KEYS]
    raise reader.fail(where, f"unknown grid key {key!r}", "one of " + ", ".join(known))


def _text(doc: YamlDocument | None, path: KeyPath, value: object) -> str:
    raw = None if doc is None else doc.raw.get(path)
    if raw is not None and not isinstance(value, (list, dict)):
        return raw if not isinstance(value, str) else json.dumps(value)
    return json.dumps(value)


def _special(reader: Reader, path: KeyPath, key: str, value: object, task: str) -> Any:
    if key == "robots":
        if task == "simulate":  # the scenario's own limit (robots.count)
            return reader.integer(path, value, minimum=2, maximum=MAX_ROBOTS)
        n = reader.integer(
            path, value, minimum=2, maximum=None if task == "verify" else MAX_MAGNITUDE
        )
        if task == "verify":  # the limit of verify --robots
            check_verify_robots(n, key="grid.robots", file=reader.source, line=reader.line(path))
        return n
    if key == "dim":
        return reader.integer(path, value, minimum=1, maximum=3)
    if key == "seed":  # the range of verify --seed and of a scenario's robots.seed
        return reader.integer(path, value, minimum=0, maximum=MAX_SEED)
    return float(reader.number(path, value, above=0))


def _values(reader: Reader, key: str, raw: object) -> Sequence[Any]:
    where: KeyPath = ("grid", key)
    seq = reader.sequence(where, raw, expected="a non-empty list of values")
    if not seq:
        raise reader.fail(where, "got an empty list", "a non-empty list of values")
    return seq


def _axis(
    reader: Reader, doc: YamlDocument | None, key: str, raw: object, kind: AxisKind, task: str
) -> Axis:
    where: KeyPath = ("grid", key)
    seq = _values(reader, key, raw)
    values: list[Any] = []
    for i, v in enumerate(seq):
        p = (*where, i)
        if kind == "special":
            values.append(_special(reader, p, key, v, task))
        elif kind == "rules":
            name = reader.string(p, v, nonempty=True, expected="a path to a rules file")
            target = Path(name)
            values.append(str(target if target.is_absolute() else _dir(reader) / target))
        else:
            values.append(v)
    texts = tuple(_text(doc, (*where, i), v) for i, v in enumerate(seq))
    if kind == "rules":
        texts = tuple(values)
    if len(set(texts)) != len(texts):
        raise reader.fail(where, "a value is listed twice", "distinct values")
    return Axis(key=key, kind=kind, values=tuple(values), texts=texts)


def _dir(reader: Reader) -> Path:
    return Path(".") if reader.source is None else reader.source.parent


def _check_paths(reader: Reader, axes: tuple[Axis, ...], target: Path, base: str) -> None:
    """Every design (scenario) key path and value applies to the base rules (scenario) file."""
    kind = "design" if base == "rules" else "scenario"
    mine = [a for a in axes if a.kind == kind]
    if not mine or (kind == "design" and any(a.kind == "rules" for a in axes)):
        return  # a design key with several rules files is checked per point
    data = load_yaml(target, error=InputError).data
    for axis in mine:
        for i, text in enumerate(axis.texts):
            try:
                apply_overrides(data, [f"{axis.key}={text}"])
            except ScenarioError as exc:
                raise reader.fail(
                    ("grid", axis.key, i),
                    f"does not apply to {target.name}: {exc.message}",
                    exc.expected or f"a key path of {target.name}",
                ) from None


def _counts(reader: Reader, raw: object) -> dict[str, int]:
    m = reader.mapping(("counts",), raw, keys=tuple(MAX_COUNTS))
    return {
        k: reader.integer(("counts", k), v, minimum=1, maximum=MAX_COUNTS[k]) for k, v in m.items()
    }


def parse_sweep(doc: YamlDocument) -> SweepSpec:
    """Validate a parsed sweep document (see the module docstring)."""
    reader = Reader.of(doc)
    top = reader.mapping((), doc.data, keys=_TOP, required=("task", "grid"))
    task = reader.choice(("task",), top["task"], TASKS)
    bases = [k for k in ("rules", "scenario") if k in top]
    if len(bases) != 1:
        raise reader.fail((), "give exactly one base", "either a 'rules:' or a 'scenario:' file")
    base = bases[0]
    if task == "simulate" and base != "scenario":
        raise reader.fail(("rules",), "task simulate needs a scenario", "a 'scenario:' file")
    if task != "simulate" and base != "rules":
        raise reader.fail(("scenario",), f"task {task} needs a design", "a 'rules:' file")
    name = reader.string((base,), top[base], nonempty=True, expected="a path to a file")
    target = Path(name) if Path(name).is_absolute() else _dir(reader) / name
    if target.exists() and not target.is_file():  # a FIFO would block, /dev/zero never end
        raise reader.fail((base,), f"{target} is not a regular file", "a design or scenario file")
    grid = reader.mapping(("grid",), top["grid"], expected="a mapping of keys to value lists")
    if not grid:
        raise reader.fail(("grid",), "got an empty grid", "at least one key with its values")
    repeat = None
    if "repeat" in top:
        repeat = reader.integer(("repeat",), top["repeat"], minimum=1, maximum=MAX_SWEEP_POINTS)
        if "seed" in grid:
            raise reader.fail(("repeat",), "given with grid.seed", "either repeat or grid.seed")
    # the number of points, from the axis lengths alone: before any value is read or expanded
    total = math.prod(len(_values(reader, str(k), v)) for k, v in grid.items()) * (repeat or 1)
    check_count(
        total,
        limit=MAX_SWEEP_POINTS,
        key="grid",
        what="points",
        file=doc.path,
        line=reader.line(("grid",)),
        hint=f"at most {MAX_SWEEP_POINTS} points (the product of the grid's value counts and "
        "repeat): split the study into several sweeps",
    )
    axes = tuple(
        _axis(reader, doc, str(k), v, _kind(reader, ("grid", str(k)), str(k), task, base), task)
        for k, v in grid.items()
    )
    _check_paths(reader, axes, target, base)
    time_limit = None
    if "time_limit" in top:
        time_limit = float(reader.number(("time_limit",), top["time_limit"], above=0))
    counts = _counts(reader, top["counts"]) if "counts" in top else None
    description = ""
    if "description" in top:
        description = reader.string(("description",), top["description"])
    return SweepSpec(
        path=doc.path,
        task=cast(Task, task),
        rules=target if base == "rules" else None,
        scenario=target if base == "scenario" else None,
        axes=axes,
        repeat=repeat,
        time_limit=time_limit,
        counts=counts,
        description=description,
    )


def point_count(spec: SweepSpec) -> int:
    """The number of points of ``spec``: the product of its axis lengths and ``repeat``."""
    return math.prod(len(a.values) for a in spec.axes) * (spec.repeat or 1)


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a ``SWEEP.yaml`` file.

    Raises
    ------
    InputError
        With the file, line, key and expectation of the first problem found.
    """
    return parse_sweep(load_yaml(path, error=InputError))
