"""``fuzzynsb sweep SWEEP.yaml --out DIR``: a parameter study, resumable, local or on Dask.

Writes into ``DIR``: ``points/<hash>.json`` (one per point, as it finishes), then
``results.csv`` and ``results.jsonl`` (also after an interrupt, with what finished),
``radius.png`` (bounds and measured radii against N, when ``robots`` is a grid key) and
``heatmap.png`` (a bound over the first two numeric grid axes with several values). With no
``--scheduler`` the points run in ``--workers`` local processes; with ``--scheduler
tcp://HOST:PORT`` on that Dask cluster. Exit codes: 0 every point computed; 1 some point failed
(its row has the error); 2 invalid input; 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from fuzzynsb.cli.commands import add_command

__all__ = ["register", "run", "write_plots"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``sweep`` subcommand."""
    p = add_command(sub, "sweep", run)
    p.add_argument("sweep", metavar="SWEEP.yaml", help="the parameter study")
    p.add_argument("--out", metavar="DIR", required=True, help="output folder (reused by reruns)")
    workers = "local worker processes (default: the number of cores; 1: this process)"
    p.add_argument("--workers", metavar="K", type=int, help=workers)
    dask = "run on this dask.distributed scheduler, e.g. tcp://10.0.0.5:8786"
    p.add_argument("--scheduler", metavar="ADDRESS", help=dask)
    p.add_argument("--retry-failed", action="store_true", help="compute stored failed points again")
    summary = "print a JSON summary (points, computed, reused, failed, files)"
    p.add_argument("--json", action="store_true", help=summary)


def _numeric_axes(keys: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> list[str]:
    out = []
    for k in keys:
        values = {r.get(k) for r in rows}
        if len(values) > 1 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in values
        ):
            out.append(k)
    return out


def write_plots(
    out: Path, keys: Sequence[str], head: Sequence[str], rows: Sequence[Mapping[str, Any]]
) -> list[Path]:
    """Write ``radius.png`` and ``heatmap.png`` where they apply; return the files written."""
    from fuzzynsb.plotting.output import save_figure
    from fuzzynsb.plotting.sweep import heatmap_figure, plot_columns, radius_figure

    written = []
    fig = radius_figure(keys, head, rows)
    if fig is not None:
        written.append(save_figure(fig, out / "radius.png"))
    axes = _numeric_axes(keys, rows)
    bounds, observed = plot_columns(head)
    columns = bounds or observed
    if len(axes) >= 2 and columns:
        heat = heatmap_figure(axes[0], axes[1], columns[0], rows)
        if heat is not None:
            written.append(save_figure(heat, out / "heatmap.png"))
    return written


def run(args: argparse.Namespace) -> int:
    """Execute ``fuzzynsb sweep``."""
    from fuzzynsb.errors import InputError
    from fuzzynsb.io.progress import Progress
    from fuzzynsb.io.validate import integer
    from fuzzynsb.sweep.points import expand
    from fuzzynsb.sweep.spec import load_sweep
    from fuzzynsb.sweep.study import run_sweep

    workers = (os.cpu_count() or 1) if args.workers is None else args.workers
    integer(workers, key="--workers", minimum=1)
    spec = load_sweep(args.sweep)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError("exists and is not a folder", key="--out", expected="an output folder")
    bar = Progress(len(expand(spec)), label="sweep", stream=sys.stderr)
    try:
        result = run_sweep(
            spec,
            out,
            workers=workers,
            scheduler=args.scheduler,
            retry_failed=bool(args.retry_failed),
            on_row=lambda _row, _now: bar.advance(),
        )
    finally:
        bar.close()
    files = [out / "results.csv", out / "results.jsonl"]
    files += write_plots(out, result.keys, result.head, result.rows)
    code = 0 if result.status == "ok" else 1
    if args.json:
        print(json.dumps({**result.summary(), "files": [str(f) for f in files]}))
        return code
    s = result.summary()
    print(
        f"fuzzynsb sweep ({spec.task}): {s['points']} points, {s['computed']} computed now, "
        f"{s['reused']} reused, {s['failed']} failed"
    )
    for row in result.rows:
        if row["status"] == "failed":
            first = str(row["error"]).splitlines()[0]
            where = ", ".join(f"{k}={row[k]}" for k in result.keys)
            print(f"  failed: {where}: {first}")
    print("written:\n" + "".join(f"  {f}\n" for f in files), end="")
    return code
