r"""The data behind Figures 5–7 (the drawings are in :mod:`fuzzynsb.plotting.paper`).

* Fig. 5: aggregation without obstacles (paths; radii against time with :math:`\sigma` and
  :math:`R^*`).
* Fig. 6: NSB multitasking, a swarm reaching a goal through the obstacle field of
  ``examples/obstacles.yaml``, for two swarm sizes.
* Fig. 7: the effect of :math:`k_{vo}` and :math:`k_{vg}`: centroid paths, the time until every
  robot is within the goal tolerance, and the smallest obstacle clearance of the run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fuzzynsb.experiments.data import FIELD_GOAL, FIELD_OBSTACLES, FIELD_START_BOX
from fuzzynsb.experiments.options import ReproduceOptions
from fuzzynsb.experiments.scenarios import make_scenario
from fuzzynsb.experiments.table1 import certify_row
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.swarm.scenario import Scenario
from fuzzynsb.swarm.simulate import SimulationResult, simulate
from fuzzynsb.theory.paper import paper_bound

__all__ = [
    "Fig5Data",
    "Fig6Data",
    "Fig7Data",
    "GainRun",
    "figures_dict",
    "run_fig5",
    "run_fig6",
    "run_fig7",
    "time_to_goal",
]


@dataclass(frozen=True)
class Fig5Data:
    """Fig. 5: one aggregation run and the two radii to compare it with."""

    result: SimulationResult = field(repr=False)
    sigma: float
    certified: float | None


@dataclass(frozen=True)
class Fig6Data:
    """Fig. 6: one NSB run per swarm size."""

    results: tuple[SimulationResult, ...] = field(repr=False)


@dataclass(frozen=True)
class GainRun:
    """One Fig. 7 run.

    Attributes
    ----------
    k_vo, k_vg:
        The gains.
    result:
        The simulation.
    time_to_goal:
        First saved time at which every robot is within the goal tolerance (``None``: never
        within the run).
    min_clearance:
        Smallest obstacle clearance over the run (negative: some robot inside a safe circle).
    reached:
        Fraction of robots within the goal tolerance at the end.
    """

    k_vo: float
    k_vg: float
    result: SimulationResult = field(repr=False)
    time_to_goal: float | None
    min_clearance: float
    reached: float


@dataclass(frozen=True)
class Fig7Data:
    """Fig. 7: the gain grid, ``k_vo`` outer."""

    runs: tuple[GainRun, ...]
    k_vo: tuple[float, ...]
    k_vg: tuple[float, ...]

    def run(self, k_vo: float, k_vg: float) -> GainRun:
        """The run with these gains."""
        for r in self.runs:
            if r.k_vo == k_vo and r.k_vg == k_vg:
                return r
        raise KeyError((k_vo, k_vg))


def time_to_goal(result: SimulationResult) -> float | None:
    """First saved time at which every robot is within the goal tolerance (``None``: never).

    >>> from fuzzynsb.experiments.data import paper_design
    >>> sc = make_scenario(paper_design(), robots=2, seed=1, box=([0, 0], [5, 5]), dt=0.05,
    ...                    steps=10, goal=([1.0, 1.0], 100.0))
    >>> time_to_goal(simulate(sc))
    0.0
    """
    goal = result.scenario.goal
    if goal is None:
        return None
    dist = np.linalg.norm(result.frames - np.asarray(goal.at, dtype=np.float64), axis=2)
    inside = np.flatnonzero(np.all(dist <= goal.tolerance, axis=1))
    return float(result.frame_times[inside[0]]) if inside.size else None


def run_fig5(
    design: Design, options: ReproduceOptions, *, progress: Callable[[int], None] | None = None
) -> Fig5Data:
    """Aggregation without obstacles (Fig. 5), on Table 1's field at the design's distance."""
    side = options.box_factor * design.distance
    sc = make_scenario(
        design,
        robots=options.fig5_robots,
        seed=1,
        box=((0.0, 0.0), (side, side)),
        dt=options.dt,
        steps=options.fig5_steps,
        tol=options.tol,
    )
    result = simulate(sc)
    if progress is not None:
        progress(1)
    cert = certify_row(design, options.fig5_robots).bound
    return Fig5Data(
        result=result, sigma=paper_bound(design, options.fig5_robots).sigma, certified=cert
    )


def _field_scenario(
    design: Design, *, robots: int, steps: int, options: ReproduceOptions, k_vo: float, k_vg: float
) -> Scenario:
    return make_scenario(
        design,
        robots=robots,
        seed=1,
        box=FIELD_START_BOX,
        dt=options.dt,
        steps=steps,
        tol=0.0,
        save_every=options.save_every,
        obstacles=FIELD_OBSTACLES,
        goal=FIELD_GOAL,
        k_vo=k_vo,
        k_vg=k_vg,
    )


def run_fig6(
    design: Design, options: ReproduceOptions, *, progress: Callable[[int], None] | None = None
) -> Fig6Data:
    """NSB runs to the goal through the obstacle field, one per swarm size (Fig. 6)."""
    results = []
    for n in options.fig6_robots:
        sc = _field_scenario(
            design, robots=n, steps=options.fig6_steps, options=options, k_vo=-1.0, k_vg=0.02
        )
        results.append(simulate(sc))
        if progress is not None:
            progress(1)
    return Fig6Data(results=tuple(results))


def run_fig7(
    design: Design, options: ReproduceOptions, *, progress: Callable[[int], None] | None = None
) -> Fig7Data:
    """NSB runs over the ``k_vo`` x ``k_vg`` grid (Fig. 7)."""
    runs = []
    for k_vo in options.k_vo:
        for k_vg in options.k_vg:
            sc = _field_scenario(
                design,
                robots=options.fig7_robots,
                steps=options.fig7_steps,
                options=options,
                k_vo=k_vo,
                k_vg=k_vg,
            )
            res = simulate(sc)
            final = res.final_positions
            goal = np.asarray(FIELD_GOAL[0])
            reached = float(np.mean(np.linalg.norm(final - goal, axis=1) <= FIELD_GOAL[1]))
            runs.append(
                GainRun(
                    k_vo=k_vo,
                    k_vg=k_vg,
                    result=res,
                    time_to_goal=time_to_goal(res),
                    min_clearance=float(res.min_clearance.min()),
                    reached=reached,
                )
            )
            if progress is not None:
                progress(1)
    return Fig7Data(runs=tuple(runs), k_vo=tuple(options.k_vo), k_vg=tuple(options.k_vg))


def _fin(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else float(x)


def figures_dict(fig5: Fig5Data, fig6: Fig6Data, fig7: Fig7Data) -> dict[str, Any]:
    """The numbers behind Figs. 5–7 (``figures.json``)."""
    return {
        "fig5": {
            **{k: v for k, v in fig5.result.metrics().items() if k != "final_centroid"},
            "sigma_paper": fig5.sigma,
            "R_star": fig5.certified,
        },
        "fig6": [
            {k: v for k, v in r.metrics().items() if k != "final_centroid"} for r in fig6.results
        ],
        "fig7": [
            {
                "k_vo": r.k_vo,
                "k_vg": r.k_vg,
                "time_to_goal": r.time_to_goal,
                "min_clearance": _fin(r.min_clearance),
                "reached_goal": r.reached,
                "steps": r.result.steps,
                "obstacle_switches": r.result.obstacle_switches,
            }
            for r in fig7.runs
        ],
    }
