"""Search (b) of the falsification engine: simulations to convergence from adversarial starts.

Eq. (8) is integrated with :func:`fuzzynsb.swarm.dynamics.aggregate` from adversarial starts
(:func:`start_configurations`: a box, a line, a ring, a sphere shell, a tight cluster, two
far clusters) and then random ones, until the largest speed falls below the tolerance; each
run is an :class:`~fuzzynsb.theory.results.Observation` with the three readings of its final
state. The budget (:class:`~fuzzynsb.theory.results.SearchBudget`) is counts
(:class:`~fuzzynsb.theory.results.Counts`: runs, steps per run, pieces of a continued run), so
the same call gives the same runs on any machine; an optional wall-clock cap can end it sooner,
and the result then says so.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import SimulationError
from fuzzynsb.io.validate import dimension, robot_count
from fuzzynsb.swarm.dynamics import aggregate
from fuzzynsb.theory.paper import READINGS, DesignLike, readings, vdot
from fuzzynsb.theory.results import Observation, SearchBudget, SimulationSearch, StopReason

__all__ = ["simulate_starts", "simulation_dt", "start_configurations"]

#: The default budget of :func:`simulate_starts`: the default counts, seed 0, no time cap.
_BUDGET = SearchBudget()


def _lipschitz_scale(design: DesignLike) -> float:
    """Largest |slope| of F and largest |F|/(d/2): a stiffness scale per neighbour."""
    u = np.asarray(design.peaks, dtype=np.float64)
    a = np.asarray(design.centers, dtype=np.float64)
    slopes = np.abs(np.diff(a) / np.diff(u)) if u.size > 1 else np.zeros(1)
    fmax = float(np.max(np.abs(a)))
    d = float(design.distance)
    return max(float(np.max(slopes)), fmax / (0.5 * d), 1e-12)


def simulation_dt(design: DesignLike, robots: int) -> float:
    """An explicit-Euler step for eq. (8): :math:`\\Delta t = 1.5/((N-1) L)`, at most 0.1 d.

    ``L`` is the larger of the steepest segment slope of ``F`` and :math:`\\max|F| / (d/2)`;
    the Jacobian of eq. (8) has spectral radius of order :math:`(N-1) L` near equilibrium, and
    the local slopes seen at equilibrium are in practice well below ``L`` (tested stable for the
    example designs up to N = 100; a run that does not settle is reported as not converged).
    """
    lip = _lipschitz_scale(design)
    return float(min(0.1 * float(design.distance), 1.5 / (max(robots - 1, 1) * lip)))


def start_configurations(
    robots: int, dim: int, distance: float, rng: np.random.Generator
) -> Iterator[tuple[str, NDArray[np.float64]]]:
    """Yield ``(label, positions)`` starts: adversarial shapes first, then random ones forever.

    Adversarial shapes: ``line`` (collinear, an invariant subspace of eq. (8)), ``ring``
    (n >= 2), ``shell`` (n = 3), ``cluster`` (all robots within ``0.05 d``: repulsion
    dominates), ``two-clusters``; then ``box`` and ``gauss`` random starts.
    """
    n, d = robots, float(distance)
    side = 1.5 * d * max(1.0, n ** (1.0 / dim))

    def pad(x: NDArray[np.float64]) -> NDArray[np.float64]:
        out = np.zeros((n, dim))
        out[:, : x.shape[1]] = x
        return out

    yield "box", rng.uniform(0.0, side, size=(n, dim))
    yield "line", pad((1.2 * d * np.arange(n, dtype=np.float64))[:, None])
    if dim >= 2:
        r = max(1.2 * d * n / (2 * math.pi), d)
        th = 2 * math.pi * np.arange(n) / n
        yield "ring", pad(np.stack([r * np.cos(th), r * np.sin(th)], axis=1))
    if dim == 3:
        k = np.arange(n) + 0.5
        phi = np.arccos(1 - 2 * k / n)
        t3 = math.pi * (1 + 5**0.5) * k
        r = max(d * math.sqrt(n / (4 * math.pi)) * 1.2, d)
        yield (
            "shell",
            r * np.stack([np.cos(t3) * np.sin(phi), np.sin(t3) * np.sin(phi), np.cos(phi)], axis=1),
        )
    yield "cluster", rng.uniform(-0.05 * d, 0.05 * d, size=(n, dim))
    half = n // 2
    two = rng.normal(0.0, 0.3 * d, size=(n, dim))
    two[half:, 0] += 4.0 * side
    yield "two-clusters", two
    while True:
        yield "box", rng.uniform(0.0, side * rng.uniform(0.3, 3.0), size=(n, dim))
        yield "gauss", rng.normal(0.0, side * rng.uniform(0.1, 1.0), size=(n, dim))


def simulate_starts(
    design: DesignLike,
    robots: int,
    dim: int = 2,
    *,
    budget: SearchBudget = _BUDGET,
    extra_starts: tuple[tuple[str, NDArray[np.float64]], ...] = (),
    tol: float = 1e-6,
    max_runs: int | None = None,
    patience: int = 25,
) -> SimulationSearch:
    """Search (b): simulate eq. (8) from adversarial then random starts within ``budget``.

    Parameters
    ----------
    design, robots, dim:
        The problem.
    budget:
        ``budget.counts.runs`` runs of ``budget.counts.steps`` Euler steps each, an unsettled
        adversarial start continued up to ``budget.counts.continued`` pieces; the seed of the
        random starts; and an optional wall-clock cap, checked before each run.
    extra_starts:
        More ``(label, positions)`` starts tried right after the adversarial shapes.
    tol:
        Convergence tolerance passed to :func:`fuzzynsb.swarm.dynamics.aggregate` (relative to
        ``d``).
    max_runs:
        Stop after this many runs (default: ``budget.counts.runs``).
    patience:
        After the adversarial starts, stop once this many consecutive converged random runs
        have not raised any reading's maximum (relative 1e-9): more runs only repeat the same
        equilibria.

    Notes
    -----
    The adversarial starts always run (the run count caps the random ones after them). One
    that has not converged within its steps is continued later from where it stopped (the
    Euler state is the positions, so the pieces form one trajectory); its
    :class:`Observation` keeps the original start and the total number of steps, which is
    what a replay needs. Nothing here reads the clock unless ``budget.seconds`` is set.

    Returns
    -------
    SimulationSearch
        The observations, and whether the counts or the time cap ended the search.
    """
    robot_count(robots)
    dimension(dim)
    counts = budget.counts
    max_runs = counts.runs if max_runs is None else min(max_runs, counts.runs)
    capped = budget.seconds is not None
    deadline = budget.deadline(time.perf_counter()) if capped else math.inf
    rng = np.random.default_rng([budget.seed, robots, dim, 2])
    d = float(design.distance)
    force = design.force
    dt = simulation_dt(design, robots)
    starts = start_configurations(robots, dim, d, rng)
    adversarial = [next(starts) for _ in range(5 if dim < 3 else 6)]
    if dim == 1:
        adversarial = adversarial[:4]
    fixed: list[tuple[str, NDArray[np.float64]]] = adversarial[:3] + list(extra_starts)
    fixed += adversarial[3:]
    # queue entries: (label, start, current positions, steps so far, slot in `out` or -1)
    queue: list[tuple[str, NDArray[np.float64], NDArray[np.float64], int, int]] = [
        (label, x, x, 0, -1) for label, x in fixed
    ]
    out: list[Observation] = []
    n_fixed = len(queue)
    best: dict[str, float] = {name: -math.inf for name in READINGS}
    stale = 0
    longest = counts.steps * counts.continued
    failed = 0
    stopped: StopReason = "counts"
    while queue or (len(out) < max_runs and stale < patience):
        if capped and time.perf_counter() >= deadline:
            stopped = "time-limit"
            break
        if queue:
            label, x0, cur, done, slot = queue.pop(0)
        else:
            label, x0 = next(starts)
            cur, done, slot = x0, 0, -1
        try:
            run = aggregate(cur, force, d, dt=dt, max_steps=counts.steps, tol=tol)
        except SimulationError:  # a run that blew up is not an observation
            failed += 1
            if failed >= counts.runs:
                break  # nothing else would end a stream of failing runs
            continue
        final = np.asarray(run.positions, dtype=np.float64)
        obs = Observation(
            start=label,
            positions=np.array(x0, dtype=np.float64),
            final_positions=final,
            dt=dt,
            steps=done + int(run.steps),
            converged=bool(run.converged),
            max_speed=float(run.max_speed),
            status=str(run.status),
            final=readings(final),
            vdot0=vdot(np.asarray(x0, dtype=np.float64), force, d),
        )
        if slot >= 0:
            out[slot] = obs  # the same trajectory, continued (Euler state = positions)
        else:
            slot = len(out)
            out.append(obs)
        if not run.converged and slot < n_fixed and done + run.steps < longest:
            # an adversarial start that has not settled yet: continue it later rather than
            # drop it (a long run is one trajectory; the replay uses the total step count)
            queue.append((label, x0, final, done + int(run.steps), slot))
        if run.converged:
            improved = False
            for name, value in obs.final.items():
                if value > best[name] * (1 + 1e-9) + 1e-12:
                    best[name] = value
                    improved = True
            stale = 0 if improved else stale + 1
    return SimulationSearch(tuple(out), stopped)
