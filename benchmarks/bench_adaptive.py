"""Adaptive sub-stepping on a swarm that fixed steps refuse: 3,000 robots, 500 x 500, dt = 0.01.

Run from the repository root (a few minutes on one core)::

    python benchmarks/bench_adaptive.py                 # N = 3000, 20 steps of dt = 0.01
    python benchmarks/bench_adaptive.py --robots 500    # quicker

It measures, in the same process, for pure aggregation (eq. 8 with ``examples/paper.yaml``)
from ``N`` robots uniform in ``[0, 500]^2``:

1. the fixed-step run with ``dt = 0.01``, which stops at step 0 (a robot would move farther
   than ``time.max_travel = d``);
2. the same run with ``time.adaptive: true`` (``max_travel = d`` and ``d / 10``): sub-steps,
   wall time;
3. a fine fixed-step run of the same duration with a step ``fine`` times smaller, short enough
   never to be refused, as the reference: the largest distance between a robot's final
   positions in the two runs, against the largest distance a robot moved.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from fuzzynsb.errors import SimulationError
from fuzzynsb.swarm.scenario import load_scenario
from fuzzynsb.swarm.simulate import simulate

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main() -> int:
    """Print the measurements."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--robots", type=int, default=3000)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--fine", type=int, default=20, help="the reference step is dt / FINE")
    args = ap.parse_args()
    dt = 0.01
    base = [
        f"robots={{count: {args.robots}, seed: 1, init: {{box: [[0, 0], [500, 500]]}}}}",
        "obstacles=null",
        "goal=null",
        f"time={{dt: {dt}, steps: {args.steps}, tol: 0}}",
    ]
    scenario = EXAMPLES / "aggregation.yaml"
    print(f"N = {args.robots}, [0, 500]^2, dt = {dt}, {args.steps} steps (t = {args.steps * dt})")
    try:
        simulate(load_scenario(scenario, overrides=base))
        print("fixed steps: ran (not refused)")
    except SimulationError as exc:
        print(f"fixed steps: refused: {exc}")
    runs = {}
    for travel in (None, 1.0):
        over = [*base, "time.adaptive=true"]
        if travel is not None:
            over.append(f"time.max_travel={travel}")
        start = time.perf_counter()
        run = simulate(load_scenario(scenario, overrides=over))
        wall = time.perf_counter() - start
        label = "d" if travel is None else f"{travel:g}"
        runs[label] = run
        sub = run.substeps
        assert sub is not None
        print(
            f"adaptive, max_travel = {label}: {wall:.1f} s, {sub.total} sub-steps "
            f"(most {sub.most} in one step)"
        )
    start = time.perf_counter()
    fine = simulate(
        load_scenario(
            scenario,
            overrides=[*base, f"time.dt={dt / args.fine}", f"time.steps={args.steps * args.fine}"],
        )
    )
    wall = time.perf_counter() - start
    p0 = fine.frames[0]
    moved = float(np.linalg.norm(fine.final_positions - p0, axis=1).max())
    print(f"fine fixed steps dt = {dt / args.fine:g}: {wall:.1f} s; largest move {moved:.2f}")
    for label, run in runs.items():
        gap = float(np.linalg.norm(run.final_positions - fine.final_positions, axis=1).max())
        print(f"  adaptive (max_travel = {label}) vs fine: largest difference {gap:.4f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
