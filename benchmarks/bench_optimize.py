"""Benchmark ``fuzzynsb optimize`` for N = 30, Nf = 3 (target: <= 60 s on this machine).

Prints the wall time of :func:`fuzzynsb.optimize.search.optimize_design` (certification of the input
and of the result included) on ``examples/paper.yaml`` and ``examples/strong.yaml`` and its
ratio to a baseline measured in the same run: one ``certify_radius`` call (plus
``check_certificate``) on the same design and N. Also prints R* before/after.

Run: ``PYTHONPATH=. python benchmarks/bench_optimize.py [--robots 30] [--repeat 3]``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from pathlib import Path

from fuzzynsb.bounds import certify_radius, check_certificate
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.optimize.options import OptimizeOptions
from fuzzynsb.optimize.search import optimize_design

__all__ = ["main"]

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
TARGET_SECONDS = 60.0


def _best(fn: Callable[[], object], repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> int:
    """Run the benchmark and print one line per design; exit 1 if over the target."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--robots", type=int, default=30)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    worst = 0.0
    for name in ("paper.yaml", "strong.yaml"):
        design = load_design(EXAMPLES / name)
        n = args.robots

        def baseline(design: Design = design, n: int = n) -> None:
            cert = certify_radius(design, robots=n)
            check_certificate(cert, design)

        t_base = _best(baseline, args.repeat)
        result = optimize_design(design, options=OptimizeOptions(robots=n))

        def run(design: Design = design, n: int = n) -> None:
            optimize_design(design, options=OptimizeOptions(robots=n))

        t_opt = _best(run, args.repeat)
        worst = max(worst, t_opt)
        after = result.after.bound if result.after is not None else None
        print(
            f"{name:12s} N={n} Nf={design.nf}: optimize {t_opt:.3f} s "
            f"(target <= {TARGET_SECONDS:g} s; {t_opt / t_base:.1f}x one certify_radius call "
            f"= {t_base * 1000:.1f} ms); {result.solves} LPs, solver {result.solver_time:.3f} s; "
            f"R* {result.before.bound:.6g} -> {after if after is None else f'{after:.6g}'} "
            f"[{result.status}]"
        )
    print(f"worst: {worst:.3f} s ({'within' if worst <= TARGET_SECONDS else 'OVER'} target)")
    return 0 if worst <= TARGET_SECONDS else 1


if __name__ == "__main__":
    raise SystemExit(main())
