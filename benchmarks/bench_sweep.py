"""Benchmark the speed-up of a sweep on 2 worker processes over 1, in one run.

Run from the repository root::

    python benchmarks/bench_sweep.py            # 8 certify points (about a minute on 1 core)
    python benchmarks/bench_sweep.py --points 4 # fewer points

The sweep is CPU-bound: ``certify`` points (the certified radius, its exact check, the V-based
bound and the eventual radius) of ``examples/strong.yaml`` for several swarm sizes. It is run
into fresh folders three ways in the same process -- in this process (``--workers 1``), on two
local worker processes (``--workers 2``) and on a local Dask cluster of two worker processes
(started before the clock starts) -- and reports each wall-clock time, the speed-up over the
in-process run, the mean wall-clock seconds of one point inside its worker (``point s``), how
many points were in progress on average (``busy``: their summed times over the wall-clock
time), and whether the three tables agree (every column but the timings). The ideal
speed-up on two free cores is 2; the start of the worker processes (the fork server importing
the toolkit) and the longest single point bound it from above. On a loaded machine the ratio
says how many of the two cores the sweep actually got: ``busy`` near 2 with ``point s``
doubled means two points ran at once, each on half a core.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from distributed import LocalCluster  # noqa: E402

from fuzzynsb.sweep.spec import load_sweep  # noqa: E402
from fuzzynsb.sweep.study import SweepResult, run_sweep  # noqa: E402

__all__ = ["main"]


def _timeless(result: SweepResult) -> list[dict[str, Any]]:
    return [{k: v for k, v in r.items() if k != "elapsed"} for r in result.rows]


def _timed(spec: Any, out: Path, **kw: Any) -> tuple[float, SweepResult]:
    t0 = time.perf_counter()
    result = run_sweep(spec, out, **kw)
    return time.perf_counter() - t0, result


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table; return 0 if the tables agree."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=8, help="certify points (swarm sizes)")
    args = ap.parse_args(argv)
    sizes = [3 + k for k in range(args.points)]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        sweep = folder / "sweep.yaml"
        sweep.write_text(
            f"task: certify\nrules: {ROOT / 'examples' / 'strong.yaml'}\n"
            f"grid:\n  robots: {sizes}\n",
            encoding="utf-8",
        )
        spec = load_sweep(sweep)
        print(f"{len(sizes)} certify points (N = {sizes[0]}..{sizes[-1]}), cores: {os.cpu_count()}")
        t1, one = _timed(spec, folder / "one", workers=1)
        t2, two = _timed(spec, folder / "two", workers=2)
        rows = [("in process (1 worker)", t1, one), ("2 local processes", t2, two)]
        two_workers = {"n_workers": 2, "threads_per_worker": 1}
        with LocalCluster(host="127.0.0.1", dashboard_address=None, **two_workers) as cluster:
            t3, three = _timed(spec, folder / "dask", scheduler=cluster.scheduler_address)
        rows.append(("Dask, 2 worker processes (cluster running)", t3, three))
        same = all(_timeless(r) == _timeless(one) for _, _, r in rows)
        print(f"{'run':<44} {'seconds':>8} {'speed-up':>9} {'point s':>8} {'busy':>5}")
        for name, t, r in rows:
            work = sum(float(x["elapsed"]) for x in r.rows)
            print(f"{name:<44} {t:8.2f} {t1 / t:9.2f} {work / len(r.rows):8.2f} {work / t:5.2f}")
        print(f"tables identical (timings aside): {same}")
        print(f"load average at the end: {os.getloadavg()[0]:.1f}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
