"""Run the points of a sweep: in this process, in local processes, or on a Dask cluster.

:func:`run_jobs` takes the points (anything with a content-hash ``key``), skips those whose
result is already stored, computes the rest with ``compute`` and stores each row the moment it
arrives, so nothing that finished is lost:

* ``workers=1`` and no scheduler: in this process, one after the other;
* ``workers=K``: ``K`` local processes (:class:`concurrent.futures.ProcessPoolExecutor`,
  started from a fork server that has imported the toolkit, or with ``spawn`` where there is
  none). No server, no open port, nothing to install beyond the toolkit, and it starts in a
  second; a worker that dies breaks the pool, which is started again for the points that
  were lost (each is tried three times before it is recorded as failed);
* ``scheduler="tcp://HOST:PORT"``: an existing ``dask.distributed`` cluster (:class:`Client`).
  Dask reschedules the points of a worker that dies; a point that kills workers three times
  (``KilledWorker``) is recorded as failed.

Every path runs the same ``compute`` on the same points, so the rows are the same; only the
timings differ. Ctrl-C (:class:`KeyboardInterrupt`) cancels what is running (local workers are
terminated, Dask futures cancelled) and is raised again after the rows that finished are
stored.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from multiprocessing.context import BaseContext
from typing import Any, Protocol

from fuzzynsb.errors import InputError
from fuzzynsb.sweep.store import PointStore

__all__ = ["CONNECT_TIMEOUT", "LOCAL_ATTEMPTS", "Keyed", "RunSummary", "run_jobs"]

#: Tries of one point on local processes before a dying worker counts as its failure.
LOCAL_ATTEMPTS = 3
#: Modules the local worker processes import before the first point.
PRELOAD: tuple[str, ...] = ("fuzzynsb.sweep.tasks",)
#: Seconds to wait for a Dask scheduler to answer.
CONNECT_TIMEOUT = 20

Row = dict[str, Any]


class Keyed(Protocol):
    """A point: its content hash names its stored row."""

    @property
    def key(self) -> str:
        """The content hash."""
        ...


@dataclass(frozen=True)
class RunSummary:
    """What a run did.

    Attributes
    ----------
    rows:
        The row of every point, in the order of the points given (``None``: not finished,
        after an interrupt).
    computed, reused, failed:
        Points computed now, found in the store, and failed (computed now or stored).
    """

    rows: tuple[Row | None, ...] = field(repr=False)
    computed: int
    reused: int
    failed: int

    @property
    def total(self) -> int:
        """Number of points."""
        return len(self.rows)


def _ignore_sigint() -> None:  # pragma: no cover - runs in the worker processes
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _failed(job: Keyed, error: str) -> Row:
    return {"key": job.key, "status": "failed", "error": error, "elapsed": None, "result": None}


def _local(
    jobs: Sequence[Keyed], compute: Callable[[Any], Row], workers: int
) -> Iterable[tuple[int, Row]]:
    """``(position, row)`` as each point finishes, on ``workers`` processes."""
    todo = dict(enumerate(jobs))
    attempts = dict.fromkeys(todo, 0)
    ctx = _context()
    while todo:
        pool = ProcessPoolExecutor(
            max_workers=min(workers, len(todo)), mp_context=ctx, initializer=_ignore_sigint
        )
        try:
            running: dict[Future[Row], int] = {pool.submit(compute, j): i for i, j in todo.items()}
            while running:
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for fut in done:
                    i = running.pop(fut)
                    try:
                        row = fut.result()
                    except BrokenProcessPool:
                        attempts[i] += 1
                        if attempts[i] < LOCAL_ATTEMPTS:
                            continue  # tried again in a new pool
                        row = _failed(todo[i], "a worker process died on this point")
                    del todo[i]
                    yield i, row
        except BaseException:
            _terminate(pool)
            raise
        pool.shutdown(wait=True)


def _context() -> BaseContext:
    """``forkserver`` with the tasks' modules preloaded where there is one, else ``spawn``.

    Both start clean worker processes (no threads inherited from this one, unlike ``fork``);
    the fork server imports the toolkit once, so a new pool starts in a fraction of a second.
    """
    if "forkserver" in multiprocessing.get_all_start_methods():
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(list(PRELOAD))
        return ctx
    return multiprocessing.get_context("spawn")


def _terminate(pool: ProcessPoolExecutor) -> None:
    """Stop ``pool`` now: cancel what waits and end the worker processes."""
    procs = dict(getattr(pool, "_processes", None) or {})  # the executor's own workers
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs.values():
        proc.terminate()
    for proc in procs.values():
        proc.join(timeout=5)


def _connect(client: Any, address: str) -> Any:
    """A client of the scheduler at ``address``; an unreachable one is an input error."""
    try:
        return client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(
            f"cannot reach the Dask scheduler {address!r}: {exc}",
            key="--scheduler",
            expected="the address of a running dask scheduler, such as tcp://HOST:8786",
        ) from None


def _dask(
    jobs: Sequence[Keyed], compute: Callable[[Any], Row], scheduler: Any
) -> Iterable[tuple[int, Row]]:
    """``(position, row)`` as each point finishes on the Dask cluster at ``scheduler``."""
    from distributed import Client, as_completed

    client = scheduler if isinstance(scheduler, Client) else _connect(Client, str(scheduler))
    try:
        futures = {
            client.submit(compute, job, key=f"fuzzynsb-point-{job.key}", pure=False): i
            for i, job in enumerate(jobs)
        }
        try:
            for fut in as_completed(futures):  # type: ignore[no-untyped-call]
                i = futures[fut]
                if fut.status == "error":
                    exc = fut.exception()
                    yield i, _failed(jobs[i], f"{type(exc).__name__}: {exc}")
                else:
                    yield i, fut.result()
                fut.release()
        except BaseException:
            client.cancel(list(futures))
            raise
    finally:
        if client is not scheduler:
            client.close()


def run_jobs(
    jobs: Sequence[Keyed],
    compute: Callable[[Any], Row],
    *,
    store: PointStore | None = None,
    workers: int = 1,
    scheduler: Any = None,
    retry_failed: bool = False,
    on_row: Callable[[Mapping[str, Any], bool], None] | None = None,
) -> RunSummary:
    """Compute the points not yet in ``store`` and store each row as it arrives.

    Parameters
    ----------
    jobs:
        The points; ``compute(job)`` returns the row of one, a JSON mapping with the job's
        ``key`` and a ``status`` (``"failed"`` counts as a failure).
    compute:
        A module-level function (it is sent to other processes by reference).
    store:
        Where rows are kept (``None``: nothing is stored, everything computed).
    workers:
        Local processes (``1``: this process).
    scheduler:
        A Dask scheduler address (``tcp://HOST:PORT``) or a ``distributed.Client``; then
        ``workers`` is not used.
    retry_failed:
        Compute stored failed points again.
    on_row:
        Called with each row and whether it was computed now (``False``: reused).

    Raises
    ------
    KeyboardInterrupt
        Re-raised after the finished rows are stored.
    """
    rows: list[Row | None] = [None] * len(jobs)
    reused = 0
    pending: list[int] = []
    for i, job in enumerate(jobs):
        row = None if store is None else store.load(job.key)
        if row is not None and (row.get("status") == "ok" or not retry_failed):
            rows[i] = row
            reused += 1
            if on_row is not None:
                on_row(row, False)
        else:
            pending.append(i)
    todo = [jobs[i] for i in pending]
    if scheduler is not None:
        stream = _dask(todo, compute, scheduler)
    elif workers > 1 and len(todo) > 1:
        stream = _local(todo, compute, workers)
    else:
        stream = ((k, compute(job)) for k, job in enumerate(todo))
    computed = 0
    try:
        for k, row in stream:
            if store is not None:
                store.save(row)
            rows[pending[k]] = row
            computed += 1
            if on_row is not None:
                on_row(row, True)
    finally:  # an interrupt between two rows still stops the workers now, not at exit
        close = getattr(stream, "close", None)
        if close is not None:
            close()
    failed = sum(1 for r in rows if r is not None and r.get("status") == "failed")
    return RunSummary(rows=tuple(rows), computed=computed, reused=reused, failed=failed)
