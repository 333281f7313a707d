"""Every figure the toolkit draws, with matplotlib's object API (no ``pyplot`` state).

Each function returns a :class:`matplotlib.figure.Figure`; :func:`save_figure` writes one
atomically. Importing this package imports matplotlib (``import fuzzynsb`` and the command
line's ``--help`` do not import it).

May import: everything below it (up to :mod:`fuzzynsb.experiments`, for the result types it
draws), numpy, matplotlib, Pillow.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.plotting.design import design_figure as design_figure
    from fuzzynsb.plotting.optimize import optimize_figure as optimize_figure
    from fuzzynsb.plotting.output import save_figure as save_figure
    from fuzzynsb.plotting.paper import figure5 as figure5
    from fuzzynsb.plotting.paper import figure6 as figure6
    from fuzzynsb.plotting.paper import figure7 as figure7
    from fuzzynsb.plotting.simulation import radius_figure as radius_figure
    from fuzzynsb.plotting.simulation import save_animation as save_animation
    from fuzzynsb.plotting.simulation import trajectories_figure as trajectories_figure
    from fuzzynsb.plotting.simulation import view_limits as view_limits

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "design_figure": "fuzzynsb.plotting.design",
    "optimize_figure": "fuzzynsb.plotting.optimize",
    "save_figure": "fuzzynsb.plotting.output",
    "figure5": "fuzzynsb.plotting.paper",
    "figure6": "fuzzynsb.plotting.paper",
    "figure7": "fuzzynsb.plotting.paper",
    "radius_figure": "fuzzynsb.plotting.simulation",
    "save_animation": "fuzzynsb.plotting.simulation",
    "trajectories_figure": "fuzzynsb.plotting.simulation",
    "view_limits": "fuzzynsb.plotting.simulation",
}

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

__getattr__, __dir__ = lazy_exports("fuzzynsb.plotting", _EXPORTS, globals(), __all__)
