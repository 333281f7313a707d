"""``fuzzynsb simulate SCENARIO.yaml``: run a swarm / NSB simulation and write its outputs.

With ``--out DIR`` it writes, each file atomically: ``trajectory.npz`` (saved frames, their
steps and times, per-step radii, ``V`` and distances, obstacles, goal and the resolved scenario
as JSON), ``metrics.json``, ``trajectories.png`` and ``radius.png``. ``--animate OUT.gif``
renders an animation. ``--set KEY=VALUE`` (repeatable) overrides scenario values. The output
paths are checked before the run, the run's size against :mod:`fuzzynsb.io.limits`, and
``--out`` and ``--animate`` are published together when everything is written (nothing of a
failed or interrupted run is left). Exit codes: 0 the run finished (converged or not; see
``status``); 2 invalid input, an input over a limit, an output path that cannot be written, or a
run that had to stop (non-finite state, a step that moves too far).
"""

from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path
from typing import Any

from fuzzynsb.cli.commands import add_command
from fuzzynsb.io.atomic import check_output, outputs
from fuzzynsb.io.jsontext import json_text
from fuzzynsb.plotting.output import ANIMATION_SUFFIXES

__all__ = ["format_metrics", "register", "run"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``simulate`` subcommand."""
    p = add_command(sub, "simulate", run)
    p.add_argument("scenario", metavar="SCENARIO.yaml", help="scenario file")
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write trajectory.npz, metrics.json, trajectories.png and radius.png here",
    )
    p.add_argument("--animate", metavar="OUT.gif", help="render an animated GIF of the run")
    p.add_argument(
        "--set",
        metavar="KEY=VALUE",
        action="append",
        default=[],
        dest="overrides",
        help="override a scenario value, e.g. gains.k_vg=0.05 (repeatable; values are YAML)",
    )
    p.add_argument("--json", action="store_true", help="print the metrics as one JSON object")


def _num(x: Any) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, float):
        return f"{x:.6g}"
    return str(x)


def format_metrics(metrics: dict[str, Any]) -> str:
    """The human-readable summary printed by ``fuzzynsb simulate``."""
    from fuzzynsb.swarm.simulate import format_report

    keys = [
        ("status", "status"),
        ("steps", "steps"),
        ("time", "time"),
        ("final_max_radius", "final max radius (farthest robot)"),
        ("final_nearest_radius", "final nearest radius (paper's R)"),
        ("final_rms_radius", "final RMS radius"),
        ("sum_sq", "sum of squared offsets"),
        ("min_pair_distance", "min pair distance (whole run)"),
        ("min_obstacle_clearance", "min obstacle clearance (whole run)"),
        ("reached_goal", "fraction within goal tolerance"),
        ("final_max_speed", "final max speed"),
    ]
    head = f"Simulation: {metrics['robots']} robots in {metrics['dim']}-D, "
    head += f"{metrics['obstacles']} obstacles"
    lines = [head]
    lines += [f"  {label:<36} {_num(metrics.get(key))}" for key, label in keys]
    lines += [f"  {label:<36} {_num(value)}" for label, value in format_report(metrics)]
    lines += [f"  WARNING: {text}" for text in metrics.get("warnings", [])]
    return "\n".join(lines)


def _write_npz(path: Path, arrays: dict[str, Any]) -> None:
    import numpy as np

    from fuzzynsb.io.atomic import write_bytes

    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    write_bytes(path, buf.getvalue())


def run(args: argparse.Namespace) -> int:
    """Execute ``fuzzynsb simulate``."""
    import numpy as np

    from fuzzynsb.io.atomic import write_json
    from fuzzynsb.io.progress import Progress
    from fuzzynsb.swarm.scenario import load_scenario
    from fuzzynsb.swarm.simulate import check_work, simulate

    if args.out:
        check_output(args.out, key="--out", kind="folder")
    if args.animate:
        check_output(args.animate, key="--animate", suffixes=ANIMATION_SUFFIXES)
    scenario = load_scenario(args.scenario, overrides=list(args.overrides))
    check_work(scenario, file=args.scenario)
    bar = Progress(scenario.time.steps, label="simulate", stream=sys.stderr)
    try:
        result = simulate(scenario, progress=bar.advance)
    finally:
        bar.close()
    metrics = result.metrics()
    with outputs() as pub:
        if args.out:
            from fuzzynsb.plotting.output import save_figure
            from fuzzynsb.plotting.simulation import radius_figure, trajectories_figure

            out = pub.directory(args.out, key="--out")
            resolved = json_text(dict(scenario.data))
            _write_npz(
                out / "trajectory.npz",
                {
                    "positions": result.frames,
                    "frame_steps": result.frame_steps,
                    "frame_times": result.frame_times,
                    "times": result.times,
                    "max_radius": result.max_radius,
                    "rms_radius": result.rms_radius,
                    "lyapunov": result.lyapunov,
                    "min_pair": result.min_pair,
                    "min_clearance": result.min_clearance,
                    "obstacles": scenario.obstacle_centers,
                    "safe_distances": scenario.safe_distances,
                    "goal": np.array([] if scenario.goal is None else scenario.goal.at),
                    "scenario": np.array(resolved),
                },
            )
            write_json(out / "metrics.json", {**metrics, "scenario": dict(scenario.data)})
            save_figure(trajectories_figure(result), out / "trajectories.png")
            save_figure(radius_figure(result), out / "radius.png")
        if args.animate:
            from fuzzynsb.plotting.simulation import save_animation

            save_animation(result, pub.file(args.animate, key="--animate"))
    if args.json:
        print(json_text(metrics))
    else:
        print(format_metrics(metrics))
        if args.out:
            print(f"  outputs written to {args.out}")
        if args.animate:
            print(f"  animation written to {args.animate}")
    return 0
