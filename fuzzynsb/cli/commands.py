"""The subcommands' ``--help`` texts, and the one helper that adds a subcommand's parser.

Every subcommand module's ``register(subparsers)`` calls :func:`add_command` with its name and
its ``run`` function, then adds its own arguments. The one-line help shown by ``fuzzynsb --help``
and the paragraph opening ``fuzzynsb <command> --help`` stand together in :data:`COMMAND_TEXT`,
in the order ``--help`` lists the commands.

>>> import argparse
>>> sub = argparse.ArgumentParser(prog="fuzzynsb").add_subparsers()
>>> p = add_command(sub, "design", lambda args: 0)
>>> p.description == COMMAND_TEXT["design"].description
True
>>> p.get_default("func")(None)
0
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["COMMAND_TEXT", "CommandText", "add_command"]


@dataclass(frozen=True)
class CommandText:
    """The help texts of one subcommand.

    Attributes
    ----------
    help : str
        The line ``fuzzynsb --help`` shows for the command.
    description : str
        The paragraph that opens ``fuzzynsb <command> --help`` (it ends with the exit codes).
    """

    help: str
    description: str


#: The subcommands, in the order ``fuzzynsb --help`` lists them, with their help texts.
COMMAND_TEXT: dict[str, CommandText] = {
    "design": CommandText(
        help="validate a rules.yaml design and report its constants",
        description=(
            "Load a rules.yaml design, build its scikit-fuzzy system and compiled evaluator, "
            "and report the paper's constants (eqs. 5-7) and the shape conditions of eq. (4). "
            "Exit 0: valid design; 1: the design violates eq. (4); 2: invalid input."
        ),
    ),
    "simulate": CommandText(
        help="simulate a swarm (eq. 8) or NSB multitasking from a scenario.yaml",
        description=(
            "Run the scenario with explicit Euler steps p[k+1] = p[k] + v[k] dt, where v is "
            "the NSB composition v_o + N_o v_g + N_og v_s (pure aggregation, eq. 8, without "
            "obstacles and goal). Exit 0: the run finished; 2: invalid input or a run that "
            "had to stop."
        ),
    ),
    "verify": CommandText(
        help="verify the paper's theorem: lemmas, falsify sigma, certify a corrected radius",
        description=(
            "Run the proof obligations, search for counterexamples to the paper's radius "
            "sigma under three readings (sum of squares, largest radius, diameter) and "
            "certify the farthest-robot radius R*(N). Exit 0: corrected bound proved for "
            "every N; 1: not proved for some N; 2: bad input."
        ),
    ),
    "check": CommandText(
        help="re-check a certificate file (verify --out) in exact arithmetic, no search",
        description=(
            "Read a certificate.json written by `fuzzynsb verify --out`, take the design "
            "embedded in it (or RULES, which must have the same SHA-256 digest) and re-check "
            "every proved statement (the radius R*, its entry time, the V-based bound, the "
            "eventual bootstrap, the bound over equilibria, the lower envelope) in exact "
            "rational arithmetic, running no search. Exit 0: every claimed statement holds; "
            "1: one does not (the first failed condition is named); 2: the file is unreadable, "
            "malformed or not about RULES."
        ),
    ),
    "reproduce": CommandText(
        help="re-run the paper's Table 1 and Figures 5-7 with the bundled design",
        description=(
            "Run Table 1 (N = 10, 20, 30 x sigma_s* = 10, 30, the design scaled to each "
            "distance, a few seeds per row: median and range of the paper's R and of the "
            "farthest radius, the paper's sigma and its verdict per reading, the certified R*) "
            "and the simulations of Figures 5-7, and write table1.csv, table1.md, table1.json, "
            "fig5.png, fig6.png, fig7.png and figures.json. Exit 0: every R* proved and at "
            "least every observed farthest radius; 1: some R* not proved; 2: invalid input."
        ),
    ),
    "optimize": CommandText(
        help="search output centres that minimise a certified radius (cvxpy)",
        description=(
            "Search the output centres a_k (input sets fixed) that minimise the certified "
            "eventual radius (--objective eventual, default), the certified farthest-robot "
            "radius R*(N) (--objective corrected) or the paper's sigma (--objective paper, for "
            "comparison), under the sign conditions of eq. (4), a "
            "monotone F, a force limit, a minimum repulsion and optionally a minimum slope at "
            "0. The result is re-certified by the code path of `fuzzynsb verify`; that is the "
            "number reported. Options may also be given in an `optimize:` section of the rules "
            "file. Exit 0: a design was returned; 1: infeasible constraints or nothing "
            "certified; 2: invalid input or a solver failure."
        ),
    ),
    "sweep": CommandText(
        help="run a parameter study (SWEEP.yaml) locally or on a Dask cluster, resumably",
        description=(
            "Run a task (verify, certify or simulate) at every point of the grid of a "
            "SWEEP.yaml (robots, dim, seed, budget, design and scenario keys), in local "
            "processes or on a dask.distributed cluster (--scheduler). Each point's result is "
            "stored under --out as it finishes, so a rerun computes only what is missing; "
            "results.csv, results.jsonl and plots are written at the end. Exit 0: every point "
            "computed; 1: some point failed (its row has the error); 2: invalid input; "
            "130: interrupted (what finished is kept)."
        ),
    ),
    "convert": CommandText(
        help="convert a design between rules.yaml, MATLAB .fis, FCL and fuzzylite .fll",
        description=(
            "Read a design (rules.yaml, .fis, .fcl or .fll, by extension or --format), validate "
            "it and write it in the format of OUT's extension (or --to). Centre-average designs "
            "are written as zero-order Sugeno / singleton systems (eq. 3 exactly), centroid "
            "designs as Mamdani min/max/centroid; the distance d goes into a 'fuzzynsb:' "
            "comment. Exit 0: written; 2: invalid input."
        ),
    ),
}


def add_command(
    sub: argparse._SubParsersAction[argparse.ArgumentParser],
    name: str,
    run: Callable[[argparse.Namespace], int],
) -> argparse.ArgumentParser:
    """Add the subcommand ``name`` with its texts from :data:`COMMAND_TEXT`.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``fuzzynsb`` parser.
    name : str
        A key of :data:`COMMAND_TEXT`.
    run : callable
        Called with the parsed namespace; returns the exit code (stored as ``func``).

    Returns
    -------
    argparse.ArgumentParser
        The new subcommand parser, for the caller to add its arguments to.
    """
    text = COMMAND_TEXT[name]
    p = sub.add_parser(name, help=text.help, description=text.description)
    p.set_defaults(func=run)
    return p
