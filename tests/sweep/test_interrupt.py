"""Ctrl-C: a sweep stops promptly with exit 130 and keeps what finished; the rerun computes
only the missing points, and its table equals an uninterrupted run's."""

from __future__ import annotations

import csv
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fuzzynsb.cli import main
from fuzzynsb.sweep.spec import load_sweep
from fuzzynsb.sweep.study import run_sweep
from tests.sweep.conftest import aggregation, write

ROOT = Path(__file__).resolve().parents[2]


def _table(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return [{k: v for k, v in r.items() if k != "elapsed"} for r in csv.DictReader(fh)]


@pytest.mark.slow
def test_interrupt_then_rerun(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    scenario = aggregation(tmp_path / "box.yaml", "{box: [[0, 0], [30, 30]]}", 2500, seed=0)
    sweep = write(
        tmp_path / "s.yaml",
        f"task: simulate\nscenario: {scenario}\nrepeat: 2\ngrid:\n  robots: [3, 4, 5]\n",
    )
    out = tmp_path / "out"
    code = "import sys; from fuzzynsb.cli import main; sys.exit(main(sys.argv[1:]))"
    args = [sys.executable, "-c", code, "sweep", str(sweep), "--out", str(out)]
    proc = subprocess.Popen(
        [*args, "--workers", "2"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    guard = iter(range(2400))  # a hang guard in polls, not seconds
    while len(list((out / "points").glob("*.json"))) < 2:
        assert proc.poll() is None, proc.communicate()
        assert next(guard, None) is not None
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "interrupted" in err
    kept = len(list((out / "points").glob("*.json")))
    assert 2 <= kept < 6
    partial = _table(out / "results.csv")
    assert sum(r["status"] == "ok" for r in partial) == kept
    assert sum(r["status"] == "missing" for r in partial) == 6 - kept

    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert (summary["computed"], summary["reused"], summary["failed"]) == (6 - kept, kept, 0)
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "whole"), "--workers", "1"]) == 0
    assert _table(out / "results.csv") == _table(tmp_path / "whole" / "results.csv")
    assert (out / "radius.png").is_file()


@pytest.mark.slow
def test_interrupt_in_process_keeps_finished_points(tmp_path: Path) -> None:
    scenario = aggregation(tmp_path / "box.yaml", "{box: [[0, 0], [30, 30]]}", 300, seed=0)
    spec = load_sweep(
        write(
            tmp_path / "s.yaml",
            f"task: simulate\nscenario: {scenario}\ngrid: {{robots: [3, 4, 5, 6]}}\n",
        )
    )
    seen: list[object] = []

    def interrupt(_row: object, now: bool) -> None:
        seen.append(now)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, tmp_path / "out", workers=1, on_row=interrupt)
    assert [r["status"] for r in _table(tmp_path / "out" / "results.csv")] == [
        "ok",
        "ok",
        "missing",
        "missing",
    ]
    rerun = run_sweep(spec, tmp_path / "out", workers=1)
    assert (rerun.computed, rerun.reused) == (2, 2)
    assert run_sweep(spec, tmp_path / "whole", workers=1).computed == 4
    assert _table(tmp_path / "out" / "results.csv") == _table(tmp_path / "whole" / "results.csv")
