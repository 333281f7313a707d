"""Benchmark the pair field (compiled kernel, numpy path, reference loop) and one simulation step.

Run from the repository root::

    python benchmarks/bench_step.py            # sections 1-4 and 6 (a few minutes)
    python benchmarks/bench_step.py --quick    # skip N = 20,000
    python benchmarks/bench_step.py --pairs    # only 2: the pair rates (about a minute)
    python benchmarks/bench_step.py --simulate # 7: a 20,000-robot, 10-step simulate, both paths
    python benchmarks/bench_step.py --big      # 8: 100,000 robots, one field, peak memory
    python benchmarks/bench_step.py --overlap  # only the overlapping-discs experiment (~1 min)

It measures, in the same process:

1. a full NSB step (obstacle, goal and swarm tasks) at N = 200 with 10 obstacles, vectorised
   (:func:`fuzzynsb.swarm.nsb.nsb_velocity`) against the paper's algorithm as it reads -- a Python
   loop over robots and pairs, one ``numpy.linalg.pinv`` per robot (kept only here, as the
   baseline); target: at least 100x faster;
2. the pair field of eq. (8), ordered pair interactions per second (N (N - 1) per evaluation,
   whether a kernel evaluates each ordered pair or each unordered pair once) at N = 1,000,
   5,000, 20,000 (2-D) and 5,000 (3-D), with 1 and 2 threads: the symmetric kernel
   (:func:`fuzzynsb.swarm.kernel.field`, the default), the row kernel (``symmetric=False``),
   the numpy path (:func:`fuzzynsb.swarm.dynamics.numpy_pair_field`, one thread) and a plain
   reference loop (below) compiled by numba with the kernels' options and with fast math,
   and the ratios;
3. N = 20,000 in 2-D: peak memory of one full NSB velocity evaluation (target <= 2 GiB);
4. N = 20,000, a 2-step ``simulate()``;
6. the kernels' compile time: first call in a fresh process with an empty cache (cold), then
   in another fresh process with that cache (cached).

Peak memory is reported twice: the peak of Python/numpy allocations during the call
(``tracemalloc``, which does not see the compiled kernels' buffers) and the process's maximum
resident set size (``resource.getrusage``), which includes the interpreter and libraries.

With ``--overlap`` it runs the experiment behind the pseudo-inverse cut-off of
:mod:`fuzzynsb.swarm.nsb` (``docs/nsb.rst``): 150 random runs of 8 robots passing two overlapping
safe discs, with the old cut-off ``1e-3`` and the default, counting runs that had to stop (a robot
would jump farther than ``d`` in one step), the largest step and entries deeper than one step.
"""

from __future__ import annotations

import argparse
import functools
import math
import os
import resource
import subprocess
import sys
import tempfile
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
from fuzzynsb.swarm import kernel  # noqa: E402
from fuzzynsb.swarm.dynamics import numpy_pair_field  # noqa: E402
from fuzzynsb.swarm.nsb import DEFAULT_RCOND, NULL_RCOND, nsb_velocity  # noqa: E402

__all__ = ["loop_nsb_step", "main", "reference_loop"]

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


def _reference_source() -> str:
    return """
def reference_loop(p, d, lo, hi, edges, coef):
    # eq. (8) as it reads: robot i, every j != i, F by its pieces, accumulated in place
    n, dim = p.shape
    out = np.zeros((n, dim))
    for i in prange(n):
        for j in range(n):
            if j != i:
                s = 0.0
                for k in range(dim):
                    s += (p[j, k] - p[i, k]) ** 2
                s = math.sqrt(s)
                u = min(max(s - d, lo), hi)
                m = 0
                while m < edges.shape[0] and edges[m] < u:
                    m += 1
                f = (coef[m, 0] * u + coef[m, 1]) / (coef[m, 2] * u + coef[m, 3])
                for k in range(dim):
                    out[i, k] += f * (p[j, k] - p[i, k]) / s
    return out
"""


#: The fast-math licences a plain loop would typically be given (the kernels use none).
FAST_MATH = {"reassoc", "contract", "arcp", "nsz"}


def reference_loop(*, fast_math: bool = False) -> Callable[..., NDArray[np.float64]]:
    """The plain reference loop, compiled by numba with the kernels' options (or fast math)."""
    import numba

    scope: dict[str, Any] = {"np": np, "math": math, "prange": numba.prange}
    exec(_reference_source(), scope)  # a plain function for numba to compile
    options = dict(kernel.JIT_OPTIONS, fastmath=FAST_MATH) if fast_math else kernel.JIT_OPTIONS
    jit = numba.njit(parallel=True, **options)
    fn: Callable[..., NDArray[np.float64]] = jit(scope["reference_loop"])
    return fn


def pair_rates(design: Any, quick: bool) -> None:
    """Section 2: ordered pairs per second of the kernels, numpy path and reference loops."""
    import numba

    table = kernel.force_table(design.force)
    if table is None:
        raise SystemExit("the design has no exact pieces")
    d = design.distance
    refs = (reference_loop(), reference_loop(fast_math=True))
    rng = np.random.default_rng(2)
    cases = [(1000, 2), (5000, 2), (20000, 2), (5000, 3)]
    if quick:
        cases = [c for c in cases if c[0] < 20000]
    load = os.getloadavg()[0]
    print(f"[2] pair field, ordered pairs per second (load average {load:.1f} on "
          f"{os.cpu_count()} cores); ref: the reference loop with the kernels' options, "
          "ref-fm: with fast math; ratios against the faster reference")  # fmt: skip
    print("        N  n  thr   symmetric  row kernel  numpy path         ref      ref-fm"
          "   sym/ref  rows/ref  sym/rows")  # fmt: skip
    for n_rob, dim in cases:
        side = 1.5 * d * n_rob ** (1.0 / dim)
        p = rng.uniform(0, side, (n_rob, dim))
        pairs = n_rob * (n_rob - 1)
        args = (d, table.lo, table.hi, table.edges, table.coef)
        for ref in refs:
            ref(p[:50], *args)  # compile outside the timing
        sym = functools.partial(kernel.field, p, table, d)
        rows = functools.partial(kernel.field, p, table, d, symmetric=False)
        sym(), rows()  # load both builds outside the timing
        t_np = _best(functools.partial(numpy_pair_field, p, design.force, d), 2)
        for threads in (1, 2):
            numba.set_num_threads(min(threads, kernel.max_threads()))
            t_s, t_k = _best(sym, 3), _best(rows, 3)
            t_r = [_best(functools.partial(ref, p, *args), 2) for ref in refs]
            v, _ = sym()
            diff = float(np.abs(v - refs[0](p, *args)).max() / np.abs(v).max())
            best = min(t_r)
            print(f"    {n_rob:5d}  {dim}  {threads:3d}  {pairs / t_s:10.3g}  {pairs / t_k:10.3g}"
                  f"  {pairs / t_np:10.3g}  {pairs / t_r[0]:10.3g}  {pairs / t_r[1]:10.3g}"
                  f"  {best / t_s:8.2f}  {best / t_k:8.2f}  {t_k / t_s:8.2f}"
                  f"   (max |sym - ref| / max |v| {diff:.1e})")  # fmt: skip
    numba.set_num_threads(kernel.max_threads())


def compile_times() -> None:
    """Section 6: first call of the kernels in fresh processes, cold and cached."""
    code = (
        "import time, numpy as np\n"
        "t = time.perf_counter()\n"
        "from fuzzynsb.fuzzy.design import load_design\n"
        "from fuzzynsb.swarm.dynamics import pair_field\n"
        f"d = load_design({str(ROOT / 'examples' / 'paper.yaml')!r})\n"
        "t1 = time.perf_counter()\n"
        "pair_field(np.random.default_rng(0).uniform(0, 100, (600, 2)), d.force, 10.0)\n"
        "print(f'{t1 - t:.2f} {time.perf_counter() - t1:.2f}')\n"
    )
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(ROOT))
        print("[6] first pair_field call in a fresh process (import s, first call s)")
        for label in ("cold (empty cache)", "cached"):
            out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                 text=True, check=True)  # fmt: skip
            imp, first = out.stdout.split()
            print(f"    {label:20s} import {imp} s, first call {first} s")


def _scenario(n_rob: int, steps: int) -> Any:
    from fuzzynsb.swarm.scenario import load_scenario

    side = 3000 * (n_rob / 20000) ** 0.5
    return load_scenario(
        ROOT / "examples" / "aggregation.yaml",
        overrides=[
            f"robots.count={n_rob}",
            f"robots.init.box=[[0, 0], [{side:g}, {side:g}]]",
            f"time.steps={steps}",
            "time.dt=1.0e-4",
            f"time.save_every={steps}",
        ],
    )


def _warm_up() -> None:
    """Load (or compile) both builds of the field kernel outside any timing."""
    design = load_design(ROOT / "examples" / "paper.yaml")
    table = kernel.force_table(design.force)
    if table is None:
        raise SystemExit("paper.yaml has no exact pieces")
    rng = np.random.default_rng(0)
    kernel.field(rng.uniform(0, 100, (50, 2)), table, design.distance)
    kernel.field(rng.uniform(0, 1000, (1000, 2)), table, design.distance)


def simulate_20000() -> int:
    """Section 7: a 20,000-robot, 10-step simulate, numpy path first, then the kernel."""
    from fuzzynsb.swarm.simulate import simulate

    sc = _scenario(20000, 10)
    print(f"[7] N = 20000, 2-D, simulate() 10 steps (load average {os.getloadavg()[0]:.1f})")
    real = kernel.force_table
    kernel.force_table = lambda force: None  # the numpy path
    try:
        t, c = time.perf_counter(), time.process_time()
        slow = simulate(sc)
        t_np, c_np = time.perf_counter() - t, time.process_time() - c
    finally:
        kernel.force_table = real
    print(f"    numpy path {t_np:8.2f} s (CPU {c_np:.2f} s)   max RSS so far {_rss_mib():8.1f} MiB")
    _warm_up()
    t, c = time.perf_counter(), time.process_time()
    fast = simulate(sc)
    t_k, c_k = time.perf_counter() - t, time.process_time() - c
    diff = float(np.abs(fast.final_positions - slow.final_positions).max())
    print(f"    kernel     {t_k:8.2f} s (CPU {c_k:.2f} s)   ratio {t_np / t_k:.1f} x   "
          f"max |difference| {diff:.1e}")  # fmt: skip
    print(f"    process max RSS {_rss_mib():8.1f} MiB")
    return 0


def big_step() -> int:
    """Section 8: 100,000 robots in 2-D, one evaluation of the field (an Euler step's work)."""
    from fuzzynsb.swarm.dynamics import pair_field

    design = load_design(ROOT / "examples" / "paper.yaml")
    _warm_up()
    print(f"[8] N = 100000, 2-D (load average {os.getloadavg()[0]:.1f}); RSS after imports "
          f"{_rss_mib():.1f} MiB")  # fmt: skip
    p = _scenario(100000, 1).initial_positions()
    t, c = time.perf_counter(), time.process_time()
    _, smin = pair_field(p, design.force, design.distance)
    print(f"    one pair field  {time.perf_counter() - t:8.2f} s (CPU {time.process_time() - c:.2f}"
          f" s, {100000 * 99999:.3g} ordered pairs), smallest distance {smin:.3g}")  # fmt: skip
    print(f"    process max RSS {_rss_mib():8.1f} MiB (an N x N float64 array: "
          f"{100000**2 * 8 / 2**30:.0f} GiB)")  # fmt: skip
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip N = 20,000")
    ap.add_argument("--overlap", action="store_true", help="only the overlapping-discs experiment")
    ap.add_argument("--simulate", action="store_true", help="only the 20,000-robot simulate")
    ap.add_argument("--big", action="store_true", help="only 100,000 robots for one step")
    ap.add_argument("--pairs", action="store_true", help="only the pair rates (section 2)")
    args = ap.parse_args(argv)
    if args.pairs:
        pair_rates(load_design(ROOT / "examples" / "paper.yaml"), args.quick)
        return 0
    if args.overlap:
        return overlap_experiment()
    if args.simulate:
        return simulate_20000()
    if args.big:
        return big_step()
    design = load_design(ROOT / "examples" / "paper.yaml")
    force: Force = design.force
    d = design.distance
    table = kernel.force_table(force)
    if table is None:  # pragma: no cover - paper.yaml has exact pieces
        raise SystemExit("paper.yaml has no exact pieces")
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

    # 2. the pair field: kernel, numpy path, reference loop
    pair_rates(design, args.quick)
    sub = rng.uniform(0, 500, (150, 2))
    t_sub_loop = _best(
        lambda: loop_nsb_step(sub, force_scalar, d, np.zeros((0, 2)), np.zeros(0), sub[0], 1e300,
                              0.0, 0.0),
        1,
    )  # fmt: skip
    print(f"    per-robot Python loop (N = 150) {150 * 149 / t_sub_loop:.3g} pairs/s")
    p = rng.uniform(0, 500, (5000, 2))
    peak = _peak(lambda: kernel.field(p, table, d))
    print(f"    N = 5000 kernel: peak traced memory {peak / 2**20:8.2f} MiB")
    compile_times()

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
