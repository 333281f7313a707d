"""The same sweep on a real dask.distributed cluster (scheduler and two worker processes on
127.0.0.1), with a worker killed mid-sweep."""

from __future__ import annotations

import os
import signal
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

distributed = pytest.importorskip("distributed")

from fuzzynsb.sweep.spec import SweepSpec, load_sweep  # noqa: E402
from fuzzynsb.sweep.study import SweepResult, run_sweep  # noqa: E402
from tests.sweep.conftest import aggregation, write  # noqa: E402
from tests.sweep.test_runner import timeless  # noqa: E402

#: The port a dask scheduler's HTTP server takes when it is not told otherwise.
DASK_DEFAULT_HTTP_PORT = 8787


@contextmanager
def default_port_held() -> Iterator[None]:
    """Hold 127.0.0.1:8787 for the block (as a user's open dashboard would), if it is free."""
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", DASK_DEFAULT_HTTP_PORT))
            s.listen()
        except OSError:  # already held by another process: the condition holds anyway
            pass
        yield


def local_cluster(**workers: Any) -> Any:
    """A scheduler and workers on 127.0.0.1, every port chosen by the system, no dashboard.

    ``dashboard_address=None`` does not turn the scheduler's HTTP server off: it then binds
    8787. Port 0 lets the system choose, and ``dashboard=False`` keeps the pages off it.
    """
    return distributed.LocalCluster(
        host="127.0.0.1",
        scheduler_port=0,
        dashboard_address="127.0.0.1:0",
        worker_dashboard_address="127.0.0.1:0",
        scheduler_kwargs={"dashboard": False},
        **workers,
    )


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    with (
        default_port_held(),
        local_cluster(n_workers=2, threads_per_worker=1, processes=True) as c,
    ):
        assert c.scheduler.http_server.port != DASK_DEFAULT_HTTP_PORT
        yield c


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> tuple[SweepSpec, SweepResult]:
    """Six simulate points (N = 3..5, two seeds, 1000 steps each) and their in-process run."""
    folder = tmp_path_factory.mktemp("study")
    scenario = aggregation(folder / "box.yaml", "{box: [[0, 0], [30, 30]]}", 1000, seed=0)
    spec = load_sweep(
        write(
            folder / "s.yaml",
            f"task: simulate\nscenario: {scenario}\nrepeat: 2\ngrid:\n  robots: [3, 4, 5]\n",
        )
    )
    return spec, run_sweep(spec, folder / "local", workers=1)


@pytest.mark.slow
def test_cluster_equals_local(
    cluster: Any, tmp_path: Path, study: tuple[SweepSpec, SweepResult]
) -> None:
    spec, local = study
    remote = run_sweep(spec, tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert (remote.total, remote.computed, remote.failed) == (6, 6, 0)
    assert timeless(remote.rows) == timeless(local.rows)
    assert {r["seed"] for r in remote.rows} == {0, 1}


@pytest.mark.slow
def test_killed_worker_sweep_completes(
    cluster: Any, tmp_path: Path, study: tuple[SweepSpec, SweepResult]
) -> None:
    spec, local = study
    with distributed.Client(cluster.scheduler_address) as client:
        pids = client.run(os.getpid)
        killed: list[int] = []

        def kill_one(_row: Any, now: bool) -> None:
            if now and not killed:  # after the first point, both workers are busy
                pid = sorted(pids.values())[0]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)

        result = run_sweep(spec, tmp_path / "dask", scheduler=client, on_row=kill_one)
        assert killed and killed[0] not in client.run(os.getpid).values()
    assert (result.total, result.computed, result.failed) == (6, 6, 0)
    assert timeless(result.rows) == timeless(local.rows)
