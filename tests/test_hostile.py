"""Hostile input, resource limits, interrupts, output paths and environment, across commands.

Special files and links as outputs (device nodes, FIFOs, sockets, links: refused, untouched),
SIGINT and SIGTERM, closed or full standard output, bad environment variables, and error
lines bounded and escaped are covered as well as malformed and oversized input.

Each failure ends the same way: the documented exit code, exactly one line on stderr and no
traceback, and nothing left behind or changed in the folder the run was given. Most cases run
in-process (fast); a few run ``python -m fuzzynsb`` in a subprocess under a memory cap
(``resource.RLIMIT_AS``) and a timeout, for what only a process shows: memory, hangs, Ctrl-C,
a closed pipe and imports.
"""

from __future__ import annotations

import copy
import json
import os
import resource
import signal
import socket
import stat
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzynsb.cli import main
from fuzzynsb.errors import MAX_MESSAGE, MAX_QUOTED, Terminated
from fuzzynsb.io.atomic import check_output, outputs
from fuzzynsb.io.jsontext import json_text

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
PAPER = EXAMPLES / "paper.yaml"
MEMORY_CAP = 3 * 2**30

SCENARIO = f"""rules: {PAPER}
robots: {{count: 6, dim: 2, init: {{box: [[0, 0], [60, 60]]}}, seed: 3}}
time: {{dt: 0.05, steps: 40}}
"""


def _tree(folder: Path) -> dict[str, tuple[int, int]]:
    """Every path under ``folder`` with its size and modification time."""
    out: dict[str, tuple[int, int]] = {}
    for p in sorted(folder.rglob("*")):
        st_ = p.lstat()
        out[str(p.relative_to(folder))] = (st_.st_size, st_.st_mtime_ns)
    return out


def _one_error_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err and "error" in lines[0], err
    return lines[0]


def _limit_memory() -> None:  # pragma: no cover - runs in the child
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_CAP, MEMORY_CAP))


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def cli(*args: str, cwd: Path, timeout: float = 60, **kw: Any) -> subprocess.CompletedProcess[str]:
    """``python -m fuzzynsb ARGS`` under a memory cap and a timeout (``kw``: more of ``run``)."""
    kw.setdefault("env", _env())
    if "stdout" not in kw and "stderr" not in kw:
        kw["capture_output"] = True
    return subprocess.run(
        [sys.executable, "-m", "fuzzynsb", *args],
        cwd=cwd,
        text=True,
        timeout=timeout,
        preexec_fn=_limit_memory,
        check=False,
        **kw,
    )


@pytest.fixture
def work(tmp_path: Path) -> Path:
    (tmp_path / "scenario.yaml").write_text(SCENARIO)
    (tmp_path / "rules.yaml").write_text(PAPER.read_text())
    return tmp_path


def refuses(
    capsys: pytest.CaptureFixture[str], folder: Path, argv: list[str], code: int = 2
) -> str:
    """Run ``argv`` in-process: ``code``, one stderr line, ``folder`` unchanged; the line."""
    before = _tree(folder)
    assert main(argv) == code
    line = _one_error_line(capsys.readouterr().err)
    assert _tree(folder) == before
    return line


# ------------------------------------------------------------------ 1. resource exhaustion


def _laughs(levels: int = 9) -> str:
    text = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
    for i in range(1, levels):
        text += f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]\n"
    return text


@pytest.mark.parametrize(
    "text",
    [
        _laughs(),  # 9**9 values from a few hundred bytes
        "distance: &r [*r]\n",  # an alias inside its own anchor
        "x: " + "[" * 100 + "]" * 100 + "\n",  # nested deeper than the budget
        "rules: &x\n" + "  - &y [a, b]\n" * 3,  # merely odd: an ordinary error
    ],
)
def test_hostile_yaml_is_refused_before_anything_is_built(
    work: Path, capsys: pytest.CaptureFixture[str], text: str
) -> None:
    bad = work / "bad.yaml"
    bad.write_text(text)
    for argv in (
        ["design", str(bad)],
        ["verify", str(bad), "--robots", "2"],
        ["optimize", str(bad)],
        ["reproduce", "--rules", str(bad), "--out", str(work / "rep")],
    ):
        line = refuses(capsys, work, argv)
        assert "bad.yaml" in line
    scen = work / "s.yaml"
    scen.write_text(SCENARIO.replace(str(PAPER), str(bad)))
    refuses(capsys, work, ["simulate", str(scen)])


def test_billion_laughs_in_an_override(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    levels = [f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 9) + "]" for i in range(1, 9)]
    value = "{l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1], " + ", ".join(levels) + "}"
    argv = ["simulate", str(work / "scenario.yaml"), "--set", f"gains={value}"]
    assert "aliases are expanded" in refuses(capsys, work, argv)


def test_billion_laughs_in_a_process_is_quick_and_small(work: Path) -> None:
    (work / "bad.yaml").write_text(_laughs())
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = cli("design", "bad.yaml", cwd=work, timeout=120)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert proc.returncode == 2, proc.stderr
    assert "aliases" in _one_error_line(proc.stderr)
    # CPU seconds (imports included; wall time depends on the machine's load), and peak memory
    assert after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime < 15
    assert after.ru_maxrss < 1_000_000  # KiB: far from the 7.4 GB it once took


@pytest.mark.slow
def test_endless_and_huge_files(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    big = work / "big.yaml"
    big.write_text("# " + "x" * (17 * 2**20) + "\n")
    assert "larger than" in refuses(capsys, work, ["design", str(big)])
    big.unlink()
    proc = cli("design", "/dev/zero", cwd=work, timeout=120)
    assert proc.returncode == 2 and "larger than" in _one_error_line(proc.stderr)


# ----------------------------------------------------------------- 2. sizes and limits


@pytest.mark.slow
@pytest.mark.parametrize(
    ("overrides", "fragment"),
    [
        (["robots.count=1000000", "time.steps=2"], "pair interactions"),
        (["robots.count=20000", "time.steps=30"], "pair interactions"),
        (["robots.count=30", "time.steps=10000000", "time.save_every=1"], "memory"),
    ],
)
def test_simulations_over_the_limits(
    work: Path, capsys: pytest.CaptureFixture[str], overrides: list[str], fragment: str
) -> None:
    argv = ["simulate", str(work / "scenario.yaml"), "--out", str(work / "o")]
    for o in overrides:
        argv += ["--set", o]
    line = refuses(capsys, work, argv)
    assert fragment in line and "limit" in line and "expected" in line


@pytest.mark.parametrize(
    ("section", "points"), [("input", 20_000_000), ("output", 10**9), ("output", 50_001)]
)
def test_universe_points_over_the_limits(
    work: Path, capsys: pytest.CaptureFixture[str], section: str, points: int
) -> None:
    doc = yaml.safe_load(PAPER.read_text())
    doc[section]["points"] = points
    (work / "rules.yaml").write_text(yaml.safe_dump(doc))
    line = refuses(capsys, work, ["design", str(work / "rules.yaml")])
    assert f"{section}.points" in line and "3.." in line


@pytest.mark.parametrize(
    "argv",
    [
        ["verify", str(PAPER), "--robots", "200000"],
        ["verify", str(PAPER), "--robots", "1000000"],
        ["optimize", str(PAPER), "--samples", "100000000"],
        ["verify", str(PAPER), "--seed", "-1", "--robots", "2"],
        ["verify", str(PAPER), "--seed", str(2**40), "--robots", "2"],
        ["optimize", str(PAPER), "--max-force", "inf"],
        ["optimize", str(PAPER), "--max-force", "nan"],
        ["verify", str(PAPER), "--time-limit", "inf", "--robots", "2"],
        ["optimize", str(PAPER), "--dim", "9"],
        ["optimize", str(PAPER), "--dim", "0"],
    ],
)
def test_sizes_and_numbers_on_the_command_line(
    work: Path, capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    refuses(capsys, work, argv)


@pytest.mark.parametrize(
    ("override", "fragment"),
    [
        ("time.max_substeps=1e9", "time.max_substeps"),
        ("time.max_substeps=100001", "from 1 to 100,000"),
        ("robots.seed=4294967296", "from 0 to 4,294,967,295"),
        ("robots.seed=1e100", "from 0 to 4,294,967,295"),
        ("robots.seed=18446744073709551616", "from 0 to 4,294,967,295"),  # 2**64
    ],
)
def test_scenario_counts_over_the_limits(
    work: Path, capsys: pytest.CaptureFixture[str], override: str, fragment: str
) -> None:
    argv = ["simulate", str(work / "scenario.yaml"), "--set", "time.adaptive=true"]
    line = refuses(capsys, work, [*argv, "--set", override, "--out", str(work / "o")])
    assert fragment in line, line


def test_tiny_sub_steps_end_at_their_budget(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # max_travel 1e-300: every step would need ~1e300 sub-steps; the per-step budget ends it
    argv = ["simulate", str(work / "scenario.yaml"), "--out", str(work / "o")]
    for o in ("time.adaptive=true", "time.max_travel=1e-300", "time.max_substeps=1000"):
        argv += ["--set", o]
    line = refuses(capsys, work, argv)
    assert "needs more than time.max_substeps" in line and "= 1000 sub-steps" in line, line


def _partition(n: int) -> str:
    nf = (n - 1) // 2
    u = [-10 * (nf - i) / nf for i in range(nf)] + [0.0] + [50 * (i + 1) / nf for i in range(nf)]
    a = [-(nf - i) / nf for i in range(nf)] + [0.0] + [(i + 1) / nf for i in range(nf)]
    return yaml.safe_dump({"distance": 10, "partition": {"u": u, "a": a}})


def _terms(n: int) -> str:
    doc = yaml.safe_load(_partition(n))
    u, a = doc["partition"]["u"], doc["partition"]["a"]
    w = 2 / (n - 1)
    return yaml.safe_dump(
        {
            "distance": 10,
            "input": {
                "universe": [u[0], u[-1]],
                "terms": {
                    f"B{k}": ["trimf", u[max(k - 1, 0)], u[k], u[min(k + 1, n - 1)]]
                    for k in range(n)
                },
            },
            "output": {
                "universe": [-1, 1],
                "terms": {f"A{k}": ["trimf", a[k] - w, a[k], a[k] + w] for k in range(n)},
            },
            "rules": [[f"B{k}", f"A{k}"] for k in range(n)],
        },
        sort_keys=False,  # input sets in the order of their peaks
    )


@pytest.mark.slow
@pytest.mark.parametrize("make", [_partition, _terms])
@pytest.mark.parametrize("n", [203, 2001])  # validating 2,001 sets would take seconds
def test_too_many_sets_are_refused_before_validation(
    work: Path, capsys: pytest.CaptureFixture[str], make: Any, n: int
) -> None:
    (work / "many.yaml").write_text(make(n))
    for argv in (
        ["design", str(work / "many.yaml")],
        ["convert", str(work / "many.yaml"), str(work / "many.fis")],
        ["verify", str(work / "many.yaml"), "--robots", "2"],
    ):
        line = refuses(capsys, work, argv)
        assert f"{n} " in line and "over the limit of 201" in line, line


@pytest.mark.slow
def test_the_most_sets_are_a_valid_design(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for make in (_partition, _terms):
        (work / "most.yaml").write_text(make(201))
        assert main(["design", str(work / "most.yaml"), "--json"]) == 0
        assert json.loads(capsys.readouterr().out)["nf"] == 100


def test_overflowing_design_numbers_are_refused(
    work: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = PAPER.read_text().replace("universe: [-1, 1]", "universe: [-1, 1e308]")
    text = text.replace("PB: [trimf, 0.5, 1, 1.5]", "PB: [trimf, 0, 1e308, 1e308]")
    assert "1e308" in text
    (work / "rules.yaml").write_text(text)
    line = refuses(capsys, work, ["design", str(work / "rules.yaml")])
    assert "rules.yaml:" in line and "1e308" in line


# ------------------------------------------------------------------------- 3. interrupts

BIG_SCENARIO = f"""rules: {PAPER}
robots: {{count: 3000, dim: 2, init: {{box: [[0, 0], [3000, 3000]]}}, seed: 1}}
time: {{dt: 1.0e-5, steps: 1000, tol: 0}}
"""


@pytest.mark.slow
@pytest.mark.parametrize(
    ("signum", "code", "line"),
    [
        (signal.SIGINT, 130, "fuzzynsb: interrupted"),
        (signal.SIGTERM, 143, "fuzzynsb: terminated"),
    ],
)
@pytest.mark.parametrize(
    "argv",
    [
        ["simulate", "big.yaml", "--out", "out"],
        ["verify", str(PAPER), "--robots", "40", "--runs", "1000", "--out", "out"],
    ],
)
def test_a_signal_ends_promptly_with_its_code_and_no_output(
    work: Path, argv: list[str], signum: int, code: int, line: str
) -> None:
    (work / "big.yaml").write_text(BIG_SCENARIO)
    before = _tree(work)
    proc = subprocess.Popen(
        [sys.executable, "-m", "fuzzynsb", *argv],
        cwd=work,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=_limit_memory,
        env=_env(),
    )
    busy_until(proc, cpu_seconds=3.0)  # imports done, deep in the computation
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=30)  # a hang fails here; promptness is INTERRUPT_GRACE's
    assert proc.returncode == code, err
    assert err.strip().splitlines() == [line], err
    assert _tree(work) == before


def cpu_time(pid: int) -> float:
    """User and system CPU time a process has used (Linux /proc), in seconds."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def busy_until(proc: subprocess.Popen[str], *, cpu_seconds: float, polls: int = 6000) -> None:
    """Wait until ``proc`` has used ``cpu_seconds`` of CPU: progress, not wall-clock time, so
    a loaded machine only makes the wait longer (``polls`` of 0.05 s catch a hang)."""
    for _ in range(polls):
        assert proc.poll() is None, proc.communicate()
        if cpu_time(proc.pid) >= cpu_seconds:
            return
        time.sleep(0.05)
    raise AssertionError(f"the process used less than {cpu_seconds} s of CPU")


@pytest.mark.slow
@pytest.mark.parametrize(
    ("signal_error", "code", "message"),
    [(KeyboardInterrupt, 130, "fuzzynsb: interrupted"), (Terminated, 143, "fuzzynsb: terminated")],
)
def test_interrupt_while_writing_leaves_nothing(
    work: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    signal_error: type[KeyboardInterrupt],
    code: int,
    message: str,
) -> None:
    import fuzzynsb.plotting.output as output

    real = output.save_figure
    calls = []

    def interrupted(fig: Any, path: Any, **kw: Any) -> Path:
        calls.append(path)
        if len(calls) == 2:  # the first figure is written, the second is interrupted
            raise signal_error
        return real(fig, path, **kw)

    monkeypatch.setattr(output, "save_figure", interrupted)
    before = _tree(work)
    argv = ["simulate", str(work / "scenario.yaml"), "--out", str(work / "deep" / "run")]
    assert main(argv) == code
    assert capsys.readouterr().err.strip() == message
    assert len(calls) == 2 and _tree(work) == before


# ----------------------------------------------------------------------- 4. output paths


def test_output_paths_are_checked_before_computing(
    work: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import fuzzynsb.optimize

    def computed(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("the computation started before the output path was refused")

    for where in (
        "fuzzynsb.swarm.simulate.simulate",
        "fuzzynsb.theory.verify.verify_sizes",
        "fuzzynsb.experiments.reproduce.reproduce",
    ):
        monkeypatch.setattr(where, computed)
    monkeypatch.setattr(fuzzynsb.optimize, "optimize_design", computed)
    scen = str(work / "scenario.yaml")
    (work / "afile").write_text("keep me")
    (work / "adir").mkdir()
    cases = [
        ["simulate", scen, "--out", str(work / "afile")],
        ["simulate", scen, "--out", "/proc/fuzzynsb-out"],
        ["simulate", scen, "--out", str(work / "afile" / "sub")],
        ["simulate", scen, "--animate", str(work / "adir")],
        ["simulate", scen, "--animate", str(work / "anim.mp4")],
        ["design", str(PAPER), "--plot", str(work / "adir")],
        ["design", str(PAPER), "--plot", str(work / "noext")],
        ["design", str(PAPER), "--plot", str(work / "plot.xyz")],
        ["design", str(PAPER), "--plot", "/proc/plot.png"],
        ["verify", str(PAPER), "--robots", "2", "--out", str(work / "afile")],
        ["reproduce", "--quick", "--out", str(work / "afile")],
        ["reproduce", "--quick", "--out", "/proc/fuzzynsb"],
        ["optimize", str(PAPER), "-o", str(work / "adir")],
        ["optimize", str(PAPER), "-o", str(work / "design.txt")],
        ["optimize", str(PAPER), "--plot", str(work / "adir")],
    ]
    for argv in cases:
        line = refuses(capsys, work, argv)  # refused before the computation (see `computed`)
        assert any(flag in line for flag in ("--out", "--plot", "--animate", "--output")), line
    assert (work / "afile").read_text() == "keep me"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_folder(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ro = work / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        line = refuses(capsys, work, ["design", str(PAPER), "--plot", str(ro / "p.png")])
        assert "cannot write" in line
    finally:
        ro.chmod(0o700)


def test_write_failure_is_one_line(
    work: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import fuzzynsb.plotting.output as output

    def full(fig: Any, path: Any, **kw: Any) -> Path:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(output, "save_figure", full)
    argv = ["simulate", str(work / "scenario.yaml"), "--out", str(work / "run")]
    line = refuses(capsys, work, argv)
    assert "No space left on device" in line and "run" in line


# ------------------------------------------------------------- 5. all-or-nothing output sets


@pytest.mark.slow
def test_failed_animation_publishes_nothing(
    work: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import fuzzynsb.plotting.simulation as sim
    from fuzzynsb.errors import SimulationError

    def broken(result: Any, path: Any, **kw: Any) -> Path:
        raise SimulationError("cannot render")

    monkeypatch.setattr(sim, "save_animation", broken)
    old = work / "run"
    assert main(["simulate", str(work / "scenario.yaml"), "--out", str(old)]) == 0
    capsys.readouterr()
    argv = ["simulate", str(work / "scenario.yaml"), "--set", "time.steps=7"]
    argv += ["--out", str(old), "--animate", str(work / "a.gif")]
    refuses(capsys, work, argv)


def test_a_new_set_replaces_the_old_one_whole_and_keeps_foreign_files(tmp_path: Path) -> None:
    dest = tmp_path / "run"
    dest.mkdir()
    (dest / "a.txt").write_text("old")
    (dest / "notes.md").write_text("mine")
    with outputs() as pub:
        stage = pub.directory(dest)
        (stage / "a.txt").write_text("new")
        (stage / "b.txt").write_text("new")
    assert {p.name: p.read_text() for p in dest.iterdir()} == {
        "a.txt": "new",
        "b.txt": "new",
        "notes.md": "mine",
    }
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_concurrent_publishers_never_mix(tmp_path: Path) -> None:
    dest = tmp_path / "run"
    names = [f"f{i}.txt" for i in range(6)]
    seen: list[set[str]] = []
    stop = threading.Event()

    def publish(tag: str) -> None:
        for _ in range(15):
            with outputs() as pub:
                stage = pub.directory(dest)
                for n in names:
                    (stage / n).write_text(tag)

    def read() -> None:
        # a reader holding the folder open reads one set: the folder it opened
        while not stop.is_set():
            try:
                fd = os.open(dest, os.O_RDONLY | os.O_DIRECTORY)
            except FileNotFoundError:
                continue
            try:
                got = set()
                for name in os.listdir(fd):
                    f = os.open(name, os.O_RDONLY, dir_fd=fd)
                    with os.fdopen(f) as fh:
                        got.add(fh.read())
                seen.append(got)
            except FileNotFoundError:  # the old folder was removed while being read
                pass
            finally:
                os.close(fd)

    reader = threading.Thread(target=read)
    reader.start()
    writers = [threading.Thread(target=publish, args=(t,)) for t in "AB"]
    for w in writers:
        w.start()
    for w in writers:
        w.join()
    stop.set()
    reader.join()
    final = {p.name: p.read_text() for p in dest.iterdir()}
    assert sorted(final) == names and len(set(final.values())) == 1
    # never files of both runs (an empty listing is an old folder being removed after a swap)
    assert any(seen) and all(len(s) <= 1 for s in seen), [s for s in seen if len(s) > 1][:3]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_check_output_probe_leaves_nothing(tmp_path: Path) -> None:
    check_output(tmp_path / "x" / "y" / "p.png", key="--plot", suffixes={".png"})
    check_output(tmp_path / "out", key="--out", kind="folder")
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------ 4b. special files and links as outputs

NODES = ["chardev", "fifo", "socket", "link-file", "link-folder", "link-stdout", "link-dangling"]


def _make_node(path: Path, kind: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Create ``path`` as a special file or a link (a target beside it for the links)."""
    if kind == "chardev":
        if os.geteuid() != 0:
            pytest.skip("mknod of a device node needs root")
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 7))  # as /dev/full
    elif kind == "fifo":
        os.mkfifo(path)
    elif kind == "socket":
        monkeypatch.chdir(path.parent)  # a relative name: socket paths are short
        with socket.socket(socket.AF_UNIX) as sock:
            sock.bind(path.name)
    elif kind == "link-file":
        (path.parent / "target.txt").write_text("the target")
        path.symlink_to("target.txt")
    elif kind == "link-folder":
        (path.parent / "target").mkdir()
        (path.parent / "target" / "inside.txt").write_text("inside")
        path.symlink_to("target")
    elif kind == "link-stdout":
        path.symlink_to("/proc/self/fd/1")
    else:
        path.symlink_to("nowhere")


def _node_state(folder: Path) -> dict[str, tuple[int, int, int, str, str]]:
    """Each entry's inode, mode, device number, link target and (regular files) content."""
    out = {}
    for p in sorted(folder.rglob("*")):
        st_ = p.lstat()
        target = os.readlink(p) if p.is_symlink() else ""
        text = p.read_text() if stat.S_ISREG(st_.st_mode) else ""
        out[str(p.relative_to(folder))] = (st_.st_ino, st_.st_mode, st_.st_rdev, target, text)
    return out


#: Each output option, the name its path needs and what is written there.
OUTPUT_OPTIONS = [
    (["convert", str(PAPER), "{}", "--to", "fis"], "out.fis", "OUT", "file"),
    (["design", str(PAPER), "--plot", "{}"], "plot.png", "--plot", "file"),
    (["optimize", str(PAPER), "-o", "{}"], "new.yaml", "--output", "file"),
    (["optimize", str(PAPER), "--plot", "{}"], "opt.png", "--plot", "file"),
    (["simulate", "{scen}", "--animate", "{}"], "run.gif", "--animate", "file"),
    (["simulate", "{scen}", "--out", "{}"], "run", "--out", "folder"),
    (["verify", str(PAPER), "--robots", "2", "--out", "{}"], "ver", "--out", "folder"),
    (["reproduce", "--quick", "--out", "{}"], "rep", "--out", "folder"),
]


@pytest.mark.parametrize("kind", NODES)
@pytest.mark.parametrize(("argv", "name", "key", "what"), OUTPUT_OPTIONS)
def test_special_files_and_links_are_refused_and_untouched(
    work: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    argv: list[str],
    name: str,
    key: str,
    what: str,
    kind: str,
) -> None:
    nodes = work / "nodes"
    nodes.mkdir()
    node = nodes / name
    _make_node(node, kind, monkeypatch)
    before = _node_state(nodes)
    scen = str(work / "scenario.yaml")
    args = [node.as_posix() if a == "{}" else scen if a == "{scen}" else a for a in argv]
    line = refuses(capsys, work, args)
    assert key in line and name in line, line
    if kind.startswith("link"):
        assert "symbolic link" in line and "not a link" in line, line
        assert ("--json" in line) == (kind == "link-stdout"), line
    else:
        assert {"chardev": "character device", "fifo": "FIFO", "socket": "socket"}[kind] in line
    assert f"expected a {what}" in line, line
    assert _node_state(nodes) == before


@pytest.mark.slow
def test_a_device_node_is_refused_by_a_process(work: Path) -> None:
    if os.geteuid() != 0:
        pytest.skip("mknod of a device node needs root")
    node = work / "full.fis"
    os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # as /dev/null
    before = _node_state(work)
    proc = cli("convert", str(PAPER), str(node), "--to", "fis", cwd=work)
    assert proc.returncode == 2 and "character device" in _one_error_line(proc.stderr)
    assert stat.S_ISCHR(node.lstat().st_mode) and _node_state(work) == before


@pytest.mark.slow
def test_a_link_to_stdout_is_refused_by_a_process(work: Path) -> None:
    link = work / "stdout.png"
    link.symlink_to("/dev/stdout")
    proc = cli("design", str(PAPER), "--plot", str(link), cwd=work)
    assert proc.returncode == 2 and proc.stdout == ""
    assert "--json" in _one_error_line(proc.stderr)
    assert os.readlink(link) == "/dev/stdout"


# --------------------------------------------------------------- 6b. faults of the environment


def _env_with(**extra: str) -> dict[str, str]:
    return {**_env(), **extra}


def _closed_stdout() -> None:  # pragma: no cover - runs in the child
    _limit_memory()
    os.close(1)


@pytest.mark.slow
def test_a_closed_stdout_is_silence(work: Path) -> None:
    for argv in (["design", str(PAPER)], ["design", str(PAPER), "--json", "--plot", "p.png"]):
        proc = subprocess.run(
            [sys.executable, "-m", "fuzzynsb", *argv],
            cwd=work,
            stderr=subprocess.PIPE,
            text=True,
            timeout=60,
            preexec_fn=_closed_stdout,
            env=_env(),
            check=False,
        )
        assert (proc.returncode, proc.stderr) == (0, ""), proc.stderr  # as if to /dev/null
    assert (work / "p.png").stat().st_size > 10_000  # the file outputs are still written


@pytest.mark.slow
@pytest.mark.parametrize("argv", [["design", str(PAPER)], ["design", str(PAPER), "--json"]])
def test_a_full_stdout_is_one_line(work: Path, argv: list[str]) -> None:
    with open("/dev/full", "w") as full:
        proc = cli(*argv, cwd=work, stdout=full, stderr=subprocess.PIPE)
    assert proc.returncode == 2
    assert "cannot write to standard output: No space left" in _one_error_line(proc.stderr)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("NUMBA_NUM_THREADS", "0"),
        ("NUMBA_NUM_THREADS", "-1"),
        ("NUMBA_NUM_THREADS", "two"),
        ("NUMBA_NUM_THREADS", "100000"),  # numba crashes starting that many threads
        ("MPLBACKEND", "nosuch"),
        ("MPLBACKEND", "module"),
    ],
)
def test_bad_environment_variables_are_one_line(work: Path, name: str, value: str) -> None:
    before = _tree(work)
    for argv in (
        ["design", str(PAPER), "--plot", "p.png"],
        ["simulate", "scenario.yaml", "--out", "run"],
    ):
        proc = cli(*argv, cwd=work, env=_env_with(**{name: value}))
        assert proc.returncode == 2 and proc.stdout == ""
        line = _one_error_line(proc.stderr)
        assert line.startswith(f"fuzzynsb: error: environment variable {name}:"), line
        assert repr(value) in line
    assert _tree(work) == before
    top = cli("--help", cwd=work, env=_env_with(**{name: value}))  # no command: nothing to check
    assert top.returncode == 0 and top.stderr == "" and "COMMAND" in top.stdout


@pytest.mark.slow
def test_good_environment_variables_pass(work: Path) -> None:
    env = _env_with(NUMBA_NUM_THREADS="1", MPLBACKEND="Agg")
    proc = cli("simulate", "scenario.yaml", "--out", "run", cwd=work, env=env)
    assert proc.returncode == 0 and proc.stderr == ""
    assert (work / "run" / "metrics.json").is_file()


@pytest.mark.slow
def test_an_ascii_terminal_gets_escapes(work: Path) -> None:
    text = PAPER.read_text()
    assert "\ndescription:" in "\n" + text
    rules = work / "caf\u00e9.yaml"
    rules.write_text(
        "\n".join(
            'description: "Caf\u00e9 \u2013 \u03a9 \u2713"'
            if line.startswith("description:")
            else line
            for line in text.splitlines()
        )
    )
    env = _env_with(PYTHONIOENCODING="ascii")
    proc = cli("design", str(rules), cwd=work, env=env)
    assert proc.returncode == 0 and proc.stderr == ""
    assert "Caf\\xe9 \\u2013 \\u03a9 \\u2713" in proc.stdout and proc.stdout.isascii()
    proc = cli("design", str(rules), "--distance", "\u03a9", cwd=work, env=env)
    assert proc.returncode == 2 and "\\u03a9" in _one_error_line(proc.stderr)


HUGE = "9" * 5000  # over Python's 4,300-digit limit of int("...")


@pytest.mark.parametrize(
    "override",
    [
        f"robots.init.box[{HUGE}]=1",
        f"robots.init.box[0][{HUGE}]=1",
        f"obstacles[{HUGE}].at=[1, 2]",
        f"robots.count={HUGE}",
        f"robots.seed=-{HUGE}",
        f"time.steps=0x{'f' * 5000}",
    ],
)
def test_huge_integers_in_overrides(
    work: Path, capsys: pytest.CaptureFixture[str], override: str
) -> None:
    line = refuses(capsys, work, ["simulate", str(work / "scenario.yaml"), "--set", override])
    assert ("digits" in line or "characters long" in line) and "override" in line, line


def test_huge_integers_in_files(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scen = work / "huge.yaml"
    scen.write_text(SCENARIO.replace("count: 6", f"count: {HUGE}"))
    line = refuses(capsys, work, ["simulate", str(scen)])
    assert "huge.yaml:2:" in line and "an integer 5000 characters long" in line
    rules = work / "huge-rules.yaml"
    rules.write_text(PAPER.read_text().replace("distance: 10.0", f"distance: {HUGE}"))
    line = refuses(capsys, work, ["design", str(rules)])
    assert "huge-rules.yaml:" in line and "an integer 5000 characters long" in line


# ------------------------------------------------------------------ 7. strict JSON output


def _strict(text: str) -> Any:
    def bad(name: str) -> Any:
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=bad)


def test_json_text_is_strict() -> None:
    data = {"a": float("nan"), "b": [float("inf"), -float("inf"), 1.0], "c": (2.5,)}
    assert _strict(json_text(data)) == {"a": None, "b": [None, None, 1.0], "c": [2.5]}


def test_command_json_is_strict(work: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scen = str(work / "scenario.yaml")
    # one robot: ratios and distances between robots are undefined
    out = work / "o"
    assert main(["simulate", scen, "--set", "robots.count=1", "--json", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    metrics = _strict(captured.out)
    assert metrics["min_pair_distance"] is None  # one robot has no pair
    assert _strict((out / "metrics.json").read_text())["min_pair_distance"] is None
    assert main(["design", str(PAPER), "--json"]) == 0
    _strict(capsys.readouterr().out)


# ------------------------------------------------------------------------- 8. messages


@pytest.mark.parametrize(
    "argv",
    [
        [],
        ["bogus"],
        ["design"],
        ["design", str(PAPER), "--nope"],
        ["verify", str(PAPER), "--robots", "two"],
        ["simulate", "x.yaml", "--set"],
        ["optimize", str(PAPER), "--objective", "fastest"],
    ],
)
def test_usage_errors_are_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    line = refuses(capsys, tmp_path, argv)
    assert line.startswith("fuzzynsb") and "--help" in line


@pytest.mark.slow
def test_one_robot_and_one_dimension_are_quiet(
    work: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scen = str(work / "scenario.yaml")
    for extra in (
        ["--set", "robots.count=1"],
        ["--set", "robots.dim=1", "--set", "robots.init={box: [[0], [60]]}"],
    ):
        out = work / ("o" + str(len(extra)))
        assert main(["simulate", scen, *extra, "--out", str(out)]) == 0
        assert capsys.readouterr().err == ""
        assert (out / "radius.png").stat().st_size > 10_000  # something is drawn


@pytest.mark.slow
def test_broken_pipe_is_quiet(work: Path) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "fuzzynsb", "design", str(PAPER)],
        cwd=work,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=_limit_memory,
        env=_env(),
    )
    assert proc.stdout is not None and proc.stderr is not None
    # the reader goes away before the report is written (as `| head -c 0` does; reading a few
    # bytes first would race: a report shorter than the pipe buffer is then already written)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    proc.stderr.close()
    assert proc.wait(timeout=60) == 141 and err == ""


def test_help_imports_no_numpy(tmp_path: Path) -> None:
    code = (
        "import sys\nfrom fuzzynsb.cli import main\n"
        "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in "
        "('numpy', 'scipy', 'matplotlib', 'skfuzzy', 'sympy', 'cvxpy'))\n"
        "mods = sorted(m for m in sys.modules if m.startswith('fuzzynsb.cli.') "
        "and m != 'fuzzynsb.cli.commands')\n"
        "print(bad, mods)\n"
    )
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", code],
        capture_output=True,
        text=True,
        env=_env(),
        timeout=60,
        check=True,
    )
    assert proc.stdout.strip().splitlines()[-1] == "[] []"
    assert " numpy" not in proc.stderr  # -X importtime lists every module imported


def _long_key_file(work: Path) -> Path:
    bad = work / "longkey.yaml"
    bad.write_text(PAPER.read_text() + '? "bad\\0key\\e[31m' + "x" * 300_000 + '"\n: 1\n')
    return bad


def _long_value_file(work: Path) -> Path:
    bad = work / "longvalue.yaml"
    value = '"\\0\\e[2J' + "y" * 300_000 + '"'
    bad.write_text(PAPER.read_text().replace("distance: 10.0", f"distance: {value}"))
    return bad


@pytest.mark.parametrize(
    "make",
    [
        lambda w: ["design", str(_long_key_file(w))],
        lambda w: ["verify", str(_long_value_file(w)), "--robots", "2"],
        lambda w: ["verify", str(PAPER), "--robots", "9" * 100_000],  # a usage error
        lambda w: ["simulate", str(w / "scenario.yaml"), "--set", "a" * 100_000 + "=1"],
        lambda w: ["simulate", str(w / "scenario.yaml"), "--set", "gains.k_vg=\x1b[2J\x07"],
        lambda w: ["convert", str(PAPER), str(w / ("\x1b[31m" + "z" * 200 + ".fis")), "--to", "x"],
    ],
)
def test_error_lines_are_bounded_and_escaped(
    work: Path, capsys: pytest.CaptureFixture[str], make: Any
) -> None:
    argv = make(work)
    line = refuses(capsys, work, argv)
    assert len(line) <= MAX_MESSAGE and line.isprintable(), line[:300]
    quoted = [w for w in line.split() if len(w) > MAX_QUOTED]
    assert not quoted, quoted[0][:100]
    if "\\0" in " ".join(argv) or "longkey" in argv[1] or "longvalue" in argv[1]:
        assert "\\x00" in line and "\\x1b" in line, line[:300]


@pytest.mark.parametrize("value", ["nan", "-1", "0", "inf", "ten"])
def test_a_bad_distance_comment_is_named(
    work: Path, capsys: pytest.CaptureFixture[str], value: str
) -> None:
    fis = work / "bad.fis"
    text = (EXAMPLES / "paper.fis").read_text()
    assert "% fuzzynsb: distance=10" in text
    fis.write_text(text.replace("distance=10", f"distance={value}"))
    line = refuses(capsys, work, ["design", str(fis)])
    assert f"distance={value!r} is not a finite number > 0" in line, line
    assert main(["design", str(fis), "--distance", "10"]) == 0  # --distance still decides
    capsys.readouterr()


# ------------------------------------------------ mutations of valid files through every command

ODD = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**12), 10**12),
    st.sampled_from([1e308, -1e308, 1e-308, 0.0, -0.0, 10**400, 2**63]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=6),
    st.lists(st.integers(-3, 3), max_size=3),
    st.just({"a": 1}),
)


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    yield prefix
    items = (
        node.items()
        if isinstance(node, dict)
        else enumerate(node)
        if isinstance(node, list)
        else ()
    )
    for k, v in items:
        yield from _paths(v, (*prefix, k))


def _mutate(doc: Any, path: tuple[Any, ...], how: str, value: Any) -> Any:
    doc = copy.deepcopy(doc)
    if not path:
        return value
    parent = doc
    for k in path[:-1]:
        parent = parent[k]
    key = path[-1]
    if how == "delete" and isinstance(parent, dict):
        del parent[key]
    elif how == "duplicate" and isinstance(parent, list):
        parent.insert(key, copy.deepcopy(parent[key]))
    elif how == "retype":
        parent[key] = str(parent[key]) if not isinstance(parent[key], str) else [parent[key]]
    else:
        parent[key] = value
    return doc


RULES_DOC = yaml.safe_load(PAPER.read_text())
SCEN_DOC = yaml.safe_load(SCENARIO)


def _dump(doc: Any) -> str:
    try:
        return yaml.safe_dump(doc)
    except (yaml.YAMLError, OverflowError, ValueError):  # e.g. 10**400 has no YAML form
        return "x: [unclosed\n"


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=st.data())
def test_mutated_files_through_every_command(
    data: st.DataObject, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rules_doc = RULES_DOC
    path = data.draw(st.sampled_from(list(_paths(rules_doc))))
    how = data.draw(st.sampled_from(["delete", "duplicate", "retype", "replace"]))
    mutated = _mutate(rules_doc, path, how, data.draw(ODD))
    folder = tmp_path / f"case{len(list(tmp_path.iterdir()))}"
    folder.mkdir()
    rules = folder / "rules.yaml"
    rules.write_text(_dump(mutated))
    spath = data.draw(st.sampled_from(list(_paths(SCEN_DOC))))
    scen = _mutate(
        SCEN_DOC, spath, data.draw(st.sampled_from(["delete", "replace"])), data.draw(ODD)
    )
    if isinstance(scen, dict):
        scen["rules"] = str(rules) if data.draw(st.booleans()) else str(PAPER)
        scen.setdefault("time", {})
        if isinstance(scen["time"], dict):
            scen["time"]["steps"] = (
                min(40, scen["time"].get("steps", 40))
                if isinstance(scen["time"].get("steps", 40), int)
                else scen["time"]["steps"]
            )
    (folder / "scenario.yaml").write_text(_dump(scen))
    command = data.draw(st.sampled_from(["design", "simulate", "verify", "optimize", "reproduce"]))
    argv = {
        "design": ["design", str(rules)],
        "simulate": ["simulate", str(folder / "scenario.yaml"), "--out", str(folder / "o")],
        "verify": ["verify", str(rules), "--robots", "2", "--runs", "2", "--steps", "200"],
        "optimize": ["optimize", str(rules), "--samples", "4", "--robots", "3"],
        "reproduce": ["reproduce", "--rules", str(rules), "--out", str(folder / "r")],
    }[command]
    if command in ("verify", "optimize", "reproduce"):
        # a mutated design that still loads would run the whole command: only its refusal is
        # of interest here (the valid runs are the commands' own tests)
        from fuzzynsb.errors import RuleFileError
        from fuzzynsb.fuzzy.design import load_design

        try:
            load_design(rules)
        except RuleFileError:
            pass
        else:
            argv = ["design", str(rules)]
    code = main(argv)
    err = capsys.readouterr().err
    assert code in (0, 1, 2), (code, err)
    assert "Traceback" not in err
    if code == 2:
        _one_error_line(err)
        assert sorted(p.name for p in folder.iterdir()) == ["rules.yaml", "scenario.yaml"]
    else:
        assert err == "" or len(err.splitlines()) == 1, err
