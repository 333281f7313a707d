"""Search (a) of the falsification engine: :math:`\\dot V \\ge 0` outside the paper's radius.

Random configurations of several shapes (:func:`fuzzynsb.theory.simulation.start_configurations`)
are scored by :math:`\\dot V` (:func:`fuzzynsb.theory.paper.vdot`), then the best are improved
by local optimisation (L-BFGS-B, scipy) with the constraint
:math:`\\sum\\lVert e_i\\rVert^2 \\ge \\kappa\\sigma^2` built in by rescaling. The budget
(:class:`~fuzzynsb.theory.results.SearchBudget`) is a number of evaluations
(:class:`~fuzzynsb.theory.results.Counts`), so the search gives the same answer on any machine;
an optional wall-clock cap can end it sooner, and the result then says so.
"""

from __future__ import annotations

import math
import time

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.io.validate import dimension, robot_count
from fuzzynsb.theory.paper import DesignLike, offsets, paper_bound, readings, sum_sq, vdot
from fuzzynsb.theory.results import (
    Counterexample,
    SearchBudget,
    StopReason,
    VdotSearch,
    positions_tuple,
)
from fuzzynsb.theory.simulation import simulation_dt, start_configurations

__all__ = ["search_vdot"]

#: The default budget of :func:`search_vdot`: the default counts, seed 0, no time cap.
_BUDGET = SearchBudget()


def _scaled(x: NDArray[np.float64], floor: float) -> NDArray[np.float64]:
    """Centre ``x`` and scale it up (never down) until ``sum_sq >= floor``."""
    e = offsets(x)
    ss = float(np.sum(e * e))
    if ss <= 0:
        e = e + np.eye(e.shape[0], e.shape[1]) * 1e-9
        ss = float(np.sum(e * e))
    if ss < floor:
        e = e * math.sqrt(floor / ss)
    return e


def search_vdot(
    design: DesignLike,
    robots: int,
    dim: int = 2,
    *,
    budget: SearchBudget = _BUDGET,
    kappa: float = 1.01,
    vdot_margin: float = 0.0,
) -> VdotSearch:
    """Search (a): find :math:`\\sum\\lVert e\\rVert^2 > \\sigma^2` with :math:`\\dot V \\ge 0`.

    .. math::

        \\max_{p}\\ \\dot V(p) = -\\sum_{i<j} F(s_{ij}-d)\\,s_{ij}
        \\quad\\text{s.t.}\\quad \\sum_i \\lVert e_i\\rVert^2 \\ge \\kappa\\,\\sigma^2 .

    Parameters
    ----------
    design:
        The design.
    robots, dim:
        ``N >= 2`` and ``n``.
    budget:
        ``budget.counts.evaluations`` evaluations of :math:`\\dot V` (30% on random
        configurations, at least 20 or all of them, the rest on local optimisation from the
        best of them), the seed, and an optional wall-clock cap ``budget.seconds``.
    kappa:
        Safety factor > 1 on the constraint, so a counterexample is strict.
    vdot_margin:
        A configuration counts only when :math:`\\dot V \\ge` this (default 0).
    Returns
    -------
    VdotSearch
    """
    robot_count(robots)
    dimension(dim)
    from scipy.optimize import minimize

    t0 = time.perf_counter()
    max_evaluations = budget.counts.evaluations
    deadline = budget.deadline(t0)
    stopped: StopReason = "counts"
    rng = np.random.default_rng([budget.seed, robots, dim, 1])
    bound = paper_bound(design, robots)
    sigma = bound.sigma
    d = float(design.distance)
    force = design.force
    floor = kappa * sigma * sigma
    if not math.isfinite(floor):
        return VdotSearch("not-falsified", None, -math.inf, 0, time.perf_counter() - t0)
    evals = 0
    best_v = -math.inf
    best_p: NDArray[np.float64] | None = None
    best_label = ""
    pool: list[tuple[float, str, NDArray[np.float64]]] = []

    def score(x: NDArray[np.float64]) -> float:
        nonlocal evals
        evals += 1
        return vdot(_scaled(x, floor), force, d)

    def consider(v: float, label: str, x: NDArray[np.float64]) -> None:
        nonlocal best_v, best_p, best_label
        if v > best_v:
            best_v, best_p, best_label = v, _scaled(x, floor), label

    def out_of_time() -> bool:
        nonlocal stopped
        if budget.seconds is not None and time.perf_counter() >= deadline:
            stopped = "time-limit"
        return stopped == "time-limit"

    # random phase: 30% of the evaluations, at least 20 configurations (all of them when the
    # budget is smaller: a large swarm's default)
    gen = start_configurations(robots, dim, d, rng)
    scales = [0.02, 0.1, 0.3, 1.0, 3.0]
    while evals < max(0.3 * max_evaluations, min(20, max_evaluations)) and not out_of_time():
        label, x = next(gen)
        x = x * scales[evals % len(scales)]
        v = score(x)
        pool.append((v, label, x))
        consider(v, label, x)
        if evals > 2000 or (evals >= 50 and best_v > vdot_margin):
            break
    pool.sort(key=lambda t: -t[0])
    # local phase, only when random search found nothing
    for _v0, label, x0 in pool[:20] if not best_v > vdot_margin else []:
        # the first finite-difference gradient alone costs x0.size + 1 evaluations
        if evals >= max_evaluations or x0.size + 1 > max_evaluations - evals or out_of_time():
            break
        shape = x0.shape

        def fun(z: NDArray[np.float64], shape: tuple[int, ...] = shape) -> float:
            return -score(z.reshape(shape))

        res = minimize(
            fun,
            x0.ravel(),
            method="L-BFGS-B",
            options={"maxiter": 60, "maxfun": max(min(4000, max_evaluations - evals), 1)},
        )
        z = np.asarray(res.x, dtype=np.float64).reshape(shape)
        consider(-float(res.fun), label + "+lbfgs", z)
        if best_v > vdot_margin:
            break
    elapsed = time.perf_counter() - t0
    if best_p is None or not best_v >= vdot_margin:
        return VdotSearch("not-falsified", None, best_v, evals, elapsed, stopped)
    p = best_p
    v = vdot(p, force, d)
    ss = sum_sq(p)
    if not (v >= vdot_margin and ss > sigma * sigma):
        return VdotSearch("not-falsified", None, v, evals, elapsed, stopped)
    cx = Counterexample(
        kind="vdot",
        reading="sum_sq",
        robots=robots,
        dim=dim,
        sigma=sigma,
        value=ss,
        limit=sigma * sigma,
        vdot=v,
        start=best_label,
        positions=positions_tuple(p),
        final_positions=None,
        dt=simulation_dt(design, robots),
        steps=0,
        converged=False,
        max_speed=math.nan,
        final=readings(p),
    )
    return VdotSearch("falsified", cx, v, evals, elapsed, stopped)
