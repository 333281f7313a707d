"""The sizes of every experiment :func:`~fuzzynsb.experiments.reproduce.reproduce` runs.

:func:`default_options` gives the full run and the quick one (``fuzzynsb reproduce --quick``);
:func:`plan_size` counts their simulations.

>>> plan_size(default_options(quick=True))
19
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from fuzzynsb.experiments.data import TABLE1_DISTANCES, TABLE1_ROBOTS

__all__ = ["ReproduceOptions", "default_options", "plan_size"]


@dataclass(frozen=True)
class ReproduceOptions:
    """Sizes of every experiment (:func:`default_options` gives the full and quick sets).

    Attributes
    ----------
    quick:
        Whether this is the reduced run.
    robots, distances:
        Table 1's :math:`N` and :math:`\\sigma_s^*` values.
    seeds:
        Seeds of the initial positions, per Table 1 row.
    box_factor:
        Table 1 robots start uniformly in :math:`[0, \\text{box\\_factor}\\cdot\\sigma_s^*]^2`.
    dt, tol:
        Euler step and convergence threshold (largest speed below ``tol * d``).
    table_steps:
        Step cap of the Table 1 runs.
    fig5_robots, fig5_steps:
        Fig. 5 swarm size and step cap (same field as Table 1 at :math:`\\sigma_s^* = 10`).
    fig6_robots, fig6_steps:
        The two swarm sizes of Fig. 6 and the step count.
    fig7_robots, fig7_steps, k_vo, k_vg:
        Fig. 7 swarm size, step count and the gain grid.
    save_every:
        Frame interval of the NSB runs (time resolution of the time to goal).
    """

    quick: bool
    robots: tuple[int, ...] = TABLE1_ROBOTS
    distances: tuple[int, ...] = TABLE1_DISTANCES
    seeds: tuple[int, ...] = (1, 2, 3, 4, 5)
    box_factor: float = 50.0
    dt: float = 0.05
    tol: float = 1e-4
    table_steps: int = 30000
    fig5_robots: int = 20
    fig5_steps: int = 30000
    fig6_robots: tuple[int, ...] = (10, 40)
    fig6_steps: int = 6000
    fig7_robots: int = 20
    fig7_steps: int = 9000
    k_vo: tuple[float, ...] = (-0.5, -1.0, -2.0)
    k_vg: tuple[float, ...] = (0.01, 0.02, 0.05)
    save_every: int = 5

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready copy: every attribute, in order (tuples as lists)."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = list(value) if isinstance(value, tuple) else value
        return out


def default_options(*, quick: bool = False) -> ReproduceOptions:
    """The full run (5 seeds, runs to convergence) or the quick one (``--quick``).

    The quick run uses two seeds, a smaller initial field (side :math:`10\\,\\sigma_s^*`, so
    the swarms still converge in few steps), smaller swarms and a 2 x 2 gain grid.

    >>> default_options(quick=True).seeds
    (1, 2)
    """
    if not quick:
        return ReproduceOptions(quick=False)
    return ReproduceOptions(
        quick=True,
        seeds=(1, 2),
        box_factor=10.0,
        table_steps=10000,
        fig5_robots=10,
        fig5_steps=4000,
        fig6_robots=(5, 10),
        fig6_steps=1500,
        fig7_robots=8,
        fig7_steps=1500,
        k_vo=(-0.5, -2.0),
        k_vg=(0.05, 0.1),
        save_every=5,
    )


def plan_size(options: ReproduceOptions) -> int:
    """Number of simulations :func:`reproduce` runs (units of its ``progress`` callback)."""
    table = len(options.robots) * len(options.distances) * len(options.seeds)
    return table + 1 + len(options.fig6_robots) + len(options.k_vo) * len(options.k_vg)
