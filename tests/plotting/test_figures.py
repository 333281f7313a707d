"""Tests of :mod:`fuzzynsb.plotting`: the figures show the data they are given.

Each figure is built from small, hand-made inputs and its artists are read back (line data,
axis count), then compared with the inputs evaluated here, not with the plotting code.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from fuzzynsb.experiments import (
    FIELD_GOAL,
    FIELD_OBSTACLES,
    Fig5Data,
    Fig6Data,
    Fig7Data,
    GainRun,
    make_scenario,
    paper_design,
)
from fuzzynsb.fuzzy.design import build_design
from fuzzynsb.fuzzy.rules import partition_spec
from fuzzynsb.plotting import figure5, figure6, figure7, optimize_figure, save_figure
from fuzzynsb.swarm.simulate import SimulationResult, simulate


def _run(
    robots: int, *, field: bool = False, k_vo: float = -1.0, k_vg: float = 0.02
) -> SimulationResult:
    box = ((0.0, 0.0), (100.0, 100.0)) if field else ((0.0, 0.0), (60.0, 60.0))
    sc = make_scenario(
        paper_design(),
        robots=robots,
        seed=3,
        box=box,
        dt=0.05,
        steps=40,
        save_every=10,
        obstacles=FIELD_OBSTACLES if field else (),
        goal=FIELD_GOAL if field else None,
        k_vo=k_vo,
        k_vg=k_vg,
    )
    return simulate(sc)


def test_optimize_figure_shows_both_force_laws_and_curves() -> None:
    before = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
    after = build_design(partition_spec([-10, 0, 10], [-0.5, 0, 2], distance=10))
    curves = {"robots": [2.0, 5.0, 9.0], "before": [4.0, math.nan, 6.0], "after": [3.0, 3.5, 4.0]}
    fig = optimize_figure(before, after, curves, chosen=5)
    ax1, ax2 = fig.axes
    lines = [ln for ln in ax1.get_lines() if ln.get_label() in ("before", "after")]
    for line, slope_lo, slope_hi in zip(lines, (0.1, 0.05), (0.1, 0.2), strict=True):
        u = np.asarray(line.get_xdata(), dtype=float)
        f = np.asarray(line.get_ydata(), dtype=float)
        # the hand-evaluated piecewise-linear laws, saturated outside [-10, 10]
        expected = np.where(u < 0, slope_lo * u, slope_hi * u)
        expected = np.clip(expected, -10 * slope_lo, 10 * slope_hi)
        np.testing.assert_allclose(f, expected, atol=1e-12)
    drawn = {ln.get_label(): np.asarray(ln.get_ydata(), dtype=float) for ln in ax2.get_lines()}
    np.testing.assert_array_equal(drawn["before: certified R*"], [4.0, math.nan, 6.0])
    np.testing.assert_array_equal(drawn["after: certified R*"], [3.0, 3.5, 4.0])
    assert "subset: 3 of N = 2..100" in ax2.get_title()


def test_figure5_draws_every_path_and_both_radii() -> None:
    res = _run(4)
    fig = figure5(Fig5Data(result=res, sigma=12.5, certified=None))
    ax1, ax2 = fig.axes
    paths = [ln for ln in ax1.get_lines() if len(ln.get_xdata()) == res.frames.shape[0]]
    assert len(paths) == 4
    for i, line in enumerate(paths):
        np.testing.assert_array_equal(line.get_xdata(), res.frames[:, i, 0])
        np.testing.assert_array_equal(line.get_ydata(), res.frames[:, i, 1])
    labels = [ln.get_label() for ln in ax2.get_lines()]
    assert any("12.50" in lb for lb in labels)
    assert not any("certified" in lb for lb in labels)  # R* not proved: no line for it
    farthest = next(ln for ln in ax2.get_lines() if ln.get_label().startswith("farthest"))
    centroid = res.frames[-1].mean(axis=0)
    expected = np.max(np.linalg.norm(res.frames[-1] - centroid, axis=1))
    assert float(np.asarray(farthest.get_ydata())[-1]) == pytest.approx(expected, rel=1e-12)


@pytest.mark.slow
def test_figure6_and_figure7_panels() -> None:
    runs = (_run(3, field=True), _run(5, field=True))
    fig6 = figure6(Fig6Data(results=runs))
    assert len(fig6.axes) == 2
    assert [ax.get_title().split(":")[0] for ax in fig6.axes] == ["N = 3", "N = 5"]
    grid = []
    for k_vo in (-0.5, -2.0):
        for k_vg in (0.05, 0.1):
            r = _run(3, field=True, k_vo=k_vo, k_vg=k_vg)
            grid.append(GainRun(k_vo, k_vg, r, None, float(r.min_clearance.min()), 0.0))
    fig7 = figure7(Fig7Data(runs=tuple(grid), k_vo=(-0.5, -2.0), k_vg=(0.05, 0.1)))
    assert len(fig7.axes) == 4
    _, _, c, d = fig7.axes
    for line in c.get_lines():  # no run reached the goal: every time-to-goal point is missing
        assert np.all(np.isnan(np.asarray(line.get_ydata(), dtype=float)))
    clear = {ln.get_label(): list(ln.get_ydata()) for ln in d.get_lines() if ln.get_label()}
    for k_vo in (-0.5, -2.0):
        mine = [g.min_clearance for g in grid if g.k_vo == k_vo]
        assert clear[f"k_vo = {k_vo:g}"] == mine


def test_save_figure_writes_a_png_atomically(tmp_path: Path) -> None:
    fig = figure6(Fig6Data(results=(_run(2, field=True),)))
    out = save_figure(fig, tmp_path / "f.png", dpi=40)
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]
