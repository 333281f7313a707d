"""Figures of a simulation run: paths (paper Figs. 5/6), radius and V over time, animation.

All figures use the :class:`matplotlib.figure.Figure` object API (no ``pyplot`` state) and are
saved by :func:`fuzzynsb.plotting.output.save_figure` (atomically: a failed save leaves nothing).
Runs in 3-D are drawn on a 3-D axis; 1-D runs are drawn as position against time.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from numpy.typing import NDArray

from fuzzynsb.io.atomic import atomic_path
from fuzzynsb.swarm.simulate import SimulationResult

__all__ = [
    "radius_figure",
    "save_animation",
    "trajectories_figure",
    "view_limits",
]


def _draw_scene(ax: Any, result: SimulationResult) -> None:
    sc = result.scenario
    dim = sc.dim
    if dim == 2:
        for o in sc.obstacles:
            ax.add_patch(
                Circle((o.at[0], o.at[1]), o.safe_distance, fill=False, ls="--", color="tab:red")
            )
            ax.plot(*o.at, "x", color="tab:red", ms=7)
        if sc.goal is not None:
            ax.add_patch(
                Circle(
                    (sc.goal.at[0], sc.goal.at[1]), sc.goal.tolerance, fill=False, color="tab:green"
                )
            )
            ax.plot(*sc.goal.at, "*", color="tab:green", ms=14, label="goal")
    elif dim == 3:
        u, v = np.mgrid[0 : 2 * np.pi : 20j, 0 : np.pi : 10j]
        for o in sc.obstacles:
            r = o.safe_distance
            ax.plot_wireframe(
                o.at[0] + r * np.cos(u) * np.sin(v),
                o.at[1] + r * np.sin(u) * np.sin(v),
                o.at[2] + r * np.cos(v),
                color="tab:red",
                lw=0.3,
            )
        if sc.goal is not None:
            ax.scatter(*sc.goal.at, marker="*", s=150, color="tab:green", label="goal")


def trajectories_figure(result: SimulationResult) -> Figure:
    """Robot paths from start (circles) to end (dots), obstacles with safe circles, the goal."""
    frames = result.frames
    dim = result.scenario.dim
    fig = Figure(figsize=(6.5, 6.0))
    if dim == 3:
        ax = fig.add_subplot(projection="3d")
        for i in range(frames.shape[1]):
            ax.plot(frames[:, i, 0], frames[:, i, 1], frames[:, i, 2], lw=0.6, alpha=0.7)
        ax.scatter(*frames[0].T, facecolors="none", edgecolors="k", s=14, label="start")
        ax.scatter(*frames[-1].T, color="tab:blue", s=10, label="end")
        _draw_scene(ax, result)
    elif dim == 2:
        ax = fig.add_subplot()
        for i in range(frames.shape[1]):
            ax.plot(frames[:, i, 0], frames[:, i, 1], lw=0.6, alpha=0.7)
        ax.scatter(
            frames[0, :, 0], frames[0, :, 1], facecolors="none", edgecolors="k", s=14, label="start"
        )
        ax.scatter(frames[-1, :, 0], frames[-1, :, 1], color="tab:blue", s=10, label="end")
        _draw_scene(ax, result)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    else:
        ax = fig.add_subplot()
        t = result.frame_times
        for i in range(frames.shape[1]):
            ax.plot(t, frames[:, i, 0], lw=0.6)
        for o in result.scenario.obstacles:
            ax.axhspan(
                o.at[0] - o.safe_distance, o.at[0] + o.safe_distance, color="tab:red", alpha=0.15
            )
        if result.scenario.goal is not None:
            ax.axhline(result.scenario.goal.at[0], color="tab:green", label="goal")
        ax.set_xlabel("time")
        ax.set_ylabel("position")
    ax.set_title(f"{result.scenario.robots.count} robots, {result.steps} steps ({result.status})")
    if ax.get_legend_handles_labels()[1]:  # a 1-D run without goal has nothing labelled
        ax.legend(loc="best", fontsize="small")
    return fig


def radius_figure(result: SimulationResult) -> Figure:
    """Largest and RMS distance to the centroid (top) and :math:`V` (bottom) against time."""
    fig = Figure(figsize=(7.0, 5.5))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    t = result.times
    mk = "o" if t.size < 2 else ""  # a run that stops at step 0 (one robot) is a point
    ax1.plot(t, result.max_radius, marker=mk, label="max radius (farthest robot)")
    ax1.plot(t, result.rms_radius, marker=mk, label="RMS radius")
    ax1.set_ylabel("distance to centroid")
    # log scales need positive values: one robot (or a collapsed swarm) stays at radius 0
    if np.any(result.max_radius > 0):
        ax1.set_yscale("log")
    ax1.legend(loc="best", fontsize="small")
    ax2.plot(t, result.lyapunov, marker=mk, color="tab:purple")
    ax2.set_ylabel(r"$V = \frac{1}{2}\sum_i \|e_i\|^2$")
    if np.any(result.lyapunov > 0):
        ax2.set_yscale("log")
    ax2.set_xlabel("time")
    fig.tight_layout()
    return fig


def view_limits(result: SimulationResult) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Lower and upper corners of a view holding the whole run.

    Every saved position, every obstacle's safe circle (sphere) and the goal's tolerance
    circle fit inside, with a margin of 5 % of the largest side plus 1.

    >>> import numpy as np
    >>> from fuzzynsb.experiments import make_scenario, paper_design
    >>> from fuzzynsb.swarm.simulate import simulate
    >>> sc = make_scenario(paper_design(), robots=2, seed=1, box=([0, 0], [5, 5]), dt=0.05,
    ...                    steps=0, goal=([100.0, 50.0], 10.0))
    >>> lo, hi = view_limits(simulate(sc))
    >>> bool(hi[0] >= 110 and hi[1] >= 60 and lo[0] <= 0)
    True
    """
    frames = result.frames
    flat = frames.reshape(-1, frames.shape[2])
    lo = flat.min(axis=0)
    hi = flat.max(axis=0)
    sc = result.scenario
    discs = [(np.array(o.at), o.safe_distance) for o in sc.obstacles]
    if sc.goal is not None:
        discs.append((np.array(sc.goal.at), sc.goal.tolerance))
    for q, r in discs:
        lo = np.minimum(lo, q - r)
        hi = np.maximum(hi, q + r)
    pad = 0.05 * float(np.max(hi - lo)) + 1.0
    return lo - pad, hi + pad


def save_animation(
    result: SimulationResult, path: str | Path, *, fps: int = 15, max_frames: int = 120
) -> Path:
    """Render the saved frames as an animated GIF (matplotlib + pillow), atomically.

    At most ``max_frames`` frames are drawn (evenly spaced, always including the last).
    """
    from matplotlib.animation import FuncAnimation, PillowWriter

    frames = result.frames
    dim = result.scenario.dim
    count = frames.shape[0]
    idx = np.unique(np.linspace(0, count - 1, min(count, max_frames)).round().astype(int))
    fig = Figure(figsize=(5.5, 5.0))
    sc = result.scenario
    lo, hi = view_limits(result)
    if dim == 3:
        ax = fig.add_subplot(projection="3d")
        _draw_scene(ax, result)
        (art,) = ax.plot(*frames[0].T, "o", ms=3, color="tab:blue")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
    else:
        ax = fig.add_subplot()
        if dim == 2:
            _draw_scene(ax, result)
            (art,) = ax.plot(frames[0, :, 0], frames[0, :, 1], "o", ms=3, color="tab:blue")
            ax.set_ylim(lo[1], hi[1])
            ax.set_aspect("equal")
        else:
            for o in sc.obstacles:
                ax.axvspan(
                    o.at[0] - o.safe_distance,
                    o.at[0] + o.safe_distance,
                    color="tab:red",
                    alpha=0.15,
                )
            if sc.goal is not None:
                ax.axvline(sc.goal.at[0], color="tab:green")
            (art,) = ax.plot(frames[0, :, 0], np.zeros(frames.shape[1]), "o", ms=3)
            ax.set_ylim(-1, 1)
            ax.set_yticks([])
        ax.set_xlim(lo[0], hi[0])
    title = ax.set_title("")

    def update(k: int) -> tuple[Any, ...]:
        f = frames[idx[k]]
        if dim == 3:
            art.set_data(f[:, 0], f[:, 1])
            art.set_3d_properties(f[:, 2])
        elif dim == 2:
            art.set_data(f[:, 0], f[:, 1])
        else:
            art.set_data(f[:, 0], np.zeros(f.shape[0]))
        title.set_text(f"t = {result.frame_times[idx[k]]:.2f}")
        return (art, title)

    anim = FuncAnimation(fig, update, frames=len(idx), blit=False)
    with atomic_path(path, suffix=".gif") as tmp:
        anim.save(str(tmp), writer=PillowWriter(fps=fps))
    return Path(path)
