"""The paper's Figures 5–7 drawn from the data of :mod:`fuzzynsb.experiments.figures`."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from numpy.typing import NDArray

from fuzzynsb.experiments.data import FIELD_GOAL, FIELD_OBSTACLES
from fuzzynsb.experiments.figures import Fig5Data, Fig6Data, Fig7Data
from fuzzynsb.swarm.dynamics import swarm_shape

__all__ = ["figure5", "figure6", "figure7"]


def _draw_field(ax: Any) -> None:
    for (x, y), r in FIELD_OBSTACLES:
        ax.add_patch(Circle((x, y), r, fill=False, ls="--", color="tab:red"))
        ax.plot(x, y, "x", color="tab:red", ms=6)
    (gx, gy), tol = FIELD_GOAL
    ax.add_patch(Circle((gx, gy), tol, fill=False, color="tab:green"))
    ax.plot(gx, gy, "*", color="tab:green", ms=12, label="goal")
    ax.set_xlim(-10, 510)
    ax.set_ylim(-10, 510)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")


def _paths(ax: Any, frames: NDArray[np.float64]) -> None:
    for i in range(frames.shape[1]):
        ax.plot(frames[:, i, 0], frames[:, i, 1], lw=0.6, alpha=0.7)
    ax.scatter(
        frames[0, :, 0], frames[0, :, 1], facecolors="none", edgecolors="k", s=12, label="start"
    )
    ax.scatter(frames[-1, :, 0], frames[-1, :, 1], color="tab:blue", s=8, label="end", zorder=3)


def figure5(data: Fig5Data) -> Figure:
    """Fig. 5: paths of the aggregating swarm, and its radii against time."""
    res = data.result
    fig = Figure(figsize=(11.0, 4.8))
    ax1, ax2 = fig.subplots(1, 2, width_ratios=[1.0, 1.25])
    _paths(ax1, res.frames)
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_xlabel("x")
    ax1.set_ylabel("y")
    ax1.set_title(f"aggregation, N = {res.scenario.robots.count}, no obstacles")
    ax1.legend(loc="best", fontsize="small")
    t = res.times
    ax2.plot(t, res.max_radius, label="farthest robot to centroid")
    ax2.plot(t, res.rms_radius, label="RMS radius")
    nearest = np.array([swarm_shape(f).nearest_radius for f in res.frames])
    ax2.plot(res.frame_times, nearest, ".", ms=3, label="nearest robot (paper's R)")
    ax2.axhline(data.sigma, color="tab:red", ls="--", label=f"paper's σ = {data.sigma:.2f}")
    if data.certified is not None:
        ax2.axhline(
            data.certified, color="tab:green", ls="-.", label=f"certified R* = {data.certified:.2f}"
        )
    ax2.set_yscale("log")
    ax2.set_xlabel("time")
    ax2.set_ylabel("distance to centroid")
    ax2.set_title(f"{res.steps} steps ({res.status})")
    ax2.legend(loc="best", fontsize="small")
    fig.tight_layout()
    return fig


def figure6(data: Fig6Data) -> Figure:
    """Fig. 6: the swarm reaches the goal through the obstacles, one panel per swarm size."""
    k = len(data.results)
    fig = Figure(figsize=(5.2 * k, 5.2))
    axes = np.atleast_1d(fig.subplots(1, k))
    for ax, res in zip(axes, data.results, strict=True):
        _draw_field(ax)
        _paths(ax, res.frames)
        m = res.metrics()
        ax.set_title(
            f"N = {res.scenario.robots.count}: {m['reached_goal']:.0%} at goal, "
            f"min clearance {m['min_obstacle_clearance']:.2f}",
            fontsize="medium",
        )
        ax.legend(loc="lower right", fontsize="small")
    fig.tight_layout()
    return fig


def figure7(data: Fig7Data) -> Figure:
    """Fig. 7: centroid paths for varying ``k_vg`` and ``k_vo``, time to goal, clearance."""
    fig = Figure(figsize=(11.0, 10.0))
    (a, b), (c, d) = fig.subplots(2, 2)
    ref_vo = data.k_vo[len(data.k_vo) // 2]
    ref_vg = data.k_vg[len(data.k_vg) // 2]
    for ax, fixed, label in ((a, "k_vo", ref_vo), (b, "k_vg", ref_vg)):
        _draw_field(ax)
        for r in data.runs:
            if (fixed == "k_vo" and r.k_vo != label) or (fixed == "k_vg" and r.k_vg != label):
                continue
            cen = r.result.frames.mean(axis=1)
            tag = f"k_vg = {r.k_vg:g}" if fixed == "k_vo" else f"k_vo = {r.k_vo:g}"
            (line,) = ax.plot(cen[:, 0], cen[:, 1], lw=1.5, label=tag)
            fin = r.result.final_positions
            ax.scatter(fin[:, 0], fin[:, 1], s=5, color=line.get_color())
        ax.set_title(f"centroid paths, {fixed} = {label:g}", fontsize="medium")
        ax.legend(loc="lower right", fontsize="small")
    for k_vo in data.k_vo:
        xs = list(data.k_vg)
        tg = [data.run(k_vo, k).time_to_goal for k in xs]
        c.plot(xs, [np.nan if v is None else v for v in tg], "o-", label=f"k_vo = {k_vo:g}")
        d.plot(xs, [data.run(k_vo, k).min_clearance for k in xs], "o-", label=f"k_vo = {k_vo:g}")
    horizon = data.runs[0].result.scenario.time.steps * data.runs[0].result.scenario.time.dt
    c.set_xscale("log")
    c.set_xlabel("k_vg")
    c.set_ylabel("time until every robot is within the goal tolerance")
    c.set_title(f"time to goal (missing point: not within t = {horizon:g})", fontsize="medium")
    c.legend(loc="best", fontsize="small")
    d.axhline(0.0, color="k", lw=0.8)
    d.set_xscale("log")
    d.set_xlabel("k_vg")
    d.set_ylabel("smallest obstacle clearance over the run")
    d.set_title("clearance (< 0: inside a safe circle)", fontsize="medium")
    d.legend(loc="best", fontsize="small")
    fig.tight_layout()
    return fig
