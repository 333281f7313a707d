"""A whole sweep: expand the grid, run what is missing, write the tables.

:func:`run_sweep` is what ``fuzzynsb sweep`` does before its plots: the points of the spec
(:func:`fuzzynsb.sweep.points.expand`, once :func:`check_sweep` has built every grid value's
design or scenario), those not yet stored under ``out/points`` computed by
:func:`fuzzynsb.sweep.runner.run_jobs`, then ``out/results.csv`` and ``out/results.jsonl``
written atomically -- also when the run is interrupted, with the points that finished (and
``status: missing`` for the others), before the interrupt is raised again.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from fuzzynsb.io.atomic import check_output, write_text
from fuzzynsb.sweep.points import PointJob, expand, probes
from fuzzynsb.sweep.results import csv_text, jsonl_text, table
from fuzzynsb.sweep.runner import CONNECT_TIMEOUT, RunSummary, run_jobs, scheduler_session
from fuzzynsb.sweep.spec import SweepSpec
from fuzzynsb.sweep.store import PointStore
from fuzzynsb.sweep.tasks import check_point, run_point

__all__ = ["SweepResult", "check_sweep", "run_sweep", "write_tables"]


@dataclass(frozen=True)
class SweepResult:
    """A finished sweep.

    What :func:`run_sweep` returns; the rows are also in ``results.csv``.

    Attributes
    ----------
    status:
        ``"ok"`` (every point computed without error) or ``"failed"`` (some point failed; its
        row has the error).
    keys:
        The grid keys (the first columns).
    head, rows:
        The results table (:func:`fuzzynsb.sweep.results.table`).
    total, computed, reused, failed:
        Points in all, computed now, found in the store, failed.
    """

    status: Literal["ok", "failed"]
    keys: tuple[str, ...]
    head: tuple[str, ...] = field(repr=False)
    rows: tuple[dict[str, Any], ...] = field(repr=False)
    total: int
    computed: int
    reused: int
    failed: int

    def summary(self) -> dict[str, Any]:
        """``{"status", "points", "computed", "reused", "failed"}`` (``--json``)."""
        counts = {name: getattr(self, name) for name in ("computed", "reused", "failed")}
        return {"status": self.status, "points": self.total, **counts}


def _keys(jobs: list[PointJob], spec: SweepSpec) -> tuple[str, ...]:
    return tuple(k for k, _ in jobs[0].values) if jobs else tuple(a.key for a in spec.axes)


def write_tables(
    out: Path, spec: SweepSpec, jobs: list[PointJob], store: PointStore
) -> tuple[list[str], list[dict[str, Any]]]:
    """Write ``results.csv`` and ``results.jsonl`` from the rows in ``store``."""
    head, rows = table(
        _keys(jobs, spec), spec.task, [(dict(j.values), store.load(j.key)) for j in jobs]
    )
    write_text(out / "results.csv", csv_text(head, rows))
    write_text(out / "results.jsonl", jsonl_text(head, rows))
    return head, rows


def check_sweep(spec: SweepSpec) -> None:
    """Build, without computing, every point of :func:`~fuzzynsb.sweep.points.probes`: the
    base design or scenario with every grid value (``simulate``: every size, against the
    limits of ``fuzzynsb simulate``).

    Raises
    ------
    InputError
        The first problem, naming its point, file, line and key.
    """
    seen: set[tuple[Any, ...]] = set()
    for job in probes(spec):
        sig: tuple[Any, ...] = (job.rules, job.design_edits, job.distance)
        if spec.task == "simulate":
            sig += (job.overrides, job.robots, job.dim)
        if sig not in seen:
            seen.add(sig)
            check_point(job)


def run_sweep(
    spec: SweepSpec,
    out: str | Path,
    *,
    workers: int = 1,
    scheduler: Any = None,
    connect_timeout: float = CONNECT_TIMEOUT,
    retry_failed: bool = False,
    on_row: Callable[[Mapping[str, Any], bool], None] | None = None,
) -> SweepResult:
    """Run ``spec`` into the folder ``out`` (see the module docstring).

    Before any point runs: ``out`` is checked (:func:`fuzzynsb.io.atomic.check_output`), the
    spec's designs and scenarios are built for every grid value (:func:`check_sweep`) and the
    scheduler, if any, is reached (:func:`fuzzynsb.sweep.runner.scheduler_session`); a problem
    there raises before anything is written.

    Parameters
    ----------
    spec:
        The sweep (:func:`fuzzynsb.sweep.spec.load_sweep`).
    out:
        The output folder (created if needed; its ``points/`` are reused).
    workers, scheduler, retry_failed, on_row:
        As for :func:`fuzzynsb.sweep.runner.run_jobs`.
    connect_timeout:
        Seconds the scheduler has to answer (connection and handshake).

    Raises
    ------
    InputError
        An output folder that cannot be written, an invalid point, an unreachable scheduler.
    KeyboardInterrupt
        After the tables of what finished are written.
    """
    folder = Path(out)
    check_output(folder, key="--out", kind="folder")
    check_output(folder / "points", key="--out", kind="folder")
    check_sweep(spec)
    jobs = expand(spec)
    with contextlib.ExitStack() as stack:
        client = scheduler
        if isinstance(scheduler, str):
            client = stack.enter_context(scheduler_session(scheduler, timeout=connect_timeout))
        store = PointStore(folder)
        summary: RunSummary | None = None
        try:
            summary = run_jobs(
                jobs,
                run_point,
                store=store,
                workers=workers,
                scheduler=client,
                retry_failed=retry_failed,
                on_row=on_row,
            )
        finally:
            head, rows = write_tables(folder, spec, jobs, store)
    return SweepResult(
        status="failed" if summary.failed else "ok",
        keys=_keys(jobs, spec),
        head=tuple(head),
        rows=tuple(rows),
        total=summary.total,
        computed=summary.computed,
        reused=summary.reused,
        failed=summary.failed,
    )
