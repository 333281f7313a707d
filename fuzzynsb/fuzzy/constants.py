r"""The paper's design constants (eqs. 5-7) and the shape conditions of eq. (4).

With peaks :math:`u_1 < \dots < u_{2N_f+1}` (:math:`u_{N_f+1} = 0`) and centres :math:`a_k`,
the segment slopes are

.. math::

    m_k = \frac{a_{k+1} - a_k}{u_{k+1} - u_k}, \qquad k = 1, \dots, 2N_f,

and, with the index ranges corrected (``docs/theory.rst``),
:math:`G_{r\min}, G_{r\max}` are the min/max of :math:`m_k` over the repulsion segments
:math:`k = 1..N_f` and :math:`G_{a\min}, G_{a\max}` over the attraction segments
:math:`k = N_f+1..2N_f`. :math:`A_{\min}, A_{\max}` are the true minimum and maximum of
:math:`F` (which equal :math:`a_1, a_{2N_f+1}` for a monotone partition design; both are
reported). The paper's :math:`\alpha = \min(G_{a\min}, |A_{\min}|)` and
:math:`\beta = |A_{\min}|\, d`.

When the design has an exact description (:attr:`fuzzynsb.fuzzy.design.Design.pieces`), every
constant
and every condition is computed in exact rational arithmetic; otherwise numerically on a dense
grid, and :attr:`DesignConstants.exact` is ``None``.

Examples
--------
>>> from fuzzynsb.fuzzy.design import build_design
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> c = derive_constants(build_design(partition_spec(
...     [-10, -6, -3, 0, 10, 25, 50], [-1, -0.6, -0.3, 0, 0.2, 0.5, 1], distance=10)))
>>> str(c.exact.G_amin), str(c.exact.alpha), str(c.exact.beta), c.conditions.eq4
('1/50', '1/50', '10', True)
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, fields
from fractions import Fraction
from typing import Any, Generic, Literal, TypeVar

import numpy as np

from fuzzynsb.fuzzy.design import Design, membership, membership_exact

__all__ = [
    "Conditions",
    "DesignConstants",
    "ExactConstants",
    "derive_constants",
    "fraction_str",
    "paper_alpha",
    "paper_beta",
]


def fraction_str(x: Fraction) -> str:
    """``"1/50"``-style exact string (integers without a denominator)."""
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


@dataclass(frozen=True)
class Conditions:
    """Shape conditions of the force (eq. 4 and friends).

    Attributes
    ----------
    zero_at_zero:
        :math:`F(0) = 0`.
    attraction_positive:
        :math:`F(u) > 0` on :math:`(0, \\beta_b]`.
    repulsion_negative:
        :math:`F(u) < 0` on :math:`(-d, 0)`.
    monotone:
        :math:`F` is non-decreasing on the input universe.
    partition_of_unity:
        The input memberships sum to one everywhere on the universe.
    covered:
        Some rule fires everywhere on the universe (checked at load time, so always true for a
        loaded design).
    """

    zero_at_zero: bool
    attraction_positive: bool
    repulsion_negative: bool
    monotone: bool
    partition_of_unity: bool
    covered: bool

    @property
    def eq4(self) -> bool:
        """The paper's eq. (4): zero at zero, attraction positive, repulsion negative."""
        return self.zero_at_zero and self.attraction_positive and self.repulsion_negative

    def failed(self) -> tuple[str, ...]:
        """Names of the conditions that do not hold."""
        return tuple(k for k, v in asdict(self).items() if not v)


#: The number type of a set of constants: exact rationals or floats.
Number = TypeVar("Number", Fraction, float)


@dataclass(frozen=True)
class _Constants(Generic[Number]):
    """The design's sets and the constants of eqs. (5)-(7), all in one number type.

    :class:`ExactConstants` holds them as rationals, :class:`DesignConstants` as floats.
    """

    distance: Number
    peaks: tuple[Number, ...]
    centers: tuple[Number, ...]
    slopes: tuple[Number, ...]
    A_min: Number
    A_max: Number
    a_first: Number
    a_last: Number
    G_amin: Number
    G_amax: Number
    G_rmin: Number
    G_rmax: Number
    alpha: Number
    beta: Number


@dataclass(frozen=True)
class ExactConstants(_Constants[Fraction]):
    """The constants as exact rationals (see :class:`DesignConstants`)."""

    def to_dict(self) -> dict[str, Any]:
        """Exact strings such as ``"1/50"``; lists for the tuples."""
        out: dict[str, Any] = {}
        for k, v in asdict(self).items():
            out[k] = [fraction_str(x) for x in v] if isinstance(v, tuple) else fraction_str(v)
        return out


@dataclass(frozen=True)
class DesignConstants(_Constants[float]):
    """Derived constants of a design, with the method used to get them.

    ``status`` is ``"exact"`` when computed in rational arithmetic from the file's numbers,
    ``"numeric"`` otherwise (then :attr:`exact` is ``None`` and later stages do not certify).
    """

    status: Literal["exact", "numeric"]
    nf: int
    defuzzify: str
    conditions: Conditions
    exact: ExactConstants | None
    warnings: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (the keys of ``fuzzynsb design --json``).

        ``status``, ``nf``, ``distance``, ``defuzzify``, the other numeric fields in order
        (tuples as lists), then ``exact``, ``conditions``, ``eq4`` and ``warnings``.
        """
        out: dict[str, Any] = {
            "status": self.status,
            "nf": self.nf,
            "distance": self.distance,
            "defuzzify": self.defuzzify,
        }
        for f in fields(_Constants):  # "distance" is written again in its place above
            v = getattr(self, f.name)
            out[f.name] = list(v) if isinstance(v, tuple) else v
        out["exact"] = False if self.exact is None else self.exact.to_dict()
        out["conditions"] = asdict(self.conditions)
        out["eq4"] = self.conditions.eq4
        out["warnings"] = list(self.warnings)
        return out


#: The scalar constants of eqs. (5)-(7), in field order (floats in :class:`DesignConstants`).
_SCALARS = (
    "A_min",
    "A_max",
    "a_first",
    "a_last",
    "G_amin",
    "G_amax",
    "G_rmin",
    "G_rmax",
    "alpha",
    "beta",
)


def _paper_constants(
    peaks: tuple[Fraction, ...],
    centers: tuple[Fraction, ...],
    nf: int,
    a_min: Fraction,
    a_max: Fraction,
    distance: Fraction,
) -> dict[str, Any]:
    """``slopes`` and the :data:`_SCALARS`, exact, from the sets and the extremes of ``F``."""
    slopes = tuple((centers[k + 1] - centers[k]) / (peaks[k + 1] - peaks[k]) for k in range(2 * nf))
    rep, att = slopes[:nf], slopes[nf:]
    return {
        "slopes": slopes,
        "A_min": a_min,
        "A_max": a_max,
        "a_first": centers[0],
        "a_last": centers[-1],
        "G_amin": min(att),
        "G_amax": max(att),
        "G_rmin": min(rep),
        "G_rmax": max(rep),
        "alpha": paper_alpha(min(att), a_min),
        "beta": paper_beta(a_min, distance),
    }


def paper_alpha(g_amin: Fraction, a_min: Fraction) -> Fraction:
    r"""The paper's :math:`\alpha = \min(G_{a\min}, |A_{\min}|)` (eq. 7): its one definition.

    >>> paper_alpha(Fraction(1, 50), Fraction(-1))
    Fraction(1, 50)
    """
    return min(g_amin, abs(a_min))


def paper_beta(a_min: Fraction, distance: Fraction) -> Fraction:
    r"""The paper's :math:`\beta = |A_{\min}|\, d` (eq. 7): its one definition.

    >>> paper_beta(Fraction(-1), Fraction(10))
    Fraction(10, 1)
    """
    return abs(a_min) * distance


def _exact(design: Design) -> tuple[ExactConstants, Conditions]:
    pieces = design.pieces
    if pieces is None:  # pragma: no cover - guarded by the caller
        raise ValueError("design has no exact pieces")
    spec = design.spec
    d = spec.distance_exact
    lo, hi = pieces[0].lo, pieces[-1].hi
    knots = sorted({pc.lo for pc in pieces} | {hi} | {Fraction(0), -d})
    mids = [(x0 + x1) / 2 for x0, x1 in itertools.pairwise(knots)]
    pts = sorted(set(knots) | set(mids))
    val = {x: design.force_exact(x) for x in pts}
    # Each piece is linear-fractional with a positive denominator: monotone (or constant) on
    # it, so extrema sit at knots and sign conditions follow from knots and midpoints.
    a_min = min(val[x] for x in knots)
    a_max = max(val[x] for x in knots)
    zero = val[Fraction(0)] == 0
    # F is continuous, so F(0) < 0 would make F negative just right of 0
    attraction = val[Fraction(0)] >= 0 and all(val[x] > 0 for x in pts if 0 < x <= hi)
    repulsion = (
        all(val[x] < 0 for x in pts if -d < x < 0) and val[-d] <= 0 and val[Fraction(0)] <= 0
    )
    monotone = all(val[x0] <= val[x1] for x0, x1 in itertools.pairwise(knots))
    pou = all(pc.r == 0 and pc.s == 1 for pc in pieces)
    # pieces are normalised per interval; check the membership sum directly at the knots too
    if pou:
        pou = all(
            sum((membership_exact(t, x) for t in spec.input.terms), Fraction(0)) == 1 for x in pts
        )
    peaks, centers = spec.peaks_exact, spec.centers_exact
    exact = ExactConstants(
        distance=d,
        peaks=peaks,
        centers=centers,
        **_paper_constants(peaks, centers, spec.nf, a_min, a_max, d),
    )
    del lo
    return exact, Conditions(zero, attraction, repulsion, monotone, pou, True)


def _numeric(design: Design) -> tuple[dict[str, float], Conditions]:
    spec = design.spec
    d = spec.distance
    lo, hi = design.universe
    extra = [0.0, -d, *design.peaks, lo, hi]
    grid = np.unique(np.concatenate([np.linspace(lo, hi, 20001), np.array(extra)]))
    f = design.force(grid)
    scale = max(float(np.max(np.abs(f))), 1e-300)
    tol = 1e-9 * scale
    f0 = float(design.force(0.0))
    a_min, a_max = float(np.min(f)), float(np.max(f))
    zero = abs(f0) <= tol
    pos = grid[(grid > 0)]
    attraction = bool(np.all(design.force(pos) > tol)) if pos.size else False
    neg = grid[(grid > -d) & (grid < 0)]
    repulsion = bool(np.all(design.force(neg) < -tol)) if neg.size else False
    monotone = bool(np.all(np.diff(f) >= -tol))
    total = np.zeros_like(grid)
    for t in spec.input.terms:
        total += membership(t, grid)
    pou = bool(np.all(np.abs(total - 1.0) <= 1e-12))
    return {"A_min": a_min, "A_max": a_max}, Conditions(
        zero, attraction, repulsion, monotone, pou, bool(np.all(total > 0))
    )


def derive_constants(design: Design) -> DesignConstants:
    """Compute the constants of eqs. (5)-(7) and the conditions of eq. (4) for ``design``.

    Exact rational arithmetic is used when ``design.pieces`` exists (piecewise-linear input
    sets, centre-average defuzzification, continuous ``F``); otherwise a dense grid of 20,001
    points plus the peaks, ``0`` and ``-d`` (``status == "numeric"``).
    """
    spec = design.spec
    warnings = list(spec.warnings)
    if design.pieces is not None:
        ex, cond = _exact(design)
        values = asdict(ex)
        status: Literal["exact", "numeric"] = "exact"
        exact: ExactConstants | None = ex
    else:
        warnings.append(f"constants computed numerically: {design.pieces_reason}")
        nums, cond = _numeric(design)
        values = _paper_constants(
            spec.peaks_exact,
            spec.centers_exact,
            spec.nf,
            # floats are exact rationals: each constant is rounded once, as float arithmetic does
            Fraction(nums["A_min"]),
            Fraction(nums["A_max"]),
            Fraction(spec.distance),
        )
        status = "numeric"
        exact = None
    floats = {k: float(values[k]) for k in _SCALARS}
    slopes = tuple(float(x) for x in values["slopes"])
    if not cond.monotone:
        warnings.append("F is not monotone (non-decreasing) on the input universe")
    if floats["G_amin"] <= 0:
        warnings.append("G_amin <= 0: some attraction segment does not rise")
    if floats["A_min"] != floats["a_first"] or floats["A_max"] != floats["a_last"]:
        warnings.append(
            "A_min/A_max differ from a_1/a_{2Nf+1} (the paper's eq. 5 assumes equality)"
        )
    return DesignConstants(
        status=status,
        nf=spec.nf,
        distance=spec.distance,
        defuzzify=spec.defuzzify,
        peaks=design.peaks,
        centers=design.centers,
        slopes=slopes,
        conditions=cond,
        exact=exact,
        warnings=tuple(warnings),
        **floats,
    )
