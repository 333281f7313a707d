"""Writing a figure to disk: atomically, the format from the file name's extension.

:data:`FIGURE_SUFFIXES` are the extensions matplotlib's default canvas writes (checked against
matplotlib in the tests), and :data:`ANIMATION_SUFFIXES` those of
:func:`fuzzynsb.plotting.simulation.save_animation`; the command line checks a ``--plot`` or
``--animate`` path against them before computing anything
(:func:`fuzzynsb.io.atomic.check_output`).

>>> ".png" in FIGURE_SUFFIXES, ".gif" in ANIMATION_SUFFIXES, ".txt" in FIGURE_SUFFIXES
(True, True, False)
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from fuzzynsb.io.atomic import atomic_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["ANIMATION_SUFFIXES", "FIGURE_SUFFIXES", "save_figure"]

#: File extensions a figure can be saved as (the format follows the extension).
FIGURE_SUFFIXES: frozenset[str] = frozenset(
    {".avif", ".eps", ".gif", ".jpeg", ".jpg", ".pdf", ".pgf", ".png", ".ps", ".raw", ".rgba"}
    | {".svg", ".svgz", ".tif", ".tiff", ".webp"}
)
#: File extensions of an animation (an animated GIF, written with pillow).
ANIMATION_SUFFIXES: frozenset[str] = frozenset({".gif"})


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 120) -> Path:
    """Save ``fig`` to ``path`` atomically (format from the extension); return the path."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi)
    return Path(path)
