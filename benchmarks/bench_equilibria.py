"""Benchmark: the worst-equilibrium search against simulations to convergence, same run.

For each ``N`` (default 10, 30, 100, in 2-D) it times
:func:`fuzzynsb.theory.equilibria.find_equilibria` with its default count budgets, then the
simulation search :func:`fuzzynsb.theory.simulation.simulate_starts` (eq. (8) integrated from
adversarial then random starts until the largest speed is below ``1e-6 d``) with a comparable
budget: as many runs as the equilibrium search tried seeds (the default steps per run), and a
wall-clock cap so large (``--cap`` s) that normally only the run count stops it. It prints
both times, their ratio (simulation / equilibria) and the widest radius each found: the
equilibrium search's widest equilibrium and widest *stable* one, and the simulations' widest
converged final state.

Run from the repository root::

    python benchmarks/bench_equilibria.py [--robots 10 30 100] [--dim 2] [--design paper]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

from fuzzynsb.fuzzy.design import load_design
from fuzzynsb.theory.counts import Counts
from fuzzynsb.theory.equilibria import find_equilibria
from fuzzynsb.theory.results import SearchBudget
from fuzzynsb.theory.simulation import simulate_starts

__all__ = ["main"]

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main(argv: list[str] | None = None) -> int:
    """Print one line per ``N``: times, ratio and the widest radius of each search."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, nargs="+", default=[10, 30, 100])
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--design", default="paper", help="name of a design in examples/")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cap", type=float, default=1200.0, help="wall-clock cap of the simulations")
    args = ap.parse_args(argv)
    design = load_design(EXAMPLES / f"{args.design}.yaml")
    print(
        f"{'N':>4} {'dim':>3} {'seeds':>5} {'found':>5} {'equilibria s':>12} {'R worst':>9} "
        f"{'stable':>6} {'R stable':>9} {'runs':>4} {'conv':>4} {'simulate s':>10} "
        f"{'R sim':>9} {'ratio':>7}"
    )
    for n in args.robots:
        t0 = time.perf_counter()
        res = find_equilibria(design, robots=n, dim=args.dim, seed=args.seed)
        t_eq = time.perf_counter() - t0
        t0 = time.perf_counter()
        obs = simulate_starts(
            design,
            n,
            args.dim,
            budget=SearchBudget(Counts(runs=res.starts), seed=args.seed, seconds=args.cap),
        ).observations
        t_sim = time.perf_counter() - t0
        converged = [o for o in obs if o.converged]
        r_sim = max((o.final["max_radius"] for o in converged), default=math.nan)
        r_stable = res.worst_stable_radius if res.worst_stable_radius is not None else math.nan
        print(
            f"{n:>4} {args.dim:>3} {res.starts:>5} {res.found:>5} {t_eq:>12.2f} "
            f"{res.worst_radius:>9.4f} {res.stable!s:>6} {r_stable:>9.4f} {len(obs):>4} "
            f"{len(converged):>4} {t_sim:>10.2f} {r_sim:>9.4f} {t_sim / t_eq:>7.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
