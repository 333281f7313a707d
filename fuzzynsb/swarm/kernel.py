"""The compiled pair kernels (numba): eq. (8)'s field, the :math:`\\dot V` sum, pair extremes.

The kernels compute, fused in one pass over the pairs, the distance :math:`s_{ij}`, the force
:math:`F(s_{ij} - d)` from the design's exact piecewise form
(:attr:`fuzzynsb.fuzzy.design.Design.pieces`: affine or linear-fractional pieces, inputs
clipped to the input universe), the gain and the sum

.. math::

    v_i = \\sum_{j \\ne i} F(s_{ij} - d)\\, \\frac{p_j - p_i}{s_{ij}},

with no temporary array of more than :math:`O(N)` entries. By default (:func:`field`) each
unordered pair :math:`\\{i, j\\}` is evaluated **once** and its term :math:`w_{ij}` added to
robot ``i`` and subtracted from robot ``j`` (the term is antisymmetric, :math:`w_{ji} =
-w_{ij}` exactly in floating point, as :math:`s_{ji}` and :math:`s_{ij}` are the same number):
half the work of evaluating every ordered pair. The pairs are tiled in a fixed way
(:func:`fuzzynsb.swarm.loops.pair_tiles`): rows in groups of 16, columns in blocks of 512, the
row groups dealt to :data:`PAIR_CHUNKS` chunks, each chunk accumulating into its own
``(3, N)`` buffer, and the buffers summed in chunk order. ``symmetric=False`` runs the row
kernel instead (each robot against every other one, each ordered pair evaluated).

**Determinism.** The tiling, the chunks and the order of every sum depend on ``N`` only, and the
kernels are compiled without fast-math licences, so **the result is bit-identical whatever the
number of threads**, whatever the number of rows per call, serial or parallel build. It
differs from the row kernel and from the numpy path in the last bits (another order of
addition; the tests bound the difference against exact and brute-force references).
Coincident robots follow the rule of :mod:`fuzzynsb.swarm.dynamics` (direction
:math:`\\operatorname{sign}(j - i)\\, e_1`).

Designs without exact pieces (``defuzzify: centroid``, gaussian sets) and plain force
functions have no table (:func:`force_table` returns ``None``); the callers then use the
blocked numpy path of :mod:`fuzzynsb.swarm.dynamics` (memory :math:`O(\\text{chunk}\\cdot N)`).

Compilation
-----------
Importing this module neither imports numba nor compiles anything: the kernels are compiled on
their first call (several seconds, see ``docs/performance.rst``) and cached on disk
(``cache=True``: numba's cache next to this file, or in the user's cache directory when that is
read-only), so a later process loads them in a fraction of a second. The rows are processed a
block at a time (:data:`ROW_PAIRS` pairs per call), so Ctrl-C stops a large evaluation within a
fraction of a second and no thread keeps working afterwards.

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
from fuzzynsb.swarm import loops

__all__ = [
    "BLOCK",
    "JIT_OPTIONS",
    "PAIR_CHUNKS",
    "PARALLEL_PAIRS",
    "ROW_CHUNKS",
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

#: Chunks of the symmetric kernel (fixed, so the result does not depend on the thread count;
#: its buffers take ``24 * PAIR_CHUNKS * N`` bytes, and it keeps up to this many threads busy).
PAIR_CHUNKS = 8

#: Row chunks of the other kernels (at most; fixed, as :data:`PAIR_CHUNKS`).
ROW_CHUNKS = 64

#: The bits of ``+inf`` as int64 (the kernels compare non-negative floats by their bits).
_INF_BITS = 0x7FF0000000000000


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


# --------------------------------------------------------------------------- compilation

#: The options of every kernel (and of the benchmark's reference loop): no fast-math licence,
#: so every build (parallel or serial, compiled in any process) performs the same IEEE
#: operations in the order the source gives (the sums are split into fixed lanes by hand, see
#: :mod:`fuzzynsb.swarm.loops`, so they still vectorise). ``error_model="numpy"``: a float
#: division by zero would give inf or NaN instead of raising, which lets divisions vectorise
#: (the kernels never divide by zero: a zero distance gets the gain 0).
JIT_OPTIONS: dict[str, Any] = {"error_model": "numpy"}

_HELPERS = (
    "_distances",
    "_forces",
    "_gains",
    "_lanes",
    "_row_sum",
    "_scatter",
    "_share",
    "_partner",
    "_block",
    "_block_gains",
)
_KERNELS = (
    ("pairs", loops.pair_tiles),
    ("field", loops.field_rows),
    ("energy", loops.energy_rows),
    ("extremes", loops.extremes_rows),
)


@functools.cache
def compiled() -> dict[str, Callable[..., Any]]:
    """Import numba and wrap the kernels of :mod:`fuzzynsb.swarm.loops` (compiled on first call).

    Returns the dispatchers by name: ``pairs`` (:func:`~fuzzynsb.swarm.loops.pair_tiles`),
    ``field``, ``energy``, ``extremes``, and the same four built without threads
    (``pairs-serial``, ...). Compiled code is cached on disk.
    """
    import numba

    namespace = vars(loops)
    namespace["prange"] = numba.prange
    helper = numba.njit(cache=True, inline="always", **JIT_OPTIONS)
    for name in _HELPERS:
        namespace[name] = helper(namespace[name])
    out: dict[str, Callable[..., Any]] = {}
    for parallel in (True, False):
        jit = numba.njit(cache=True, parallel=parallel, nogil=True, **JIT_OPTIONS)
        tag = "" if parallel else "-serial"
        for name, fn in _KERNELS:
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
    positions: FloatArray,
    table: ForceTable,
    distance: float,
    *,
    workers: int | None = None,
    symmetric: bool = True,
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
    symmetric:
        Evaluate each unordered pair once and add its term to both robots (default), or each
        robot's row of ordered pairs on its own (``False``: the row kernel, half as fast).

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
    par = _params(table, distance)
    with threads(workers):
        if symmetric:
            v, near = _pair_field(xyz, par)
        else:
            v, near = _row_field(xyz, par)
    return np.ascontiguousarray(v[:dim].T), float(near.view(np.float64).min())


def _pair_field(xyz: FloatArray, par: FloatArray) -> tuple[FloatArray, NDArray[np.int64]]:
    # the symmetric kernel: fixed chunks, each with its own (3, N) buffer, summed in order
    n = xyz.shape[1]
    groups = -(-n // loops.ROWS)
    chunks = min(PAIR_CHUNKS, groups)
    buf = np.zeros((chunks, 3, n), dtype=np.float64)
    near = np.full(chunks, _INF_BITS, dtype=np.int64)
    kernel = _kernel("pairs", n * n)
    step = 2 * chunks * max(1, ROW_PAIRS // (2 * chunks * loops.ROWS * n))  # whole rounds
    for lo in range(0, groups, step):
        kernel(xyz, par, lo, min(lo + step, groups), chunks, buf, near)
    total = buf[0]
    for c in range(1, chunks):
        total += buf[c]
    return total, near


def _row_field(xyz: FloatArray, par: FloatArray) -> tuple[FloatArray, NDArray[np.int64]]:
    n = xyz.shape[1]
    out = np.empty((n, 3), dtype=np.float64)
    near = np.empty(n, dtype=np.int64)
    kernel = _kernel("field", n * n)
    for lo, hi in _row_blocks(n, n):
        kernel(xyz, lo, hi, min(hi - lo, ROW_CHUNKS), par, out, near)
    return out.T, near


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
            kernel(xyz, lo, hi, min(hi - lo, ROW_CHUNKS), par, out)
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
    half = (n + 1) // 2
    out = np.zeros((half, 2), dtype=np.int64)  # bits of squared distances, paired rows
    kernel = _kernel("extremes", n * n // 2)
    with threads(workers):
        for lo, hi in _row_blocks(n, half):
            kernel(xyz, lo, hi, min(hi - lo, ROW_CHUNKS), out)
    near, far = out.view(np.float64).min(axis=0)[0], out.view(np.float64).max(axis=0)[1]
    return math.sqrt(float(near)), math.sqrt(float(far))
