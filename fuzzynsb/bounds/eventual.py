r"""Certified eventual radius: where every swarm ends up (a :math:`\limsup` bound on :math:`R`).

The all-time bound :math:`R^*(N)` of :mod:`fuzzynsb.bounds.farthest` rests on the farthest
robot's velocity alone, and it is attained pointwise by transient configurations. This module
bootstraps it with the sum of squares :math:`W = \sum_i \lVert e_i\rVert^2` (``docs/eventual.rst``
has the full proof):

1. *Start.* Eventually :math:`R \le R_0 = R^*` for ever, so every pair distance is
   :math:`\le S = 2R_0`.
2. *W step.* If :math:`sF(s-d) \ge a s^2 - b` on :math:`[0, S]` (:math:`a > 0`), then
   :math:`\dot W \le -2aN(W - B)` with :math:`B = b(N-1)/(2a)`: eventually
   :math:`W \le B + \varepsilon`.
3. *R step.* For a cell :math:`R \in [R_a, R_b]`, numbers :math:`\alpha, \kappa, c` and
   :math:`\lambda \ge 0` with :math:`t\,g(s) \ge \alpha + \kappa t - \lambda (c - t)^2` on
   :math:`\Omega_{R_b} = \{0 \le s \le 2R_b,\ s^2/(2R_b) \le t \le s\}` give, for a farthest robot
   at radius :math:`R` of a swarm with :math:`W \le B`,

   .. math::

      -\hat e\cdot\dot p_i \;\ge\; \Phi(R) = (N-1)\alpha + N\kappa R
        - \lambda\bigl(B - c^2 + N (c - R)^2\bigr).

   :math:`\Phi` is concave in :math:`R`, so :math:`\Phi(R_a) > 0` and :math:`\Phi(R_b) > 0`
   make the farthest robot move inward on the whole cell. Cells covering
   :math:`[R_1, R_0]` give :math:`\limsup R \le R_1`.
4. *Iterate* with :math:`S = 2R_1`.

Every inequality is a polynomial positivity statement on an interval, decided exactly:
Bernstein subdivision while searching, Sturm sequences in :func:`check_eventual`, which
re-derives everything from the certificate's numbers.

Examples
--------
>>> from fuzzynsb.fuzzy.design import load_design
>>> from fuzzynsb.bounds.farthest import certify_radius
>>> design = load_design("examples/nf2.yaml")
>>> start = certify_radius(design, robots=10)
>>> cert = certify_eventual(design, start)
>>> cert.status, cert.bound is not None and cert.bound < start.bound_exact
('proved', True)
>>> check_eventual(cert, design, start)
True
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.bounds.farthest import ExactForce, PieceLike, RadiusCertificate
from fuzzynsb.bounds.polynomial import (
    Poly,
    bernstein_positive,
    poly_add,
    poly_mul,
    poly_scale,
    poly_trim,
    sturm_positive,
)

__all__ = [
    "ASSUMPTIONS",
    "CONDITIONS",
    "THEOREM",
    "EventualCertificate",
    "RCell",
    "SPart",
    "Stage",
    "WStep",
    "certify_eventual",
    "check_eventual",
    "explain_eventual",
]

FloatArray = NDArray[np.float64]
Kind = Literal["left", "right", "vertex"]

THEOREM = "eventual radius: sum-of-squares / farthest-robot bootstrap (docs/eventual.rst)"

#: What the eventual theorem assumes of a solution, in words (reported with every bound).
ASSUMPTIONS: tuple[str, ...] = (
    "the solution exists for all t >= 0 (robots that coincide are separated along any "
    "direction that is antisymmetric in the pair, as the simulator does)",
    "the all-time bound R* of the same design and N is proved (the start of the bootstrap)",
)

_Q = Fraction


# --------------------------------------------------------------------------- data


@dataclass(frozen=True)
class SPart:
    r"""A piece :math:`[lo, hi]` of the :math:`s` range and which case of the minimum over
    :math:`t` was proved on it: ``left`` (the quadratic's vertex lies left of the feasible
    :math:`t` range), ``right`` (right of it) or ``vertex`` (its value is :math:`\ge 0`)."""

    lo: Fraction
    hi: Fraction
    kind: Kind


@dataclass(frozen=True)
class RCell:
    r"""One radius cell :math:`[R_a, R_b]` of an R step and its minorant
    :math:`\alpha + \kappa t - \lambda (c - t)^2`."""

    r_lo: Fraction
    r_hi: Fraction
    alpha: Fraction
    kappa: Fraction
    lam: Fraction
    c: Fraction
    parts: tuple[SPart, ...]

    def phi(self, robots: int, w_bound: Fraction, r: Fraction) -> Fraction:
        """:math:`\\Phi(R)`: the certified inward push on a farthest robot at radius ``r``."""
        n = robots
        return (
            (n - 1) * self.alpha
            + n * self.kappa * r
            - self.lam * (w_bound - self.c**2 + n * (self.c - r) ** 2)
        )


@dataclass(frozen=True)
class WStep:
    r""":math:`sF(s-d) \ge a s^2 - b` on :math:`[0, S]`, so eventually
    :math:`\sum_i\lVert e_i\rVert^2 \le B = b(N-1)/(2a)` (plus any :math:`\varepsilon > 0`)."""

    span: Fraction
    a: Fraction
    b: Fraction
    w_bound: Fraction


@dataclass(frozen=True)
class Stage:
    """One round: a W step on pair distances ``<= 2 * r_from``, then R cells down to ``r_to``."""

    r_from: Fraction
    w: WStep
    cells: tuple[RCell, ...]
    r_to: Fraction


@dataclass(frozen=True)
class EventualCertificate:
    r"""A certified bound on :math:`\limsup_{t\to\infty} \max_i \lVert e_i(t)\rVert`.

    Attributes
    ----------
    status:
        ``"proved"`` only when every inequality was decided exactly.
    robots:
        :math:`N`.
    start:
        The all-time bound :math:`R^*` the bootstrap starts from.
    bound:
        The eventual radius (the last stage's ``r_to``, or :math:`\sqrt{B}` rounded up if smaller).
    stages:
        The rounds of the bootstrap.
    reason:
        Why it is not proved (empty when proved).
    """

    status: Literal["proved", "not-proved"]
    robots: int
    start: Fraction | None
    bound: Fraction | None
    stages: tuple[Stage, ...] = ()
    reason: str = ""
    theorem: str = THEOREM
    assumptions: tuple[str, ...] = field(default=ASSUMPTIONS)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary (numbers as floats, exact values as strings)."""
        return {
            "bound": None if self.bound is None else float(self.bound),
            "status": self.status,
            "theorem": self.theorem,
            "assumptions": list(self.assumptions),
            "reason": self.reason,
            "certificate": {
                "start": None if self.start is None else str(self.start),
                "bound_exact": None if self.bound is None else str(self.bound),
                "stages": [
                    {
                        "r_from": float(st.r_from),
                        "r_to": float(st.r_to),
                        "w_bound": float(st.w.w_bound),
                        "a": str(st.w.a),
                        "b": str(st.w.b),
                        "cells": len(st.cells),
                    }
                    for st in self.stages
                ],
            },
        }


# --------------------------------------------------------------------------- F in s


@dataclass(frozen=True)
class _Seg:
    """``F(s - d) = num(s)/den(s)``, ``den > 0``, on ``[lo, hi]`` (``hi`` None: unbounded)."""

    lo: Fraction
    hi: Fraction | None
    num: Poly
    den: Poly


def _segments(pieces: Sequence[PieceLike], d: Fraction) -> tuple[_Seg, ...]:
    first, last = pieces[0], pieces[-1]
    segs: list[_Seg] = []
    if first.lo + d > 0:
        v = (first.p * first.lo + first.q) / (first.r * first.lo + first.s)
        segs.append(_Seg(_Q(0), first.lo + d, (v,), (_Q(1),)))
    for pc in pieces:
        a, b = max(pc.lo + d, _Q(0)), pc.hi + d
        if b > a:
            num = poly_trim((pc.q - pc.p * d, pc.p))
            den = poly_trim((pc.s - pc.r * d, pc.r))
            segs.append(_Seg(a, b, num, den))
    v = (last.p * last.hi + last.q) / (last.r * last.hi + last.s)
    segs.append(_Seg(max(last.hi + d, _Q(0)), None, (v,), (_Q(1),)))
    return tuple(segs)


def _clip(segs: Sequence[_Seg], top: Fraction) -> list[tuple[Fraction, Fraction, _Seg]]:
    out = []
    for sg in segs:
        hi = top if sg.hi is None else min(sg.hi, top)
        if hi > sg.lo:
            out.append((sg.lo, hi, sg))
    return out


def _seg_of(segs: Sequence[_Seg], lo: Fraction, hi: Fraction) -> _Seg | None:
    """The segment that contains ``[lo, hi]`` (``None`` if it straddles a breakpoint)."""
    for sg in segs:
        if sg.lo <= lo and (sg.hi is None or hi <= sg.hi):
            return sg
    return None


_S: Poly = (_Q(0), _Q(1))  # the polynomial s


def _w_poly(sg: _Seg, a: Fraction, b: Fraction) -> Poly:
    """``(b - a s^2) den + s num``: positive iff ``s F(s-d) > a s^2 - b`` (``den > 0``)."""
    return poly_add(poly_mul((b, _Q(0), -a), sg.den), poly_mul(_S, sg.num))


def _cell_polys(sg: _Seg, cell: RCell, kind: Kind) -> tuple[Poly, Poly, Poly]:
    r"""The three polynomials that must be positive on a part of ``sg`` for ``kind``.

    With :math:`k = \kappa + 2\lambda c`, :math:`\rho = 2R_b`, :math:`F = num/den`:
    right end :math:`t = s`: :math:`F - \alpha - \kappa s + \lambda (c - s)^2`;
    left end :math:`t = s^2/\rho`:
    :math:`sF/\rho - \alpha - \kappa s^2/\rho + \lambda(c - s^2/\rho)^2`;
    ``right``: :math:`k s - 2\lambda s^2 - F` (vertex at or beyond :math:`t = s`);
    ``left``: :math:`F - k s + \lambda s^3/R_b` (vertex at or before :math:`t = s^2/\rho`);
    ``vertex``: :math:`4\lambda(\lambda c^2 - \alpha) s^2 - (F - k s)^2` (its value is positive).
    Each is multiplied by :math:`den` (:math:`den^2` for ``vertex``).
    """
    al, ka, la, c = cell.alpha, cell.kappa, cell.lam, cell.c
    rho = 2 * cell.r_hi
    num, den = sg.num, sg.den
    right_end = poly_add(num, poly_mul((-al + la * c * c, -ka - 2 * la * c, la), den))
    left_end = poly_add(
        poly_scale(poly_mul(_S, num), 1 / rho),
        poly_mul((-al + la * c * c, _Q(0), -ka / rho - 2 * la * c / rho, _Q(0), la / rho**2), den),
    )
    k = ka + 2 * la * c
    if kind == "right":
        cond = poly_add(poly_mul((_Q(0), k, -2 * la), den), poly_scale(num, _Q(-1)))
    elif kind == "left":
        cond = poly_add(num, poly_mul((_Q(0), -k, _Q(0), la / cell.r_hi), den))
    else:
        inner = poly_add(num, poly_mul((_Q(0), -k), den))
        cond = poly_add(
            poly_mul((_Q(0), _Q(0), 4 * la * (la * c * c - al)), poly_mul(den, den)),
            poly_scale(poly_mul(inner, inner), _Q(-1)),
        )
    return right_end, left_end, cond


class _Bern:
    @staticmethod
    def positive(p: Poly, lo: Fraction, hi: Fraction) -> bool:
        return bernstein_positive(p, lo, hi, max_depth=24)


class _Sturm:
    @staticmethod
    def positive(p: Poly, lo: Fraction, hi: Fraction) -> bool:
        return sturm_positive(p, lo, hi)


def _part_failures(
    sg: _Seg, cell: RCell, part: SPart, decide: type[_Bern] | type[_Sturm]
) -> list[str]:
    """Names of the conditions of one part that fail (empty: the minorant holds on it)."""
    right_end, left_end, cond = _cell_polys(sg, cell, part.kind)
    out = []
    if not decide.positive(right_end, part.lo, part.hi):
        out.append("right-end")
    if not decide.positive(left_end, part.lo, part.hi):
        out.append("left-end")
    # with lam == 0 the function of t is affine: its two ends are its minimum
    if cell.lam != 0 and not decide.positive(cond, part.lo, part.hi):
        out.append("kind")
    return out


# --------------------------------------------------------------------------- the checker

#: Every condition :func:`explain_eventual` checks, by the name it reports.
CONDITIONS: tuple[str, ...] = (
    "start",
    "stage-chain",
    "w-span",
    "w-sign",
    "w-bound",
    "w-poly",
    "cell-cover",
    "cell-shape",
    "phi-lo",
    "phi-hi",
    "part-cover",
    "part-segment",
    "right-end",
    "left-end",
    "kind",
    "final-bound",
)


def check_eventual(
    cert: EventualCertificate, force: ExactForce, start: RadiusCertificate | None = None
) -> bool:
    """Re-check every inequality of ``cert`` exactly (Sturm sequences), from its numbers alone.

    Parameters
    ----------
    cert:
        From :func:`certify_eventual`.
    force:
        The design (exact ``pieces`` and ``distance_exact``).
    start:
        The proved all-time certificate it starts from; its radius must equal ``cert.start``.

    Returns
    -------
    bool
        ``True`` iff the certificate proves ``limsup R <= cert.bound``
        (:func:`explain_eventual` finds nothing wrong).
    """
    return cert.status == "proved" and not explain_eventual(cert, force, start)


def explain_eventual(
    cert: EventualCertificate, force: ExactForce, start: RadiusCertificate | None = None
) -> tuple[str, ...]:
    """The names (from :data:`CONDITIONS`) of the conditions ``cert`` fails; empty if none."""
    pieces = force.pieces
    if pieces is None or cert.start is None or cert.bound is None or not cert.stages:
        return ("start",)
    fails: set[str] = set()
    if start is not None and (start.status != "proved" or start.bound_exact != cert.start):
        fails.add("start")
    segs = _segments(pieces, _Q(force.distance_exact))
    n = cert.robots
    r_prev = cert.start
    for st in cert.stages:
        if st.r_from != r_prev:
            fails.add("stage-chain")
        fails.update(_w_failures(st.w, segs, n, st.r_from))
        fails.update(_cell_failures(st, segs, n))
        r_prev = st.r_to
    last = cert.stages[-1]
    if not (cert.bound > 0 and (cert.bound >= last.r_to or cert.bound**2 >= last.w.w_bound)):
        fails.add("final-bound")
    return tuple(c for c in CONDITIONS if c in fails)


def _w_failures(w: WStep, segs: Sequence[_Seg], robots: int, r_from: Fraction) -> set[str]:
    fails = set()
    if w.span != 2 * r_from:
        fails.add("w-span")
    if w.a <= 0 or w.b <= 0:
        fails.add("w-sign")
        return fails
    if w.w_bound != w.b * (robots - 1) / (2 * w.a):
        fails.add("w-bound")
    if not all(
        _Sturm.positive(_w_poly(sg, w.a, w.b), lo, hi) for lo, hi, sg in _clip(segs, w.span)
    ):
        fails.add("w-poly")
    return fails


def _cell_failures(st: Stage, segs: Sequence[_Seg], robots: int) -> set[str]:
    cells = sorted(st.cells, key=lambda c: c.r_lo)
    fails = set()
    if not cells:
        return set() if st.r_to == st.r_from else {"cell-cover"}  # a W step alone: sqrt(B)
    if cells[0].r_lo != st.r_to or cells[-1].r_hi != st.r_from:
        fails.add("cell-cover")
    if any(a.r_hi != b.r_lo for a, b in itertools.pairwise(cells)):
        fails.add("cell-cover")
    for cell in cells:
        if not (0 < cell.r_lo < cell.r_hi) or cell.lam < 0:
            fails.add("cell-shape")
            continue
        # Phi is concave in R (lam >= 0): positive at both ends => positive on the cell
        if cell.phi(robots, st.w.w_bound, cell.r_lo) <= 0:
            fails.add("phi-lo")
        if cell.phi(robots, st.w.w_bound, cell.r_hi) <= 0:
            fails.add("phi-hi")
        fails.update(_parts_failures(cell, segs))
    return fails


def _parts_failures(cell: RCell, segs: Sequence[_Seg]) -> set[str]:
    parts = sorted(cell.parts, key=lambda p: p.lo)
    fails = set()
    if not parts or parts[0].lo != 0 or parts[-1].hi != 2 * cell.r_hi:
        fails.add("part-cover")
    if any(a.hi != b.lo for a, b in itertools.pairwise(parts)):
        fails.add("part-cover")
    for part in parts:
        if not part.lo < part.hi:
            fails.add("part-cover")
            continue
        sg = _seg_of(segs, part.lo, part.hi)
        if sg is None:
            fails.add("part-segment")
            continue
        fails.update(_part_failures(sg, cell, part, _Sturm))
    return fails


def _sqrt_up(x: Fraction) -> Fraction:
    """A rational ``>= sqrt(x)`` (exact comparison, about 12 digits)."""
    r = _rat_up(math.sqrt(float(x)) * (1 + 1e-12))
    while r * r < x:
        r = r * (1 + _Q(1, 10**9))
    return r


# --------------------------------------------------------------------------- the search


def _rat_up(x: float, digits: int = 10) -> Fraction:
    if x == 0:
        return _Q(0)
    if x < 0:
        return -_rat_down(-x, digits)
    m = digits - 1 - math.floor(math.log10(x))
    scale = _Q(10) ** m
    return _Q(math.ceil(_Q(x) * scale)) / scale


def _rat_down(x: float, digits: int = 10) -> Fraction:
    if x == 0:
        return _Q(0)
    if x < 0:
        return -_rat_up(-x, digits)
    m = digits - 1 - math.floor(math.log10(x))
    scale = _Q(10) ** m
    return _Q(math.floor(_Q(x) * scale)) / scale


class _Model:
    """Float evaluation of ``F(s - d)`` on grids, for the search only (never for proofs)."""

    def __init__(self, segs: Sequence[_Seg]) -> None:
        self.segs = segs

    def force(self, s: FloatArray) -> FloatArray:
        out = np.empty_like(s)
        for sg in self.segs:
            hi = math.inf if sg.hi is None else float(sg.hi)
            m = (s >= float(sg.lo)) & (s <= hi)
            num = np.polyval([float(c) for c in reversed(sg.num)], s[m])
            den = np.polyval([float(c) for c in reversed(sg.den)], s[m])
            out[m] = num / den
        return out

    def grid(self, top: float, per: int) -> FloatArray:
        pts = [np.array([0.0, top])]
        for sg in self.segs:
            hi = top if sg.hi is None else min(top, float(sg.hi))
            if float(sg.lo) < hi:
                pts.append(np.linspace(float(sg.lo), hi, per))
        return np.unique(np.concatenate(pts))


def _w_step(model: _Model, segs: Sequence[_Seg], robots: int, r_from: Fraction) -> WStep | None:
    span = 2 * r_from
    s = model.grid(float(span), 400)
    phi = s * model.force(s)
    best: tuple[float, float] | None = None
    for a in np.geomspace(1e-7, 1e2, 600):
        bound = float(np.max(a * s * s - phi)) * (robots - 1) / (2 * a)
        if best is None or bound < best[0]:
            best = (bound, float(a))
    if best is None:
        return None
    a = _rat_down(best[1], 8)
    if a <= 0:
        return None
    b_float = float(np.max(float(a) * s * s - phi))
    for slack in (1e-9, 1e-6, 1e-4, 1e-2, 1e-1):
        b = _rat_up(max(b_float, 0.0) * (1 + slack) + slack * max(1.0, abs(b_float)), 10)
        if b <= 0:
            continue
        if all(_Bern.positive(_w_poly(sg, a, b), lo, hi) for lo, hi, sg in _clip(segs, span)):
            return WStep(span, a, b, b * (robots - 1) / (2 * a))
    return None


def _lp_cell(
    model: _Model, robots: int, w_bound: float, r_lo: float, r_hi: float
) -> tuple[float, float, float, float, float] | None:
    """Float LP: maximise ``min(Phi(r_lo), Phi(r_hi))`` over the minorant (alpha, kappa, lam)."""
    from scipy.optimize import linprog

    c = r_hi
    s = model.grid(2 * r_hi, 50)[1:]
    tau = np.linspace(0.0, 1.0, 25)
    ss = np.repeat(s, tau.size)
    lo = ss * ss / (2 * r_hi)
    tt = lo + np.tile(tau, s.size) * (ss - lo)
    h = tt * model.force(ss) / ss
    n = robots
    # variables (alpha, kappa, lam, z); minimise -z
    rows = np.stack([np.ones_like(tt), tt, -((c - tt) ** 2), np.zeros_like(tt)], axis=1)
    phi_rows = [[-(n - 1), -n * r, w_bound - c * c + n * (c - r) ** 2, 1.0] for r in (r_lo, r_hi)]
    a_ub = np.vstack([rows, phi_rows])
    b_ub = np.concatenate([h, [0.0, 0.0]])
    scale = float(np.max(np.abs(h))) + 1.0
    res = linprog(
        [0.0, 0.0, 0.0, -1.0],
        A_ub=a_ub,
        b_ub=b_ub,
        bounds=[
            (-10 * scale, 10 * scale),
            (-10 * scale, 10 * scale),
            (0, 10 * scale),
            (None, None),
        ],
        method="highs",
    )
    if res.status != 0 or res.x[3] <= 0:
        return None
    al, ka, la, z = (float(v) for v in res.x)
    return al, ka, la, z, scale


def _cover_parts(
    sg_list: list[tuple[Fraction, Fraction, _Seg]], cell: RCell
) -> tuple[SPart, ...] | None:
    parts: list[SPart] = []
    kinds: tuple[Kind, ...] = ("right", "left", "vertex") if cell.lam > 0 else ("right",)
    for lo, hi, sg in sg_list:
        stack = [(lo, hi, 0)]
        found: list[SPart] = []
        while stack:
            a, b, depth = stack.pop()
            for kind in kinds:
                part = SPart(a, b, kind)
                if not _part_failures(sg, cell, part, _Bern):
                    found.append(part)
                    break
            else:
                if depth >= 10:
                    return None
                m = (a + b) / 2
                stack.append((m, b, depth + 1))
                stack.append((a, m, depth + 1))
        parts.extend(sorted(found, key=lambda p: p.lo))
    return tuple(parts)


def _try_cell(
    model: _Model,
    segs: Sequence[_Seg],
    robots: int,
    w_bound: Fraction,
    r_lo: Fraction,
    r_hi: Fraction,
) -> RCell | None:
    lp = _lp_cell(model, robots, float(w_bound), float(r_lo), float(r_hi))
    if lp is None:
        return None
    al, ka, la, z, _ = lp
    pieces = _clip(segs, 2 * r_hi)
    for back in (0.3, 0.6, 0.9):
        cell = RCell(
            r_lo,
            r_hi,
            _rat_down(al - back * z / (robots - 1), 9),
            _rat_down(ka, 9),
            _rat_up(la, 9) if la > 0 else _Q(0),
            r_hi,
            (),
        )
        if cell.phi(robots, w_bound, r_lo) <= 0 or cell.phi(robots, w_bound, r_hi) <= 0:
            continue
        parts = _cover_parts(pieces, cell)
        if parts is not None:
            return RCell(cell.r_lo, cell.r_hi, cell.alpha, cell.kappa, cell.lam, cell.c, parts)
    return None


def _r_step(
    model: _Model, segs: Sequence[_Seg], robots: int, w: WStep, r_from: Fraction
) -> tuple[tuple[RCell, ...], Fraction]:
    """Cells from ``r_from`` downwards while they certify; returns them and the lowest end."""
    cells: list[RCell] = []
    top = r_from
    width = r_from / 32
    floor = r_from / 2048
    while top > floor:
        lo = top - width
        if lo <= 0:
            break
        cell = _try_cell(model, segs, robots, w.w_bound, lo, top)
        if cell is not None:
            cells.append(cell)
            top = lo
            width = min(width * 2, r_from / 16)
        elif width > floor:
            width = width / 2
        else:
            break
    return tuple(cells), top


def certify_eventual(
    force: ExactForce, start: RadiusCertificate, *, max_stages: int = 4
) -> EventualCertificate:
    """Search and certify an eventual radius for ``start.robots`` robots.

    Parameters
    ----------
    force:
        The design: exact ``pieces`` and ``distance_exact``.
    start:
        A proved all-time certificate (:func:`fuzzynsb.bounds.farthest.certify_radius`).
    max_stages:
        Rounds of the bootstrap at most.

    Returns
    -------
    EventualCertificate
        ``status == "proved"`` only after :func:`check_eventual` accepted it.
    """
    n = start.robots
    if start.status != "proved" or start.bound_exact is None:
        return EventualCertificate(
            "not-proved", n, None, None, reason="the all-time bound R* is not proved"
        )
    pieces = force.pieces
    if pieces is None:
        return EventualCertificate(
            "not-proved", n, start.bound_exact, None, reason="no exact description of F"
        )
    segs = _segments(pieces, _Q(force.distance_exact))
    model = _Model(segs)
    stages: list[Stage] = []
    r = start.bound_exact
    for _ in range(max_stages):
        w = _w_step(model, segs, n, r)
        if w is None:
            break
        cells, low = _r_step(model, segs, n, w, r)
        if not cells and stages:
            break
        stages.append(Stage(r, w, cells, low))
        if low > r * _Q(995, 1000):
            break
        r = low
    if not stages:
        return EventualCertificate(
            "not-proved", n, start.bound_exact, None, reason="no sum-of-squares step certified"
        )
    last = stages[-1]
    bound = min(last.r_to, _sqrt_up(last.w.w_bound))
    usable = tuple(stages)
    cert = EventualCertificate("proved", n, start.bound_exact, bound, usable)
    if not check_eventual(cert, force, start):
        return EventualCertificate(
            "not-proved", n, start.bound_exact, None, reason="the exact re-check failed"
        )
    return cert
