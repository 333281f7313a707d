"""The README's table of ``fuzzynsb verify examples/paper.yaml``, regenerated from the command.

It runs ``fuzzynsb verify RULES --json`` (the default table: N = 2, 5, 10, 20, 30, 50, 100 in
the plane, seed 0, the default counts) in process and prints the README's markdown table: the
paper's sigma, its verdict under the three readings, the certified R*, the widest converged
radius the search observed and their ratio. The falsification search stops on counts, so the
table is the same on any machine; the machine, the date and the seconds are printed after it
for the record, not for the table.

Run from the repository root::

    python benchmarks/verify_table.py [RULES] [--dim 2] [--seed 0]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import platform
import time
from datetime import date
from typing import Any

from fuzzynsb.cli import main as fuzzynsb

__all__ = ["main", "markdown"]

READING_NAMES = {"sum_sq": "Σ‖e‖²", "max_radius": "max radius", "diameter": "diameter"}


def _verdict(readings: dict[str, dict[str, Any]]) -> str:
    falsified = [name for name, v in readings.items() if v["status"] == "falsified"]
    if not falsified:
        return "not falsified"
    if len(falsified) == len(readings):
        return "all three falsified"
    return " and ".join(READING_NAMES[name] for name in falsified) + " falsified"


def markdown(reports: list[dict[str, Any]]) -> str:
    """The README's table from the JSON objects of ``verify --json``."""
    rows = [
        "| N | paper σ | paper's σ, 3 readings | certified R* | worst observed max radius "
        "| R*/observed |",
        "|---|---|---|---|---|---|",
    ]
    for r in reports:
        paper, corrected, observed = r["paper"], r["corrected"], r["observed"]
        rows.append(
            f"| {r['robots']} | {paper['sigma']:.4g} | {_verdict(paper['readings'])} "
            f"| {corrected['bound']:.4g} | {observed['max_radius']:.4g} | {r['tightness']:.2f} |"
        )
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    """Print the table, then the machine and the time it took."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rules", nargs="?", default="examples/paper.yaml")
    ap.add_argument("--dim", default="2")
    ap.add_argument("--seed", default="0")
    args = ap.parse_args(argv)
    out = io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stdout(out):
        code = fuzzynsb(["verify", args.rules, "--json", "--dim", args.dim, "--seed", args.seed])
    seconds = time.perf_counter() - start
    reports = [json.loads(line) for line in out.getvalue().splitlines() if line.strip()]
    print(markdown(reports))
    print(
        f"\n(exit {code}; {platform.processor() or platform.machine()}, {os.cpu_count()} cores,"
        f" load {os.getloadavg()[0]:.1f}; {date.today()}; {seconds:.0f} s)"
    )
    return code


if __name__ == "__main__":
    raise SystemExit(main())
