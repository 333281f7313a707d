"""Falsification engine for the paper's radius :math:`\\sigma` (:mod:`fuzzynsb.theory.paper`).

Within a count budget (:class:`~fuzzynsb.theory.results.Counts`: the same answer on any
machine) and from a seed, two searches look for counterexamples:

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
from fuzzynsb.theory.counts import default_counts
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


def falsify_paper(
    design: DesignLike,
    robots: int,
    dim: int = 2,
    *,
    budget: SearchBudget | None = None,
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
        What both searches may spend: counts of evaluations (a), runs and steps (b), so that
        the result does not depend on the machine's speed or load; the random seed; and an
        optional wall-clock cap over both (default: the counts of
        :func:`~fuzzynsb.theory.counts.default_counts` for ``robots``, seed 0, no cap). The
        start shapes are tried in a fixed order, so larger counts only add configurations and
        runs.
    vdot_share:
        Fraction of the optional wall-clock cap for the Lyapunov search (a); (b) has the
        rest.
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
    if budget is None:
        budget = SearchBudget(default_counts(robots))
    t0 = time.perf_counter()
    sigma = paper_bound(design, robots).sigma
    cap = budget.seconds
    vs = search_vdot(
        design,
        robots,
        dim,
        budget=replace(budget, seconds=None if cap is None else vdot_share * cap),
    )
    extra: tuple[tuple[str, NDArray[np.float64]], ...] = ()
    if vs.counterexample is not None:
        extra = (("vdot-counterexample", np.asarray(vs.counterexample.positions)),)
    if cap is not None:  # what (a) left, and at least 5% of the cap
        cap = max(cap - (time.perf_counter() - t0), 0.05 * cap)
    sims = simulate_starts(
        design,
        robots,
        dim,
        budget=replace(budget, seconds=cap),
        extra_starts=extra,
        max_runs=max_runs,
    )
    obs = sims.observations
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
        status=status,
        readings=verdicts,
        vdot_search=vs,
        observations=obs,
        observed=observed,
        elapsed=time.perf_counter() - t0,
        counts=budget.counts,
        time_limit=budget.seconds,
        stopped="time-limit" if "time-limit" in (vs.stopped, sims.stopped) else "counts",
    )
