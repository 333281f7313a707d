"""Benchmark: the bracket on the swarm's size, design x N x dimension.

For each bundled design, swarm size ``N`` and dimension ``n`` it prints the certified upper
end (the eventual radius of :func:`fuzzynsb.bounds.eventual_search.certify_eventual`, started
from the checked all-time bound :math:`R^*` of :func:`fuzzynsb.bounds.farthest.certify_radius`
or, where that is not proved, from the V-based bound), the lower end (the widest equilibrium
:func:`fuzzynsb.theory.equilibria.find_equilibria` finds in dimension ``n``), their ratio and
the seconds each took. These are the numbers of the table in ``docs/eventual.rst`` and the
README. The eventual theorem holds in every dimension, so its bound depends on ``N`` only.

Run from the repository root (several minutes for the full table)::

    python benchmarks/bench_bracket.py [--designs paper weak] [--robots 2 5 10] [--dims 1 2 3]
        [--cut-balance] [--window-width 0.05] [--max-windows 125]

With ``--cut-balance`` it also certifies (and re-checks exactly) the cut-balance bound over
equilibria of ``docs/eventual.rst`` and prints it, the ratio of the smaller certified end to
the widest equilibrium, and its seconds: in dimension 1 the bound for robots on a line (exact
pair terms), in dimensions 2 and 3 the projected one (computed once, it holds in every
dimension). ``--window-width W`` is the search's smallest window width, in units of ``d``
(``verify --window-width``), ``--max-windows K`` its largest window count
(``verify --max-windows``).
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.cutbalance import check_cut_balance
from fuzzynsb.bounds.cutbalance_search import MAX_WINDOWS, WINDOW_WIDTH, certify_cut_balance
from fuzzynsb.bounds.eventual_search import certify_eventual
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.vbound import vdot_sum_sq_bound
from fuzzynsb.fuzzy.design import load_design
from fuzzynsb.theory.equilibria import find_equilibria
from fuzzynsb.theory.verify import certified_force

__all__ = ["main"]

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
DESIGNS = ("paper", "strong", "nf2", "trapezoids", "wiggly", "weak")


def main(argv: list[str] | None = None) -> int:
    """Print one line per design, ``N`` and dimension."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", nargs="+", default=list(DESIGNS))
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 5, 10, 20, 30, 50, 100])
    ap.add_argument("--dims", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--cut-balance",
        action="store_true",
        help="also certify the cut-balance bound over equilibria (minutes per N)",
    )
    ap.add_argument(
        "--window-width",
        type=float,
        default=WINDOW_WIDTH,
        help=f"smallest window width of the cut-balance search, in units of d ({WINDOW_WIDTH})",
    )
    ap.add_argument(
        "--max-windows",
        type=int,
        default=MAX_WINDOWS,
        help=f"largest window count of the cut-balance search ({MAX_WINDOWS})",
    )
    args = ap.parse_args(argv)
    print(
        f"{'design':>10} {'N':>4} {'dim':>3} {'R*':>9} {'eventual':>9} {'start':>6} "
        f"{'worst eq':>9} {'stable':>6} {'ratio':>6} {'bound s':>7} {'search s':>8}"
        + (f" {'cut-bal':>9} {'ratio':>6} {'cut s':>7}" if args.cut_balance else "")
    )
    for name in args.designs:
        design = load_design(EXAMPLES / f"{name}.yaml")
        force, _ = certified_force(design)  # a centroid design: its certified lower envelope
        for n in args.robots:
            t0 = time.perf_counter()
            cert = certify_radius(force, robots=n)
            checked = cert.status == "proved" and check_certificate(cert, force)
            ev = certify_eventual(force, cert if checked else vdot_sum_sq_bound(force, n))
            t_bound = time.perf_counter() - t0
            r_star = f"{cert.bound:9.3f}" if checked and cert.bound is not None else f"{'-':>9}"
            bound = float(ev.bound) if ev.bound is not None else float("nan")
            start = cert if checked else vdot_sum_sq_bound(force, n)
            cuts: dict[bool, tuple[float, float]] = {}
            for line in sorted({dim == 1 for dim in args.dims} if args.cut_balance else ()):
                t0 = time.perf_counter()
                cb = certify_cut_balance(
                    force,
                    ev,
                    line=line,
                    min_width=args.window_width,
                    max_windows=args.max_windows,
                )
                t_cut = time.perf_counter() - t0
                ok = cb.bound is not None and check_cut_balance(cb, force, start, ev)
                cuts[line] = (
                    float(cb.bound) if ok and cb.bound is not None else float("nan"),
                    t_cut,
                )
            for dim in args.dims:
                cut, t_cut = cuts.get(dim == 1, (float("nan"), 0.0))
                best = bound if math.isnan(cut) else min(cut, bound)
                t0 = time.perf_counter()
                eq = find_equilibria(design, robots=n, dim=dim, seed=args.seed)
                t_eq = time.perf_counter() - t0
                print(
                    f"{name:>10} {n:>4} {dim:>3} {r_star} {bound:9.3f} "
                    f"{'R*' if checked else 'V':>6} {eq.worst_radius:9.3f} {eq.stable!s:>6} "
                    f"{bound / eq.worst_radius:6.2f} {t_bound:7.1f} {t_eq:8.1f}"
                    + (
                        f" {cut:9.3f} {best / eq.worst_radius:6.2f} {t_cut:7.1f}"
                        if args.cut_balance
                        else ""
                    ),
                    flush=True,
                )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
