"""Fixtures of the sweep tests: tiny scenarios and sweep files written into ``tmp_path``."""

from __future__ import annotations

from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

#: Four robots at explicit positions (independent of the package's random draws).
POSITIONS = [[0.0, 0.0], [14.0, 1.0], [3.0, 12.0], [15.0, 16.0]]


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def aggregation(path: Path, init: str, steps: int, seed: int = 1) -> Path:
    """A pure-aggregation scenario of four robots in the plane (``init`` as in the file)."""
    robots = f"{{count: 4, dim: 2, init: {init}, seed: {seed}}}"
    time = f"{{dt: 0.05, steps: {steps}, tol: 0.0}}"
    return write(path, f"rules: {EXAMPLES / 'paper.yaml'}\nrobots: {robots}\ntime: {time}\n")


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    """Four robots at :data:`POSITIONS`, 300 steps."""
    return aggregation(tmp_path / "scenario.yaml", f"{{positions: {POSITIONS}}}", 300)


@pytest.fixture
def box_scenario(tmp_path: Path) -> Path:
    """Four robots in a random box (seeded), 400 steps: for grids over robots and seeds."""
    return aggregation(tmp_path / "box.yaml", "{box: [[0, 0], [30, 30]]}", 400)


@pytest.fixture
def certify_sweep(tmp_path: Path) -> Path:
    """Six certify points: N = 3, 4, 5 x distance 10, 30 of examples/strong.yaml."""
    return write(
        tmp_path / "certify.yaml",
        f"task: certify\nrules: {EXAMPLES / 'strong.yaml'}\n"
        "grid:\n  robots: [3, 4, 5]\n  distance: [10, 30]\n",
    )
