"""Pure swarm aggregation, eq. (8) of the paper: the pair field, compiled or chunked numpy.

The aggregation dynamics are

.. math::

    \\dot p_i = \\sum_{j \\ne i} F(s_{ij} - d)\\, \\frac{p_j - p_i}{s_{ij}},
    \\qquad s_{ij} = \\lVert p_j - p_i \\rVert,

with ``F`` the fuzzy force and ``d = sigma_s*`` the desired distance. When ``F`` is a design's
force with an exact piecewise form (``design.force``, with
:attr:`~fuzzynsb.fuzzy.design.Design.pieces`; 1-3 dimensions), :func:`pair_field` runs the
compiled kernel of :mod:`fuzzynsb.swarm.kernel` (each unordered pair once, memory
:math:`O(N)`, parallel, bit-identical for any number of threads). Any other
force (centroid designs, gaussian sets, a plain function) takes the numpy path
(:func:`numpy_pair_field`): the pair terms are antisymmetric, so each unordered pair ``i < j``
is evaluated once and added to robot ``i`` and subtracted from robot ``j``; pairs are processed
for a block (``chunk``) of robots ``i`` at a time against the robots ``j >= i``, so memory is
:math:`O(\\text{chunk} \\cdot N)` instead of :math:`O(N^2)`. The two paths agree to rounding
(``tests/swarm/test_kernel.py``).

Coincident robots
-----------------
When two distinct robots sit at exactly the same point (``s_ij = 0``) the direction
:math:`(p_j - p_i)/s_{ij}` is undefined. This module defines it deterministically as
:math:`\\operatorname{sign}(j - i)\\, e_1` (the first coordinate axis, pointing from the
lower-indexed robot to the higher-indexed one). The rule is antisymmetric, so the centroid is
still invariant, and with the usual repulsive ``F(-d) < 0`` the lower-indexed robot is pushed
towards :math:`-e_1` and the higher-indexed one towards :math:`+e_1`: coincident robots separate
instead of staying glued together, and no NaN is ever produced. Nearly coincident pairs (closer
than :math:`10^{-6}` of the swarm's extent) are summed with exact differences instead of the
faster matrix-product form of the numpy path, to avoid cancellation (the compiled kernel always
uses exact differences).

Examples
--------
>>> import numpy as np
>>> force = lambda u: np.clip(u / 10.0, -1.0, 1.0)
>>> p = np.array([[0.0, 0.0], [20.0, 0.0]])
>>> aggregation_velocity(p, force, 10.0)
array([[ 1.,  0.],
       [-1.,  0.]])
>>> run = aggregate(p, force, 10.0, dt=0.5, max_steps=200)
>>> run.status, round(float(np.linalg.norm(run.positions[1] - run.positions[0])), 3)
('converged', 10.0)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError, SimulationError
from fuzzynsb.swarm import kernel

__all__ = [
    "AggregationRun",
    "ForceFunction",
    "SwarmShape",
    "aggregate",
    "aggregation_velocity",
    "default_chunk",
    "euler",
    "min_pair_distance",
    "numpy_pair_field",
    "pair_field",
    "swarm_shape",
]

#: A vectorised force law ``F(u)``: float64 array of any shape to an array of the same shape.
ForceFunction = Callable[[NDArray[np.float64]], NDArray[np.float64]]

#: Number of pair entries processed per chunk by default (2**17 float64 = 1 MiB per buffer).
_CHUNK_ELEMENTS = 1 << 17

#: Pairs closer than this fraction of the swarm's extent are summed with exact differences.
_NEAR = 1e-6

#: Swarms up to this size are evaluated in one block by default.
_SMALL = 64


def default_chunk(n_robots: int) -> int:
    """Rows per block used when ``chunk`` is ``None``: about 2**17 pair entries per block.

    Above 64 robots a block has at most a quarter of the rows: a block of rows ``lo..hi``
    evaluates columns ``lo..N``, so fewer rows per block waste less on the pairs ``j <= i``.

    >>> default_chunk(20000)
    6
    >>> default_chunk(200), default_chunk(10)
    (50, 10)
    """
    n = max(int(n_robots), 1)
    rows = min(n, _CHUNK_ELEMENTS // n)
    if n > _SMALL:
        rows = min(rows, -(-n // 4))
    return max(1, rows)


def _as_positions(positions: NDArray[np.float64]) -> NDArray[np.float64]:
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 2:
        raise InputError(
            f"positions must be a 2-D array, got shape {p.shape}",
            key="positions",
            expected="an (N, n) array",
        )
    return p


def _check_distance(distance: float) -> float:
    d = float(distance)
    if not (math.isfinite(d) and d > 0):
        raise InputError(f"distance must be positive, got {distance!r}", key="distance")
    return d


def _check_chunk(chunk: int | None, n: int) -> int:
    if chunk is None:
        return default_chunk(n)
    if isinstance(chunk, bool) or not isinstance(chunk, int | np.integer) or chunk < 1:
        raise InputError(f"chunk must be a positive integer, got {chunk!r}", key="chunk")
    return int(chunk)


def pair_field(
    positions: NDArray[np.float64],
    force: ForceFunction,
    distance: float,
    *,
    chunk: int | None = None,
    workers: int | None = None,
) -> tuple[NDArray[np.float64], float]:
    """Right side of eq. (8) and the smallest pair distance, in one pass.

    Parameters
    ----------
    positions:
        Robot positions, shape ``(N, n)``.
    force:
        Vectorised force law ``F(u)`` of the distance error ``u = s - d``. A design's
        ``design.force`` with exact pieces runs the compiled kernel
        (:func:`fuzzynsb.swarm.kernel.field`, memory :math:`O(N)`) for ``n <= 3`` and finite
        positions; anything else runs :func:`numpy_pair_field`.
    distance:
        Desired distance ``d > 0``.
    chunk:
        Robots per block of the numpy path (default :func:`default_chunk`); its memory is
        about ``8 * chunk * N`` bytes per temporary buffer (a few buffers). The kernel does
        not use it.
    workers:
        Threads of the compiled kernel (default: numba's, ``NUMBA_NUM_THREADS``); the result
        does not depend on it. The numpy path runs in the calling thread.

    Returns
    -------
    velocity:
        Shape ``(N, n)``: :math:`\\sum_{j\\ne i} F(s_{ij}-d)(p_j-p_i)/s_{ij}`.
    min_distance:
        :math:`\\min_{i \\ne j} s_{ij}` (``inf`` for fewer than two robots).

    Examples
    --------
    >>> import numpy as np
    >>> v, smin = pair_field(np.array([[0.0], [3.0], [7.0]]), lambda u: u, 5.0)
    >>> np.round(v.ravel(), 12).tolist(), smin
    ([0.0, 1.0, -1.0], 3.0)
    """
    p = _as_positions(positions)
    d = _check_distance(distance)
    c = _check_chunk(chunk, p.shape[0])
    if workers is not None:
        kernel.check_threads(workers)
    table = kernel.force_table(force)
    if table is not None and 1 <= p.shape[1] <= 3 and p.shape[0] >= 2 and np.all(np.isfinite(p)):
        return kernel.field(p, table, d, workers=workers)
    return numpy_pair_field(p, force, d, chunk=c)


def numpy_pair_field(
    positions: NDArray[np.float64],
    force: ForceFunction,
    distance: float,
    *,
    chunk: int | None = None,
) -> tuple[NDArray[np.float64], float]:
    """:func:`pair_field` in chunked numpy, for any vectorised ``force`` (one thread).

    Each unordered pair is evaluated once; memory is :math:`O(\\text{chunk} \\cdot N)`.

    >>> import numpy as np
    >>> numpy_pair_field(np.array([[0.0, 0.0], [0.0, 4.0]]), np.tanh, 4.0)
    (array([[0., 0.],
           [0., 0.]]), 4.0)
    """
    p = _as_positions(positions)
    d = _check_distance(distance)
    n_rob, dim = p.shape
    out = np.zeros((n_rob, dim), dtype=np.float64)
    if n_rob < 2:
        return out, math.inf
    c = min(_check_chunk(chunk, n_rob), n_rob)
    # The dynamics are translation invariant: centring the positions keeps the matrix-product
    # form below accurate when the swarm is far from the origin.
    q = p - p.mean(axis=0)
    extent = float(np.max(np.abs(q))) if np.all(np.isfinite(q)) else math.inf
    near = _NEAR * max(extent, d)
    cols = [np.ascontiguousarray(q[:, k]) for k in range(dim)]
    lower = np.tri(c, dtype=bool)  # [r, j] with j <= r, shared by every block

    def block(lo: int) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        # Rows lo..hi against columns lo..N; each unordered pair i < j is visited once and
        # gives +w to robot i and -w to robot j (antisymmetry).
        hi = min(lo + c, n_rob)
        rows = hi - lo
        width = n_rob - lo
        s = np.zeros((rows, width), dtype=np.float64)
        tmp = np.empty((rows, width), dtype=np.float64)
        for k in range(dim):
            np.subtract(cols[k][None, lo:], cols[k][lo:hi, None], out=tmp)
            np.multiply(tmp, tmp, out=tmp)
            np.add(s, tmp, out=s)
        np.sqrt(s, out=s)
        np.subtract(s, d, out=tmp)
        f = np.asarray(force(tmp), dtype=np.float64)
        if f.shape != s.shape:
            raise InputError(
                f"force returned shape {f.shape} for input shape {s.shape}",
                key="force",
                expected="an array of the same shape as its input",
            )
        s[:, :rows][lower[:rows, :rows]] = np.inf  # pairs j <= i: self, or seen by row j
        row_min = s.min(axis=1)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            g = np.divide(f, s, out=tmp)
        slow = np.flatnonzero(row_min < near)
        g[slow] = 0.0
        with np.errstate(invalid="ignore", over="ignore"):
            row_part = g @ q[lo:]
            row_part -= g.sum(axis=1)[:, None] * q[lo:hi]
            col_part = g.T @ q[lo:hi]
            col_part -= g.sum(axis=0)[:, None] * q[lo:]
        if slow.size:  # rare: nearly or exactly coincident robots, exact differences
            # rows `slow` against columns lo..N at once, (k, width, n) <= chunk * N * n entries
            diff = p[None, lo:, :] - p[lo + slow, None, :]
            sr = np.sqrt(np.einsum("rjk,rjk->rj", diff, diff))
            later = np.arange(width)[None, :] > slow[:, None]  # pairs i < j only
            fr = np.asarray(force(sr - d), dtype=np.float64)
            fr[~later] = 0.0
            pos = sr > 0
            gr = np.zeros_like(sr)
            np.divide(fr, sr, out=gr, where=pos)
            w = gr[:, :, None] * diff
            w[:, :, 0] += np.where(pos, 0.0, fr)  # coincident: direction +e_1 from i to j
            row_part[slow] += w.sum(axis=1)
            col_part -= w.sum(axis=0)
            row_min[slow] = np.where(later, sr, np.inf).min(axis=1)
        col_part[:rows] += row_part
        return col_part, row_min, float(row_min.min()) if rows else math.inf

    overall_min = math.inf
    for lo in range(0, n_rob, c):
        part, _, smin = block(lo)
        out[lo:] += part  # accumulated in block order
        overall_min = min(overall_min, smin)
    return out, overall_min


def aggregation_velocity(
    positions: NDArray[np.float64],
    force: ForceFunction,
    distance: float,
    *,
    chunk: int | None = None,
    workers: int | None = None,
) -> NDArray[np.float64]:
    """Right side of eq. (8) for every robot.

    .. math::

        v_i = \\sum_{j \\ne i} F(s_{ij} - d)\\,\\frac{p_j - p_i}{s_{ij}}

    Parameters
    ----------
    positions:
        Shape ``(N, n)``.
    force:
        Vectorised ``F(u)``.
    distance:
        Desired distance ``d > 0``.
    chunk, workers:
        Robots per block (memory bound) and threads; see :func:`pair_field`.

    Returns
    -------
    numpy.ndarray
        Shape ``(N, n)``. Coincident robots follow the rule in the module docstring.

    Examples
    --------
    >>> import numpy as np
    >>> aggregation_velocity(np.array([[0.0, 0.0], [0.0, 0.0]]), lambda u: u / 10, 10.0)
    array([[-1.,  0.],
           [ 1.,  0.]])
    """
    v, _ = pair_field(positions, force, distance, chunk=chunk, workers=workers)
    return v


def min_pair_distance(positions: NDArray[np.float64], *, chunk: int | None = None) -> float:
    """Smallest distance between two distinct robots (``inf`` for fewer than two).

    >>> import numpy as np
    >>> min_pair_distance(np.array([[0.0, 0.0], [3.0, 4.0], [10.0, 0.0]]))
    5.0
    """
    p = _as_positions(positions)
    n_rob = p.shape[0]
    if n_rob < 2:
        return math.inf
    c = min(_check_chunk(chunk, n_rob), n_rob)
    if 1 <= p.shape[1] <= 3 and np.all(np.isfinite(p)):
        return kernel.pair_extremes(p)[0]  # compiled, memory O(N)
    best = math.inf
    for lo in range(0, n_rob, c):
        hi = min(lo + c, n_rob)
        diff = p[None, :, :] - p[lo:hi, None, :]
        s2 = np.einsum("ijk,ijk->ij", diff, diff)
        diag = np.arange(hi - lo)
        s2[diag, lo + diag] = np.inf
        best = min(best, float(s2.min()))
    return math.sqrt(best)


@dataclass(frozen=True)
class SwarmShape:
    """Size of a swarm around its centroid.

    Attributes
    ----------
    centroid:
        :math:`p_c = \\frac1N \\sum_i p_i`.
    max_radius:
        :math:`\\max_i \\lVert e_i \\rVert` (farthest robot), :math:`e_i = p_i - p_c`.
    nearest_radius:
        :math:`\\min_i \\lVert e_i \\rVert` (the paper's ``R``, Table 1).
    rms_radius:
        :math:`\\sqrt{\\frac1N \\sum_i \\lVert e_i \\rVert^2}`.
    sum_sq:
        :math:`\\sum_i \\lVert e_i \\rVert^2`.
    lyapunov:
        :math:`V = \\frac12 \\sum_i \\lVert e_i \\rVert^2`.
    """

    centroid: tuple[float, ...]
    max_radius: float
    nearest_radius: float
    rms_radius: float
    sum_sq: float
    lyapunov: float


def swarm_shape(positions: NDArray[np.float64]) -> SwarmShape:
    """Centroid, radii and :math:`V` of a swarm.

    >>> import numpy as np
    >>> sh = swarm_shape(np.array([[0.0, 0.0], [2.0, 0.0], [4.0, 0.0]]))
    >>> sh.max_radius, sh.nearest_radius, sh.sum_sq
    (2.0, 0.0, 8.0)
    """
    p = _as_positions(positions)
    if p.shape[0] == 0:
        raise InputError("a swarm needs at least one robot", key="positions")
    c = p.mean(axis=0)
    e = p - c
    r2 = np.einsum("ij,ij->i", e, e)
    r = np.sqrt(r2)
    total = float(r2.sum())
    return SwarmShape(
        centroid=tuple(float(x) for x in c),
        max_radius=float(r.max()),
        nearest_radius=float(r.min()),
        rms_radius=math.sqrt(total / p.shape[0]),
        sum_sq=total,
        lyapunov=0.5 * total,
    )


@dataclass(frozen=True)
class AggregationRun:
    """Result of :func:`aggregate` (and of :func:`euler`, the loop it runs).

    Attributes
    ----------
    positions:
        Final positions, shape ``(N, n)``.
    steps:
        Euler steps taken.
    time:
        Simulated time ``steps * dt``.
    converged:
        Whether the largest speed fell below ``tol * distance``.
    status:
        ``"converged"`` or ``"max-steps"``.
    max_speed:
        Largest robot speed at the final positions.
    """

    positions: NDArray[np.float64]
    steps: int
    time: float
    converged: bool
    status: str
    max_speed: float


def aggregate(
    positions: NDArray[np.float64],
    force: ForceFunction,
    distance: float,
    *,
    dt: float,
    max_steps: int,
    tol: float = 1e-6,
    chunk: int | None = None,
    max_travel: float | None = None,
    workers: int | None = None,
) -> AggregationRun:
    """Integrate eq. (8) with explicit Euler, :math:`p[k+1] = p[k] + v[k]\\,\\Delta t`.

    Stops as soon as :math:`\\max_i \\lVert v_i \\rVert < \\text{tol}\\cdot d` (converged) or
    after ``max_steps`` steps.

    Parameters
    ----------
    positions:
        Initial positions ``(N, n)``; not modified.
    force, distance, chunk, workers:
        As in :func:`aggregation_velocity`.
    dt:
        Time step, ``> 0``.
    max_steps:
        Largest number of steps, ``>= 0``.
    tol:
        Convergence threshold relative to ``distance``.
    max_travel:
        Largest distance a robot may move in one step (default ``distance``); a larger step
        means ``dt`` is too coarse for the dynamics and raises :class:`SimulationError`.

    Raises
    ------
    SimulationError
        As :func:`euler`, the loop this runs.

    Examples
    --------
    >>> import numpy as np
    >>> p0 = np.array([[0.0], [30.0], [70.0]])
    >>> run = aggregate(p0, lambda u: np.clip(u / 10, -1, 1), 10.0, dt=0.2, max_steps=5000)
    >>> run.converged, bool(abs(run.positions.mean() - p0.mean()) < 1e-9)
    (True, True)
    """
    p = _as_positions(positions)
    d = _check_distance(distance)
    step_dt = float(dt)
    if not (math.isfinite(step_dt) and step_dt > 0):
        raise InputError(f"dt must be positive, got {dt!r}", key="dt")
    if isinstance(max_steps, bool) or not isinstance(max_steps, int | np.integer) or max_steps < 0:
        raise InputError(f"max_steps must be an integer >= 0, got {max_steps!r}", key="max_steps")
    bound = d if max_travel is None else float(max_travel)
    if not (bound > 0):
        raise InputError(f"max_travel must be positive, got {max_travel!r}", key="max_travel")

    def velocity(q: NDArray[np.float64], _step: int) -> NDArray[np.float64]:
        return aggregation_velocity(q, force, d, chunk=chunk, workers=workers)

    return euler(
        p,
        velocity,
        dt=step_dt,
        max_steps=int(max_steps),
        threshold=float(tol) * d,
        max_travel=bound,
        hint="or check the force law",
    )


def euler(
    positions: NDArray[np.float64],
    velocity: Callable[[NDArray[np.float64], int], NDArray[np.float64]],
    *,
    dt: float,
    max_steps: int,
    threshold: float,
    max_travel: float,
    travel_key: str = "max_travel",
    hint: str = "",
    after_step: Callable[[int, NDArray[np.float64]], None] | None = None,
) -> AggregationRun:
    """The explicit Euler loop :math:`p[k+1] = p[k] + v(p[k])\\,\\Delta t` of every run.

    :func:`aggregate` and :func:`fuzzynsb.swarm.simulate.simulate` both step with it. At each
    state (the initial one included) ``velocity(p, k)`` is evaluated once; the run stops when
    the largest speed is below ``threshold`` (converged) or after ``max_steps`` steps.

    Parameters
    ----------
    positions:
        Initial positions ``(N, n)``; not modified.
    velocity:
        ``velocity(p, k)``: the velocities at state ``p`` of step ``k`` (it may record
        per-step figures; ``p`` must not be kept, it is updated in place).
    dt, max_steps, threshold, max_travel:
        Step, largest number of steps, convergence speed and largest move per step (all
        validated by the caller).
    travel_key:
        Name of the travel bound in the error message.
    hint:
        Appended to the non-finite-velocity message.
    after_step:
        Called as ``after_step(k, p)`` after step ``k`` (``p`` = the new positions).

    Raises
    ------
    SimulationError
        On non-finite positions or velocities, or a step moving a robot farther than
        ``max_travel``; the message names the step and suggests a smaller ``dt``.

    Examples
    --------
    >>> import numpy as np
    >>> run = euler(np.array([[1.0]]), lambda p, k: -p, dt=0.5, max_steps=3, threshold=0.0,
    ...             max_travel=1.0)
    >>> run.positions.tolist(), run.steps, run.status
    ([[0.125]], 3, 'max-steps')
    """
    p = np.array(positions, dtype=np.float64)
    if not np.all(np.isfinite(p)):
        raise SimulationError("initial positions are not finite", step=0)
    more = f" {hint}" if hint else ""
    steps = 0
    speed = 0.0
    converged = False
    while True:
        v = velocity(p, steps)
        speeds = np.sqrt(np.einsum("ij,ij->i", v, v))
        speed = float(speeds.max()) if speeds.size else 0.0
        if not math.isfinite(speed):
            raise SimulationError(
                f"velocity is not finite; try a smaller dt (now {dt:g}){more}", step=steps
            )
        if speed < threshold:
            converged = True
            break
        if steps >= max_steps:
            break
        if speed * dt > max_travel:
            i = int(np.argmax(speeds))
            raise SimulationError(
                f"robot {i} would move {speed * dt:.4g} in one step, more than {travel_key} "
                f"= {max_travel:.4g}; try a smaller dt (now {dt:g})",
                step=steps,
            )
        p += v * dt
        steps += 1
        if not np.all(np.isfinite(p)):
            raise SimulationError(
                f"positions became non-finite; try a smaller dt (now {dt:g})", step=steps
            )
        if after_step is not None:
            after_step(steps, p)
    return AggregationRun(
        positions=p,
        steps=steps,
        time=steps * dt,
        converged=converged,
        status="converged" if converged else "max-steps",
        max_speed=speed,
    )
