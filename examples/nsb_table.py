"""Regenerate the side-by-side table of ``docs/nsb.rst``: the paper's composition vs each option.

Run from the repository root (a few minutes on one core)::

    python examples/nsb_table.py > /tmp/nsb_table.rst

Every row is one :func:`fuzzynsb.swarm.simulate.simulate` run of a scenario in ``examples/``
with ``--set``-style overrides; the printed cells are the run's ``metrics()``. The first table
compares every option on the fields of :data:`FIELDS`; the second the paper's composition and
all options together on every field with 10 and 40 robots (:data:`SIZES`).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from fuzzynsb.swarm.scenario import load_scenario
from fuzzynsb.swarm.simulate import simulate

EXAMPLES = Path(__file__).resolve().parent

#: The options compared, as ``--set`` overrides.
OPTIONS: dict[str, list[str]] = {
    "paper": [],
    "safety 2": ["robots.safe_distance=2"],
    "centroid": ["goal.task=centroid"],
    "hysteresis 0.2": ["nsb.hysteresis=0.2"],
    "escape": ["nsb.escape=true"],
    "all": [
        "robots.safe_distance=2",
        "goal.task=centroid",
        "nsb.hysteresis=0.2",
        "nsb.escape=true",
        "time.adaptive=true",
    ],
}

#: The fields: (label, scenario file, overrides).
FIELDS: list[tuple[str, str, list[str]]] = [
    ("obstacles, 10 robots", "obstacles.yaml", ["robots.count=10"]),
    ("obstacles, 40 robots", "obstacles.yaml", ["robots.count=40"]),
    ("behind, 20 robots", "behind.yaml", []),
    ("behind, 1 robot", "behind.yaml", ["robots={init: {positions: [[50, 50]]}}"]),
    ("forest, 20 robots", "forest.yaml", []),
]


#: The fields and swarm sizes of the second table (paper vs all).
SIZES: list[tuple[str, str, list[str]]] = [
    (f"{name}, {count} robots", f"{name}.yaml", [f"robots.count={count}"])
    for name in ("obstacles", "behind", "forest")
    for count in (10, 40)
]


def _cell(x: object, digits: int = 2) -> str:
    if x is None:
        return "--"
    if isinstance(x, float):
        return f"{x:.{digits}f}"
    return str(x)


def row(field: str, option: str, metrics: dict[str, object]) -> list[str]:
    """One table row."""
    m = metrics
    return [
        field,
        option,
        str(m["status"]),
        _cell(m["reached_goal"]),
        _cell(m["centroid_goal_distance"], 1),
        _cell(m["arrival_time"], 1),
        _cell(m["min_pair_distance"], 3),
        _cell(m["min_obstacle_clearance"]),
        f"{m['goal_switches']} / {m['obstacle_switches']}",
        _cell(m["final_max_radius"], 1),
    ]


HEADER = [
    "field",
    "option",
    "status",
    "reached (robots)",
    "centroid to goal",
    "time to goal",
    "min robot distance",
    "min clearance",
    "switches goal / obstacle",
    "final radius",
]


def table(fields: list[tuple[str, str, list[str]]], options: dict[str, list[str]]) -> None:
    """Print one RST list-table (progress on stderr)."""
    print(".. list-table::\n   :header-rows: 1\n")
    rows = [HEADER]
    for label, name, base in fields:
        for option, extra in options.items():
            start = time.perf_counter()
            run = simulate(load_scenario(EXAMPLES / name, overrides=[*base, *extra]))
            rows.append(row(label, option, run.metrics()))
            print(f"{label} / {option}: {time.perf_counter() - start:.1f} s", file=sys.stderr)
    for r in rows:
        print("   * - " + "\n     - ".join(r))
    print()


def main() -> int:
    """Print both tables."""
    table(FIELDS, OPTIONS)
    table(SIZES, {key: OPTIONS[key] for key in ("paper", "all")})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
