"""Symbolic (sympy) derivations for the convergence argument.

* :func:`centroid_invariance` -- eq. (10), :math:`\\sum_i \\dot p_i = 0`, by exact
  simplification with symbolic coordinates and an undefined force function ``F``;
* :func:`vdot_identity` -- eq. (14),
  :math:`\\dot V = \\nabla V\\cdot\\dot p = -\\tfrac12\\sum_i\\sum_{j\\ne i}F(s_{ij}-d)\\,s_{ij}`;
* :func:`sum_squares_identity` -- :math:`\\sum_{i<j}s_{ij}^2 = N\\sum_i\\lVert e_i\\rVert^2`;
* :func:`paper_sigma_expr` -- the paper's :math:`\\sigma` as an expression in
  :math:`A_{\\min}, d, N, \\alpha`, and :func:`paper_sigma_exact` its exact value.

Each identity result carries the LaTeX of what was proved (for the docs). The sympy re-check
of a radius certificate is :func:`fuzzynsb.bounds.recheck.recheck_certificate`; the V-based
bound is :func:`fuzzynsb.bounds.vbound.vdot_sum_sq_bound`.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal

import sympy as sp  # type: ignore[import-untyped]

__all__ = [
    "PAPER_SIGMA_LATEX",
    "IdentityCheck",
    "centroid_invariance",
    "paper_sigma_exact",
    "paper_sigma_expr",
    "sum_squares_identity",
    "vdot_identity",
]


@dataclass(frozen=True)
class IdentityCheck:
    """Result of an exact symbolic identity check.

    Attributes
    ----------
    name:
        Which identity.
    robots, dim:
        The sizes it was checked for (symbolic coordinates).
    status:
        ``"holds"`` if the difference of both sides simplified to exactly 0, else ``"fails"``.
    residual:
        ``str`` of the simplified difference (``"0"`` when it holds).
    latex:
        LaTeX of the identity.
    """

    name: str
    robots: int
    dim: int
    status: Literal["holds", "fails"]
    residual: str
    latex: str


def _coords(robots: int, dim: int) -> list[list[sp.Symbol]]:
    return [[sp.Symbol(f"x_{i}_{k}", real=True) for k in range(dim)] for i in range(robots)]


def _sq_dist(p: list[list[sp.Symbol]], i: int, j: int) -> sp.Expr:
    return sp.expand(sum(((p[j][k] - p[i][k]) ** 2 for k in range(len(p[i]))), sp.Integer(0)))


def _force_and_distance() -> tuple[Any, sp.Symbol]:
    """The undefined force function ``F`` and the positive symbol ``d``."""
    return sp.Function("F"), sp.Symbol("d", positive=True)


def _sum_sq_about_centroid(p: list[list[sp.Symbol]]) -> sp.Expr:
    """:math:`\\sum_i\\lVert p_i - p_c\\rVert^2`, :math:`p_c` the centroid of the rows of ``p``."""
    robots, dim = len(p), len(p[0])
    n = sp.Integer(robots)
    centroid = [sum((p[i][k] for i in range(robots)), sp.Integer(0)) / n for k in range(dim)]
    return sum(
        ((p[i][k] - centroid[k]) ** 2 for i in range(robots) for k in range(dim)), sp.Integer(0)
    )


def _velocities(
    F: Any, d: sp.Symbol, p: list[list[sp.Symbol]], dist: Callable[[int, int], sp.Expr]
) -> list[list[sp.Expr]]:
    """The right side of eq. (8), robot by robot, component by component.

    Robot :math:`i` gets :math:`\\sum_{j\\ne i} F(s_{ij}-d)\\,(p_j-p_i)/s_{ij}`, with
    ``dist(i, j)`` the expression used for :math:`s_{ij}`.
    """
    robots, dim = len(p), len(p[0])
    return [
        [
            sum(
                (
                    F(dist(i, j) - d) * (p[j][k] - p[i][k]) / dist(i, j)
                    for j in range(robots)
                    if j != i
                ),
                sp.Integer(0),
            )
            for k in range(dim)
        ]
        for i in range(robots)
    ]


def centroid_invariance(robots: int, dim: int = 2) -> IdentityCheck:
    """Check eq. (10): :math:`\\sum_i \\dot p_i = 0` for eq. (8) with an undefined ``F``.

    .. math::

        \\sum_{i=1}^N \\sum_{j\\ne i} F(s_{ij}-d)\\,\\frac{p_j-p_i}{s_{ij}} = 0

    Examples
    --------
    >>> centroid_invariance(3).status
    'holds'
    """
    F, d = _force_and_distance()
    p = _coords(robots, dim)
    vel = _velocities(F, d, p, lambda i, j: sp.sqrt(_sq_dist(p, min(i, j), max(i, j))))
    total = [sum((v[k] for v in vel), sp.Integer(0)) for k in range(dim)]
    residual = [sp.simplify(sp.expand(t)) for t in total]
    ok = all(r == 0 for r in residual)
    tex = (
        r"\sum_{i=1}^{N}\dot p_i = \sum_{i=1}^{N}\sum_{j\ne i} F(s_{ij}-d)\,"
        r"\frac{p_j-p_i}{s_{ij}} = 0"
    )
    return IdentityCheck(
        "centroid", robots, dim, "holds" if ok else "fails", str(residual if not ok else 0), tex
    )


def vdot_identity(robots: int, dim: int = 2) -> IdentityCheck:
    """Check eq. (14): :math:`\\dot V = -\\tfrac12\\sum_{i}\\sum_{j\\ne i}F(s_{ij}-d)s_{ij}`.

    :math:`V = \\tfrac12\\sum_i\\lVert p_i - p_c\\rVert^2` is differentiated symbolically (the
    centroid is *not* assumed fixed), dotted with the right side of eq. (8) written with
    positive symbols :math:`S_{ij}` for the distances; the coefficient of each
    :math:`F(S_{ij}-d)` in the difference, times :math:`S_{ij}`, must vanish after
    :math:`S_{ij}^2 \\to \\sum_k (x_{jk}-x_{ik})^2`.

    Examples
    --------
    >>> vdot_identity(3).status
    'holds'
    """
    F, d = _force_and_distance()
    p = _coords(robots, dim)
    V = sp.Rational(1, 2) * _sum_sq_about_centroid(p)
    S = {
        (i, j): sp.Symbol(f"S_{i}_{j}", positive=True)
        for i, j in itertools.combinations(range(robots), 2)
    }

    def dist(i: int, j: int) -> sp.Symbol:
        return S[(min(i, j), max(i, j))]

    vel = _velocities(F, d, p, dist)
    vdot = sum(
        (sp.diff(V, p[i][k]) * vel[i][k] for i in range(robots) for k in range(dim)),
        sp.Integer(0),
    )
    rhs = -sp.Rational(1, 2) * sum(
        (F(dist(i, j) - d) * dist(i, j) for i in range(robots) for j in range(robots) if i != j),
        sp.Integer(0),
    )
    diff = sp.expand(vdot - rhs)
    residuals = []
    for (i, j), sym in S.items():
        coeff = diff.coeff(F(sym - d))
        poly = sp.expand(coeff * sym)
        poly = sp.expand(poly.subs(sym**2, _sq_dist(p, i, j)))
        residuals.append(sp.simplify(poly))
        diff = sp.expand(diff - coeff * F(sym - d))
    residuals.append(sp.simplify(diff))  # nothing may be left over
    ok = all(r == 0 for r in residuals)
    tex = (
        r"\dot V = \sum_{i=1}^{N} e_i^{\mathsf T}\dot p_i"
        r" = -\frac12\sum_{i=1}^{N}\sum_{j\ne i} F(s_{ij}-d)\,s_{ij}"
    )
    return IdentityCheck(
        "vdot", robots, dim, "holds" if ok else "fails", "0" if ok else str(residuals), tex
    )


def sum_squares_identity(robots: int, dim: int = 2) -> IdentityCheck:
    """Check :math:`\\sum_{i<j} s_{ij}^2 = N \\sum_i \\lVert e_i\\rVert^2` exactly.

    Examples
    --------
    >>> sum_squares_identity(4).status
    'holds'
    """
    p = _coords(robots, dim)
    lhs = sum(
        (_sq_dist(p, i, j) for i, j in itertools.combinations(range(robots), 2)), sp.Integer(0)
    )
    rhs = sp.Integer(robots) * _sum_sq_about_centroid(p)
    res = sp.expand(lhs - rhs)
    tex = r"\sum_{i<j} s_{ij}^2 = N \sum_{i=1}^{N} \lVert e_i \rVert^2"
    return IdentityCheck(
        "sum_squares", robots, dim, "holds" if res == 0 else "fails", str(res), tex
    )


# --------------------------------------------------------------------------- the paper's sigma

#: The paper's radius in LaTeX (sympy reorders the surd, so the printed form is kept by hand).
PAPER_SIGMA_LATEX = (
    r"\sigma = \sqrt{\frac{\beta d}{2 N \alpha}} = d\sqrt{\frac{|A_{\min}|}{2 N \alpha}}"
)


def paper_sigma_expr() -> tuple[sp.Expr, dict[str, sp.Symbol]]:
    """The paper's :math:`\\sigma = \\sqrt{\\beta d/(2N\\alpha)}`, :math:`\\beta = |A_{\\min}| d`.

    Returns
    -------
    (expr, symbols)
        ``symbols`` maps ``"A_min"``, ``"d"``, ``"N"``, ``"alpha"`` to the sympy symbols.

    Examples
    --------
    >>> expr, sym = paper_sigma_expr()
    >>> expr.subs({sym["A_min"]: -1, sym["d"]: 10, sym["N"]: 30, sym["alpha"]: sp.Rational(1, 50)})
    5*sqrt(30)/3
    >>> PAPER_SIGMA_LATEX.startswith(r"\\sigma = \\sqrt{\\frac{\\beta d}{2 N \\alpha}}")
    True
    """
    a_min = sp.Symbol("A_min", real=True)
    d = sp.Symbol("d", positive=True)
    n = sp.Symbol("N", positive=True, integer=True)
    alpha = sp.Symbol("alpha", positive=True)
    # sqrt(beta d / (2 N alpha)) with beta = |A_min| d, written as the paper prints it
    sigma = sp.Mul(d, sp.sqrt(sp.Abs(a_min) / (2 * n * alpha)), evaluate=False)
    return sigma, {"A_min": a_min, "d": d, "N": n, "alpha": alpha}


def paper_sigma_exact(
    a_min: Fraction, distance: Fraction, robots: int, alpha: Fraction
) -> tuple[sp.Expr, str]:
    """Exact :math:`\\sigma` (a sympy surd) and its LaTeX for given rational constants.

    Examples
    --------
    >>> val, tex = paper_sigma_exact(Fraction(-1), Fraction(10), 30, Fraction(1, 50))
    >>> val, tex
    (5*sqrt(30)/3, '\\\\frac{5 \\\\sqrt{30}}{3}')
    """
    expr, sym = paper_sigma_expr()
    val = sp.nsimplify(
        expr.subs(
            {
                sym["A_min"]: sp.Rational(a_min.numerator, a_min.denominator),
                sym["d"]: sp.Rational(distance.numerator, distance.denominator),
                sym["N"]: sp.Integer(robots),
                sym["alpha"]: sp.Rational(alpha.numerator, alpha.denominator),
            }
        )
    )
    val = sp.radsimp(sp.sqrt(sp.nsimplify(val**2)))
    return val, sp.latex(val)
