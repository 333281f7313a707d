"""Vectorised replica of scikit-fuzzy 0.5.0's Mamdani inference with centroid defuzzification.

A single-input, single-output Mamdani system is described, as scikit-fuzzy sees it, by
membership functions *sampled* on two discrete universes (:class:`CentroidSystem`).
:func:`compile_centroid` turns it into an evaluator ``F(u)`` for numpy arrays of any shape that
reproduces ``skfuzzy.control.ControlSystemSimulation`` (``clip_to_bounds=True``, ``centroid``)
to rounding error, without a per-element Python loop.

What scikit-fuzzy computes
--------------------------
For a crisp input :math:`u` (first clipped to the input universe :math:`[x_0, x_{P-1}]`):

1. membership of each input term, ``np.interp`` of its sampled function:
   :math:`\\mu_k(u)`;
2. firing of the rule ``IF u is B_k THEN f is A_l`` is :math:`\\mu_k(u)`; the cut of an output
   term is the largest firing of its rules, :math:`c_l = \\max_{k \\to l} \\mu_k(u)`
   (accumulation ``np.fmax``); output terms named by no rule are ignored;
3. the output universe :math:`y_0 < \\dots < y_{Q-1}` is upsampled with the points where each
   sampled term :math:`T_l` crosses its cut (``_interp_universe_fast``: segments where
   ``T_l >= c_l`` changes, or ``T_l > 0`` when :math:`c_l = 0`);
4. on the upsampled nodes :math:`z_n` the aggregated membership is
   :math:`g(z_n) = \\max_l \\min(c_l, T_l(z_n))`, :math:`T_l` linearly interpolated;
5. the centroid of the piecewise-linear interpolation of :math:`g` through these nodes,

   .. math::

       F(u) = \\frac{\\sum_n \\int_{z_n}^{z_{n+1}} z\\, G(z)\\, dz}
                    {\\max\\bigl(\\sum_n \\int_{z_n}^{z_{n+1}} G(z)\\, dz,\\ \\varepsilon\\bigr)},
       \\qquad \\varepsilon = 2^{-52}.

   The points where two clipped terms cross each other are *not* nodes, so :math:`F` is not
   the centroid of the true max-min set; this module reproduces scikit-fuzzy's number.

When every cut is zero, ``ControlSystemSimulation`` leaves the output unset (``KeyError`` on
``sim.output[...]``); :func:`compile_centroid` refuses such a system up front
(:class:`~fuzzynsb.errors.RuleFileError`). Crossing points of zero cuts lie on universe nodes
up to one rounding and are omitted (their effect is below :math:`10^{-15}`).

How it is evaluated
-------------------
The input universe is cut into *pieces*: the input cells, further split wherever two rule
firings cross or a firing equals a sampled output membership value. Inside one piece the order
of the cuts, the rank of every cut among the sampled values and the output segments containing
crossing points are fixed. With the cuts sorted, :math:`c_{(1)} \\ge \\dots \\ge c_{(m)} > 0`,
:math:`c_{(m+1)} = 0`, and :math:`S_j` the terms of the :math:`j` largest cuts, the
base-node trapezoid sums follow from the level-set identity

.. math::

    \\max_l \\min(c_l, T_l) = \\sum_{j=1}^{m} \\bigl[\\min(E_j, c_{(j)}) -
    \\min(E_j, c_{(j+1)})\\bigr], \\qquad E_j = \\max_{l \\in S_j} T_l,

so they are affine in the cuts with coefficients read from prefix sums. Each segment holding
crossing points is then re-integrated over its sub-segments. Per input this costs one binary
search and a few dozen arithmetic operations on arrays.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from fuzzynsb.errors import RuleFileError

__all__ = ["CentroidSystem", "compile_centroid", "uncovered_inputs"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_EPS = float(np.finfo(float).eps)
_CHUNK = 1 << 16


@dataclass(frozen=True)
class CentroidSystem:
    """A SISO Mamdani system sampled on discrete universes, as scikit-fuzzy sees it.

    Parameters
    ----------
    input_universe:
        ``(P_in,)`` strictly increasing input universe.
    input_mfs:
        ``(K, P_in)`` membership of each input term sampled on ``input_universe`` (``>= 0``).
    rule_output:
        For input term ``k``, the index of its output term: one rule per input term,
        ``IF u is B_k THEN f is A_rule_output[k]``.
    output_universe:
        ``(P_out,)`` strictly increasing output universe.
    output_mfs:
        ``(L, P_out)`` membership of each output term sampled on ``output_universe``.
    """

    input_universe: FloatArray
    input_mfs: FloatArray
    rule_output: tuple[int, ...]
    output_universe: FloatArray
    output_mfs: FloatArray


def _check_universe(x: FloatArray, name: str) -> None:
    if x.ndim != 1 or x.size < 2:
        raise RuleFileError("universe must be a 1-D array of at least 2 points", key=name)
    if not np.all(np.isfinite(x)):
        raise RuleFileError("universe has non-finite points", key=name, expected="finite")
    if not np.all(np.diff(x) > 0):
        raise RuleFileError("universe is not strictly increasing", key=name)


def _check_mfs(mf: FloatArray, size: int, name: str) -> None:
    if mf.ndim != 2 or mf.shape[1] != size or mf.shape[0] < 1:
        raise RuleFileError(
            f"membership array has shape {mf.shape}", key=name, expected=f"(terms, {size})"
        )
    if not np.all(np.isfinite(mf)) or np.any(mf < 0):
        raise RuleFileError("memberships must be finite and >= 0", key=name)


def _validated(
    system: CentroidSystem,
) -> tuple[FloatArray, FloatArray, tuple[int, ...], FloatArray, FloatArray]:
    x = np.asarray(system.input_universe, dtype=np.float64)
    b = np.asarray(system.input_mfs, dtype=np.float64)
    y = np.asarray(system.output_universe, dtype=np.float64)
    t = np.asarray(system.output_mfs, dtype=np.float64)
    _check_universe(x, "input_universe")
    _check_universe(y, "output_universe")
    _check_mfs(b, x.size, "input_mfs")
    _check_mfs(t, y.size, "output_mfs")
    rules = tuple(int(r) for r in system.rule_output)
    if len(rules) != b.shape[0]:
        raise RuleFileError(
            f"{len(rules)} rules for {b.shape[0]} input terms",
            key="rule_output",
            expected="one rule per input term",
        )
    for k, r in enumerate(rules):
        if not 0 <= r < t.shape[0]:
            raise RuleFileError(
                f"rule {k} names output term {r}",
                key="rule_output",
                expected=f"an index in [0, {t.shape[0]})",
            )
    return x, b, rules, y, t


def uncovered_inputs(system: CentroidSystem) -> FloatArray:
    """Input universe nodes at which scikit-fuzzy's output membership is identically zero.

    The firings are piecewise linear and non-negative between input nodes, so the output is
    empty somewhere in the universe exactly when it is empty at one of these nodes.

    Parameters
    ----------
    system:
        The sampled system.

    Returns
    -------
    numpy.ndarray
        The uncovered nodes (empty when every input fires some non-empty output term).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.linspace(0.0, 2.0, 3)
    >>> s = CentroidSystem(x, np.array([[1.0, 0.0, 0.0]]), (0,), x, np.array([[0.0, 1.0, 0.0]]))
    >>> uncovered_inputs(s).tolist()
    [1.0, 2.0]
    """
    x, b, rules, _, t = _validated(system)
    useful = [k for k, r in enumerate(rules) if np.any(t[r] > 0)]
    fired = np.zeros(x.size, dtype=bool)
    for k in useful:
        fired |= b[k] > 0
    out: FloatArray = x[~fired]
    return out


def _runs(tl: FloatArray) -> list[tuple[int, int, int]]:
    """Maximal monotone runs ``(start, end, direction)`` of a sampled function (nodes)."""
    d = np.sign(np.diff(tl))
    runs: list[tuple[int, int, int]] = []
    start, direction = 0, 0
    for i, s in enumerate(d.tolist()):
        if s == 0 or direction == 0 or s == direction:
            if direction == 0 and s != 0:
                direction = int(s)
            continue
        runs.append((start, i, direction))
        start, direction = i, int(s)
    runs.append((start, d.size, direction if direction != 0 else 1))
    return runs


@dataclass(frozen=True)
class _Tables:
    """Per-piece data (arrays indexed by piece) and the output tables.

    Slot ``j`` of a piece is its term of ``j``-th largest cut; crossing column
    ``q = j * runs + r`` is that term's crossing point on its monotone run ``r``.
    """

    bounds: FloatArray  # (N,) left end of each piece, increasing
    x0: FloatArray  # (N,) left node of the piece's input cell
    ca: FloatArray  # (m, N) cut of slot j: cs * (u - x0) + ca  (np.interp's formula)
    cs: FloatArray  # (m, N)
    base: IntArray  # (m, N) offset of slot j's term in tflat (unused slots: 0, zero cut)
    ka: FloatArray  # (N,) base area = ka + sum_j la[j] * c_j
    km: FloatArray  # (N,) base moment = km + sum_j lm[j] * c_j
    la: FloatArray  # (m, N)
    lm: FloatArray  # (m, N)
    seg: IntArray  # (m * runs, N) crossing segment of column q (-1: none)
    runs: int
    share: tuple[tuple[int, int, NDArray[np.bool_]], ...]  # (q1, q2, same segment per piece)
    y: FloatArray  # (Q,) output universe
    tflat: FloatArray  # (L * Q,) output memberships, row-major


def _events(
    x: FloatArray, b: FloatArray, active: NDArray[np.bool_], values: FloatArray
) -> list[FloatArray]:
    """Input points inside cells where two firings cross or a firing meets a sampled value."""
    k_count = b.shape[0]
    x_lo, dx = x[:-1], np.diff(x)
    lo, hi = b[:, :-1], b[:, 1:]
    slope = (hi - lo) / dx
    out: list[FloatArray] = [x]
    for k in range(k_count):
        cells = np.nonzero(active[k] & (slope[k] != 0))[0]
        if cells.size == 0:
            continue
        vmin = np.minimum(lo[k, cells], hi[k, cells])
        vmax = np.maximum(lo[k, cells], hi[k, cells])
        first = np.searchsorted(values, vmin, side="right")
        last = np.searchsorted(values, vmax, side="left")
        count = np.maximum(last - first, 0)
        if count.sum() == 0:
            continue
        cell_rep = np.repeat(cells, count)
        offs = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        v = values[np.repeat(first, count) + offs]
        out.append(x_lo[cell_rep] + (v - lo[k, cell_rep]) / slope[k, cell_rep])
    for k in range(k_count):
        for k2 in range(k + 1, k_count):
            both = active[k] & active[k2]
            ds = slope[k] - slope[k2]
            cells = np.nonzero(both & (ds != 0))[0]
            if cells.size == 0:
                continue
            t = (lo[k2, cells] - lo[k, cells]) / ds[cells]
            inside = (t > 0) & (t < dx[cells])
            out.append(x_lo[cells[inside]] + t[inside])
    return out


def _build(system: CentroidSystem) -> _Tables:
    x, b_all, rules_all, y, t_all = _validated(system)
    bad = uncovered_inputs(system)
    if bad.size:
        raise RuleFileError(
            f"no rule with a non-empty output set fires at input u = {bad[0]!r} "
            f"({bad.size} universe point(s) uncovered); scikit-fuzzy gives no output there",
            key="rules",
            expected="every input of the universe to fire at least one rule",
        )
    # Keep the output terms named by a rule and not identically zero; renumber them.
    used = sorted({r for r in rules_all if np.any(t_all[r] > 0)})
    if len(used) > 62:
        raise RuleFileError("too many output terms", key="output_mfs", expected="at most 62")
    renum = {r: i for i, r in enumerate(used)}
    keep = [k for k, r in enumerate(rules_all) if r in renum]
    b = b_all[keep]
    rule_term = np.array([renum[rules_all[k]] for k in keep], dtype=np.intp)
    t = t_all[used]
    n_terms, q = t.shape

    # Pieces of the input universe.
    active = (b[:, :-1] > 0) | (b[:, 1:] > 0)  # (K, cells): firing not identically zero
    values = np.unique(t)
    bounds = np.unique(np.concatenate(_events(x, b, active, values)))
    bounds = bounds[(bounds >= x[0]) & (bounds < x[-1])]
    mids = 0.5 * (bounds + np.append(bounds[1:], x[-1]))
    cell = np.clip(np.searchsorted(x, bounds, side="right") - 1, 0, x.size - 2)
    x0 = x[cell]
    slopes = (b[:, 1:] - b[:, :-1]) / np.diff(x)  # (K, cells)
    mu_mid = slopes[:, cell] * (mids - x0) + b[:, cell]  # (K, N)
    mu_mid = np.where(active[:, cell], np.maximum(mu_mid, 0.0), 0.0)
    n_pieces = bounds.size

    # Cut of every term at the midpoint and the rule attaining it.
    cut_mid = np.zeros((n_terms, n_pieces))
    arg_rule = np.zeros((n_terms, n_pieces), dtype=np.intp)
    for k in range(b.shape[0]):
        l_k = rule_term[k]
        better = mu_mid[k] > cut_mid[l_k]
        cut_mid[l_k] = np.where(better, mu_mid[k], cut_mid[l_k])
        arg_rule[l_k] = np.where(better, k, arg_rule[l_k])

    order = np.argsort(-cut_mid, axis=0, kind="stable")  # (L, N) terms by decreasing cut
    sorted_cut = np.take_along_axis(cut_mid, order, axis=0)
    m_active = (sorted_cut > 0).sum(axis=0)
    m = int(m_active.max())
    slot_term = order[:m].T.copy()  # (N, m)
    slot_used = np.arange(m)[None, :] < m_active[:, None]
    slot_rule = np.take_along_axis(arg_rule, order[:m], axis=0).T
    ca = np.where(slot_used, b[slot_rule, cell[:, None]], 0.0)
    cs = np.where(slot_used, slopes[slot_rule, cell[:, None]], 0.0)
    slot_term = np.where(slot_used, slot_term, 0)
    c_mid = np.where(slot_used, sorted_cut[:m].T, 0.0)  # (N, m)
    c_next = np.concatenate([c_mid[:, 1:], np.zeros((n_pieces, 1))], axis=1)

    # Base trapezoid weights of the output nodes: area and first moment.
    dy = np.diff(y)
    w_a = np.zeros(q)
    w_a[:-1] += dy / 2
    w_a[1:] += dy / 2
    w_m = np.zeros(q)
    w_m[:-1] += dy * (2 * y[:-1] + y[1:]) / 6
    w_m[1:] += dy * (y[:-1] + 2 * y[1:]) / 6

    # Level sets: masks of the top-j terms and their prefix-sum tables.
    bits = np.where(slot_used, np.left_shift(np.int64(1), slot_term.astype(np.int64)), 0)
    masks = np.cumsum(bits, axis=1)  # (N, m), distinct bits so the sum is the union
    ka = np.zeros(n_pieces)
    km = np.zeros(n_pieces)
    la = np.zeros((n_pieces, m))
    lm = np.zeros((n_pieces, m))
    for mask in np.unique(masks[slot_used]).tolist():
        members = [i for i in range(n_terms) if (mask >> i) & 1]
        env = t[members].max(axis=0)
        srt = np.argsort(env, kind="stable")
        e_sorted = env[srt]
        pa = np.concatenate([[0.0], np.cumsum(w_a[srt] * e_sorted)])
        pm = np.concatenate([[0.0], np.cumsum(w_m[srt] * e_sorted)])
        sa = np.concatenate([np.cumsum(w_a[srt][::-1])[::-1], [0.0]])
        sm = np.concatenate([np.cumsum(w_m[srt][::-1])[::-1], [0.0]])
        for j in range(m):
            rows = np.nonzero(slot_used[:, j] & (masks[:, j] == mask))[0]
            if rows.size == 0:
                continue
            n_hi = np.searchsorted(e_sorted, c_mid[rows, j], side="right")
            n_lo = np.searchsorted(e_sorted, c_next[rows, j], side="right")
            # Phi(c) = P[n] + c * S[n]; level j adds Phi(c_j) - Phi(c_{j+1}).
            ka[rows] += pa[n_hi] - pa[n_lo]
            km[rows] += pm[n_hi] - pm[n_lo]
            la[rows, j] += sa[n_hi]
            lm[rows, j] += sm[n_hi]
            if j + 1 < m:
                la[rows, j + 1] -= sa[n_lo]
                lm[rows, j + 1] -= sm[n_lo]

    # Crossing segments of each active slot's term at its cut, one per monotone run.
    runs = [_runs(t[i]) for i in range(n_terms)]
    r_max = max(len(r) for r in runs)
    seg = np.full((n_pieces, m * r_max), -1, dtype=np.intp)
    for i in range(n_terms):
        for j in range(m):
            rows = np.nonzero(slot_used[:, j] & (slot_term[:, j] == i))[0]
            if rows.size == 0:
                continue
            level = c_mid[rows, j]
            for r, (s, e, direction) in enumerate(runs[i]):
                part = t[i, s : e + 1]
                if direction > 0:  # T >= c switches False -> True
                    p = s + np.searchsorted(part, level, side="left")
                else:  # T >= c switches True -> False
                    p = s + np.searchsorted(-part, -level, side="right")
                hit = (p > s) & (p <= e)
                seg[rows[hit], j * r_max + r] = p[hit] - 1

    share = []
    for q2 in range(seg.shape[1]):
        for q1 in range(q2):
            same = (seg[:, q1] >= 0) & (seg[:, q1] == seg[:, q2])
            if same.any():
                share.append((q1, q2, same))
    return _Tables(
        bounds=bounds,
        x0=x0,
        ca=np.ascontiguousarray(ca.T),
        cs=np.ascontiguousarray(cs.T),
        base=np.ascontiguousarray((slot_term * q).T.astype(np.intp)),
        ka=ka,
        km=km,
        la=np.ascontiguousarray(la.T),
        lm=np.ascontiguousarray(lm.T),
        seg=np.ascontiguousarray(seg.T),
        runs=r_max,
        share=tuple(share),
        y=y,
        tflat=t.ravel(),
    )


def _evaluate(tab: _Tables, u: FloatArray) -> FloatArray:
    """Centroid for a 1-D chunk of finite inputs already clipped to the universe."""
    p = np.searchsorted(tab.bounds, u, side="right") - 1
    np.clip(p, 0, tab.bounds.size - 1, out=p)
    du = u - tab.x0.take(p)
    m = tab.ca.shape[0]
    cuts = [np.maximum(tab.cs[j].take(p) * du + tab.ca[j].take(p), 0.0) for j in range(m)]
    bases = [tab.base[j].take(p) for j in range(m)]
    area = tab.ka.take(p)
    moment = tab.km.take(p)
    for j in range(m):
        area += tab.la[j].take(p) * cuts[j]
        moment += tab.lm[j].take(p) * cuts[j]
    y, tf = tab.y, tab.tflat
    cols: list[
        tuple[
            NDArray[np.bool_],
            FloatArray,
            FloatArray,
            FloatArray,
            FloatArray,
            FloatArray,
            FloatArray,
        ]
    ] = []
    for q in range(tab.seg.shape[0]):
        seg = tab.seg[q].take(p)
        valid = seg >= 0
        s0 = np.where(valid, seg, 0)
        ya = y.take(s0)
        yb = y.take(s0 + 1)
        dy = yb - ya
        ta = [tf.take(b + s0) for b in bases]
        tb = [tf.take(b + s0 + 1) for b in bases]
        own = q // tab.runs
        c = cuts[own]
        with np.errstate(divide="ignore", invalid="ignore"):
            # scikit-fuzzy's _interp_universe_fast, operation for operation
            z = ya + (c - ta[own]) * dy / (tb[own] - ta[own])
        z = np.where(valid, z, ya)
        frac = (z - ya) / dy
        ga = np.minimum(cuts[0], ta[0])
        gb = np.minimum(cuts[0], tb[0])
        gz = np.minimum(cuts[0], ta[0] + (tb[0] - ta[0]) * frac)
        for j in range(1, m):
            np.maximum(ga, np.minimum(cuts[j], ta[j]), out=ga)
            np.maximum(gb, np.minimum(cuts[j], tb[j]), out=gb)
            np.maximum(gz, np.minimum(cuts[j], ta[j] + (tb[j] - ta[j]) * frac), out=gz)
        cols.append((valid, z, gz, ya, yb, ga, gb))
    # Insert the crossing points one column at a time into their segment: each new node
    # adds the triangle between the current chord and its own value.
    shared: dict[int, list[tuple[int, NDArray[np.bool_]]]] = {}
    for q1, q2, same in tab.share:
        shared.setdefault(q2, []).append((q1, same.take(p)))
    for q, (valid, z, gz, ya, yb, ga, gb) in enumerate(cols):
        lo, glo, hi, ghi = ya, ga, yb, gb
        for q1, same in shared.get(q, []):
            z1, g1 = cols[q1][1], cols[q1][2]
            left = same & (z1 <= z) & (z1 > lo)
            right = same & (z1 > z) & (z1 < hi)
            lo, glo = np.where(left, z1, lo), np.where(left, g1, glo)
            hi, ghi = np.where(right, z1, hi), np.where(right, g1, ghi)
        width = hi - lo
        with np.errstate(divide="ignore", invalid="ignore"):
            chord = glo + (ghi - glo) * ((z - lo) / width)
        d_area = np.where(valid & (width > 0), 0.5 * width * (gz - chord), 0.0)
        area += d_area
        moment += d_area * ((lo + z + hi) / 3.0)
    out: FloatArray = moment / np.maximum(area, _EPS)
    return out


def compile_centroid(system: CentroidSystem) -> Callable[[ArrayLike], FloatArray]:
    """Compile a sampled SISO Mamdani system into a vectorised centroid evaluator.

    Parameters
    ----------
    system:
        Membership functions sampled on the input and output universes, and the rule table.

    Returns
    -------
    Callable
        ``F(u)``: takes a scalar or an array of any shape and returns a float64 array of the
        same shape, equal to ``ControlSystemSimulation(clip_to_bounds=True)``'s centroid output
        to rounding error. Inputs are clipped to the input universe first (so ``±inf``
        saturate); ``nan`` gives ``nan``.

    Raises
    ------
    RuleFileError
        Malformed arrays, or some input of the universe fires no rule with a non-empty output
        set (scikit-fuzzy would give no output there; see :func:`uncovered_inputs`).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.linspace(-1.0, 1.0, 3)
    >>> y = np.linspace(-1.0, 1.0, 201)
    >>> b = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    >>> a = np.array([np.interp(y, [-2, -1, 0], [0, 1, 0]), np.interp(y, [-1, 0, 1], [0, 1, 0]),
    ...               np.interp(y, [0, 1, 2], [0, 1, 0])])
    >>> f = compile_centroid(CentroidSystem(x, b, (0, 1, 2), y, a))
    >>> abs(float(f(0.0))) < 1e-12
    True
    >>> f(np.array([[-5.0, 1.0]])).shape
    (1, 2)
    """
    tab = _build(system)
    lo = float(system.input_universe[0])
    hi = float(system.input_universe[-1])

    def centroid(u: ArrayLike) -> FloatArray:
        arr = np.asarray(u, dtype=np.float64)
        flat = np.clip(arr.ravel(), lo, hi)
        out = np.full(flat.shape, np.nan)
        ok = np.nonzero(~np.isnan(flat))[0]
        for start in range(0, ok.size, _CHUNK):
            idx = ok[start : start + _CHUNK]
            out[idx] = _evaluate(tab, flat[idx])
        result: FloatArray = out.reshape(arr.shape)
        return result

    return centroid
