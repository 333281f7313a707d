"""``fuzzynsb convert IN OUT``: a design from one format to another.

The formats are ``yaml`` (``rules.yaml``), ``fis`` (MATLAB), ``fcl`` (IEC 61131-7) and ``fll``
(fuzzylite), chosen by extension or by ``--format`` (input) and ``--to`` (output). The input
is validated as ``fuzzynsb design`` would; the output is written atomically and read back, and
the command fails if it does not give the same design. The desired distance ``d`` is written
into a ``fuzzynsb:`` comment of a ``.fis``/``.fcl``/``.fll`` file, so a round trip keeps it.

Exit codes: 0 written; 2 invalid input (or an output that does not read back the same).
"""

from __future__ import annotations

import argparse

from fuzzynsb.cli.commands import add_command
from fuzzynsb.cli.rules_args import add_rules_arguments, load_rules_design
from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats import FORMATS, format_of, load_spec, write_design
from fuzzynsb.io.atomic import check_output

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``convert`` subcommand."""
    p = add_command(sub, "convert", run)
    p.add_argument("rules", metavar="IN", help="design file to read")
    p.add_argument("output", metavar="OUT", help="file to write")
    add_rules_arguments(p)
    p.add_argument("--to", choices=FORMATS, help="format of OUT (default: by its extension)")


def run(args: argparse.Namespace) -> int:
    """Run ``fuzzynsb convert``."""
    check_output(args.output, key="OUT")
    design = load_rules_design(args)
    fmt = format_of(args.output, args.to)
    write_design(design.spec, args.output, format=fmt)
    back = load_spec(args.output, format=fmt)
    spec = design.spec
    if (
        back.input != spec.input
        or back.rules != spec.rules
        or back.distance_exact != spec.distance_exact
        or back.centers_exact != spec.centers_exact
        or back.defuzzify != spec.defuzzify
        or (spec.defuzzify == "centroid" and back.output != spec.output)
    ):
        raise RuleFileError(
            "the written file does not read back as the same design", file=args.output
        )
    print(f"{args.rules} ({format_of(args.rules, args.format)}) -> {args.output} ({fmt})")
    return 0
