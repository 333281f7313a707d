"""Scenario options of the NSB composition and the run-time checks of a scenario.

:func:`fuzzynsb.swarm.scenario.load_scenario` reads the ``nsb`` section with :func:`read_nsb`,
refuses coincident start positions with :func:`check_coincident` and Euler-unstable gains with
:func:`stability`, and records with :func:`key_locations` where the keys that a run-time error
may blame are set (file and line, ``--set``, or the default). Every problem is the
:class:`~fuzzynsb.errors.ScenarioError` of the scenario's :class:`~fuzzynsb.io.validate.Reader`.

Examples
--------
>>> from fuzzynsb.errors import ScenarioError
>>> from fuzzynsb.io.validate import Reader
>>> read_nsb(Reader.of(None, error=ScenarioError), {"hysteresis": 0.2})
NSBOptions(hysteresis=0.2, escape=False)
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "GOAL_TASKS",
    "NSBOptions",
    "check_coincident",
    "format_point",
    "key_locations",
    "read_flag",
    "read_nsb",
    "stability",
]

#: The goal tasks: each robot to the goal (the paper's) or the swarm's centroid to the goal.
GOAL_TASKS = ("robots", "centroid")
_NSB_KEYS = ("hysteresis", "escape")


@dataclass(frozen=True)
class NSBOptions:
    """Options of the NSB composition beyond the paper's (``docs/nsb.rst``).

    Attributes
    ----------
    hysteresis:
        Relative width ``h`` of the activation band: an obstacle task switches off only beyond
        ``(1 + h)`` times its safe distance, a goal task off only within ``(1 - h)`` times the
        tolerance (0: the paper's switching).
    escape:
        Tangential escape of a robot whose goal lies (almost) straight behind an obstacle.
    """

    hysteresis: float = 0.0
    escape: bool = False

    @property
    def paper(self) -> bool:
        """Whether these are the paper's options (no hysteresis, no escape)."""
        return self.hysteresis == 0.0 and not self.escape


def read_flag(reader: Reader, path: KeyPath, value: object) -> bool:
    """A YAML boolean (``true`` / ``false``; numbers and strings are refused)."""
    if not isinstance(value, bool):
        raise reader.fail(path, f"got {value!r}", "true or false")
    return value


def read_nsb(reader: Reader, raw: object) -> NSBOptions:
    """The ``nsb`` section (``None``: all defaults)."""
    path: KeyPath = ("nsb",)
    m = reader.mapping(path, {} if raw is None else raw, keys=_NSB_KEYS)
    h = float(
        reader.number(
            (*path, "hysteresis"),
            m.get("hysteresis", 0.0),
            at_least=0,
            below=1,
            expected="a number in [0, 1) (relative width of the activation band)",
        )
    )
    escape = read_flag(reader, (*path, "escape"), m.get("escape", False))
    return NSBOptions(hysteresis=h, escape=escape)


def format_point(x: Iterable[float]) -> str:
    """``(x, y, ...)`` with 6 significant digits, for messages.

    >>> format_point([1.0, 2.5])
    '(1, 2.5)'
    """
    return "(" + ", ".join(f"{v:.6g}" for v in x) + ")"


def check_coincident(reader: Reader, p: NDArray[np.float64], *, explicit: bool, seed: int) -> None:
    """Refuse two robots starting at the same point (eq. (8) has no direction there).

    ``explicit``: the positions are ``robots.init.positions`` (blamed on the second of the
    two), else drawn in ``robots.init.box`` with ``seed``.
    """
    if len(p) < 2:
        return
    order = np.lexsort(p.T[::-1])
    same = np.flatnonzero(np.all(p[order[1:]] == p[order[:-1]], axis=1))
    if not same.size:
        return
    i, j = sorted((int(order[same[0]]), int(order[same[0] + 1])))
    if explicit:
        where: KeyPath = ("robots", "init", "positions", j)
        hint = "move one of them"
    else:
        where = ("robots", "init", "box")
        hint = f"drawn in the box with seed {seed}; change the seed or the box"
    raise reader.fail(
        where,
        f"robots {i} and {j} both start at {format_point(p[i])} ({hint})",
        "distinct start positions (eq. (8) has no direction between coincident robots)",
    )


def stability(
    reader: Reader,
    k_vo: float,
    k_vg: float,
    dt: float,
    adaptive: bool,
    *,
    obstacles: bool,
    goal: bool,
) -> None:
    """Refuse gains that make one Euler step overshoot, for the tasks that exist.

    With ``time.adaptive`` the sub-steps are short enough for the gains (``docs/nsb.rst``).
    """
    if adaptive:
        return
    if obstacles and k_vo * dt <= -2.0:
        raise reader.fail(
            ("gains", "k_vo"),
            f"k_vo * dt = {k_vo * dt:g}: the obstacle task overshoots and diverges",
            "k_vo * dt > -2 (> -1 for no overshoot); use a smaller dt or |k_vo|",
        )
    if goal and k_vg * dt >= 2.0:
        raise reader.fail(
            ("gains", "k_vg"),
            f"k_vg * dt = {k_vg * dt:g}: the goal task overshoots and diverges",
            "k_vg * dt < 2 (< 1 for no overshoot); use a smaller dt or k_vg",
        )


#: Keys a run-time error may blame (:meth:`~fuzzynsb.swarm.scenario.Scenario.where`).
_BLAMED = (
    ("rules",),
    ("time", "dt"),
    ("time", "max_travel"),
    ("time", "max_substeps"),
    ("time", "adaptive"),
    ("gains", "k_vo"),
    ("gains", "k_vg"),
)


def key_locations(reader: Reader) -> dict[str, str]:
    """``key -> "file, line n"``, ``"from --set"`` or ``"default"`` for the blamed keys."""
    out = {}
    for path in _BLAMED:
        key = ".".join(str(k) for k in path)
        if reader.is_overridden(path):
            out[key] = "from --set"
            continue
        line = reader.lines.get(path)
        name = "" if reader.source is None else f"{reader.source}, "
        out[key] = f"{name}line {line}" if line is not None else "default"
    return out
