"""Benchmark: time to certify R*(N), against a float baseline measured in the same run.

Baseline (named ``float-grid``): a plain numpy float evaluation of the envelope bound m_R
(``docs/certificate.rst``, Step 2) on a
400 x 400 feasible (t, s) grid at ONE radius plus its lower convex hull at N R/(N-1)
-- i.e. a single non-rigorous grid evaluation of the quantity the certificate proves
for all radii at once. The ratio printed is certificate time / baseline time.

Run from the repository root::

    python benchmarks/bench_certify.py [--robots 2 5 10 ...] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from fuzzynsb.bounds import certify_radius, check_certificate
from fuzzynsb.fuzzy.design import Design, load_design

__all__ = ["baseline_grid", "main"]


def baseline_grid(design: Design, robots: int, radius: float, *, grid: int = 400) -> float:
    """Float grid value of the lower convex hull of m_R at N R/(N-1) (not a proof)."""
    ts = np.linspace(1e-6, 2 * radius, grid)
    lam = np.linspace(0.0, 1.0, grid)
    smax = np.minimum(2 * radius, np.sqrt(2 * radius * ts))
    s = ts[:, None] + lam[None, :] * (smax - ts)[:, None]
    m = np.min(ts[:, None] * design.gain(s), axis=1)
    hull: list[tuple[float, float]] = []
    for px, py in zip(ts.tolist(), m.tolist(), strict=True):
        while len(hull) >= 2:
            (ax, ay), (bx, by) = hull[-2], hull[-1]
            if (bx - ax) * (py - ay) - (by - ay) * (px - ax) <= 0:
                hull.pop()
            else:
                break
        hull.append((px, py))
    hx, hy = zip(*hull, strict=True)
    return float(np.interp(robots * radius / (robots - 1), hx, hy))


def main(argv: list[str] | None = None) -> int:
    """Print a table of certified R*, certification time and the ratio to the baseline."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, nargs="+", default=[2, 5, 10, 20, 30, 50, 100, 1000])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--dim", type=int, default=2)
    args = ap.parse_args(argv)
    print(
        f"{'design':10} {'N':>5} {'status':>10} {'R*':>12} {'cells':>5} {'certify s':>10} "
        f"{'check s':>8} {'float-grid s':>12} {'ratio':>8}"
    )
    worst = 0.0
    # monotone piecewise-linear (paper, strong) and non-monotone linear-fractional
    # (trapezoids: the search adds bounded cells below the tail for some N)
    for name in ("paper", "strong", "trapezoids"):
        design = load_design(f"examples/{name}.yaml")
        for n in args.robots:
            best = np.inf
            cert = None
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                cert = certify_radius(design, robots=n, dim=args.dim)
                best = min(best, time.perf_counter() - t0)
            assert cert is not None
            t0 = time.perf_counter()
            ok = check_certificate(cert, design)
            t_check = time.perf_counter() - t0
            radius = cert.bound if cert.bound is not None else 30.0
            base = np.inf
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                baseline_grid(design, n, radius)
                base = min(base, time.perf_counter() - t0)
            worst = max(worst, best)
            shown = f"{cert.bound:.6f}" if cert.bound is not None else "-"
            print(
                f"{name:10} {n:>5} {cert.status:>10} {shown:>12} {len(cert.cells):>5} "
                f"{best:>10.3f} "
                f"{t_check:>8.3f} {base:>12.4f} {best / base:>8.1f}"
                + ("" if ok or cert.status != "proved" else "  CHECK FAILED")
            )
    print(f"slowest certificate: {worst:.3f} s (target <= 10 s for N <= 1000)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
