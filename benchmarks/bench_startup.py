"""Benchmark: how long each command takes to start, against ``python -c "import numpy"``.

Each command runs in a fresh interpreter ``--repeat`` times (default 5), interleaved with the
baseline ``python -c "import numpy"`` in the same run, and the medians are compared: the table
gives each command's median wall time, its difference from the baseline's median and the peak
resident memory of its last run. The machine is shared and noisy, so the difference to a
baseline measured in the same run is what means something, not the absolute time. The first
simulation after an install compiles the pair kernels (numba, seconds); one warm-up run of
each command comes first, so the table is of warm starts.

Targets (docs/performance.rst): ``--help`` and ``design`` within 0.5 s of the baseline, a small
``simulate`` within 1.5 s and at most 150 MiB.

Run from the repository root::

    python benchmarks/bench_startup.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

__all__ = ["COMMANDS", "main"]

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"

#: The commands timed, by label.
COMMANDS: dict[str, list[str]] = {
    "--help": ["--help"],
    "design --help": ["design", "--help"],
    "design paper.yaml": ["design", str(EX / "paper.yaml")],
    "design gaussian.yaml": ["design", str(EX / "gaussian.yaml")],
    "convert paper.yaml -> .fis": ["convert", str(EX / "paper.yaml"), "{tmp}/p.fis"],
    "simulate 10 robots, 5 steps": [
        "simulate",
        str(EX / "aggregation.yaml"),
        "--set",
        "robots.count=10",
        "--set",
        "time.steps=5",
        "--json",
    ],
    "verify --help": ["verify", "--help"],
}


def _run(cmd: list[str], env: dict[str, str]) -> float:
    """Wall seconds of one run of ``cmd``."""
    start = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=env)
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    """Print one row per command: median, difference from the baseline, peak memory."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    base = [sys.executable, "-c", "import numpy"]
    with tempfile.TemporaryDirectory() as tmp:
        cmds = {
            k: [sys.executable, "-m", "fuzzynsb", *(a.format(tmp=tmp) for a in v)]
            for k, v in COMMANDS.items()
        }
        for cmd in cmds.values():  # warm-up: the kernels' disk cache, the OS page cache
            _run(cmd, env)
        times: dict[str, list[float]] = {k: [] for k in ["baseline", *cmds]}
        peaks: dict[str, float] = {}
        for _ in range(args.repeat):
            for label, cmd in [("baseline", base), *cmds.items()]:
                times[label].append(_run(cmd, env))
        for label, cmd in cmds.items():  # peak RSS of one run alone (ru_maxrss is a maximum)
            out = subprocess.run(
                ["/usr/bin/time", "-f", "%M", *cmd],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.PIPE,
                text=True,
                env=env,
            )
            peaks[label] = int(out.stderr.strip().splitlines()[-1]) / 1024
    base_median = statistics.median(times["baseline"])
    print(
        f"{platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f},"
        f" {date.today()}; medians of {args.repeat} runs"
    )
    print(f"{'command':<30} {'median s':>9} {'- baseline s':>13} {'peak MiB':>9}")
    baseline = 'python -c "import numpy"'
    print(f"{baseline:<30} {base_median:>9.3f} {0.0:>13.3f}")
    for label in cmds:
        med = statistics.median(times[label])
        print(f"{label:<30} {med:>9.3f} {med - base_median:>13.3f} {peaks[label]:>9.0f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
