"""The simulation engine: run a :class:`~fuzzynsb.swarm.scenario.Scenario` step by step.

Each step evaluates the NSB velocity of every robot at once
(:func:`fuzzynsb.swarm.nsb.nsb_velocity`;
with neither obstacles nor goal this is exactly eq. (8)) and applies the explicit Euler update

.. math::

    p_i[k+1] = p_i[k] + v_i[k]\\,\\Delta t

(the paper's Step 4 as intended: its printed version integrates twice, see ``docs/nsb.rst``),
with the one Euler loop of the package, :func:`fuzzynsb.swarm.dynamics.euler`.
The run stops when every robot is slower than ``time.tol * d`` (converged) or after
``time.steps`` steps. It stops with :class:`~fuzzynsb.errors.SimulationError`, naming the step
and suggesting a smaller ``dt``, if the state becomes non-finite or one step would move a robot
farther than ``time.max_travel`` (default ``d``).

With any of the options of ``docs/nsb.rst`` (``robots.safe_distance``, ``goal.task: centroid``,
``nsb.hysteresis``, ``nsb.escape``) the velocity is
:func:`fuzzynsb.swarm.multitask.multitask_velocity`; with ``time.adaptive`` the loop is
:func:`fuzzynsb.swarm.stepping.substep_euler`, which splits long steps instead of stopping. A
converged run whose goal is not reached reports ``status: deadlock``.

No I/O happens here; :mod:`fuzzynsb.cli.simulate` writes the outputs.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import SimulationError
from fuzzynsb.io.html import html_table
from fuzzynsb.io.limits import check_simulation
from fuzzynsb.swarm.dynamics import AggregationRun, euler, swarm_shape
from fuzzynsb.swarm.multitask import multitask_velocity
from fuzzynsb.swarm.nsb import DEFAULT_RCOND, NSBVelocity, nsb_velocity
from fuzzynsb.swarm.scenario import Scenario
from fuzzynsb.swarm.stepping import SubstepCount, substep_euler

__all__ = [
    "SimulationResult",
    "check_work",
    "format_report",
    "obstacle_clearance",
    "simulate",
    "uses_options",
]


def check_work(scenario: Scenario, *, file: str | Path | None = None) -> None:
    """Refuse a run over the limits of :func:`fuzzynsb.io.limits.check_simulation` (pair
    interactions and memory), before it starts: ``fuzzynsb simulate`` and a sweep's points."""
    grid = scenario.time
    check_simulation(
        robots=scenario.robots.count,
        dim=scenario.robots.dim,
        steps=grid.steps,
        frames=grid.steps // grid.save_every + 2,
        file=file,
    )


def obstacle_clearance(
    positions: NDArray[np.float64],
    centers: NDArray[np.float64],
    safe_distances: NDArray[np.float64],
) -> float:
    """Smallest :math:`\\lVert p_i - p_{o,m} \\rVert - \\sigma^*_{o,m}` (``inf`` without obstacles).

    Negative means some robot is inside an obstacle's safe distance.

    >>> import numpy as np
    >>> obstacle_clearance(np.array([[0.0, 3.0]]), np.array([[0.0, 0.0]]), np.array([5.0]))
    -2.0
    """
    if centers.size == 0 or positions.size == 0:
        return math.inf
    diff = positions[:, None, :] - centers[None, :, :]
    dist = np.sqrt(np.einsum("imk,imk->im", diff, diff))
    return float((dist - safe_distances[None, :]).min())


@dataclass(frozen=True)
class SimulationResult:
    """A finished run.

    Attributes
    ----------
    scenario:
        The scenario that was run.
    frames:
        Saved positions, shape ``(F, N, n)``: step 0, every ``time.save_every`` steps, and the
        final step.
    frame_steps:
        Step index of each frame, shape ``(F,)``.
    frame_times:
        ``frame_steps * dt``.
    times:
        Time of every step ``0..steps``, shape ``(steps + 1,)``.
    max_radius, rms_radius, lyapunov:
        Farthest-robot distance to the centroid, RMS distance, and
        :math:`V = \\frac12\\sum_i\\lVert e_i\\rVert^2` at every step.
    min_pair:
        Smallest robot-robot distance at every step.
    min_clearance:
        Smallest obstacle clearance at every step (``inf`` without obstacles).
    steps:
        Steps taken.
    converged:
        Whether the largest speed fell below ``time.tol * d``.
    status:
        ``"converged"``, ``"max-steps"``, or ``"deadlock"``: some robot's goal task (or the
        centroid's) is still on at the end, and the run converged, or its centroid is outside
        the tolerance and got less than ``0.01 d`` closer to the goal over the last tenth of
        the steps (at least 100).
    final_max_speed:
        Largest speed at the final positions.
    obstacle_switches, goal_switches:
        How many times a robot's obstacle (per obstacle) or goal task switched on or off over
        the run (a measure of chattering at the activation boundaries).
    swarm_off_steps:
        Steps at which at least one robot had its swarm task fully projected away.
    centroid_goal:
        Distance from the centroid to the goal at every step (empty without goal).
    arrival_step:
        First step at which the goal counts as reached (every robot within the tolerance, or
        the centroid with ``goal.task: centroid``), or ``None``.
    substeps:
        Sub-step counts with ``time.adaptive`` (``None`` without).
    """

    scenario: Scenario = field(repr=False)
    frames: NDArray[np.float64] = field(repr=False)
    frame_steps: NDArray[np.int64] = field(repr=False)
    frame_times: NDArray[np.float64] = field(repr=False)
    times: NDArray[np.float64] = field(repr=False)
    max_radius: NDArray[np.float64] = field(repr=False)
    rms_radius: NDArray[np.float64] = field(repr=False)
    lyapunov: NDArray[np.float64] = field(repr=False)
    min_pair: NDArray[np.float64] = field(repr=False)
    min_clearance: NDArray[np.float64] = field(repr=False)
    steps: int
    converged: bool
    status: str
    final_max_speed: float
    obstacle_switches: int
    goal_switches: int
    swarm_off_steps: int
    centroid_goal: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0), repr=False)
    arrival_step: int | None = None
    substeps: SubstepCount | None = None

    def _summary(self) -> list[tuple[str, object]]:
        sc = self.scenario
        shape = swarm_shape(self.final_positions)
        rows: list[tuple[str, object]] = [
            ("robots", f"{sc.robots.count} in {sc.dim}-D"),
            ("status", f"{self.status} after {self.steps} steps (t = {self.steps * sc.time.dt:g})"),
            ("final max radius", f"{shape.max_radius:.6g}"),
            ("min pair distance", f"{float(self.min_pair.min()):.6g}"),
        ]
        if sc.obstacles:
            rows.append(("min obstacle clearance", f"{float(self.min_clearance.min()):.6g}"))
        return rows

    def __repr__(self) -> str:
        """One line: the run's size, how it ended and its final radius."""
        return "SimulationResult(" + ", ".join(f"{k}: {v}" for k, v in self._summary()) + ")"

    def _repr_html_(self) -> str:
        """The notebook view: a short table (``metrics()`` has every figure)."""
        return html_table("fuzzynsb simulation", self._summary())

    @property
    def final_positions(self) -> NDArray[np.float64]:
        """Positions after the last step, shape ``(N, n)``."""
        out: NDArray[np.float64] = self.frames[-1]
        return out

    def metrics(self) -> dict[str, Any]:
        """The run's figures as a JSON-compatible mapping (``metrics.json``).

        ``inf`` values (no pairs, no obstacles) are reported as ``None``.
        """
        sc = self.scenario
        p = self.final_positions
        shape = swarm_shape(p)

        def fin(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        reached: float | None = None
        if sc.goal is not None:
            dist = np.linalg.norm(p - np.array(sc.goal.at), axis=1)
            reached = float(np.mean(dist <= sc.goal.tolerance))
        return {
            "status": self.status,
            "converged": self.converged,
            "steps": self.steps,
            "time": self.steps * sc.time.dt,
            "robots": sc.robots.count,
            "dim": sc.dim,
            "obstacles": len(sc.obstacles),
            "final_max_radius": shape.max_radius,
            "final_nearest_radius": shape.nearest_radius,
            "final_rms_radius": shape.rms_radius,
            "sum_sq": shape.sum_sq,
            "final_lyapunov": shape.lyapunov,
            "final_centroid": list(shape.centroid),
            "final_max_speed": self.final_max_speed,
            "min_pair_distance": fin(float(self.min_pair.min())),
            "min_obstacle_clearance": fin(float(self.min_clearance.min())),
            "reached_goal": reached,
            "obstacle_switches": self.obstacle_switches,
            "goal_switches": self.goal_switches,
            "swarm_off_steps": self.swarm_off_steps,
            **self._option_metrics(),
            "warnings": self.warnings(),
        }

    def warnings(self) -> list[str]:
        """What a reader of the run should not miss: a robot inside an obstacle's safe
        distance, robots closer than the scenario's safety distance, a run that stopped at
        ``time.steps`` before converging (``[]`` when none)."""
        sc = self.scenario
        out: list[str] = []
        clearance = float(self.min_clearance.min()) if self.min_clearance.size else math.inf
        if clearance < 0:
            out.append(
                f"a robot came {-clearance:.3g} inside an obstacle's safe distance"
                " (min obstacle clearance < 0)"
            )
        least = sc.robots.safe_distance
        pair = float(self.min_pair.min()) if self.min_pair.size else math.inf
        if least is not None and pair < least:
            out.append(f"two robots came within {pair:.3g} < the safe distance {least:g}")
        if self.status == "max-steps" and not self.converged:
            out.append(
                f"the run stopped at time.steps = {self.steps} without settling (status"
                " max-steps): its final numbers are a snapshot, not a rest state"
            )
        return out

    def _option_metrics(self) -> dict[str, Any]:
        """The figures of the options of ``docs/nsb.rst`` (present with a goal / adaptive)."""
        sc = self.scenario
        out: dict[str, Any] = {}
        if sc.goal is not None and self.centroid_goal.size:
            arrived = self.arrival_step
            out["centroid_goal_distance"] = float(self.centroid_goal[-1])
            out["arrival_time"] = None if arrived is None else arrived * sc.time.dt
            out["arrival_radius"] = None if arrived is None else float(self.max_radius[arrived])
        if self.substeps is not None:
            out["substeps"] = self.substeps.total
            out["max_substeps_per_step"] = self.substeps.most
        return out


def uses_options(scenario: Scenario) -> bool:
    """Whether ``scenario`` asks for any composition option beyond the paper's."""
    goal = scenario.goal
    return (
        scenario.robots.safe_distance is not None
        or (goal is not None and goal.task != "robots")
        or not scenario.nsb.paper
    )


_REPORT_KEYS = (
    ("centroid_goal_distance", "final centroid distance to goal"),
    ("arrival_time", "arrival time (goal reached)"),
    ("arrival_radius", "radius at arrival"),
    ("goal_switches", "goal task switches"),
    ("obstacle_switches", "obstacle task switches"),
    ("substeps", "sub-steps (adaptive)"),
)


def format_report(metrics: dict[str, Any]) -> list[tuple[str, Any]]:
    """``(label, value)`` lines of the options' figures for ``fuzzynsb simulate``'s summary.

    >>> format_report({"goal_switches": 3, "arrival_time": None})
    [('arrival time (goal reached)', None), ('goal task switches', 3)]
    """
    return [(label, metrics[key]) for key, label in _REPORT_KEYS if key in metrics]


def simulate(
    scenario: Scenario,
    *,
    progress: Callable[[int], None] | None = None,
    chunk: int | None = None,
    rcond: float = DEFAULT_RCOND,
    workers: int | None = None,
) -> SimulationResult:
    """Run ``scenario`` with explicit Euler steps of the NSB (or pure eq. 8) dynamics.

    Parameters
    ----------
    scenario:
        A validated scenario (:func:`fuzzynsb.swarm.scenario.load_scenario`).
    progress:
        Called with ``1`` after every step (e.g. ``Progress.advance``).
    chunk, workers:
        Pair block size (memory bound) and threads, see :func:`fuzzynsb.swarm.dynamics.pair_field`.
    rcond:
        Singular-value cut-off of the pseudo-inverses (:mod:`fuzzynsb.swarm.nsb`).

    Returns
    -------
    SimulationResult

    Raises
    ------
    SimulationError
        Non-finite state or forces, a step moving a robot farther than ``time.max_travel``
        (without ``time.adaptive``), or more than ``time.max_substeps`` sub-steps (with it).
    """
    sc = scenario
    design = sc.design
    d = design.distance
    grid = sc.time
    dt = grid.dt
    p = sc.initial_positions()
    centers = sc.obstacle_centers
    safe = sc.safe_distances
    goal = None if sc.goal is None else np.array(sc.goal.at, dtype=np.float64)
    tol_goal = 0.0 if sc.goal is None else sc.goal.tolerance

    frames: list[NDArray[np.float64]] = [p.copy()]
    frame_steps: list[int] = [0]
    max_r: list[float] = []
    rms_r: list[float] = []
    lyap: list[float] = []
    min_pair: list[float] = []
    min_clear: list[float] = []
    counts = {"obstacle": 0, "goal": 0, "swarm_off": 0}
    previous: list[tuple[NDArray[np.bool_], NDArray[np.bool_]]] = []
    options = uses_options(sc)
    state: list[NSBVelocity] = []
    centroid_goal: list[float] = []
    arrival: list[int] = []
    centroid_task = sc.goal is not None and sc.goal.task == "centroid"

    def evaluate(q: NDArray[np.float64], k: int) -> NSBVelocity:
        last = state.pop() if state else None
        common: dict[str, Any] = {
            "obstacles": centers,
            "safe_distances": safe,
            "goal": goal,
            "goal_tolerance": tol_goal,
            "k_vo": sc.gains.k_vo,
            "k_vg": sc.gains.k_vg,
            "chunk": chunk,
            "rcond": rcond,
            "workers": workers,
        }
        if not options:
            r = nsb_velocity(q, design.force, d, **common)
        else:
            r = multitask_velocity(
                q,
                design.force,
                d,
                goal_task="robots" if sc.goal is None else sc.goal.task,
                robot_safe_distance=sc.robots.safe_distance,
                hysteresis=sc.nsb.hysteresis,
                escape=sc.nsb.escape,
                barrier_rate=1.0 / dt,
                previous_obstacle=None if last is None else last.obstacle_active,
                previous_goal=None if last is None else last.goal_active,
                **common,
            )
        if not np.all(np.isfinite(r.v_s)) and np.all(np.isfinite(q)):
            raise SimulationError(
                f"velocity is not finite: the rules file {sc.rules} (key {sc.where('rules')}) "
                "gives non-finite forces at finite positions; check its terms and rules",
                step=k,
            )
        state.append(r)
        return r

    def velocity(q: NDArray[np.float64], k: int) -> NDArray[np.float64]:
        shape = swarm_shape(q)
        max_r.append(shape.max_radius)
        rms_r.append(shape.rms_radius)
        lyap.append(shape.lyapunov)
        min_clear.append(obstacle_clearance(q, centers, safe))
        r = evaluate(q, k)
        if goal is not None:
            c_dist = float(np.linalg.norm(np.array(shape.centroid) - goal))
            centroid_goal.append(c_dist)
            if centroid_task:
                reached = c_dist <= tol_goal
            else:
                reached = bool(np.all(np.linalg.norm(q - goal, axis=1) <= tol_goal))
            if reached and not arrival:
                arrival.append(k)
        min_pair.append(r.min_pair_distance)
        if previous:
            prev_obs, prev_goal = previous.pop()
            counts["obstacle"] += int(np.count_nonzero(prev_obs != r.obstacle_active))
            counts["goal"] += int(np.count_nonzero(prev_goal != r.goal_active))
        previous.append((r.obstacle_active, r.goal_active))
        counts["swarm_off"] += r.status == "swarm-off"
        return r.velocity

    def after_step(k: int, q: NDArray[np.float64]) -> None:
        if k % grid.save_every == 0:
            frames.append(q.copy())
            frame_steps.append(k)
        if progress is not None:
            progress(1)

    substeps: SubstepCount | None = None
    if grid.adaptive:
        run, substeps = substep_euler(
            p,
            lambda q, k, on_grid: velocity(q, k) if on_grid else evaluate(q, k).velocity,
            dt=dt,
            max_steps=grid.steps,
            threshold=grid.tol * d,
            max_travel=grid.max_travel,
            max_substeps=grid.max_substeps,
            rate=max(abs(sc.gains.k_vo), sc.gains.k_vg),
            budget_key=sc.where("time.max_substeps"),
            after_step=after_step,
        )
    else:
        run = _fixed_steps(sc, p, velocity, after_step)
    p, k = run.positions, run.steps
    status = run.status
    goal_on = bool(state) and goal is not None and bool(state[-1].goal_active.any())
    stalled = bool(centroid_goal) and centroid_goal[-1] > tol_goal and _stalled(centroid_goal, d)
    if goal_on and (run.converged or stalled):
        status = "deadlock"
    if frame_steps[-1] != k:
        frames.append(p.copy())
        frame_steps.append(k)
    fs = np.array(frame_steps, dtype=np.int64)
    return SimulationResult(
        scenario=sc,
        frames=np.stack(frames),
        frame_steps=fs,
        frame_times=fs.astype(np.float64) * dt,
        times=np.arange(k + 1, dtype=np.float64) * dt,
        max_radius=np.array(max_r),
        rms_radius=np.array(rms_r),
        lyapunov=np.array(lyap),
        min_pair=np.array(min_pair),
        min_clearance=np.array(min_clear),
        steps=k,
        converged=run.converged,
        status=status,
        final_max_speed=run.max_speed,
        obstacle_switches=counts["obstacle"],
        goal_switches=counts["goal"],
        swarm_off_steps=counts["swarm_off"],
        centroid_goal=np.array(centroid_goal),
        arrival_step=arrival[0] if arrival else None,
        substeps=substeps,
    )


#: A run "stalls" when its centroid got less than this times ``d`` closer to the goal over the
#: last tenth of its steps (at least ``_STALL_STEPS``).
_STALL_PROGRESS = 0.01
_STALL_STEPS = 100


def _stalled(centroid_goal: list[float], distance: float) -> bool:
    """Whether the centroid's distance to the goal stopped falling (see ``_STALL_PROGRESS``).

    >>> _stalled([50.0] * 200, 10.0), _stalled(list(range(200, 0, -1)), 10.0)
    (True, False)
    """
    span = max(_STALL_STEPS, len(centroid_goal) // 10)
    if len(centroid_goal) <= span:
        return False
    return centroid_goal[-span - 1] - centroid_goal[-1] < _STALL_PROGRESS * distance


def _fixed_steps(
    sc: Scenario,
    p: NDArray[np.float64],
    velocity: Callable[[NDArray[np.float64], int], NDArray[np.float64]],
    after_step: Callable[[int, NDArray[np.float64]], None],
) -> AggregationRun:
    """The paper's fixed-step loop; a refused step names the keys to change, with their lines."""
    grid = sc.time
    try:
        return euler(
            p,
            velocity,
            dt=grid.dt,
            max_steps=grid.steps,
            threshold=grid.tol * sc.design.distance,
            max_travel=grid.max_travel,
            travel_key="time.max_travel",
            after_step=after_step,
        )
    except SimulationError as exc:
        if "would move" not in exc.message:
            raise
        where = f"{sc.where('time.dt')}, {sc.where('time.max_travel')}"
        raise SimulationError(
            f"{exc.message}; or set time.adaptive: true to split such steps ({where})",
            step=exc.step,
        ) from None
