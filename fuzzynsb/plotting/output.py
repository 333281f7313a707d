"""Writing a figure to disk: atomically, the format from the file name's extension."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from fuzzynsb.io.atomic import atomic_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["save_figure"]


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 120) -> Path:
    """Save ``fig`` to ``path`` atomically (format from the extension); return the path."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi)
    return Path(path)
