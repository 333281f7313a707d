"""``fuzzynsb verify RULES.yaml``: decide what is true about the paper's convergence theorem.

For each swarm size the report lists every lemma (holds / fails / not-falsified /
not-proved), the paper's :math:`\\sigma` with its verdict under each reading and the
counterexample found, the certified corrected bound with its status and certificate summary,
the worst radius observed in the budget and the tightness ``R*/observed``.

Without ``--robots`` a table over N = 2, 5, 10, 20, 30, 50, 100 is computed. The
falsification search stops on counts (``--evaluations``, ``--runs``, ``--steps``,
``--continued``, the fields of :class:`~fuzzynsb.theory.results.Counts`), the same for each N,
so a command prints the same report on any machine; ``--time-limit SECONDS`` is an optional
wall-clock cap per N, and a search it cuts short says so in the report and the JSON.

``--json`` prints one JSON object per N (one per line). ``--out DIR`` writes, atomically, for
each N: ``N<k>/report.json``, ``N<k>/certificate.json`` (every certificate, lossless; ``fuzzynsb
check`` re-checks it, docs/checking.rst), ``N<k>/recheck.json`` (the sympy re-check of R*, its
inequalities in LaTeX) and one
``N<k>/counterexample_<reading>.yaml`` scenario per falsified reading, which
``fuzzynsb simulate`` replays (its ``rules:`` points at the rules file), and, for a centroid
design, ``N<k>/envelope.json``: the certified lower envelope the certificates were built on
(exact rationals as strings; :meth:`fuzzynsb.fuzzy.envelope.LowerEnvelope.from_dict` reads it
and :func:`~fuzzynsb.fuzzy.envelope.envelope_failures` re-checks it). Each ``N<k>`` folder
is published whole (:func:`fuzzynsb.io.atomic.outputs`); ``--out`` is checked before the search.
The JSON is strict: an undefined or unbounded number is ``null``.

Exit codes: 0 the corrected bound is proved for every N asked (the paper being falsified is a
finding, not a failure); 1 not proved for some N; 2 bad input.
"""

from __future__ import annotations

import argparse
import math
import os
import re
from pathlib import Path
from typing import TYPE_CHECKING

from fuzzynsb.cli.commands import add_command
from fuzzynsb.cli.rules_args import add_rules_arguments, load_rules_design, scenario_distance
from fuzzynsb.io.atomic import check_output, outputs
from fuzzynsb.io.jsontext import json_text
from fuzzynsb.io.limits import (
    MAX_BAND_NODES,
    MAX_COUNTS,
    MAX_SEED,
    check_verify_robots,
)
from fuzzynsb.io.validate import dimension, integer, number, positive_number, robot_count
from fuzzynsb.plotting.output import FIGURE_SUFFIXES
from fuzzynsb.theory.counts import DEFAULT_COUNTS, DEFAULT_COUNTS_UP_TO

if TYPE_CHECKING:  # the engine loads sympy and scipy: only when ``verify`` runs
    from fuzzynsb.fuzzy.design import Design
    from fuzzynsb.theory.verify import VerifyReport

__all__ = ["format_report", "register", "run"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``verify`` subcommand."""
    p = add_command(sub, "verify", run)
    p.add_argument("rules", metavar="RULES.yaml", help="design file")
    add_rules_arguments(p)
    p.add_argument(
        "--robots",
        type=int,
        action="append",
        metavar="N",
        help="swarm size (repeatable; default: the table N = 2, 5, 10, 20, 30, 50, 100)",
    )
    p.add_argument("--dim", type=int, default=2, help="dimension n in 1..3 (default 2)")
    search = p.add_argument_group(
        "falsification search",
        "The search for counterexamples to the paper's sigma stops on counts, so the same"
        " command gives the same report on any machine; a count given holds for each N.",
    )
    defaults = DEFAULT_COUNTS
    fewer = f" (default {{}}; fewer above N = {DEFAULT_COUNTS_UP_TO}: see the CLI reference)"
    search.add_argument(
        "--evaluations",
        type=int,
        default=None,
        metavar="K",
        help="V' evaluations of the Lyapunov search" + fewer.format(defaults.evaluations),
    )
    search.add_argument(
        "--runs",
        type=int,
        default=None,
        metavar="K",
        help="simulations from adversarial then random starts" + fewer.format(defaults.runs),
    )
    search.add_argument(
        "--steps",
        type=int,
        default=None,
        metavar="K",
        help="Euler steps of one simulation piece" + fewer.format(f"{defaults.steps:,}"),
    )
    search.add_argument(
        "--continued",
        type=int,
        default=None,
        metavar="K",
        help="pieces an unsettled adversarial start may take in all"
        + fewer.format(defaults.continued),
    )
    search.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="SECONDS",
        help="an optional wall-clock cap on the search of each N (default none); when it"
        " ends a search before its counts the report says so, and the verdicts then depend"
        " on the machine",
    )
    search.add_argument("--seed", type=int, default=0, help="random seed of the search (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object per N")
    p.add_argument(
        "--equilibrium-bound",
        action="store_true",
        help="also certify the cut-balance bound over equilibria (seconds to minutes per N)",
    )
    p.add_argument(
        "--min-cell-ratio",
        type=float,
        default=None,
        metavar="R",
        help="with --equilibrium-bound: the narrowest radius cell tried, R_b/R_a in (1, 1.25)"
        " (default 1.004; larger is faster and looser, e.g. 1.02)",
    )
    p.add_argument(
        "--band-nodes",
        type=int,
        default=None,
        metavar="K",
        help="with --equilibrium-bound: nodes of each exhaustive search in the banded model"
        f" (default 5,000,000; 0 turns it off; at most {MAX_BAND_NODES:,})",
    )
    p.add_argument(
        "--window-width",
        type=float,
        default=None,
        metavar="W",
        help="with --equilibrium-bound: the narrowest depth window, in units of d, in"
        " (0.01, 100) (default 0.1; smaller is tighter and slower for swarms a few d across,"
        " e.g. 0.05)",
    )
    p.add_argument(
        "--max-windows",
        type=int,
        default=None,
        metavar="K",
        help="with --equilibrium-bound: the most depth windows a cell tries, an integer in"
        " [90, 400] (default 90; larger is tighter and slower for swarms many d across, e.g."
        " 125 with --window-width 0.08)",
    )
    p.add_argument(
        "--out", metavar="DIR", help="write reports, certificates and counterexample scenarios"
    )
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        help="draw the proved radii, the widest equilibrium and the paper's sigma against N",
    )


#: Plain-text mathematics of the detail lines, and how the report prints it.
_UNICODE = (
    ("sum|e|^2", "Σ‖e_i‖²"),
    ("max|e_i|", "max‖e_i‖"),
    ("sigma^2", "σ²"),
    ("sigma", "σ"),
    (" <= ", " ≤ "),
    (" >= ", " ≥ "),
)


def _unicode(line: str) -> str:
    for plain, nice in _UNICODE:  # whole words only: the lemma paper_sigma keeps its name
        before = r"(?<!\w)" if plain[0].isalnum() else ""
        after = r"(?!\w)" if plain[-1].isalnum() else ""
        line = re.sub(before + re.escape(plain) + after, nice, line)
    return line


#: The paper's three readings of its bound, as the report names them.
READING_TEXT = {"sum_sq": "Σ‖e_i‖² ≤ σ²", "max_radius": "max‖e_i‖ ≤ σ", "diameter": "diameter ≤ σ"}


def _f(x: float | int | str | None, digits: int = 4) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        if not math.isfinite(x):
            return "-"
        return f"{x:.{digits}g}"
    return str(x)


def _answer(report: VerifyReport) -> list[str]:
    """The report's first lines: what is proved, what was found, and the paper's verdict."""
    out: list[str] = []
    ev = report.eventual
    if ev.status == "proved" and ev.bound is not None:
        out.append(f"  ends up within: max‖e_i‖ ≤ {_f(float(ev.bound), 6)} eventually (proved)")
    cb = report.cut_balance
    if cb is not None and cb.status == "proved" and cb.bound is not None:
        out.append(
            f"  equilibria: max‖e_i‖ < {_f(float(cb.bound), 6)} at every equilibrium (proved;"
            " the eventual radius too if the robots stay apart)"
        )
    if report.bound is not None:
        out.append(f"  at all times: R ≤ {_f(report.bound, 6)} once R has entered it (proved)")
    else:
        out.append(f"  at all times: no bound proved ({report.certificate.reason or 'see below'})")
    eq = report.equilibria
    if eq is not None and eq.status == "found":
        out.append(
            f"  widest equilibrium found: {_f(eq.worst_radius, 6)} (a measurement; bracket"
            f" {_f(report.bracket_equilibria or report.bracket, 4)})"
        )
    fal = report.falsification
    bad = [READING_TEXT[n] for n, v in fal.readings.items() if v.status == "falsified"]
    verdict = "falsified under " + ", ".join(bad) if bad else "not falsified by the search"
    out.append(f"  the paper's σ = {_f(fal.sigma, 6)}: {verdict}")
    return out


def format_report(report: VerifyReport) -> str:
    """Human-readable report for one N."""
    fal = report.falsification
    lines = [f"N = {report.robots}, n = {report.dim}"]
    lines.extend(_answer(report))
    lines.append("  details:")
    lines.append("  lemmas:")
    for lem in report.lemmas:
        lines.append(f"    {lem.name:<18} {lem.status:<14} {lem.detail}")
    lines.append(f"  paper: sigma = {_f(fal.sigma, 6)}")
    for name, v in fal.readings.items():
        cx = v.counterexample
        extra = ""
        if cx is not None:
            extra = (
                f"  ({cx.kind}, {cx.start} start: {_f(cx.value, 6)} > {_f(cx.limit, 6)}, "
                f"ratio {_f(cx.ratio, 4)})"
            )
        lines.append(f"    {name:<11} {v.status}{extra}")
    cert = report.certificate
    lines.append(
        f"  corrected: bound = {_f(report.bound, 6)}  status = {report.status}"
        f"  theorem: {report.theorem or '-'}"
    )
    lines.append(
        f"    farthest-robot R* = {_f(cert.bound, 6)} [{cert.status}; "
        f"{len(cert.cells)} cell{'' if len(cert.cells) == 1 else 's'}; "
        f"check_certificate {'ok' if report.certificate_checked else 'no'}; sympy re-check "
        f"{report.recheck.status} ({report.recheck.inequalities} inequalities)]"
    )
    if cert.status != "proved":
        lines.append(f"    reason: {cert.reason}")
    env = report.envelope
    if env is not None:
        lines.append(
            f"    on a certified lower envelope F_l <= F ({len(env.pieces)} pieces, checked on"
            f" {len(env.floors)} intervals): every bound below holds for F (Lemma M)"
        )
    at = report.entry
    if at is not None and at.bound_exact is not None and at.inward_speed is not None:
        r1, mu = _f(float(at.bound_exact), 6), _f(float(at.inward_speed), 4)
        lines.append(f"    entry: from R(t0) > {r1}, R <= {r1} after at most (R(t0) - {r1}) / {mu}")
    vb = report.vbound
    if vb.bound_sum_sq is not None:
        lines.append(
            f"    V-based: V' < 0 whenever sum|e|^2 > {_f(float(vb.bound_sum_sq), 6)} "
            f"(RMS radius {_f(vb.bound_rms, 4)})"
        )
    ev = report.eventual
    lines.append(
        f"  eventual: limsup max|e_i| <= {_f(None if ev.bound is None else float(ev.bound), 6)}"
        f"  status = {ev.status}"
        + (
            f"  (from {_f(float(ev.start), 6)}, {len(ev.stages)} stage"
            f"{'' if len(ev.stages) == 1 else 's'})"
            if ev.start is not None
            else ""
        )
    )
    if ev.status != "proved":
        lines.append(f"    reason: {ev.reason}")
    eq = report.equilibria
    if eq is None:
        lines.append("  widest equilibrium: not searched (N too large)")
    elif eq.status == "found":
        stable = "stable" if eq.stable else "unstable"
        lines.append(
            f"  widest equilibrium found: max|e_i| = {_f(eq.worst_radius, 6)} ({stable}; "
            f"{eq.found} distinct, widest stable {_f(eq.worst_stable_radius, 6)}"
            f"{'; on the line only' if eq.dim != report.dim else ''})"
        )
    else:
        lines.append("  widest equilibrium found: none")
    lines.append(f"  bracket eventual/equilibrium = {_f(report.bracket, 4)}")
    cb = report.cut_balance
    if cb is not None:
        if cb.bound is not None:
            lines.append(
                f"  equilibria: every equilibrium{' on the line' if cb.line else ''} has "
                f"max|e_i| < {_f(float(cb.bound), 6)}  "
                f"status = {cb.status} ({len(cb.cells)} cell{'' if len(cb.cells) == 1 else 's'});"
                " limsup <= it if the robots stay apart"
            )
            lines.append(f"  bracket bound/equilibrium = {_f(report.bracket_equilibria, 4)}")
            low = cb.cells[0]  # the lowest cell: where the bound stopped
            lines.append(
                f"    lowest cell [{_f(float(low.r_lo), 6)}, {_f(float(low.r_hi), 6)}]: "
                f"{low.windows} depth windows of width {_f(float(low.width), 4)} (narrower"
                " ones may go lower: --window-width, --max-windows)"
            )
        else:
            lines.append(f"  equilibria bound: {cb.status} ({cb.reason})")
    obs = fal.observed
    conv = sum(1 for o in fal.observations if o.converged)
    lines.append(
        f"  observed ({conv}/{len(fal.observations)} runs converged): max radius "
        f"{_f(obs['max_radius'], 5)}, sum_sq {_f(obs['sum_sq'], 6)}, diameter "
        f"{_f(obs['diameter'], 5)}"
    )
    lines.append(f"  tightness R*/observed = {_f(report.tightness, 4)}")
    c = fal.counts
    lines.append(
        f"  search: {c.evaluations} V' evaluations, {c.runs} runs of {c.steps:,} steps"
        f" (up to {c.continued} pieces), seed {fal.seed}"
    )
    if fal.stopped == "time-limit":
        lines.append(
            f"  WARNING: the search was cut short by --time-limit {_f(fal.time_limit)} s before"
            " its counts ran out: its verdicts rest on fewer runs, and depend on the machine"
        )
    if not report.consistent:
        lines.append("  WARNING: a converged run ended outside the certified bound")
    return "\n".join(_unicode(line) for line in lines)


def _table(reports: list[VerifyReport]) -> str:
    head = (
        f"{'N':>5} {'sigma':>9} {'sum_sq':>13} {'max_radius':>13} {'diameter':>13} "
        f"{'R*':>9} {'status':>10} {'observed':>9} {'R*/obs':>7} "
        f"{'eventual':>9} {'widest eq':>9} {'bracket':>7}"
    )
    rows = [head]
    for r in reports:
        rd = r.falsification.readings
        rows.append(
            f"{r.robots:>5} {_f(r.sigma, 5):>9} {rd['sum_sq'].status:>13} "
            f"{rd['max_radius'].status:>13} {rd['diameter'].status:>13} "
            f"{_f(r.bound, 5):>9} {r.status:>10} "
            f"{_f(r.falsification.observed['max_radius'], 5):>9} {_f(r.tightness, 3):>7} "
            f"{_f(None if r.eventual.bound is None else float(r.eventual.bound), 5):>9} "
            f"{_f(None if r.equilibria is None else r.equilibria.worst_radius, 5):>9} "
            f"{_f(r.bracket, 3):>7}"
        )
    return "\n".join(rows)


def _write_outputs(
    out: Path, rules: Path, design: Design, report: VerifyReport, extra: dict[str, object]
) -> list[Path]:
    final = out / f"N{report.robots}"
    with outputs() as pub:
        folder = pub.directory(final, key="--out")
        written = _write_folder(folder, final, rules, design, report, extra)
    return [final / p.name for p in written]


def _write_folder(
    folder: Path,
    final: Path,
    rules: Path,
    design: Design,
    report: VerifyReport,
    extra: dict[str, object],
) -> list[Path]:
    """Write one size's files into ``folder`` (the staging folder of ``final``)."""
    import yaml

    from fuzzynsb.bounds.certfile import CertificateFile
    from fuzzynsb.fuzzy.spec import spec_to_yaml
    from fuzzynsb.io.atomic import write_json, write_text
    from fuzzynsb.theory.results import counterexample_scenario, replay_scenario
    from fuzzynsb.theory.simulation import simulation_dt

    written: list[Path] = []
    try:
        rel = os.path.relpath(rules.resolve(), final.resolve())
    except ValueError:  # pragma: no cover - another drive on Windows
        rel = str(rules.resolve())
    for name, v in report.falsification.readings.items():
        cx = v.counterexample
        if cx is None:
            continue
        scen = counterexample_scenario(cx, rules=rel)
        scen.update(extra)
        header = (
            f"# Counterexample to the paper's sigma = {cx.sigma:.6g} (reading {name}, "
            f"N = {cx.robots}, n = {cx.dim}).\n"
            f"# kind {cx.kind}, start {cx.start}: {name} = {cx.value:.6g} > {cx.limit:.6g}"
            + (f", V' = {cx.vdot:.6g} >= 0 at the start" if cx.kind == "vdot" else "")
            + f".\n# Replay: fuzzynsb simulate {final.name}/counterexample_{name}.yaml\n"
        )
        path = folder / f"counterexample_{name}.yaml"
        write_text(path, header + yaml.safe_dump(scen, sort_keys=False))
        written.append(path)
    recheck = {  # the sympy re-check of R*, with its inequalities in LaTeX
        "status": report.recheck.status,
        "inequalities": report.recheck.inequalities,
        "failures": list(report.recheck.failures),
        "latex": list(report.recheck.latex),
    }
    cert = CertificateFile.of(
        spec_to_yaml(design.spec),
        force=design if report.envelope is None else report.envelope,
        dim=report.dim,
        radius=report.certificate,
        entry=report.entry,
        vbound=report.vbound,
        eventual=report.eventual,
        equilibria=report.cut_balance,
        envelope=report.envelope,
    )
    eq = report.equilibria
    if eq is not None and eq.status == "found":
        scen = replay_scenario(
            eq.worst_positions, rules=rel, dt=simulation_dt(design, report.robots), steps=2000
        )
        scen.update(extra)
        header = (
            f"# The widest equilibrium found: max|e_i| = {eq.worst_radius:.6g} "
            f"({'stable' if eq.stable else 'unstable'}; N = {eq.robots}, n = {eq.dim}).\n"
            f"# Replay: fuzzynsb simulate {final.name}/worst_equilibrium.yaml (the swarm stays)\n"
        )
        path = folder / "worst_equilibrium.yaml"
        write_text(path, header + yaml.safe_dump(scen, sort_keys=False))
        written.append(path)
    written.append(write_json(folder / "certificate.json", cert.to_dict()))
    written.append(write_json(folder / "recheck.json", recheck))
    if report.envelope is not None:  # what the certificates were built on, to re-check them
        written.append(write_json(folder / "envelope.json", report.envelope.to_dict()))
    written.append(write_json(folder / "report.json", report.to_dict()))
    return written


def plot_rows(reports: list[VerifyReport]) -> list[dict[str, float | None]]:
    """The numbers ``--plot`` draws, per size (the keys of
    :data:`fuzzynsb.plotting.verify.SERIES`)."""
    rows: list[dict[str, float | None]] = []
    for r in reports:
        eq = r.equilibria
        cb = r.cut_balance
        rows.append(
            {
                "robots": float(r.robots),
                "R_star": r.bound,
                "eventual": None if r.eventual.bound is None else float(r.eventual.bound),
                "equilibrium_bound": None if cb is None or cb.bound is None else float(cb.bound),
                "widest_equilibrium": (
                    eq.worst_radius if eq is not None and eq.status == "found" else None
                ),
                "observed": r.falsification.observed["max_radius"],
                "sigma": r.falsification.sigma,
            }
        )
    return rows


def _plot(path: str, design: Design, reports: list[VerifyReport], dim: int) -> None:
    from fuzzynsb.plotting.output import save_figure
    from fuzzynsb.plotting.verify import verify_figure

    title = design.spec.description or Path(path).stem
    save_figure(verify_figure(plot_rows(reports), title=title, dim=dim), path)


def _counts(args: argparse.Namespace) -> dict[str, int]:
    """The counts given by ``--evaluations``, ``--runs``, ``--steps``, ``--continued``."""
    return {
        name: integer(getattr(args, name), key=f"--{name}", minimum=1, maximum=limit)
        for name, limit in MAX_COUNTS.items()
        if getattr(args, name) is not None
    }


def run(args: argparse.Namespace) -> int:
    """Execute ``fuzzynsb verify``."""
    from fuzzynsb.bounds.cutbalance_search import (
        BAND_NODES,
        CELL_RATIO,
        MAX_WINDOWS,
        MIN_RATIO,
        WINDOW_WIDTH,
        valid_max_windows,
        valid_window_width,
    )
    from fuzzynsb.theory.verify import DEFAULT_ROBOTS, verify_sizes

    rules = Path(args.rules)
    if args.out:
        check_output(args.out, key="--out", kind="folder")
    if args.plot:
        check_output(args.plot, key="--plot", suffixes=FIGURE_SUFFIXES)
    dim = dimension(args.dim, key="--dim")
    counts = _counts(args)
    time_limit = None
    if args.time_limit is not None:
        time_limit = positive_number(args.time_limit, key="--time-limit")
    cell_ratio = MIN_RATIO
    if args.min_cell_ratio is not None:
        cell_ratio = number(args.min_cell_ratio, key="--min-cell-ratio", above=1, below=CELL_RATIO)
    band_nodes = BAND_NODES
    if args.band_nodes is not None:
        band_nodes = integer(args.band_nodes, key="--band-nodes", minimum=0, maximum=MAX_BAND_NODES)
    window_width = WINDOW_WIDTH
    if args.window_width is not None:
        window_width = valid_window_width(args.window_width, key="--window-width")
    max_windows = MAX_WINDOWS
    if args.max_windows is not None:
        max_windows = valid_max_windows(args.max_windows, key="--max-windows")
    seed = integer(args.seed, key="--seed", minimum=0, maximum=MAX_SEED)
    sizes = tuple(args.robots) if args.robots else DEFAULT_ROBOTS
    for n in sizes:
        robot_count(n, key="--robots")
        check_verify_robots(n, key="--robots")
    design = load_rules_design(args)
    table = not args.robots
    reports = []
    for rep in verify_sizes(
        design,
        sizes,
        dim,
        counts=counts,
        seed=seed,
        time_limit=time_limit,
        equilibrium_bound=args.equilibrium_bound,
        min_cell_ratio=cell_ratio,
        band_nodes=band_nodes,
        window_width=window_width,
        max_windows=max_windows,
    ):
        reports.append(rep)
        if args.json:
            print(json_text(rep.to_dict()), flush=True)
        else:
            print(format_report(rep), flush=True)
        if args.out:
            _write_outputs(Path(args.out), rules, design, rep, scenario_distance(args))
    if table and not args.json:
        print()
        print(_table(reports))
    if args.plot:
        _plot(args.plot, design, reports, dim)
    return 0 if all(r.status == "proved" for r in reports) else 1
