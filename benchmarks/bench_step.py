"""Benchmark one simulation step against the straightforward per-robot loop.

Run from the repository root::

    python benchmarks/bench_step.py            # sections 1-4 (about 20 s)
    python benchmarks/bench_step.py --quick    # skip N = 20,000
    python benchmarks/bench_step.py --overlap  # only the overlapping-discs experiment (~1 min)

It measures, in the same process:

1. a full NSB step (obstacle, goal and swarm tasks) at N = 200 with 10 obstacles, vectorised
   (:func:`fuzzynsb.swarm.nsb.nsb_velocity`) against the paper's algorithm as it reads -- a Python
   loop over robots and pairs, one ``numpy.linalg.pinv`` per robot (kept only here, as the
   baseline); target: at least 100x faster;
2. pure aggregation (eq. 8) at N = 5,000: ordered pair interactions per second (N (N - 1) per
   evaluation; target 5e7/s) and the peak memory of one evaluation;
3. N = 20,000 in 2-D: peak memory of one full NSB velocity evaluation (target <= 2 GiB).

With ``--overlap`` it also runs the experiment behind the pseudo-inverse cut-off of
:mod:`fuzzynsb.swarm.nsb` (``docs/nsb.rst``): 150 random runs of 8 robots passing two overlapping
safe
discs, with the old cut-off ``1e-3`` and the default, counting runs that had to stop (a robot
would jump farther than ``d`` in one step), the largest step and entries deeper than one step.

Peak memory is reported twice: the peak of Python/numpy allocations during the call
(``tracemalloc``) and the process's maximum resident set size (``resource.getrusage``), which
includes the interpreter and libraries.
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from fuzzynsb.fuzzy.design import load_design  # noqa: E402
from fuzzynsb.swarm.dynamics import pair_field  # noqa: E402
from fuzzynsb.swarm.nsb import DEFAULT_RCOND, NULL_RCOND, nsb_velocity  # noqa: E402

__all__ = ["loop_nsb_step", "main"]

Force = Callable[[NDArray[np.float64]], NDArray[np.float64]]


def loop_nsb_step(
    p: NDArray[np.float64],
    force: Callable[[float], float],
    d: float,
    obstacles: NDArray[np.float64],
    safe: NDArray[np.float64],
    goal: NDArray[np.float64],
    tol: float,
    k_vo: float,
    k_vg: float,
) -> NDArray[np.float64]:
    """The paper's Steps 2-4 for every robot, one robot and one pair at a time."""
    n_rob, dim = p.shape
    eye = np.eye(dim)
    v = np.zeros_like(p)
    for i in range(n_rob):
        vs = np.zeros(dim)
        for j in range(n_rob):
            if j == i:
                continue
            diff = p[j] - p[i]
            s = float(np.linalg.norm(diff))
            vs += force(s - d) * diff / s
        rows, errs = [], []
        for m in range(len(obstacles)):
            dist = float(np.linalg.norm(p[i] - obstacles[m]))
            if dist < safe[m]:
                rows.append((p[i] - obstacles[m]) / dist)
                errs.append(dist - safe[m])
        to_goal = goal - p[i]
        dist_g = float(np.linalg.norm(to_goal))
        vg = np.zeros(dim)
        og = list(rows)
        if dist_g > tol:
            vg = k_vg * to_goal
            og.append(to_goal / dist_g)
        vo, no = np.zeros(dim), eye
        if rows:
            jo = np.array(rows)
            jp = np.linalg.pinv(jo, rcond=DEFAULT_RCOND)
            vo = k_vo * jp @ np.array(errs)
            no = eye - jp @ jo
        nog = eye
        if og:
            jog = np.array(og)
            nog = eye - np.linalg.pinv(jog, rcond=NULL_RCOND) @ jog
        v[i] = vo + no @ vg + nog @ vs
    return v


def _best(fn: Callable[[], Any], repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def _peak(fn: Callable[[], Any]) -> int:
    tracemalloc.start()
    tracemalloc.reset_peak()
    fn()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak


def _rss_mib() -> float:
    # ru_maxrss is KiB on Linux
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def overlap_experiment(runs: int = 150) -> int:
    """Overlapping safe discs with the old (``1e-3``) and the default pseudo-inverse cut-off."""
    from fuzzynsb.errors import ScenarioError, SimulationError
    from fuzzynsb.experiments import make_scenario, paper_design
    from fuzzynsb.swarm.simulate import simulate

    design = paper_design()
    print(f"[5] {runs} runs, 8 robots past two overlapping safe discs, 800 steps")
    for rcond in (1e-3, DEFAULT_RCOND):
        rng = np.random.default_rng(1)
        stopped = made = deeper = 0
        largest = 0.0
        for t in range(runs):
            centre = np.array([50.0, 50.0])
            offset = rng.normal(size=2) * rng.uniform(0.1, 3)
            discs = [(centre.tolist(), 15.0), ((centre + offset).tolist(), 15 + rng.uniform(-2, 2))]
            try:
                sc = make_scenario(
                    design, robots=8, seed=t, box=([0, 0], [20, 20]), dt=0.05, steps=800,
                    obstacles=discs, goal=([100.0, 100.0], 20.0),
                    k_vo=-float(rng.uniform(1, 10)), k_vg=0.1, save_every=1,
                )  # fmt: skip
            except ScenarioError:
                continue
            made += 1
            try:
                res = simulate(sc, rcond=rcond)
            except SimulationError:
                stopped += 1
                continue
            step = float(np.linalg.norm(np.diff(res.frames, axis=0), axis=2).max())
            largest = max(largest, step)
            deeper += bool(res.min_clearance.min() < -step)
        print(
            f"    rcond = {rcond:g}: {made} runs, {stopped} stopped, largest step of the others "
            f"{largest:.2f}, {deeper} entered a disc deeper than one step"
        )
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip N = 20,000")
    ap.add_argument("--overlap", action="store_true", help="only the overlapping-discs experiment")
    args = ap.parse_args(argv)
    if args.overlap:
        return overlap_experiment()
    design = load_design(ROOT / "examples" / "paper.yaml")
    force: Force = design.force
    d = design.distance
    u_pts, a_pts = np.array(design.peaks), np.array(design.centers)

    def force_scalar(u: float) -> float:
        return float(np.interp(u, u_pts, a_pts))

    rng = np.random.default_rng(0)

    # 1. full NSB step, N = 200, M = 10
    n_rob = 200
    p = rng.uniform(0, 200, (n_rob, 2))
    obstacles = rng.uniform(0, 200, (10, 2))
    safe = rng.uniform(10, 30, 10)
    goal = np.array([450.0, 450.0])
    kw: dict[str, Any] = dict(obstacles=obstacles, safe_distances=safe, goal=goal)

    def vec() -> NDArray[np.float64]:
        return nsb_velocity(p, force, d, **kw, goal_tolerance=5.0, k_vo=-1.0, k_vg=0.02).velocity

    v_vec = vec()
    t_loop = _best(
        lambda: loop_nsb_step(p, force_scalar, d, obstacles, safe, goal, 5.0, -1.0, 0.02), 1
    )
    v_loop = loop_nsb_step(p, force_scalar, d, obstacles, safe, goal, 5.0, -1.0, 0.02)
    t_vec = _best(vec, 20)
    active = int(np.count_nonzero(nsb_velocity(p, force, d, **kw).obstacle_active.any(axis=1)))
    print(f"[1] NSB step, N = {n_rob}, M = 10 obstacles ({active} robots with an active one)")
    print(f"    per-robot loop  {t_loop * 1e3:10.1f} ms")
    print(f"    vectorised      {t_vec * 1e3:10.3f} ms")
    print(f"    speed-up        {t_loop / t_vec:10.0f} x   (target >= 100 x)")
    print(f"    max |difference| {np.abs(v_vec - v_loop).max():.2e}")

    # 2. pure aggregation, N = 5,000
    n_rob = 5000
    p = rng.uniform(0, 500, (n_rob, 2))
    pairs = n_rob * (n_rob - 1)
    t_agg = _best(lambda: pair_field(p, force, d), 3)
    t_agg1 = _best(lambda: pair_field(p, force, d, workers=1), 3)
    peak = _peak(lambda: pair_field(p, force, d))
    sub = p[:150]
    t_sub_loop = _best(
        lambda: loop_nsb_step(sub, force_scalar, d, np.zeros((0, 2)), np.zeros(0), sub[0], 1e300,
                              0.0, 0.0),
        1,
    )  # fmt: skip
    loop_rate = 150 * 149 / t_sub_loop
    print(f"[2] pure aggregation, N = {n_rob}")
    print(f"    one evaluation  {t_agg:10.3f} s  ({pairs:.3g} ordered pairs)")
    print(f"    pair interactions per second {pairs / t_agg:.3g}  (target >= 5e7)")
    print(f"    ... with one thread          {pairs / t_agg1:.3g}")
    print(f"    unordered pairs per second   {pairs / 2 / t_agg:.3g}  (each evaluated once)")
    print(f"    per-robot loop (N = 150)     {loop_rate:.3g} pairs/s -> ratio "
          f"{pairs / t_agg / loop_rate:.0f} x")  # fmt: skip
    print(f"    peak traced memory {peak / 2**20:8.1f} MiB")

    # 3. N = 20,000 memory
    if not args.quick:
        n_rob = 20000
        p = rng.uniform(0, 2000, (n_rob, 2))
        obstacles = rng.uniform(0, 2000, (10, 2))
        safe = rng.uniform(10, 30, 10)
        holder: dict[str, float] = {}

        def big() -> None:
            t = time.perf_counter()
            nsb_velocity(p, force, d, obstacles=obstacles, safe_distances=safe, goal=goal,
                         goal_tolerance=5.0, k_vo=-1.0, k_vg=0.02)  # fmt: skip
            holder["t"] = time.perf_counter() - t

        peak = _peak(big)
        print(f"[3] N = {n_rob}, 2-D, one full NSB evaluation with 10 obstacles")
        print(f"    time {holder['t']:.2f} s (under tracemalloc)")
        print(f"    peak traced memory {peak / 2**20:8.1f} MiB  (target <= 2048 MiB)")

        from fuzzynsb.swarm.scenario import load_scenario
        from fuzzynsb.swarm.simulate import simulate

        sc = load_scenario(
            ROOT / "examples" / "aggregation.yaml",
            overrides=[
                f"robots.count={n_rob}",
                "robots.init.box=[[0, 0], [3000, 3000]]",
                "time.steps=2",
                "time.dt=1.0e-4",
            ],
        )
        t = time.perf_counter()
        peak = _peak(lambda: simulate(sc))
        print(f"[4] N = {n_rob}, 2-D, simulate() of examples/aggregation.yaml, 2 steps")
        print(f"    time {time.perf_counter() - t:.2f} s (under tracemalloc)")
        print(f"    peak traced memory {peak / 2**20:8.1f} MiB  (target <= 2048 MiB)")
    print(f"    process max RSS    {_rss_mib():8.1f} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
