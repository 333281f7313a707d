"""Falsification engine for the paper's radius :math:`\\sigma` (:mod:`fuzzynsb.theory.paper`).

Within a budget (wall-clock seconds, or :class:`~fuzzynsb.theory.results.Counts`) and from a
seed, two searches look for counterexamples:

(a) **Lyapunov search** (:func:`fuzzynsb.theory.lyapunov.search_vdot`) -- configurations with
    :math:`\\sum_i\\lVert e_i\\rVert^2 > \\sigma^2` and :math:`\\dot V \\ge 0`, contradicting
    the paper's key step ":math:`\\dot V < 0` whenever
    :math:`\\sum_i\\lVert e_i\\rVert^2 > \\sigma^2`";

(b) **Simulation search** (:func:`fuzzynsb.theory.simulation.simulate_starts`) -- eq. (8)
    integrated from adversarial and random starts (and the configuration of (a)) until the
    largest speed falls below the tolerance; each converged final state is compared with
    :math:`\\sigma` under the three readings.

A result is ``"falsified"`` (with the counterexample's numbers) or ``"not-falsified"`` (nothing
found in the budget) -- never "proved".
:func:`~fuzzynsb.theory.results.counterexample_scenario` turns a counterexample into a
scenario dict that ``fuzzynsb simulate`` replays.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.io.validate import dimension, robot_count
from fuzzynsb.theory.lyapunov import search_vdot
from fuzzynsb.theory.paper import READINGS, DesignLike, Reading, paper_bound, reading_limit
from fuzzynsb.theory.results import (
    Counterexample,
    FalsificationResult,
    FalsifyStatus,
    ReadingVerdict,
    SearchBudget,
    positions_tuple,
)
from fuzzynsb.theory.simulation import simulate_starts

__all__ = ["falsify_paper"]

_BUDGET = SearchBudget(30.0)


def falsify_paper(
    design: DesignLike,
    robots: int,
    dim: int = 2,
    *,
    budget: SearchBudget = _BUDGET,
    vdot_share: float = 0.25,
    max_runs: int | None = None,
) -> FalsificationResult:
    """Look for counterexamples to the paper's :math:`\\sigma` under all three readings.

    Parameters
    ----------
    design:
        The design.
    robots, dim:
        ``N >= 2`` and ``n`` in 1..3.
    budget:
        What both searches together may spend (seconds, or counts of evaluations, runs and
        steps, so that the result does not depend on the machine's speed or load), and the
        random seed. The start shapes are tried in a fixed order, so a larger budget only
        adds runs.
    vdot_share:
        Fraction of the budget for the Lyapunov search (a).
    max_runs:
        Cap on the number of simulations (b).

    Returns
    -------
    FalsificationResult
        ``sum_sq`` is falsified by (a) or (b); ``max_radius`` and ``diameter`` by (b) only
        (converged final states).
    """
    robot_count(robots)
    dimension(dim)
    t0 = time.perf_counter()
    sigma = paper_bound(design, robots).sigma
    seconds = budget.seconds
    vs = search_vdot(design, robots, dim, budget=replace(budget, seconds=vdot_share * seconds))
    extra: tuple[tuple[str, NDArray[np.float64]], ...] = ()
    if vs.counterexample is not None:
        extra = (("vdot-counterexample", np.asarray(vs.counterexample.positions)),)
    remaining = max(seconds - (time.perf_counter() - t0), 0.05 * seconds)
    obs = simulate_starts(
        design,
        robots,
        dim,
        budget=replace(budget, seconds=remaining),
        extra_starts=extra,
        max_runs=max_runs,
    )
    converged = [o for o in obs if o.converged]
    observed = {
        name: (max(o.final[name] for o in converged) if converged else math.nan)
        for name in READINGS
    }
    verdicts: dict[Reading, ReadingVerdict] = {}
    for name in READINGS:
        limit = reading_limit(name, sigma)
        best: Counterexample | None = None
        for o in converged:
            value = o.final[name]
            if value > limit and (best is None or value / limit > best.ratio):
                best = Counterexample(
                    kind="simulation",
                    reading=name,
                    robots=robots,
                    dim=dim,
                    sigma=sigma,
                    value=value,
                    limit=limit,
                    vdot=o.vdot0,
                    start=o.start,
                    positions=positions_tuple(o.positions),
                    final_positions=positions_tuple(o.final_positions),
                    dt=o.dt,
                    steps=o.steps,
                    converged=o.converged,
                    max_speed=o.max_speed,
                    final=dict(o.final),
                )
        if best is None and name == "sum_sq" and vs.counterexample is not None:
            best = vs.counterexample
        verdicts[name] = ReadingVerdict(
            reading=name,
            status="falsified" if best is not None else "not-falsified",
            counterexample=best,
            worst=observed[name],
            limit=limit,
        )
    found = any(v.status == "falsified" for v in verdicts.values())
    status: FalsifyStatus = "falsified" if found else "not-falsified"
    return FalsificationResult(
        robots=robots,
        dim=dim,
        sigma=sigma,
        seed=budget.seed,
        budget=seconds,
        status=status,
        readings=verdicts,
        vdot_search=vs,
        observations=obs,
        observed=observed,
        elapsed=time.perf_counter() - t0,
        counts=budget.counts,
    )
