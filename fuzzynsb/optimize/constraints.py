r"""Design constraints of the optimiser: resolved from the options, checked exactly.

:func:`resolve_constraints` fills in the defaults from the input design;
:func:`check_constraints` decides every constraint in exact rational arithmetic on a design,
independently of the linear rows the optimiser solves (:mod:`fuzzynsb.optimize.model`). The
constraints and their proofs are in ``docs/optimize.rst``.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, fields
from fractions import Fraction
from typing import Any

from fuzzynsb.errors import OptimizationError, RuleFileError
from fuzzynsb.fuzzy.constants import derive_constants
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.optimize.options import CONSTRAINT_NAMES, OptimizeOptions

__all__ = [
    "ConstraintCheck",
    "Constraints",
    "check_constraints",
    "check_optimisable",
    "conflict_text",
    "resolve_constraints",
]


def check_optimisable(design: Design) -> None:
    """Refuse a design without an exact description of ``F`` (:class:`RuleFileError`)."""
    spec = design.spec
    if design.pieces is None:
        raise RuleFileError(
            f"cannot optimise: {design.pieces_reason}; the certified radius needs an exact "
            "description of F",
            file=spec.source,
            key="defuzzify" if spec.defuzzify != "center-average" else "input.terms",
            expected="defuzzify: center-average with piecewise-linear (trimf/trapmf) input sets",
        )


@dataclass(frozen=True)
class Constraints:
    """Resolved design constraints (floats for the LP, exact rationals for the checks).

    Attributes
    ----------
    max_force, min_repulsion, min_slope, sign_margin:
        As in :class:`OptimizeOptions`, with the defaults filled in (``min_slope`` may be
        ``None``: not imposed).
    exact:
        The same values as :class:`~fractions.Fraction` (keys as the attributes).
    defaults:
        Names of the values that were derived from the input design.
    """

    max_force: float
    min_repulsion: float
    min_slope: float | None
    sign_margin: float
    exact: dict[str, Fraction]
    defaults: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping: the float values and the defaulted names (not :attr:`exact`)."""
        out = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "exact"}
        return out | {"defaults": list(self.defaults)}


def _q(x: float) -> Fraction:
    return Fraction(repr(float(x)))


def resolve_constraints(design: Design, options: OptimizeOptions) -> Constraints:
    """Fill in the defaults of the constraint options from the input ``design``."""
    check_optimisable(design)
    c = derive_constants(design)
    ex = c.exact
    if ex is None:  # pragma: no cover - pieces exist, so constants are exact
        raise OptimizationError("constants of the input are not exact")
    defaults: list[str] = []
    exact: dict[str, Fraction] = {}
    if options.max_force is None:
        exact["max_force"] = max(abs(ex.A_min), abs(ex.A_max))
        defaults.append("max_force")
    else:
        exact["max_force"] = _q(options.max_force)
    if options.min_repulsion is None:
        exact["min_repulsion"] = max(-design.force_exact(-design.distance_exact / 2), Fraction(0))
        defaults.append("min_repulsion")
    else:
        exact["min_repulsion"] = _q(options.min_repulsion)
    if options.sign_margin is None:
        exact["sign_margin"] = exact["max_force"] / 1000
        defaults.append("sign_margin")
    else:
        exact["sign_margin"] = _q(options.sign_margin)
    if options.min_slope is not None:
        exact["min_slope"] = _q(options.min_slope)
    for key in ("max_force", "sign_margin"):
        if exact[key] <= 0:
            raise OptimizationError(f"{key} must be positive, got {float(exact[key]):g}")
    return Constraints(
        max_force=float(exact["max_force"]),
        min_repulsion=float(exact["min_repulsion"]),
        min_slope=None if "min_slope" not in exact else float(exact["min_slope"]),
        sign_margin=float(exact["sign_margin"]),
        exact=exact,
        defaults=tuple(defaults),
    )


@dataclass(frozen=True)
class ConstraintCheck:
    """One constraint evaluated exactly on a design.

    Attributes
    ----------
    name:
        Key of :data:`CONSTRAINT_NAMES`.
    holds:
        Whether it holds (exact rational arithmetic).
    detail:
        The numbers compared.
    """

    name: str
    holds: bool
    detail: str


def check_constraints(design: Design, cons: Constraints) -> tuple[ConstraintCheck, ...]:
    """Check every design constraint exactly on ``design`` (independent of the LP rows).

    Uses :func:`fuzzynsb.fuzzy.constants.derive_constants` (exact), the exact pieces of ``F`` and
    the one-sided derivatives :math:`(ps - qr)/(r u + s)^2` of the pieces at 0.
    """
    check_optimisable(design)
    c = derive_constants(design)
    ex = c.exact
    if ex is None:  # pragma: no cover
        raise OptimizationError("constants are not exact")
    e = cons.exact
    nf = design.nf
    centers = ex.centers
    eps = e["sign_margin"]
    sign_ok = (
        c.conditions.eq4
        and all(x <= -eps for x in centers[:nf])
        and centers[nf] == 0
        and all(x >= eps for x in centers[nf + 1 :])
    )
    out = [
        ConstraintCheck(
            "sign",
            sign_ok,
            f"eq. (4) {'holds' if c.conditions.eq4 else 'fails'}; centres "
            f"a_1..a_Nf <= -{float(eps):g}, a_Nf+1 = 0, others >= {float(eps):g}",
        ),
        ConstraintCheck(
            "monotone",
            c.conditions.monotone and all(x <= y for x, y in itertools.pairwise(centers)),
            "F and the centres non-decreasing",
        ),
    ]
    big = max(abs(ex.A_min), abs(ex.A_max), abs(ex.a_first), abs(ex.a_last))
    out.append(
        ConstraintCheck(
            "max_force",
            big <= e["max_force"],
            f"max(|A_min|, A_max, |a_1|, |a_last|) = {float(big):.6g} <= {float(e['max_force']):g}",
        )
    )
    f_half = design.force_exact(-design.distance_exact / 2)
    out.append(
        ConstraintCheck(
            "min_repulsion",
            f_half <= -e["min_repulsion"],
            f"F(-d/2) = {float(f_half):.6g} <= -{float(e['min_repulsion']):g}",
        )
    )
    if "min_slope" in e:
        pieces = design.pieces or ()
        zero = Fraction(0)
        left = next(pc for pc in pieces if pc.lo < 0 <= pc.hi)
        right = next(pc for pc in pieces if pc.lo <= 0 < pc.hi)
        slopes = [(pc.p * pc.s - pc.q * pc.r) / (pc.r * zero + pc.s) ** 2 for pc in (left, right)]
        out.append(
            ConstraintCheck(
                "min_slope",
                min(slopes) >= e["min_slope"],
                f"F'(0-) = {float(slopes[0]):.6g}, F'(0+) = {float(slopes[1]):.6g} >= "
                f"{float(e['min_slope']):g}",
            )
        )
    return tuple(out)


def conflict_text(groups: Sequence[str], cons: Constraints, design: Design) -> str:
    """The constraint groups ``groups`` in words, with the limits that were imposed."""
    parts = []
    for g in groups:
        text = CONSTRAINT_NAMES[g]
        if g == "max_force":
            text += f" (max_force = {cons.max_force:g})"
        elif g == "min_repulsion":
            text += f" (F({-design.distance / 2:g}) <= {-cons.min_repulsion:g})"
        elif g == "min_slope" and cons.min_slope is not None:
            text += f" (min_slope = {cons.min_slope:g})"
        elif g == "sign":
            text += f" (sign_margin = {cons.sign_margin:g})"
        parts.append(text)
    return "; ".join(parts)
