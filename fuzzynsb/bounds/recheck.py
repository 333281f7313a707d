"""Second independent re-check of a certificate, in sympy exact arithmetic.

:func:`recheck_certificate` re-checks every inequality a
:class:`fuzzynsb.bounds.certificate.RadiusCertificate` relies on, with sympy ``Rational``
arithmetic and exact real-root counting, on a path independent of the search
(:mod:`fuzzynsb.bounds.farthest`), of the Sturm check (:mod:`fuzzynsb.bounds.check`) and of
:mod:`fuzzynsb.bounds.polynomial`: the pieces of :math:`F` are rewritten in the variable
:math:`s` by :func:`force_pieces_in_s` and each inequality is an expression in ``(F, s)``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal

import sympy as sp  # type: ignore[import-untyped]

from fuzzynsb.bounds.certificate import ExactForce, PieceLike, RadiusCertificate, usable_pieces

__all__ = ["CertificateRecheck", "force_pieces_in_s", "recheck_certificate"]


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


def force_pieces_in_s(design: ExactForce) -> list[_SPiece]:
    """:math:`F(s-d)` for :math:`s \\ge 0` as sympy rational functions, piece by piece.

    Outside the pieces' range :math:`F` is constant (saturation), including the unbounded
    last piece. Independent of the segment code of :mod:`fuzzynsb.bounds.farthest` and
    :mod:`fuzzynsb.bounds.check`.

    Raises
    ------
    ValueError
        If the pieces cannot be used
        (:func:`fuzzynsb.bounds.certificate.usable_pieces` says why).
    """
    usable = usable_pieces(design)
    if isinstance(usable, str):
        raise ValueError(usable)
    pieces, dq = usable
    d = _rat(dq)
    out: list[_SPiece] = []
    u = _S - d
    first, last = pieces[0], pieces[-1]

    def val(pc: PieceLike, x: Fraction) -> sp.Rational:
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
    lhs: Callable[[sp.Expr, sp.Symbol], sp.Expr],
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
    """Independent exact re-check of a :class:`~fuzzynsb.bounds.certificate.RadiusCertificate`.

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

    status: Literal["holds", "fails", "not-applicable"]
    inequalities: int
    failures: tuple[str, ...] = ()
    latex: tuple[str, ...] = field(default_factory=tuple)


_Kind = Literal["(i)", "(ii)", "(iii)"]


@dataclass(frozen=True)
class _CellIneq:
    """Left side of inequality (i), (ii) or (iii) as a function of (F, s)."""

    kind: _Kind
    alpha: sp.Rational
    kappa: sp.Rational
    r_a: sp.Rational

    def __call__(self, f: sp.Expr, s: sp.Symbol) -> sp.Expr:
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


def recheck_certificate(cert: RadiusCertificate, design: ExactForce) -> CertificateRecheck:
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
    starting at :math:`R^*` = ``bound_exact`` and ending with an unbounded cell that starts
    at ``tail_from``.
    Positivity of a polynomial on a closed interval is decided exactly by its end values and
    sympy's real-root count (Sturm/Vincent), not by :mod:`fuzzynsb.bounds.polynomial`.

    Parameters
    ----------
    cert:
        The certificate.
    design:
        The design it is about (``pieces``, ``distance_exact``).
    """
    if cert.status != "proved":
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
        if cert.tail_from is None or Fraction(cert.tail_from) != Fraction(cells[-1].r_lo):
            failures.append("tail_from is not where the last cell starts")
    for c in cells:
        ra = _rat(Fraction(c.r_lo))
        rb = None if c.r_hi is None else _rat(Fraction(c.r_hi))
        al = _rat(Fraction(c.alpha))
        ka = _rat(Fraction(c.kappa))
        tag = f"cell [{ra}, {'inf' if rb is None else rb}]"
        if ra <= 0 or (rb is not None and rb <= ra):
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
        checks: list[tuple[_Kind, sp.Rational, sp.Rational | None]] = [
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
