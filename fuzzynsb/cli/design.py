"""``fuzzynsb design RULES.yaml``: validate a design, report its constants and conditions.

Exit codes: 0 valid design; 1 a readable file whose design violates eq. (4) (the report says
which condition); 2 invalid input.
"""

from __future__ import annotations

import argparse
from typing import Any

from fuzzynsb.cli.commands import add_command
from fuzzynsb.cli.rules_args import add_rules_arguments, load_rules_design
from fuzzynsb.fuzzy.constants import DesignConstants, derive_constants, fraction_str
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.io.atomic import check_output
from fuzzynsb.io.jsontext import json_text
from fuzzynsb.plotting.output import FIGURE_SUFFIXES

__all__ = ["format_report", "register", "run"]

_CONDITION_TEXT = {
    "zero_at_zero": "F(0) = 0",
    "attraction_positive": "F(u) > 0 on (0, beta_b]      (attraction)",
    "repulsion_negative": "F(u) < 0 on (-d, 0)          (repulsion)",
    "monotone": "F non-decreasing on the universe",
    "partition_of_unity": "input sets sum to 1 (partition of unity)",
    "covered": "some rule fires everywhere on the universe",
}
_EQ4 = ("zero_at_zero", "attraction_positive", "repulsion_negative")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``design`` subcommand."""
    p = add_command(sub, "design", run)
    p.add_argument("rules", metavar="RULES.yaml", help="design file")
    add_rules_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a report")
    p.add_argument(
        "--plot", metavar="OUT.png", help="draw input/output sets, F(u) and g(s) to this file"
    )


def _num(x: float) -> str:
    return f"{x:.6g}"


def format_report(design: Design, c: DesignConstants) -> str:
    """The human-readable report printed by ``fuzzynsb design``."""
    spec = design.spec
    lines: list[str] = []
    title = spec.description or (str(spec.source) if spec.source else "design")
    lines.append(f"Design: {title}")
    if spec.source is not None:
        lines.append(f"  file: {spec.source}")
    lines.append(
        f"  d = {_num(spec.distance)}, Nf = {spec.nf} ({2 * spec.nf + 1} rules), "
        f"defuzzify = {spec.defuzzify}, form = {spec.form}"
    )
    lines.append(
        f"  input universe [{_num(spec.input.universe[0])}, {_num(spec.input.universe[1])}], "
        f"output universe [{_num(spec.output.universe[0])}, {_num(spec.output.universe[1])}]"
    )
    lines.append("")
    lines.append(
        f"  {'k':<3}{'input set':<34}{'peak u_k':>9}    {'output set':<34}{'centre a_k':>10}"
    )
    for k, t in enumerate(spec.input.terms, start=1):
        o = spec.consequent(t.name)
        it = f"{t.name} {t.shape}(" + ", ".join(_num(x) for x in t.params) + ")"
        ot = f"{o.name} {o.shape}(" + ", ".join(_num(x) for x in o.params) + ")"
        lines.append(f"  {k:<3}{it:<34}{_num(t.peak):>9} -> {ot:<34}{_num(o.peak):>10}")
    lines.append("")
    method = (
        "exact rational arithmetic"
        if c.status == "exact"
        else "NUMERICALLY on a dense grid (no exact description: not certifiable)"
    )
    lines.append(f"Constants (computed in {method}):")
    ex = c.exact

    def row(name: str, value: float, exact_value: Any = None) -> None:
        tail = f"   = {fraction_str(exact_value)}" if exact_value is not None else ""
        lines.append(f"  {name:<8} {_num(value):>12}{tail}")

    for name in ("A_min", "A_max", "a_first", "a_last", "G_rmin", "G_rmax", "G_amin", "G_amax"):
        row(name, getattr(c, name), getattr(ex, name) if ex else None)
    row("alpha", c.alpha, ex.alpha if ex else None)
    row("beta", c.beta, ex.beta if ex else None)
    lines.append("  (alpha = min(G_amin, |A_min|), beta = |A_min| * d: the paper's constants)")
    if ex is not None:
        slopes = ", ".join(fraction_str(x) for x in ex.slopes)
    else:
        slopes = ", ".join(_num(x) for x in c.slopes)
    lines.append(f"  segment slopes m_1..m_{2 * spec.nf}: {slopes}")
    lines.append("")
    lines.append("Conditions:")
    conds = c.conditions
    for key, text in _CONDITION_TEXT.items():
        ok = getattr(conds, key)
        tag = " [eq. 4]" if key in _EQ4 else ""
        lines.append(f"  {'pass' if ok else 'FAIL'}  {text}{tag}")
    if c.warnings:
        lines.append("")
        lines.append("Warnings:")
        lines.extend(f"  - {w}" for w in c.warnings)
    lines.append("")
    if conds.eq4:
        lines.append("Result: valid design (eq. 4 holds).")
    else:
        failed = [k for k in _EQ4 if not getattr(conds, k)]
        lines.append("Result: the design violates eq. (4): " + ", ".join(failed) + ".")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Run ``fuzzynsb design``."""
    if args.plot:
        check_output(args.plot, key="--plot", suffixes=FIGURE_SUFFIXES)
    design = load_rules_design(args)
    c = derive_constants(design)
    if args.plot:
        from fuzzynsb.plotting.design import design_figure
        from fuzzynsb.plotting.output import save_figure

        save_figure(design_figure(design), args.plot, dpi=110)
    if args.json:
        out = {"rules": str(args.rules), **c.to_dict()}
        if args.plot:
            out["plot"] = str(args.plot)
        print(json_text(out, indent=2))
    else:
        print(format_report(design, c))
        if args.plot:
            print(f"Plot written to {args.plot}")
    return 0 if c.conditions.eq4 else 1
