"""``fuzzynsb optimize RULES.yaml``: output centres that minimise the certified radius.

The optimiser (:mod:`fuzzynsb.optimize.search`) only *proposes* centres; the reported :math:`R^*` is
the certificate of the written design (``certify_radius`` + ``check_certificate``, the path of
``fuzzynsb verify``), and the written file is loaded back and compared with the certified
design before the command reports success. Options come from the command line or from an
``optimize:`` section of the rules file (the command line wins).

Exit codes: 0 a design was returned (improved, or the input kept because nothing better was
certified) and, for ``--objective corrected``, it has a certified :math:`R^*`; 1 the
constraints are infeasible (the report names them) or no certified design could be returned;
2 invalid input, an output path that cannot be written, or a solver failure. ``-o`` and
``--plot`` are checked before the search and published together at the end.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fuzzynsb.cli.commands import add_command
from fuzzynsb.cli.rules_args import add_rules_arguments, load_rules_design
from fuzzynsb.io.atomic import check_output, outputs
from fuzzynsb.io.jsontext import json_text
from fuzzynsb.io.limits import MAX_SAMPLES
from fuzzynsb.plotting.output import FIGURE_SUFFIXES

if TYPE_CHECKING:
    from fuzzynsb.fuzzy.design import Design
    from fuzzynsb.io.atomic import Outputs
    from fuzzynsb.optimize.results import DesignSummary, OptimizeResult

__all__ = ["format_report", "plot_robots", "register", "run", "save_optimize_plot"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``optimize`` subcommand."""
    p = add_command(sub, "optimize", run)
    p.add_argument("rules", metavar="RULES.yaml", help="design file to start from")
    add_rules_arguments(p)
    p.add_argument("--robots", "-N", type=int, help="number of robots N (default 30)")
    p.add_argument("--dim", type=int, help="dimension n of the swarm (default 2)")
    p.add_argument(
        "--objective",
        choices=("corrected", "eventual", "paper"),
        help="minimise the certified eventual radius over the designs the R* programme proposes "
        "(eventual, default), the certified R* (corrected), or the paper's sigma (paper)",
    )
    p.add_argument(
        "--max-force",
        type=float,
        help="bound on |A_min| and A_max (default: the input's max(|A_min|, A_max))",
    )
    p.add_argument(
        "--min-repulsion",
        type=float,
        help="require F(-d/2) <= -MIN_REPULSION (default: the input's -F(-d/2))",
    )
    p.add_argument("--min-slope", type=float, help="require F'(0-), F'(0+) >= MIN_SLOPE")
    p.add_argument(
        "--sign-margin",
        type=float,
        help="strictness of eq. (4): |a_k| >= margin off the middle (default max_force/1000)",
    )
    p.add_argument("--samples", type=int, help="LP grid points per piece of F (default 24)")
    p.add_argument("--digits", type=int, help="significant digits of written centres (8)")
    p.add_argument("--solver", help="cvxpy LP solver (default SCIPY, i.e. HiGHS via scipy)")
    p.add_argument("-o", "--output", metavar="OUT.yaml", help="write the resulting design here")
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        help="draw F(u) and R*(N), N = 2..100, before and after, to this file",
    )
    p.add_argument(
        "--plot-step",
        type=int,
        default=1,
        metavar="K",
        help="certify every K-th N for the R*(N) plot (default 1: all of 2..100)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a report")


def _num(x: float | None, *, none: str = "-") -> str:
    return none if x is None else f"{x:.6g}"


def _column(s: DesignSummary, *, eventual: bool = False) -> list[str]:
    return [
        _num(s.bound, none="not proved"),
        s.status + (" (re-checked)" if s.checked else ""),
        *([_num(s.eventual, none="not proved")] if eventual else []),
        _num(s.sigma, none="undefined (alpha <= 0)"),
        _num(s.A_min),
        _num(s.A_max),
        _num(s.G_amin),
        _num(s.alpha),
        ", ".join(s.centers),
    ]


def format_report(result: OptimizeResult, *, rules: str, output: str | None) -> str:
    """The human-readable report printed by ``fuzzynsb optimize``."""
    r = result
    what = {
        "corrected": "minimise the certified farthest-robot radius R*",
        "eventual": "minimise the certified eventual radius (limsup of the farthest radius)",
        "paper": "minimise the paper's sigma (for comparison only)",
    }[r.objective]
    c = r.constraints
    dflt = set(c.defaults)

    def tag(name: str) -> str:
        return " (default)" if name in dflt else ""

    lines = [
        f"Optimise: {rules}",
        f"  objective {r.objective}: {what}; N = {r.robots}, dim = {r.dim}",
        f"  constraints: max_force = {c.max_force:g}{tag('max_force')}, "
        f"min_repulsion = {c.min_repulsion:g}{tag('min_repulsion')}, "
        f"sign_margin = {c.sign_margin:g}{tag('sign_margin')}, "
        f"min_slope = {_num(c.min_slope)}",
        f"  the input {'satisfies' if r.input_feasible else 'VIOLATES'} the constraints",
        "",
    ]
    ev = r.objective == "eventual"
    labels = [
        "R* (certified)",
        "certificate",
        *(["eventual radius"] if ev else []),
        "paper's sigma",
        "A_min",
        "A_max",
        "G_amin",
        "alpha",
        "centres a_k",
    ]
    before = _column(r.before, eventual=ev)
    after = _column(r.after, eventual=ev) if r.after is not None else ["-"] * len(labels)
    width = max(14, *(len(x) for x in before[:-1]))
    lines.append(f"  {'':<16}{'before':<{width + 2}}after")
    for lab, b, a in zip(labels, before, after, strict=True):
        if lab == "centres a_k":
            lines.append(f"  {lab:<16}before: {b}")
            lines.append(f"  {'':<16}after:  {a}")
        else:
            lines.append(f"  {lab:<16}{b:<{width + 2}}{a}")
    lines.append("")
    lines.append(
        f"Solver: {r.solver}, {r.solves} LP(s), last status {r.solver_status}, "
        f"{r.solver_time:.3g} s solving, {r.elapsed:.3g} s in all (certification included)"
    )
    if r.proposal_radius is not None:
        lines.append(
            f"  LP proposal R = {r.proposal_radius:.6g} (sampled heuristic, NOT a bound; "
            "R* above is certified by certify_radius + check_certificate)"
        )
    if r.lower_radius is not None:
        lines.append(
            f"  LP infeasible at R = {r.lower_radius:.6g}: the LP is a relaxation, so (up to "
            "solver tolerance) no admissible design with these input sets certifies below it"
        )
    if r.checks:
        lines.append("Constraints of the returned design (exact check):")
        for chk in r.checks:
            lines.append(f"  {'pass' if chk.holds else 'FAIL'}  {chk.name}: {chk.detail}")
    if r.after is not None and r.after.degenerate:
        lines.append("WARNING: the returned design is degenerate: " + "; ".join(r.after.degenerate))
    lines.append("")
    lines.append(f"Result: {r.message}")
    if output is not None:
        lines.append(f"Written: {output}" if r.yaml is not None else "Nothing written.")
    return "\n".join(lines)


def plot_robots(step: int = 1) -> tuple[int, ...]:
    """The swarm sizes of the R*(N) plot: 2..100 every ``step`` (100 always included)."""
    ns = list(range(2, 101, max(1, step)))
    if ns[-1] != 100:
        ns.append(100)
    return tuple(ns)


def save_optimize_plot(
    before: Design,
    after: Design,
    path: str | Path,
    *,
    robots: Sequence[int],
    chosen: int,
    dim: int = 2,
) -> dict[str, list[float]]:
    """Draw F(u) before/after and the certified R*(N) before/after; return the curves.

    Every R*(N) point is certified (:func:`fuzzynsb.optimize.results.certified_bound`);
    unproved points are left out. The figure is
    :func:`fuzzynsb.plotting.optimize.optimize_figure`, written atomically.
    """
    from fuzzynsb.io.progress import Progress
    from fuzzynsb.optimize.results import certified_bound
    from fuzzynsb.plotting.optimize import optimize_figure
    from fuzzynsb.plotting.output import save_figure

    bar = Progress(2 * len(robots), label="certify R*(N)")
    curves: dict[str, list[float]] = {"robots": [float(n) for n in robots]}
    try:
        for name, des in (("before", before), ("after", after)):
            vals: list[float] = []
            for n in robots:
                bound = certified_bound(des, robots=n, dim=dim)
                vals.append(float("nan") if bound is None else bound)
                bar.advance()
            curves[name] = vals
    finally:
        bar.close()
    save_figure(optimize_figure(before, after, curves, chosen=chosen), path, dpi=110)
    return curves


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key in (
        "robots",
        "dim",
        "objective",
        "max_force",
        "min_repulsion",
        "min_slope",
        "sign_margin",
        "samples",
        "digits",
        "solver",
    ):
        value = getattr(args, key)
        if value is not None:
            out[key] = value.upper() if key == "solver" else value
    return out


def _check_cli(values: dict[str, Any]) -> None:
    """Check the command-line overrides (:class:`~fuzzynsb.errors.InputError`, exit 2)."""
    from fuzzynsb.errors import InputError
    from fuzzynsb.io.validate import integer, positive_number

    limits = {
        "robots": (2, None),
        "dim": (1, 3),  # as io.validate.dimension: every command's dimensions are 1, 2 or 3
        "samples": (2, MAX_SAMPLES),
        "digits": (4, 15),
    }
    for key, (low, high) in limits.items():
        if key in values:
            integer(values[key], key=f"--{key}", minimum=low, maximum=high)
    for key in ("max_force", "sign_margin"):
        if key in values:
            positive_number(values[key], key="--" + key.replace("_", "-"))
    for key in ("min_repulsion", "min_slope"):
        flag = "--" + key.replace("_", "-")
        if key in values and not (math.isfinite(values[key]) and values[key] >= 0):
            raise InputError(
                f"{flag[2:]} must be a finite number >= 0, got {values[key]}", key=flag
            )


def run(args: argparse.Namespace) -> int:
    """Run ``fuzzynsb optimize``."""
    from fuzzynsb.formats import EXTENSIONS, load_design
    from fuzzynsb.io.validate import integer
    from fuzzynsb.optimize import OptimizeOptions, optimize_design, options_from_spec

    if args.output:
        check_output(args.output, key="--output", suffixes=tuple(EXTENSIONS))
    if args.plot:
        check_output(args.plot, key="--plot", suffixes=FIGURE_SUFFIXES)
    design = load_rules_design(args)
    values = options_from_spec(design.spec)
    cli = _overrides(args)
    _check_cli(cli)
    values.update(cli)
    integer(args.plot_step, key="--plot-step", minimum=1)
    result = optimize_design(design, options=OptimizeOptions(**values))
    with outputs() as pub:
        written = _write_design(pub, args.output, result, load_design)
        curves: dict[str, list[float]] | None = None
        if args.plot and result.design is not None:
            curves = save_optimize_plot(
                design,
                result.design,
                pub.file(args.plot, key="--plot"),
                robots=plot_robots(args.plot_step),
                chosen=result.robots,
                dim=result.dim,
            )
    if args.json:
        out: dict[str, Any] = {"rules": str(args.rules), "output": written, **result.to_dict()}
        if args.plot:
            out["plot"] = str(args.plot) if curves is not None else None
            out["plot_curves"] = (
                None
                if curves is None
                else {k: [None if v != v else v for v in vs] for k, vs in curves.items()}
            )
        print(json_text(out, indent=2))
    else:
        print(format_report(result, rules=str(args.rules), output=args.output))
        if args.plot:
            print(f"Plot written to {args.plot}" if curves is not None else "No plot written.")
    if result.status == "infeasible":
        print(f"fuzzynsb optimize: {result.message}", file=sys.stderr)
        return 1
    # for the corrected objective a returned design must carry a certified R*; the paper's
    # sigma is never certified, so there a returned design is enough
    proved = result.after is not None and result.after.status == "proved"
    if result.objective == "eventual":
        proved = proved and result.after is not None and result.after.eventual is not None
    if result.status in ("improved", "input-kept") and (proved or result.objective == "paper"):
        return 0
    print(
        f"fuzzynsb optimize: no certified radius for the returned design: {result.message}",
        file=sys.stderr,
    )
    return 1


def _write_design(
    pub: Outputs, output: str | None, result: OptimizeResult, load: Callable[[Path], Design]
) -> str | None:
    """Write the resulting design into ``pub`` for ``output``; check it loads back as certified."""
    from fuzzynsb.bounds import check_certificate
    from fuzzynsb.errors import OptimizationError
    from fuzzynsb.formats import design_text, format_of
    from fuzzynsb.io.atomic import write_text

    if not output or result.yaml is None or result.design is None:
        return None
    fmt = format_of(output)  # the user's format: the writer by extension
    text = result.yaml if fmt == "yaml" else design_text(result.design.spec, fmt)
    tmp = write_text(pub.file(output, key="--output"), text)
    back = load(tmp)
    if (
        back.pieces != result.design.pieces
        or back.distance_exact != result.design.distance_exact
        or back.spec.centers_exact != result.design.spec.centers_exact
    ):
        raise OptimizationError(
            f"{output} does not load back to the certified design (nothing to trust)"
        )
    # the reported R* must hold for the file as written: re-check its certificate on the
    # design loaded from the written bytes (exact, independent of the optimiser)
    after = result.after
    if (
        after is not None
        and after.status == "proved"
        and not check_certificate(after.certificate, back)
    ):
        raise OptimizationError(f"the certificate of the reported R* does not re-check on {output}")
    return str(output)
