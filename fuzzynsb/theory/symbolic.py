"""Symbolic (sympy) derivations and exact re-checks for the convergence argument.

* :func:`centroid_invariance` -- eq. (10), :math:`\\sum_i \\dot p_i = 0`, by exact
  simplification with symbolic coordinates and an undefined force function ``F``;
* :func:`vdot_identity` -- eq. (14),
  :math:`\\dot V = \\nabla V\\cdot\\dot p = -\\tfrac12\\sum_i\\sum_{j\\ne i}F(s_{ij}-d)\\,s_{ij}`;
* :func:`sum_squares_identity` -- :math:`\\sum_{i<j}s_{ij}^2 = N\\sum_i\\lVert e_i\\rVert^2`;
* :func:`paper_sigma_expr` -- the paper's :math:`\\sigma` as an expression in
  :math:`A_{\\min}, d, N, \\alpha`, and :func:`paper_sigma_exact` its exact value;
* :func:`recheck_certificate` -- every inequality a
  :class:`fuzzynsb.bounds.farthest.RadiusCertificate`
  relies on, re-checked with sympy ``Rational`` arithmetic and exact real-root counting, on a
  path independent of :mod:`fuzzynsb.bounds.farthest` and :mod:`fuzzynsb.bounds.polynomial`;
* :func:`vdot_sum_sq_bound` -- a sound V-based statement (``V̇ < 0`` whenever
  :math:`\\sum\\lVert e_i\\rVert^2 > Q_V/2`), computed exactly for piecewise-linear ``F``.

Each identity result carries the LaTeX of what was proved (for the docs).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Protocol

import sympy as sp  # type: ignore[import-untyped]

__all__ = [
    "PAPER_SIGMA_LATEX",
    "CertificateRecheck",
    "IdentityCheck",
    "VdotBound",
    "centroid_invariance",
    "force_pieces_in_s",
    "paper_sigma_exact",
    "paper_sigma_expr",
    "recheck_certificate",
    "sum_squares_identity",
    "vdot_identity",
    "vdot_sum_sq_bound",
]


class _PieceLike(Protocol):
    @property
    def lo(self) -> Fraction: ...  # pragma: no cover
    @property
    def hi(self) -> Fraction: ...  # pragma: no cover
    @property
    def p(self) -> Fraction: ...  # pragma: no cover
    @property
    def q(self) -> Fraction: ...  # pragma: no cover
    @property
    def r(self) -> Fraction: ...  # pragma: no cover
    @property
    def s(self) -> Fraction: ...  # pragma: no cover


class _ExactDesign(Protocol):
    @property
    def pieces(self) -> Sequence[_PieceLike] | None: ...  # pragma: no cover
    @property
    def distance_exact(self) -> Fraction: ...  # pragma: no cover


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
    status: str
    residual: str
    latex: str


def _coords(robots: int, dim: int) -> list[list[sp.Symbol]]:
    return [[sp.Symbol(f"x_{i}_{k}", real=True) for k in range(dim)] for i in range(robots)]


def _sq_dist(p: list[list[sp.Symbol]], i: int, j: int) -> sp.Expr:
    return sp.expand(sum(((p[j][k] - p[i][k]) ** 2 for k in range(len(p[i]))), sp.Integer(0)))


def centroid_invariance(robots: int, dim: int = 2) -> IdentityCheck:
    """Check eq. (10): :math:`\\sum_i \\dot p_i = 0` for eq. (8) with an undefined ``F``.

    .. math::

        \\sum_{i=1}^N \\sum_{j\\ne i} F(s_{ij}-d)\\,\\frac{p_j-p_i}{s_{ij}} = 0

    Examples
    --------
    >>> centroid_invariance(3).status
    'holds'
    """
    F = sp.Function("F")
    d = sp.Symbol("d", positive=True)
    p = _coords(robots, dim)
    total = [sp.Integer(0)] * dim
    for i in range(robots):
        for j in range(robots):
            if i == j:
                continue
            s = sp.sqrt(_sq_dist(p, min(i, j), max(i, j)))
            for k in range(dim):
                total[k] = total[k] + F(s - d) * (p[j][k] - p[i][k]) / s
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
    F = sp.Function("F")
    d = sp.Symbol("d", positive=True)
    p = _coords(robots, dim)
    n = sp.Integer(robots)
    centroid = [sum((p[i][k] for i in range(robots)), sp.Integer(0)) / n for k in range(dim)]
    V = sp.Rational(1, 2) * sum(
        ((p[i][k] - centroid[k]) ** 2 for i in range(robots) for k in range(dim)), sp.Integer(0)
    )
    S = {
        (i, j): sp.Symbol(f"S_{i}_{j}", positive=True)
        for i, j in itertools.combinations(range(robots), 2)
    }

    def dist(i: int, j: int) -> sp.Symbol:
        return S[(min(i, j), max(i, j))]

    vdot = sp.Integer(0)
    for i in range(robots):
        for k in range(dim):
            vel = sum(
                (
                    F(dist(i, j) - d) * (p[j][k] - p[i][k]) / dist(i, j)
                    for j in range(robots)
                    if j != i
                ),
                sp.Integer(0),
            )
            vdot += sp.diff(V, p[i][k]) * vel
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
    n = sp.Integer(robots)
    centroid = [sum((p[i][k] for i in range(robots)), sp.Integer(0)) / n for k in range(dim)]
    lhs = sum(
        (_sq_dist(p, i, j) for i, j in itertools.combinations(range(robots), 2)), sp.Integer(0)
    )
    rhs = n * sum(
        ((p[i][k] - centroid[k]) ** 2 for i in range(robots) for k in range(dim)), sp.Integer(0)
    )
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


# --------------------------------------------------------------------------- exact pieces in s


@dataclass(frozen=True)
class _SPiece:
    """On :math:`s \\in [a, b]` (``b`` None: unbounded): :math:`F(s-d) = num(s)/den(s)`."""

    a: sp.Rational
    b: sp.Rational | None
    num: sp.Expr
    den: sp.Expr


_S = sp.Symbol("s", real=True)


def _rat(x: Fraction) -> sp.Rational:
    return sp.Rational(x.numerator, x.denominator)


def force_pieces_in_s(design: _ExactDesign) -> list[_SPiece]:
    """:math:`F(s-d)` for :math:`s \\ge 0` as sympy rational functions, piece by piece.

    Outside the pieces' range :math:`F` is constant (saturation), including the unbounded
    last piece. Independent of :mod:`fuzzynsb.bounds.farthest`'s own segment code.

    Raises
    ------
    ValueError
        If the design has no pieces, or they are empty, not contiguous, or have a
        non-positive denominator at an end, or :math:`d \\le 0`.
    """
    pieces = design.pieces
    if pieces is None:
        raise ValueError("design has no exact description (pieces is None)")
    if len(pieces) == 0:
        raise ValueError("design has no pieces")
    for k, pc in enumerate(pieces):
        if not pc.lo < pc.hi:
            raise ValueError(f"piece {k} is empty or reversed")
        if k and pieces[k - 1].hi != pc.lo:
            raise ValueError(f"pieces {k - 1} and {k} are not contiguous")
        if pc.r * pc.lo + pc.s <= 0 or pc.r * pc.hi + pc.s <= 0:
            raise ValueError(f"piece {k} has a non-positive denominator")
    d = _rat(design.distance_exact)
    if d <= 0:
        raise ValueError("the distance d is not positive")
    out: list[_SPiece] = []
    u = _S - d
    first, last = pieces[0], pieces[-1]

    def val(pc: _PieceLike, x: Fraction) -> sp.Rational:
        return sp.Rational(_rat(pc.p) * _rat(x) + _rat(pc.q)) / (_rat(pc.r) * _rat(x) + _rat(pc.s))

    lo_s = _rat(first.lo) + d
    if lo_s > 0:
        out.append(_SPiece(sp.Integer(0), lo_s, val(first, first.lo), sp.Integer(1)))
    for pc in pieces:
        a = max(_rat(pc.lo) + d, sp.Integer(0))
        b = _rat(pc.hi) + d
        if b <= a:
            continue
        num = sp.expand(_rat(pc.p) * u + _rat(pc.q))
        den = sp.expand(_rat(pc.r) * u + _rat(pc.s))
        out.append(_SPiece(a, b, num, den))
    out.append(
        _SPiece(max(_rat(last.hi) + d, sp.Integer(0)), None, val(last, last.hi), sp.Integer(1))
    )
    return out


def _positive_on(expr: sp.Expr, a: sp.Rational, b: sp.Rational | None) -> bool:
    """Exact: polynomial ``expr`` in ``s`` is ``> 0`` on the closed ``[a, b]`` (``b`` None: ∞)."""
    poly = sp.Poly(sp.expand(expr), _S)
    if poly.is_zero:
        return False
    if poly.eval(a) <= 0:
        return False
    if b is not None and poly.eval(b) <= 0:
        return False
    if poly.degree() == 0:
        return bool(poly.eval(a) > 0)
    roots = poly.count_roots(a, b) if b is not None else poly.count_roots(a, None)
    if b is None and poly.LC() < 0:
        return False
    return int(roots) == 0


def _check_rational_ineq(
    pieces: list[_SPiece],
    lhs: Any,
    a: sp.Rational,
    b: sp.Rational | None,
) -> tuple[bool, str]:
    """``lhs(num/den, s) > 0`` on ``[a, b]``; ``lhs`` maps (F, s) to an expression."""
    for pc in pieces:
        lo = max(pc.a, a)
        hi: sp.Rational | None
        if b is None:
            hi = pc.b
        elif pc.b is None:
            hi = b
        else:
            hi = min(pc.b, b)
        if hi is not None and hi < lo:
            continue
        # multiply through by the (positive) denominator of F
        expr = sp.together(lhs(pc.num / pc.den, _S) * pc.den)
        numer, denom = sp.fraction(expr)
        if sp.Poly(denom, _S).degree() > 0:
            return False, f"unexpected denominator {denom}"
        sign = 1 if denom > 0 else -1
        if not _positive_on(sign * numer, lo, hi):
            return False, f"fails on [{lo}, {'inf' if hi is None else hi}]"
    return True, ""


@dataclass(frozen=True)
class CertificateRecheck:
    """Independent exact re-check of a :class:`~fuzzynsb.bounds.farthest.RadiusCertificate`.

    Attributes
    ----------
    status:
        ``"holds"`` if every inequality and the cover check out, ``"fails"`` otherwise,
        ``"not-applicable"`` for a certificate that claims nothing (``not-proved``).
    inequalities:
        Number of exact inequalities verified.
    failures:
        Human-readable description of each failed check.
    latex:
        The per-cell inequalities in LaTeX.
    """

    status: str
    inequalities: int
    failures: tuple[str, ...] = ()
    latex: tuple[str, ...] = field(default_factory=tuple)


@dataclass(frozen=True)
class _CellIneq:
    """Left side of inequality (i), (ii) or (iii) as a function of (F, s)."""

    kind: str
    alpha: Any
    kappa: Any
    r_a: Any

    def __call__(self, f: Any, s: Any) -> Any:
        al, ka, ra = self.alpha, self.kappa, self.r_a
        if self.kind == "(i)":
            return f - al - ka * s / ra
        if self.kind == "(ii)":
            return s * f - 2 * ra * al - ka * s**2 / ra
        return f - al - 2 * ka


_CERT_LATEX = (
    r"\text{(i)}\ F(s-d)-\alpha-\kappa s/R_a>0,\ 0\le s\le 2R_a",
    r"\text{(ii)}\ sF(s-d)-2R_a\alpha-\kappa s^2/R_a>0,\ 0\le s\le 2R_a\ (n\ge2)",
    r"\text{(iii)}\ F(s-d)-\alpha-2\kappa>0,\ 2R_a\le s\le 2R_b",
    r"\text{(iv)}\ \mu=(N-1)\alpha+N\kappa>0",
)


def recheck_certificate(cert: Any, design: _ExactDesign) -> CertificateRecheck:
    """Re-check every inequality of a radius certificate in sympy exact arithmetic.

    For each cell :math:`[R_a, R_b]` (``r_hi`` None: :math:`[R_a,\\infty)`) with line
    :math:`\\alpha + \\kappa t/R`:

    .. math::

        \\text{(i)}\\ F(s-d)-\\alpha-\\kappa s/R_a > 0 \\ (0\\le s\\le 2R_a),\\quad
        \\text{(ii)}\\ sF(s-d)-2R_a\\alpha-\\kappa s^2/R_a > 0 \\ (0\\le s\\le 2R_a,\\ n\\ge 2),

        \\text{(iii)}\\ F(s-d)-\\alpha-2\\kappa > 0 \\ (2R_a\\le s\\le 2R_b),\\quad
        \\text{(iv)}\\ \\mu = (N-1)\\alpha+N\\kappa > 0,

    plus :math:`\\alpha \\le 0 \\le \\kappa` (used to pass from :math:`R_a` to any
    :math:`R \\ge R_a`), the stated margin equal to :math:`\\mu`, and a contiguous cover
    starting at :math:`R^*` = ``bound_exact`` and ending with an unbounded cell.
    Positivity of a polynomial on a closed interval is decided exactly by its end values and
    sympy's real-root count (Sturm/Vincent), not by :mod:`fuzzynsb.bounds.polynomial`.

    Parameters
    ----------
    cert:
        A :class:`fuzzynsb.bounds.farthest.RadiusCertificate` (``cells`` with ``r_lo, r_hi, alpha,
        kappa, margin``; ``robots``, ``dim``, ``bound_exact``, ``bound``).
    design:
        The design it is about (``pieces``, ``distance_exact``).
    """
    if getattr(cert, "status", None) != "proved":
        return CertificateRecheck("not-applicable", 0, (), _CERT_LATEX)
    failures: list[str] = []
    count = 0
    try:
        pieces = force_pieces_in_s(design)
    except ValueError as exc:
        return CertificateRecheck("fails", 0, (str(exc),), _CERT_LATEX)
    n_rob = sp.Integer(int(cert.robots))
    dim = int(cert.dim)
    cells = list(cert.cells)
    if not cells:
        failures.append("no cells")
    else:
        if cert.bound_exact is None or Fraction(cells[0].r_lo) != Fraction(cert.bound_exact):
            failures.append("cover does not start at bound_exact")
        if (
            cert.bound is None
            or cert.bound_exact is None
            or Fraction(cert.bound) < Fraction(cert.bound_exact)
        ):
            failures.append("float bound is below the exact bound")
        for c0, c1 in itertools.pairwise(cells):
            if c0.r_hi is None or Fraction(c0.r_hi) != Fraction(c1.r_lo):
                failures.append(f"gap in the cover after [{c0.r_lo}, {c0.r_hi}]")
        if cells[-1].r_hi is not None:
            failures.append("cover is bounded: last cell must be [R_T, inf)")
    for c in cells:
        ra = _rat(Fraction(c.r_lo))
        rb = None if c.r_hi is None else _rat(Fraction(c.r_hi))
        al = _rat(Fraction(c.alpha))
        ka = _rat(Fraction(c.kappa))
        tag = f"cell [{ra}, {'inf' if rb is None else rb}]"
        if ra <= 0 or (rb is not None and rb < ra):
            failures.append(f"{tag}: bad radii")
            continue
        if not (al <= 0 <= ka):
            failures.append(f"{tag}: needs alpha <= 0 <= kappa")
        mu = (n_rob - 1) * al + n_rob * ka
        count += 1
        if not mu > 0:
            failures.append(f"{tag}: (iv) mu = {mu} <= 0")
        if _rat(Fraction(c.margin)) != mu:
            failures.append(f"{tag}: stated margin {c.margin} != (N-1)alpha + N kappa = {mu}")
        checks: list[tuple[str, Any, Any]] = [
            ("(i)", sp.Integer(0), 2 * ra),
            ("(iii)", 2 * ra, None if rb is None else 2 * rb),
        ]
        if dim >= 2:
            checks.append(("(ii)", sp.Integer(0), 2 * ra))
        for name, lo, hi in checks:
            count += 1
            ok, why = _check_rational_ineq(pieces, _CellIneq(name, al, ka, ra), lo, hi)
            if not ok:
                failures.append(f"{tag}: {name} {why}")
    return CertificateRecheck(
        "holds" if not failures else "fails", count, tuple(failures), _CERT_LATEX
    )


# --------------------------------------------------------------------------- V-based bound


@dataclass(frozen=True)
class VdotBound:
    """A sound Lyapunov statement: :math:`\\dot V < 0` if :math:`\\sum\\lVert e_i\\rVert^2 > B`.

    With :math:`h(s) = F(s-d)\\,s`, :math:`c_0 = -\\min_{s\\ge 0} h(s) \\ge 0`, any offset
    :math:`c \\ge c_0`, :math:`Q = 2\\sum\\lVert e_i\\rVert^2 \\ge s_{ij}^2` and
    :math:`k(Q) = \\inf_{0<s\\le\\sqrt Q} (h(s)+c)/s^2`, the line :math:`-c + k q` lies below
    :math:`h(\\sqrt q)` on :math:`[0, Q]`, so by :math:`\\sum_{i<j}s_{ij}^2 = N\\sum\\lVert
    e_i\\rVert^2`:

    .. math::

        -\\dot V = \\sum_{i<j} h(s_{ij}) \\ge -c\\binom N2 + k(Q)\\,\\frac{NQ}{2} > 0
        \\iff k(Q)\\,Q > c\\,(N-1).

    Beyond the saturation point :math:`s_1 = d + \\beta_b` (:math:`F = A_{\\max}`),
    :math:`k(Q)\\,Q \\ge \\min(k(s_1^2)\\,Q,\\ A_{\\max}\\sqrt Q + c)`, increasing in :math:`Q`,
    so the statement holds for every :math:`Q > Q_V` with
    :math:`Q_V = \\max(s_1^2,\\ c(N-1)/k(s_1^2),\\ (c(N-2)/A_{\\max})^2)`; :math:`B = Q_V/2`,
    minimised over a grid of offsets :math:`c = c_0(1 + j/16)`, :math:`j = 0..48`.

    Attributes
    ----------
    status:
        ``"proved"`` or ``"not-proved"`` (non-linear pieces, ``A_max <= 0``, ...).
    robots:
        ``N``.
    bound_sum_sq:
        :math:`B` (exact), ``None`` if not proved.
    c, k1:
        The offset :math:`c` used and :math:`k(s_1^2)`.
    reason:
        Why not proved, or a summary.
    latex:
        The statement in LaTeX.
    """

    status: str
    robots: int
    bound_sum_sq: Fraction | None
    c: Fraction | None
    k1: Fraction | None
    reason: str
    latex: str

    @property
    def bound_rms(self) -> float | None:
        """:math:`\\sqrt{B/N}`: the RMS radius above which :math:`\\dot V < 0`."""
        if self.bound_sum_sq is None:
            return None
        return float(sp.sqrt(_rat(self.bound_sum_sq) / self.robots).evalf(17))


def _quad_min(c2: Fraction, c1: Fraction, c0: Fraction, lo: Fraction, hi: Fraction) -> Fraction:
    """Exact min of ``c2 x^2 + c1 x + c0`` on ``[lo, hi]``."""
    cands = [lo, hi]
    if c2 > 0:
        v = -c1 / (2 * c2)
        if lo < v < hi:
            cands.append(v)
    return min(c2 * x * x + c1 * x + c0 for x in cands)


def _k1(lin: list[tuple[Fraction, Fraction, Fraction, Fraction]], cc: Fraction) -> Fraction | None:
    """inf over the bounded linear pieces of (m s^2 + b s + cc)/s^2 = m + b t + cc t^2."""
    k1: Fraction | None = None
    for a, e, m, b in lin:
        t_lo = 1 / e
        if a == 0:  # t in [1/e, inf)
            if cc > 0:
                t_best = max(-b / (2 * cc), t_lo)
                val = cc * t_best * t_best + b * t_best + m
            elif b < 0:
                return None
            else:
                val = m + b * t_lo
        else:
            val = _quad_min(cc, b, m, t_lo, 1 / a)
        k1 = val if k1 is None else min(k1, val)
    return k1


def vdot_sum_sq_bound(design: _ExactDesign, robots: int) -> VdotBound:
    """Compute the V-based statement of :class:`VdotBound` exactly (piecewise-linear ``F``).

    Examples
    --------
    >>> from fuzzynsb.fuzzy.design import Piece
    >>> Q = Fraction
    >>> class Lin:
    ...     distance_exact = Q(10)
    ...     pieces = (Piece(Q(-10), Q(0), Q(1, 10), Q(0), Q(0), Q(1)),
    ...               Piece(Q(0), Q(50), Q(1, 50), Q(0), Q(0), Q(1)))
    >>> b = vdot_sum_sq_bound(Lin(), 30)
    >>> b.status, b.c, round(b.bound_rms, 3)
    ('proved', Fraction(95, 32), 10.731)
    """
    tex = r"\dot V < 0 \quad\text{whenever}\quad \sum_{i}\lVert e_i\rVert^2 > \tfrac12 Q_V"
    pieces = design.pieces
    if pieces is None:
        return VdotBound("not-proved", robots, None, None, None, "no exact description", tex)
    if any(pc.r != 0 for pc in pieces):
        return VdotBound(
            "not-proved", robots, None, None, None, "non-linear pieces: not implemented", tex
        )
    if any(pc.s <= 0 for pc in pieces):
        return VdotBound(
            "not-proved", robots, None, None, None, "a piece has a non-positive denominator", tex
        )
    d = Fraction(design.distance_exact)
    # affine pieces F(u) = P u + Q with P = p/s, Q = q/s (r = 0: the denominator is the
    # constant s, which need not be 1, e.g. where two trapezoid plateaus overlap)
    aff = [(pc.lo, pc.hi, pc.p / pc.s, pc.q / pc.s) for pc in pieces]
    # linear pieces of F(s - d) = m s + b on [a, e] in s >= 0, the last one unbounded
    lin: list[tuple[Fraction, Fraction, Fraction, Fraction]] = []
    (lo0, _, p0, q0), (_, hi1, p1, q1) = aff[0], aff[-1]
    f_lo = p0 * lo0 + q0
    f_hi = p1 * hi1 + q1
    if lo0 + d > 0:
        lin.append((Fraction(0), lo0 + d, Fraction(0), f_lo))
    for lo, hi, pp, qq in aff:
        a = max(lo + d, Fraction(0))
        e = hi + d
        if e > a:
            lin.append((a, e, pp, qq - pp * d))
    s1 = max(hi1 + d, Fraction(0))
    a_max = f_hi
    if a_max <= 0:
        return VdotBound("not-proved", robots, None, None, None, "saturated force <= 0", tex)
    # c = -min over s in [0, s1] of h(s) = m s^2 + b s (beyond s1, h = A_max s > 0)
    hmin = min(_quad_min(m, b, Fraction(0), a, e) for a, e, m, b in lin)
    c = max(-hmin, Fraction(0))
    # For an offset c' >= c: k1(c') = inf over 0 < s <= s1 of (h + c')/s^2
    # = m + b t + c' t^2 with t = 1/s; Q_V(c') as in the class docstring. Try a grid of c'.
    n = robots
    best: tuple[Fraction, Fraction, Fraction] | None = None
    offsets = [c * (1 + Fraction(j, 16)) for j in range(0, 49)] if c > 0 else [Fraction(0)]
    for cc in offsets:
        k1 = _k1(lin, cc)
        if k1 is None or k1 <= 0:
            continue
        cand = [s1 * s1, cc * (n - 1) / k1]
        if n > 2:
            root = cc * (n - 2) / a_max
            cand.append(root * root)
        q_v = max(cand)
        if best is None or q_v < best[0]:
            best = (q_v, cc, k1)
    if best is None:
        return VdotBound("not-proved", robots, None, c, None, "no positive slope k(s1^2)", tex)
    q_v, cc, k1 = best
    return VdotBound(
        "proved",
        robots,
        q_v / 2,
        cc,
        k1,
        f"V' < 0 whenever sum |e_i|^2 > {float(q_v / 2):.6g}",
        tex,
    )
