"""Each command imports only what its path needs: the heavy modules it must not load.

Run in a fresh interpreter per command (``sys.modules`` of this test process has everything).
Start-up *times* are measured in ``benchmarks/bench_startup.py``, not here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

#: Third-party packages whose import costs a noticeable part of a second or more.
HEAVY = ("numpy", "scipy", "sympy", "matplotlib", "numba", "cvxpy", "distributed", "skfuzzy")

PROBE = """
import contextlib, io, json, sys
from fuzzynsb.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    code = main(sys.argv[1:])
print(json.dumps([code, sorted(m for m in sys.modules if m.split(".")[0] in {heavy})]))
"""


def loaded(*argv: str, cwd: Path) -> tuple[int, set[str]]:
    """Exit code and the heavy top-level packages ``fuzzynsb ARGV`` imported."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run(
        [sys.executable, "-c", PROBE.format(heavy=set(HEAVY)), *argv],
        capture_output=True,
        text=True,
        check=True,
        cwd=cwd,
        env=env,
        timeout=120,
    )
    code, modules = json.loads(out.stdout.strip().splitlines()[-1])
    return int(code), {m.split(".")[0] for m in modules}


@pytest.mark.slow
@pytest.mark.parametrize(
    ("argv", "allowed"),
    [
        (["--help"], set()),
        (["simulate", "--help"], set()),
        (["verify", "--help"], {"numpy"}),
        (["design", str(EXAMPLES / "paper.yaml")], {"numpy"}),
        (["design", str(EXAMPLES / "paper.yaml"), "--json"], {"numpy"}),
        (["design", str(EXAMPLES / "gaussian.yaml")], {"numpy"}),
        (["convert", str(EXAMPLES / "paper.yaml"), "out.fis"], {"numpy"}),
        (
            [
                "simulate",
                str(EXAMPLES / "aggregation.yaml"),
                "--set",
                "robots.count=10",
                "--set",
                "time.steps=5",
                "--json",
            ],
            {"numpy", "numba", "scipy"},  # the compiled pair kernel (numba imports scipy)
        ),
    ],
)
def test_commands_import_only_what_they_need(
    argv: list[str], allowed: set[str], tmp_path: Path
) -> None:
    code, modules = loaded(*argv, cwd=tmp_path)
    assert code == 0
    assert modules <= allowed, sorted(modules - allowed)


@pytest.mark.slow
def test_plot_option_loads_matplotlib(tmp_path: Path) -> None:
    """The pin is on the path, not on the package: ``--plot`` does load matplotlib."""
    code, modules = loaded("design", str(EXAMPLES / "paper.yaml"), "--plot", "f.png", cwd=tmp_path)
    assert code == 0 and "matplotlib" in modules
    assert (tmp_path / "f.png").is_file()
