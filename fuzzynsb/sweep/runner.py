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

Local runs leave nothing behind: the fork server starts with ``SIGINT`` ignored, and however
the run ends (normally, an error, any :class:`BaseException`) its workers are terminated, the
fork server and multiprocessing's resource tracker are ended and multiprocessing's temporary
folder is removed (the process's fork server is shared: a program that uses one of its own at
the same time should not run a local sweep beside it). Each worker ends itself when the sweep's
process has gone, however it went. A scheduler address is checked by :func:`check_address`,
and :func:`probe_scheduler` bounds the connection, handshake and first answer together by one
timeout; a scheduler lost mid-run is an :class:`~fuzzynsb.errors.InputError` naming how many
points finished (they are stored).
"""

from __future__ import annotations

import contextlib
import gc
import logging
import multiprocessing
import os
import select
import signal
import socket
import threading
import time
import traceback
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, CancelledError, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from multiprocessing.context import BaseContext
from typing import Any, Protocol

from fuzzynsb.errors import InputError
from fuzzynsb.sweep.store import PointStore

__all__ = [
    "CONNECT_TIMEOUT",
    "LOCAL_ATTEMPTS",
    "Keyed",
    "RunSummary",
    "check_address",
    "connect_scheduler",
    "probe_scheduler",
    "run_jobs",
    "scheduler_session",
]

#: Tries of one point on local processes before a dying worker counts as its failure.
LOCAL_ATTEMPTS = 3
#: Modules the local worker processes import before the first point.
PRELOAD: tuple[str, ...] = ("fuzzynsb.sweep.tasks",)
#: Seconds a Dask scheduler has to answer: connection, handshake and first request in all.
CONNECT_TIMEOUT = 20.0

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


def _watch(parent: int) -> None:  # pragma: no cover - runs in the worker processes
    """End this worker as soon as the process ``parent`` has ended."""
    try:
        fd = os.pidfd_open(parent)
    except (AttributeError, OSError):  # no pidfd (not Linux >= 5.3): poll every half second
        while True:
            time.sleep(0.5)
            try:
                os.kill(parent, 0)
            except ProcessLookupError:
                os._exit(1)
            except PermissionError:  # a process of another user took the id: ours has gone
                os._exit(1)
    select.select([fd], [], [])  # readable when the process ends
    os._exit(1)


#: The signals the pool's helpers and workers ignore: the sweep's own process handles them.
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _worker_init(parent: int) -> None:  # pragma: no cover - runs in the worker processes
    """Ignore Ctrl-C and SIGTERM (the parent stops the workers: a terminal or ``kill`` of the
    process group reaches them too) and end with the sweep's process.

    A worker's parent is the fork server, and the worker holds the fork server's and the
    resource tracker's pipes open: if the sweep's process dies without stopping them (killed,
    or a signal it does not handle), the worker ends itself, and then the helpers end too.
    """
    for sig in _STOP_SIGNALS:
        signal.signal(sig, signal.SIG_IGN)
    threading.Thread(target=_watch, args=(parent,), daemon=True, name="fuzzynsb-watch").start()


def _start_helpers(ctx: BaseContext) -> None:
    """Start the fork server (and with it the resource tracker) ignoring ``SIGINT`` and
    ``SIGTERM``.

    An ignored signal stays ignored across ``exec``: a Ctrl-C at the terminal (sent to the
    whole process group) while the fork server imports the toolkit cannot print its
    traceback, and the workers it forks inherit the ignored signal. This process ignores
    Ctrl-C for the few milliseconds the start takes.
    """
    if ctx.get_start_method() != "forkserver":
        return
    from multiprocessing import forkserver

    previous = {sig: signal.signal(sig, signal.SIG_IGN) for sig in _STOP_SIGNALS}
    try:
        forkserver.ensure_running()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _end_helpers() -> None:
    """Stop the fork server and the resource tracker, and remove multiprocessing's temporary
    folder (``$TMPDIR/pymp-*``): the command line ends with :func:`os._exit`, which skips
    multiprocessing's own clean-up at exit. The next pool starts them again."""
    from multiprocessing import forkserver, resource_tracker, util

    gc.collect()  # the pool's semaphores unregister from the tracker before it stops
    server = getattr(forkserver, "_forkserver", None)
    pid = getattr(server, "_forkserver_pid", None)
    if pid is not None:  # it may still be importing the toolkit: end it now, not after that
        with contextlib.suppress(OSError):  # (it ignores SIGTERM, see _start_helpers)
            os.kill(pid, signal.SIGKILL)
    for helper in (
        getattr(forkserver, "_forkserver", None),
        getattr(resource_tracker, "_resource_tracker", None),
    ):
        stop = getattr(helper, "_stop", None)
        if stop is not None:
            with contextlib.suppress(OSError):
                stop()
    remove = getattr(util, "_remove_temp_dir", None)
    registry = getattr(util, "_finalizer_registry", {})
    for finalizer in list(registry.values()):
        if remove is not None and getattr(finalizer, "_callback", None) is remove:
            finalizer()


def _failed(job: Keyed, error: str) -> Row:
    return {"key": job.key, "status": "failed", "error": error, "elapsed": None, "result": None}


def _local(
    jobs: Sequence[Keyed], compute: Callable[[Any], Row], workers: int
) -> Iterable[tuple[int, Row]]:
    """``(position, row)`` as each point finishes, on ``workers`` processes."""
    todo = dict(enumerate(jobs))
    attempts = dict.fromkeys(todo, 0)
    ctx = _context()
    try:
        _start_helpers(ctx)
        while todo:
            yield from _pool_run(todo, attempts, compute, workers, ctx)
    finally:  # normal end, an error, Ctrl-C, SIGTERM (a KeyboardInterrupt), SystemExit
        _end_helpers()


def _pool_run(
    todo: dict[int, Keyed],
    attempts: dict[int, int],
    compute: Callable[[Any], Row],
    workers: int,
    ctx: BaseContext,
) -> Iterable[tuple[int, Row]]:
    """One pool: run ``todo`` until it is done or the pool breaks (the rest stays in it)."""
    # Ctrl-C waits (blocked, not lost) while the pool is made: an interrupt inside the
    # executor's constructor would leave its queues half made
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        pool = ProcessPoolExecutor(
            max_workers=min(workers, len(todo)),
            mp_context=ctx,
            initializer=_worker_init,
            initargs=(os.getpid(),),
        )
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)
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
    except BaseException as exc:
        _terminate(pool)
        # the pool's queues (their semaphores) must be freed before the resource tracker
        # stops (_end_helpers): drop every reference to it, also in the frames of the error
        del pool
        traceback.clear_frames(exc.__traceback__)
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
        proc.kill()  # they ignore SIGTERM (_worker_init)
    for proc in procs.values():
        proc.join(timeout=5)
    manager = getattr(pool, "_executor_manager_thread", None)  # it holds the pool's queues
    if manager is not None:
        manager.join(timeout=5)


_SCHEMES = ("tcp", "tls")
_ADDRESS = "the address of a running dask scheduler, such as tcp://HOST:8786"


def _parts(address: str) -> tuple[str, str, str]:
    """``(scheme, host, port)`` of ``[scheme://]host:port`` (``[v6]`` hosts unbracketed)."""
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    host, _, port = rest.rpartition(":")
    if host.startswith("[") and host.endswith("]"):
        host = host[1:-1]
    return scheme, host, port


def check_address(address: str) -> str:
    """``address`` if it reads as a Dask scheduler address ``tcp://HOST:PORT`` (or ``tls://``,
    or ``HOST:PORT``), checked before anything runs.

    >>> check_address("tcp://10.0.0.5:8786")
    'tcp://10.0.0.5:8786'
    >>> check_address("inproc://")
    Traceback (most recent call last):
    ...
    fuzzynsb.errors.InputError: --scheduler: not a scheduler address: 'inproc://' (expected ...)
    """
    text = str(address)
    scheme, host, port = _parts(text)
    ok = (
        scheme in _SCHEMES
        and host
        and not any(c.isspace() or c in "/?#@[]" for c in host)
        and port.isascii()
        and port.isdigit()
        and 1 <= int(port) <= 65535
    )
    if not ok:
        shown = text if len(text) <= 200 else text[:200] + "..."
        raise InputError(
            f"not a scheduler address: {shown!r}", key="--scheduler", expected=_ADDRESS
        )
    return text


def _unreachable(address: str, why: str) -> InputError:
    return InputError(
        f"cannot reach the Dask scheduler {address!r}: {why}", key="--scheduler", expected=_ADDRESS
    )


async def _handshake(address: str, timeout: float) -> Any:
    """Connect, exchange the handshake, and ask the scheduler who it is."""
    from distributed.comm.core import connect

    comm = await connect(address, timeout=timeout)  # type: ignore[no-untyped-call]
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def probe_scheduler(address: str, *, timeout: float = CONNECT_TIMEOUT) -> None:
    """Check that a Dask scheduler answers at ``address`` within ``timeout`` seconds in all
    (connection, handshake and an ``identity`` request), before a client is made.

    Raises
    ------
    InputError
        Refused, silent past the timeout, or not speaking Dask's protocol.
    """
    import asyncio

    _, host, port = _parts(address)
    try:  # a refused port fails here at once (Dask would retry it until its timeout)
        socket.create_connection((host, int(port)), timeout=timeout).close()
    except OSError as exc:
        raise _unreachable(address, exc.strerror or str(exc) or type(exc).__name__) from None
    try:
        reply = asyncio.run(asyncio.wait_for(_handshake(address, timeout), timeout))
    except (TimeoutError, asyncio.TimeoutError):
        raise _unreachable(address, f"no answer within {timeout:g} s") from None
    except Exception as exc:  # garbage on the wire: any error of the decoder, MemoryError too
        why = f"not a Dask scheduler ({type(exc).__name__}: {str(exc)[:200]})"
        raise _unreachable(address, " ".join(why.split())) from None
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        raise _unreachable(address, "the server that answered is not a Dask scheduler")


def connect_scheduler(address: str, *, timeout: float = CONNECT_TIMEOUT) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address`` (checked by
    :func:`check_address` and :func:`probe_scheduler` first).

    Raises
    ------
    InputError
        A bad address, or a scheduler that cannot be reached or does not answer.
    """
    from distributed import Client

    check_address(address)
    probe_scheduler(address, timeout=timeout)
    try:
        return Client(address, timeout=timeout)  # type: ignore[no-untyped-call]
    except (OSError, TimeoutError, ValueError) as exc:
        raise _unreachable(address, " ".join(str(exc).split())[:200]) from None


@contextlib.contextmanager
def scheduler_session(address: str, *, timeout: float = CONNECT_TIMEOUT) -> Iterator[Any]:
    """A client of the scheduler at ``address`` (:func:`connect_scheduler`), closed at the end.

    While it is open, ``distributed``'s log messages are silenced (a lost scheduler is reported
    once, by :func:`run_jobs`, not by the client's reconnection attempts); closing waits at
    most ``timeout`` seconds.
    """
    import distributed  # its import sets up its loggers' handlers

    # the handlers of "distributed", where its child loggers write (they keep their levels)
    handlers = list(logging.getLogger(distributed.__name__).handlers)
    levels = [h.level for h in handlers]
    for h in handlers:
        h.setLevel(logging.CRITICAL + 1)
    try:
        client = connect_scheduler(address, timeout=timeout)
        try:
            yield client
        finally:
            # a scheduler that went away cannot acknowledge the close: do not wait for it
            with contextlib.suppress(OSError, TimeoutError):
                client.close(timeout=timeout)
    finally:
        for h, level in zip(handlers, levels, strict=True):
            h.setLevel(level)


def _lost(client: Any, done: int, total: int, why: str) -> InputError:
    address = getattr(getattr(client, "scheduler", None), "address", None) or "?"
    return InputError(
        f"the Dask scheduler {address!r} went away after {done} of {total} points ({why}): "
        "the finished points are stored, run the sweep again to compute the rest",
        key="--scheduler",
        expected="a scheduler that stays up for the whole sweep",
    )


def _dask(
    jobs: Sequence[Keyed], compute: Callable[[Any], Row], scheduler: Any
) -> Iterable[tuple[int, Row]]:
    """``(position, row)`` as each point finishes on the Dask cluster at ``scheduler``."""
    from distributed import Client, as_completed

    if not isinstance(scheduler, Client):
        with scheduler_session(str(scheduler)) as client:
            yield from _dask(jobs, compute, client)
        return
    client = scheduler
    futures = {
        client.submit(compute, job, key=f"fuzzynsb-point-{job.key}", pure=False): i
        for i, job in enumerate(jobs)
    }
    done, lost = 0, None
    try:
        for fut in as_completed(futures):  # type: ignore[no-untyped-call]
            i = futures[fut]
            if fut.status == "cancelled":  # the client lost its scheduler
                lost = "the connection was lost"
                break
            if fut.status == "error":
                exc = fut.exception()
                row = _failed(jobs[i], f"{type(exc).__name__}: {exc}")
            else:
                row = fut.result()
            fut.release()
            done += 1
            yield i, row
    except (CancelledError, OSError, TimeoutError) as exc:  # the scheduler or the link died
        lost = " ".join(f"{type(exc).__name__}: {exc}".split())[:200]
    except BaseException:
        client.cancel(list(futures))  # type: ignore[no-untyped-call]
        raise
    if lost is not None:
        raise _lost(client, done, len(futures), lost)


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
