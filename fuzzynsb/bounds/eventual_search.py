r"""Search for an eventual-radius certificate (:mod:`fuzzynsb.bounds.eventual`).

Floats find the numbers: a one-variable scan for the sum-of-squares step and, per radius
cell, a linear programme (scipy's HiGHS) over the minorant
:math:`\alpha + \kappa t - \lambda (c - t)^2` on a grid of the feasible set. They are then
rounded to short rationals, proved with exact Bernstein subdivision, and the whole
certificate is re-checked by :func:`~fuzzynsb.bounds.eventual.check_eventual` (Sturm sequences)
before ``"proved"`` is reported.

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

import math
from collections.abc import Sequence
from fractions import Fraction

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.bounds.certificate import ExactForce, RadiusCertificate
from fuzzynsb.bounds.eventual import (
    BernsteinDecider,
    EventualCertificate,
    Kind,
    RCell,
    Segment,
    SPart,
    Stage,
    Start,
    WStep,
    check_eventual,
    clip_segments,
    part_failures,
    segments_in_s,
    sqrt_up,
    start_radius,
    w_poly,
)
from fuzzynsb.bounds.polynomial import short_rational

__all__ = ["certify_eventual"]

FloatArray = NDArray[np.float64]
_Q = Fraction


class _Model:
    """Float evaluation of ``F(s - d)`` on grids, for the search only (never for proofs)."""

    def __init__(self, segs: Sequence[Segment]) -> None:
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


def _w_step(model: _Model, segs: Sequence[Segment], robots: int, r_from: Fraction) -> WStep | None:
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
    a = short_rational(best[1], up=False, digits=8)
    if a <= 0:
        return None
    b_float = float(np.max(float(a) * s * s - phi))
    for slack in (1e-9, 1e-6, 1e-4, 1e-2, 1e-1):
        b = short_rational(
            max(b_float, 0.0) * (1 + slack) + slack * max(1.0, abs(b_float)), up=True
        )
        if b <= 0:
            continue
        if all(
            BernsteinDecider.positive(w_poly(sg, a, b), lo, hi)
            for lo, hi, sg in clip_segments(segs, span)
        ):
            return WStep(span, a, b, b * (robots - 1) / (2 * a))
    return None


def _lp_cell(
    model: _Model, robots: int, w_bound: float, r_lo: float, r_hi: float
) -> tuple[float, float, float, float] | None:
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
    return al, ka, la, z


def _cover_parts(
    sg_list: list[tuple[Fraction, Fraction, Segment]], cell: RCell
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
                if not part_failures(sg, cell, part, BernsteinDecider):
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
    segs: Sequence[Segment],
    robots: int,
    w_bound: Fraction,
    r_lo: Fraction,
    r_hi: Fraction,
) -> RCell | None:
    lp = _lp_cell(model, robots, float(w_bound), float(r_lo), float(r_hi))
    if lp is None:
        return None
    al, ka, la, z = lp
    pieces = clip_segments(segs, 2 * r_hi)
    for back in (0.3, 0.6, 0.9):
        cell = RCell(
            r_lo,
            r_hi,
            short_rational(al - back * z / (robots - 1), up=False, digits=9),
            short_rational(ka, up=False, digits=9),
            short_rational(la, up=True, digits=9) if la > 0 else _Q(0),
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
    model: _Model, segs: Sequence[Segment], robots: int, w: WStep, r_from: Fraction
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
    force: ExactForce, start: Start, *, max_stages: int = 8
) -> EventualCertificate:
    """Search and certify an eventual radius for ``start.robots`` robots.

    Parameters
    ----------
    force:
        The design: exact ``pieces`` and ``distance_exact``.
    start:
        A proved all-time certificate (:func:`fuzzynsb.bounds.farthest.certify_radius`, checked
        by :func:`fuzzynsb.bounds.check.check_certificate`) or a proved V-based statement
        (:func:`fuzzynsb.bounds.vbound.vdot_sum_sq_bound`).
    max_stages:
        Rounds of the bootstrap at most (the search also stops when a round lowers the
        radius by less than 0.5 %; only the weak-attraction designs use more than four).

    Returns
    -------
    EventualCertificate
        ``status == "proved"`` only after :func:`check_eventual` accepted it.
    """
    n = start.robots
    r0 = start_radius(start)
    if r0 is None:
        what = "the all-time bound R*" if isinstance(start, RadiusCertificate) else "the V bound"
        return EventualCertificate("not-proved", n, None, None, reason=f"{what} is not proved")
    pieces = force.pieces
    if pieces is None:
        return EventualCertificate("not-proved", n, r0, None, reason="no exact description of F")
    segs = segments_in_s(pieces, _Q(force.distance_exact))
    model = _Model(segs)
    stages: list[Stage] = []
    r = r0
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
            "not-proved", n, r0, None, reason="no sum-of-squares step certified"
        )
    last = stages[-1]
    bound = min(last.r_to, sqrt_up(last.w.w_bound))
    usable = tuple(stages)
    cert = EventualCertificate("proved", n, r0, bound, usable)
    if not check_eventual(cert, force, start):
        return EventualCertificate("not-proved", n, r0, None, reason="the exact re-check failed")
    return cert
