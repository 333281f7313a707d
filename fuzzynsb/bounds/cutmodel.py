r"""The window model of the cut-balance bound: pair bounds, cut forms, centroid and count rows.

A cell :math:`[R_a, R_b]` with window width :math:`w` has :math:`K = \lceil 2R_b/w\rceil`
windows of depth below the farthest robot; :func:`pair_lower_bounds` bounds the cut term of a
pair of robots in two windows from below, exactly, from the design's pieces (Lemma T of
``docs/eventual.rst``, or the exact term for robots on a line), and :func:`cut_weights`,
:func:`combined_form`, :func:`cut_matrices` and :func:`model_rows` assemble the model that
:mod:`fuzzynsb.bounds.cutbalance` certifies empty. Pure exact arithmetic; imports
:mod:`fuzzynsb.bounds.certificate` and :func:`fuzzynsb.bounds.eventual.sqrt_up`.
"""

from __future__ import annotations

import bisect
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction

from fuzzynsb.bounds.certificate import ExactForce, PieceLike, piece_value, usable_pieces
from fuzzynsb.bounds.eventual import sqrt_up

__all__ = [
    "BandState",
    "CellShape",
    "Matrix",
    "band_states",
    "banded_pair_bounds",
    "combined_form",
    "cut_matrices",
    "cut_weights",
    "model_rows",
    "pair_lower_bounds",
]

_Q = Fraction
#: A rational matrix, row by row.
Matrix = tuple[tuple[Fraction, ...], ...]


@dataclass(frozen=True)
class CellShape:
    """A cell of farthest radii and the window width of its model.

    Attributes
    ----------
    r_lo, r_hi:
        The cell :math:`[R_a, R_b]`, :math:`0 < R_a \\le R_b`.
    width:
        The window width :math:`w > 0`.
    """

    r_lo: Fraction
    r_hi: Fraction
    width: Fraction

    @property
    def windows(self) -> int:
        """:math:`K = \\lceil 2R_b/w \\rceil`."""
        return math.ceil(2 * self.r_hi / self.width)


def _force_at(pieces: Sequence[PieceLike], u: Fraction) -> Fraction:
    if u <= pieces[0].lo:
        return piece_value(pieces[0], pieces[0].lo)
    for pc in pieces:
        if u <= pc.hi:
            return piece_value(pc, u)
    return piece_value(pieces[-1], pieces[-1].hi)


def _force_min(pieces: Sequence[PieceLike], d: Fraction, s1: Fraction, s2: Fraction) -> Fraction:
    """Exact :math:`\\min F(s - d)` over :math:`s \\in [s_1, s_2]`.

    Each piece is linear-fractional with a positive denominator, hence monotone, and F is
    constant outside the universe: the minimum is at an end or at a breakpoint inside.
    """
    us = {s1 - d, s2 - d}
    for pc in pieces:
        for b in (pc.lo, pc.hi):
            if s1 - d < b < s2 - d:
                us.add(b)
    return min(_force_at(pieces, u) for u in us)


def pair_lower_bounds(
    force: ExactForce, r_hi: Fraction, width: Fraction, *, line: bool = False
) -> dict[tuple[int, int], Fraction]:
    r"""Exact lower bounds :math:`C_{bc}` of the cut term of a pair in windows :math:`b < c`.

    A pair whose projected distance is :math:`\Delta` and whose distance is
    :math:`s \in [\Delta, \bar s_{bc}]` contributes :math:`g(s)\Delta` (:math:`g(s) =
    F(s-d)/s`) to a cut balance. For :math:`\Delta \in [p, q]` two lower bounds hold:

    * :math:`g(s)\Delta \ge \min(0, F(s - d))` (if :math:`g(s) < 0`, :math:`\Delta \le s`);
    * for :math:`p > 0`, :math:`g(s)\Delta \ge \min(p m, q m)`, :math:`m` a lower bound of
      :math:`g` on :math:`[p, \bar s_{bc}]`, found exactly on sub-intervals of width :math:`w/2`
      (:math:`F(s-d)/s \ge \min F / s_2` where :math:`\min F \ge 0`, else :math:`\min F/s_1`).

    Here :math:`\bar s_{bc}^2 = q^2 + (\rho_b + \rho_c)^2`, capped at :math:`2R_b`: a robot at
    depth :math:`\delta` lies within :math:`\rho = \sqrt{\delta(2R_b - \delta)}` of the
    farthest robot's axis (it is within :math:`R` of the centroid), and :math:`\rho_c` is the
    largest such value over window :math:`c` (:math:`\rho_0 = 0`), rounded up.

    :math:`C_{bc}` is the larger. With ``line`` (robots on a line, dimension 1) the distance
    *is* the projected distance, :math:`s = \Delta`, and the term is :math:`F(\Delta - d)`:
    :math:`C_{bc}` is its exact minimum over :math:`[p, q]`. Window 0 is depth 0; window
    :math:`c \ge 1` is depths :math:`[(c-1)w, \min(cw, 2R_b)]`, so :math:`[p, q] =
    [\max(lo_c - hi_b, 0), \min(hi_c - lo_b, 2R_b)]`. Keys are ``(b, c)`` for ``0 <= b < c <= K``.

    Examples
    --------
    >>> from fuzzynsb.fuzzy.design import load_design
    >>> C = pair_lower_bounds(load_design("examples/paper.yaml"), Fraction(20), Fraction(5))
    >>> C[(0, 1)], C[(0, 8)] > 0
    (Fraction(-1, 1), True)
    """
    grid = _SubIntervals(force, r_hi, width)
    lo, hi, room = grid.lo, grid.hi, grid.room
    spans = {
        (b, c): (max(lo[c] - hi[b], _Q(0)), min(hi[c] - lo[b], grid.top))
        for b in range(grid.windows + 1)
        for c in range(b + 1, grid.windows + 1)
    }
    if line:
        return {key: grid.force_min(p, q) for key, (p, q) in spans.items()}
    return {
        (b, c): grid.lower(p, q, p * p, q * q + (room[b] + room[c]) ** 2)
        for (b, c), (p, q) in spans.items()
    }


@dataclass(frozen=True)
class BandState:
    r"""A state of the banded model: a depth window and a band of lateral distances.

    Attributes
    ----------
    window:
        The depth window :math:`c` (0: the farthest robot itself).
    y_lo, y_hi:
        The band :math:`\lVert y\rVert \in [y_{lo}, y_{hi}]` of the distance from the
        farthest robot's axis (:math:`y_{hi} \le \rho_c`).
    """

    window: int
    y_lo: Fraction
    y_hi: Fraction


def band_states(r_hi: Fraction, width: Fraction, band: Fraction) -> tuple[BandState, ...]:
    r"""The states of the banded model of a cell, in depth order.

    State 0 is the farthest robot (window 0, on the axis); window :math:`c \ge 1` has the bands
    :math:`[kh, \min((k+1)h, \rho_c)]`, :math:`k = 0, 1, \dots` while :math:`kh < \rho_c`
    (:math:`\rho_c` as in :func:`pair_lower_bounds`), so its bands cover every lateral distance
    a robot at its depths can have.
    """
    if not band > 0:
        raise ValueError(f"band_states: band width {band} must be positive")
    top = 2 * r_hi
    k_max = math.ceil(top / width)
    out = [BandState(0, _Q(0), _Q(0))]
    for c in range(1, k_max + 1):
        room = _lateral_room(r_hi, (c - 1) * width, min(c * width, top))
        k = 0
        while k == 0 or k * band < room:
            out.append(BandState(c, k * band, min((k + 1) * band, room)))
            k += 1
    return tuple(out)


def banded_pair_bounds(
    force: ExactForce, r_hi: Fraction, width: Fraction, band: Fraction
) -> tuple[tuple[BandState, ...], dict[tuple[int, int], Fraction]]:
    r"""The states of the banded model and exact lower bounds of the cut term of a pair of
    robots in two states :math:`i, j` of windows :math:`b < c`.

    As :func:`pair_lower_bounds`, with the distance range narrowed by the bands: with
    :math:`y_i, y_j` the parts of :math:`e_i, e_j` across the farthest robot's axis,
    :math:`s^2 = \Delta^2 + \lVert y_i - y_j\rVert^2` and
    :math:`\bigl|\lVert y_i\rVert - \lVert y_j\rVert\bigr| \le \lVert y_i - y_j\rVert \le
    \lVert y_i\rVert + \lVert y_j\rVert`, so :math:`s^2 \ge p^2 + \gamma^2` (:math:`\gamma`
    the gap between the two bands, 0 if they overlap) and :math:`s^2 \le q^2 + (y_{hi,i} +
    y_{hi,j})^2`. Each bound is at least the window bound :math:`C_{bc}` (the same
    sub-intervals, fewer of them). Keys are ``(i, j)`` for states with ``window(i) <
    window(j)``.

    Examples
    --------
    >>> from fuzzynsb.fuzzy.design import load_design
    >>> wiggly = load_design("examples/wiggly.yaml")
    >>> states, B = banded_pair_bounds(wiggly, Fraction(15), Fraction(1), Fraction(3, 2))
    >>> C = pair_lower_bounds(wiggly, Fraction(15), Fraction(1))
    >>> len(states), all(B[i, j] >= C[states[i].window, states[j].window] for i, j in B)
    (259, True)
    """
    grid = _SubIntervals(force, r_hi, width)
    states = band_states(r_hi, width, band)
    lo, hi = grid.lo, grid.hi
    # many state pairs share their sub-intervals: each distinct start, end and bound once,
    # keyed by small integers (the bands, as ids of their distinct (y_lo, y_hi))
    band_id: dict[tuple[Fraction, Fraction], int] = {}
    ids = [band_id.setdefault((st.y_lo, st.y_hi), len(band_id)) for st in states]
    bands = list(band_id)
    of_window: list[list[int]] = [[] for _ in range(grid.windows + 1)]
    for i, st in enumerate(states):
        of_window[st.window].append(i)
    starts: dict[tuple[int, int, int], int] = {}
    ends: dict[tuple[int, int, int], int] = {}
    values: dict[tuple[int, int, int, int], Fraction] = {}
    span_id: dict[Fraction, int] = {}
    out: dict[tuple[int, int], Fraction] = {}
    for b, c in itertools.combinations(range(grid.windows + 1), 2):
        p, q = max(lo[c] - hi[b], _Q(0)), min(hi[c] - lo[b], grid.top)
        pid, qid = span_id.setdefault(p, len(span_id)), span_id.setdefault(q, len(span_id))
        for i in of_window[b]:
            yi = ids[i]
            for j in of_window[c]:
                yj = ids[j]
                k = starts.get((pid, yi, yj))
                if k is None:
                    (lo_i, hi_i), (lo_j, hi_j) = bands[yi], bands[yj]
                    gap = max(_Q(0), lo_j - hi_i, lo_i - hi_j)
                    k = starts[pid, yi, yj] = grid.start(p * p + gap * gap)
                e = ends.get((qid, yi, yj))
                if e is None:
                    wide = bands[yi][1] + bands[yj][1]
                    e = ends[qid, yi, yj] = grid.end(q * q + wide * wide)
                key = (pid, qid, k, e)
                val = values.get(key)
                if val is None:
                    val = values[key] = grid.bound(p, q, k, e)
                out[i, j] = val
    return states, out


class _SubIntervals:
    """The windows of a cell and the distance grid of sub-intervals of width :math:`w/2` on
    which :func:`pair_lower_bounds` and :func:`banded_pair_bounds` bound :math:`F` and
    :math:`g = F(s - d)/s` exactly."""

    def __init__(self, force: ExactForce, r_hi: Fraction, width: Fraction) -> None:
        got = usable_pieces(force)
        if isinstance(got, str):
            raise ValueError(got)
        self.pieces, self.d = got
        self.top = top = 2 * r_hi
        self.windows = k_max = math.ceil(top / width)
        self.lo = [_Q(0)] + [(c - 1) * width for c in range(1, k_max + 1)]
        self.hi = [_Q(0)] + [min(c * width, top) for c in range(1, k_max + 1)]
        self.room = [_lateral_room(r_hi, self.lo[c], self.hi[c]) for c in range(k_max + 1)]
        # sub-intervals [s_k, s_{k+1}] of width w/2 (the last one clipped at 2 R_b)
        step = width / 2
        grid = sorted({min(step * k, top) for k in range(2 * k_max + 1)})
        self.squares = [x * x for x in grid]
        subs = list(itertools.pairwise(grid))
        self.f_low = [_force_min(self.pieces, self.d, a, b) for a, b in subs]
        # g = F(s - d)/s >= min F / s_2 where min F >= 0, else min F / s_1; the first
        # sub-interval starts at s = 0, where g has no lower bound: its entry is a placeholder,
        # never read (m is needed only for p > 0, whose sub-intervals start at index 2 or later)
        self.g_low = [
            f / b if f >= 0 else f / a if a > 0 else f
            for (a, b), f in zip(subs, self.f_low, strict=True)
        ]
        self._runs: dict[int, tuple[list[Fraction], list[Fraction]]] = {}

    def force_min(self, p: Fraction, q: Fraction) -> Fraction:
        r"""Exact :math:`\min F(\Delta - d)` over :math:`\Delta \in [p, q]`."""
        return _force_min(self.pieces, self.d, p, q)

    def _running(self, k: int) -> tuple[list[Fraction], list[Fraction]]:
        """Minima of f_low and g_low over the sub-intervals k .. j, for every j >= k."""
        if k not in self._runs:
            fs, gs = [self.f_low[k]], [self.g_low[k]]
            for j in range(k + 1, len(self.f_low)):
                fs.append(min(fs[-1], self.f_low[j]))
                gs.append(min(gs[-1], self.g_low[j]))
            self._runs[k] = fs, gs
        return self._runs[k]

    def start(self, s_lo_sq: Fraction) -> int:
        """The sub-interval that holds :math:`s_{lo}` (the last one, beyond :math:`2R_b`)."""
        return min(bisect.bisect_right(self.squares, s_lo_sq) - 1, len(self.f_low) - 1)

    def end(self, s_hi_sq: Fraction) -> int:
        """The first grid point at or beyond :math:`s_{hi}`."""
        return bisect.bisect_left(self.squares, s_hi_sq)

    def bound(self, p: Fraction, q: Fraction, k: int, end: int) -> Fraction:
        """Lemma T's larger bound on the sub-intervals ``k .. end - 1`` (at least one)."""
        fs, gs = self._running(k)
        last = min(max(end, k + 1), len(self.f_low)) - 1 - k
        bound_a = min(_Q(0), fs[last])
        if p > 0:
            return max(bound_a, min(p * gs[last], q * gs[last]))
        return bound_a

    def lower(self, p: Fraction, q: Fraction, s_lo_sq: Fraction, s_hi_sq: Fraction) -> Fraction:
        r"""Lemma T's larger bound of :math:`g(s)\Delta` for :math:`\Delta \in [p, q]` and
        :math:`s^2 \in [s_{lo}^2, s_{hi}^2]` (:math:`s_{lo} \ge p`), on the sub-intervals
        that cover :math:`[s_{lo}, \min(s_{hi}, 2R_b)]`."""
        return self.bound(p, q, self.start(s_lo_sq), self.end(s_hi_sq))


def _lateral_room(r_hi: Fraction, lo: Fraction, hi: Fraction) -> Fraction:
    r"""A rational :math:`\ge \max_{\delta\in[lo, hi]} \sqrt{\delta(2R_b - \delta)}`: how
    far from the farthest robot's axis a robot at such a depth can be (0 at depth 0)."""
    x = min(max(r_hi, lo), hi)
    room = x * (2 * r_hi - x)
    return sqrt_up(room) if room > 0 else _Q(0)


def cut_weights(
    force: ExactForce, robots: int, r_hi: Fraction, width: Fraction, *, line: bool = False
) -> Matrix:
    r"""The pair weights :math:`S_{bc}` of the cut forms, one per pair of windows :math:`b < c`.

    :math:`S_{bc} = C_{bc}/2`, and :math:`C_{0c}/(2N)` for the farthest robot's row
    (:func:`pair_lower_bounds`); zero on and below the diagonal. Cut :math:`a` counts the pairs
    with :math:`b \le a < c`, so a combination of cuts with weights :math:`\lambda_a` is

    .. math::

       \sum_a \lambda_a M_a = S \circ (\Lambda_c - \Lambda_b) + \text{transpose},
       \qquad \Lambda_k = \sum_{a < k} \lambda_a,

    which :func:`combined_form` evaluates without forming the :math:`K` matrices.
    """
    C = pair_lower_bounds(force, r_hi, width, line=line)
    n = math.ceil(2 * r_hi / width) + 1
    half = _Q(1, 2)
    rows = [[_Q(0)] * n for _ in range(n)]
    for (b, c), val in C.items():
        rows[b][c] = val * (half / robots if b == 0 else half)
    return tuple(tuple(r) for r in rows)


def combined_form(weights: Matrix, lam: Sequence[Fraction]) -> list[list[Fraction]]:
    r""":math:`\sum_a \lambda_a M_a`, exactly, from :func:`cut_weights` (see there)."""
    n = len(weights)
    prefix = [_Q(0)]
    for x in lam:
        prefix.append(prefix[-1] + x)
    out = [[_Q(0)] * n for _ in range(n)]
    for b in range(n):
        row = weights[b]
        for c in range(b + 1, n):
            if row[c]:
                out[b][c] = out[c][b] = row[c] * (prefix[c] - prefix[b])
    return out


def cut_matrices(
    force: ExactForce, robots: int, cell: CellShape, *, line: bool = False
) -> tuple[list[Matrix], tuple[Fraction, ...], tuple[Fraction, ...]]:
    """The cut forms :math:`M_a`, the centroid row :math:`l` and the count row :math:`h`.

    Variables :math:`v = (1, \\nu_1, \\dots, \\nu_K)`: :math:`v^\\top M_a v` is the lower
    bound of cut :math:`a`'s balance divided by :math:`N^2` (the farthest robot's pairs carry
    the weight :math:`1/N`).
    """
    S = cut_weights(force, robots, cell.r_hi, cell.width, line=line)
    n = len(S)
    mats: list[Matrix] = []
    for a in range(n - 1):
        rows = [[_Q(0)] * n for _ in range(n)]
        for b in range(a + 1):
            for c in range(a + 1, n):
                rows[b][c] = rows[c][b] = S[b][c]
        mats.append(tuple(tuple(r) for r in rows))
    l_row, h_row = model_rows(robots, cell)
    return mats, l_row, h_row


def model_rows(robots: int, cell: CellShape) -> tuple[tuple[Fraction, ...], tuple[Fraction, ...]]:
    """The centroid row :math:`l` and the count row :math:`h` of a cell's model."""
    n = cell.windows + 1
    top = 2 * cell.r_hi
    l_row = (-cell.r_lo, *(min(c * cell.width, top) for c in range(1, n)))
    h_row = (_Q(-(robots - 1), robots), *([_Q(1)] * (n - 1)))
    return l_row, h_row
