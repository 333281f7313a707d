r"""Search for the farthest-robot radius bound :math:`R^*(N)` (:func:`certify_radius`).

For the aggregation dynamics (eq. 8) :math:`\dot p_i = \sum_{j\ne i} F(s_{ij}-d)
(p_j-p_i)/s_{ij}` with :math:`N \ge 2` robots in any dimension, let
:math:`R = \max_i \lVert e_i \rVert` (distance of the farthest robot to the centroid). The
certificate produced here proves

.. math::

    R \ge R^* \;\Longrightarrow\; \frac{d}{dt}\lVert e_i\rVert \le -\mu < 0
    \quad\text{for every farthest robot } i,

so :math:`R(t)` decreases at rate at least :math:`\mu` while it is :math:`\ge R^*`, every
trajectory enters the ball of radius :math:`R^*` in finite time and never leaves it.
The full proof is in ``docs/certificate.rst``; in short, for a farthest robot with
:math:`t_j = R - \hat e\cdot e_j` one has :math:`\sum_j t_j = NR`,
:math:`s_j^2/(2R) \le t_j \le s_j \le 2R` and :math:`\hat e\cdot\dot p_i = -\sum_j t_j g(s_j)`.
An affine minorant :math:`\ell_R(t) = \alpha + \kappa t/R` of :math:`t\,g(s)` on that feasible
set gives :math:`\sum_j t_j g(s_j) \ge (N-1)\alpha + N\kappa =: \mu`. Linearity in :math:`t`
reduces the minorant property to the one-dimensional inequalities (i)-(iv) listed in
:mod:`fuzzynsb.bounds.certificate`, checked per piece of :math:`F` as positivity of
polynomials of degree :math:`\le 3` with exact rational coefficients.

The lines are *found* by a float search, accepted by an exact Bernstein-subdivision test,
and re-checked by :func:`fuzzynsb.bounds.check.check_certificate` on an independent exact
path (Sturm sequences in the variable :math:`u = s - d`, its own piece handling).

Examples
--------
>>> from fractions import Fraction as Q
>>> from fuzzynsb.bounds.check import check_certificate
>>> from fuzzynsb.fuzzy.design import Piece
>>> class Lin:  # F(u) = u/10 on [-10, 0], u/50 on [0, 50]
...     distance_exact = Q(10)
...     pieces = (Piece(Q(-10), Q(0), Q(1, 10), Q(0), Q(0), Q(1)),
...               Piece(Q(0), Q(50), Q(1, 50), Q(0), Q(0), Q(1)))
>>> cert = certify_radius(Lin(), robots=10)
>>> cert.status, cert.checked, 20 < cert.bound < 30
('proved', True, True)
>>> check_certificate(cert, Lin())
True
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.bounds.certificate import (
    THEOREM,
    CertCell,
    ExactForce,
    PieceLike,
    RadiusCertificate,
    piece_value,
    usable_pieces,
)
from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.polynomial import (
    Poly,
    bernstein_positive,
    poly_eval,
    poly_mul,
    poly_scale,
    poly_sub,
    poly_trim,
    round_up,
    short_rational,
)
from fuzzynsb.io.validate import integer, robot_count

__all__ = ["certify_radius", "closed_form_tail_radius"]

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------- exact segments


@dataclass(frozen=True)
class _Segment:
    """On :math:`s \\in [a, b]` (``b is None``: unbounded), :math:`F(s-d) = num(s)/den(s)`."""

    a: Fraction
    b: Fraction | None
    num: Poly
    den: Poly


def _segments(pieces: Sequence[PieceLike], d: Fraction) -> tuple[_Segment, ...]:
    """Pieces in the variable ``s = u + d``, restricted to ``s >= 0``, constant extensions."""
    segs: list[_Segment] = []
    first, last = pieces[0], pieces[-1]
    lo_val = piece_value(first, first.lo)
    hi_val = piece_value(last, last.hi)
    if first.lo + d > 0:
        segs.append(_Segment(Fraction(0), first.lo + d, (Fraction(lo_val),), (Fraction(1),)))
    for pc in pieces:
        a, b = max(pc.lo + d, Fraction(0)), pc.hi + d
        if b <= a:
            continue
        num = poly_trim((pc.q - pc.p * d, pc.p))
        den = poly_trim((pc.s - pc.r * d, pc.r))
        segs.append(_Segment(a, b, num, den))
    segs.append(_Segment(max(last.hi + d, Fraction(0)), None, (Fraction(hi_val),), (Fraction(1),)))
    return tuple(segs)


def _cell_polys(
    segs: Sequence[_Segment],
    r_lo: Fraction,
    r_hi: Fraction | None,
    alpha: Fraction,
    kappa: Fraction,
    dim: int,
) -> list[tuple[Poly, Fraction, Fraction | None]]:
    """Polynomials that must be positive on intervals ``[a, b]`` (``b None``: constant)."""
    out: list[tuple[Poly, Fraction, Fraction | None]] = []
    two_r = 2 * r_lo
    lin_i = (alpha, kappa / r_lo)  # alpha + kappa s / R
    quad_ii = (2 * r_lo * alpha, Fraction(0), kappa / r_lo)  # 2 R alpha + kappa s^2 / R
    for sg in segs:
        b = sg.b
        # (i), (ii) on [0, 2R_a]
        a1, b1 = sg.a, two_r if b is None else min(b, two_r)
        if a1 <= b1:
            out.append((poly_sub(sg.num, poly_mul(lin_i, sg.den)), a1, b1))
            if dim >= 2:
                p_ii = poly_sub(
                    poly_mul((Fraction(0), Fraction(1)), sg.num), poly_mul(quad_ii, sg.den)
                )
                out.append((p_ii, a1, b1))
        # (iii) on [2R_a, 2R_b]
        a3 = max(sg.a, two_r)
        p_iii = poly_sub(sg.num, poly_scale(sg.den, alpha + 2 * kappa))
        if r_hi is None:
            if b is None:
                out.append((p_iii, a3, None))
            elif a3 <= b:
                out.append((p_iii, a3, b))
        else:
            b3 = 2 * r_hi if b is None else min(b, 2 * r_hi)
            if a3 <= b3:
                out.append((p_iii, a3, b3))
    return out


def _cell_ok_bernstein(
    segs: Sequence[_Segment],
    cell: CertCell,
    robots: int,
    dim: int,
) -> bool:
    """First exact path: every cell polynomial positive by Bernstein subdivision."""
    if not (cell.alpha < 0 <= cell.kappa):
        return False
    if cell.margin != (robots - 1) * cell.alpha + robots * cell.kappa or cell.margin <= 0:
        return False
    for poly, a, b in _cell_polys(segs, cell.r_lo, cell.r_hi, cell.alpha, cell.kappa, dim):
        if b is None:
            if len(poly_trim(poly)) > 1 or poly_eval(poly, a) <= 0:
                return False
        elif not bernstein_positive(poly, a, b):
            return False
    return True


# --------------------------------------------------------------------------- float search


class _FloatModel:
    """Float copy of the segments for the search (never used to decide ``proved``)."""

    def __init__(self, segs: Sequence[_Segment], *, samples: int = 96) -> None:
        self.a = np.array([float(sg.a) for sg in segs])
        self.b = np.array([math.inf if sg.b is None else float(sg.b) for sg in segs])

        def co(p: Poly, k: int) -> float:
            return float(p[k]) if k < len(p) else 0.0

        self.n0 = np.array([co(sg.num, 0) for sg in segs])
        self.n1 = np.array([co(sg.num, 1) for sg in segs])
        self.d0 = np.array([co(sg.den, 0) for sg in segs])
        self.d1 = np.array([co(sg.den, 1) for sg in segs])
        self.pl = self.d1 == 0.0
        self.samples = samples
        self.fabs = float(
            max(
                abs(self.n0[-1] / self.d0[-1]),
                *(abs(self._f(k, self.a[k])) for k in range(len(segs))),
            )
        )

    def _f(self, k: int, s: float) -> float:
        return float((self.n0[k] + self.n1[k] * s) / (self.d0[k] + self.d1[k] * s))

    def constraints(
        self, r_a: float, r_b: float, dim: int
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Constraint lines ``alpha <= c - kappa w`` and PL quadratic data for (ii)."""
        cs: list[FloatArray] = []
        ws: list[FloatArray] = []
        qa: list[float] = []
        qb: list[float] = []
        qc1: list[float] = []
        qc2: list[float] = []
        two_a, two_b = 2.0 * r_a, 2.0 * r_b
        for k in range(len(self.a)):
            lo, hi = self.a[k], min(self.b[k], two_a)
            if lo <= hi:
                s = np.array([lo, hi]) if self.pl[k] else np.linspace(lo, hi, self.samples)
                f = (self.n0[k] + self.n1[k] * s) / (self.d0[k] + self.d1[k] * s)
                cs.append(f)
                ws.append(s / r_a)
                if dim >= 2:
                    cs.append(s * f / two_a)
                    ws.append(s * s / (two_a * r_a))
                    if self.pl[k]:
                        # s F / (2R) - kappa s^2/(2R^2) = c1 s + (c2 - kappa/(2R^2)) s^2
                        qa.append(lo)
                        qb.append(hi)
                        qc1.append(self.n0[k] / self.d0[k] / two_a)
                        qc2.append(self.n1[k] / self.d0[k] / two_a)
            lo3, hi3 = max(self.a[k], two_a), min(self.b[k], two_b)
            if lo3 <= hi3:
                ends = np.array([lo3]) if math.isinf(hi3) else np.array([lo3, hi3])
                f3 = (self.n0[k] + self.n1[k] * ends) / (self.d0[k] + self.d1[k] * ends)
                cs.append(f3)
                ws.append(np.full_like(f3, 2.0))
        return (
            np.concatenate(cs),
            np.concatenate(ws),
            np.array(qa),
            np.array(qb),
            np.array(qc1),
            np.array(qc2),
        )

    def best_line(
        self, r_a: float, r_b: float, robots: int, dim: int
    ) -> tuple[float, float, float]:
        """Approximately maximise ``mu = (N-1) alpha + N kappa``; returns (mu, alpha, kappa)."""
        c, w, qa, qb, qc1, qc2 = self.constraints(r_a, r_b, dim)
        inv = 1.0 / (2.0 * r_a * r_a)

        def alpha_of(kappa: float) -> float:
            al = min(0.0, float(np.min(c - kappa * w)))
            if qa.size:
                c2 = qc2 - kappa * inv
                with np.errstate(divide="ignore", invalid="ignore"):
                    sv = np.where(c2 > 0, -qc1 / (2.0 * c2), qa)
                sv = np.clip(sv, qa, qb)
                al = min(al, float(np.min(qc1 * sv + c2 * sv * sv)))
            return al

        def mu_of(kappa: float) -> float:
            return (robots - 1) * alpha_of(kappa) + robots * kappa

        lo, hi = 0.0, 4.0 * robots * (self.fabs + 1.0)
        g = (math.sqrt(5.0) - 1.0) / 2.0
        x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
        f1, f2 = mu_of(x1), mu_of(x2)
        for _ in range(90):
            if f1 < f2:
                lo, x1, f1 = x1, x2, f2
                x2 = lo + g * (hi - lo)
                f2 = mu_of(x2)
            else:
                hi, x2, f2 = x2, x1, f1
                x1 = hi - g * (hi - lo)
                f1 = mu_of(x1)
        kappa = x1 if f1 >= f2 else x2
        return mu_of(kappa), alpha_of(kappa), kappa


# --------------------------------------------------------------------------- rational rounding


# --------------------------------------------------------------------------- public API


def closed_form_tail_radius(force: ExactForce, *, robots: int) -> Fraction | None:
    r"""A closed-form tail radius :math:`R_T = t_1(1-\rho)/(N/(N-1) - 2\rho)`.

    It comes from the cruder minorant :math:`m_R \ge A_{\min}` of the envelope bound
    (``docs/certificate.rst``, Step 4, comparison of tails).

    :math:`t_1 = \beta_b + d`, :math:`A_{\max} = F(\beta_b)` (the saturated force),
    :math:`A_{\min} = \min F` on :math:`[-d, \beta_b]`, :math:`\rho = |A_{\min}|/(A_{\max} +
    |A_{\min}|)`. ``None`` when the pieces are unusable or :math:`N/(N-1) \le 2\rho`.
    Given for comparison; the certificate's own tail
    (:attr:`~fuzzynsb.bounds.certificate.RadiusCertificate.tail_from`) is usually far smaller.
    """
    v = usable_pieces(force)
    if isinstance(v, str) or robots < 2:
        return None
    pieces, d = v
    a_max = piece_value(pieces[-1], pieces[-1].hi)
    vals = [a_max]
    for pc in pieces:
        for u in (pc.lo, pc.hi):
            if -d <= u:
                vals.append(piece_value(pc, max(u, -d)))
        if pc.lo < -d < pc.hi:
            vals.append(piece_value(pc, -d))
    a_min = min(vals)
    if a_max <= 0 or a_min >= 0:
        return None
    rho = -a_min / (a_max - a_min)
    den = Fraction(robots, robots - 1) - 2 * rho
    if den <= 0:
        return None
    t1 = pieces[-1].hi + d
    return t1 * (1 - rho) / den


def _not_proved(
    reason: str, robots: int, dim: int, *, closed_form_tail: Fraction | None = None
) -> RadiusCertificate:
    return RadiusCertificate(
        status="not-proved",
        bound=None,
        bound_exact=None,
        theorem=THEOREM,
        reason=reason,
        robots=robots,
        dim=dim,
        closed_form_tail=closed_form_tail,
    )


def certify_radius(
    force: ExactForce,
    *,
    robots: int,
    dim: int = 2,
    r0: float | None = None,
    max_cells: int = 64,
    rel_tol: float = 1e-9,
) -> RadiusCertificate:
    r"""Certify the smallest radius :math:`R^*` the farthest-robot argument proves.

    Parameters
    ----------
    force:
        Anything with exact ``pieces`` and ``distance_exact`` (a
        :class:`fuzzynsb.fuzzy.design.Design`).
    robots:
        :math:`N \ge 2`.
    dim:
        Dimension :math:`n \ge 1`. The certificate is the same for every :math:`n \ge 2`;
        :math:`n = 1` drops inequality (ii) (there :math:`t_j = s_j`).
    r0:
        If given, certify this radius (rounded up to a short rational) instead of minimising.
    max_cells:
        Budget of radius cells below the tail cell (used only where :math:`F` is not
        monotone; for a non-decreasing force one unbounded cell is optimal).
    rel_tol:
        Relative precision of the bisection on :math:`R^*`.

    Returns
    -------
    RadiusCertificate
        ``status == "proved"`` only if every inequality checked in exact rational arithmetic
        on two independent paths.
    """
    robot_count(robots)
    integer(dim, key="dim", minimum=1)
    v = usable_pieces(force)
    if isinstance(v, str):
        return _not_proved(f"not-proved: {v}", robots, dim)
    pieces, d = v
    segs = _segments(pieces, d)
    tail_rt = closed_form_tail_radius(force, robots=robots)
    n = robots
    f_hi = segs[-1].num[0] if segs[-1].num else Fraction(0)
    f_d = poly_eval(segs[0].num, Fraction(0)) / poly_eval(segs[0].den, Fraction(0))
    # necessary condition (see docs): mu < alpha (N-2)/2 + N F_hi / 2 with alpha < F(-d)
    if n * f_hi + (n - 2) * min(f_d, Fraction(0)) <= 0:
        rho = -f_d / (f_hi - f_d) if f_hi - f_d > 0 else Fraction(1)
        return _not_proved(
            "not-proved: attraction too weak for the farthest-robot route: "
            f"N/(N-1) = {float(Fraction(n, n - 1)):.6g} <= 2 rho = {float(2 * rho):.6g} "
            f"(rho = |F(-d)|/(F(beta_b)+|F(-d)|), F(-d) = {float(f_d):.6g}, "
            f"F(beta_b) = {float(f_hi):.6g}); no supporting line can have a positive margin",
            robots,
            dim,
            closed_form_tail=tail_rt,
        )
    model = _FloatModel(segs)
    scale = float(d)

    def mu_tail(r: float) -> float:
        return model.best_line(r, math.inf, n, dim)[0]

    if r0 is not None:
        r_fixed = short_rational(float(r0), up=True)
        cell = _exact_cell(model, segs, r_fixed, None, n, dim)
        if cell is None:
            return _not_proved(
                f"not-proved: no certificate found for the tail cell [{float(r_fixed):.6g}, inf)",
                robots,
                dim,
                closed_form_tail=tail_rt,
            )
        cells: list[CertCell] = [cell]
    else:
        hi = scale
        while mu_tail(hi) <= 0:
            hi *= 2.0
            if hi > 1e12 * scale:
                return _not_proved(
                    "not-proved: no supporting line found for any radius up to "
                    f"{hi:.3g} (cover cannot be closed)",
                    robots,
                    dim,
                    closed_form_tail=tail_rt,
                )
        lo = hi / 2.0 if hi > scale else scale * 1e-6
        while hi - lo > rel_tol * hi:
            mid = 0.5 * (lo + hi)
            if mu_tail(mid) > 0:
                hi = mid
            else:
                lo = mid
        cell = None
        for k in range(40):
            cell = _exact_cell(
                model, segs, short_rational(hi * (1.0 + rel_tol * 4.0**k), up=True), None, n, dim
            )
            if cell is not None:
                break
        if cell is None:
            return _not_proved(
                f"not-proved: the exact check failed near R = {hi:.6g}",
                robots,
                dim,
                closed_form_tail=tail_rt,
            )
        cells = [cell]
        # downward extension by bounded cells (only helps for non-monotone forces)
        while len(cells) <= max_cells:
            r_b = cells[0].r_lo
            fb = float(r_b)
            if model.best_line(fb * (1 - 1e-6), fb, n, dim)[0] <= 0:
                break
            lo2, hi2 = scale * 1e-6, fb * (1 - 1e-6)
            if model.best_line(lo2, fb, n, dim)[0] > 0:
                hi2 = lo2
            while hi2 - lo2 > rel_tol * hi2:
                mid = 0.5 * (lo2 + hi2)
                if model.best_line(mid, fb, n, dim)[0] > 0:
                    hi2 = mid
                else:
                    lo2 = mid
            new = None
            for k in range(30):
                ra = short_rational(hi2 * (1.0 + rel_tol * 4.0**k), up=True)
                if ra >= r_b:
                    break
                new = _exact_cell(model, segs, ra, r_b, n, dim)
                if new is not None:
                    break
            if new is None:
                break
            cells.insert(0, new)
    speed = min(c.margin for c in cells)
    cert = RadiusCertificate(
        status="proved",
        bound=round_up(cells[0].r_lo),
        bound_exact=cells[0].r_lo,
        theorem=THEOREM,
        reason=(
            f"every farthest robot moves inward at speed >= {float(speed):.3g}"
            f" whenever max_i |e_i| >= {round_up(cells[0].r_lo):.6g} ({len(cells)} cell(s))"
        ),
        robots=robots,
        dim=dim,
        cells=tuple(cells),
        tail_from=cells[-1].r_lo,
        checked=False,
        inward_speed=speed,
        closed_form_tail=tail_rt,
    )
    ok = check_certificate(cert, force)
    if not ok:
        return replace(
            cert,
            status="not-proved",
            bound=None,
            bound_exact=None,
            reason="not-proved: the independent exact re-check failed",
        )
    return replace(cert, checked=True)


def _exact_cell(
    model: _FloatModel,
    segs: Sequence[_Segment],
    r_a: Fraction,
    r_b: Fraction | None,
    robots: int,
    dim: int,
) -> CertCell | None:
    """Float line for the cell, made strictly feasible, accepted by the Bernstein path."""
    fa = float(r_a)
    fb = math.inf if r_b is None else float(r_b)
    mu, alpha, kappa = model.best_line(fa, fb, robots, dim)
    if not mu > 0:
        return None
    kap = short_rational(kappa, up=False, digits=12) if kappa > 0 else Fraction(0)
    for theta in (0.5, 0.9):
        al = short_rational(alpha - theta * mu / (robots - 1), up=False, digits=12)
        margin = (robots - 1) * al + robots * kap
        if margin <= 0:
            continue
        cell = CertCell(r_a, r_b, al, kap, margin)
        if _cell_ok_bernstein(segs, cell, robots, dim):
            return cell
    return None
