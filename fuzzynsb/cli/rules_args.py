"""The options every command taking ``RULES`` shares: ``--format`` and ``--distance``.

``RULES`` may be a ``rules.yaml``, a MATLAB ``.fis``, an FCL ``.fcl`` or a fuzzylite ``.fll``
file, chosen by extension (:mod:`fuzzynsb.formats.dispatch`) or by ``--format``. These formats
have no desired distance ``d``: ``--distance D`` gives it (it overrides the file's own value,
for every format, a ``rules.yaml`` included).

>>> import argparse
>>> from pathlib import Path
>>> import fuzzynsb
>>> paper = Path(fuzzynsb.__file__).resolve().parents[1] / "examples" / "paper.yaml"
>>> p = argparse.ArgumentParser()
>>> _ = p.add_argument("rules")
>>> add_rules_arguments(p)
>>> args = p.parse_args([str(paper), "--distance", "7.5"])
>>> load_rules_design(args).distance_exact
Fraction(15, 2)
"""

from __future__ import annotations

import argparse

from fuzzynsb.formats import FORMATS, load_design, parse_distance
from fuzzynsb.fuzzy.design import Design

__all__ = ["add_rules_arguments", "load_rules_design", "scenario_distance"]


def add_rules_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--format`` and ``--distance`` to a command whose positional ``rules`` is a design."""
    parser.add_argument(
        "--format",
        choices=FORMATS,
        help="format of RULES (default: by extension: .yaml/.yml, .fis, .fcl, .fll; "
        "anything else is read as yaml)",
    )
    parser.add_argument(
        "--distance",
        metavar="D",
        help="desired distance d > 0 (such as 10, 7.5 or 1/3): required for a .fis, .fcl or "
        ".fll file without a 'fuzzynsb: distance=' comment; overrides the file's own value",
    )


def load_rules_design(args: argparse.Namespace) -> Design:
    """The design ``args.rules`` names, read with ``args.format`` and ``args.distance``."""
    distance = None if args.distance is None else parse_distance(args.distance)
    return load_design(args.rules, format=args.format, distance=distance)


def scenario_distance(args: argparse.Namespace) -> dict[str, object]:
    """``{"distance": d}`` for the replay scenarios a command writes, if ``--distance`` was given.

    A scenario's ``distance:`` key overrides its rules file's ``d`` as ``--distance`` does, so
    a replay of a ``.fis`` file without a ``fuzzynsb:`` comment loads.

    >>> scenario_distance(argparse.Namespace(distance="15/2")), scenario_distance(
    ...     argparse.Namespace(distance=None))
    ({'distance': '15/2'}, {})
    """
    if args.distance is None:
        return {}
    d = parse_distance(args.distance)
    return {"distance": int(d) if d.denominator == 1 else f"{d.numerator}/{d.denominator}"}
