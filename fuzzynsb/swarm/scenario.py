"""Parse and validate a ``scenario.yaml`` simulation file into a :class:`Scenario`.

A scenario names a rules file (the fuzzy force law), the robots, optional point obstacles and
goal, the NSB gains and the time grid. Every key is documented in ``docs/scenario.rst``::

    rules: paper.yaml                  # relative to this file
    robots:
      count: 20
      dim: 2                           # 1, 2 or 3
      init: {box: [[0, 0], [100, 100]]}   # or init: {positions: [[x, y], ...]}
      seed: 1
    obstacles:
      - {at: [200, 220], safe_distance: 25}
    goal: {at: [450, 450], tolerance: 5}
    gains: {k_vo: -1.0, k_vg: 0.02}
    time: {dt: 0.05, steps: 5000}

``--set KEY=VALUE`` overrides (dotted keys, ``[i]`` for list items, values read as YAML) are
applied to the parsed document before validation, so they are validated exactly like the file.
Every problem raises :class:`~fuzzynsb.errors.ScenarioError` naming the file, the line (for
values from the file), the key path and what was expected; problems in the rules file raise the
:class:`~fuzzynsb.errors.RuleFileError` of :func:`fuzzynsb.fuzzy.design.load_design` unchanged.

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
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from fuzzynsb.errors import RuleFileError, ScenarioError
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, format_key, load_yaml

__all__ = [
    "DEFAULT_BOX_SIZE",
    "MAX_MAGNITUDE",
    "MAX_ROBOTS",
    "Gains",
    "Goal",
    "Obstacle",
    "Robots",
    "Scenario",
    "TimeGrid",
    "apply_overrides",
    "load_scenario",
    "parse_override",
]

#: Side of the default initial box ``[0, 100]^n``.
DEFAULT_BOX_SIZE = 100.0
#: Default number of saved frames (``time.save_every`` defaults to ``steps // this``).
_DEFAULT_FRAMES = 200

_TOP_KEYS = ("rules", "robots", "obstacles", "goal", "gains", "time")
_ROBOT_KEYS = ("count", "dim", "init", "seed")
_INIT_KEYS = ("box", "positions")
_OBSTACLE_KEYS = ("at", "safe_distance")
_GOAL_KEYS = ("at", "tolerance")
_GAIN_KEYS = ("k_vo", "k_vg")
_TIME_KEYS = ("dt", "steps", "save_every", "tol", "max_travel")


# --------------------------------------------------------------------------- dataclasses


@dataclass(frozen=True)
class Robots:
    """The swarm: ``count`` robots in ``dim`` dimensions.

    Attributes
    ----------
    count, dim, seed:
        As in the file.
    box:
        ``(low, high)`` corners of the uniform initial box, or ``None`` with explicit positions.
    positions:
        Explicit initial positions, or ``None`` for a random box.
    """

    count: int
    dim: int
    seed: int
    box: tuple[tuple[float, ...], tuple[float, ...]] | None
    positions: tuple[tuple[float, ...], ...] | None = field(default=None, repr=False)


@dataclass(frozen=True)
class Obstacle:
    """A static point obstacle with safe distance :math:`\\sigma_o^*`."""

    at: tuple[float, ...]
    safe_distance: float


@dataclass(frozen=True)
class Goal:
    """The goal point; the goal task is off within ``tolerance`` of it."""

    at: tuple[float, ...]
    tolerance: float


@dataclass(frozen=True)
class Gains:
    """NSB gains: ``k_vo < 0`` pushes away from obstacles, ``k_vg >= 0`` attracts to the goal."""

    k_vo: float
    k_vg: float


@dataclass(frozen=True)
class TimeGrid:
    """Explicit Euler grid and stopping rules.

    Attributes
    ----------
    dt:
        Time step.
    steps:
        Largest number of steps.
    save_every:
        A frame is saved every ``save_every`` steps (and at the end).
    tol:
        Stop early when every robot is slower than ``tol * d`` (0 disables).
    max_travel:
        Largest distance a robot may move in one step before the run stops with an error.
    """

    dt: float
    steps: int
    save_every: int
    tol: float
    max_travel: float


@dataclass(frozen=True)
class Scenario:
    """A validated simulation scenario.

    Attributes
    ----------
    path:
        The scenario file (``None`` if built from a mapping).
    rules:
        The resolved rules file.
    design:
        The compiled design (:func:`fuzzynsb.fuzzy.design.load_design`).
    robots, obstacles, goal, gains, time:
        The validated sections.
    data:
        The resolved document (after ``--set`` overrides, with defaults filled in), as plain
        JSON-compatible Python objects.
    """

    path: Path | None
    rules: Path
    design: Design = field(compare=False, repr=False)
    robots: Robots
    obstacles: tuple[Obstacle, ...]
    goal: Goal | None
    gains: Gains
    time: TimeGrid
    data: Mapping[str, Any] = field(compare=False, repr=False)

    @property
    def dim(self) -> int:
        """Dimension ``n`` of the space."""
        return self.robots.dim

    @property
    def obstacle_centers(self) -> NDArray[np.float64]:
        """Obstacle centres, shape ``(M, n)``."""
        return np.array([o.at for o in self.obstacles], dtype=np.float64).reshape(-1, self.dim)

    @property
    def safe_distances(self) -> NDArray[np.float64]:
        """Safe distances, shape ``(M,)``."""
        return np.array([o.safe_distance for o in self.obstacles], dtype=np.float64)

    def initial_positions(self) -> NDArray[np.float64]:
        """Initial positions ``(N, n)``: explicit, or uniform in the box drawn with ``seed``."""
        return _initial_positions(self.robots)


def _initial_positions(robots: Robots) -> NDArray[np.float64]:
    if robots.positions is not None:
        return np.array(robots.positions, dtype=np.float64).reshape(robots.count, robots.dim)
    if robots.box is None:
        raise ScenarioError("robots need either a box or explicit positions", key="robots.init")
    lo, hi = (np.array(c, dtype=np.float64) for c in robots.box)
    rng = np.random.default_rng(robots.seed)
    return lo + (hi - lo) * rng.random((robots.count, robots.dim))


# --------------------------------------------------------------------------- overrides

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
        path.extend(int(i.rstrip("]")) for i in idx)
    try:
        parsed = yaml.safe_load(value) if value.strip() else None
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


# --------------------------------------------------------------------------- validation


class _Ctx:
    def __init__(self, doc: YamlDocument | None, source: Path | None, touched: set[KeyPath]):
        self.doc = doc
        self.source = source
        self.touched = touched

    def overridden(self, path: KeyPath) -> bool:
        return any(path[: len(t)] == t for t in self.touched)

    def error(self, path: KeyPath, message: str, expected: str | None = None) -> ScenarioError:
        if self.overridden(path):
            line = None
            message += " (from --set)"
        else:
            line = None if self.doc is None else self.doc.line(path)
            inner = sorted(format_key(t) for t in self.touched if t[: len(path)] == path)
            if inner:
                # e.g. --set robots.init.positions=... next to the file's robots.init.box
                message += " (after --set " + ", ".join(inner) + ")"
        return ScenarioError(
            message, file=self.source, line=line, key=format_key(path) or None, expected=expected
        )


def _tname(value: object) -> str:
    if value is None:
        return "null"
    return {dict: "mapping", list: "list", str: "string", bool: "boolean"}.get(
        type(value), type(value).__name__
    )


def _key_text(key: object) -> str:
    """A mapping key as YAML writes it (``null``, ``true``, ``3``, ``name``)."""
    if isinstance(key, str):
        return key
    if key is None:
        return "null"
    if isinstance(key, bool):
        return "true" if key else "false"
    return str(key)


def _mapping(ctx: _Ctx, path: KeyPath, value: object, keys: Sequence[str]) -> Mapping[str, Any]:
    if not isinstance(value, dict):
        raise ctx.error(path, f"got {_tname(value)}", "a mapping with keys " + ", ".join(keys))
    for k in value:
        if k not in keys:
            name = _key_text(k)
            shown = repr(k) if isinstance(k, str) else name
            raise ctx.error((*path, name), f"unknown key {shown}", "one of " + ", ".join(keys))
    return value


#: Largest robot count accepted (pair work is chunked, but time grows like N**2).
MAX_ROBOTS = 1_000_000
#: Largest magnitude of any number in a scenario (squares must stay finite).
MAX_MAGNITUDE = 1e100

#: YAML 1.2 floats that PyYAML (YAML 1.1) reads as strings, such as ``1e-3``.
_SCI_RE = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)[eE][-+]?\d+$")


def _number(ctx: _Ctx, path: KeyPath, value: object, what: str = "a finite number") -> float:
    if isinstance(value, str) and _SCI_RE.match(value.strip()):
        value = float(value)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ctx.error(path, f"got {_tname(value)} {value!r}", what)
    x = float(value)
    if not math.isfinite(x):
        raise ctx.error(path, f"got {value!r}", what)
    if abs(x) > MAX_MAGNITUDE:
        # squares of such numbers overflow: distances would become inf
        raise ctx.error(path, f"got {value!r}, beyond +-{MAX_MAGNITUDE:g}", what)
    return x


def _integer(ctx: _Ctx, path: KeyPath, value: object, minimum: int, what: str) -> int:
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ctx.error(path, f"got {_tname(value)} {value!r}", what)
    if value < minimum:
        raise ctx.error(path, f"got {value}", what)
    return value


def _point(ctx: _Ctx, path: KeyPath, value: object, dim: int) -> tuple[float, ...]:
    what = f"a list of {dim} finite number{'s' if dim > 1 else ''} (robots.dim = {dim})"
    if dim == 1 and not isinstance(value, list | bool) and isinstance(value, int | float):
        value = [value]
    if not isinstance(value, list):
        raise ctx.error(path, f"got {_tname(value)}", what)
    if len(value) != dim:
        raise ctx.error(path, f"a point with {len(value)} coordinates", what)
    return tuple(_number(ctx, (*path, i), v, what) for i, v in enumerate(value))


def _robots(ctx: _Ctx, raw: object) -> tuple[Robots, dict[str, Any]]:
    path: KeyPath = ("robots",)
    m = _mapping(ctx, path, {} if raw is None else raw, _ROBOT_KEYS)
    dim = _integer(ctx, (*path, "dim"), m.get("dim", 2), 1, "1, 2 or 3")
    if dim > 3:
        raise ctx.error((*path, "dim"), f"got {dim}", "1, 2 or 3")
    seed = _integer(ctx, (*path, "seed"), m.get("seed", 0), 0, "an integer >= 0")
    init_path: KeyPath = (*path, "init")
    init = m.get("init")
    if init is None:
        init = {"box": [[0.0] * dim, [DEFAULT_BOX_SIZE] * dim]}
    im = _mapping(ctx, init_path, init, _INIT_KEYS)
    if ("box" in im) == ("positions" in im):
        raise ctx.error(init_path, "give exactly one of box and positions", "box or positions")
    box: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    positions: tuple[tuple[float, ...], ...] | None = None
    if "box" in im:
        bpath: KeyPath = (*init_path, "box")
        b = im["box"]
        if not isinstance(b, list) or len(b) != 2:
            raise ctx.error(bpath, f"got {_tname(b)}", "[[low...], [high...]], two corners")
        lo = _point(ctx, (*bpath, 0), b[0], dim)
        hi = _point(ctx, (*bpath, 1), b[1], dim)
        if not all(a < c for a, c in zip(lo, hi, strict=True)):
            raise ctx.error(
                bpath,
                f"low corner {list(lo)} not below high corner {list(hi)}",
                "low < high in every coordinate",
            )
        box = (lo, hi)
        count = _integer(
            ctx, (*path, "count"), m.get("count", 20), 1, f"an integer from 1 to {MAX_ROBOTS:,}"
        )
        if count > MAX_ROBOTS:
            raise ctx.error(
                (*path, "count"), f"got {count:,}", f"an integer from 1 to {MAX_ROBOTS:,}"
            )
    else:
        ppath: KeyPath = (*init_path, "positions")
        pts = im["positions"]
        if not isinstance(pts, list) or not pts:
            raise ctx.error(ppath, f"got {_tname(pts)}", "a non-empty list of points")
        positions = tuple(_point(ctx, (*ppath, i), q, dim) for i, q in enumerate(pts))
        count = len(positions)
        if "count" in m:
            given = _integer(ctx, (*path, "count"), m["count"], 1, "an integer >= 1")
            if given != count:
                raise ctx.error(
                    (*path, "count"),
                    f"count {given} but {count} positions are given",
                    "the number of robots.init.positions (or omit count)",
                )
    robots = Robots(count=count, dim=dim, seed=seed, box=box, positions=positions)
    resolved: dict[str, Any] = {"count": count, "dim": dim, "seed": seed}
    if box is not None:
        resolved["init"] = {"box": [list(box[0]), list(box[1])]}
    else:
        resolved["init"] = {"positions": [list(q) for q in positions or ()]}
    return robots, resolved


def _obstacles(ctx: _Ctx, raw: object, dim: int) -> tuple[Obstacle, ...]:
    path: KeyPath = ("obstacles",)
    if raw is None:
        return ()
    if not isinstance(raw, list):
        raise ctx.error(path, f"got {_tname(raw)}", "a list of {at: [...], safe_distance: ...}")
    out = []
    for i, item in enumerate(raw):
        ipath: KeyPath = (*path, i)
        m = _mapping(ctx, ipath, item, _OBSTACLE_KEYS)
        for k in _OBSTACLE_KEYS:
            if k not in m:
                raise ctx.error((*ipath, k), "missing", "at and safe_distance")
        at = _point(ctx, (*ipath, "at"), m["at"], dim)
        sd = _number(ctx, (*ipath, "safe_distance"), m["safe_distance"], "a number > 0")
        if sd <= 0:
            raise ctx.error((*ipath, "safe_distance"), f"got {sd:g}", "a number > 0")
        out.append(Obstacle(at=at, safe_distance=sd))
    return tuple(out)


def _goal(ctx: _Ctx, raw: object, dim: int) -> Goal | None:
    path: KeyPath = ("goal",)
    if raw is None:
        return None
    m = _mapping(ctx, path, raw, _GOAL_KEYS)
    if "at" not in m:
        raise ctx.error((*path, "at"), "missing", "the goal point")
    at = _point(ctx, (*path, "at"), m["at"], dim)
    tol = _number(ctx, (*path, "tolerance"), m.get("tolerance", 0.0), "a number >= 0")
    if tol < 0:
        raise ctx.error((*path, "tolerance"), f"got {tol:g}", "a number >= 0")
    return Goal(at=at, tolerance=tol)


def _gains(ctx: _Ctx, raw: object) -> Gains:
    path: KeyPath = ("gains",)
    m = _mapping(ctx, path, {} if raw is None else raw, _GAIN_KEYS)
    k_vo = _number(ctx, (*path, "k_vo"), m.get("k_vo", -1.0))
    if k_vo >= 0:
        raise ctx.error(
            (*path, "k_vo"),
            f"got {k_vo:g}",
            "a negative number (negative k_vo pushes robots away from obstacles; docs/nsb.rst)",
        )
    k_vg = _number(ctx, (*path, "k_vg"), m.get("k_vg", 0.02), "a number >= 0")
    if k_vg < 0:
        raise ctx.error((*path, "k_vg"), f"got {k_vg:g}", "a number >= 0 (positive attracts)")
    return Gains(k_vo=k_vo, k_vg=k_vg)


def _time(ctx: _Ctx, raw: object, distance: float) -> TimeGrid:
    path: KeyPath = ("time",)
    m = _mapping(ctx, path, {} if raw is None else raw, _TIME_KEYS)
    dt = _number(ctx, (*path, "dt"), m.get("dt", 0.05), "a number > 0")
    if dt <= 0:
        raise ctx.error((*path, "dt"), f"got {dt:g}", "a number > 0")
    steps = _integer(ctx, (*path, "steps"), m.get("steps", 5000), 0, "an integer >= 0")
    save_every = _integer(
        ctx,
        (*path, "save_every"),
        m.get("save_every", max(1, steps // _DEFAULT_FRAMES)),
        1,
        "an integer >= 1",
    )
    tol = _number(ctx, (*path, "tol"), m.get("tol", 1e-6), "a number >= 0")
    if tol < 0:
        raise ctx.error((*path, "tol"), f"got {tol:g}", "a number >= 0 (0: never stop early)")
    max_travel = _number(ctx, (*path, "max_travel"), m.get("max_travel", distance), "a number > 0")
    if max_travel <= 0:
        raise ctx.error((*path, "max_travel"), f"got {max_travel:g}", "a number > 0")
    return TimeGrid(dt=dt, steps=steps, save_every=save_every, tol=tol, max_travel=max_travel)


def _fmt_point(x: Iterable[float]) -> str:
    return "(" + ", ".join(f"{v:.6g}" for v in x) + ")"


def _check_geometry(
    ctx: _Ctx, robots: Robots, obstacles: tuple[Obstacle, ...], goal: Goal | None
) -> None:
    if not obstacles:
        return
    centers = np.array([o.at for o in obstacles], dtype=np.float64)
    safe = np.array([o.safe_distance for o in obstacles], dtype=np.float64)
    if goal is not None:
        dist = np.linalg.norm(centers - np.array(goal.at), axis=1)
        inside = np.flatnonzero(dist < safe)
        if inside.size:
            m = int(inside[0])
            raise ctx.error(
                ("goal", "at"),
                f"goal {_fmt_point(goal.at)} is {dist[m]:.6g} from obstacles[{m}] at "
                f"{_fmt_point(obstacles[m].at)}, inside its safe distance {safe[m]:g}",
                "a goal outside every obstacle's safe distance",
            )
    p = _initial_positions(robots)
    for m in range(len(obstacles)):
        dist = np.linalg.norm(p - centers[m], axis=1)
        inside = np.flatnonzero(dist < safe[m])
        if inside.size:
            i = int(inside[0])
            if robots.positions is not None:
                where: KeyPath = ("robots", "init", "positions", i)
                hint = "move the robot or the obstacle"
            else:
                where = ("robots", "init", "box")
                hint = f"robots are drawn uniformly in the box with seed {robots.seed}; move the "
                hint += "box or the obstacle, or change the seed"
            raise ctx.error(
                where,
                f"robot {i} starts at {_fmt_point(p[i])}, {dist[i]:.6g} from obstacles[{m}] at "
                f"{_fmt_point(obstacles[m].at)}, inside its safe distance {safe[m]:g} "
                f"({inside.size} robot{'s' if inside.size > 1 else ''} inside); {hint}",
                "every robot outside every obstacle's safe distance at the start",
            )


def _stability(ctx: _Ctx, gains: Gains, grid: TimeGrid) -> None:
    if gains.k_vo * grid.dt <= -2.0:
        raise ctx.error(
            ("gains", "k_vo"),
            f"k_vo * dt = {gains.k_vo * grid.dt:g}: the obstacle task overshoots and diverges",
            "k_vo * dt > -2 (> -1 for no overshoot); use a smaller dt or |k_vo|",
        )
    if gains.k_vg * grid.dt >= 2.0:
        raise ctx.error(
            ("gains", "k_vg"),
            f"k_vg * dt = {gains.k_vg * grid.dt:g}: the goal task overshoots and diverges",
            "k_vg * dt < 2 (< 1 for no overshoot); use a smaller dt or k_vg",
        )


def load_scenario(path: str | Path, *, overrides: Sequence[str] = ()) -> Scenario:
    """Read, override, validate and compile a scenario file.

    Parameters
    ----------
    path:
        The ``scenario.yaml`` file.
    overrides:
        ``KEY=VALUE`` strings (``--set``), applied in order before validation.

    Raises
    ------
    ScenarioError
        On any problem with the scenario or an override.
    RuleFileError
        On any problem with the rules file it names (from
        :func:`fuzzynsb.fuzzy.design.load_design`).
    """
    source = Path(path)
    try:
        doc = load_yaml(source, error=ScenarioError)
    except RecursionError:
        raise ScenarioError(
            "the YAML is nested too deeply", file=source, expected="a scenario mapping"
        ) from None
    except ValueError as exc:  # e.g. a path with a NUL byte
        raise ScenarioError(
            f"cannot read file: {exc}", file=source, expected="a readable YAML file"
        ) from None
    data, touched = _apply(doc, source, overrides)
    ctx = _Ctx(doc, source, touched)
    top = _mapping(ctx, (), data, _TOP_KEYS)
    if "rules" not in top:
        raise ctx.error(("rules",), "missing", "the path of a rules file (relative to this file)")
    rules_value = top["rules"]
    if not isinstance(rules_value, str) or not rules_value.strip():
        raise ctx.error(("rules",), f"got {_tname(rules_value)}", "a path to a rules file")
    if "\0" in rules_value:
        raise ctx.error(("rules",), "the path contains a NUL character", "a path to a rules file")
    rules_path = Path(rules_value)
    if not rules_path.is_absolute():
        rules_path = source.parent / rules_path
    try:
        design = load_design(rules_path)
    except RecursionError:
        raise RuleFileError(
            "the YAML is nested too deeply", file=rules_path, expected="a rules mapping"
        ) from None
    robots, robots_resolved = _robots(ctx, top.get("robots"))
    obstacles = _obstacles(ctx, top.get("obstacles"), robots.dim)
    goal = _goal(ctx, top.get("goal"), robots.dim)
    gains = _gains(ctx, top.get("gains"))
    grid = _time(ctx, top.get("time"), design.distance)
    _check_geometry(ctx, robots, obstacles, goal)
    _stability(ctx, gains, grid)
    resolved: dict[str, Any] = {
        "rules": rules_value,
        "robots": robots_resolved,
        "obstacles": [{"at": list(o.at), "safe_distance": o.safe_distance} for o in obstacles],
        "goal": None if goal is None else {"at": list(goal.at), "tolerance": goal.tolerance},
        "gains": {"k_vo": gains.k_vo, "k_vg": gains.k_vg},
        "time": {
            "dt": grid.dt,
            "steps": grid.steps,
            "save_every": grid.save_every,
            "tol": grid.tol,
            "max_travel": grid.max_travel,
        },
    }
    return Scenario(
        path=source,
        rules=rules_path,
        design=design,
        robots=robots,
        obstacles=obstacles,
        goal=goal,
        gains=gains,
        time=grid,
        data=resolved,
    )


def _apply(doc: YamlDocument, source: Path, overrides: Sequence[str]) -> tuple[Any, set[KeyPath]]:
    try:
        return apply_overrides(doc.data, overrides)
    except ScenarioError as exc:
        raise ScenarioError(exc.message, file=source, key=exc.key, expected=exc.expected) from None
    except RecursionError:
        raise ScenarioError(
            "the YAML is nested too deeply", file=source, expected="a scenario mapping"
        ) from None
