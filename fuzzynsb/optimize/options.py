r"""Options of ``fuzzynsb optimize``: the :class:`OptimizeOptions` record and the ``optimize:``
section of a rules file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.spec import RuleSpec
from fuzzynsb.io.yamldoc import KeyPath, format_key

__all__ = [
    "CONSTRAINT_NAMES",
    "OBJECTIVES",
    "OPTION_KEYS",
    "Objective",
    "OptimizeOptions",
    "options_from_spec",
]

Objective = Literal["corrected", "paper"]

#: Objectives: the certified radius (default) or the paper's sigma (comparison only).
OBJECTIVES: tuple[str, ...] = ("corrected", "paper")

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
    "dim": "an integer dimension >= 1",
    "objective": "one of " + ", ".join(OBJECTIVES),
    "max_force": "a number > 0",
    "min_repulsion": "a number >= 0",
    "min_slope": "a number >= 0",
    "sign_margin": "a number > 0",
    "samples": "an integer >= 2 (grid points per piece of F)",
    "digits": "an integer from 4 to 15 (significant digits of the written centres)",
    "solver": "the name of an installed cvxpy LP solver (SCIPY, HIGHS, CLARABEL, ...)",
}

_INT_KEYS = {"robots": 2, "dim": 1, "samples": 2, "digits": 4}
_NUM_KEYS = {"max_force": "pos", "min_repulsion": "nonneg", "min_slope": "nonneg"}
_NUM_KEYS["sign_margin"] = "pos"


# --------------------------------------------------------------------------- options


@dataclass(frozen=True, kw_only=True)
class OptimizeOptions:
    """Options of :func:`optimize_design` (``None``: a default derived from the input).

    Attributes
    ----------
    robots, dim:
        :math:`N` and the dimension :math:`n` the certified radius is for.
    objective:
        ``"corrected"`` (minimise the certified :math:`R^*`) or ``"paper"`` (the paper's
        :math:`\\sigma`, for comparison only).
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
    objective: Objective = "corrected"
    max_force: float | None = None
    min_repulsion: float | None = None
    min_slope: float | None = None
    sign_margin: float | None = None
    samples: int = 24
    digits: int = 8
    solver: str = "SCIPY"
    rel_tol: float = 1e-6


def _option_error(spec: RuleSpec, key: str, message: str) -> RuleFileError:
    path: KeyPath = ("optimize", key)
    return RuleFileError(
        message,
        file=spec.source,
        line=spec.lines.get(path, spec.lines.get(("optimize",))),
        key=format_key(path),
        expected=OPTION_KEYS.get(key, "one of " + ", ".join(OPTION_KEYS)),
    )


def options_from_spec(spec: RuleSpec) -> dict[str, Any]:
    """Validate the ``optimize:`` section of ``spec`` into keyword values for the options.

    Parameters
    ----------
    spec:
        A parsed rules file; ``spec.optimize`` is the raw mapping (or ``None``).

    Returns
    -------
    dict
        Keys among :data:`OPTION_KEYS`, values validated (numbers as floats).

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
    out: dict[str, Any] = {}
    for key, value in raw.items():
        if not isinstance(key, str) or key not in OPTION_KEYS:
            raise _option_error(spec, str(key), f"unknown option {key!r}")
        if key in _INT_KEYS:
            if isinstance(value, bool) or not isinstance(value, int) or value < _INT_KEYS[key]:
                raise _option_error(spec, key, f"got {value!r}")
            if key == "digits" and value > 15:
                raise _option_error(spec, key, f"got {value!r}")
            out[key] = value
        elif key in _NUM_KEYS:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise _option_error(spec, key, f"got {value!r}")
            x = float(value)
            ok = math.isfinite(x) and (x > 0 if _NUM_KEYS[key] == "pos" else x >= 0)
            if not ok:
                raise _option_error(spec, key, f"got {value!r}")
            out[key] = x
        elif key == "objective":
            if value not in OBJECTIVES:
                raise _option_error(spec, key, f"got {value!r}")
            out[key] = value
        else:  # solver
            if not isinstance(value, str) or not value:
                raise _option_error(spec, key, f"got {value!r}")
            out[key] = value.upper()
    return out
