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

The search lives in :mod:`fuzzynsb.bounds.eventual_search`; this module holds the
certificate and its checker, which knows nothing of how the numbers were found.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal, cast

from fuzzynsb.bounds.certificate import ExactForce, PieceLike, RadiusCertificate, usable_pieces
from fuzzynsb.bounds.polynomial import (
    Poly,
    bernstein_positive,
    poly_add,
    poly_mul,
    poly_scale,
    poly_trim,
    sturm_positive,
)
from fuzzynsb.bounds.vbound import VdotBound
from fuzzynsb.io.rational import q_list, q_or_none, q_text, read_list, read_q, read_q_or_none
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "ASSUMPTIONS",
    "CONDITIONS",
    "THEOREM",
    "BernsteinDecider",
    "EventualCertificate",
    "RCell",
    "SPart",
    "Segment",
    "Stage",
    "Start",
    "SturmDecider",
    "WStep",
    "check_eventual",
    "clip_segments",
    "explain_eventual",
    "part_failures",
    "segments_in_s",
    "sqrt_up",
    "start_radius",
    "w_poly",
]

Kind = Literal["left", "right", "vertex"]

THEOREM = "eventual radius: sum-of-squares / farthest-robot bootstrap (docs/eventual.rst)"

#: What the eventual theorem assumes of a solution, in words (reported with every bound).
ASSUMPTIONS: tuple[str, ...] = (
    "the solution exists for all t >= 0 with pairwise distinct positions",
    "the start of the bootstrap is proved for the same design and N: the all-time bound R* "
    "(checked), or the V-based statement sum |e_i|^2 <= B",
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
        The radius the bootstrap starts from: the all-time :math:`R^*`, or :math:`\sqrt{B}`
        rounded up from the V-based statement (:class:`~fuzzynsb.bounds.vbound.VdotBound`).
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
        """JSON-ready and lossless: every number of every stage, exact, as a string
        (:meth:`from_dict` reads it back; :meth:`summary` is the short form of reports)."""
        return {
            "status": self.status,
            "robots": self.robots,
            "start": q_or_none(self.start),
            "bound": q_or_none(self.bound),
            "stages": [_stage_dict(st) for st in self.stages],
            "reason": self.reason,
            "theorem": self.theorem,
            "assumptions": list(self.assumptions),
        }

    @classmethod
    def from_dict(
        cls, data: object, *, reader: Reader | None = None, path: KeyPath = ()
    ) -> EventualCertificate:
        """The certificate :meth:`to_dict` wrote; a malformed one raises ``reader.error``
        naming the key path (a plain :class:`~fuzzynsb.errors.InputError` without a reader)."""
        rd = reader or Reader()
        keys = ("status", "robots", "start", "bound", "stages", "reason", "theorem", "assumptions")
        m = rd.mapping(path, data, keys=keys, required=keys)
        status = rd.choice((*path, "status"), m["status"], ("proved", "not-proved"))
        stages = read_list(rd, (*path, "stages"), m["stages"], expected="a list of stages")
        notes = read_list(rd, (*path, "assumptions"), m["assumptions"], expected="strings")
        return cls(
            status="proved" if status == "proved" else "not-proved",
            robots=rd.integer((*path, "robots"), m["robots"], minimum=2),
            start=read_q_or_none(rd, (*path, "start"), m["start"]),
            bound=read_q_or_none(rd, (*path, "bound"), m["bound"]),
            stages=tuple(_read_stage(rd, (*path, "stages", i), st) for i, st in enumerate(stages)),
            reason=rd.string((*path, "reason"), m["reason"]),
            theorem=rd.string((*path, "theorem"), m["theorem"]),
            assumptions=tuple(rd.string((*path, "assumptions", i), a) for i, a in enumerate(notes)),
        )

    def summary(self) -> dict[str, object]:
        """JSON-ready summary for reports (numbers as floats, exact values as strings)."""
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


def _stage_dict(st: Stage) -> dict[str, object]:
    w = st.w
    return {
        "r_from": q_text(st.r_from),
        "w": q_list((w.span, w.a, w.b, w.w_bound)),
        "cells": [
            {
                "line": q_list((c.r_lo, c.r_hi, c.alpha, c.kappa, c.lam, c.c)),
                "parts": [[q_text(p.lo), q_text(p.hi), p.kind] for p in c.parts],
            }
            for c in st.cells
        ],
        "r_to": q_text(st.r_to),
    }


_KINDS: tuple[Kind, ...] = ("left", "right", "vertex")


def _read_stage(rd: Reader, path: KeyPath, value: object) -> Stage:
    """One stage of :func:`_stage_dict`: ``w`` is ``[span, a, b, w_bound]``, a cell's ``line``
    is ``[r_lo, r_hi, alpha, kappa, lam, c]``, a part is ``[lo, hi, kind]``."""
    keys = ("r_from", "w", "cells", "r_to")
    m = rd.mapping(path, value, keys=keys, required=keys)
    span, a, b, wb = _read_row(rd, (*path, "w"), m["w"], 4)
    cells = []
    for i, cv in enumerate(read_list(rd, (*path, "cells"), m["cells"])):
        cp = (*path, "cells", i)
        cm = rd.mapping(cp, cv, keys=("line", "parts"), required=("line", "parts"))
        r_lo, r_hi, al, ka, lam, c = _read_row(rd, (*cp, "line"), cm["line"], 6)
        parts = []
        for j, pv in enumerate(read_list(rd, (*cp, "parts"), cm["parts"])):
            pp = (*cp, "parts", j)
            row = read_list(rd, pp, pv, expected="[lo, hi, kind]")
            if len(row) != 3:
                raise rd.fail(pp, f"got {len(row)} items", "[lo, hi, kind]")
            kind = rd.choice((*pp, 2), row[2], _KINDS)
            lo, hi = read_q(rd, (*pp, 0), row[0]), read_q(rd, (*pp, 1), row[1])
            parts.append(SPart(lo, hi, cast(Kind, kind)))
        cells.append(RCell(r_lo, r_hi, al, ka, lam, c, tuple(parts)))
    return Stage(
        r_from=read_q(rd, (*path, "r_from"), m["r_from"]),
        w=WStep(span, a, b, wb),
        cells=tuple(cells),
        r_to=read_q(rd, (*path, "r_to"), m["r_to"]),
    )


def _read_row(rd: Reader, path: KeyPath, value: object, length: int) -> tuple[Fraction, ...]:
    row = read_list(rd, path, value, expected=f"a list of {length} rationals")
    if len(row) != length:
        raise rd.fail(path, f"got {len(row)} numbers", f"a list of {length} rationals")
    return tuple(read_q(rd, (*path, i), v) for i, v in enumerate(row))


# --------------------------------------------------------------------------- F in s


@dataclass(frozen=True)
class Segment:
    """``F(s - d) = num(s)/den(s)``, ``den > 0``, on ``[lo, hi]`` (``hi`` None: unbounded)."""

    lo: Fraction
    hi: Fraction | None
    num: Poly
    den: Poly


def segments_in_s(pieces: Sequence[PieceLike], d: Fraction) -> tuple[Segment, ...]:
    first, last = pieces[0], pieces[-1]
    segs: list[Segment] = []
    if first.lo + d > 0:
        v = (first.p * first.lo + first.q) / (first.r * first.lo + first.s)
        segs.append(Segment(_Q(0), first.lo + d, (v,), (_Q(1),)))
    for pc in pieces:
        a, b = max(pc.lo + d, _Q(0)), pc.hi + d
        if b > a:
            num = poly_trim((pc.q - pc.p * d, pc.p))
            den = poly_trim((pc.s - pc.r * d, pc.r))
            segs.append(Segment(a, b, num, den))
    v = (last.p * last.hi + last.q) / (last.r * last.hi + last.s)
    segs.append(Segment(max(last.hi + d, _Q(0)), None, (v,), (_Q(1),)))
    return tuple(segs)


def clip_segments(
    segs: Sequence[Segment], top: Fraction
) -> list[tuple[Fraction, Fraction, Segment]]:
    out = []
    for sg in segs:
        hi = top if sg.hi is None else min(sg.hi, top)
        if hi > sg.lo:
            out.append((sg.lo, hi, sg))
    return out


def _seg_of(segs: Sequence[Segment], lo: Fraction, hi: Fraction) -> Segment | None:
    """The segment that contains ``[lo, hi]`` (``None`` if it straddles a breakpoint)."""
    for sg in segs:
        if sg.lo <= lo and (sg.hi is None or hi <= sg.hi):
            return sg
    return None


_S: Poly = (_Q(0), _Q(1))  # the polynomial s


def w_poly(sg: Segment, a: Fraction, b: Fraction) -> Poly:
    """``(b - a s^2) den + s num``: positive iff ``s F(s-d) > a s^2 - b`` (``den > 0``)."""
    return poly_add(poly_mul((b, _Q(0), -a), sg.den), poly_mul(_S, sg.num))


def _cell_polys(sg: Segment, cell: RCell, kind: Kind) -> tuple[Poly, Poly, Poly]:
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


class BernsteinDecider:
    """Sufficient exact positivity (Bernstein subdivision): used by the search."""

    @staticmethod
    def positive(p: Poly, lo: Fraction, hi: Fraction) -> bool:
        return bernstein_positive(p, lo, hi, max_depth=24)


class SturmDecider:
    """Complete exact positivity (Sturm sequences): used by the checker."""

    @staticmethod
    def positive(p: Poly, lo: Fraction, hi: Fraction) -> bool:
        return sturm_positive(p, lo, hi)


def part_failures(
    sg: Segment, cell: RCell, part: SPart, decide: type[BernsteinDecider] | type[SturmDecider]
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

#: What the bootstrap may start from: a proved all-time certificate, or the V-based statement.
Start = RadiusCertificate | VdotBound


def start_radius(start: Start) -> Fraction | None:
    r"""The eventual radius a start gives: :math:`R^*`, or :math:`\sqrt{B}` rounded up strictly."""
    if start.status != "proved":
        return None
    if isinstance(start, RadiusCertificate):
        return start.bound_exact
    return None if start.bound_sum_sq is None else sqrt_up(start.bound_sum_sq)


def _start_ok(cert: EventualCertificate, start: Start) -> bool:
    if start.status != "proved" or start.robots != cert.robots or cert.start is None:
        return False
    if isinstance(start, RadiusCertificate):
        return start.bound_exact == cert.start
    # eventually W <= B + eps for every eps > 0, and R^2 <= W: any R0 with R0^2 > B holds
    return start.bound_sum_sq is not None and cert.start > 0 and cert.start**2 > start.bound_sum_sq


#: Every condition :func:`explain_eventual` checks, by the name it reports.
CONDITIONS: tuple[str, ...] = (
    "force",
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


def check_eventual(cert: EventualCertificate, force: ExactForce, start: Start) -> bool:
    """Re-check every inequality of ``cert`` exactly (Sturm sequences), from its numbers alone.

    Parameters
    ----------
    cert:
        From :func:`certify_eventual`.
    force:
        The design (exact ``pieces`` and ``distance_exact``).
    start:
        What it starts from: a proved all-time certificate whose radius is ``cert.start``
        (checked by the caller with :func:`fuzzynsb.bounds.check.check_certificate`), or a
        proved V-based statement with :math:`B < \text{cert.start}^2`.

    Returns
    -------
    bool
        ``True`` iff the certificate proves ``limsup R <= cert.bound``
        (:func:`explain_eventual` finds nothing wrong).
    """
    return cert.status == "proved" and not explain_eventual(cert, force, start)


def explain_eventual(cert: EventualCertificate, force: ExactForce, start: Start) -> tuple[str, ...]:
    """The names (from :data:`CONDITIONS`) of the conditions ``cert`` fails; empty if none.

    ``force`` first: the pieces must be usable
    (:func:`~fuzzynsb.bounds.certificate.usable_pieces`: contiguous, continuous, positive
    denominators), since every inequality below is multiplied through by a denominator.
    """
    usable = usable_pieces(force)
    if isinstance(usable, str):
        return ("force",)
    pieces, d = usable
    if cert.start is None or cert.bound is None or not cert.stages:
        return ("start",)
    fails: set[str] = set()
    if not _start_ok(cert, start):
        fails.add("start")
    segs = segments_in_s(pieces, d)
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


def _w_failures(w: WStep, segs: Sequence[Segment], robots: int, r_from: Fraction) -> set[str]:
    fails = set()
    if w.span != 2 * r_from:
        fails.add("w-span")
    if w.a <= 0 or w.b <= 0:
        fails.add("w-sign")
        return fails
    if w.w_bound != w.b * (robots - 1) / (2 * w.a):
        fails.add("w-bound")
    if not all(
        SturmDecider.positive(w_poly(sg, w.a, w.b), lo, hi)
        for lo, hi, sg in clip_segments(segs, w.span)
    ):
        fails.add("w-poly")
    return fails


def _cell_failures(st: Stage, segs: Sequence[Segment], robots: int) -> set[str]:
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


def _parts_failures(cell: RCell, segs: Sequence[Segment]) -> set[str]:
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
        fails.update(part_failures(sg, cell, part, SturmDecider))
    return fails


def sqrt_up(x: Fraction) -> Fraction:
    """A rational ``r > sqrt(x)``, about 12 significant digits (exact check: ``r * r > x``)."""
    r = Fraction(math.sqrt(float(x)) * (1 + 1e-12)).limit_denominator(10**12)
    while r * r <= x:
        r = r * (1 + Fraction(1, 10**9))
    return r
