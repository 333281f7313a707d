"""``fuzzynsb reproduce``: re-run the paper's Table 1 and Figures 5–7 and write the results.

Writes into ``--out DIR`` (default ``reproduce``), each file atomically: ``table1.csv``,
``table1.md``, ``table1.json``, ``fig5.png``, ``fig6.png``, ``fig7.png`` and ``figures.json``
(the numbers behind the figures). The folder is checked before the experiments run and its
files are published together at the end (:func:`fuzzynsb.io.atomic.outputs`: nothing of a
failed or interrupted run is left). The experiments are those of
:mod:`fuzzynsb.experiments.reproduce`.
Exit codes: 0 every certified ``R*`` was proved and dominates every observed farthest radius;
1 some ``R*`` was not proved (or, a bug, an observed radius exceeds it); 2 invalid input.
"""

from __future__ import annotations

import argparse
import csv
import io
import sys
import time
from pathlib import Path
from typing import Any

from fuzzynsb.cli.commands import add_command
from fuzzynsb.io.atomic import check_output, outputs
from fuzzynsb.io.jsontext import json_text

__all__ = ["OUTPUT_FILES", "register", "run"]

#: Files written into ``--out``.
OUTPUT_FILES: tuple[str, ...] = (
    "table1.csv",
    "table1.md",
    "table1.json",
    "fig5.png",
    "fig6.png",
    "fig7.png",
    "figures.json",
)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``reproduce`` subcommand."""
    p = add_command(sub, "reproduce", run)
    p.add_argument(
        "--out",
        metavar="DIR",
        default="reproduce",
        help="output folder (default: %(default)s)",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="reduced run: 2 seeds, a smaller field, fewer steps and a 2 x 2 gain grid",
    )
    p.add_argument(
        "--rules",
        metavar="RULES.yaml",
        help="use this design instead of the bundled one (examples/paper.yaml)",
    )
    p.add_argument(
        "--json", action="store_true", help="print a JSON summary (files, status, table)"
    )


def _csv_text(rows: list[list[str]]) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerows(rows)
    return buf.getvalue()


def run(args: argparse.Namespace) -> int:
    """Run the experiments, write the files, print a summary; return the exit code."""
    import fuzzynsb.experiments as rp
    from fuzzynsb.experiments.reproduce import reproduce
    from fuzzynsb.io.atomic import write_json, write_text
    from fuzzynsb.io.progress import Progress
    from fuzzynsb.plotting.output import save_figure
    from fuzzynsb.plotting.paper import figure5, figure6, figure7

    start = time.monotonic()
    check_output(args.out, key="--out", kind="folder")
    design = None
    if args.rules is not None:
        from fuzzynsb.fuzzy.design import load_design

        design = load_design(args.rules)
    options = rp.default_options(quick=bool(args.quick))
    bar = Progress(rp.plan_size(options), label="reproduce")
    try:
        result = reproduce(options=options, design=design, progress=bar.advance)
    finally:
        bar.close()
    out = Path(args.out)
    table = result.table.to_dict()
    table["options"] = options.to_dict()
    with outputs() as pub:
        stage = pub.directory(out, key="--out")
        write_text(stage / "table1.csv", _csv_text(rp.table1_csv_rows(result.table)))
        write_text(stage / "table1.md", rp.markdown_table(table))
        write_json(stage / "table1.json", table)
        save_figure(figure5(result.fig5), stage / "fig5.png")
        save_figure(figure6(result.fig6), stage / "fig6.png")
        save_figure(figure7(result.fig7), stage / "fig7.png")
        write_json(stage / "figures.json", rp.figures_dict(result.fig5, result.fig6, result.fig7))
    elapsed = time.monotonic() - start
    files = [str(out / name) for name in OUTPUT_FILES]
    code = 0 if result.status == "ok" else 1
    if args.json:
        summary: dict[str, Any] = {
            "status": result.status,
            "quick": options.quick,
            "elapsed_seconds": round(elapsed, 2),
            "files": files,
            "table1": table,
        }
        print(json_text(summary))
        return code
    stream = sys.stdout
    kind = "quick run" if options.quick else "full run"
    stream.write(f"fuzzynsb reproduce ({kind}, {elapsed:.1f} s): status {result.status}\n\n")
    stream.write(rp.markdown_table(table))
    stream.write("\nwritten:\n" + "".join(f"  {f}\n" for f in files))
    return code
