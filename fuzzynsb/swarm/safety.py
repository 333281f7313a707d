"""The robot-robot safety task: no two robots closer than ``robots.safe_distance``.

Each robot treats every other robot within the safe distance :math:`r_s` as a moving point
obstacle: for a pair at distance :math:`s_{ij} < r_s` robot ``i`` gets the row and error

.. math::

    J_{ij} = \\frac{(p_i - p_j)^{\\mathsf T}}{s_{ij}},
    \\qquad \\tilde\\sigma_{ij} = s_{ij} - r_s < 0,

stacked with its obstacle rows at the top priority level (:mod:`fuzzynsb.swarm.multitask`;
``docs/nsb.rst`` argues the order). Both robots of a pair push apart, so the pair's distance
error decays at rate :math:`2|k_{vo}|`. Pairs are found with a k-d tree
(:class:`scipy.spatial.cKDTree`), so the cost grows with the number of close pairs, not
:math:`N^2`.

The rows act only inside :math:`r_s`, and where they conflict with obstacle rows the stack
gives a least-squares compromise, so on their own they do not keep the safe distance.
:func:`collision_filter`, applied to the composed velocity last, does: it projects the
velocities of all robots onto the barrier inequalities of every pair and obstacle, so that no
distance at or beyond its safe distance falls below it in an Euler step.

Examples
--------
>>> import numpy as np
>>> rows, errors = neighbour_rows(np.array([[0.0, 0.0], [3.0, 4.0], [50.0, 0.0]]), 6.0)
>>> rows.shape, errors.tolist()
((3, 1, 2), [[-1.0], [-1.0], [0.0]])
>>> rows[0, 0].tolist(), rows[1, 0].tolist()
([-0.6, -0.8], [0.6, 0.8])
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.swarm.nsb import obstacle_directions

__all__ = [
    "close_pairs",
    "collision_filter",
    "least_distance",
    "neighbour_rows",
    "pair_directions",
]


def close_pairs(positions: NDArray[np.float64], radius: float) -> NDArray[np.int64]:
    """Index pairs ``(i, j)``, ``i < j``, of robots strictly closer than ``radius``.

    Returns
    -------
    numpy.ndarray
        Shape ``(P, 2)``.

    >>> import numpy as np
    >>> close_pairs(np.array([[0.0], [1.0], [2.5]]), 1.5).tolist()
    [[0, 1]]
    """
    p = np.asarray(positions, dtype=np.float64)
    if len(p) < 2:
        return np.zeros((0, 2), dtype=np.int64)
    from scipy.spatial import cKDTree  # scipy only when the safety task runs (start-up)

    found = cKDTree(p).query_pairs(float(radius), output_type="ndarray")
    pairs: NDArray[np.int64] = np.asarray(found, dtype=np.int64).reshape(-1, 2)
    d = np.linalg.norm(p[pairs[:, 0]] - p[pairs[:, 1]], axis=1)
    out: NDArray[np.int64] = pairs[d < radius]
    return out


def pair_directions(
    positions: NDArray[np.float64], me: NDArray[np.int64], other: NDArray[np.int64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unit vectors :math:`(p_i - p_j)/s_{ij}` and distances :math:`s_{ij}` of index pairs.

    Two robots at the same point use :math:`\\mp e_1` (the lower index moves to
    :math:`-e_1`), the convention of the swarm task.

    >>> import numpy as np
    >>> unit, dist = pair_directions(np.array([[0.0, 0.0], [0.0, 2.0], [0.0, 0.0]]),
    ...                              np.array([0, 0]), np.array([1, 2]))
    >>> unit.tolist(), dist.tolist()
    ([[0.0, -1.0], [-1.0, 0.0]], [2.0, 0.0])
    """
    diff = positions[me] - positions[other]
    dist = np.sqrt(np.einsum("ij,ij->i", diff, diff))
    unit = np.zeros_like(diff)
    np.divide(diff, dist[:, None], out=unit, where=dist[:, None] > 0)
    same = dist == 0
    unit[same, 0] = np.where(me[same] < other[same], -1.0, 1.0)
    return unit, dist


def neighbour_rows(
    positions: NDArray[np.float64], safe_distance: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Safety-task rows and distance errors of every robot, padded to the most neighbours.

    Parameters
    ----------
    positions:
        Shape ``(N, n)``.
    safe_distance:
        :math:`r_s > 0`.

    Returns
    -------
    rows:
        Shape ``(N, K, n)``, :math:`(p_i - p_j)/s_{ij}` for the ``K`` (at most) neighbours
        of robot ``i`` closer than :math:`r_s`, zero rows after them. Two robots at the same
        point use :math:`\\mp e_1` (the lower index moves to :math:`-e_1`), the convention of
        the swarm task.
    errors:
        Shape ``(N, K)``, :math:`s_{ij} - r_s` (0 for padding).
    """
    p = np.asarray(positions, dtype=np.float64)
    n_rob, dim = p.shape
    pairs = close_pairs(p, safe_distance)
    if pairs.size == 0:
        return np.zeros((n_rob, 0, dim)), np.zeros((n_rob, 0))
    me = np.concatenate([pairs[:, 0], pairs[:, 1]])
    other = np.concatenate([pairs[:, 1], pairs[:, 0]])
    order = np.argsort(me, kind="stable")
    me, other = me[order], other[order]
    counts = np.bincount(me, minlength=n_rob)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    slot = np.arange(me.size) - starts[me]
    unit, dist = pair_directions(p, me, other)
    rows = np.zeros((n_rob, int(counts.max()), dim))
    errors = np.zeros((n_rob, int(counts.max())))
    rows[me, slot] = unit
    errors[me, slot] = dist - float(safe_distance)
    return rows, errors


def least_distance(g: NDArray[np.float64], h: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """The shortest ``x`` with ``g @ x >= h``, or ``None`` when no ``x`` meets them.

    Lawson and Hanson's least-distance programme, solved exactly (up to rounding) as the
    non-negative least-squares problem :math:`\\min_{u \\ge 0}\\lVert E u - f\\rVert` with
    :math:`E = [G^{\\mathsf T}; h^{\\mathsf T}]`, :math:`f = e_{n+1}`: with the residual
    :math:`r = E u - f`, :math:`x = -r_{1..n}/r_{n+1}` (:func:`scipy.optimize.nnls`).

    >>> import numpy as np
    >>> least_distance(np.array([[1.0, 1.0]]), np.array([2.0])).round(12).tolist()
    [1.0, 1.0]
    >>> least_distance(np.array([[1.0], [-1.0]]), np.array([1.0, 1.0])) is None
    True
    """
    m, n = g.shape
    e = np.vstack([g.T, h[None, :]])
    f = np.zeros(n + 1)
    f[n] = 1.0
    from scipy.optimize import nnls

    u, _ = nnls(e, f, maxiter=50 * max(m, n + 1))
    r = e @ u - f
    if abs(r[n]) <= 1e-12:
        return None
    x: NDArray[np.float64] = -r[:n] / r[n]
    return x


def collision_filter(
    positions: NDArray[np.float64],
    velocity: NDArray[np.float64],
    *,
    rate: float,
    robot_safe_distance: float,
    obstacles: NDArray[np.float64] | None = None,
    safe_distances: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """The velocity closest to ``velocity`` that keeps every collision constraint.

    Every distance :math:`\\sigma` with a safe distance :math:`\\sigma^*` (each pair of robots
    with :math:`r_s`, each robot and obstacle) gets the **barrier** inequality

    .. math::

        \\dot\\sigma = J v \\ge -\\alpha\\,(\\sigma - \\sigma^*)

    on both sides of the boundary: outside, a robot may close in at most at rate
    :math:`\\alpha` times its clearance; inside, it is pushed out. A distance is convex in the
    positions, so after an Euler step of length :math:`h`

    .. math::

        \\sigma(p + v h) - \\sigma^* \\ge \\sigma(p) - \\sigma^* + h\\,J v
        \\ge (1 - \\alpha h)\\,(\\sigma(p) - \\sigma^*),

    and no distance that starts at or beyond its safe distance falls below it while
    :math:`\\alpha h \\le 1` (:mod:`fuzzynsb.swarm.simulate` uses :math:`\\alpha = 1/\\Delta t`,
    so the filter acts only on what this step would break).

    The result is the least-squares projection of all velocities at once onto these
    inequalities (a pair row :math:`u^{\\mathsf T}(v_i - v_j)` couples two robots, so a crowd
    moves together), solved exactly for each group of robots linked by constraints that the
    velocities break (:func:`least_distance`). Where the inequalities cannot all hold (robots
    that start inside safe distances), the bounds are clipped at 0: no distance below its safe
    distance decreases. Constraints that no speed up to the fastest robot's can break within
    one unit of :math:`1/\\alpha` are left out (and taken in if the result is faster). A
    group whose least-distance solution does not meet its bounds to rounding, even clipped,
    stands still.

    Parameters
    ----------
    positions, velocity:
        Shape ``(N, n)`` each.
    rate:
        :math:`\\alpha > 0`.
    robot_safe_distance:
        :math:`r_s > 0`.
    obstacles, safe_distances:
        Obstacle centres ``(M, n)`` and safe distances ``(M,)`` (``None``: none).

    Returns
    -------
    numpy.ndarray
        Shape ``(N, n)``.

    Examples
    --------
    >>> import numpy as np
    >>> p = np.array([[0.0, 0.0], [3.0, 0.0]])
    >>> v = np.array([[2.0, 1.0], [0.0, 0.0]])  # robot 0 closes in at 2, clearance 1
    >>> np.round(collision_filter(p, v, rate=1.0, robot_safe_distance=2.0), 12).tolist()
    [[1.5, 1.0], [0.5, 0.0]]
    >>> v = np.array([[2.0, 1.0], [3.0, 0.0]])  # robot 1 moves away: robot 0 may follow
    >>> np.round(collision_filter(p, v, rate=1.0, robot_safe_distance=2.0), 12).tolist()
    [[2.0, 1.0], [3.0, 0.0]]
    """
    p = np.asarray(positions, dtype=np.float64)
    nominal = np.asarray(velocity, dtype=np.float64)
    if len(p) == 0:
        return nominal.copy()
    reach = float(np.sqrt(np.einsum("ij,ij->i", nominal, nominal)).max())
    while True:  # widen until no robot is faster than the constraints assumed (finitely many)
        found = _constraints(
            p, float(rate), reach, float(robot_safe_distance), obstacles, safe_distances
        )
        out = _solve(nominal, *found)
        fastest = float(np.sqrt(np.einsum("ij,ij->i", out, out)).max())
        if fastest <= reach:
            return out
        reach = fastest


def _constraints(
    p: NDArray[np.float64],
    alpha: float,
    reach: float,
    safe: float,
    obstacles: NDArray[np.float64] | None,
    safe_distances: NDArray[np.float64] | None,
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
    """The bounds that speeds up to ``reach`` can break, as ``(first, second, rows, bound)``.

    Bound ``k``: ``rows[k] . (v[first[k]] - v[second[k]]) >= bound[k]``, without the second
    term where ``second[k] == -1`` (an obstacle).
    """
    n_rob, dim = p.shape
    first: list[NDArray[np.int64]] = [np.zeros(0, dtype=np.int64)]
    second: list[NDArray[np.int64]] = [np.zeros(0, dtype=np.int64)]
    rows: list[NDArray[np.float64]] = [np.zeros((0, dim))]
    bound: list[NDArray[np.float64]] = [np.zeros(0)]
    if obstacles is not None and np.asarray(obstacles).size and safe_distances is not None:
        unit, dist = obstacle_directions(p, np.asarray(obstacles))
        gap = dist - np.asarray(safe_distances, dtype=np.float64).reshape(1, -1)
        i, m = np.nonzero(alpha * gap <= reach)
        first.append(i)
        second.append(np.full(i.size, -1))
        rows.append(unit[i, m])
        bound.append(-alpha * gap[i, m])
    if n_rob > 1:
        pairs = close_pairs(p, safe + 2.0 * reach / alpha + 1e-12 * safe)
        unit, dist = pair_directions(p, pairs[:, 0], pairs[:, 1])
        first.append(pairs[:, 0])
        second.append(pairs[:, 1])
        rows.append(unit)
        bound.append(-alpha * (dist - safe))
    return (
        np.concatenate(first),
        np.concatenate(second),
        np.concatenate(rows),
        np.concatenate(bound),
    )


def _solve(
    nominal: NDArray[np.float64],
    a: NDArray[np.int64],
    b: NDArray[np.int64],
    r: NDArray[np.float64],
    c: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The projection of ``nominal`` onto the bounds of :func:`_constraints`, group by group."""
    n_rob, dim = nominal.shape
    out = nominal.copy()
    if not a.size:
        return out
    pair = b >= 0
    b_or_a = np.where(pair, b, a)
    rate_now = np.einsum("kj,kj->k", r, nominal[a]) - np.where(
        pair, np.einsum("kj,kj->k", r, nominal[b_or_a]), 0.0
    )
    broken = rate_now < c
    if not broken.any():
        return out
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    links = coo_matrix((np.ones(a.size), (a, b_or_a)), shape=(n_rob, n_rob))
    _, group = connected_components(links, directed=False)
    for label in np.unique(group[a[broken]]):
        members = np.flatnonzero(group == label)
        local = np.full(n_rob, -1)
        local[members] = np.arange(members.size)
        ks = np.flatnonzero(group[a] == label)
        g = np.zeros((ks.size, members.size * dim))
        np.put_along_axis(g, local[a[ks], None] * dim + np.arange(dim), r[ks], axis=1)
        g_b = np.zeros_like(g)
        np.put_along_axis(g_b, local[b_or_a[ks], None] * dim + np.arange(dim), r[ks], axis=1)
        g -= np.where(pair[ks, None], g_b, 0.0)
        v0 = nominal[members].reshape(-1)
        scale = 1e-9 * (1.0 + float(np.abs(c[ks]).max()) + float(np.abs(v0).max()))
        x = least_distance(g, c[ks] - g @ v0)
        if x is None or np.any(g @ (v0 + x) < c[ks] - scale):
            # cannot all hold: no distance inside its safe distance may decrease
            floor = np.minimum(c[ks], 0.0)
            x = least_distance(g, floor - g @ v0)
            if x is not None and np.any(g @ (v0 + x) < floor - scale):
                x = None
        out[members] = 0.0 if x is None else (v0 + x).reshape(-1, dim)
    return out
