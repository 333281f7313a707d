r"""The worst equilibrium: how big can a swarm be when eq. (8) has come to rest?

The equilibria of eq. (8) are the zeros of the field
:math:`v_i = \sum_{j\ne i} F(s_{ij} - d)\,(p_j - p_i)/s_{ij}`, the critical points of the
potential :math:`J` of :mod:`fuzzynsb.theory.hessian`. The size of a swarm at rest is its
farthest radius :math:`R = \max_i \lVert p_i - p_c\rVert`. :func:`find_equilibria` looks for
the equilibrium with the largest :math:`R`, from several families of seeds:

* **chains** (collinear swarms, an invariant subspace of eq. (8)), solved on the line: uniform
  spacings, two and three clusters, the state a line start converges to, and a continuation in
  ``N`` (the chain for a smaller swarm, resampled to more robots, seeds the next size);
* **symmetric shapes** (``n >= 2``): regular rings at several spacings, a ring around one
  robot, two clusters, and a sphere shell in 3-D;
* **random** starts in a box or a Gaussian cloud;
* **kicked chains** (``n >= 2``): the widest chains nudged off their line, because a chain may
  be unstable across it.

Every seed except the chains first descends :math:`J` (a number of nonlinear conjugate
gradient iterations; eq. (8) is the gradient flow of :math:`J`, so this goes where the
dynamics go, only faster), then all are solved by least squares on the field
(``scipy.optimize.least_squares``, Levenberg-Marquardt, analytic Jacobian = minus the Hessian
of :math:`J`, with the centroid pinned by extra residual rows to quotient out translations);
a seed whose solve fails descends further and is solved again (``retries``). A point is
**accepted** only when

.. math::

    \max_{i,k} |v_{ik}| \le \text{tol}\cdot \max_u |F(u)|

(the field's largest component, computed by :func:`fuzzynsb.swarm.dynamics.pair_field`,
against ``tol`` times the largest force over the input universe, :func:`~fuzzynsb.theory.
hessian.force_scale`) and no two robots are closer than :math:`10^{-6} d`. Accepted points
are deduplicated up to translation, rotation, reflection and permutation by their sorted pair
distances (equal within :math:`10^{-6} d`), and each distinct one is classified by
:func:`~fuzzynsb.theory.hessian.stability`.

This is a search, not a proof: a larger equilibrium may exist that no seed reaches.

Examples
--------
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> from fuzzynsb.fuzzy.design import build_design
>>> design = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
>>> res = find_equilibria(design, robots=3, dim=1, starts=2)
>>> res.status, round(res.worst_radius, 9), res.stable
('found', 6.666666667, True)
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares, minimize

from fuzzynsb.fuzzy.design import Design
from fuzzynsb.io.validate import dimension, integer, positive_number, robot_count
from fuzzynsb.swarm.dynamics import pair_field, swarm_shape
from fuzzynsb.theory.hessian import (
    CoincidentRobotsError,
    force_scale,
    potential_function,
    potential_hessian,
    stability,
)
from fuzzynsb.theory.paper import offsets
from fuzzynsb.theory.results import positions_tuple

__all__ = ["Equilibrium", "EquilibriumSearch", "find_equilibria"]

FloatArray = NDArray[np.float64]
Positions = tuple[tuple[float, ...], ...]

#: Spacings of the uniform chain seeds, in units of ``d``.
SPACINGS: tuple[float, ...] = (0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.6, 2.0)
#: Two robots closer than this fraction of ``d`` make a point unacceptable.
_MIN_GAP = 1e-6
#: Pair distances equal within this fraction of ``d`` mean the same equilibrium.
_SAME = 1e-6


@dataclass(frozen=True)
class Equilibrium:
    """One distinct equilibrium found.

    Attributes
    ----------
    radius:
        Farthest radius :math:`\\max_i\\lVert p_i - p_c\\rVert`.
    residual:
        Largest component of the field of eq. (8) at ``positions``.
    stable:
        Whether the Hessian of :math:`J` off the rigid motions has no negative eigenvalue.
    min_eigenvalue:
        Its smallest eigenvalue off the rigid motions.
    negative:
        Number of negative eigenvalues (Morse index).
    collinear:
        Whether every robot lies on one line.
    label:
        The seed family that first reached it (``"chain"``, ``"ring"``, ``"random"``, ...).
    positions:
        The robots' positions, centroid at the origin.
    """

    radius: float
    residual: float
    stable: bool
    min_eigenvalue: float
    negative: int
    collinear: bool
    label: str
    positions: Positions


@dataclass(frozen=True)
class EquilibriumSearch:
    """Result of :func:`find_equilibria`.

    Attributes
    ----------
    robots, dim:
        ``N`` and ``n``.
    status:
        ``"found"`` if at least one equilibrium was accepted, else ``"none"``.
    worst_radius:
        Largest farthest radius over the equilibria found (``nan`` if none).
    worst_positions:
        Its positions (empty if none).
    stable:
        Whether that widest equilibrium is stable.
    residual:
        Its field residual (largest component).
    worst_stable_radius:
        Largest radius over the *stable* equilibria found (``None`` if none is stable).
    found:
        Number of distinct equilibria.
    starts:
        Number of seeds tried.
    failed:
        Seeds that gave no acceptable point (not converged, or robots coincide).
    threshold:
        The acceptance bound on the residual, ``tol * force_scale``.
    force_scale:
        :math:`\\max_u |F(u)|` over the input universe.
    equilibria:
        Every distinct equilibrium, widest first.
    """

    robots: int
    dim: int
    status: Literal["found", "none"]
    worst_radius: float
    worst_positions: Positions
    stable: bool
    residual: float
    worst_stable_radius: float | None
    found: int
    starts: int
    failed: int
    threshold: float
    force_scale: float
    equilibria: tuple[Equilibrium, ...]

    def as_dict(self, *, include_positions: bool = False) -> dict[str, Any]:
        """JSON-ready summary (the positions of the widest one only on request)."""
        out: dict[str, Any] = {
            "robots": self.robots,
            "dim": self.dim,
            "status": self.status,
            "worst_radius": self.worst_radius,
            "stable": self.stable,
            "residual": self.residual,
            "worst_stable_radius": self.worst_stable_radius,
            "found": self.found,
            "starts": self.starts,
            "failed": self.failed,
            "threshold": self.threshold,
            "force_scale": self.force_scale,
        }
        if include_positions:
            out["worst_positions"] = [list(row) for row in self.worst_positions]
        return out


# --------------------------------------------------------------------------- solving


def _field(p: FloatArray, design: Design) -> FloatArray:
    v, _ = pair_field(p, design.force, design.distance, workers=1)
    return v


def _solve(x0: FloatArray, design: Design, *, max_nfev: int) -> FloatArray | None:
    """Least squares on the field from ``x0`` with the centroid pinned; ``None`` if it fails."""
    n_rob, dim = x0.shape
    weight = force_scale(design) / design.distance
    centre = x0.mean(axis=0)
    pin = np.kron(np.ones(n_rob) / n_rob, np.eye(dim)) * weight  # (dim, N*dim)

    def fun(x: FloatArray) -> FloatArray:
        p = x.reshape(n_rob, dim)
        return np.concatenate([_field(p, design).ravel(), weight * (p.mean(axis=0) - centre)])

    def jac(x: FloatArray) -> FloatArray:
        return np.vstack([-potential_hessian(x.reshape(n_rob, dim), design), pin])

    try:
        sol = least_squares(
            fun, x0.ravel(), jac=jac, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15,
            max_nfev=max_nfev,
        )  # fmt: skip
    except CoincidentRobotsError:
        return None
    out: FloatArray = np.asarray(sol.x, dtype=np.float64).reshape(n_rob, dim)
    return out if np.all(np.isfinite(out)) else None


def _descend(x0: FloatArray, design: Design, steps: int) -> FloatArray:
    """Up to ``steps`` conjugate-gradient iterations on :math:`J` (gradient: minus the field)."""
    if steps == 0:
        return x0
    shape = x0.shape
    energy = potential_function(design)

    def fun(x: FloatArray) -> tuple[float, FloatArray]:
        value, grad = energy(x.reshape(shape))
        return value, grad.ravel()

    sol = minimize(
        fun, x0.ravel(), jac=True, method="CG", options={"maxiter": steps, "gtol": 1e-12}
    )
    return np.asarray(sol.x, dtype=np.float64).reshape(shape)


def _resample(x: FloatArray, robots: int) -> FloatArray:
    """A sorted chain of ``len(x)`` robots stretched to ``robots`` robots (same extent)."""
    xs = np.sort(x)
    grid = np.linspace(0.0, len(xs) - 1.0, robots)
    out: FloatArray = np.interp(grid, np.arange(len(xs), dtype=np.float64), xs)
    return out


# --------------------------------------------------------------------------- seeds


def _chain_seeds(robots: int, d: float, spacings: tuple[float, ...]) -> Iterator[FloatArray]:
    """1-D starts: uniform chains, two and three clusters."""
    n = robots
    for c in spacings:
        yield c * d * np.arange(n, dtype=np.float64)
    for parts in (2, 3):
        if n < 2 * parts:
            continue
        for gap in (1.0, 3.0):
            group = np.arange(n) * parts // n  # cluster index of each robot
            yield 0.1 * d * np.arange(n) + gap * d * group


def _continuation(
    design: Design, robots: int, steps: int, max_nfev: int, threshold: float
) -> FloatArray | None:
    """The chain for a ladder of sizes ``2 .. N``, each seeded by the previous one resampled."""
    d = design.distance
    sizes = sorted({round(float(m)) for m in np.geomspace(2, robots, steps + 1)} - {robots})
    chain = np.array([0.0, d])
    for m in [*sizes, robots]:
        sol = _solve(_resample(chain, m)[:, None], design, max_nfev=max_nfev)
        if sol is not None and _residual(sol, design) <= threshold:
            chain = sol[:, 0]
        elif m == robots:
            return None
    return chain if len(chain) == robots else None


def _shape_seeds(robots: int, dim: int, d: float) -> Iterator[tuple[str, FloatArray]]:
    """Symmetric starts in ``dim >= 2``: rings, a ring around a robot, two clusters, a shell."""
    n = robots
    for c in (0.5, 1.0, 1.5):
        for centre in (0, 1):
            k = n - centre
            if k < 2:
                continue
            th = 2 * math.pi * np.arange(k) / k
            r = c * d / (2 * math.sin(math.pi / k))
            p = np.zeros((n, dim))
            p[centre:, 0], p[centre:, 1] = r * np.cos(th), r * np.sin(th)
            yield ("ring" if centre == 0 else "ring+centre"), p
    golden = math.pi * (3 - math.sqrt(5))
    ball = np.zeros((n, dim))  # Fibonacci points on a unit circle (2-D) or sphere (3-D)
    t = np.arange(n) + 0.5
    ball[:, 0], ball[:, 1] = np.cos(golden * t), np.sin(golden * t)
    if dim == 3:
        z = 1 - 2 * t / n
        ball[:, :2] *= np.sqrt(1 - z * z)[:, None]
        ball[:, 2] = z
        yield "shell", ball * d * math.sqrt(n / (4 * math.pi))
    ball *= np.sqrt(t / n)[:, None]  # spread over the unit disc or ball
    two = 0.3 * d * ball
    two[: n // 2, 0] += 3 * d
    yield "two-clusters", two


def _residual(p: FloatArray, design: Design) -> float:
    return float(np.max(np.abs(_field(p, design)))) if p.size else 0.0


def _pair_key(p: FloatArray) -> FloatArray:
    diff = p[None, :, :] - p[:, None, :]
    s = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
    out: FloatArray = np.sort(s[np.triu_indices(p.shape[0], k=1)])
    return out


def _collinear(p: FloatArray) -> bool:
    sv = np.linalg.svd(offsets(p), compute_uv=False)
    return bool(sv.size < 2 or sv[1] <= 1e-9 * max(float(sv[0]), 1.0))


# --------------------------------------------------------------------------- the search


def find_equilibria(
    design: Design,
    *,
    robots: int,
    dim: int = 2,
    starts: int = 8,
    seed: int = 0,
    tol: float = 1e-9,
    spacings: tuple[float, ...] = SPACINGS,
    continuation: int = 6,
    descent_steps: int = 300,
    kicks: int = 2,
    retries: int = 3,
    max_nfev: int = 100,
) -> EquilibriumSearch:
    """Search for the equilibrium of eq. (8) with the largest farthest radius.

    Parameters
    ----------
    design:
        The design (``force``, ``distance``, ``pieces``, ``universe``).
    robots, dim:
        ``N >= 2`` and ``n`` in 1, 2, 3.
    starts:
        Number of random starts (box and Gaussian clouds, alternately).
    seed:
        Seed of the random starts and kicks.
    tol:
        Acceptance: the field's largest component must be ``<= tol * force_scale(design)``;
        also the relative eigenvalue tolerance of the stability test.
    spacings:
        Spacings of the uniform chain seeds, in units of ``d``.
    continuation:
        Number of smaller sizes in the continuation ladder (0: no continuation).
    descent_steps:
        Nonlinear conjugate-gradient iterations on :math:`J` before solving, for the non-chain
        seeds (and the line start, whose descended state is one of the chains).
    kicks:
        For ``dim >= 2``: how many of the widest chains are nudged off their line, descended
        and solved again.
    retries:
        For the non-chain seeds: how many more rounds of ``descent_steps`` iterations to run
        when the solve after a round gives no acceptable point (a solve started too far from
        an equilibrium, or among the kinks of ``F``, may not converge).
    max_nfev:
        Largest number of field evaluations per least-squares solve.

    Returns
    -------
    EquilibriumSearch
    """
    n = robot_count(robots)
    dim = dimension(dim)
    budget = {
        key: integer(val, key=key, minimum=0)
        for key, val in (
            ("starts", starts), ("continuation", continuation), ("descent_steps", descent_steps),
            ("kicks", kicks), ("retries", retries),
        )
    }  # fmt: skip
    nfev = integer(max_nfev, key="max_nfev", minimum=1)
    tol = positive_number(tol, key="tol")
    d = positive_number(design.distance, key="distance")
    scale = force_scale(design)
    threshold = tol * scale
    rng = np.random.default_rng([seed, n, dim, 4])
    found: list[tuple[FloatArray, Equilibrium]] = []
    tried = failed = 0

    def accept(p: FloatArray | None, label: str) -> bool:
        nonlocal tried, failed
        tried += 1
        if p is None:
            failed += 1
            return False
        res = _residual(p, design)
        key = _pair_key(p)
        if not (res <= threshold and key[0] > _MIN_GAP * d):
            failed += 1
            return False
        if any(np.max(np.abs(key - k)) <= _SAME * d for k, _ in found):
            return True
        q = offsets(p)
        st = stability(q, design, tol=tol)
        eq = Equilibrium(
            radius=swarm_shape(q).max_radius,
            residual=res,
            stable=st.stable,
            min_eigenvalue=st.min_eigenvalue,
            negative=st.negative,
            collinear=_collinear(q),
            label=label,
            positions=positions_tuple(q),
        )
        found.append((key, eq))
        return True

    def embed(x: FloatArray) -> FloatArray:
        p = np.zeros((n, dim))
        p[:, 0] = x
        return p

    # chains, solved on the line, then checked (and classified) in the full space
    chain_starts = list(_chain_seeds(n, d, spacings))
    line = (1.2 * d * np.arange(n, dtype=np.float64))[:, None]
    line = _descend(line, design, budget["descent_steps"])
    chains: list[FloatArray | None] = [
        _solve(x[:, None], design, max_nfev=nfev) for x in chain_starts
    ]
    chains.append(_solve(line, design, max_nfev=nfev))
    if budget["continuation"]:
        cont = _continuation(design, n, budget["continuation"], nfev, threshold)
        chains.append(None if cont is None else cont[:, None])
    for c in chains:
        accept(None if c is None else embed(c[:, 0]), "chain")
    # symmetric shapes and random starts: descend J, then solve in the full space
    seeds: list[tuple[str, FloatArray]] = list(_shape_seeds(n, dim, d)) if dim >= 2 else []
    side = 1.5 * d * n ** (1.0 / dim)
    for k in range(budget["starts"]):
        if k % 2 == 0:
            seeds.append(("random", rng.uniform(0.0, side * rng.uniform(0.3, 2.0), (n, dim))))
        else:
            seeds.append(("random", rng.normal(0.0, side * rng.uniform(0.1, 1.0), (n, dim))))
    if dim >= 2:
        widest = sorted((e for _, e in found if e.collinear), key=lambda e: -e.radius)
        for e in widest[: budget["kicks"]]:
            kick = rng.normal(0.0, 1e-3 * d, (n, dim))
            seeds.append(("kicked-chain", np.array(e.positions) + kick))
    for label, x0 in seeds:
        low = x0
        for _ in range(budget["retries"] + 1):  # descend further while the solve fails
            low = _descend(low, design, budget["descent_steps"])
            sol = _solve(low, design, max_nfev=nfev)
            if sol is not None and _residual(sol, design) <= threshold:
                break
        accept(sol, label)

    eqs = tuple(sorted((e for _, e in found), key=lambda e: -e.radius))
    stable = [e.radius for e in eqs if e.stable]
    radius, positions, is_stable, residual = (
        (eqs[0].radius, eqs[0].positions, eqs[0].stable, eqs[0].residual)
        if eqs
        else (math.nan, (), False, math.nan)
    )
    return EquilibriumSearch(
        robots=n,
        dim=dim,
        status="found" if eqs else "none",
        worst_radius=radius,
        worst_positions=positions,
        stable=is_stable,
        residual=residual,
        worst_stable_radius=max(stable) if stable else None,
        found=len(eqs),
        starts=tried,
        failed=failed,
        threshold=threshold,
        force_scale=scale,
        equilibria=eqs,
    )
