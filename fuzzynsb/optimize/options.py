r"""Options of ``fuzzynsb optimize``: the :class:`OptimizeOptions` record and the ``optimize:``
section of a rules file.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.spec import RuleSpec
from fuzzynsb.io.limits import MAX_SAMPLES
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "CONSTRAINT_NAMES",
    "OBJECTIVES",
    "OPTION_KEYS",
    "Objective",
    "OptimizeOptions",
    "options_from_spec",
]

Objective = Literal["corrected", "eventual", "paper"]

#: Objectives: the certified all-time radius R* (default), the certified eventual radius
#: (among the designs the R* programme proposes), or the paper's sigma (comparison only).
OBJECTIVES: tuple[str, ...] = ("corrected", "eventual", "paper")

#: Constraint groups, by the name used in reports and infeasibility messages.
CONSTRAINT_NAMES: dict[str, str] = {
    "sign": "sign conditions of eq. (4)",
    "monotone": "monotone F (non-decreasing centres and F)",
    "max_force": "force limit |A_min|, A_max <= max_force",
    "min_repulsion": "minimum repulsion F(-d/2) <= -min_repulsion",
    "min_slope": "minimum slope F'(0-), F'(0+) >= min_slope",
    "shared_outputs": "rules sharing one output set keep one centre",
}

#: Keys accepted in the ``optimize:`` section of a rules file, with what each expects.
OPTION_KEYS: dict[str, str] = {
    "robots": "an integer number of robots >= 2",
    "dim": "an integer dimension 1, 2 or 3",
    "objective": "one of " + ", ".join(OBJECTIVES),
    "max_force": "a number > 0",
    "min_repulsion": "a number >= 0",
    "min_slope": "a number >= 0",
    "sign_margin": "a number > 0",
    "samples": f"an integer from 2 to {MAX_SAMPLES} (grid points per piece of F)",
    "digits": "an integer from 4 to 15 (significant digits of the written centres)",
    "solver": "the name of an installed cvxpy LP solver (SCIPY, HIGHS, CLARABEL, ...)",
}

#: Integer options: their smallest (and largest) accepted value.
_INTEGER_RANGES: dict[str, tuple[int, int | None]] = {
    "robots": (2, None),
    "dim": (1, 3),
    "samples": (2, MAX_SAMPLES),
    "digits": (4, 15),
}
#: Number options: strictly positive (``True``) or non-negative (``False``).
_POSITIVE: dict[str, bool] = {
    "max_force": True,
    "min_repulsion": False,
    "min_slope": False,
    "sign_margin": True,
}


# --------------------------------------------------------------------------- options


@dataclass(frozen=True, kw_only=True)
class OptimizeOptions:
    """Options of :func:`optimize_design` (``None``: a default derived from the input).

    Attributes
    ----------
    robots, dim:
        :math:`N` and the dimension :math:`n` the certified radius is for.
    objective:
        ``"eventual"`` (default: the smallest certified eventual radius, ``docs/eventual.rst``,
        among the designs the :math:`R^*` programme proposes), ``"corrected"`` (minimise the
        certified :math:`R^*`) or ``"paper"`` (the paper's :math:`\\sigma`, for comparison
        only).
    max_force:
        Bound on :math:`|A_{\\min}|` and :math:`A_{\\max}` (and on every :math:`|a_k|`);
        default: the input's :math:`\\max(|A_{\\min}|, A_{\\max})`.
    min_repulsion:
        Require :math:`F(-d/2) \\le -` ``min_repulsion``; default: the input's
        :math:`-F(-d/2)` (the repulsion may not weaken at half the desired distance).
    min_slope:
        Optional lower bound on the one-sided slopes :math:`F'(0^-)`, :math:`F'(0^+)`.
    sign_margin:
        Strictness of eq. (4): :math:`a_k \\le -\\epsilon` (repulsion centres),
        :math:`a_k \\ge \\epsilon` (attraction centres); default :math:`10^{-3}` ``max_force``.
    samples:
        Interior grid points per piece of :math:`F` for the sampled certificate conditions.
    digits:
        Significant digits (relative to ``max_force``) of the written centres.
    solver:
        cvxpy solver for the linear programmes (``SCIPY`` = HiGHS through scipy, silent).
    rel_tol:
        Relative precision of the bisection over :math:`R`.
    """

    robots: int = 30
    dim: int = 2
    objective: Objective = "eventual"
    max_force: float | None = None
    min_repulsion: float | None = None
    min_slope: float | None = None
    sign_margin: float | None = None
    samples: int = 24
    digits: int = 8
    solver: str = "SCIPY"
    rel_tol: float = 1e-6


def options_from_spec(spec: RuleSpec) -> dict[str, Any]:
    """Validate the ``optimize:`` section of ``spec`` into keyword values for the options.

    Parameters
    ----------
    spec:
        A parsed rules file; ``spec.optimize`` is the raw mapping (or ``None``).

    Returns
    -------
    dict
        Keys among :data:`OPTION_KEYS`, values validated by :class:`fuzzynsb.io.validate.Reader`
        like every value of a rules file (numbers as floats; ``1e-3`` and ``"1/1000"`` are
        numbers too).

    Raises
    ------
    RuleFileError
        Naming the file, the line, the key (``optimize.max_force``) and the expectation.

    Examples
    --------
    >>> from fuzzynsb.fuzzy.rules import parse_rules
    >>> spec = parse_rules({"distance": 10, "partition": {"u": [-10, 0, 10], "a": [-1, 0, 1]},
    ...                     "optimize": {"robots": 20, "max_force": 2}})
    >>> options_from_spec(spec)
    {'robots': 20, 'max_force': 2.0}
    """
    raw = spec.optimize
    if raw is None:
        return {}
    path: KeyPath = ("optimize",)
    reader = Reader(source=spec.source, lines=spec.lines, error=RuleFileError)
    section = reader.mapping(path, raw, keys=OPTION_KEYS)
    out: dict[str, Any] = {}
    for key, value in section.items():
        at: KeyPath = (*path, key)
        want = OPTION_KEYS[key]
        if key in _INTEGER_RANGES:
            low, high = _INTEGER_RANGES[key]
            out[key] = reader.integer(at, value, minimum=low, maximum=high, expected=want)
        elif key in _POSITIVE:
            strict = _POSITIVE[key]
            limits = {"above": 0} if strict else {"at_least": 0}
            out[key] = float(reader.number(at, value, expected=want, **limits))
        elif key == "objective":
            out[key] = reader.choice(at, value, OBJECTIVES, expected=want)
        else:  # solver
            out[key] = reader.string(at, value, nonempty=True, expected=want).upper()
    return out
