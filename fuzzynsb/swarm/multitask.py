"""The NSB composition with the deployment options of ``docs/nsb.rst``.

:func:`multitask_velocity` computes

.. math::

    v_i = v_o + N_o v_g + [N_{og} v_s]_i

like :func:`fuzzynsb.swarm.nsb.nsb_velocity`, with five optional changes:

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
* robot-robot rows, and obstacle rows with hysteresis, are **inequality tasks**: a row is
  released from :math:`J_o` (no push, no projection of :math:`v_g`) when the goal velocity
  already increases its distance at least as fast as the task asks,
  :math:`J_m v_g \\ge k_{vo}\\tilde\\sigma_m`, and taken back if the composed velocity would
  not; the swarm velocity is still projected off every row. Without this the rear robot of a
  pair moving to the goal in line would hold the front one back, and a robot in the band could
  not leave the obstacle;
* **collision filter** (with ``robot_safe_distance``): the composed velocity is last
  replaced by the closest one that keeps every robot-robot and robot-obstacle distance at or
  beyond its safe distance (:func:`fuzzynsb.swarm.safety.collision_filter`, barrier rate
  ``barrier_rate``): the safe distance and the obstacle clearance then hold exactly in every
  Euler step of length at most ``1 / barrier_rate``, whatever the tasks above ask;
* **tangential escape** (``escape``): a robot whose lower-task velocity :math:`v_g + v_s`
  points into an active obstacle with a tangential part shorter than :data:`ESCAPE_RATIO` of
  its length (the goal, or the swarm, straight behind the obstacle, where the projection
  leaves almost nothing) gets an extra velocity of that length along the obstacle's tangent
  (:func:`escape_velocity`), so it slides round. It is added to :math:`v_g` and projected with
  it: orthogonal to the obstacle's row, it passes :math:`N_o` unless robot-robot rows block it.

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
>>> np.round(slide.velocity, 3).tolist()  # plus 0.2 * |v_g| = 0.48, counter-clockwise round
[[-0.5, -0.48]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError
from fuzzynsb.swarm.activation import goal_on, hysteresis_obstacle_rows
from fuzzynsb.swarm.dynamics import ForceFunction, pair_field
from fuzzynsb.swarm.nsb import (
    DEFAULT_RCOND,
    NSBVelocity,
    gram_pinv,
    no_obstacle_rows,
    null_projector,
    obstacle_rows,
    obstacle_task,
    projects_away,
    stack_velocity,
    swarm_positions,
)
from fuzzynsb.swarm.safety import collision_filter, neighbour_rows

__all__ = ["ESCAPE_RATIO", "escape_velocity", "multitask_velocity"]

#: Tangential fraction of the lower-task velocity below which the escape acts, and its speed
#: relative to that velocity (0.2: within about :math:`11.5°` of straight behind an obstacle).
ESCAPE_RATIO = 0.2


def escape_velocity(
    obstacle_rows: NDArray[np.float64], v_g: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Tangential escape velocities round obstacles straight in front of the goal.

    ``v_g`` is the velocity to get past (:func:`multitask_velocity` passes
    :math:`v_g + v_s`). For every robot whose ``v_g`` points into an active obstacle row
    :math:`r` (:math:`r \\cdot v_g < 0`) with a tangential part shorter than
    :data:`ESCAPE_RATIO` :math:`\\lVert v_g\\rVert`, a velocity of length
    :data:`ESCAPE_RATIO` :math:`\\lVert v_g\\rVert` perpendicular to :math:`r`, on the side of
    the tangential part (counter-clockwise in 2-D when it vanishes; the first such obstacle
    counts). It is orthogonal to :math:`r`, so it does not move the robot along the obstacle
    row. In 1-D there is no way round: zeros.

    >>> import numpy as np
    >>> escape_velocity(np.array([[[-1.0, 0.0]]]), np.array([[2.0, 0.0]])).tolist()
    [[-0.0, -0.4]]
    """
    n_rob, _, dim = obstacle_rows.shape
    out = np.zeros((n_rob, dim))
    speed = np.linalg.norm(v_g, axis=1)
    if dim == 1 or obstacle_rows.shape[1] == 0:
        return out
    along = np.einsum("imk,ik->im", obstacle_rows, v_g)
    tang = v_g[:, None, :] - along[:, :, None] * obstacle_rows
    tlen = np.linalg.norm(tang, axis=2)
    active = np.any(obstacle_rows != 0, axis=2)
    blocked = active & (along < 0) & (tlen < ESCAPE_RATIO * speed[:, None])
    who = np.flatnonzero(blocked.any(axis=1))
    if not who.size:
        return out
    m = np.argmax(blocked[who], axis=1)
    r = obstacle_rows[who, m]
    t = tang[who, m]
    if dim == 2:
        fallback = np.stack([-r[:, 1], r[:, 0]], axis=1)
    else:  # the axis least aligned with r, made orthogonal to it
        axis = np.eye(dim)[np.argmin(np.abs(r), axis=1)]
        fallback = axis - np.einsum("ik,ik->i", axis, r)[:, None] * r
    tl = np.linalg.norm(t, axis=1)
    own = tl > 1e-9 * np.maximum(speed[who], 1e-300)
    direction = np.where(own[:, None], t, fallback)
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    out[who] = ESCAPE_RATIO * speed[who, None] * direction
    return out


def _contact_rows(
    positions: NDArray[np.float64],
    obstacles: NDArray[np.float64],
    safe_distances: NDArray[np.float64],
    velocity: NDArray[np.float64],
    rate: float,
    active_rows: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Obstacle rows for the escape: the active ones, and those closer than ``|v_i| / rate``.

    The collision filter (:func:`fuzzynsb.swarm.safety.collision_filter`) stops a robot at the
    safe distance, where the obstacle task does not switch on, once its clearance is below
    ``|v_i| / rate``; the escape must see those obstacles too.
    """
    speed = np.sqrt(np.einsum("ij,ij->i", velocity, velocity))
    safe = np.asarray(safe_distances, dtype=np.float64).reshape(-1)
    extra = float(speed.max()) / rate
    rows, errors, near = obstacle_rows(positions, obstacles, safe + extra)
    near &= rate * (errors + extra) < speed[:, None]  # errors + extra: the clearance
    return np.where(near[:, :, None], rows, active_rows)


#: Largest number of compositions per evaluation while released rows are taken back.
_RELEASE_PASSES = 4


def _compose(
    rows: NDArray[np.float64],
    errors: NDArray[np.float64],
    all_rows: NDArray[np.float64],
    lower: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]],
    *,
    centroid: bool,
    goal_active: bool,
    k_vo: float,
    rcond: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64], bool]:
    """:math:`v_o + N_o v_g + [N_{og} v_s]` for the top-priority stack ``rows``.

    ``lower`` is ``(v_g, v_s, g_hat)``: the goal and swarm velocities and the goal rows (zero
    with the centroid goal). The swarm task is projected with ``all_rows`` (the stack with the
    released rows too); ``centroid``: the goal is the centroid's, ``goal_active``: it is on.
    """
    v_g, v_s, g_hat = lower
    n_rob, dim = v_s.shape
    eye = np.eye(dim)
    busy = np.flatnonzero(np.any(rows != 0, axis=(1, 2))) if rows.size else np.zeros(0, int)
    v_o = np.zeros_like(v_s)
    t = v_g.copy()
    if busy.size:
        v_o[busy], n_o = stack_velocity(rows[busy], errors[busy], k_vo, rcond=rcond)
        t[busy] = np.einsum("bij,bj->bi", n_o, v_g[busy])
    near = np.flatnonzero(np.any(all_rows != 0, axis=(1, 2))) if all_rows.size else np.zeros(0, int)
    if centroid:
        n_s = np.broadcast_to(eye, (n_rob, dim, dim)).copy()
        if near.size:
            n_s[near] = eye[None] - gram_pinv(all_rows[near], rcond=rcond)[1]
        x = np.einsum("bij,bj->bi", n_s, v_s)
        if goal_active:
            s_inv = np.linalg.pinv(n_s.sum(axis=0), hermitian=True)
            x -= np.einsum("bij,j->bi", n_s, s_inv @ x.sum(axis=0))
        off = projects_away(n_s)
        return v_o + t + x, v_o, off
    swarm_term = v_s - g_hat * np.einsum("ij,ij->i", g_hat, v_s)[:, None]
    off = dim == 1 and goal_active
    if near.size:
        n_og = null_projector(np.concatenate([all_rows[near], g_hat[near][:, None, :]], axis=1))
        swarm_term[near] = np.einsum("bij,bj->bi", n_og, v_s[near])
        off = off or projects_away(n_og)
    return v_o + t + swarm_term, v_o, off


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
    barrier_rate: float | None = None,
    previous_obstacle: NDArray[np.bool_] | None = None,
    previous_goal: NDArray[np.bool_] | None = None,
    chunk: int | None = None,
    rcond: float = DEFAULT_RCOND,
    workers: int | None = None,
) -> NSBVelocity:
    """NSB velocity of every robot with the options of the module.

    Parameters
    ----------
    positions, force, distance, obstacles, safe_distances, goal:
        As :func:`fuzzynsb.swarm.nsb.nsb_velocity`.
    goal_tolerance, k_vo, k_vg, chunk, rcond, workers:
        As :func:`fuzzynsb.swarm.nsb.nsb_velocity`.
    goal_task:
        ``"robots"`` (every robot to the goal) or ``"centroid"`` (the centroid to the goal).
    robot_safe_distance:
        Safe distance of the robot-robot safety task, or ``None``.
    hysteresis:
        Relative activation band (:mod:`fuzzynsb.swarm.activation`).
    escape:
        Tangential escape round obstacles that block the goal.
    barrier_rate:
        Rate :math:`\\alpha` of the collision filter that follows the composition with
        ``robot_safe_distance`` (:func:`fuzzynsb.swarm.safety.collision_filter`); ``None``:
        :math:`|k_{vo}|`. :mod:`fuzzynsb.swarm.simulate` passes ``1 / dt``.
    previous_obstacle, previous_goal:
        The activity of the previous evaluation (``obstacle_active``, ``goal_active`` of the
        last result), for the hysteresis; ``None`` at the first.

    Returns
    -------
    NSBVelocity
        ``obstacle_active`` covers the obstacles only (not the robot-robot rows).
    """
    p = swarm_positions(positions)
    if goal_task not in ("robots", "centroid"):
        raise InputError(f"unknown goal task {goal_task!r}", key="goal.task")
    n_rob, dim = p.shape
    v_s, smin = pair_field(p, force, distance, chunk=chunk, workers=workers)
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

    obstacle = obstacle_task(obstacles, safe_distances)
    if obstacle is not None:
        rows, errors, obs_active = hysteresis_obstacle_rows(
            p, *obstacle, previous_obstacle, hysteresis
        )
    else:
        rows, errors, obs_active = no_obstacle_rows(n_rob, dim)
    releasable = np.full(rows.shape[1], hysteresis > 0)
    if robot_safe_distance is not None:
        n_rows, n_err = neighbour_rows(p, robot_safe_distance)
        rows = np.concatenate([rows, n_rows], axis=1)
        errors = np.concatenate([errors, n_err], axis=1)
        releasable = np.concatenate([releasable, np.ones(n_rows.shape[1], dtype=bool)])
    free = np.zeros(errors.shape, dtype=bool)
    if releasable.any():
        # inequality tasks (module docstring): release the rows the lower tasks already satisfy
        along = np.einsum("imk,ik->im", rows, v_g)
        free = releasable[None, :] & (along >= float(k_vo) * errors)
    # the escape joins the goal velocity, so the robot-robot rows still project it
    v_e: NDArray[np.float64] | float = 0.0
    alpha = abs(float(k_vo)) if barrier_rate is None else float(barrier_rate)
    if escape:
        near = rows[:, : obs_active.shape[1]]
        if robot_safe_distance is not None and obstacle is not None:
            near = _contact_rows(p, *obstacle, v_g + v_s, alpha, near)
        v_e = escape_velocity(near, v_g + v_s)
    for _ in range(_RELEASE_PASSES):
        velocity, v_o, swarm_off = _compose(
            np.where(free[:, :, None], 0.0, rows),
            np.where(free, 0.0, errors),
            rows,
            (v_g + v_e, v_s, g_hat),
            centroid=centroid,
            goal_active=bool(goal_active.any()),
            k_vo=k_vo,
            rcond=rcond,
        )
        # a released row that the composed velocity would violate is taken back
        bad = free & (np.einsum("imk,ik->im", rows, velocity) < float(k_vo) * errors)
        if not bad.any():
            break
        free &= ~bad
    if robot_safe_distance is not None:
        velocity = collision_filter(
            p,
            velocity,
            rate=alpha,
            robot_safe_distance=robot_safe_distance,
            obstacles=None if obstacle is None else obstacle[0],
            safe_distances=None if obstacle is None else obstacle[1],
        )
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
