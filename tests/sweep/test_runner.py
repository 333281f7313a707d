"""The runner: in process, on local processes, after a dying worker; the store's reuse."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from fuzzynsb.errors import InputError
from fuzzynsb.sweep.points import PointJob, expand
from fuzzynsb.sweep.runner import check_address, run_jobs
from fuzzynsb.sweep.spec import load_sweep
from fuzzynsb.sweep.store import CorruptPointWarning, PointStore
from fuzzynsb.sweep.study import run_sweep
from fuzzynsb.sweep.tasks import run_point
from tests.sweep.conftest import write


def timeless(rows: Any) -> list[dict[str, Any]]:
    """The table without its timings (the only column that differs between runs)."""
    return [{k: v for k, v in r.items() if k != "elapsed"} for r in rows]


def _grid(tmp_path: Path, box_scenario: Path) -> Path:
    return write(
        tmp_path / "s.yaml",
        f"task: simulate\nscenario: {box_scenario}\nrepeat: 2\ngrid:\n  robots: [3, 5]\n"
        "  gains.k_vg: [0.0, 0.02]\n  time.max_travel: [100, 1.0e-6]\n",
    )


@pytest.mark.slow
def test_local_processes_equal_in_process(tmp_path: Path, box_scenario: Path) -> None:
    spec = load_sweep(_grid(tmp_path, box_scenario))
    one = run_sweep(spec, tmp_path / "one", workers=1)
    two = run_sweep(spec, tmp_path / "two", workers=2)
    assert one.total == two.total == 16
    # a robot moves farther than max_travel 1e-6 in the first step: that point fails while it
    # runs (it is valid to build), and is recorded as failed; the others are computed
    assert one.failed == two.failed == 8
    assert one.status == "failed"
    assert timeless(one.rows) == timeless(two.rows)
    assert (tmp_path / "one" / "results.csv").read_text().count("\n") == 17
    assert len(list((tmp_path / "two" / "points").glob("*.json"))) == 16


@pytest.mark.slow
def test_rerun_reuses_and_retries(tmp_path: Path, box_scenario: Path) -> None:
    spec = load_sweep(_grid(tmp_path, box_scenario))
    first = run_sweep(spec, tmp_path / "out")
    again = run_sweep(spec, tmp_path / "out")
    assert (again.computed, again.reused, again.failed) == (0, 16, 8)
    assert timeless(again.rows) == timeless(first.rows)
    retried = run_sweep(spec, tmp_path / "out", retry_failed=True)
    assert (retried.computed, retried.reused) == (8, 8)
    # a point file cut short (a disk that filled up, a hand edit) is computed again
    victim = next(r["key"] for r in first.rows if r["status"] == "ok")
    path = PointStore(tmp_path / "out").path(victim)
    path.write_text(path.read_text()[:20])
    with pytest.warns(CorruptPointWarning, match="computed again"):
        repaired = run_sweep(spec, tmp_path / "out")
    assert (repaired.computed, repaired.reused) == (1, 15)
    assert timeless(repaired.rows) == timeless(first.rows)


@dataclass(frozen=True)
class Flaky:
    """A point whose first attempt kills its worker when ``marker`` does not exist yet."""

    key: str
    job: PointJob
    marker: str


def flaky(point: Flaky) -> dict[str, Any]:
    """``run_point``, except that the first attempt at point 1 kills its worker process."""
    marker = Path(point.marker)
    if point.job.index == 1 and not marker.exists():
        marker.write_text("died once")
        os._exit(1)
    return run_point(point.job)


@pytest.mark.slow
def test_dead_local_worker_is_replaced(tmp_path: Path, box_scenario: Path) -> None:
    spec = load_sweep(
        write(
            tmp_path / "s.yaml",
            f"task: simulate\nscenario: {box_scenario}\ngrid: {{robots: [3, 4, 5, 6]}}\n",
        )
    )
    jobs = expand(spec)
    store = PointStore(tmp_path / "out")
    points = [Flaky(j.key, j, str(tmp_path / "marker")) for j in jobs]
    summary = run_jobs(points, flaky, store=store, workers=2)
    assert (tmp_path / "marker").exists()
    assert summary.computed == 4 and summary.failed == 0
    reference = [run_point(j) for j in jobs]
    assert [r and r["result"] for r in summary.rows] == [r["result"] for r in reference]


@pytest.mark.parametrize(
    "address",
    ["tcp://10.0.0.5:8786", "tls://host.example:1", "127.0.0.1:65535", "tcp://[::1]:8786"],
)
def test_scheduler_address_accepted(address: str) -> None:
    assert check_address(address) == address


@pytest.mark.parametrize(
    "address",
    [
        "",
        "foo",
        "udp://",
        "inproc://",
        "udp://h:1",
        "tcp://h:0",
        "tcp://h:65536",
        "tcp://:1",
        "tcp://h:x",
        "tcp://a b:1",
        "tcp://h/p:1",
        "ws://h:1",
    ],
)
def test_scheduler_address_refused(address: str) -> None:
    with pytest.raises(InputError, match="not a scheduler address") as info:
        check_address(address)
    assert info.value.key == "--scheduler"
