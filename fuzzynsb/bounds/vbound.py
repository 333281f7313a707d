"""A sound V-based statement: :math:`\\dot V < 0` outside a bound on the sum of squares.

:func:`vdot_sum_sq_bound` computes, exactly for a piecewise-linear :math:`F`, a bound
:math:`B(N)` such that the Lyapunov function :math:`V = \\tfrac12\\sum_i\\lVert e_i\\rVert^2`
decreases whenever :math:`\\sum_i\\lVert e_i\\rVert^2 > B` (:class:`VdotBound` gives the
argument; ``docs/paper.rst`` discusses it next to the paper's :math:`\\sigma`).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Literal

import sympy as sp  # type: ignore[import-untyped]

from fuzzynsb.bounds.certificate import ExactForce
from fuzzynsb.io.rational import q_or_none, read_q_or_none
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = ["VdotBound", "vdot_sum_sq_bound"]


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

    status: Literal["proved", "not-proved"]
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
        b = self.bound_sum_sq
        return float(sp.sqrt(sp.Rational(b.numerator, b.denominator) / self.robots).evalf(17))

    def to_dict(self) -> dict[str, object]:
        """JSON-ready and lossless (exact values as strings; :meth:`from_dict` reads it)."""
        return {
            "status": self.status,
            "robots": self.robots,
            "bound_sum_sq": q_or_none(self.bound_sum_sq),
            "c": q_or_none(self.c),
            "k1": q_or_none(self.k1),
            "reason": self.reason,
            "latex": self.latex,
        }

    @classmethod
    def from_dict(
        cls, data: object, *, reader: Reader | None = None, path: KeyPath = ()
    ) -> VdotBound:
        """The statement :meth:`to_dict` wrote (errors name ``path`` through ``reader``)."""
        rd = reader or Reader()
        keys = ("status", "robots", "bound_sum_sq", "c", "k1", "reason", "latex")
        m = rd.mapping(path, data, keys=keys, required=keys)
        status = rd.choice((*path, "status"), m["status"], ("proved", "not-proved"))
        return cls(
            status="proved" if status == "proved" else "not-proved",
            robots=rd.integer((*path, "robots"), m["robots"], minimum=2),
            bound_sum_sq=read_q_or_none(rd, (*path, "bound_sum_sq"), m["bound_sum_sq"]),
            c=read_q_or_none(rd, (*path, "c"), m["c"]),
            k1=read_q_or_none(rd, (*path, "k1"), m["k1"]),
            reason=rd.string((*path, "reason"), m["reason"]),
            latex=rd.string((*path, "latex"), m["latex"]),
        )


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


def vdot_sum_sq_bound(design: ExactForce, robots: int) -> VdotBound:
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
