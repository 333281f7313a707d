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


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    """Pure aggregation of four robots at :data:`POSITIONS`, 300 steps."""
    return write(
        tmp_path / "scenario.yaml",
        f"rules: {EXAMPLES / 'paper.yaml'}\n"
        f"robots: {{count: 4, dim: 2, init: {{positions: {POSITIONS}}}}}\n"
        "time: {dt: 0.05, steps: 300, tol: 0.0}\n",
    )


@pytest.fixture
def box_scenario(tmp_path: Path) -> Path:
    """Aggregation in a random box (seeded), 400 steps: for grids over robots and seeds."""
    return write(
        tmp_path / "box.yaml",
        f"rules: {EXAMPLES / 'paper.yaml'}\n"
        "robots: {count: 4, dim: 2, init: {box: [[0, 0], [30, 30]]}, seed: 1}\n"
        "time: {dt: 0.05, steps: 400, tol: 0.0}\n",
    )


@pytest.fixture
def certify_sweep(tmp_path: Path) -> Path:
    """Six certify points: N = 3, 4, 5 x distance 10, 30 of examples/strong.yaml."""
    return write(
        tmp_path / "certify.yaml",
        f"task: certify\nrules: {EXAMPLES / 'strong.yaml'}\n"
        "grid:\n  robots: [3, 4, 5]\n  distance: [10, 30]\n",
    )
