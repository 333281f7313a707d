r"""A certified lower envelope of a centroid design's force, in exact rational arithmetic.

A design with ``defuzzify: centroid`` (scikit-fuzzy's Mamdani engine on sampled universes,
:mod:`fuzzynsb.fuzzy.centroid`) has no closed rational form, but every bound of
:mod:`fuzzynsb.bounds` uses :math:`F` only through lower bounds (``docs/eventual.rst``,
Lemma M): a certificate proved for a function :math:`F_\ell \le F` holds for :math:`F`. This
module builds such an :math:`F_\ell` and checks it.

**Lemma E (the band).** Let :math:`[u_1, u_2]` lie in the input universe. Every cut
:math:`c_l(u) = \max_{k \to l} \mu_k(u)` (input memberships interpolated linearly between
their samples) lies in :math:`[c_l^-, c_l^+]` for :math:`u \in [u_1, u_2]`, with
:math:`c_l^-` the largest over the rules of :math:`l` of the least sample-or-end value of
:math:`\mu_k` on :math:`[u_1, u_2]` and :math:`c_l^+` the largest greatest one. On an output
segment :math:`[y_n, y_{n+1}]` each output set :math:`T_l` is linear, so the value
:math:`\max_l \min(c_l, T_l(z))` at every node scikit-fuzzy places in the segment lies in

.. math::

   [A_n, B_n] = \Bigl[\max_l \min\bigl(c_l^-, \min(T_{l,n}, T_{l,n+1})\bigr),\
                     \max_l \min\bigl(c_l^+, \max(T_{l,n}, T_{l,n+1})\bigr)\Bigr],

and so does the piecewise-linear interpolant :math:`G` through the nodes. If
:math:`\sum_n A_n (y_{n+1} - y_n) > \varepsilon = 2^{-52}` (then the area exceeds
:math:`\varepsilon` and :math:`F = \int zG/\int G`) and

.. math::

   \Phi(m) = \sum_n \Bigl(A_n \int_{y_n}^{y_{n+1}} (z - m)^+\,dz
             - B_n \int_{y_n}^{y_{n+1}} (m - z)^+\,dz\Bigr) \ge 0,

then :math:`\int (z - m) G \ge \Phi(m) \ge 0`, so :math:`F(u) \ge m` on :math:`[u_1, u_2]`.

:func:`lower_envelope` cuts the universe into intervals of a few input cells, finds the
largest :math:`m_j` with :math:`\Phi(m_j) \ge 0` in floats, rounds it down to a short rational
and keeps it only if the exact check passes; :math:`F_\ell` is a continuous piecewise-linear
function at most :math:`m_j` on every interval :math:`j` (chords through
:math:`\min(m_{j-1}, m_j)` at chosen nodes, each within a tolerance of those values, so that
a few dozen pieces do), constant outside the universe like :math:`F`.
:func:`envelope_failures` re-derives everything from the design's samples. The samples are
the floats scikit-fuzzy is handed, taken as exact binary rationals; the statement is about
the exact value of scikit-fuzzy's algorithm on them (floating-point evaluation differs from it
by rounding, as for every design). Pure exact arithmetic and numpy; no I/O.

Examples
--------
>>> from fuzzynsb.fuzzy.design import load_design
>>> design = load_design("examples/gaussian.yaml")
>>> env = lower_envelope(design)
>>> len(env.nodes) - 1, len(env.pieces) < 100, envelope_failures(env, design)
(600, True, set())
>>> bool(env.force_exact(Fraction(5)) <= design.force(5.0))
True
"""

from __future__ import annotations

import bisect
import functools
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.fuzzy.centroid import CentroidSystem
from fuzzynsb.fuzzy.design import Design, Piece, centroid_system
from fuzzynsb.io.rational import read_list, read_q, read_q_list
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "CELLS_PER_INTERVAL",
    "EPSILON",
    "TOLERANCE",
    "ExactSystem",
    "LowerEnvelope",
    "envelope_failures",
    "exact_system",
    "interval_bound",
    "interval_floor",
    "lower_envelope",
]

_Q = Fraction
FloatArray = NDArray[np.float64]

#: scikit-fuzzy's floor on the area in the centroid's denominator, :math:`2^{-52}`.
EPSILON = _Q(1, 2**52)

#: How far below the floors :func:`lower_envelope`'s chords may pass.
TOLERANCE = _Q(1, 250)

#: Input cells per interval of :func:`lower_envelope` (one: the envelope follows F closely).
CELLS_PER_INTERVAL = 1


@dataclass(frozen=True)
class LowerEnvelope:
    r"""A continuous piecewise-linear :math:`F_\ell \le F`, certified on intervals.

    Satisfies :class:`~fuzzynsb.bounds.certificate.ExactForce`, so every certificate of
    :mod:`fuzzynsb.bounds` can be built and checked on it.

    Attributes
    ----------
    nodes:
        Input nodes :math:`u_0 < \dots < u_J`, from one end of the universe to the other.
    floors:
        :math:`m_j`: :math:`F \ge m_j` on :math:`[u_j, u_{j+1}]` (Lemma E), one per interval.
    knots:
        Indices :math:`0 = k_0 < \dots < k_P = J` of the nodes where :math:`F_\ell` bends.
    values:
        :math:`F_\ell(u_{k_i})`; between knots :math:`F_\ell` is affine, and it is at most
        :math:`m_j` at both ends of every interval :math:`j` (so on all of it).
    distance_exact:
        :math:`d` of the design.
    """

    nodes: tuple[Fraction, ...]
    floors: tuple[Fraction, ...]
    knots: tuple[int, ...]
    values: tuple[Fraction, ...]
    distance_exact: Fraction

    @functools.cached_property
    def pieces(self) -> tuple[Piece, ...]:
        r"""The affine pieces of :math:`F_\ell`, one per pair of consecutive knots."""
        out = []
        for (i, j), (a, b) in zip(
            itertools.pairwise(self.knots), itertools.pairwise(self.values), strict=True
        ):
            lo, hi = self.nodes[i], self.nodes[j]
            slope = (b - a) / (hi - lo)
            out.append(Piece(lo, hi, slope, a - slope * lo, _Q(0), _Q(1)))
        return tuple(out)

    def force_exact(self, u: Fraction) -> Fraction:
        r""":math:`F_\ell(u)`, exactly (constant outside the universe)."""
        x = min(max(u, self.nodes[0]), self.nodes[-1])
        for pc in self.pieces:
            if pc.lo <= x <= pc.hi:
                return pc(x)
        raise ValueError(f"u = {u} outside the nodes")  # pragma: no cover

    def to_dict(self) -> dict[str, object]:
        """JSON-ready, exact: every rational as a string (:meth:`from_dict` reads it back)."""
        return {
            "nodes": [str(x) for x in self.nodes],
            "floors": [str(x) for x in self.floors],
            "knots": list(self.knots),
            "values": [str(x) for x in self.values],
            "distance_exact": str(self.distance_exact),
        }

    @classmethod
    def from_dict(
        cls, data: Any, *, reader: Reader | None = None, path: KeyPath = ()
    ) -> LowerEnvelope:
        """The envelope :meth:`to_dict` wrote (check it with :func:`envelope_failures`); a
        malformed one raises ``reader.error`` naming the key path."""
        rd = reader or Reader()
        keys = ("nodes", "floors", "knots", "values", "distance_exact")
        m = rd.mapping(path, data, keys=keys, required=keys)
        knots = read_list(rd, (*path, "knots"), m["knots"], expected="a list of integers")
        return cls(
            nodes=read_q_list(rd, (*path, "nodes"), m["nodes"]),
            floors=read_q_list(rd, (*path, "floors"), m["floors"]),
            knots=tuple(rd.integer((*path, "knots", i), k, minimum=0) for i, k in enumerate(knots)),
            values=read_q_list(rd, (*path, "values"), m["values"]),
            distance_exact=read_q(rd, (*path, "distance_exact"), m["distance_exact"]),
        )

    def gap(self, design: Design, *, samples: int = 20_001) -> float:
        r"""The largest :math:`F - F_\ell` on an even grid of the universe (a measurement)."""
        u = np.linspace(float(self.nodes[0]), float(self.nodes[-1]), samples)
        knots_u = [float(self.nodes[k]) for k in self.knots]
        lo = np.interp(u, knots_u, [float(v) for v in self.values])
        return float(np.max(design.force(u) - lo))


@dataclass(frozen=True)
class ExactSystem:
    """A sampled system (:class:`~fuzzynsb.fuzzy.centroid.CentroidSystem`) in exact rationals.

    Built by :func:`exact_system`; every float sample is taken as the binary rational it is.
    """

    x: tuple[Fraction, ...]
    mu: tuple[tuple[Fraction, ...], ...]
    rule: tuple[int, ...]
    y: tuple[Fraction, ...]
    t_lo: tuple[tuple[Fraction, ...], ...]  # per term, per output segment: min of the ends
    t_hi: tuple[tuple[Fraction, ...], ...]


def exact_system(system: CentroidSystem) -> ExactSystem:
    """The samples of ``system`` as exact rationals (each float exactly)."""

    def q(row: FloatArray) -> tuple[Fraction, ...]:
        return tuple(_Q(float(v)) for v in row)

    t = [q(row) for row in np.asarray(system.output_mfs, dtype=float)]
    return ExactSystem(
        x=q(np.asarray(system.input_universe, dtype=float)),
        mu=tuple(q(row) for row in np.asarray(system.input_mfs, dtype=float)),
        rule=tuple(system.rule_output),
        y=q(np.asarray(system.output_universe, dtype=float)),
        t_lo=tuple(tuple(min(a, b) for a, b in itertools.pairwise(r)) for r in t),
        t_hi=tuple(tuple(max(a, b) for a, b in itertools.pairwise(r)) for r in t),
    )


def _membership_at(x: Sequence[Fraction], row: Sequence[Fraction], u: Fraction) -> Fraction:
    """``np.interp(u, x, row)`` exactly, for ``u`` in ``[x[0], x[-1]]``."""
    lo = min(max(bisect.bisect_right(x, u) - 1, 0), len(x) - 2)
    hi = lo + 1
    return row[lo] + (row[hi] - row[lo]) * (u - x[lo]) / (x[hi] - x[lo])


def _band(ex: ExactSystem, u1: Fraction, u2: Fraction) -> tuple[list[Fraction], list[Fraction]]:
    """``(A_n, B_n)`` of Lemma E for ``u`` in ``[u1, u2]``."""
    n_terms = len(ex.t_lo)
    c_lo = [_Q(0)] * n_terms
    c_hi = [_Q(0)] * n_terms
    inner = range(bisect.bisect_right(ex.x, u1), bisect.bisect_left(ex.x, u2))
    for k, row in enumerate(ex.mu):
        vals = [_membership_at(ex.x, row, u1), _membership_at(ex.x, row, u2)]
        vals += [row[i] for i in inner]
        l_k = ex.rule[k]
        c_lo[l_k] = max(c_lo[l_k], min(vals))
        c_hi[l_k] = max(c_hi[l_k], max(vals))
    segs = len(ex.y) - 1
    a = [max(min(c_lo[i], ex.t_lo[i][n]) for i in range(n_terms)) for n in range(segs)]
    b = [max(min(c_hi[i], ex.t_hi[i][n]) for i in range(n_terms)) for n in range(segs)]
    return a, b


def _phi(
    y: Sequence[Fraction], a: Sequence[Fraction], b: Sequence[Fraction], m: Fraction
) -> Fraction:
    r""":math:`\Phi(m)` of Lemma E, exactly."""
    total = _Q(0)
    for n in range(len(y) - 1):
        y0, y1 = y[n], y[n + 1]
        if y0 >= m:  # (z - m)^+ on the whole segment
            total += a[n] * ((y1 - m) ** 2 - (y0 - m) ** 2) / 2
        elif y1 <= m:  # (m - z)^+ on the whole segment
            total -= b[n] * ((m - y0) ** 2 - (m - y1) ** 2) / 2
        else:
            total += a[n] * (y1 - m) ** 2 / 2 - b[n] * (m - y0) ** 2 / 2
    return total


def interval_bound(ex: ExactSystem, u1: Fraction, u2: Fraction, m: Fraction) -> set[str]:
    """Conditions of Lemma E that fail for ``F >= m`` on ``[u1, u2]`` (empty: it holds).

    ``mass`` (the band's least area exceeds :data:`EPSILON`) and ``band``
    (:math:`\\Phi(m) \\ge 0`).
    """
    a, b = _band(ex, u1, u2)
    bad: set[str] = set()
    if sum((an * (ex.y[n + 1] - ex.y[n]) for n, an in enumerate(a)), _Q(0)) <= EPSILON:
        bad.add("mass")
    if _phi(ex.y, a, b, m) < 0:
        bad.add("band")
    return bad


def _float_floor(ex: ExactSystem, u1: Fraction, u2: Fraction) -> float:
    """The largest ``m`` with ``Phi(m) >= 0``, by bisection in floats."""
    a_q, b_q = _band(ex, u1, u2)
    a = np.array([float(v) for v in a_q])
    b = np.array([float(v) for v in b_q])
    y = np.array([float(v) for v in ex.y])
    y0, y1 = y[:-1], y[1:]
    lo, hi = float(y[0]), float(y[-1])
    for _ in range(60):
        m = (lo + hi) / 2
        pos = ((np.maximum(y1, m) - m) ** 2 - (np.maximum(y0, m) - m) ** 2) / 2
        neg = ((m - np.minimum(y0, m)) ** 2 - (m - np.minimum(y1, m)) ** 2) / 2
        if float(a @ pos - b @ neg) >= 0:
            lo = m
        else:
            hi = m
    return lo


def _round_down(x: float, digits: int = 6) -> Fraction:
    scale = 10**digits
    return _Q(math.floor(x * scale), scale)


def interval_floor(ex: ExactSystem, u1: Fraction, u2: Fraction) -> Fraction:
    """A certified :math:`m` with :math:`F \\ge m` on ``[u1, u2]`` (Lemma E).

    The float root of :math:`\\Phi`, rounded down to six decimals, lowered until the exact
    check (:func:`interval_bound`) passes.

    Raises
    ------
    ValueError
        If the band's least area is not above :data:`EPSILON` (the output set may be empty).
    """
    m = _round_down(_float_floor(ex, u1, u2) - 1e-9)
    for _ in range(8):
        got = interval_bound(ex, u1, u2, m)
        if "mass" in got:
            raise ValueError(
                f"interval_floor: on [{float(u1)}, {float(u2)}] the output set may be empty"
            )
        if not got:
            return m
        m -= _Q(1, 10**5)
    raise ValueError(  # pragma: no cover - the float root is never this far off
        f"interval_floor: no floor certified on [{float(u1)}, {float(u2)}]"
    )


def _intervals(ex: ExactSystem, cells: int) -> tuple[Fraction, ...]:
    nodes = list(ex.x[::cells])
    if nodes[-1] != ex.x[-1]:
        nodes.append(ex.x[-1])
    return tuple(nodes)


def _node_values(floors: Sequence[Fraction]) -> list[Fraction]:
    r""":math:`\min(m_{j-1}, m_j)` at node :math:`j` (the end nodes take their one floor)."""
    return [floors[0], *(min(a, b) for a, b in itertools.pairwise(floors)), floors[-1]]


def _knots(
    nodes: Sequence[Fraction], floors: Sequence[Fraction], tol: Fraction
) -> tuple[tuple[int, ...], tuple[Fraction, ...]]:
    """Greedy knots and the envelope's values there: the chords through the node values less
    ``tol/2`` stay below the node values and within ``tol`` of them."""
    g = _node_values(floors)
    f = [v - tol / 2 for v in g]
    knots = [0]
    a = 0
    last = len(nodes) - 1
    while a < last:
        b = a + 1
        while b < last:
            nxt = b + 1
            slope = (f[nxt] - f[a]) / (nodes[nxt] - nodes[a])
            chord = [f[a] + slope * (nodes[i] - nodes[a]) for i in range(a + 1, nxt)]
            if any(
                c > g[i] or c < g[i] - tol for c, i in zip(chord, range(a + 1, nxt), strict=True)
            ):
                break
            b = nxt
        knots.append(b)
        a = b
    return tuple(knots), tuple(f[k] for k in knots)


def lower_envelope(
    design: Design, *, cells: int = CELLS_PER_INTERVAL, tol: Fraction = TOLERANCE
) -> LowerEnvelope:
    """The certified lower envelope of a ``defuzzify: centroid`` design's force.

    Parameters
    ----------
    design:
        A centroid design.
    cells:
        Input cells per interval (``>= 1``): fewer is tighter.
    tol:
        How far below the intervals' floors a chord between knots may pass (``> 0``): smaller
        is tighter and gives more pieces (and slower certificates).

    Raises
    ------
    ValueError
        If the design is not a centroid design, or some interval has no certified floor
        (:func:`interval_floor`).
    """
    if design.spec.defuzzify != "centroid":
        raise ValueError("lower_envelope: the design's defuzzify is not centroid")
    if cells < 1 or tol <= 0:
        raise ValueError(f"lower_envelope: cells = {cells}, tol = {tol}; expected >= 1, > 0")
    ex = exact_system(centroid_system(design.spec))
    nodes = _intervals(ex, cells)
    floors = [interval_floor(ex, u1, u2) for u1, u2 in itertools.pairwise(nodes)]
    knots, values = _knots(nodes, floors, tol)
    return LowerEnvelope(nodes, tuple(floors), knots, values, design.distance_exact)


def envelope_failures(env: LowerEnvelope, design: Design) -> set[str]:
    r"""Names of the conditions ``env`` fails as a lower envelope of ``design`` (empty: none).

    ``kind`` (a centroid design, the same :math:`d`), ``cover`` (the nodes increase from one
    end of the input universe to the other, one floor per interval; the knots increase from
    the first node to the last, one value each), ``below`` (:math:`F_\ell` is at most the
    floor at both ends of every interval), and per interval the
    conditions of :func:`interval_bound` (``mass``, ``band``), re-derived from the design's
    samples.
    """
    if design.spec.defuzzify != "centroid" or env.distance_exact != design.distance_exact:
        return {"kind"}
    ex = exact_system(centroid_system(design.spec))
    nodes = env.nodes
    if (
        len(nodes) < 2
        or nodes[0] != ex.x[0]
        or nodes[-1] != ex.x[-1]
        or any(not a < b for a, b in itertools.pairwise(nodes))
        or len(env.floors) != len(nodes) - 1
        or len(env.knots) < 2
        or len(env.values) != len(env.knots)
        or env.knots[0] != 0
        or env.knots[-1] != len(nodes) - 1
        or any(not a < b for a, b in itertools.pairwise(env.knots))
    ):
        return {"cover"}
    bad: set[str] = set()
    for (i, j), (a, b) in zip(
        itertools.pairwise(env.knots), itertools.pairwise(env.values), strict=True
    ):
        slope = (b - a) / (nodes[j] - nodes[i])
        at = [a + slope * (nodes[k] - nodes[i]) for k in range(i, j + 1)]
        # affine between knots, so below the floor at both ends of an interval is below on it
        if any(at[k - i] > env.floors[k] or at[k - i + 1] > env.floors[k] for k in range(i, j)):
            bad.add("below")
            break
    for u1, u2, m in zip(nodes, nodes[1:], env.floors, strict=False):
        bad |= interval_bound(ex, u1, u2, m)
    return bad
