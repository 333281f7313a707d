"""Command-line interface: ``fuzzynsb <command> ...``.

Each subcommand lives in its own module under :mod:`fuzzynsb.cli` and exposes
``register(subparsers)``, which adds its parser with :func:`fuzzynsb.cli.commands.add_command`
(that module holds every command's help texts) and so sets ``func`` (a callable taking the
parsed namespace and returning an exit code). The CLI may import every other subpackage; nothing
imports it. Exit codes are shared by every command and defined in :mod:`fuzzynsb.errors`
(:func:`fuzzynsb.errors.exit_code`):

* 0 -- success;
* 1 -- a valid input whose result is negative (a design violating eq. (4), a bound not proved,
  an infeasible optimisation);
* 2 -- invalid input (the message names the file, line, key and what was expected), a run that
  cannot go on, or a solver failure: one error line, no traceback;
* 130 -- interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from fuzzynsb import __version__
from fuzzynsb.cli.commands import COMMAND_TEXT
from fuzzynsb.errors import EXIT_ERROR, FuzzyNSBError, exit_code

__all__ = ["COMMANDS", "build_parser", "main"]

#: Subcommand modules, in the order ``--help`` lists them.
COMMANDS: tuple[str, ...] = (*COMMAND_TEXT, "convert")


class _Parser(argparse.ArgumentParser):
    """An argparse parser whose usage errors exit with code 2 and no traceback (argparse's own)."""


def build_parser() -> argparse.ArgumentParser:
    """Build the full argument parser (also used to generate the CLI reference in the docs)."""
    parser = _Parser(
        prog="fuzzynsb",
        description="Fuzzy swarm control with NSB multitasking, and a verifier for its theorem.",
    )
    parser.add_argument("--version", action="version", version=f"fuzzynsb {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        module = importlib.import_module(f"fuzzynsb.cli.{name}")
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI with ``argv`` (default: ``sys.argv[1:]``) and return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_ERROR
    try:
        code: int = args.func(args)
    except FuzzyNSBError as exc:
        print(f"fuzzynsb {args.command}: error: {exc}", file=sys.stderr)
        return exit_code(exc)
    except BrokenPipeError as exc:  # e.g. `fuzzynsb design x.yaml --json | head -c 100`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return exit_code(exc)
    except KeyboardInterrupt as exc:
        print("fuzzynsb: interrupted", file=sys.stderr)
        return exit_code(exc)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
