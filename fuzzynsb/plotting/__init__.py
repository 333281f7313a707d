"""Every figure the toolkit draws, with matplotlib's object API (no ``pyplot`` state).

Each function returns a :class:`matplotlib.figure.Figure`; :func:`save_figure` writes one
atomically. Importing this package imports matplotlib (``import fuzzynsb`` and the command
line's ``--help`` do not import it).

May import: everything below it (up to :mod:`fuzzynsb.experiments`, for the result types it
draws), numpy, matplotlib, Pillow.
"""

from __future__ import annotations

from fuzzynsb.plotting.design import design_figure
from fuzzynsb.plotting.optimize import optimize_figure
from fuzzynsb.plotting.output import save_figure
from fuzzynsb.plotting.paper import figure5, figure6, figure7
from fuzzynsb.plotting.simulation import (
    radius_figure,
    save_animation,
    trajectories_figure,
    view_limits,
)

__all__ = [
    "design_figure",
    "figure5",
    "figure6",
    "figure7",
    "optimize_figure",
    "radius_figure",
    "save_animation",
    "save_figure",
    "trajectories_figure",
    "view_limits",
]
