"""The NSB composition with the deployment options of ``docs/nsb.rst``.

:func:`multitask_velocity` computes

.. math::

    v_i = v_o + N_o v_g + [N_{og} v_s]_i

like :func:`fuzzynsb.swarm.nsb.nsb_velocity`, with four optional changes:

* **robot-robot safety** (``robot_safe_distance``): the rows of
  :func:`fuzzynsb.swarm.safety.neighbour_rows` join the obstacle rows in the top-priority stack
  :math:`J_o` (same gain ``k_vo``, same pseudo-inverse cut-off);
* **a centroid goal** (``goal_task="centroid"``): one task of dimension ``n`` for the whole
  swarm, :math:`\\sigma_c = \\bar p - p_g` with :math:`J_c = \\frac1N[I \\cdots I]`, so
  :math:`J_c^{+} = [I; \\ldots; I]` and every robot gets :math:`v_g = k_{vg}(p_g - \\bar p)`.
  The swarm velocity is projected onto the null space of the obstacle stacks *and* of
  :math:`J_c`: with :math:`u_i = N_{o,i} v_{s,i}` and :math:`S = \\sum_i N_{o,i}`,

  .. math::

      [N_{og} v_s]_i = u_i - N_{o,i} S^{+} \\textstyle\\sum_j u_j

  (the exact projection onto :math:`\\{x : J_{o,i} x_i = 0\\ \\forall i,\\ J_c x = 0\\}`;
  without obstacles it removes the mean of :math:`v_s`, which eq. (8) already has zero);
* **hysteresis** (``hysteresis``): :mod:`fuzzynsb.swarm.activation`;
* **tangential escape** (``escape``): where an obstacle projects a robot's goal velocity to
  less than :data:`ESCAPE_RATIO` of its length (the goal straight behind it), the projected goal
  velocity is lengthened to :data:`ESCAPE_RATIO` times :math:`\\lVert v_g\\rVert` along its own
  direction, or along the null space of :math:`J_o` when it vanishes, so the robot slides round.

With all options off it returns exactly :func:`~fuzzynsb.swarm.nsb.nsb_velocity`'s result,
which :mod:`fuzzynsb.swarm.simulate` then calls instead.

Examples
--------
>>> import numpy as np
>>> zero = lambda u: 0 * u
>>> p, o, g = np.array([[80.0, 0.0]]), np.array([[100.0, 0.0]]), np.array([200.0, 0.0])
>>> stuck = multitask_velocity(p, zero, 10.0, obstacles=o, safe_distances=np.array([20.5]),
...                            goal=g, k_vg=0.02)
>>> np.round(stuck.velocity, 3).tolist()  # pushed out by 0.5, the goal projected away
[[-0.5, 0.0]]
>>> slide = multitask_velocity(p, zero, 10.0, obstacles=o, safe_distances=np.array([20.5]),
...                            goal=g, k_vg=0.02, escape=True)
>>> np.round(slide.velocity, 3).tolist()  # plus 0.2 * |v_g| = 0.48 round the obstacle
[[-0.5, 0.48]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError
from fuzzynsb.swarm.activation import goal_on, hysteresis_obstacle_rows
from fuzzynsb.swarm.dynamics import ForceFunction, pair_field
from fuzzynsb.swarm.nsb import DEFAULT_RCOND, NULL_RCOND, NSBVelocity, gram_pinv
from fuzzynsb.swarm.safety import neighbour_rows

__all__ = ["ESCAPE_RATIO", "multitask_velocity"]

#: Smallest ratio :math:`\lVert N_o v_g\rVert / \lVert v_g\rVert` kept by the tangential escape
#: (about :math:`11.5°` of deviation from straight behind an obstacle).
ESCAPE_RATIO = 0.2


def _escape(
    t: NDArray[np.float64], v_g: NDArray[np.float64], n_o: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Lengthen projected goal velocities ``t`` shorter than ``ESCAPE_RATIO * |v_g|``."""
    want = ESCAPE_RATIO * np.linalg.norm(v_g, axis=1)
    have = np.linalg.norm(t, axis=1)
    # a direction in the null space of J_o: its largest column (deterministic)
    col = np.argmax(np.einsum("bij,bij->bj", n_o, n_o), axis=1)
    free = n_o[np.arange(len(n_o)), :, col]
    free_len = np.linalg.norm(free, axis=1)
    own = have > 1e-9 * np.maximum(want, 1e-300)
    short = (have < want) & (own | (free_len > 1e-9))
    direction = np.where(own[:, None], t / np.where(own, have, 1.0)[:, None], 0.0)
    direction = np.where(
        own[:, None], direction, free / np.where(free_len > 0, free_len, 1.0)[:, None]
    )
    out: NDArray[np.float64] = np.where(short[:, None], want[:, None] * direction, t)
    return out


def multitask_velocity(
    positions: NDArray[np.float64],
    force: ForceFunction,
    distance: float,
    *,
    obstacles: NDArray[np.float64] | None = None,
    safe_distances: NDArray[np.float64] | None = None,
    goal: NDArray[np.float64] | None = None,
    goal_tolerance: float = 0.0,
    goal_task: str = "robots",
    k_vo: float = -1.0,
    k_vg: float = 0.0,
    robot_safe_distance: float | None = None,
    hysteresis: float = 0.0,
    escape: bool = False,
    previous_obstacle: NDArray[np.bool_] | None = None,
    previous_goal: NDArray[np.bool_] | None = None,
    chunk: int | None = None,
    rcond: float = DEFAULT_RCOND,
    workers: int | None = None,
) -> NSBVelocity:
    """NSB velocity of every robot with the options of the module.

    Parameters
    ----------
    positions, force, distance, obstacles, safe_distances, goal, goal_tolerance, k_vo, k_vg,
    chunk, rcond, workers:
        As :func:`fuzzynsb.swarm.nsb.nsb_velocity`.
    goal_task:
        ``"robots"`` (every robot to the goal) or ``"centroid"`` (the centroid to the goal).
    robot_safe_distance:
        Safe distance of the robot-robot safety task, or ``None``.
    hysteresis:
        Relative activation band (:mod:`fuzzynsb.swarm.activation`).
    escape:
        Tangential escape round obstacles that block the goal.
    previous_obstacle, previous_goal:
        The activity of the previous evaluation (``obstacle_active``, ``goal_active`` of the
        last result), for the hysteresis; ``None`` at the first.

    Returns
    -------
    NSBVelocity
        ``obstacle_active`` covers the obstacles only (not the robot-robot rows).
    """
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 2:
        raise InputError(f"positions must be (N, n), got {p.shape}", key="positions")
    if goal_task not in ("robots", "centroid"):
        raise InputError(f"unknown goal task {goal_task!r}", key="goal.task")
    n_rob, dim = p.shape
    v_s, smin = pair_field(p, force, distance, chunk=chunk, workers=workers)
    eye = np.eye(dim)
    centroid = goal_task == "centroid"

    g_hat = np.zeros_like(p)
    v_g = np.zeros_like(p)
    goal_active = np.zeros(n_rob, dtype=bool)
    if goal is not None:
        g = np.asarray(goal, dtype=np.float64).reshape(dim)
        to_goal = g[None, :] - (p.mean(axis=0, keepdims=True) if centroid else p)
        dist_g = np.sqrt(np.einsum("ij,ij->i", to_goal, to_goal))
        prev = None if previous_goal is None else previous_goal[: len(dist_g)]
        on = goal_on(dist_g, float(goal_tolerance), prev, hysteresis)
        goal_active = np.broadcast_to(on, (n_rob,)).copy()
        v_g = np.where(goal_active[:, None], float(k_vg) * to_goal, 0.0)
        if not centroid:
            np.divide(to_goal, dist_g[:, None], out=g_hat, where=goal_active[:, None])

    if obstacles is not None and np.asarray(obstacles).size:
        if safe_distances is None:
            raise InputError("safe_distances are required with obstacles", key="safe_distances")
        rows, errors, obs_active = hysteresis_obstacle_rows(
            p, obstacles, safe_distances, previous_obstacle, hysteresis
        )
    else:
        rows, errors = np.zeros((n_rob, 0, dim)), np.zeros((n_rob, 0))
        obs_active = np.zeros((n_rob, 0), dtype=bool)
    if robot_safe_distance is not None:
        n_rows, n_err = neighbour_rows(p, robot_safe_distance)
        rows = np.concatenate([rows, n_rows], axis=1)
        errors = np.concatenate([errors, n_err], axis=1)

    busy = np.flatnonzero(np.any(rows != 0, axis=(1, 2))) if rows.size else np.zeros(0, int)
    n_o_all = np.broadcast_to(eye, (n_rob, dim, dim)).copy()
    v_o = np.zeros_like(p)
    t = v_g.copy()
    if busy.size:
        jo = rows[busy]
        gram_plus, proj_o = gram_pinv(jo, rcond=rcond)
        rhs = np.einsum("bmi,bm->bi", jo, errors[busy])
        v_o[busy] = float(k_vo) * np.einsum("bij,bj->bi", gram_plus, rhs)
        n_o_all[busy] = eye[None] - proj_o
        t[busy] = np.einsum("bij,bj->bi", n_o_all[busy], v_g[busy])
        if escape:
            t[busy] = _escape(t[busy], v_g[busy], n_o_all[busy])

    swarm_off = False
    if centroid:
        x = np.einsum("bij,bj->bi", n_o_all, v_s)
        if goal_active.any():
            s_inv = np.linalg.pinv(n_o_all.sum(axis=0), hermitian=True)
            x -= np.einsum("bij,j->bi", n_o_all, s_inv @ x.sum(axis=0))
        swarm_term = x
        swarm_off = bool(np.any(np.all(np.abs(n_o_all) < 1e-12, axis=(1, 2))))
    else:
        swarm_term = v_s - g_hat * np.einsum("ij,ij->i", g_hat, v_s)[:, None]
        swarm_off = dim == 1 and bool(goal_active.any())
        if busy.size:
            jog = np.concatenate([rows[busy], g_hat[busy][:, None, :]], axis=1)
            _, proj_og = gram_pinv(jog, rcond=NULL_RCOND)
            n_og = eye[None] - proj_og
            swarm_term[busy] = np.einsum("bij,bj->bi", n_og, v_s[busy])
            swarm_off = swarm_off or bool(np.any(np.all(np.abs(n_og) < 1e-12, axis=(1, 2))))
    return NSBVelocity(
        velocity=v_o + t + swarm_term,
        v_o=v_o,
        v_g=v_g,
        v_s=v_s,
        obstacle_active=obs_active,
        goal_active=goal_active,
        min_pair_distance=smin,
        status="swarm-off" if swarm_off else "ok",
    )
