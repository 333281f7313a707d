"""Falsification engine for the paper's radius :math:`\\sigma` (:mod:`fuzzynsb.theory.paper`).

Within a wall-clock budget and from a seed, two searches look for counterexamples:

(a) **Lyapunov search** -- configurations with :math:`\\sum_i\\lVert e_i\\rVert^2 > \\sigma^2`
    and :math:`\\dot V \\ge 0`, contradicting the paper's key step "`\\dot V < 0` whenever
    :math:`\\sum_i\\lVert e_i\\rVert^2 > \\sigma^2`". Random configurations of several shapes
    are scored, then the best are improved by local optimisation (L-BFGS-B, scipy) with the
    constraint :math:`\\sum\\lVert e_i\\rVert^2 \\ge \\kappa\\sigma^2` built in by rescaling.

(b) **Simulation search** -- eq. (8) integrated with :func:`fuzzynsb.swarm.dynamics.aggregate` from
    random and adversarial starts (a box, a line, a ring, a tight cluster, two far clusters, a
    sphere shell, the configurations of (a)) until the largest speed falls below the tolerance.
    Each converged final state is compared with :math:`\\sigma` under the three readings.

A result is ``"falsified"`` (with the counterexample's numbers) or ``"not-falsified"`` (nothing
found in the budget) -- never "proved". :func:`counterexample_scenario` turns a counterexample
into a scenario dict that ``fuzzynsb simulate`` replays.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError, SimulationError
from fuzzynsb.theory.paper import (
    READINGS,
    DesignLike,
    diameter,
    max_radius,
    paper_bound,
    sum_sq,
)

__all__ = [
    "Counterexample",
    "FalsificationResult",
    "Observation",
    "ReadingVerdict",
    "VdotSearch",
    "counterexample_scenario",
    "falsify_paper",
    "search_vdot",
    "simulate_starts",
    "simulation_dt",
    "start_configurations",
]

#: Statuses a falsification result can have (never "proved").
STATUSES = ("falsified", "not-falsified")


@dataclass(frozen=True)
class Counterexample:
    """A configuration or a run that contradicts the paper's bound.

    Attributes
    ----------
    kind:
        ``"vdot"`` (a configuration with :math:`\\sum\\lVert e\\rVert^2 > \\sigma^2` and
        :math:`\\dot V \\ge 0`) or ``"simulation"`` (a run whose converged final state violates
        the reading).
    reading:
        ``"sum_sq"``, ``"max_radius"`` or ``"diameter"``.
    robots, dim:
        ``N`` and ``n``.
    sigma:
        The paper's :math:`\\sigma` for this ``N``.
    value, limit:
        The reading's value and its limit (:math:`\\sigma^2` for ``sum_sq``, else :math:`\\sigma`)
        at the configuration (``vdot``) or the final state (``simulation``).
    vdot:
        :math:`\\dot V` at the configuration (``vdot``) or at the start (``simulation``).
    start:
        Label of the start shape (``"ring"``, ``"line"``, ...).
    positions:
        The configuration (``vdot``) or the start positions (``simulation``).
    final_positions:
        Final positions of a simulation, else ``None``.
    dt, steps, converged, max_speed:
        The run's time step, steps taken, convergence flag and final largest speed
        (``vdot``: ``dt`` is the suggested replay step, ``steps`` 0).
    final:
        All three readings at the final state (or at the configuration).
    """

    kind: str
    reading: str
    robots: int
    dim: int
    sigma: float
    value: float
    limit: float
    vdot: float
    start: str
    positions: tuple[tuple[float, ...], ...]
    final_positions: tuple[tuple[float, ...], ...] | None
    dt: float
    steps: int
    converged: bool
    max_speed: float
    final: dict[str, float] = field(default_factory=dict)

    @property
    def ratio(self) -> float:
        """``value / limit`` (> 1 means the reading is violated)."""
        return self.value / self.limit if self.limit > 0 else math.inf

    def to_dict(self, *, include_positions: bool = False) -> dict[str, Any]:
        """JSON-ready summary (positions only on request: they can be long)."""
        out: dict[str, Any] = {
            "kind": self.kind,
            "reading": self.reading,
            "robots": self.robots,
            "dim": self.dim,
            "sigma": self.sigma,
            "value": self.value,
            "limit": self.limit,
            "ratio": self.ratio,
            "vdot": self.vdot,
            "start": self.start,
            "dt": self.dt,
            "steps": self.steps,
            "converged": self.converged,
            "max_speed": self.max_speed,
            "final": dict(self.final),
        }
        if include_positions:
            out["positions"] = [list(p) for p in self.positions]
            if self.final_positions is not None:
                out["final_positions"] = [list(p) for p in self.final_positions]
        return out


@dataclass(frozen=True)
class ReadingVerdict:
    """Verdict on one reading of the paper's bound.

    Attributes
    ----------
    reading:
        ``"sum_sq"``, ``"max_radius"`` or ``"diameter"``.
    status:
        ``"falsified"`` or ``"not-falsified"``.
    counterexample:
        The strongest counterexample found (largest ``value/limit``), if any.
    worst:
        Largest value of the reading over all converged final states (``nan`` if none).
    limit:
        :math:`\\sigma^2` (``sum_sq``) or :math:`\\sigma`.
    """

    reading: str
    status: str
    counterexample: Counterexample | None
    worst: float
    limit: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: ``{status, counterexample, worst, limit}``."""
        return {
            "status": self.status,
            "counterexample": None
            if self.counterexample is None
            else self.counterexample.to_dict(),
            "worst": self.worst,
            "limit": self.limit,
        }


@dataclass(frozen=True)
class VdotSearch:
    """Result of the Lyapunov search (a).

    Attributes
    ----------
    status:
        ``"falsified"`` if a configuration with :math:`\\sum\\lVert e\\rVert^2 > \\sigma^2` and
        :math:`\\dot V \\ge 0` was found, else ``"not-falsified"``.
    counterexample:
        That configuration (the one with the largest :math:`\\dot V`).
    best_vdot:
        Largest :math:`\\dot V` seen subject to the constraint.
    evaluations:
        Number of :math:`\\dot V` evaluations.
    elapsed:
        Seconds used.
    """

    status: str
    counterexample: Counterexample | None
    best_vdot: float
    evaluations: int
    elapsed: float


@dataclass(frozen=True)
class Observation:
    """One simulation from one start.

    Attributes
    ----------
    start:
        Label of the start shape.
    positions, final_positions:
        Start and final positions.
    dt, steps, converged, max_speed, status:
        From :class:`fuzzynsb.swarm.dynamics.AggregationRun` (``status`` ``"error"`` if the run
        raised).
    final:
        ``{"sum_sq", "max_radius", "diameter"}`` at the final state.
    vdot0:
        :math:`\\dot V` at the start.
    """

    start: str
    positions: NDArray[np.float64]
    final_positions: NDArray[np.float64]
    dt: float
    steps: int
    converged: bool
    max_speed: float
    status: str
    final: dict[str, float]
    vdot0: float


@dataclass(frozen=True)
class FalsificationResult:
    """Everything the engine found for one ``N`` and ``n``.

    Attributes
    ----------
    robots, dim, sigma, seed, budget:
        The problem and the search parameters.
    status:
        ``"falsified"`` if any reading is falsified, else ``"not-falsified"``.
    readings:
        ``{"sum_sq": ReadingVerdict, "max_radius": ..., "diameter": ...}``.
    vdot_search:
        The Lyapunov search's result.
    observations:
        Every simulation run (converged or not).
    observed:
        Largest value of each reading over the *converged* runs (``nan`` if none converged).
    elapsed:
        Seconds used.
    """

    robots: int
    dim: int
    sigma: float
    seed: int
    budget: float
    status: str
    readings: dict[str, ReadingVerdict]
    vdot_search: VdotSearch
    observations: tuple[Observation, ...]
    observed: dict[str, float]
    elapsed: float

    @property
    def worst_observation(self) -> Observation | None:
        """The converged run with the largest final max radius."""
        conv = [o for o in self.observations if o.converged]
        return max(conv, key=lambda o: o.final["max_radius"]) if conv else None


# --------------------------------------------------------------------------------------------
# helpers


def _vdot_fast(p: NDArray[np.float64], force: Callable[[Any], Any], d: float) -> float:
    iu, ju = np.triu_indices(p.shape[0], k=1)
    s = np.sqrt(np.sum((p[ju] - p[iu]) ** 2, axis=1))
    return float(-np.sum(np.asarray(force(s - d), dtype=np.float64) * s))


def _readings(p: NDArray[np.float64]) -> dict[str, float]:
    return {"sum_sq": sum_sq(p), "max_radius": max_radius(p), "diameter": diameter(p)}


def _as_tuple(p: NDArray[np.float64]) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(float(x) for x in row) for row in p)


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


# --------------------------------------------------------------------------------------------
# (a) Lyapunov search


def _scaled(x: NDArray[np.float64], floor: float) -> NDArray[np.float64]:
    """Centre ``x`` and scale it up (never down) until ``sum_sq >= floor``."""
    e: NDArray[np.float64] = np.asarray(x - x.mean(axis=0), dtype=np.float64)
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
    budget: float = 5.0,
    seed: int = 0,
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
        Seconds.
    seed:
        Random seed.
    kappa:
        Safety factor > 1 on the constraint, so a counterexample is strict.
    vdot_margin:
        A configuration counts only when :math:`\\dot V \\ge` this (default 0).

    Returns
    -------
    VdotSearch
    """
    _check(robots, dim)
    from scipy.optimize import minimize

    t0 = time.perf_counter()
    rng = np.random.default_rng([seed, robots, dim, 1])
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
        return _vdot_fast(_scaled(x, floor), force, d)

    def consider(v: float, label: str, x: NDArray[np.float64]) -> None:
        nonlocal best_v, best_p, best_label
        if v > best_v:
            best_v, best_p, best_label = v, _scaled(x, floor), label

    # random phase: ~30% of the budget
    gen = start_configurations(robots, dim, d, rng)
    scales = [0.02, 0.1, 0.3, 1.0, 3.0]
    while time.perf_counter() - t0 < 0.3 * budget or evals < 20:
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
        if time.perf_counter() - t0 > budget:
            break
        shape = x0.shape

        def fun(z: NDArray[np.float64], shape: tuple[int, ...] = shape) -> float:
            return -score(z.reshape(shape))

        remaining = budget - (time.perf_counter() - t0)
        res = minimize(
            fun,
            x0.ravel(),
            method="L-BFGS-B",
            options={"maxiter": 60 if remaining > 1 else 5, "maxfun": 4000},
        )
        z = np.asarray(res.x, dtype=np.float64).reshape(shape)
        consider(-float(res.fun), label + "+lbfgs", z)
        if best_v > vdot_margin:
            break
    elapsed = time.perf_counter() - t0
    if best_p is None or not best_v >= vdot_margin:
        return VdotSearch("not-falsified", None, best_v, evals, elapsed)
    p = best_p
    v = _vdot_fast(p, force, d)
    ss = sum_sq(p)
    if not (v >= vdot_margin and ss > sigma * sigma):
        return VdotSearch("not-falsified", None, v, evals, elapsed)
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
        positions=_as_tuple(p),
        final_positions=None,
        dt=simulation_dt(design, robots),
        steps=0,
        converged=False,
        max_speed=math.nan,
        final=_readings(p),
    )
    return VdotSearch("falsified", cx, v, evals, elapsed)


# --------------------------------------------------------------------------------------------
# (b) simulations


def simulate_starts(
    design: DesignLike,
    robots: int,
    dim: int = 2,
    *,
    budget: float = 10.0,
    seed: int = 0,
    extra_starts: tuple[tuple[str, NDArray[np.float64]], ...] = (),
    tol: float = 1e-6,
    max_runs: int | None = None,
    patience: int = 25,
) -> tuple[Observation, ...]:
    """Search (b): simulate eq. (8) from adversarial then random starts within ``budget`` s.

    Each run's step budget is sized from a measured step cost so that a run does not overrun
    the remaining time by much; runs that do not converge are kept but marked.

    Parameters
    ----------
    design, robots, dim:
        The problem.
    budget:
        Seconds for all runs.
    seed:
        Seed for the random starts.
    extra_starts:
        More ``(label, positions)`` starts tried right after the adversarial shapes.
    tol:
        Convergence tolerance passed to :func:`fuzzynsb.swarm.dynamics.aggregate` (relative to
        ``d``).
    max_runs:
        Stop after this many runs (default: only the budget limits).
    patience:
        After the adversarial starts, stop once this many consecutive converged random runs
        have not raised any reading's maximum (relative 1e-9): more runs only repeat the same
        equilibria.

    Notes
    -----
    An adversarial start that has not converged within its share of the budget is continued
    later from where it stopped (the Euler state is the positions, so the pieces form one
    trajectory); its :class:`Observation` keeps the original start and the total number of
    steps, which is what a replay needs.

    Returns
    -------
    tuple of Observation
    """
    _check(robots, dim)
    from fuzzynsb.swarm.dynamics import aggregate

    t0 = time.perf_counter()
    rng = np.random.default_rng([seed, robots, dim, 2])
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
    # measure the cost of a step
    probe = time.perf_counter()
    aggregate(queue[0][1], force, d, dt=dt, max_steps=20, tol=0.0)
    per_step = max((time.perf_counter() - probe) / 20.0, 1e-7)
    while True:
        elapsed = time.perf_counter() - t0
        remaining = budget - elapsed
        if remaining <= 0 or (max_runs is not None and len(out) >= max_runs and not queue):
            break
        if not queue and stale >= patience:
            break
        # the fixed starts share the budget evenly; a continued one may finish in what is left
        # (one converged run is worth more than several cut short); later random runs may use
        # half of the rest
        share = 1.0 / max(len(queue), 2) if queue else 0.5
        if queue:
            label, x0, cur, done, slot = queue.pop(0)
            if done > 0:
                share = 0.9
        else:
            if max_runs is not None and len(out) >= max_runs:
                break
            label, x0 = next(starts)
            cur, done, slot = x0, 0, -1
        steps = int(min(400_000, max(200, share * remaining / per_step)))
        t_run = time.perf_counter()
        try:
            run = aggregate(cur, force, d, dt=dt, max_steps=steps, tol=tol)
        except SimulationError:
            continue
        if run.steps >= 200:  # track the step cost (the 20-step probe is optimistic)
            per_step = 0.5 * per_step + 0.5 * (time.perf_counter() - t_run) / run.steps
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
            final=_readings(final),
            vdot0=_vdot_fast(np.asarray(x0, dtype=np.float64), force, d),
        )
        if slot >= 0:
            out[slot] = obs  # the same trajectory, continued (Euler state = positions)
        else:
            slot = len(out)
            out.append(obs)
        if not run.converged and slot < n_fixed and done + run.steps < 2_000_000:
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
    return tuple(out)


# --------------------------------------------------------------------------------------------
# the whole engine


def _check(robots: int, dim: int) -> None:
    if isinstance(robots, bool) or not isinstance(robots, int) or robots < 2:
        raise InputError(f"robots must be an integer >= 2, got {robots!r}", key="robots")
    if dim not in (1, 2, 3):
        raise InputError(f"dim must be 1, 2 or 3, got {dim!r}", key="dim")


def falsify_paper(
    design: DesignLike,
    robots: int,
    dim: int = 2,
    *,
    budget: float = 30.0,
    seed: int = 0,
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
        Wall-clock seconds for both searches together.
    seed:
        Random seed (the start shapes are tried in a fixed order, so a larger budget only adds
        runs).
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
    _check(robots, dim)
    t0 = time.perf_counter()
    sigma = paper_bound(design, robots).sigma
    vs = search_vdot(design, robots, dim, budget=vdot_share * budget, seed=seed)
    extra: tuple[tuple[str, NDArray[np.float64]], ...] = ()
    if vs.counterexample is not None:
        extra = (("vdot-counterexample", np.asarray(vs.counterexample.positions)),)
    remaining = max(budget - (time.perf_counter() - t0), 0.05 * budget)
    obs = simulate_starts(
        design, robots, dim, budget=remaining, seed=seed, extra_starts=extra, max_runs=max_runs
    )
    converged = [o for o in obs if o.converged]
    observed = {
        name: (max(o.final[name] for o in converged) if converged else math.nan)
        for name in READINGS
    }
    verdicts: dict[str, ReadingVerdict] = {}
    for name in READINGS:
        limit = sigma * sigma if name == "sum_sq" else sigma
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
                    positions=_as_tuple(o.positions),
                    final_positions=_as_tuple(o.final_positions),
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
    status = (
        "falsified" if any(v.status == "falsified" for v in verdicts.values()) else "not-falsified"
    )
    return FalsificationResult(
        robots=robots,
        dim=dim,
        sigma=sigma,
        seed=seed,
        budget=budget,
        status=status,
        readings=verdicts,
        vdot_search=vs,
        observations=obs,
        observed=observed,
        elapsed=time.perf_counter() - t0,
    )


def counterexample_scenario(
    cx: Counterexample, *, rules: str, steps: int | None = None, seed: int = 1
) -> dict[str, Any]:
    """A scenario dict (issue 3 schema) that ``fuzzynsb simulate`` replays.

    Parameters
    ----------
    cx:
        The counterexample.
    rules:
        The ``rules:`` entry, relative to where the scenario file will be written.
    steps:
        Steps to simulate (default: the counterexample's own steps, at least 1000 for a
        ``vdot`` configuration so the replay shows :math:`V` growing first).
    seed:
        ``robots.seed`` (unused with explicit positions, required by the schema).

    Returns
    -------
    dict
        ``{"rules", "robots": {"count", "dim", "init": {"positions"}, "seed"},
        "time": {"dt", "steps"}}``; no obstacles and no goal, so pure aggregation.

    Examples
    --------
    >>> cx = Counterexample("vdot", "sum_sq", 2, 1, 1.0, 2.0, 1.0, 0.1, "x",
    ...                     ((0.0,), (2.0,)), None, 0.05, 0, False, float("nan"))
    >>> counterexample_scenario(cx, rules="paper.yaml")["robots"]["init"]
    {'positions': [[0.0], [2.0]]}
    """
    n_steps = steps if steps is not None else (cx.steps if cx.steps > 0 else 1000)
    return {
        "rules": rules,
        "robots": {
            "count": cx.robots,
            "dim": cx.dim,
            "init": {"positions": [list(p) for p in cx.positions]},
            "seed": seed,
        },
        "time": {"dt": cx.dt, "steps": int(n_steps)},
    }
