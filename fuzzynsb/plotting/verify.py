"""The ``fuzzynsb verify --plot`` figure: both ends of the bracket against N, and the paper's σ.

The certified statements are lines (R*, the eventual radius, the bound over equilibria); what
was measured is markers (the widest equilibrium found, the widest converged simulation); the
paper's σ is dashed. The legend sits beside the axes, off the data.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from matplotlib.figure import Figure

__all__ = ["SERIES", "verify_figure"]

#: The series drawn, by key: label, style (``"line"`` certified, ``"marker"`` measured,
#: ``"dashed"`` the paper's), colour.
SERIES: tuple[tuple[str, str, str, str], ...] = (
    ("R_star", "R* (proved, all time)", "line", "tab:blue"),
    ("eventual", "eventual radius (proved)", "line", "tab:green"),
    ("equilibrium_bound", "bound over equilibria (proved)", "line", "tab:purple"),
    ("widest_equilibrium", "widest equilibrium found (measured)", "marker", "tab:orange"),
    ("observed", "widest converged run (measured)", "marker", "tab:gray"),
    ("sigma", "the paper's σ", "dashed", "tab:red"),
)


def verify_figure(rows: Sequence[Mapping[str, float | None]], *, title: str, dim: int) -> Figure:
    """Radii against the swarm size ``N``, one point per row.

    Parameters
    ----------
    rows:
        One mapping per swarm size: ``robots`` and any of the keys of :data:`SERIES` (a
        ``None`` or non-finite value leaves that point out).
    title, dim:
        The design's name and the dimension, shown in the title.

    Examples
    --------
    >>> rows = [{"robots": 2, "R_star": 5.0, "sigma": 35.4}, {"robots": 5, "R_star": 20.0}]
    >>> fig = verify_figure(rows, title="paper", dim=2)
    >>> [line.get_label() for line in fig.axes[0].get_lines()]
    ['R* (proved, all time)', "the paper's σ"]
    """
    fig = Figure(figsize=(8.5, 4.5), layout="constrained")
    ax = fig.subplots()
    for key, label, style, color in SERIES:
        points = [
            (float(r["robots"] or 0), float(v))
            for r in rows
            if (v := r.get(key)) is not None and math.isfinite(float(v))
        ]
        if not points:
            continue
        xs, ys = zip(*points, strict=True)
        if style == "line":
            ax.plot(xs, ys, label=label, color=color, marker=".", lw=1.8)
        elif style == "marker":  # open rings over filled dots: equal values stay visible
            ring = key == "widest_equilibrium"
            ax.plot(
                xs,
                ys,
                label=label,
                color=color,
                marker="o",
                ls="none",
                ms=10 if ring else 5,
                mfc="none" if ring else color,
                mew=1.6,
            )
        else:
            ax.plot(xs, ys, label=label, color=color, ls="--", lw=1.2)
    ax.set_xscale("log")
    sizes = sorted({int(r["robots"] or 0) for r in rows})
    ax.set_xticks(sizes, [str(n) for n in sizes])
    ax.minorticks_off()
    ax.set_xlabel("swarm size N")
    ax.set_ylabel("radius max‖e_i‖")
    ax.set_title(f"{title}: where the swarm ends up (n = {dim})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, fontsize=9)
    return fig
