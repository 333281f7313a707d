"""Reference computations for the tests, written independently of the package's integrator."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np

from fuzzynsb.bounds.certfile import CertificateFile
from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.cutbalance_search import certify_cut_balance
from fuzzynsb.bounds.eventual_search import certify_eventual
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.vbound import vdot_sum_sq_bound
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.fuzzy.envelope import LowerEnvelope, lower_envelope
from fuzzynsb.fuzzy.spec import spec_to_yaml


def euler(
    design: Any, p: np.ndarray, *, dt: float, steps: int, tol: float = 1e-7
) -> tuple[np.ndarray, bool]:
    """Eq. (8) on all ordered pairs at once, explicit Euler for at most ``steps`` steps.

    Returns the final positions and whether the largest speed fell below ``tol * d``.
    """
    d = float(design.distance)
    p = p.astype(float).copy()
    for _ in range(steps):
        diff = p[None, :, :] - p[:, None, :]  # p_j - p_i
        s = np.linalg.norm(diff, axis=2)
        np.fill_diagonal(s, 1.0)
        f = np.asarray(design.force(s - d), dtype=float)
        np.fill_diagonal(f, 0.0)
        v = np.einsum("ij,ijk->ik", f / s, diff)
        p += dt * v
        if np.max(np.linalg.norm(v, axis=1)) < tol * d:
            return p, True
    return p, False


def radius(p: np.ndarray) -> float:
    """The farthest robot's distance to the centroid."""
    return float(np.max(np.linalg.norm(p - p.mean(axis=0), axis=1)))


def skfuzzy_outputs(sim: Any, values: Any) -> np.ndarray:
    """scikit-fuzzy's own output ``f`` for each input ``u`` of ``values``
    (``sim`` a ``ControlSystemSimulation`` with input ``"u"`` and output ``"f"``)."""
    out = []
    for v in np.asarray(values, dtype=float).ravel():
        sim.input["u"] = float(v)
        sim.compute()
        out.append(sim.output["f"])
    return np.array(out)


def ball(rng: np.random.Generator, count: int, dim: int, radius: float) -> np.ndarray:
    """``count`` points in the ball of ``radius`` (half inside, half on its sphere)."""
    x = rng.normal(size=(count, dim))
    x /= np.linalg.norm(x, axis=1)[:, None]
    inside = rng.uniform(0, 1, count) ** (1 / dim)
    inside[: count // 2] = 1.0
    return x * (radius * inside)[:, None]


@functools.cache
def make_file(design: Design, robots: int, dim: int, *, equilibria: bool) -> CertificateFile:
    """Every certificate of ``design`` for ``robots`` robots, as the searches make them (kept
    for the session: the test modules that check certificate files share them)."""
    force: Design | LowerEnvelope = design
    env = None
    if design.pieces is None:
        env = lower_envelope(design)
        force = env
    rad = certify_radius(force, robots=robots, dim=dim)
    ok = check_certificate(rad, force)
    vb = vdot_sum_sq_bound(force, robots)
    ev = certify_eventual(force, rad if ok else vb)
    cb = certify_cut_balance(force, ev, line=dim == 1) if equilibria else None
    return CertificateFile.of(
        spec_to_yaml(design.spec),
        force=force,
        dim=dim,
        radius=rad,
        entry=None,
        vbound=vb,
        eventual=ev,
        equilibria=cb,
        envelope=env,
    )
