"""Task activation with hysteresis, against chattering at the activation boundaries.

The paper switches a task on and off at one threshold, re-evaluated every step, so a robot on
the boundary switches every step or two (``docs/nsb.rst``). With a relative band ``h > 0``:

* an **obstacle** task switches on strictly inside the safe distance :math:`\\sigma^*` (as in
  the paper) and off only beyond :math:`(1 + h)\\sigma^*`. Inside the band its distance error is
  :math:`\\min(\\sigma - \\sigma^*, 0)`: it pushes the robot out up to :math:`\\sigma^*` and,
  past it, only keeps its projector, so lower tasks cannot move the robot back in along the row;
* a **goal** task switches on beyond the tolerance (as in the paper) and off only within
  :math:`(1 - h)` times it, so a robot (or centroid) whose goal task is off is always within
  the tolerance: it counts as arrived.

With ``h = 0`` both reduce to the paper's switching exactly.

Examples
--------
>>> import numpy as np
>>> dist = np.array([9.0, 10.5, 10.5, 12.0])
>>> obstacle_on(dist, 10.0, np.array([False, False, True, True]), 0.1).tolist()
[True, False, True, False]
>>> was_on = np.array([False, True, True, False])
>>> goal_on(np.array([4.8, 4.8, 4.4, 5.2]), 5.0, was_on, 0.1).tolist()
[False, True, False, True]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.swarm.nsb import obstacle_rows

__all__ = ["goal_on", "hysteresis_obstacle_rows", "obstacle_on"]


def obstacle_on(
    dist: NDArray[np.float64],
    safe: NDArray[np.float64] | float,
    previous: NDArray[np.bool_] | None,
    hysteresis: float,
) -> NDArray[np.bool_]:
    """Obstacle activity: on inside ``safe``; kept on up to ``(1 + hysteresis) * safe``."""
    inner: NDArray[np.bool_] = dist < safe
    if previous is None or hysteresis == 0:
        return inner
    out: NDArray[np.bool_] = inner | (previous & (dist < (1.0 + hysteresis) * np.asarray(safe)))
    return out


def goal_on(
    dist: NDArray[np.float64],
    tolerance: float,
    previous: NDArray[np.bool_] | None,
    hysteresis: float,
) -> NDArray[np.bool_]:
    """Goal activity: on beyond ``tolerance``, off again within ``(1 - hysteresis)`` times it."""
    outside: NDArray[np.bool_] = dist > tolerance
    if previous is None or hysteresis == 0:
        return outside
    out: NDArray[np.bool_] = outside | (previous & (dist > (1.0 - hysteresis) * tolerance))
    return out


def hysteresis_obstacle_rows(
    positions: NDArray[np.float64],
    obstacles: NDArray[np.float64],
    safe_distances: NDArray[np.float64],
    previous: NDArray[np.bool_] | None,
    hysteresis: float,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """:func:`~fuzzynsb.swarm.nsb.obstacle_rows` with the activation band of the module.

    Returns
    -------
    rows, errors, active:
        As :func:`~fuzzynsb.swarm.nsb.obstacle_rows`, with ``errors`` clipped at 0 inside the
        band; identical to it for ``hysteresis = 0``.
    """
    safe = np.asarray(safe_distances, dtype=np.float64).reshape(-1)
    if hysteresis == 0 or previous is None:
        return obstacle_rows(positions, obstacles, safe)
    band = (1.0 + hysteresis) * safe
    rows, err_band, in_band = obstacle_rows(positions, obstacles, band)
    dist = np.where(in_band, err_band + band[None, :], np.inf)
    active = obstacle_on(dist, safe[None, :], previous, hysteresis)
    errors = np.where(active, np.minimum(dist - safe[None, :], 0.0), 0.0)
    rows = np.where(active[:, :, None], rows, 0.0)
    return rows, errors, active
