"""The ``fuzzynsb optimize --plot`` figure: the force law and the certified R*(N), before/after."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from fuzzynsb.fuzzy.design import Design

__all__ = ["optimize_figure"]


def optimize_figure(
    before: Design,
    after: Design,
    curves: Mapping[str, Sequence[float]],
    *,
    chosen: int,
) -> Figure:
    """:math:`F(u)` before/after, and the certified :math:`R^*(N)` curves before/after.

    Parameters
    ----------
    before, after:
        The input design and the returned one.
    curves:
        ``"robots"`` (the swarm sizes) and ``"before"``, ``"after"`` (certified :math:`R^*`
        per size, NaN where not proved: those points are left out of the line).
    chosen:
        The swarm size the design was optimised for (marked).

    Examples
    --------
    >>> from fuzzynsb.fuzzy.design import build_design
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> d = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
    >>> fig = optimize_figure(d, d, {"robots": [2, 3], "before": [1, 2], "after": [1, 2]},
    ...                       chosen=3)
    >>> len(fig.axes)
    2
    """
    lo, hi = before.universe
    pad = 0.1 * (hi - lo)
    u = np.linspace(lo - pad, hi + pad, 1201)
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    ax1.plot(u, before.force(u), label="before", color="tab:gray")
    ax1.plot(u, after.force(u), label="after", color="tab:blue")
    ax1.axhline(0, color="k", lw=0.5)
    ax1.axvline(0, color="k", lw=0.5)
    ax1.set_xlabel("u = s - d")
    ax1.set_ylabel("F(u)")
    ax1.set_title("force law")
    ax1.legend()
    robots = list(curves["robots"])
    for name, color in (("before", "tab:gray"), ("after", "tab:blue")):
        ax2.plot(robots, list(curves[name]), label=f"{name}: certified R*", color=color, marker=".")
    ax2.axvline(chosen, color="tab:red", lw=0.8, ls=":", label=f"optimised for N = {chosen}")
    ax2.set_xlabel("robots N")
    ax2.set_ylabel("R*(N)")
    full = len(robots) == 99
    sub = "" if full else f" (subset: {len(robots)} of N = 2..100 certified)"
    ax2.set_title("certified farthest-robot radius" + sub)
    ax2.set_ylim(bottom=0)
    ax2.legend()
    return fig
