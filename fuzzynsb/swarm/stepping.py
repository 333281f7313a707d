"""Adaptive sub-stepping: explicit Euler that splits steps which would move a robot too far.

:func:`substep_euler` advances on the requested grid ``0, dt, 2 dt, ...`` (convergence checks,
recordings and saved frames stay there), but a step whose velocity would move some robot
farther than ``max_travel`` is split into sub-steps

.. math::

    p \\leftarrow p + v(p)\\,h, \\qquad
    h = \\min\\Bigl(t_{\\text{left}},\\ \\frac{\\text{max\\_travel}}{\\max_i\\lVert v_i\\rVert},
    \\ \\frac{1}{\\text{rate}}\\Bigr),

re-evaluating the velocity after each, until the step's ``dt`` is used up. ``rate`` is the
largest task gain (:math:`\\max(|k_{vo}|, k_{vg})`), so that no sub-step overshoots a task
(``docs/nsb.rst``). A step that needs no split is exactly ``p + v dt``, so a run that never
splits is bit-identical to :func:`fuzzynsb.swarm.dynamics.euler`. A non-finite velocity or
more than ``max_substeps`` sub-steps in one step stop the run with
:class:`~fuzzynsb.errors.SimulationError`. Every velocity evaluation (sub-steps too) counts
``N (N - 1)`` pair interactions against :data:`~fuzzynsb.io.limits.MAX_PAIR_STEPS`, the limit a
run without sub-steps is held to before it starts: a run whose sub-steps would pass it stops
with :class:`~fuzzynsb.errors.LimitError` when its count does.

Examples
--------
>>> import numpy as np
>>> # dp/dt = -p from 100 to t = 1 (exactly 36.79); one plain Euler step of 0.5 would move 50
>>> run, subs = substep_euler(np.array([[100.0]]), lambda p, k, grid: -p, dt=0.5, max_steps=2,
...                           threshold=0.0, max_travel=10.0, max_substeps=100)
>>> round(float(run.positions[0, 0]), 6), run.steps, subs.total, subs.most
(33.912319, 2, 8, 5)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import LimitError, SimulationError
from fuzzynsb.io.limits import MAX_PAIR_STEPS
from fuzzynsb.swarm.dynamics import AggregationRun

__all__ = ["SubstepCount", "substep_euler"]


@dataclass(frozen=True)
class SubstepCount:
    """Sub-steps of an adaptive run: ``total`` over the run, ``most`` in one ``dt`` step."""

    total: int
    most: int


def _max_speed(v: NDArray[np.float64], step: int, hint: str) -> tuple[float, int]:
    speeds = np.sqrt(np.einsum("ij,ij->i", v, v))
    if not speeds.size:
        return 0.0, 0
    i = int(np.argmax(speeds))
    speed = float(speeds[i])
    if not math.isfinite(speed):
        raise SimulationError(f"velocity is not finite{hint}", step=step)
    return speed, i


def substep_euler(
    positions: NDArray[np.float64],
    velocity: Callable[[NDArray[np.float64], int, bool], NDArray[np.float64]],
    *,
    dt: float,
    max_steps: int,
    threshold: float,
    max_travel: float,
    max_substeps: int,
    rate: float = 0.0,
    budget_key: str = "max_substeps",
    hint: str = "",
    after_step: Callable[[int, NDArray[np.float64]], None] | None = None,
    max_pair_steps: int = MAX_PAIR_STEPS,
) -> tuple[AggregationRun, SubstepCount]:
    """Explicit Euler on the ``dt`` grid with adaptive sub-steps (module docstring).

    Parameters
    ----------
    positions:
        Initial positions ``(N, n)``; not modified.
    velocity:
        ``velocity(p, k, grid)``: the velocities at ``p`` during step ``k``; ``grid`` is true
        at the grid point itself (once per step, to record per-step figures), false inside.
    dt, max_steps, threshold:
        As :func:`fuzzynsb.swarm.dynamics.euler`.
    max_travel:
        Largest move of a robot in one sub-step.
    max_substeps:
        Largest number of sub-steps of one step.
    rate:
        Largest task gain: sub-steps are at most ``1 / rate`` long (0: no limit).
    budget_key, hint:
        Names in the error messages (the budget's key; appended to the non-finite message).
    after_step:
        Called as ``after_step(k, p)`` after step ``k``, at the grid point.
    max_pair_steps:
        Most pair interactions of the whole run, every evaluation counted.

    Returns
    -------
    run:
        The run, as :func:`fuzzynsb.swarm.dynamics.euler` returns it.
    substeps:
        Sub-step counts.

    Raises
    ------
    SimulationError
        Non-finite velocity or positions, or more than ``max_substeps`` sub-steps in a step.
    LimitError
        When the evaluations so far reach more than ``max_pair_steps`` pair interactions.
    """
    p = np.array(positions, dtype=np.float64)
    if not np.all(np.isfinite(p)):
        raise SimulationError("initial positions are not finite", step=0)
    longest = math.inf if rate <= 0 else 1.0 / rate
    steps, total, most = 0, 0, 0
    pairs = len(p) * (len(p) - 1)
    evaluations = 0

    def count_evaluation() -> None:
        nonlocal evaluations
        evaluations += 1
        if evaluations * pairs > max_pair_steps:
            raise LimitError(
                f"the sub-steps reach {evaluations * pairs:.3g} pair interactions at step "
                f"{steps} ({len(p)} robots, {evaluations} evaluations of the velocity), over the "
                f"limit of {max_pair_steps:.3g}",
                key=budget_key,
                expected="a larger time.max_travel, a smaller time.max_substeps, or fewer robots "
                "or steps",
            )

    converged = False
    while True:
        count_evaluation()
        v = velocity(p, steps, True)
        speed, _ = _max_speed(v, steps, hint)
        grid_speed = speed
        if speed < threshold:
            converged = True
            break
        if steps >= max_steps:
            break
        left, count = dt, 0
        while True:
            h = min(longest, max_travel / speed) if speed > 0 else longest
            last = h >= left
            p += v * (left if last else h)
            count += 1
            if not np.all(np.isfinite(p)):
                raise SimulationError("positions became non-finite", step=steps + 1)
            if last:
                break
            left -= h
            if count >= max_substeps:
                raise SimulationError(
                    f"step {steps} needs more than {budget_key} = {max_substeps} sub-steps "
                    f"(speed {speed:.4g}, {left:.4g} of dt = {dt:g} left); raise {budget_key} "
                    "or check the rules file's forces",
                    step=steps,
                )
            count_evaluation()
            v = velocity(p, steps, False)
            speed, _ = _max_speed(v, steps, hint)
        total += count
        most = max(most, count)
        steps += 1
        if after_step is not None:
            after_step(steps, p)
    status = "converged" if converged else "max-steps"
    run = AggregationRun(p, steps, steps * dt, converged, status, grid_speed)
    return run, SubstepCount(total=total, most=most)
