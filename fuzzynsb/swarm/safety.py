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
from scipy.spatial import cKDTree

__all__ = ["close_pairs", "neighbour_rows"]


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
    found = cKDTree(p).query_pairs(float(radius), output_type="ndarray")
    pairs: NDArray[np.int64] = np.asarray(found, dtype=np.int64).reshape(-1, 2)
    d = np.linalg.norm(p[pairs[:, 0]] - p[pairs[:, 1]], axis=1)
    out: NDArray[np.int64] = pairs[d < radius]
    return out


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
    diff = p[me] - p[other]
    dist = np.sqrt(np.einsum("ij,ij->i", diff, diff))
    unit = np.zeros_like(diff)
    np.divide(diff, dist[:, None], out=unit, where=dist[:, None] > 0)
    same = dist == 0
    unit[same, 0] = np.where(me[same] < other[same], -1.0, 1.0)
    rows = np.zeros((n_rob, int(counts.max()), dim))
    errors = np.zeros((n_rob, int(counts.max())))
    rows[me, slot] = unit
    errors[me, slot] = dist - float(safe_distance)
    return rows, errors
