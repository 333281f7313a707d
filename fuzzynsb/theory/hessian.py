r"""Second-order facts about the swarm potential: the slope of ``F``, the Hessian, stability.

Eq. (8) is a gradient flow, :math:`\dot p = -\nabla J` with

.. math::

    J(p) = \sum_{i<j} P(s_{ij}), \qquad P'(s) = F(s - d), \qquad s_{ij} = \lVert p_j - p_i\rVert.

For one pair with unit direction :math:`u = (p_j - p_i)/s`, the block of the Hessian of
:math:`P(s_{ij})` with respect to :math:`p_j` is

.. math::

    A = P''(s)\, u u^\top + \frac{P'(s)}{s}\,(I - u u^\top), \qquad P''(s) = F'(s - d),

added to the diagonal blocks :math:`(i, i)` and :math:`(j, j)` and subtracted from
:math:`(i, j)` and :math:`(j, i)`. The Jacobian of the field of eq. (8) is minus this Hessian.

**Slope at a breakpoint.** ``F`` is piecewise linear (or linear-fractional), so :math:`F'`
jumps at the breakpoints and is zero outside the input universe (saturation). Where the
argument sits on a breakpoint (within :math:`10^{-9}` of the universe's width) this module
uses the *smaller* one-sided slope. A pair's contribution to the quadratic form is
:math:`F'\,(u\cdot\delta)^2 + (F/s)(\lVert\delta\rVert^2 - (u\cdot\delta)^2)` with
:math:`\delta = \delta p_j - \delta p_i`, increasing in :math:`F'`; so the Hessian built this
way is below (in the Loewner order) every one-sided second derivative of :math:`J`, and a
``stable`` verdict is conservative. Designs without exact pieces (centroid, gaussian sets) use
one-sided finite differences of ``F`` with step :math:`10^{-6}` of the universe's width.

**Rigid motions.** :math:`J` is invariant under translations and rotations, so the Hessian has
zero eigenvalues along them; :func:`stability` removes these modes (an orthonormal basis of
translations and, for ``n >= 2``, infinitesimal rotations, dropping any that vanish, e.g. the
rotation about the axis of a collinear swarm in 3-D) before looking at the smallest eigenvalue.

Examples
--------
>>> import numpy as np
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> from fuzzynsb.fuzzy.design import build_design
>>> design = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
>>> force_slope(design, np.array([-20.0, 0.0, 5.0])).tolist()
[0.0, 0.1, 0.1]
>>> pair = np.array([[0.0, 0.0], [10.0, 0.0]])
>>> st = stability(pair, design)
>>> st.stable, st.rigid_modes, round(st.min_eigenvalue, 12)
(True, 3, 0.2)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.fuzzy.design import Design
from fuzzynsb.io.validate import positive_number
from fuzzynsb.theory.paper import offsets

__all__ = [
    "CoincidentRobotsError",
    "Stability",
    "force_scale",
    "force_slope",
    "potential",
    "potential_function",
    "potential_hessian",
    "rigid_basis",
    "stability",
]

FloatArray = NDArray[np.float64]

#: Relative width (of the input universe) within which an argument counts as on a breakpoint.
_SNAP = 1e-9
#: Relative step (of the input universe's width) of the finite differences without pieces.
_FD_STEP = 1e-6
#: Grid used for ``max |F|`` when the design has no exact pieces.
_GRID = 2001
#: Grid (plus the breakpoints) on which :func:`potential` integrates ``F``.
_QUAD = 4001


class CoincidentRobotsError(ValueError):
    """Two robots at the same point: the Hessian of :math:`J` is not defined there."""


def _knots(design: Design) -> FloatArray:
    if design.pieces is None:
        raise ValueError(design.pieces_reason)  # pragma: no cover - callers check
    return np.array(
        [float(design.pieces[0].lo)] + [float(pc.hi) for pc in design.pieces], dtype=np.float64
    )


def force_scale(design: Design) -> float:
    """A natural force scale: :math:`\\max |F|` over the input universe.

    With exact pieces the maximum is taken at the pieces' ends (a linear-fractional function
    is monotone on each piece); otherwise on a grid of 2001 points spanning the universe.

    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> from fuzzynsb.fuzzy.design import build_design
    >>> force_scale(build_design(partition_spec([-5, 0, 20], [-1, 0, 0.5], distance=5)))
    1.0
    """
    u = _knots(design) if design.pieces is not None else np.linspace(*design.universe, _GRID)
    return float(np.max(np.abs(design.force(u))))


def force_slope(design: Design, u: FloatArray) -> FloatArray:
    """:math:`F'(u)`, elementwise, the smaller one-sided slope at breakpoints.

    The module docstring says when an argument counts as on a breakpoint. Zero outside the
    input universe (``F`` saturates there).
    """
    arr = np.asarray(u, dtype=np.float64)
    lo, hi = design.universe
    pieces = design.pieces
    if pieces is None:
        h = _FD_STEP * (hi - lo)
        f0 = design.force(arr)
        left = (f0 - design.force(arr - h)) / h
        right = (design.force(arr + h) - f0) / h
        out: FloatArray = np.minimum(left, right)
        return out
    knots = _knots(design)
    coef = np.array([[float(pc.p), float(pc.q), float(pc.r), float(pc.s)] for pc in pieces])
    snap = _SNAP * (hi - lo)
    near = np.abs(arr[..., None] - knots).min(axis=-1) <= snap
    nearest = knots[np.abs(arr[..., None] - knots).argmin(axis=-1)]
    x = np.where(near, nearest, arr)

    def slope(idx: NDArray[np.intp]) -> FloatArray:
        inside = (idx >= 0) & (idx < len(pieces))
        c = coef[np.clip(idx, 0, len(pieces) - 1)]
        den = c[..., 2] * x + c[..., 3]
        val = (c[..., 0] * c[..., 3] - c[..., 1] * c[..., 2]) / (den * den)
        res: FloatArray = np.where(inside, val, 0.0)
        return res

    right = slope(np.searchsorted(knots, x, side="right") - 1)  # knots[k] <= x < knots[k+1]
    left = slope(np.searchsorted(knots, x, side="left") - 1)  # knots[k] < x <= knots[k+1]
    out = np.minimum(left, right)
    return out


def potential(positions: FloatArray, design: Design) -> float:
    """The potential :math:`J = \\sum_{i<j} P(s_{ij})`, :math:`P(s) = \\int_0^{s-d} F(u)\\,du`.

    Shorthand for ``potential_function(design)(positions)``.

    >>> import numpy as np
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> from fuzzynsb.fuzzy.design import build_design
    >>> design = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
    >>> round(potential(np.array([[0.0], [14.0]]), design), 12)  # (4**2 / 2) / 10
    0.8
    """
    return potential_function(design)(positions)[0]


def potential_function(design: Design) -> Callable[[FloatArray], tuple[float, FloatArray]]:
    """:math:`J` and its gradient at positions ``(N, n)``, with ``F`` tabulated once.

    ``F`` is replaced by its linear interpolant on 4001 points of the input universe plus the
    breakpoints of its pieces, which is integrated exactly. So :math:`J` is exact for a
    piecewise-linear ``F`` and otherwise off by the interpolation error; the gradient returned
    is the exact gradient of the :math:`J` returned (minus the field of eq. (8) with the
    interpolated ``F``), which is what a line search needs. Outside the universe ``F`` is
    constant and :math:`P` linear.
    """
    lo, hi = design.universe
    grid = np.linspace(lo, hi, _QUAD)
    if design.pieces is not None:
        grid = np.union1d(grid, _knots(design))
    f = design.force(grid)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(grid))])
    zero = float(np.interp(0.0, grid, cum)) if lo <= 0.0 <= hi else 0.0
    slope = np.diff(f) / np.diff(grid)
    d = float(design.distance)

    def evaluate(positions: FloatArray) -> tuple[float, FloatArray]:
        p = np.asarray(positions, dtype=np.float64)
        n_rob, dim = p.shape
        iu, ju = np.triu_indices(n_rob, k=1)
        diff = p[ju] - p[iu]
        s = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        u = s - d
        x = np.clip(u, lo, hi)
        k = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, len(grid) - 2)
        t = x - grid[k]
        inner = cum[k] + f[k] * t + 0.5 * slope[k] * t * t
        outer = f[0] * np.minimum(u - lo, 0.0) + f[-1] * np.maximum(u - hi, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            w = np.where(s > 0, (f[k] + slope[k] * t) / s, 0.0)
        grad = np.empty((n_rob, dim))
        for c in range(dim):
            pull = w * diff[:, c]  # dP/dp_j along axis c; dP/dp_i is its negative
            grad[:, c] = np.bincount(ju, pull, n_rob) - np.bincount(iu, pull, n_rob)
        return float(np.sum(inner + outer - zero)), grad

    return evaluate


def _pairs(positions: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Differences ``p_j - p_i`` (N, N, n) and distances (N, N) with an inf diagonal."""
    p = np.asarray(positions, dtype=np.float64)
    diff = p[None, :, :] - p[:, None, :]
    s = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
    np.fill_diagonal(s, np.inf)
    return diff, s


def potential_hessian(positions: FloatArray, design: Design) -> FloatArray:
    """Hessian of :math:`J` at ``positions`` (shape ``(N*n, N*n)``, robot-major order).

    The Jacobian of the field of eq. (8) is its negative. Coincident robots (``s = 0``) have
    no Hessian and raise :class:`CoincidentRobotsError` (a ``ValueError``).

    >>> import numpy as np
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> from fuzzynsb.fuzzy.design import build_design
    >>> design = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
    >>> potential_hessian(np.array([[0.0], [10.0]]), design).tolist()
    [[0.1, -0.1], [-0.1, 0.1]]
    """
    p = np.asarray(positions, dtype=np.float64)
    n_rob, dim = p.shape
    diff, s = _pairs(p)
    if n_rob > 1 and not float(s.min()) > 0:
        raise CoincidentRobotsError("coincident robots: the Hessian of J is not defined there")
    d = positive_number(design.distance, key="distance")
    with np.errstate(invalid="ignore"):
        u = diff / s[:, :, None]
    u[np.arange(n_rob), np.arange(n_rob)] = 0.0
    err = s - d
    np.fill_diagonal(err, 0.0)
    f = design.force(err)
    fp = force_slope(design, err)
    g = f / s  # P'(s)/s, zero on the diagonal (s = inf there)
    uu = u[:, :, :, None] * u[:, :, None, :]
    blocks = (fp - g)[:, :, None, None] * uu + g[:, :, None, None] * np.eye(dim)
    idx = np.arange(n_rob)
    blocks[idx, idx] = 0.0
    hess = -blocks
    hess[idx, idx] = blocks.sum(axis=1)
    out: FloatArray = hess.transpose(0, 2, 1, 3).reshape(n_rob * dim, n_rob * dim)
    return out


def rigid_basis(positions: FloatArray) -> FloatArray:
    """Orthonormal columns spanning the infinitesimal translations and rotations.

    Shape ``(N*n, k)``: ``n`` translations plus the rotations of the planes of the axes that
    do not vanish (none in 1-D; for a collinear swarm in 3-D the rotation about its axis does).
    """
    q = offsets(positions)
    n_rob, dim = q.shape
    modes = []
    for k in range(dim):
        t = np.zeros((n_rob, dim))
        t[:, k] = 1.0
        modes.append(t.ravel())
    for a in range(dim):
        for b in range(a + 1, dim):
            r = np.zeros((n_rob, dim))
            r[:, a], r[:, b] = -q[:, b], q[:, a]
            modes.append(r.ravel())
    m = np.array(modes).T
    uvec, sv, _ = np.linalg.svd(m, full_matrices=False)
    keep = sv > 1e-9 * max(float(sv.max()), 1.0)
    out: FloatArray = uvec[:, keep]
    return out


@dataclass(frozen=True)
class Stability:
    """Second-order test of an equilibrium.

    Attributes
    ----------
    stable:
        Whether every eigenvalue of the Hessian of :math:`J` off the rigid motions is
        ``>= -tol * scale``.
    min_eigenvalue:
        Smallest eigenvalue off the rigid motions (``inf`` when nothing is left).
    scale:
        Largest absolute eigenvalue off the rigid motions (``1.0`` if it is zero); at an
        equilibrium the rigid motions are zero modes, so this is the Hessian's spectral radius.
    rigid_modes:
        Number of rigid motions removed.
    negative:
        Number of eigenvalues ``< -tol * scale`` (the Morse index; 0 when ``stable``).
    """

    stable: bool
    min_eigenvalue: float
    scale: float
    rigid_modes: int
    negative: int


def stability(positions: FloatArray, design: Design, *, tol: float = 1e-9) -> Stability:
    """Classify an equilibrium by the Hessian of :math:`J` with the rigid motions removed.

    Parameters
    ----------
    positions:
        Shape ``(N, n)``, an equilibrium of eq. (8).
    design:
        The design (``force``, ``distance``, ``pieces``, ``universe``).
    tol:
        Relative tolerance on the eigenvalues (relative to :attr:`Stability.scale`).
    """
    tol = positive_number(tol, key="tol")
    hess = potential_hessian(positions, design)
    rigid = rigid_basis(positions)
    # orthonormal complement of the rigid motions
    full, _, _ = np.linalg.svd(rigid, full_matrices=True)
    comp = full[:, rigid.shape[1] :]
    if comp.shape[1] == 0:
        return Stability(True, math.inf, 1.0, rigid.shape[1], 0)
    eig = np.linalg.eigvalsh(comp.T @ hess @ comp)
    # at an equilibrium the rigid motions are zero modes, so this is the spectral radius
    scale = float(np.max(np.abs(eig)))
    scale = scale if scale > 0 else 1.0
    limit = -tol * scale
    negative = int(np.sum(eig < limit))
    return Stability(
        stable=negative == 0,
        min_eigenvalue=float(eig[0]),
        scale=scale,
        rigid_modes=int(rigid.shape[1]),
        negative=negative,
    )
