"""Null-space-based (NSB) composition of obstacle, goal and swarm tasks (paper Section 4).

Every robot ``i`` moves with

.. math::

    v_i = v_o + N_o v_g + N_{og} v_s,

in priority order obstacle avoidance (highest), goal, swarm keeping (lowest). The tasks are:

* **obstacle** -- for each obstacle ``m`` *inside its safe distance*
  (:math:`\\sigma_{o,m} = \\lVert p_i - p_{o,m} \\rVert < \\sigma^*_{o,m}`) one row

  .. math::

      J_{o,m} = \\frac{(p_i - p_{o,m})^{\\mathsf T}}{\\sigma_{o,m}}
      = \\frac{\\partial \\sigma_{o,m}}{\\partial p_i},
      \\qquad \\tilde\\sigma_{o,m} = \\sigma_{o,m} - \\sigma^*_{o,m} < 0,

  :math:`v_o = k_{vo} J_o^{+} \\tilde\\sigma_o` and :math:`N_o = I - J_o^{+} J_o`
  (:math:`v_o = 0`, :math:`N_o = I` when no obstacle is active);
* **goal** -- while :math:`\\sigma_g = \\lVert p_g - p_i \\rVert` exceeds the goal tolerance,
  :math:`J_g = \\hat p_{ig}^{\\mathsf T} = (p_g - p_i)^{\\mathsf T}/\\sigma_g` and
  :math:`v_g = k_{vg} J_g^{+} \\sigma_g = k_{vg}(p_g - p_i)`; otherwise the task is off
  (:math:`v_g = 0`, no row);
* **swarm** -- :math:`v_s`, the right side of eq. (8) (:func:`fuzzynsb.swarm.dynamics.pair_field`);
  :math:`J_{og} = [J_o; J_g]` and :math:`N_{og} = I - J_{og}^{+} J_{og}`.

Sign convention
---------------
The obstacle rows are the *true* gradient of :math:`\\sigma_o` with respect to :math:`p_i`. With
one active obstacle, :math:`J_o v_o = k_{vo} \\tilde\\sigma_o`, so the distance error obeys
:math:`\\dot{\\tilde\\sigma}_o = k_{vo} \\tilde\\sigma_o`: a **negative** ``k_vo`` drives the
robot *out* of the safe disc at rate :math:`|k_{vo}|` (the paper's printed
:math:`(p_o - p_i)` would make the same negative gain pull it in). The goal row is the paper's
:math:`\\hat p_{ig}`, the gradient of :math:`-\\sigma_g`, so a **positive** ``k_vg`` attracts;
projectors do not depend on the sign of a row.

Pseudo-inverses
---------------
:math:`J^{+}` is the Moore--Penrose pseudo-inverse, computed for all robots at once from the
eigen-decomposition of the ``n x n`` Gram matrix
:math:`J^{\\mathsf T} J = V \\Lambda V^{\\mathsf T}`:
:math:`J^{+} = V \\Lambda^{+} V^{\\mathsf T} J^{\\mathsf T}` and
:math:`J^{+} J = V_r V_r^{\\mathsf T}` (kept eigenvectors). Singular values at most
``rcond`` times the largest (eigenvalues at most ``rcond**2`` times the largest) count as zero,
which bounds the amplification of the obstacle errors by ``1/rcond`` (:math:`\\lVert J^{+}
\\rVert \\le 1/(\\text{rcond}\\,\\sigma_{\\max})` and :math:`\\sigma_{\\max} \\ge 1` for unit rows).
Two unit rows at an angle :math:`\\theta` have singular values :math:`\\sqrt2\\cos(\\theta/2)`
and :math:`\\sqrt2\\sin(\\theta/2)`, so with the default ``rcond = 0.05`` rows within
:math:`2\\arctan(0.05) \\approx 5.7°` of parallel (or of opposite) count as parallel. A smaller
cut-off lets a robot inside two overlapping safe discs be thrown sideways: with ``1e-3``, a
robot whose two obstacle rows are 0.17° apart, with distance errors -0.6 and -0.2, gets
:math:`v_o = (0.6, 133.3)` for ``k_vo = -1`` (``(0.4, 0.0)`` with 0.05; ``docs/nsb.rst``).
The cut-off is for the obstacle stack :math:`J_o` (its pseudo-inverse amplifies the errors);
the projector :math:`N_{og}` only needs the numerical rank of :math:`J_{og}` and uses
:data:`NULL_RCOND` (``1e-6``: the Gram matrix squares the singular values, so a smaller cut-off
would fall below rounding), so the swarm velocity has no component along a row of the obstacle
or goal tasks. Consequences:

* 0 active rows: :math:`J^{+} = 0`, :math:`N = I`;
* 1 row: :math:`J^{+} = J^{\\mathsf T}` (the paper's transpose is then exact);
* independent rows (2 obstacles in 2-D not in line with the robot): the exact inverse; the
  obstacle task then uses all ``n`` directions, :math:`N_o = 0` and goal and swarm are off;
* parallel (or nearly parallel, see above) rows or more rows than ``n``: the least-squares,
  minimum-norm compromise (two identical rows average their errors; opposite rows take half
  the difference).

A robot exactly on an obstacle's centre uses the direction :math:`+e_1` (deterministic, never
NaN).

Examples
--------
>>> import numpy as np
>>> force = lambda u: np.zeros_like(u)
>>> r = nsb_velocity(np.array([[0.0, 5.0]]), force, 10.0, obstacles=np.array([[0.0, 0.0]]),
...                  safe_distances=np.array([10.0]), goal=np.array([0.0, -50.0]),
...                  k_vo=-1.0, k_vg=0.1)
>>> r.velocity  # pushed straight out (+y) by 5; the goal (straight behind) is projected away
array([[0., 5.]])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError
from fuzzynsb.swarm.dynamics import ForceFunction, pair_field

__all__ = [
    "DEFAULT_RCOND",
    "NULL_RCOND",
    "NSBVelocity",
    "gram_pinv",
    "no_obstacle_rows",
    "nsb_velocity",
    "null_projector",
    "obstacle_directions",
    "obstacle_rows",
    "obstacle_task",
    "pinv_and_null_projector",
    "projects_away",
    "stack_velocity",
    "swarm_positions",
]

#: Default relative cut-off for singular values of the obstacle stack :math:`J_o` (for
#: :math:`v_o = k_{vo} J_o^{+}\tilde\sigma_o` and :math:`N_o`): bounds the amplification of the
#: obstacle errors by ``1 / DEFAULT_RCOND = 20``.
DEFAULT_RCOND = 0.05
#: Relative cut-off of the numerical rank of :math:`J_{og}` for :math:`N_{og}` (a projector only,
#: nothing is amplified): rows count as parallel only to rounding.
NULL_RCOND = 1e-6


def gram_pinv(
    jac: NDArray[np.float64], *, rcond: float = DEFAULT_RCOND
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Batched :math:`(J^{\\mathsf T}J)^{+}` and the row-space projector :math:`J^{+}J`.

    Parameters
    ----------
    jac:
        Stacked Jacobians, shape ``(B, m, n)`` (zero rows are inactive tasks).
    rcond:
        Relative cut-off on singular values of ``J``.

    Returns
    -------
    gram_plus:
        Shape ``(B, n, n)``, :math:`V \\Lambda^{+} V^{\\mathsf T}`.
    row_projector:
        Shape ``(B, n, n)``, :math:`J^{+} J = V_r V_r^{\\mathsf T}`.
    """
    j = np.asarray(jac, dtype=np.float64)
    gram = np.einsum("bmi,bmj->bij", j, j)
    lam, vec = np.linalg.eigh(gram)
    lam_max = lam[:, -1:] if lam.shape[1] else lam
    keep = (lam > 0) & (lam > (float(rcond) ** 2) * lam_max)
    inv = np.zeros_like(lam)
    np.divide(1.0, lam, out=inv, where=keep)
    gram_plus = np.einsum("bik,bk,bjk->bij", vec, inv, vec)
    proj = np.einsum("bik,bk,bjk->bij", vec, keep.astype(np.float64), vec)
    return gram_plus, proj


def pinv_and_null_projector(
    jac: NDArray[np.float64], *, rcond: float = DEFAULT_RCOND
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Batched Moore--Penrose pseudo-inverse :math:`J^{+}` and null projector :math:`I - J^{+}J`.

    ``jac`` and ``rcond`` are as in :func:`gram_pinv`.

    Returns
    -------
    pinv:
        Shape ``(B, n, m)``.
    null_projector:
        Shape ``(B, n, n)``.

    Examples
    --------
    >>> import numpy as np
    >>> jp, nul = pinv_and_null_projector(np.array([[[1.0, 0.0], [1.0, 0.0]]]))
    >>> jp[0].tolist(), nul[0].tolist()
    ([[0.5, 0.5], [0.0, 0.0]], [[0.0, 0.0], [0.0, 1.0]])
    """
    j = np.asarray(jac, dtype=np.float64)
    if j.ndim != 3:
        raise InputError(f"jac must have shape (B, m, n), got {j.shape}", key="jac")
    gram_plus, proj = gram_pinv(j, rcond=rcond)
    pinv = np.einsum("bij,bmj->bim", gram_plus, j)
    eye = np.eye(j.shape[2])
    return pinv, eye[None, :, :] - proj


def stack_velocity(
    jac: NDArray[np.float64], errors: NDArray[np.float64], k_vo: float, *, rcond: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Top-priority task of stacked rows: :math:`v_o = k_{vo} J^{+}\\tilde\\sigma` and :math:`N_o`.

    Parameters
    ----------
    jac:
        Rows, shape ``(B, m, n)`` (zero rows are inactive).
    errors:
        Their errors :math:`\\tilde\\sigma`, shape ``(B, m)``.
    k_vo, rcond:
        Gain and singular-value cut-off (:func:`gram_pinv`).

    Returns
    -------
    v_o:
        Shape ``(B, n)``.
    null_projector:
        :math:`I - J^{+}J`, shape ``(B, n, n)``.

    >>> import numpy as np
    >>> v, n_o = stack_velocity(np.array([[[1.0, 0.0]]]), np.array([[-2.0]]), -1.0, rcond=0.05)
    >>> v.tolist(), n_o[0].tolist()
    ([[2.0, -0.0]], [[0.0, 0.0], [0.0, 1.0]])
    """
    gram_plus, proj = gram_pinv(jac, rcond=rcond)
    rhs = np.einsum("bmi,bm->bi", jac, errors)
    v_o = float(k_vo) * np.einsum("bij,bj->bi", gram_plus, rhs)
    return v_o, np.eye(jac.shape[2])[None] - proj


def null_projector(jac: NDArray[np.float64]) -> NDArray[np.float64]:
    """:math:`I - J^{+}J` of stacked rows ``(B, m, n)`` at the rank cut-off :data:`NULL_RCOND`."""
    _, proj = gram_pinv(jac, rcond=NULL_RCOND)
    out: NDArray[np.float64] = np.eye(jac.shape[2])[None] - proj
    return out


def projects_away(projectors: NDArray[np.float64]) -> bool:
    """Whether a stacked projector ``(B, n, n)`` is zero (to ``1e-12``) for some robot.

    >>> import numpy as np
    >>> projects_away(np.array([np.eye(2), np.zeros((2, 2))])), projects_away(np.eye(2)[None])
    (True, False)
    """
    return bool(np.any(np.all(np.abs(projectors) < 1e-12, axis=(1, 2))))


def swarm_positions(positions: NDArray[np.float64]) -> NDArray[np.float64]:
    """``positions`` as a float ``(N, n)`` array; :class:`~fuzzynsb.errors.InputError` if not."""
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 2:
        raise InputError(f"positions must be (N, n), got {p.shape}", key="positions")
    return p


def obstacle_task(
    obstacles: NDArray[np.float64] | None, safe_distances: NDArray[np.float64] | None
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """``(obstacles, safe_distances)`` when they set an obstacle task (``None`` or empty: not).

    Raises :class:`~fuzzynsb.errors.InputError` when they do without ``safe_distances``.

    >>> import numpy as np
    >>> obstacle_task(np.zeros((0, 2)), None) is None
    True
    """
    if obstacles is None or not np.asarray(obstacles).size:
        return None
    if safe_distances is None:
        raise InputError("safe_distances are required with obstacles", key="safe_distances")
    return obstacles, safe_distances


def no_obstacle_rows(
    robots: int, dim: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """The empty ``(rows, errors, active)`` of :func:`obstacle_rows` for no obstacle."""
    return np.zeros((robots, 0, dim)), np.zeros((robots, 0)), np.zeros((robots, 0), dtype=bool)


def obstacle_rows(
    positions: NDArray[np.float64],
    obstacles: NDArray[np.float64],
    safe_distances: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """Obstacle Jacobian rows, distance errors and activity for every robot and obstacle.

    Returns
    -------
    rows:
        Shape ``(N, M, n)``: :math:`(p_i - p_{o,m})/\\sigma_{o,m}` where active, else 0
        (:math:`+e_1` for a robot exactly on the centre).
    errors:
        Shape ``(N, M)``: :math:`\\sigma_{o,m} - \\sigma^*_{o,m}` where active, else 0.
    active:
        Shape ``(N, M)``: :math:`\\sigma_{o,m} < \\sigma^*_{o,m}`.
    """
    safe = np.asarray(safe_distances, dtype=np.float64).reshape(-1)
    unit, dist = obstacle_directions(positions, obstacles)
    active = dist < safe[None, :]
    rows = np.where(active[:, :, None], unit, 0.0)
    errors = np.where(active, dist - safe[None, :], 0.0)
    return rows, errors, active


def obstacle_directions(
    positions: NDArray[np.float64], obstacles: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    r"""Unit vectors :math:`(p_i - p_{o,m})/\sigma_{o,m}` and distances, robot by obstacle.

    Shapes ``(N, M, n)`` and ``(N, M)``; a robot exactly on a centre gets :math:`+e_1`.

    >>> import numpy as np
    >>> unit, dist = obstacle_directions(np.array([[0.0, 2.0], [1.0, 1.0]]), np.array([[1.0, 1.0]]))
    >>> unit.tolist(), dist.round(12).tolist()
    ([[[-0.7071067811865475, 0.7071067811865475]], [[1.0, 0.0]]], [[1.414213562373], [0.0]])
    """
    p = np.asarray(positions, dtype=np.float64)
    o = np.asarray(obstacles, dtype=np.float64).reshape(-1, p.shape[1])
    diff = p[:, None, :] - o[None, :, :]
    dist = np.sqrt(np.einsum("imk,imk->im", diff, diff))
    unit = np.zeros_like(diff)
    np.divide(diff, dist[:, :, None], out=unit, where=(dist > 0)[:, :, None])
    unit[dist == 0, 0] = 1.0
    return unit, dist


@dataclass(frozen=True)
class NSBVelocity:
    """Velocity of every robot under the NSB composition, with its parts.

    Attributes
    ----------
    velocity:
        :math:`v = v_o + N_o v_g + N_{og} v_s`, shape ``(N, n)``.
    v_o, v_g, v_s:
        The task velocities before projection, shape ``(N, n)`` each.
    obstacle_active:
        ``(N, M)`` booleans, obstacle ``m`` active for robot ``i``.
    goal_active:
        ``(N,)`` booleans, goal task on (outside the tolerance).
    min_pair_distance:
        Smallest robot-robot distance at these positions (``inf`` below two robots).
    status:
        ``"ok"``, or ``"swarm-off"`` when the swarm task is fully projected away for at least
        one robot (an active obstacle plus the goal in 2-D, or the goal alone in 1-D).
    """

    velocity: NDArray[np.float64]
    v_o: NDArray[np.float64]
    v_g: NDArray[np.float64]
    v_s: NDArray[np.float64]
    obstacle_active: NDArray[np.bool_]
    goal_active: NDArray[np.bool_]
    min_pair_distance: float
    status: str


def nsb_velocity(
    positions: NDArray[np.float64],
    force: ForceFunction,
    distance: float,
    *,
    obstacles: NDArray[np.float64] | None = None,
    safe_distances: NDArray[np.float64] | None = None,
    goal: NDArray[np.float64] | None = None,
    goal_tolerance: float = 0.0,
    k_vo: float = -1.0,
    k_vg: float = 0.0,
    chunk: int | None = None,
    rcond: float = DEFAULT_RCOND,
    workers: int | None = None,
) -> NSBVelocity:
    """NSB velocity :math:`v = v_o + N_o v_g + N_{og} v_s` of every robot, batched.

    Parameters
    ----------
    positions:
        Shape ``(N, n)``.
    force, distance, chunk, workers:
        Swarm task: the force law, ``d``, the pair block size and threads
        (:func:`~fuzzynsb.swarm.dynamics.pair_field`).
    obstacles:
        Obstacle centres ``(M, n)`` (``None`` or ``M = 0``: no obstacle task).
    safe_distances:
        ``(M,)`` safe distances :math:`\\sigma^*_o`.
    goal:
        Goal point ``(n,)`` or ``None`` (no goal task).
    goal_tolerance:
        The goal task is off for robots within this distance of the goal.
    k_vo:
        Obstacle gain; **negative pushes away** (module docstring).
    k_vg:
        Goal gain; positive attracts.
    rcond:
        Relative singular-value cut-off of the obstacle stack's pseudo-inverse (:math:`v_o`,
        :math:`N_o`); :math:`N_{og}` uses :data:`NULL_RCOND`.

    Returns
    -------
    NSBVelocity
    """
    p = swarm_positions(positions)
    n_rob, dim = p.shape
    v_s, smin = pair_field(p, force, distance, chunk=chunk, workers=workers)

    if goal is not None:
        g = np.asarray(goal, dtype=np.float64).reshape(dim)
        to_goal = g[None, :] - p
        dist_g = np.sqrt(np.einsum("ij,ij->i", to_goal, to_goal))
        goal_active = dist_g > float(goal_tolerance)
        g_hat = np.zeros_like(p)
        np.divide(to_goal, dist_g[:, None], out=g_hat, where=goal_active[:, None])
        v_g = np.where(goal_active[:, None], float(k_vg) * to_goal, 0.0)
    else:
        goal_active = np.zeros(n_rob, dtype=bool)
        g_hat = np.zeros_like(p)
        v_g = np.zeros_like(p)

    v_o = np.zeros_like(p)
    task = obstacle_task(obstacles, safe_distances)
    if task is not None:
        rows, errors, obs_active = obstacle_rows(p, *task)
    else:
        rows, errors, obs_active = no_obstacle_rows(n_rob, dim)

    # Robots with no active obstacle: N_o = I and N_og = I - g g^T (or I without goal).
    velocity = v_g + v_s - g_hat * np.einsum("ij,ij->i", g_hat, v_s)[:, None]
    # in 1-D an active goal alone leaves N_og = 1 - g^2 = 0: the swarm task is off
    swarm_off = dim == 1 and bool(goal_active.any())
    busy = np.flatnonzero(obs_active.any(axis=1)) if obs_active.size else np.zeros(0, int)
    if busy.size:
        jo = rows[busy]
        vo_b, n_o = stack_velocity(jo, errors[busy], k_vo, rcond=rcond)
        n_og = null_projector(np.concatenate([jo, g_hat[busy][:, None, :]], axis=1))
        v_o[busy] = vo_b
        velocity[busy] = (
            vo_b
            + np.einsum("bij,bj->bi", n_o, v_g[busy])
            + np.einsum("bij,bj->bi", n_og, v_s[busy])
        )
        swarm_off = swarm_off or projects_away(n_og)
    return NSBVelocity(
        velocity=velocity,
        v_o=v_o,
        v_g=v_g,
        v_s=v_s,
        obstacle_active=obs_active,
        goal_active=goal_active,
        min_pair_distance=smin,
        status="swarm-off" if swarm_off else "ok",
    )
