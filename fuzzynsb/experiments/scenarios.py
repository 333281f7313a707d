"""In-memory scenarios of the experiments: :func:`make_scenario`, without a ``scenario.yaml``.

The scenario is checked as :func:`fuzzynsb.swarm.scenario.load_scenario` checks a file, for the
fields that matter here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from fuzzynsb.errors import ScenarioError
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.swarm.scenario import Gains, Goal, Obstacle, Robots, Scenario, TimeGrid
from fuzzynsb.swarm.simulate import obstacle_clearance

__all__ = ["make_scenario"]


def make_scenario(
    design: Design,
    *,
    robots: int,
    seed: int,
    box: tuple[Sequence[float], Sequence[float]],
    dt: float,
    steps: int,
    tol: float = 0.0,
    save_every: int | None = None,
    obstacles: Sequence[tuple[Sequence[float], float]] = (),
    goal: tuple[Sequence[float], float] | None = None,
    k_vo: float = -1.0,
    k_vg: float = 0.02,
) -> Scenario:
    """Build a 2-D (or n-D) :class:`~fuzzynsb.swarm.scenario.Scenario` in memory.

    The same checks as a ``scenario.yaml`` that matter here are applied: at least one robot,
    ``dt > 0``, ``k_vo < 0 <= k_vg`` and both gains stable for ``dt``, and no robot starting
    inside an obstacle's safe distance.

    Raises
    ------
    ScenarioError
        On any of the problems above.

    Examples
    --------
    >>> from fuzzynsb.experiments.data import paper_design
    >>> sc = make_scenario(paper_design(), robots=3, seed=1, box=([0, 0], [50, 50]),
    ...                    dt=0.05, steps=10)
    >>> sc.initial_positions().shape
    (3, 2)
    """
    lo = tuple(float(x) for x in box[0])
    hi = tuple(float(x) for x in box[1])
    dim = len(lo)
    if robots < 1:
        raise ScenarioError(f"got {robots} robots", key="robots.count", expected="at least 1")
    if not (dt > 0 and math.isfinite(dt)):
        raise ScenarioError(f"got dt = {dt!r}", key="time.dt", expected="a number > 0")
    if not (k_vo < 0 and k_vo * dt > -2):
        raise ScenarioError(
            f"got k_vo = {k_vo!r}", key="gains.k_vo", expected="k_vo < 0 with k_vo * dt > -2"
        )
    if not (k_vg >= 0 and k_vg * dt < 2):
        raise ScenarioError(
            f"got k_vg = {k_vg!r}", key="gains.k_vg", expected="k_vg >= 0 with k_vg * dt < 2"
        )
    obs = tuple(
        Obstacle(at=tuple(float(x) for x in c), safe_distance=float(r)) for c, r in obstacles
    )
    gl = (
        None
        if goal is None
        else Goal(at=tuple(float(x) for x in goal[0]), tolerance=float(goal[1]))
    )
    every = max(1, steps // 200) if save_every is None else save_every
    grid = TimeGrid(dt=dt, steps=steps, save_every=every, tol=tol, max_travel=design.distance)
    rob = Robots(count=robots, dim=dim, seed=seed, box=(lo, hi))
    data: dict[str, Any] = {
        "rules": "<in-memory design>",
        "robots": {"count": robots, "dim": dim, "seed": seed, "init": {"box": [lo, hi]}},
        "obstacles": [{"at": list(o.at), "safe_distance": o.safe_distance} for o in obs],
        "goal": None if gl is None else {"at": list(gl.at), "tolerance": gl.tolerance},
        "gains": {"k_vo": k_vo, "k_vg": k_vg},
        "time": {"dt": dt, "steps": steps, "save_every": every, "tol": tol},
    }
    sc = Scenario(
        path=None,
        rules=design.spec.source or Path("<in-memory design>"),
        design=design,
        robots=rob,
        obstacles=obs,
        goal=gl,
        gains=Gains(k_vo=k_vo, k_vg=k_vg),
        time=grid,
        data=data,
    )
    if (
        obs
        and obstacle_clearance(sc.initial_positions(), sc.obstacle_centers, sc.safe_distances) < 0
    ):
        raise ScenarioError(
            "a robot starts inside an obstacle's safe distance",
            key="robots.init.box",
            expected="every robot outside every obstacle's safe distance at the start",
        )
    return sc
