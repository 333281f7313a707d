"""The compiled pair kernels (numba): eq. (8)'s field, the :math:`\\dot V` sum, pair extremes.

One fused pass per robot ``i`` over every other robot ``j`` computes the distance
:math:`s_{ij}`, the force :math:`F(s_{ij} - d)` from the design's exact piecewise form
(:attr:`fuzzynsb.fuzzy.design.Design.pieces`: affine or linear-fractional pieces, inputs
clipped to the input universe), the gain and the sum

.. math::

    v_i = \\sum_{j \\ne i} F(s_{ij} - d)\\, \\frac{p_j - p_i}{s_{ij}},

with no temporary array larger than the positions (memory :math:`O(N)`). Robots are spread
over threads (``numba.prange``); each robot's sum runs over ``j = 0, 1, ..., N-1`` in that
order in one thread, so **the result is bit-identical whatever the number of threads** (and
whatever the number of rows per call). Coincident robots follow the rule of
:mod:`fuzzynsb.swarm.dynamics` (direction :math:`\\operatorname{sign}(j - i)\\, e_1`).

Designs without exact pieces (``defuzzify: centroid``, gaussian sets) and plain force
functions have no table (:func:`force_table` returns ``None``); the callers then use the
blocked numpy path of :mod:`fuzzynsb.swarm.dynamics` (memory :math:`O(\\text{chunk}\\cdot N)`).

Compilation
-----------
Importing this module neither imports numba nor compiles anything: the kernels are compiled on
their first call (about two seconds) and cached on disk (``cache=True``: numba's cache next to
this file, or in the user's cache directory when that is read-only), so a later process loads
them in a fraction of a second. The rows are processed a block at a time
(:data:`ROW_PAIRS` pairs per call), so Ctrl-C stops a large evaluation within a fraction of a
second and no thread keeps working afterwards.

Examples
--------
A design whose ``F(u)`` is ``u/10`` on ``[-10, 10]``, two robots 15 apart:

>>> import numpy as np
>>> from fuzzynsb.fuzzy import design, rules
>>> spec = rules.partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
>>> table = force_table(design.build_design(spec))
>>> v, smin = field(np.array([[0.0, 0.0], [15.0, 0.0]]), table, 10.0)
>>> v.tolist(), smin
([[0.5, 0.0], [-0.5, 0.0]], 15.0)
>>> force_table(lambda u: u) is None
True
"""

from __future__ import annotations

import functools
import math
import types
import weakref
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError
from fuzzynsb.fuzzy.design import Design, Piece

__all__ = [
    "BLOCK",
    "PARALLEL_PAIRS",
    "ROW_PAIRS",
    "ForceTable",
    "check_threads",
    "compiled",
    "field",
    "force_table",
    "max_threads",
    "pair_energy",
    "pair_extremes",
    "threads",
]

FloatArray = NDArray[np.float64]

#: Ordered pairs evaluated per kernel call (rows per call = ``ROW_PAIRS // N``, at least one).
ROW_PAIRS = 1 << 24

#: Ordered pairs from which the kernels run in parallel (below, one thread: no launch cost).
PARALLEL_PAIRS = 1 << 18

# The kernels below are plain Python until :func:`compiled` hands them to numba; that also
# rebinds ``prange`` (and the helper ``_row_forces``) in this module's namespace to numba's, so
# the loops run in parallel once compiled. Until then ``prange`` is ``range``.
prange = range


@dataclass(frozen=True)
class ForceTable:
    """The exact piecewise form of ``F`` as float arrays, the input of the kernels.

    On piece ``k``, :math:`F(u) = (c_{k0} u + c_{k1})/(c_{k2} u + c_{k3})`; piece ``k`` holds
    the inputs with ``edges[k-1] < u <= edges[k]``, and inputs are clipped to ``[lo, hi]``
    first (as :meth:`fuzzynsb.fuzzy.design.Design.force` does). Affine pieces are stored with
    :math:`c_{k2} = 0, c_{k3} = 1`.

    Attributes
    ----------
    lo, hi:
        The input universe.
    edges:
        Inner breakpoints, shape ``(K - 1,)``, increasing.
    coef:
        Shape ``(K, 4)``.
    """

    lo: float
    hi: float
    edges: FloatArray
    coef: FloatArray


def force_table(force: object) -> ForceTable | None:
    """The :class:`ForceTable` of a design (or of its bound ``force``), else ``None``.

    ``None`` for designs without exact pieces (centroid, gaussian sets, discontinuous ``F``)
    and for any other callable.
    """
    design = force
    if getattr(force, "__func__", None) is Design.force:
        design = getattr(force, "__self__", None)
    if not isinstance(design, Design) or design.pieces is None:
        return None
    key = id(design)
    known = _TABLES.get(key)
    if known is not None and known[0]() is design:
        return known[1]
    table = _table(design.pieces, design.universe)
    _TABLES[key] = (weakref.ref(design, lambda _: _TABLES.pop(key, None)), table)
    return table


#: Tables already built, by ``id`` of their design (the weak reference drops the entry).
_TABLES: dict[int, tuple[weakref.ref[Design], ForceTable]] = {}


def _table(pieces: tuple[Piece, ...], universe: tuple[float, float]) -> ForceTable:
    rows = []
    for pc in pieces:
        if pc.linear:  # normalise p u + q over the constant s exactly, then round once
            rows.append([float(pc.p / pc.s), float(pc.q / pc.s), 0.0, 1.0])
        else:
            rows.append([float(x) for x in (pc.p, pc.q, pc.r, pc.s)])
    lo, hi = universe
    edges = np.array([float(pc.hi) for pc in pieces[:-1]], dtype=np.float64)
    coef = np.array(rows, dtype=np.float64)
    edges.flags.writeable = False
    coef.flags.writeable = False
    return ForceTable(float(lo), float(hi), edges, coef)


# --------------------------------------------------------------------------- kernels


def _buffers(n: int) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
    return np.empty(n), np.empty(n), np.empty(n, dtype=np.int64)


def _chunks(rows: int) -> int:
    # a fixed number of row chunks (not the thread count): the threads stay balanced, and each
    # row is computed the same way whatever the chunking, so results do not depend on it
    return min(rows, 64)


def _chunk(start: int, stop: int, chunks: int, c: int) -> tuple[int, int]:
    rows = stop - start
    return start + c * rows // chunks, start + (c + 1) * rows // chunks


def _row_forces(
    xyz: FloatArray,
    i: int,
    j0: int,
    par: FloatArray,
    s: FloatArray,
    f: FloatArray,
    piece: NDArray[np.int64],
) -> None:
    # s[j] = |p_j - p_i| and f[j] = F(s[j] - d) for j >= j0, in passes the compiler vectorises
    x, y, z = xyz[0], xyz[1], xyz[2]
    n = x.shape[0]
    d, lo, hi = par[0], par[1], par[2]
    n_edges = (par.shape[0] - 7) // 5  # K - 1 inner edges, then K rows of 4 coefficients
    edges = par[3 : 3 + n_edges]
    coef = par[3 + n_edges :].reshape((n_edges + 1, 4))
    xi, yi, zi = x[i], y[i], z[i]
    for j in range(j0, n):
        dx = x[j] - xi
        dy = y[j] - yi
        dz = z[j] - zi
        s[j] = math.sqrt(dx * dx + dy * dy + dz * dz)
        f[j] = min(max(s[j] - d, lo), hi)  # the clipped input u
        piece[j] = 0
    for e in range(edges.shape[0]):
        edge = edges[e]
        for j in range(j0, n):
            piece[j] += f[j] > edge
    linear = True
    for k in range(coef.shape[0]):
        linear = linear and coef[k, 2] == 0.0 and coef[k, 3] == 1.0
    if linear:
        for j in range(j0, n):
            k = piece[j]
            f[j] = coef[k, 0] * f[j] + coef[k, 1]
    else:
        for j in range(j0, n):
            k = piece[j]
            f[j] = (coef[k, 0] * f[j] + coef[k, 1]) / (coef[k, 2] * f[j] + coef[k, 3])


def _field_rows(xyz: FloatArray, start: int, stop: int, par: FloatArray, out: FloatArray) -> None:
    # par = [d, lo, hi, edges..., coef...]; out[i] = (v_i, nearest distance), shape (N, 4)
    x, y, z = xyz[0], xyz[1], xyz[2]
    n = x.shape[0]
    chunks = _chunks(stop - start)
    for c in prange(chunks):  # buffers once per chunk: allocating per row stops the threads
        s, f, piece = _buffers(n)
        for i in range(*_chunk(start, stop, chunks, c)):
            _row_forces(xyz, i, 0, par, s, f, piece)
            s[i] = math.inf  # no self term, and not the nearest robot
            xi, yi, zi = x[i], y[i], z[i]
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            best = math.inf
            zeros = 0
            for j in range(n):
                g = f[j] / s[j] if s[j] > 0.0 else 0.0
                a0 += g * (x[j] - xi)
                a1 += g * (y[j] - yi)
                a2 += g * (z[j] - zi)
                best = min(best, s[j])
                zeros += s[j] == 0.0
            if zeros:  # coincident robots: direction sign(j - i) e_1
                for j in range(n):
                    if s[j] == 0.0:
                        a0 += f[j] if j > i else -f[j]
            out[i, 0] = a0
            out[i, 1] = a1
            out[i, 2] = a2
            out[i, 3] = best


def _energy_rows(xyz: FloatArray, start: int, stop: int, par: FloatArray, out: FloatArray) -> None:
    # row t pairs robot t with the robots after it and robot n-1-t with the robots after that
    # one: every iteration does n-1 pairs, so the threads stay balanced.
    n = xyz.shape[1]
    chunks = _chunks(stop - start)
    for c in prange(chunks):  # buffers once per chunk, as in _field_rows
        s, f, piece = _buffers(n)
        for t in range(*_chunk(start, stop, chunks, c)):
            total = 0.0
            for r in range(2):
                i = t if r == 0 else n - 1 - t
                if r == 1 and i <= t:
                    break
                _row_forces(xyz, i, i + 1, par, s, f, piece)
                part = 0.0
                for j in range(i + 1, n):
                    part += f[j] * s[j]
                total += part
            out[t] = total


def _extremes_rows(xyz: FloatArray, start: int, stop: int, out: FloatArray) -> None:
    x, y, z = xyz[0], xyz[1], xyz[2]
    n = x.shape[0]
    for i in prange(start, stop):
        xi, yi, zi = x[i], y[i], z[i]
        near = math.inf
        far = 0.0
        for j in range(n):
            dx = x[j] - xi
            dy = y[j] - yi
            dz = z[j] - zi
            s2 = dx * dx + dy * dy + dz * dz
            near = min(near, s2 if j != i else math.inf)
            far = max(far, s2)
        out[i, 0] = math.sqrt(near)
        out[i, 1] = math.sqrt(far)


#: numba's floating-point licences for the kernels: reassociation (so the sums vectorise, in an
#: order fixed at compile time), contraction to FMA, reciprocals; never "no NaN" or "no inf".
_FASTMATH = {"reassoc", "contract", "arcp", "nsz"}


@functools.cache
def compiled() -> dict[str, Callable[..., Any]]:
    """Import numba and wrap the kernels (compiled on first call, cached on disk).

    Returns the dispatchers by name: ``field``, ``energy``, ``extremes``, and the same three
    built without threads (``field-serial``, ...).
    """
    import numba

    namespace = globals()
    namespace["prange"] = numba.prange
    helper = numba.njit(cache=True, inline="always", fastmath=_FASTMATH)
    namespace["_row_forces"] = helper(_row_forces)
    namespace["_buffers"] = helper(_buffers)
    namespace["_chunks"] = helper(_chunks)
    namespace["_chunk"] = helper(_chunk)
    out: dict[str, Callable[..., Any]] = {}
    for parallel in (True, False):
        jit = numba.njit(cache=True, parallel=parallel, nogil=True, fastmath=_FASTMATH)
        tag = "" if parallel else "-serial"
        kernels = (("field", _field_rows), ("energy", _energy_rows), ("extremes", _extremes_rows))
        for name, fn in kernels:
            out[name + tag] = jit(fn if parallel else _serial_copy(fn))
    return out


def _serial_copy(fn: Callable[..., None]) -> Callable[..., None]:
    """``fn`` under another name, so its serial build has its own entry in numba's disk cache.

    numba keys a cached function by its qualified name and signature, not by ``parallel=``: two
    builds of one function would share the entry, and a process could load the serial code
    for the parallel dispatcher (measured: two threads then ran as one).
    """
    copy = types.FunctionType(
        fn.__code__, fn.__globals__, fn.__name__ + "_serial", fn.__defaults__, fn.__closure__
    )
    copy.__qualname__ = fn.__qualname__ + "_serial"
    copy.__module__ = fn.__module__
    return copy


def _kernel(name: str, pairs: int) -> Callable[..., Any]:
    # below PARALLEL_PAIRS pairs a parallel launch costs more than it saves (and much more on a
    # loaded machine); the serial build is the same code, so the result is the same
    return compiled()[name if pairs >= PARALLEL_PAIRS else name + "-serial"]


def max_threads() -> int:
    """Largest thread count the kernels may use (numba's ``NUMBA_NUM_THREADS``)."""
    import numba

    return int(getattr(numba.config, "NUMBA_NUM_THREADS"))  # noqa: B009 (untyped config)


def check_threads(count: object) -> int:
    """``count`` as a thread count; :class:`~fuzzynsb.errors.InputError` unless an integer >= 1.

    >>> check_threads(2)
    2
    """
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 1:
        raise InputError(f"workers must be a positive integer, got {count!r}", key="workers")
    return int(count)


@contextmanager
def threads(count: int | None) -> Iterator[None]:
    """Run the kernels with ``count`` threads inside the block (``None``: numba's current).

    ``count`` above :func:`max_threads` is capped; the previous count is restored on exit.
    """
    if count is None:
        yield
        return
    wanted = check_threads(count)
    import numba

    old = numba.get_num_threads()
    numba.set_num_threads(min(wanted, max_threads()))
    try:
        yield
    finally:
        numba.set_num_threads(old)


def _columns(positions: FloatArray) -> FloatArray:
    """Positions as a C-contiguous ``(3, N)`` array, zero rows for missing coordinates."""
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 2 or not 1 <= p.shape[1] <= 3:
        raise InputError(
            f"positions must have shape (N, n) with n in 1..3, got {p.shape}",
            key="positions",
            expected="an (N, n) array, n = 1, 2 or 3",
        )
    xyz = np.zeros((3, p.shape[0]), dtype=np.float64)
    xyz[: p.shape[1]] = p.T  # zero rows add exactly nothing to distances
    return xyz


def _params(table: ForceTable, distance: float) -> FloatArray:
    head = np.array([float(distance), table.lo, table.hi], dtype=np.float64)
    return np.concatenate([head, table.edges, table.coef.ravel()])


def _row_blocks(n: int, count: int) -> Iterator[tuple[int, int]]:
    step = max(1, ROW_PAIRS // max(n, 1))
    for lo in range(0, count, step):
        yield lo, min(lo + step, count)


def field(
    positions: FloatArray, table: ForceTable, distance: float, *, workers: int | None = None
) -> tuple[FloatArray, float]:
    """Eq. (8)'s field and the smallest pair distance, compiled (see the module docstring).

    Parameters
    ----------
    positions:
        Shape ``(N, n)``, ``n`` in 1..3.
    table:
        The force, from :func:`force_table`.
    distance:
        ``d``.
    workers:
        Threads (default: numba's current count); the result does not depend on it.

    Returns
    -------
    velocity, min_distance:
        As :func:`fuzzynsb.swarm.dynamics.pair_field`.
    """
    xyz = _columns(positions)
    n, dim = np.shape(positions)
    if n < 2:
        return np.zeros((n, dim), dtype=np.float64), math.inf
    if not np.all(np.isfinite(xyz)):
        raise InputError("positions are not finite", key="positions", expected="finite numbers")
    out = np.empty((n, 4), dtype=np.float64)
    kernel = _kernel("field", n * n)
    par = _params(table, distance)
    with threads(workers):
        for lo, hi in _row_blocks(n, n):
            kernel(xyz, lo, hi, par, out)
    return np.ascontiguousarray(out[:, :dim]), float(out[:, 3].min())


def pair_energy(
    positions: FloatArray,
    force: ForceTable | Callable[[FloatArray], Any],
    distance: float,
    *,
    workers: int | None = None,
) -> float:
    """:math:`\\sum_{i<j} F(s_{ij} - d)\\, s_{ij}` (so :math:`\\dot V` is minus this).

    ``force`` is a :class:`ForceTable`, a design's ``force`` (compiled when it has a table) or
    any vectorised ``F`` (blocks of rows in numpy, :data:`BLOCK` pair entries at a time).
    Memory :math:`O(N)` (compiled) or :math:`O(\\text{BLOCK})`; the order of the sum is fixed
    (independent of ``workers``).

    >>> import numpy as np
    >>> from fuzzynsb.fuzzy.design import build_design
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> design = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
    >>> p = np.array([[0.0], [4.0], [20.0]])  # -2.4 + 20 + 9.6
    >>> round(pair_energy(p, design.force, 10.0), 12), round(pair_energy(p, np.tanh, 10.0), 6)
    (27.2, 31.999852)
    """
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    table = force if isinstance(force, ForceTable) else force_table(force)
    n = p.shape[0]
    if n < 2:
        return 0.0
    if table is None or p.shape[1] > 3:
        if isinstance(force, ForceTable):  # pragma: no cover - a table always has n <= 3 here
            raise InputError("positions have more than 3 columns", key="positions")
        return _numpy_energy(p, force, float(distance))
    if not np.all(np.isfinite(p)):
        return math.nan
    xyz = _columns(p)
    half = (n + 1) // 2
    out = np.zeros(half, dtype=np.float64)
    kernel = _kernel("energy", n * n)
    par = _params(table, distance)
    with threads(workers):
        for lo, hi in _row_blocks(n, half):
            kernel(xyz, lo, hi, par, out)
    return float(math.fsum(out.tolist()))


#: Pair entries per block of the numpy fallbacks (2**17 float64 = 1 MiB per buffer).
BLOCK = 1 << 17


def _numpy_energy(p: FloatArray, force: Callable[[FloatArray], Any], d: float) -> float:
    n = p.shape[0]
    rows = max(1, BLOCK // n)
    total = []
    for lo in range(0, n - 1, rows):
        hi = min(lo + rows, n - 1)
        diff = p[None, lo + 1 :, :] - p[lo:hi, None, :]  # robot lo + r against lo + 1 + c
        s = np.sqrt(np.einsum("rck,rck->rc", diff, diff))
        later = np.arange(lo + 1, n)[None, :] > np.arange(lo, hi)[:, None]
        f = np.asarray(force(s - d), dtype=np.float64)
        total.append(float(np.sum(np.where(later, f * s, 0.0))))
    return float(math.fsum(total))


def pair_extremes(positions: FloatArray, *, workers: int | None = None) -> tuple[float, float]:
    """Smallest and largest distance between two distinct robots, memory :math:`O(N)`.

    Compiled for 1-3 columns, else in numpy blocks; ``(inf, 0.0)`` for fewer than two robots,
    ``(nan, nan)`` for non-finite positions.

    >>> import numpy as np
    >>> pair_extremes(np.array([[0.0, 0.0], [3.0, 4.0], [1.0, 1.0]]))
    (1.4142135623730951, 5.0)
    """
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    n = p.shape[0]
    if n < 2:
        return math.inf, 0.0
    if not np.all(np.isfinite(p)):
        return math.nan, math.nan
    if p.shape[1] > 3:
        near, far = math.inf, 0.0
        rows = max(1, BLOCK // n)
        for lo in range(0, n, rows):
            hi = min(lo + rows, n)
            diff = p[None, :, :] - p[lo:hi, None, :]
            s2 = np.einsum("rck,rck->rc", diff, diff)
            far = max(far, float(s2.max()))
            s2[np.arange(hi - lo), np.arange(lo, hi)] = math.inf
            near = min(near, float(s2.min()))
        return math.sqrt(near), math.sqrt(far)
    xyz = _columns(p)
    out = np.empty((n, 2), dtype=np.float64)
    kernel = _kernel("extremes", n * n)
    with threads(workers):
        for lo, hi in _row_blocks(n, n):
            kernel(xyz, lo, hi, out)
    return float(out[:, 0].min()), float(out[:, 1].max())
