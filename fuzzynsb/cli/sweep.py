"""``fuzzynsb sweep SWEEP.yaml --out DIR``: a parameter study, resumable, local or on Dask.

Writes into ``DIR``: ``points/<hash>.json`` (one per point, as it finishes), then
``results.csv`` and ``results.jsonl`` (also after an interrupt, with what finished),
``radius.png`` (bounds and measured radii against N, when ``robots`` is a grid key) and
``heatmap.png`` (a bound over the first two numeric grid axes with several values). With no
``--scheduler`` the points run in ``--workers`` local processes; with ``--scheduler
tcp://HOST:PORT`` on that Dask cluster. Everything is checked before the first point runs: the
options, ``--out`` (:func:`fuzzynsb.io.atomic.check_output`), the spec and its limits, every
grid value's design or scenario, and the scheduler (it must answer within
``--connect-timeout`` seconds); when no point could run nothing is written. A stored point
that is corrupt is one warning line (``fuzzynsb sweep: warning: ...``) and is computed again.
Exit codes: 0 every point computed; 1 some point failed (its row has the error); 2 invalid
input, or a scheduler that went away (the finished points stay stored: a rerun resumes); 130
interrupted.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TextIO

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
    wait = "seconds the scheduler has to answer: connection and handshake (default 20)"
    p.add_argument("--connect-timeout", metavar="SECONDS", type=float, help=wait)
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


#: Most local worker processes (``--workers``).
MAX_WORKERS = 1024


def _warn_line(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    """A warning as one line on stderr: ``fuzzynsb sweep: warning: ...``."""
    text = " ".join(str(message).split())
    print(f"fuzzynsb sweep: warning: {text}", file=sys.stderr)


def run(args: argparse.Namespace) -> int:
    """Execute ``fuzzynsb sweep``."""
    from fuzzynsb.io.atomic import check_output
    from fuzzynsb.io.progress import Progress
    from fuzzynsb.io.validate import integer, number
    from fuzzynsb.sweep.runner import CONNECT_TIMEOUT, check_address
    from fuzzynsb.sweep.spec import load_sweep, point_count
    from fuzzynsb.sweep.store import CorruptPointWarning
    from fuzzynsb.sweep.study import run_sweep

    workers = (os.cpu_count() or 1) if args.workers is None else args.workers
    integer(workers, key="--workers", minimum=1, maximum=MAX_WORKERS)
    timeout: float = CONNECT_TIMEOUT
    if args.connect_timeout is not None:
        timeout = number(args.connect_timeout, key="--connect-timeout", above=0, below=3600)
    if args.scheduler is not None:
        check_address(args.scheduler)
    out = check_output(args.out, key="--out", kind="folder")
    spec = load_sweep(args.sweep)
    bar = Progress(point_count(spec), label="sweep", stream=sys.stderr)
    with warnings.catch_warnings():
        warnings.simplefilter("always", CorruptPointWarning)
        warnings.showwarning = _warn_line
        try:
            result = run_sweep(
                spec,
                out,
                workers=workers,
                scheduler=args.scheduler,
                connect_timeout=timeout,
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
