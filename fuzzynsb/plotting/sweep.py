"""The figures of ``fuzzynsb sweep``: radii against N per design, a heat map over two axes.

Both read the rows of the results table (:func:`fuzzynsb.sweep.results.table`); failed and
missing points are left out, and so are values that were not proved (empty cells).

* :func:`radius_figure` -- for each combination of the other grid values (a "design"), the
  certified bounds and the observed (or equilibrium) radius against the swarm size, the
  largest over the seeds;
* :func:`heatmap_figure` -- one column of the table over two numeric grid axes (the largest
  over the other axes).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

__all__ = ["BOUND_COLUMNS", "OBSERVED_COLUMNS", "heatmap_figure", "plot_columns", "radius_figure"]

#: Certified radius columns, in the order they are plotted (solid lines).
BOUND_COLUMNS: tuple[str, ...] = ("bound", "R_star", "eventual")
#: Measured radius columns (dashed lines): observed in simulations, widest equilibrium.
OBSERVED_COLUMNS: tuple[str, ...] = (
    "observed_max_radius",
    "equilibrium_radius",
    "final_max_radius",
)
_SKIP = ("seed", "budget")
_STYLE = {"bound": "-", "R_star": "-", "eventual": ":", "equilibrium_radius": "-."}


def _num(x: Any) -> float | None:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        return None
    return float(x)


def plot_columns(head: Sequence[str]) -> tuple[list[str], list[str]]:
    """The bound and observed columns present in ``head``.

    >>> plot_columns(["robots", "R_star", "eventual", "status"])
    (['R_star', 'eventual'], [])
    """
    return [c for c in BOUND_COLUMNS if c in head], [c for c in OBSERVED_COLUMNS if c in head]


def _ok(rows: Sequence[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    return [r for r in rows if r.get("status") != "failed" and r.get("status") != "missing"]


def radius_figure(
    keys: Sequence[str],
    head: Sequence[str],
    rows: Sequence[Mapping[str, Any]],
    *,
    x: str = "robots",
) -> Figure | None:
    """Bounds (solid, the eventual one dotted) and measured radii (dashed; the widest
    equilibrium dash-dot) against ``x``, one colour per design.

    Returns ``None`` when ``x`` is not a grid key or the table has no radius column.

    Examples
    --------
    >>> rows = [{"robots": n, "R_star": 2.0 * n, "status": "ok"} for n in (3, 4)]
    >>> fig = radius_figure(["robots"], ["robots", "R_star", "status"], rows)
    >>> len(fig.axes[0].lines)
    1
    """
    bounds, observed = plot_columns(head)
    if "bound" in bounds and "R_star" in bounds:  # verify: the smaller of R* and sqrt(B)
        bounds.remove("R_star")
    if x not in keys or not (bounds or observed):
        return None
    others = [k for k in keys if k != x and k not in _SKIP]
    groups: dict[tuple[str, ...], dict[str, dict[float, float]]] = {}
    for r in _ok(rows):
        xv = _num(r.get(x))
        if xv is None:
            continue
        g = groups.setdefault(tuple(f"{k}={r.get(k)}" for k in others), {})
        for col in (*bounds, *observed):
            v = _num(r.get(col))
            if v is not None:
                line = g.setdefault(col, {})
                line[xv] = max(v, line.get(xv, -math.inf))
    fig = Figure(figsize=(8, 5), layout="constrained")
    ax = fig.subplots()
    colors = [f"C{i % 10}" for i in range(len(groups))]
    for (name, lines), color in zip(sorted(groups.items()), colors, strict=True):
        label: str | None = ", ".join(name) or "design"
        for col, pts in lines.items():
            xs = sorted(pts)
            style = _STYLE.get(col, "--")
            ax.plot(xs, [pts[k] for k in xs], style, marker=".", color=color, label=label)
            label = None  # one legend entry per design; the line styles are in the title
    ax.set_xlabel(x)
    ax.set_ylabel("radius")
    ax.set_title(
        "certified bound (solid), eventual radius (dotted),\n"
        "observed radius (dashed), widest equilibrium found (dash-dot)",
        fontsize="medium",
    )
    ax.set_ylim(bottom=0)
    if groups:
        ax.legend(fontsize="small")
    return fig


def heatmap_figure(x: str, y: str, value: str, rows: Sequence[Mapping[str, Any]]) -> Figure | None:
    """``value`` over the grid axes ``x`` and ``y`` (largest over the other axes).

    Returns ``None`` unless both axes have numeric values.

    Examples
    --------
    >>> rows = [{"robots": n, "dim": d, "R_star": n + d, "status": "ok"}
    ...         for n in (3, 4) for d in (1, 2)]
    >>> heatmap_figure("robots", "dim", "R_star", rows).axes[0].get_title()
    'R_star'
    """
    ok = _ok(rows)
    xs = sorted({v for r in ok if (v := _num(r.get(x))) is not None})
    ys = sorted({v for r in ok if (v := _num(r.get(y))) is not None})
    if len(xs) < 1 or len(ys) < 1:
        return None
    grid = np.full((len(ys), len(xs)), np.nan)
    for r in ok:
        xv, yv, v = _num(r.get(x)), _num(r.get(y)), _num(r.get(value))
        if xv is None or yv is None or v is None:
            continue
        i, j = ys.index(yv), xs.index(xv)
        grid[i, j] = v if np.isnan(grid[i, j]) else max(grid[i, j], v)
    fig = Figure(figsize=(7, 5), layout="constrained")
    ax = fig.subplots()
    image = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs])
    ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
    for i in range(len(ys)):
        for j in range(len(xs)):
            if not np.isnan(grid[i, j]):
                ax.text(j, i, f"{grid[i, j]:.3g}", ha="center", va="center", color="w")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(value)
    fig.colorbar(image, ax=ax, label=value)
    return fig
