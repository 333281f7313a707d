"""The compiled pair kernels' loops, plain Python until :mod:`fuzzynsb.swarm.kernel` compiles them.

Nothing here is called directly: :func:`fuzzynsb.swarm.kernel.compiled` hands these functions to
numba (and rebinds ``prange`` and the helpers in this module's namespace to numba's), and the
public functions of :mod:`fuzzynsb.swarm.kernel` call the compiled builds. Positions come as
the three rows ``x, y, z`` of a ``(3, N)`` array (zero rows for missing coordinates); ``par`` is
``[d, lo, hi, edges..., coef...]`` (:class:`fuzzynsb.swarm.kernel.ForceTable`).

Every inner loop runs over a block of at most :data:`COLS` consecutive robots ``j`` through
array views starting at index 0, so that the compiler vectorises it (distances, ``F``, the gain
and the sums); the order of every sum is fixed at compile time and does not depend on the
number of threads. Distances are compared as the int64 bit patterns of non-negative floats,
whose order is theirs, so that the smallest-distance reduction vectorises too.

Examples
--------
The plain-Python loops compute the same as the compiled ones (slowly): two robots 15 apart,
:math:`F(u) = u/10` on ``[-10, 10]``, ``d = 10``:

>>> import numpy as np
>>> xyz = np.array([[0.0, 15.0], [0.0, 0.0], [0.0, 0.0]])
>>> par = np.array([10.0, -10.0, 10.0, 0.1, 0.0, 0.0, 1.0])
>>> buf, low = np.zeros((1, 3, 2)), np.full(1, np.inf).view(np.int64)
>>> pair_tiles(xyz, par, 0, 1, 1, buf, low)
>>> buf[0, 0].tolist(), float(low.view(np.float64)[0])
([0.5, -0.5], 15.0)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "COLS",
    "ROWS",
    "energy_rows",
    "extremes_rows",
    "field_rows",
    "pair_tiles",
]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Robots ``j`` per block of an inner loop (the buffers stay in the first-level cache).
COLS = 512

#: Robots ``i`` per row group of :func:`pair_tiles` (a group walks the column blocks together).
ROWS = 16

#: Pieces up to which ``F`` is chosen by selects per edge (vectorised); more: an index lookup.
_SELECT_PIECES = 4

#: The bits of ``+inf``: larger than those of any finite non-negative float.
_INF_BITS = 0x7FF0000000000000

# Until compiled, ``prange`` is ``range``.
prange = range


def _distances(x: FloatArray, y: FloatArray, z: FloatArray, xi: float, yi: float,
               zi: float, s: FloatArray) -> None:  # fmt: skip
    for t in range(x.shape[0]):
        dx = x[t] - xi
        dy = y[t] - yi
        dz = z[t] - zi
        s[t] = math.sqrt(dx * dx + dy * dy + dz * dz)


def _forces(m: int, par: FloatArray, s: FloatArray, f: FloatArray, u: FloatArray,
            q: FloatArray) -> None:  # fmt: skip
    # f[t] = F(s[t] - d), t < m, from the pieces; u and q are scratch buffers
    d, lo, hi = par[0], par[1], par[2]
    n_edges = (par.shape[0] - 7) // 5  # K - 1 inner edges, then K rows of 4 coefficients
    edges = par[3 : 3 + n_edges]
    coef = par[3 + n_edges :].reshape((n_edges + 1, 4))
    linear = True
    for k in range(coef.shape[0]):
        linear = linear and coef[k, 2] == 0.0 and coef[k, 3] == 1.0
    for t in range(m):
        u[t] = min(max(s[t] - d, lo), hi)  # the clipped input
    if n_edges + 1 > _SELECT_PIECES:  # piece index, then one lookup per pair
        for t in range(m):
            q[t] = 0.0
        for e in range(n_edges):
            edge = edges[e]
            for t in range(m):
                q[t] += u[t] > edge
        for t in range(m):
            k = int(q[t])
            f[t] = (coef[k, 0] * u[t] + coef[k, 1]) / (coef[k, 2] * u[t] + coef[k, 3])
        return
    a, b, c, w = coef[0, 0], coef[0, 1], coef[0, 2], coef[0, 3]
    if linear:  # numerator only
        for t in range(m):
            f[t] = a * u[t] + b
        for e in range(n_edges):
            edge, a, b = edges[e], coef[e + 1, 0], coef[e + 1, 1]
            for t in range(m):
                f[t] = a * u[t] + b if u[t] > edge else f[t]
        return
    for t in range(m):  # numerator in f, denominator in q, one division
        f[t] = a * u[t] + b
        q[t] = c * u[t] + w
    for e in range(n_edges):
        edge, a, b, c, w = edges[e], coef[e + 1, 0], coef[e + 1, 1], coef[e + 1, 2], coef[e + 1, 3]
        for t in range(m):
            up = u[t] > edge
            f[t] = a * u[t] + b if up else f[t]
            q[t] = c * u[t] + w if up else q[t]
    for t in range(m):
        f[t] = f[t] / q[t]


def _gains(s: FloatArray, f: FloatArray, g: FloatArray) -> tuple[int, int]:
    # g[t] = f[t] / s[t] (0 where s[t] = 0); the bits of the smallest s; how many s are 0
    bits = s.view(np.int64)
    best = _INF_BITS
    zeros = 0
    for t in range(g.shape[0]):
        st = s[t]
        best = min(best, bits[t])
        zeros += st == 0.0
        pos = st > 0.0
        g[t] = (f[t] if pos else 0.0) / (st if pos else 1.0)
    return best, zeros


def _lanes(w: FloatArray) -> float:
    # sum of w in a fixed order: 8 interleaved partial sums, then a fixed tree, then the tail
    # (no reassociation licence: every build adds in this order, vectorised across the lanes)
    m = w.shape[0]
    a0 = a1 = a2 = a3 = a4 = a5 = a6 = a7 = 0.0
    q = m - m % 8
    for t in range(0, q, 8):
        a0 += w[t]
        a1 += w[t + 1]
        a2 += w[t + 2]
        a3 += w[t + 3]
        a4 += w[t + 4]
        a5 += w[t + 5]
        a6 += w[t + 6]
        a7 += w[t + 7]
    tail = 0.0
    for t in range(q, m):
        tail += w[t]
    return (((a0 + a4) + (a1 + a5)) + ((a2 + a6) + (a3 + a7))) + tail


def _row_sum(g: FloatArray, c: FloatArray, ci: float, w: FloatArray) -> float:
    # sum_t g[t] (c[t] - ci), the terms kept in w
    for t in range(g.shape[0]):
        w[t] = g[t] * (c[t] - ci)
    return _lanes(w[: g.shape[0]])


def _scatter(g: FloatArray, c: FloatArray, ci: float, out: FloatArray, w: FloatArray) -> float:
    # _row_sum, each term also subtracted from out[t] (the other robot's share)
    for t in range(g.shape[0]):
        wt = g[t] * (c[t] - ci)
        w[t] = wt
        out[t] -= wt
    return _lanes(w[: g.shape[0]])


def _share(start: int, stop: int, chunks: int, c: int) -> tuple[int, int]:
    # chunk c's rows of start..stop
    rows = stop - start
    return start + c * rows // chunks, start + (c + 1) * rows // chunks


def _partner(t: int, n: int) -> int:
    # row t is paired with row n - 1 - t (when that is a later row; else n - 1, which has no
    # robots after it), so every t has n - 1 pairs j > i over its two rows
    return n - 1 - t if n - 1 - t > t else n - 1


def _block(xyz: FloatArray, i: int, j0: int, j1: int, par: FloatArray, work: FloatArray) -> None:
    # distances and F of robot i against robots j0..j1 (< j0 + COLS) into work's rows 0 (s)
    # and 1 (F); rows 2 and 3 are scratch
    s = work[0, : j1 - j0]
    _distances(xyz[0, j0:j1], xyz[1, j0:j1], xyz[2, j0:j1], xyz[0, i], xyz[1, i], xyz[2, i], s)
    _forces(j1 - j0, par, s, work[1], work[2], work[3])


def _block_gains(xyz: FloatArray, i: int, j0: int, j1: int, par: FloatArray,
                 work: FloatArray) -> tuple[int, int]:  # fmt: skip
    # _block, then the gains F/s into work's row 4; returns _gains' (bits, zeros)
    _block(xyz, i, j0, j1, par, work)
    m = j1 - j0
    return _gains(work[0, :m], work[1, :m], work[4, :m])


def pair_tiles(xyz: FloatArray, par: FloatArray, g_lo: int, g_hi: int, chunks: int,
               buf: FloatArray, low: IntArray) -> None:  # fmt: skip
    """Each unordered pair once: row groups ``g_lo..g_hi`` of :data:`ROWS` robots ``i``.

    Chunk ``c`` (``0 <= c < chunks``, a fixed number) owns the row groups ``g`` with
    ``g mod 2 chunks`` equal to ``c`` or ``2 chunks - 1 - c`` (so the chunks have about the same
    number of pairs) and adds each pair's term :math:`w_{ij}` to ``buf[c, :, i]`` and subtracts
    it from ``buf[c, :, j]``; ``low[c]`` keeps the bits of its smallest distance (start it at
    the bits of ``+inf``). The sum of ``buf`` over ``c`` is the field.
    """
    x, y, z = xyz[0], xyz[1], xyz[2]
    n = x.shape[0]
    for c in prange(chunks):  # buffers once per chunk: allocating per row stops the threads
        work = np.empty((5, COLS))
        acc = np.zeros((ROWS, 3))
        bx, by, bz = buf[c, 0], buf[c, 1], buf[c, 2]
        best = low[c]
        for grp in range(g_lo, g_hi):
            r = grp % (2 * chunks)
            if r != c and r != 2 * chunks - 1 - c:
                continue
            i0 = grp * ROWS
            i1 = min(i0 + ROWS, n)
            acc[:] = 0.0
            for b0 in range((i0 + 1) // COLS * COLS, n, COLS):
                b1 = min(b0 + COLS, n)
                for i in range(i0, min(i1, b1 - 1)):
                    j0 = max(b0, i + 1)
                    bits, zeros = _block_gains(xyz, i, j0, b1, par, work)
                    best = min(best, bits)
                    g = work[4, : b1 - j0]
                    k = i - i0
                    acc[k, 0] += _scatter(g, x[j0:b1], x[i], bx[j0:b1], work[2])
                    acc[k, 1] += _scatter(g, y[j0:b1], y[i], by[j0:b1], work[2])
                    acc[k, 2] += _scatter(g, z[j0:b1], z[i], bz[j0:b1], work[2])
                    for t in range(b1 - j0 if zeros else 0):  # coincident: i gets +F e_1
                        if work[0, t] == 0.0:
                            acc[k, 0] += work[1, t]
                            bx[j0 + t] -= work[1, t]
            for i in range(i0, i1):
                bx[i] += acc[i - i0, 0]
                by[i] += acc[i - i0, 1]
                bz[i] += acc[i - i0, 2]
        low[c] = best


def field_rows(xyz: FloatArray, start: int, stop: int, chunks: int, par: FloatArray,
               out: FloatArray, near: IntArray) -> None:  # fmt: skip
    """Robots ``start..stop`` against every other one: ``out[i] = v_i``, ``near[i]`` its bits."""
    x, y, z = xyz[0], xyz[1], xyz[2]
    n = x.shape[0]
    for c in prange(chunks):
        work = np.empty((5, COLS))
        for i in range(*_share(start, stop, chunks, c)):
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            best = _INF_BITS
            for lo, hi in ((0, i), (i + 1, n)):  # j < i, then j > i: no self term
                for j0 in range(lo, hi, COLS):
                    j1 = min(j0 + COLS, hi)
                    bits, zeros = _block_gains(xyz, i, j0, j1, par, work)
                    best = min(best, bits)
                    g = work[4, : j1 - j0]
                    a0 += _row_sum(g, x[j0:j1], x[i], work[2])
                    a1 += _row_sum(g, y[j0:j1], y[i], work[2])
                    a2 += _row_sum(g, z[j0:j1], z[i], work[2])
                    for t in range(j1 - j0 if zeros else 0):  # coincident: sign(j - i) F e_1
                        if work[0, t] == 0.0:
                            a0 += work[1, t] if j0 > i else -work[1, t]
            out[i, 0] = a0
            out[i, 1] = a1
            out[i, 2] = a2
            near[i] = best


def energy_rows(xyz: FloatArray, start: int, stop: int, chunks: int, par: FloatArray,
                out: FloatArray) -> None:  # fmt: skip
    """``out[t]``: :math:`\\sum_{j>i} F(s_{ij} - d)\\, s_{ij}` for ``i = t`` plus ``i = n-1-t``.

    Pairing row ``t`` with row ``n - 1 - t`` gives every ``t`` ``n - 1`` pairs, so the chunks
    (of ``t`` in ``start..stop``) stay balanced.
    """
    n = xyz.shape[1]
    for c in prange(chunks):
        work = np.empty((5, COLS))
        for t in range(*_share(start, stop, chunks, c)):
            total = 0.0
            for i in (t, _partner(t, n)):
                for j0 in range(i + 1, n, COLS):
                    j1 = min(j0 + COLS, n)
                    _block(xyz, i, j0, j1, par, work)
                    w = work[2, : j1 - j0]
                    for k in range(j1 - j0):
                        w[k] = work[1, k] * work[0, k]
                    total += _lanes(w)
            out[t] = total


def extremes_rows(xyz: FloatArray, start: int, stop: int, chunks: int, out: IntArray) -> None:
    """``out[t]``: bits of the smallest and largest squared distance ``i`` to ``j > i``.

    Over ``i = t`` and ``i = n - 1 - t``, paired as in :func:`energy_rows`.
    """
    x, y, z = xyz[0], xyz[1], xyz[2]
    n = x.shape[0]
    for c in prange(chunks):
        s2 = np.empty(COLS)
        bits = s2.view(np.int64)
        for t in range(*_share(start, stop, chunks, c)):
            near = _INF_BITS
            far = 0
            for i in (t, _partner(t, n)):
                for j0 in range(i + 1, n, COLS):
                    j1 = min(j0 + COLS, n)
                    xs, ys, zs = x[j0:j1], y[j0:j1], z[j0:j1]
                    for k in range(j1 - j0):
                        dx = xs[k] - x[i]
                        dy = ys[k] - y[i]
                        dz = zs[k] - z[i]
                        s2[k] = dx * dx + dy * dy + dz * dz
                    for k in range(j1 - j0):
                        near = min(near, bits[k])
                        far = max(far, bits[k])
            out[t, 0] = near
            out[t, 1] = far
