"""``fuzzynsb sweep`` against hostile input: every case in a subprocess with a memory cap and a
timeout, ending with its exit code, one stderr line and no traceback, nothing left behind (no
output folder when no point could run, no ``pymp-*`` folder) and no orphan processes.

The kinds: sizes refused on the spec before anything is expanded or read; schedulers that
misbehave (random bytes, silence, bad addresses, one that dies mid-sweep); a corrupt point
store; output folders and specs refused before any point runs; Ctrl-C and SIGTERM.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import resource
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import pytest

import fuzzynsb.errors
from fuzzynsb.io.limits import MAX_SEED, MAX_SWEEP_POINTS, MAX_VERIFY_ROBOTS
from fuzzynsb.sweep.spec import load_sweep
from fuzzynsb.sweep.store import CorruptPointWarning, PointStore
from tests.sweep.conftest import EXAMPLES, aggregation, write

psutil = pytest.importorskip("psutil")

ROOT = Path(__file__).resolve().parents[2]
#: Address space of each command (and of its worker processes, which inherit the limit).
MEMORY_CAP = 3 * 2**30
STRONG = EXAMPLES / "strong.yaml"


def _cap() -> None:  # runs in the child, before exec
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_CAP, MEMORY_CAP))


def _env(tmp: Path) -> dict[str, str]:
    folder = tmp / "tmpdir"
    folder.mkdir(exist_ok=True)
    return {**os.environ, "PYTHONPATH": str(ROOT), "TMPDIR": str(folder)}


def sweep(
    tmp: Path, *args: str, timeout: float = 90
) -> tuple[int, list[str], str]:  # pragma: no cover - helper
    """Run ``fuzzynsb sweep ARGS`` capped; return (exit code, stderr lines, stdout)."""
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzynsb", "sweep", *args],
        cwd=ROOT,
        env=_env(tmp),
        capture_output=True,
        text=True,
        timeout=timeout,
        preexec_fn=_cap,
    )
    lines = proc.stderr.splitlines()
    assert "Traceback" not in proc.stderr, proc.stderr
    assert not list((tmp / "tmpdir").iterdir())  # no pymp-* folder, no temporary file
    return proc.returncode, lines, proc.stdout


def refused(tmp: Path, *args: str, timeout: float = 90) -> str:
    """The one error line of a sweep that must be refused (exit 2) before anything is written."""
    code, err, _ = sweep(tmp, *args, timeout=timeout)
    assert code == 2, err
    assert len(err) == 1, err
    assert err[0].startswith("fuzzynsb sweep: error: ")
    return err[0]


def _certify(tmp: Path, grid: str = "{robots: [3, 4]}", extra: str = "") -> Path:
    return write(tmp / "s.yaml", f"task: certify\nrules: {STRONG}\n{extra}grid: {grid}\n")


def _table(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return [{k: v for k, v in r.items() if k != "elapsed"} for r in csv.DictReader(fh)]


# ----------------------------------------------------------------- sizes, on the spec


@pytest.mark.slow
@pytest.mark.parametrize(
    ("body", "fragment"),
    [
        ("repeat: 100000000\ngrid: {robots: [3]}\n", "repeat"),
        ("MILLION", None),  # written below
        ("counts: {evaluations: 1e12}\ngrid: {robots: [3]}\n", "counts.evaluations"),
        ("counts: {runs: 100000000}\ngrid: {robots: [3]}\n", "counts.runs"),
        (f"grid: {{robots: [{10**9}]}}\n", "grid.robots"),
        (f"grid: {{robots: [{MAX_VERIFY_ROBOTS + 1}]}}\n", "grid.robots"),
        (f"grid: {{seed: [{2**64}]}}\n", "grid.seed"),
        ("grid: {seed: [1e100]}\n", "grid.seed"),
    ],
)
def test_sizes_refused_on_the_spec(tmp_path: Path, body: str, fragment: str | None) -> None:
    """Refused from the spec alone: the cap and the timeout hold although the run would not."""
    if body == "MILLION":  # a million points: the axis lengths multiply past the limit
        values = ", ".join(str(0.1 + i / 10_000) for i in range(1000))
        body = f"grid:\n  partition.a[4]: [{values}]\n  distance: [{values}]\n"
        fragment = f"over the limit of {MAX_SWEEP_POINTS} "
    f = write(tmp_path / "s.yaml", f"task: verify\nrules: {STRONG}\n" + body)
    line = refused(tmp_path, str(f), "--out", str(tmp_path / "out"))
    assert fragment in line
    assert str(f) in line
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_seed_limit_is_verify_seed_limit(tmp_path: Path) -> None:
    # the largest seed verify --seed takes is accepted by a sweep, one more is refused
    top = write(
        tmp_path / "a.yaml", f"task: certify\nrules: {STRONG}\ngrid: {{seed: [{MAX_SEED}]}}\n"
    )
    assert load_sweep(top).axes[0].values == (MAX_SEED,)
    over = _certify(tmp_path, f"{{seed: [{MAX_SEED + 1}]}}")
    assert "grid.seed" in refused(tmp_path, str(over), "--out", str(tmp_path / "out"))


@pytest.mark.slow
@pytest.mark.parametrize("rules", ["/dev/zero", "/dev/urandom", "."])
def test_rules_not_a_regular_file(tmp_path: Path, rules: str) -> None:
    f = write(tmp_path / "s.yaml", f"task: certify\nrules: {rules}\ngrid: {{robots: [3]}}\n")
    line = refused(tmp_path, str(f), "--out", str(tmp_path / "out"), timeout=60)
    assert "regular file" in line or "directory" in line or "folder" in line
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_rules_file_over_the_document_limit(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    with open(big, "wb") as fh:  # sparse: 40 MiB of NULs without the disk space
        fh.truncate(40 * 2**20)
    f = write(tmp_path / "s.yaml", f"task: certify\nrules: {big}\ngrid: {{robots: [3]}}\n")
    assert "larger than" in refused(tmp_path, str(f), "--out", str(tmp_path / "out"))


@pytest.mark.slow
@pytest.mark.parametrize(
    "grid", ["{robots.count: [1000000]}", "{robots: [1000000]}", "{time.steps: [100000000000]}"]
)
def test_simulate_work_refused_before_any_point(tmp_path: Path, grid: str) -> None:
    scenario = aggregation(tmp_path / "box.yaml", "{box: [[0, 0], [30, 30]]}", 400)
    f = write(tmp_path / "s.yaml", f"task: simulate\nscenario: {scenario}\ngrid: {grid}\n")
    line = refused(tmp_path, str(f), "--out", str(tmp_path / "out"))
    assert "pair interactions" in line and "over the limit" in line
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_simulate_work_of_a_combination_is_refused(tmp_path: Path) -> None:
    # each value alone is small; the point with the most robots and the most steps is not
    scenario = aggregation(tmp_path / "box.yaml", "{box: [[0, 0], [30, 30]]}", 400)
    f = write(
        tmp_path / "s.yaml",
        f"task: simulate\nscenario: {scenario}\n"
        "grid:\n  robots: [3, 20000]\n  time.steps: [10, 1000000]\n",
    )
    assert "robots=20000, time.steps=1000000" in refused(
        tmp_path, str(f), "--out", str(tmp_path / "out")
    )


# ----------------------------------------------------------------- schedulers


class Server:
    """A TCP server on 127.0.0.1 (port 0) that sends ``reply`` to each client, or nothing."""

    def __init__(self, reply: bytes | None) -> None:
        self.sock = socket.create_server(("127.0.0.1", 0))
        self.sock.settimeout(0.2)
        self.reply = reply
        self.stop = threading.Event()
        self.clients: list[socket.socket] = []
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()

    @property
    def address(self) -> str:
        return f"tcp://127.0.0.1:{self.sock.getsockname()[1]}"

    def _serve(self) -> None:
        while not self.stop.is_set():
            try:
                conn, _ = self.sock.accept()
            except TimeoutError:
                continue
            self.clients.append(conn)
            if self.reply is not None:
                with contextlib.suppress(OSError):
                    conn.sendall(self.reply)

    def close(self) -> None:
        self.stop.set()
        self.thread.join(timeout=5)
        for c in self.clients:
            c.close()
        self.sock.close()


@pytest.fixture(params=["random", "silent", "text"])
def bad_server(request: pytest.FixtureRequest) -> Iterator[Server]:
    reply = {"random": os.urandom(1 << 16), "silent": None, "text": b"HTTP/1.0 200 OK\r\n\r\n"}
    server = Server(reply[request.param])
    yield server
    server.close()


@pytest.mark.slow
def test_server_that_is_not_a_scheduler(tmp_path: Path, bad_server: Server) -> None:
    f = _certify(tmp_path)
    line = refused(
        tmp_path,
        str(f),
        "--out",
        str(tmp_path / "out"),
        "--scheduler",
        bad_server.address,
        "--connect-timeout",
        "2",
        timeout=60,
    )
    assert "cannot reach the Dask scheduler" in line
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    "address",
    ["foo", "udp://", "inproc://", "", "tcp://:8786", "tcp://h:99999", "tcp://127.0.0.1:1"],
)
def test_bad_scheduler_address(tmp_path: Path, address: str) -> None:
    f = _certify(tmp_path)
    line = refused(tmp_path, str(f), "--out", str(tmp_path / "out"), "--scheduler", address)
    assert "--scheduler" in line
    assert not (tmp_path / "out").exists()  # no table of "missing" rows


#: dashboard_address=None turns the dashboard off, but the scheduler's HTTP server (health,
#: metrics) still binds 8787 unless the scheduler is given an address of its own.
CLUSTER = """
import time
from distributed import LocalCluster
cluster = LocalCluster(
    n_workers=1, threads_per_worker=1, processes=False, protocol="tcp://", host="127.0.0.1",
    scheduler_port=0, dashboard_address=None,
    scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
)
print(cluster.scheduler_address, flush=True)
time.sleep(600)
"""


@pytest.fixture
def cluster(tmp_path: Path) -> Iterator[tuple[str, Any]]:
    """A real ``distributed.LocalCluster`` (port 0, no dashboard) in its own process."""
    pytest.importorskip("distributed")
    scratch = tmp_path / "cluster"  # the cluster's worker space, not the sweep's TMPDIR
    scratch.mkdir()
    proc = subprocess.Popen(
        [sys.executable, "-c", CLUSTER],
        cwd=ROOT,
        env={**_env(tmp_path), "TMPDIR": str(scratch)},
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        assert proc.stdout is not None
        address = proc.stdout.readline().strip()
        assert address.startswith("tcp://127.0.0.1:"), address
        ports = {c.laddr.port for c in psutil.Process(proc.pid).net_connections("tcp")}
        assert 8787 not in ports  # no dashboard
        yield address, proc
    finally:
        proc.kill()
        proc.wait(timeout=30)
        if proc.stdout is not None:
            proc.stdout.close()


def _simulate_sweep(tmp: Path, steps: int = 3000, repeat: int = 4) -> Path:
    scenario = aggregation(tmp / "box.yaml", "{box: [[0, 0], [30, 30]]}", steps, seed=0)
    return write(
        tmp / "s.yaml",
        f"task: simulate\nscenario: {scenario}\nrepeat: {repeat}\ngrid: {{robots: [3, 4, 5]}}\n",
    )


@pytest.mark.slow
def test_scheduler_dies_mid_sweep_then_rerun_resumes(
    tmp_path: Path, cluster: tuple[str, Any]
) -> None:
    address, proc = cluster
    f, out = _simulate_sweep(tmp_path), tmp_path / "out"
    args = [sys.executable, "-m", "fuzzynsb", "sweep", str(f), "--out", str(out)]
    run = subprocess.Popen(
        [*args, "--scheduler", address, "--connect-timeout", "3"],
        cwd=ROOT,
        env=_env(tmp_path),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_cap,
    )
    guard = iter(range(4500))  # a hang guard in polls, not seconds
    while not list((out / "points").glob("*.json")):
        assert run.poll() is None and next(guard, None) is not None, run.communicate()
        time.sleep(0.05)
    proc.kill()  # the scheduler (and its worker) die
    _, err = run.communicate(timeout=90)
    assert run.returncode == 2, err
    lines = err.splitlines()
    assert len(lines) == 1 and "went away" in lines[0] and "Traceback" not in err
    kept = len(list((out / "points").glob("*.json")))
    assert 1 <= kept < 12
    code, err2, stdout = sweep(tmp_path, str(f), "--out", str(out), "--workers", "1", "--json")
    assert code == 0 and err2 == []
    summary = json.loads(stdout)
    assert (summary["reused"], summary["computed"]) == (kept, 12 - kept)


@pytest.mark.slow
def test_cluster_sweep_interrupted(tmp_path: Path, cluster: tuple[str, Any]) -> None:
    address, _ = cluster
    f, out = _simulate_sweep(tmp_path), tmp_path / "out"
    code, err, children = _signalled(
        tmp_path, [str(f), "--out", str(out), "--scheduler", address], signal.SIGINT, points=1
    )
    assert code == 130 and err == ["fuzzynsb: interrupted"]
    _no_orphans(children)


# ----------------------------------------------------------------- the point store


@pytest.fixture(scope="module")
def stored(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, list[dict[str, str]]]:
    """A finished two-point certify sweep: its spec, its folder and its table."""
    tmp = tmp_path_factory.mktemp("stored")
    f, out = _certify(tmp), tmp / "out"
    code, err, _ = sweep(tmp, str(f), "--out", str(out), "--workers", "1")
    assert code == 0 and err == []
    return f, out, _table(out / "results.csv")


def _nested(path: Path) -> None:
    path.write_text("[" * 100_000 + "]" * 100_000)


def _edited(path: Path) -> None:  # a plausible hand edit: same key, other numbers
    data = json.loads(path.read_text())
    data["row"]["result"]["R_star"] = 1.0
    path.write_text(json.dumps(data))


def _nan(path: Path) -> None:
    path.write_text(path.read_text().replace('"elapsed": ', '"elapsed": NaN, "x": '))


def _huge(path: Path) -> None:
    with open(path, "r+b") as fh:  # sparse: 300 MB without the disk space
        fh.truncate(300 * 10**6)


def _fifo(path: Path) -> None:
    path.unlink()
    os.mkfifo(path)


def _old_format(path: Path) -> None:  # a row without its digest
    path.write_text(json.dumps(json.loads(path.read_text())["row"]))


@pytest.mark.slow
@pytest.mark.parametrize("damage", [_nested, _edited, _nan, _huge, _fifo, _old_format])
def test_corrupt_point_is_recomputed_with_a_warning(
    tmp_path: Path, stored: tuple[Path, Path, list[dict[str, str]]], damage: Any
) -> None:
    f, out, first = stored[0], tmp_path / "out", stored[2]
    shutil.copytree(stored[1], out)
    victim = PointStore(out).path(first[0]["key"])
    damage(victim)
    code, err, stdout = sweep(tmp_path, str(f), "--out", str(out), "--workers", "1", "--json")
    assert code == 0
    assert len(err) == 1 and err[0].startswith("fuzzynsb sweep: warning: "), err
    assert str(victim) in err[0] and "computed again" in err[0]
    summary = json.loads(stdout)
    assert (summary["computed"], summary["reused"]) == (1, 1)
    assert _table(out / "results.csv") == first  # the true numbers, not the edited ones
    for line in (out / "results.jsonl").read_text().splitlines():
        json.loads(line, parse_constant=lambda c: pytest.fail(f"{c} in results.jsonl"))
    assert victim.is_file() and victim.stat().st_size < 10_000


def test_store_in_process_warns_and_recomputes(tmp_path: Path) -> None:
    store = PointStore(tmp_path)
    store.save({"key": "k", "status": "ok", "result": {"x": float("nan"), "y": [1.5]}})
    assert store.load("k") == {"key": "k", "status": "ok", "result": {"x": None, "y": [1.5]}}
    text = store.path("k").read_text()
    store.path("k").write_text(text.replace("1.5", "2.5"))
    with pytest.warns(CorruptPointWarning, match="digest"):
        assert store.load("k") is None
    assert store.load("absent") is None  # no file: no warning (filterwarnings = error)


# ----------------------------------------------------------------- outputs and specs, up front


@pytest.mark.slow
@pytest.mark.parametrize("where", ["/proc/self/x", "file/sub", "file"])
def test_output_checked_before_any_point(tmp_path: Path, where: str) -> None:
    (tmp_path / "file").write_text("a file")
    out = where if where.startswith("/") else str(tmp_path / where)
    assert "--out" in refused(tmp_path, str(_certify(tmp_path)), "--out", out)
    assert (tmp_path / "file").read_text() == "a file"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder")
def test_read_only_output_folder(tmp_path: Path) -> None:  # pragma: no cover - not as root
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o500)
    assert "--out" in refused(tmp_path, str(_certify(tmp_path)), "--out", str(ro / "out"))


@pytest.mark.slow
@pytest.mark.parametrize(
    ("grid", "fragment"),
    [
        ("{partition.zzz: [1]}", "zzz"),
        ("\n  partition.a[4]: [0.2, x]", "partition.a[4]=x"),
        ("{input.terms.ZZ: [1]}", "ZZ"),
    ],
)
def test_invalid_design_value_refused_up_front(tmp_path: Path, grid: str, fragment: str) -> None:
    line = refused(tmp_path, str(_certify(tmp_path, grid)), "--out", str(tmp_path / "out"))
    assert fragment in line
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_invalid_base_design_refused_up_front(tmp_path: Path) -> None:
    bad = write(tmp_path / "bad.yaml", STRONG.read_text().replace("distance:", "distance: -1 #"))
    f = write(tmp_path / "s.yaml", f"task: certify\nrules: {bad}\ngrid: {{robots: [3, 4]}}\n")
    assert "bad.yaml" in refused(tmp_path, str(f), "--out", str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("grid", "fragment"),
    [("{gains.k_zz: [1]}", "k_zz"), ("{dim: [2, 3]}", "dim=3"), ("{time.dt: [0.05, -1]}", "dt")],
)
def test_invalid_scenario_value_refused_up_front(tmp_path: Path, grid: str, fragment: str) -> None:
    scenario = aggregation(tmp_path / "sc.yaml", "{positions: [[0, 0], [14, 1], [3, 12]]}", 50)
    scenario.write_text(scenario.read_text().replace("count: 4", "count: 3"))
    f = write(tmp_path / "s.yaml", f"task: simulate\nscenario: {scenario}\ngrid: {grid}\n")
    assert fragment in refused(tmp_path, str(f), "--out", str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()


# ----------------------------------------------------------------- interrupts and SIGTERM


def _signalled(
    tmp: Path, args: Sequence[str], sig: int, *, points: int = 0, helpers: int = 0
) -> tuple[int, list[str], set[int]]:
    """Start a sweep in its own process group, wait until ``points`` are stored (or until it
    has ``helpers`` child processes, then 0.3 s more), send ``sig`` to the whole group as a
    terminal does, and return the exit code, the stderr lines and every descendant seen."""
    out = Path(args[args.index("--out") + 1])
    proc = subprocess.Popen(
        [sys.executable, "-m", "fuzzynsb", "sweep", *args],
        cwd=ROOT,
        env=_env(tmp),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_cap,
        start_new_session=True,
    )
    children: set[int] = set()
    guard = iter(range(4500))  # a hang guard in polls, not seconds
    try:
        while True:
            with contextlib.suppress(psutil.NoSuchProcess):
                children |= {c.pid for c in psutil.Process(proc.pid).children(recursive=True)}
            stored = len(list((out / "points").glob("*.json"))) if out.exists() else 0
            if (points and stored >= points) or (helpers and len(children) >= helpers):
                break
            assert proc.poll() is None and next(guard, None) is not None, proc.communicate()
            time.sleep(0.02)
        if helpers:
            time.sleep(0.3)  # the fork server is still importing the toolkit
        os.killpg(proc.pid, sig)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:  # pragma: no cover - only when the test fails
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert "Traceback" not in err, err
    assert not list((tmp / "tmpdir").iterdir())  # no pymp-* folder
    return proc.returncode, err.splitlines(), children


def _no_orphans(children: set[int]) -> None:
    guard = iter(range(500))  # a hang guard in polls, not seconds
    alive = children
    while alive and next(guard, None) is not None:
        alive = {
            p
            for p in children
            if psutil.pid_exists(p) and psutil.Process(p).status() != psutil.STATUS_ZOMBIE
        }
        time.sleep(0.05)
    assert not alive, [psutil.Process(p).cmdline()[:4] for p in alive]


TERMINATED = getattr(fuzzynsb.errors, "EXIT_TERMINATED", None)
SIGNALS = [
    pytest.param(signal.SIGINT, 130, id="SIGINT"),
    pytest.param(
        signal.SIGTERM,
        TERMINATED,
        id="SIGTERM",
        marks=pytest.mark.skipif(TERMINATED is None, reason="no SIGTERM handler in fuzzynsb.cli"),
    ),
]


@pytest.mark.slow
@pytest.mark.parametrize(("sig", "code"), SIGNALS)
@pytest.mark.parametrize("when", ["starting", "running"])
def test_local_sweep_signalled(tmp_path: Path, sig: int, code: int, when: str) -> None:
    f, out = _simulate_sweep(tmp_path), tmp_path / "out"
    args = [str(f), "--out", str(out), "--workers", "2"]
    if when == "starting":  # the fork server and the resource tracker are up, no worker yet
        got, err, children = _signalled(tmp_path, args, sig, helpers=2)
    else:
        got, err, children = _signalled(tmp_path, args, sig, points=2)
        assert 2 <= len(list((out / "points").glob("*.json"))) < 12
    assert got == code
    assert len(err) == 1 and ("interrupted" in err[0] or "terminated" in err[0]), err
    assert len(children) >= 2
    _no_orphans(children)


@pytest.mark.slow
def test_killed_sweep_leaves_no_workers(tmp_path: Path) -> None:
    # SIGKILL cannot be handled: the workers notice their sweep has gone and end, and the fork
    # server and the resource tracker end with them
    f, out = _simulate_sweep(tmp_path), tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "fuzzynsb", "sweep", str(f), "--out", str(out), "--workers", "2"],
        cwd=ROOT,
        env=_env(tmp_path),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        preexec_fn=_cap,
    )
    guard = iter(range(4500))  # a hang guard in polls, not seconds
    children: set[int] = set()
    while len(list((out / "points").glob("*.json"))) < 1:
        assert proc.poll() is None and next(guard, None) is not None
        children |= {c.pid for c in psutil.Process(proc.pid).children(recursive=True)}
        time.sleep(0.02)
    children |= {c.pid for c in psutil.Process(proc.pid).children(recursive=True)}
    proc.kill()
    proc.wait(timeout=30)
    assert len(children) >= 3  # tracker, fork server, workers
    _no_orphans(children)
