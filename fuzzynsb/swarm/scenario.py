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

Optional NSB options (``docs/nsb.rst``), all off by default (the paper's composition)::

    robots: {safe_distance: 3}         # robot-robot safety task
    goal: {task: centroid}             # the swarm's centroid to the goal (default: robots)
    nsb: {hysteresis: 0.2, escape: true}
    time: {adaptive: true, max_substeps: 1000}

``--set KEY=VALUE`` overrides (:mod:`fuzzynsb.swarm.overrides`) are applied to the parsed
document before validation, so they are validated exactly like the file. Every value is read by
:class:`fuzzynsb.io.validate.Reader`; every problem raises
:class:`~fuzzynsb.errors.ScenarioError` naming the file, the line (for values from the file),
the key path and what was expected; problems in the rules file raise the
:class:`~fuzzynsb.errors.RuleFileError` of :func:`fuzzynsb.fuzzy.design.load_design` unchanged.

Examples
--------
>>> from pathlib import Path
>>> import fuzzynsb
>>> examples = Path(fuzzynsb.__file__).resolve().parents[1] / "examples"
>>> sc = load_scenario(examples / "aggregation.yaml", overrides=["robots.count=4"])
>>> sc.robots.count, sc.initial_positions().shape
(4, (4, 2))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import ScenarioError
from fuzzynsb.formats import load_design
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.io.limits import MAX_SEED, MAX_SUBSTEPS
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, load_yaml
from fuzzynsb.swarm.options import (
    GOAL_TASKS,
    NSBOptions,
    check_coincident,
    format_point,
    key_locations,
    read_flag,
    read_nsb,
    stability,
)
from fuzzynsb.swarm.overrides import apply_overrides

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
    "load_scenario",
]

#: Side of the default initial box ``[0, 100]^n``.
DEFAULT_BOX_SIZE = 100.0
#: Default number of saved frames (``time.save_every`` defaults to ``steps // this``).
_DEFAULT_FRAMES = 200

_TOP_KEYS = ("rules", "distance", "robots", "obstacles", "goal", "gains", "nsb", "time")
_ROBOT_KEYS = ("count", "dim", "init", "seed", "safe_distance")
_INIT_KEYS = ("box", "positions")
_OBSTACLE_KEYS = ("at", "safe_distance")
_GOAL_KEYS = ("at", "tolerance", "task")
_GAIN_KEYS = ("k_vo", "k_vg")
_TIME_KEYS = ("dt", "steps", "save_every", "tol", "max_travel", "adaptive", "max_substeps")
#: Default sub-step budget per ``dt`` step with ``time.adaptive``.
_DEFAULT_SUBSTEPS = 1000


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
    safe_distance:
        Robot-robot safe distance of the safety task, or ``None`` (no safety task, the paper's).
    """

    count: int
    dim: int
    seed: int
    box: tuple[tuple[float, ...], tuple[float, ...]] | None
    positions: tuple[tuple[float, ...], ...] | None = field(default=None, repr=False)
    safe_distance: float | None = None


@dataclass(frozen=True)
class Obstacle:
    """A static point obstacle with safe distance :math:`\\sigma_o^*`."""

    at: tuple[float, ...]
    safe_distance: float


@dataclass(frozen=True)
class Goal:
    """The goal point; the goal task is off within ``tolerance`` of it.

    ``task`` is ``"robots"`` (every robot to the goal, the paper's) or ``"centroid"`` (the
    swarm's centroid to the goal).
    """

    at: tuple[float, ...]
    tolerance: float
    task: str = "robots"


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
        Largest distance a robot may move in one step before the run stops with an error (with
        ``adaptive``: in one sub-step).
    adaptive:
        Split a step that would move a robot farther than ``max_travel`` into sub-steps.
    max_substeps:
        Largest number of sub-steps of one ``dt`` step (``adaptive`` only).
    """

    dt: float
    steps: int
    save_every: int
    tol: float
    max_travel: float
    adaptive: bool = False
    max_substeps: int = _DEFAULT_SUBSTEPS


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
    nsb:
        The NSB options (``nsb`` section).
    locations:
        ``key -> "file, line n"`` (or ``"--set"``) of the keys a run-time error may blame.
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
    nsb: NSBOptions = field(default_factory=NSBOptions)
    locations: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)

    def where(self, key: str) -> str:
        """``"key (file, line n)"`` for run-time errors that blame a scenario key."""
        loc = self.locations.get(key)
        return f"{key} ({loc})" if loc else key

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


# --------------------------------------------------------------------------- validation


#: Largest robot count accepted (pair work is chunked, but time grows like N**2).
MAX_ROBOTS = 1_000_000
#: Largest magnitude of any number in a scenario (squares must stay finite).
MAX_MAGNITUDE = 1e100


def _number(reader: Reader, path: KeyPath, value: object, **bounds: Any) -> float:
    """:meth:`Reader.number <fuzzynsb.io.validate.Reader.number>` as a float."""
    return float(reader.number(path, value, **bounds))


def _point(reader: Reader, path: KeyPath, value: object, dim: int) -> tuple[float, ...]:
    """A point of ``dim`` coordinates (in 1-D a bare number is one)."""
    what = f"a list of {dim} finite number{'s' if dim > 1 else ''} (robots.dim = {dim})"
    coords = reader.numbers(
        path,
        value,
        length=dim,
        noun="coordinates",
        scalar=dim == 1,
        expected=what,
    )
    return tuple(float(x) for x in coords)


def _robots(reader: Reader, raw: object) -> tuple[Robots, dict[str, Any]]:
    path: KeyPath = ("robots",)
    m = reader.mapping(path, {} if raw is None else raw, keys=_ROBOT_KEYS)
    dim = reader.integer(
        (*path, "dim"), m.get("dim", 2), minimum=1, maximum=3, expected="1, 2 or 3"
    )
    seed = reader.integer((*path, "seed"), m.get("seed", 0), minimum=0, maximum=MAX_SEED)
    init_path: KeyPath = (*path, "init")
    init = m.get("init")
    if init is None:
        init = {"box": [[0.0] * dim, [DEFAULT_BOX_SIZE] * dim]}
    im = reader.mapping(init_path, init, keys=_INIT_KEYS)
    if ("box" in im) == ("positions" in im):
        raise reader.fail(init_path, "give exactly one of box and positions", "box or positions")
    box: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    positions: tuple[tuple[float, ...], ...] | None = None
    if "box" in im:
        bpath: KeyPath = (*init_path, "box")
        corners = reader.sequence(bpath, im["box"], expected="[[low...], [high...]], two corners")
        if len(corners) != 2:
            raise reader.fail(
                bpath, f"got {len(corners)} corners", "[[low...], [high...]], two corners"
            )
        lo = _point(reader, (*bpath, 0), corners[0], dim)
        hi = _point(reader, (*bpath, 1), corners[1], dim)
        if not all(a < c for a, c in zip(lo, hi, strict=True)):
            raise reader.fail(
                bpath,
                f"low corner {list(lo)} not below high corner {list(hi)}",
                "low < high in every coordinate",
            )
        box = (lo, hi)
        count = reader.integer((*path, "count"), m.get("count", 20), minimum=1, maximum=MAX_ROBOTS)
    else:
        ppath: KeyPath = (*init_path, "positions")
        pts = reader.sequence(ppath, im["positions"], expected="a non-empty list of points")
        if not pts:
            raise reader.fail(ppath, "got an empty list", "a non-empty list of points")
        positions = tuple(_point(reader, (*ppath, i), q, dim) for i, q in enumerate(pts))
        count = len(positions)
        if "count" in m:
            given = reader.integer((*path, "count"), m["count"], minimum=1)
            if given != count:
                raise reader.fail(
                    (*path, "count"),
                    f"count {given} but {count} positions are given",
                    "the number of robots.init.positions (or omit count)",
                )
    safe_distance: float | None = None
    if m.get("safe_distance") is not None:
        safe_distance = _number(
            reader,
            (*path, "safe_distance"),
            m["safe_distance"],
            above=0,
            expected="a number > 0 (robot-robot safe distance), or null",
        )
    robots = Robots(count, dim, seed, box, positions, safe_distance)
    resolved: dict[str, Any] = {"count": count, "dim": dim, "seed": seed}
    if safe_distance is not None:
        resolved["safe_distance"] = safe_distance
    if box is not None:
        resolved["init"] = {"box": [list(box[0]), list(box[1])]}
    else:
        resolved["init"] = {"positions": [list(q) for q in positions or ()]}
    return robots, resolved


def _obstacles(reader: Reader, raw: object, dim: int) -> tuple[Obstacle, ...]:
    path: KeyPath = ("obstacles",)
    if raw is None:
        return ()
    items = reader.sequence(path, raw, expected="a list of {at: [...], safe_distance: ...}")
    out = []
    for i, item in enumerate(items):
        ipath: KeyPath = (*path, i)
        m = reader.mapping(ipath, item, keys=_OBSTACLE_KEYS)
        for k in _OBSTACLE_KEYS:
            if k not in m:
                raise reader.missing((*ipath, k), "at and safe_distance")
        at = _point(reader, (*ipath, "at"), m["at"], dim)
        sd = _number(reader, (*ipath, "safe_distance"), m["safe_distance"], above=0)
        out.append(Obstacle(at=at, safe_distance=sd))
    return tuple(out)


def _goal(reader: Reader, raw: object, dim: int) -> Goal | None:
    path: KeyPath = ("goal",)
    if raw is None:
        return None
    m = reader.mapping(path, raw, keys=_GOAL_KEYS)
    if "at" not in m:
        raise reader.missing((*path, "at"), "the goal point")
    at = _point(reader, (*path, "at"), m["at"], dim)
    tol = _number(reader, (*path, "tolerance"), m.get("tolerance", 0.0), at_least=0)
    task = reader.choice((*path, "task"), m.get("task", "robots"), GOAL_TASKS)
    return Goal(at=at, tolerance=tol, task=task)


def _gains(reader: Reader, raw: object) -> Gains:
    path: KeyPath = ("gains",)
    m = reader.mapping(path, {} if raw is None else raw, keys=_GAIN_KEYS)
    k_vo = _number(
        reader,
        (*path, "k_vo"),
        m.get("k_vo", -1.0),
        below=0,
        expected=(
            "a negative number (negative k_vo pushes robots away from obstacles; docs/nsb.rst)"
        ),
    )
    k_vg = _number(
        reader,
        (*path, "k_vg"),
        m.get("k_vg", 0.02),
        at_least=0,
        expected="a finite number >= 0 (positive attracts)",
    )
    return Gains(k_vo=k_vo, k_vg=k_vg)


def _time(reader: Reader, raw: object, distance: float) -> TimeGrid:
    path: KeyPath = ("time",)
    m = reader.mapping(path, {} if raw is None else raw, keys=_TIME_KEYS)
    dt = _number(reader, (*path, "dt"), m.get("dt", 0.05), above=0)
    steps = reader.integer((*path, "steps"), m.get("steps", 5000), minimum=0)
    save_every = reader.integer(
        (*path, "save_every"), m.get("save_every", max(1, steps // _DEFAULT_FRAMES)), minimum=1
    )
    tol = _number(
        reader,
        (*path, "tol"),
        m.get("tol", 1e-6),
        at_least=0,
        expected="a finite number >= 0 (0: never stop early)",
    )
    max_travel = _number(reader, (*path, "max_travel"), m.get("max_travel", distance), above=0)
    adaptive = read_flag(reader, (*path, "adaptive"), m.get("adaptive", False))
    max_sub = reader.integer(
        (*path, "max_substeps"),
        m.get("max_substeps", _DEFAULT_SUBSTEPS),
        minimum=1,
        maximum=MAX_SUBSTEPS,
    )
    return TimeGrid(
        dt=dt,
        steps=steps,
        save_every=save_every,
        tol=tol,
        max_travel=max_travel,
        adaptive=adaptive,
        max_substeps=max_sub,
    )


def _check_geometry(
    reader: Reader, robots: Robots, obstacles: tuple[Obstacle, ...], goal: Goal | None
) -> None:
    check_coincident(
        reader, _initial_positions(robots), explicit=robots.positions is not None, seed=robots.seed
    )
    if not obstacles:
        return
    centers = np.array([o.at for o in obstacles], dtype=np.float64)
    safe = np.array([o.safe_distance for o in obstacles], dtype=np.float64)
    if goal is not None:
        dist = np.linalg.norm(centers - np.array(goal.at), axis=1)
        inside = np.flatnonzero(dist < safe)
        if inside.size:
            m = int(inside[0])
            raise reader.fail(
                ("goal", "at"),
                f"goal {format_point(goal.at)} is {dist[m]:.6g} from obstacles[{m}] at "
                f"{format_point(obstacles[m].at)}, inside its safe distance {safe[m]:g}",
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
            raise reader.fail(
                where,
                f"robot {i} starts at {format_point(p[i])}, {dist[i]:.6g} from obstacles[{m}] at "
                f"{format_point(obstacles[m].at)}, inside its safe distance {safe[m]:g} "
                f"({inside.size} robot{'s' if inside.size > 1 else ''} inside); {hint}",
                "every robot outside every obstacle's safe distance at the start",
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
    doc = load_yaml(source, error=ScenarioError)
    data, touched = _apply(doc, source, overrides)
    reader = Reader.of(
        doc, source=source, error=ScenarioError, overridden=touched, magnitude=MAX_MAGNITUDE
    )
    if isinstance(data, dict) and not set(data) & {"robots", "time", "obstacles", "goal"}:
        design_keys = sorted(set(data) & {"input", "output", "partition", "defuzzify"})
        if design_keys:  # a rules file given where a scenario is wanted
            raise reader.fail(
                (),
                f"this is a rules file (design keys {', '.join(design_keys)}), not a scenario",
                "a scenario.yaml with robots and time, whose 'rules:' names this file"
                " (docs/scenario.rst); inspect a design with fuzzynsb design",
            )
    top = reader.mapping((), data, keys=_TOP_KEYS)
    if "rules" not in top:
        raise reader.missing(("rules",), "the path of a rules file (relative to this file)")
    rules_value = reader.string(
        ("rules",), top["rules"], nonempty=True, expected="a path to a rules file"
    )
    if "\0" in rules_value:
        raise reader.fail(("rules",), "the path contains a NUL character", "a path to a rules file")
    rules_path = Path(rules_value)
    if not rules_path.is_absolute():
        rules_path = source.parent / rules_path
    # a .fis/.fcl/.fll rules file by extension; `distance:` gives (or overrides) its d
    d = top.get("distance")
    design = load_design(
        rules_path, distance=None if d is None else reader.number(("distance",), d, above=0)
    )
    robots, robots_resolved = _robots(reader, top.get("robots"))
    obstacles = _obstacles(reader, top.get("obstacles"), robots.dim)
    goal = _goal(reader, top.get("goal"), robots.dim)
    gains = _gains(reader, top.get("gains"))
    nsb = read_nsb(reader, top.get("nsb"))
    grid = _time(reader, top.get("time"), design.distance)
    _check_geometry(reader, robots, obstacles, goal)
    obstacle_task = bool(obstacles) or robots.safe_distance is not None
    stability(
        reader,
        gains.k_vo,
        gains.k_vg,
        grid.dt,
        grid.adaptive,
        obstacles=obstacle_task,
        goal=goal is not None,
    )
    resolved: dict[str, Any] = {
        "rules": rules_value,
        "robots": robots_resolved,
        "obstacles": [{"at": list(o.at), "safe_distance": o.safe_distance} for o in obstacles],
        "goal": None if goal is None else {"at": list(goal.at), "tolerance": goal.tolerance},
        "gains": {"k_vo": gains.k_vo, "k_vg": gains.k_vg},
        "nsb": {"hysteresis": nsb.hysteresis, "escape": nsb.escape},
        "time": {
            "dt": grid.dt,
            "steps": grid.steps,
            "save_every": grid.save_every,
            "tol": grid.tol,
            "max_travel": grid.max_travel,
            "adaptive": grid.adaptive,
            "max_substeps": grid.max_substeps,
        },
    }
    if goal is not None and goal.task != "robots":
        resolved["goal"]["task"] = goal.task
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
        nsb=nsb,
        locations=key_locations(reader),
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
