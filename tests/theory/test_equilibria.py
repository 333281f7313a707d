"""The worst-equilibrium search, checked against independent computations written here.

The field is recomputed with a plain double loop over pairs, the widest chain with a plain
Euler integration of eq. (8), and the stability verdict with a finite-difference Hessian of a
potential obtained by numerical quadrature of ``F``: none of them uses the module's code.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from fuzzynsb.errors import InputError
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.theory.equilibria import EquilibriumSearch, find_equilibria
from fuzzynsb.theory.hessian import (
    force_slope,
    potential_function,
    potential_hessian,
    stability,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
#: Small count budgets: the file must stay fast.
SMALL = {"starts": 2, "descent_steps": 200, "retries": 2, "continuation": 3, "kicks": 1}


@pytest.fixture(scope="module")
def paper() -> Design:
    return load_design(EXAMPLES / "paper.yaml")


@pytest.fixture(scope="module")
def search_1d(paper: Design) -> EquilibriumSearch:
    return find_equilibria(paper, robots=10, dim=1, **SMALL)


@pytest.fixture(scope="module")
def search_2d(paper: Design) -> EquilibriumSearch:
    return find_equilibria(paper, robots=10, dim=2, **SMALL)


def brute_field(p: np.ndarray, design: Design) -> np.ndarray:
    """Eq. (8) by a double loop over robots, one scalar force call per ordered pair."""
    n = p.shape[0]
    v = np.zeros_like(p)
    for i in range(n):
        for j in range(n):
            if i != j:
                r = p[j] - p[i]
                s = math.sqrt(float(r @ r))
                v[i] += float(design.force(s - design.distance)) * r / s
    return v


def quad_potential(p: np.ndarray, design: Design) -> float:
    """J = sum over pairs of the integral of F from 0 to s - d, by adaptive quadrature."""
    lo, hi = design.universe
    total = 0.0
    for i in range(p.shape[0]):
        for j in range(i + 1, p.shape[0]):
            u = float(np.linalg.norm(p[j] - p[i])) - design.distance
            inner = min(max(u, lo), hi)
            part, _ = quad(lambda x: float(design.force(x)), 0.0, inner, points=[0.0], limit=200)
            total += part + float(design.force(hi if u > hi else lo)) * (u - inner)
    return total


def fd_hessian(p: np.ndarray, design: Design, h: float = 1e-4) -> np.ndarray:
    """Central second differences of :func:`quad_potential`."""
    x = p.ravel()
    m = x.size

    def j(y: np.ndarray) -> float:
        return quad_potential(y.reshape(p.shape), design)

    out = np.zeros((m, m))
    for a in range(m):
        for b in range(a, m):
            ea, eb = np.zeros(m), np.zeros(m)
            ea[a], eb[b] = h, h
            val = (j(x + ea + eb) - j(x + ea - eb) - j(x - ea + eb) + j(x - ea - eb)) / (4 * h * h)
            out[a, b] = out[b, a] = val
    return out


@pytest.mark.slow
def test_every_equilibrium_solves_eq8_by_a_double_loop(
    search_1d: EquilibriumSearch, search_2d: EquilibriumSearch
) -> None:
    for res in (search_1d, search_2d):
        assert res.status == "found" and res.found == len(res.equilibria) >= 1
        for eq in res.equilibria:
            v = brute_field(np.array(eq.positions), load_design(EXAMPLES / "paper.yaml"))
            assert np.max(np.abs(v)) <= 1e-9, eq.label
            assert eq.residual <= res.threshold == pytest.approx(1e-9)


@pytest.mark.slow
def test_widest_chain_matches_a_long_euler_run(paper: Design, search_1d: EquilibriumSearch) -> None:
    n, d, dt = 10, paper.distance, 0.05
    x = 12.0 * np.arange(n, dtype=np.float64)
    for _ in range(200_000):
        v = np.zeros(n)
        for i in range(n):
            r = x - x[i]
            r[i] = 1.0
            f = paper.force(np.abs(r) - d) * np.sign(r)
            f[i] = 0.0
            v[i] = f.sum()
        if np.max(np.abs(v)) < 1e-12:
            break
        x = x + dt * v
    else:
        pytest.fail("the Euler run did not settle")
    radius = float(np.max(np.abs(x - x.mean())))
    assert search_1d.worst_radius == pytest.approx(radius, abs=1e-6)
    assert search_1d.worst_radius == pytest.approx(13.188, abs=1e-3)
    found = np.sort(np.array(search_1d.worst_positions)[:, 0])
    np.testing.assert_allclose(found, np.sort(x - x.mean()), atol=1e-6)
    assert search_1d.stable and search_1d.worst_stable_radius == search_1d.worst_radius


def test_chain_is_unstable_across_its_line_in_2d(search_2d: EquilibriumSearch) -> None:
    widest = search_2d.equilibria[0]
    assert widest.collinear and not widest.stable and widest.negative > 0
    assert search_2d.worst_radius == pytest.approx(13.188, abs=1e-3)
    assert search_2d.worst_stable_radius is not None
    assert search_2d.worst_stable_radius < search_2d.worst_radius
    stable = [e for e in search_2d.equilibria if e.stable]
    assert max(e.radius for e in stable) == search_2d.worst_stable_radius


def _reduced_eigenvalues(hess: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Eigenvalues of ``hess`` off the translations and the rotation (2-D), built here."""
    n = p.shape[0]
    q = p - p.mean(axis=0)
    modes = [np.tile([1.0, 0.0], n), np.tile([0.0, 1.0], n), np.column_stack([-q[:, 1], q[:, 0]])]
    rigid, _ = np.linalg.qr(np.column_stack([m.ravel() for m in modes]))
    full, _ = np.linalg.qr(np.column_stack([rigid, np.eye(2 * n)]))
    comp = full[:, 3 : 2 * n]
    return np.linalg.eigvalsh(comp.T @ hess @ comp)


@pytest.mark.slow
def test_stability_agrees_with_a_quadrature_hessian(paper: Design) -> None:
    res = find_equilibria(paper, robots=5, dim=2, **SMALL)
    checked = {True: 0, False: 0}
    for eq in res.equilibria:
        p = np.array(eq.positions)
        eig = _reduced_eigenvalues(fd_hessian(p, paper), p)
        if abs(eig[0]) < 1e-4:  # too close to call with finite differences
            continue
        assert eq.stable == bool(eig[0] > 0), eq.label
        assert eq.min_eigenvalue == pytest.approx(eig[0], abs=1e-4)
        checked[eq.stable] += 1
    assert checked[True] >= 1 and checked[False] >= 1


def test_hessian_matches_the_field_jacobian_by_differences(paper: Design) -> None:
    rng = np.random.default_rng(7)
    p = rng.uniform(0.0, 30.0, size=(5, 2))
    h = 1e-6
    x = p.ravel()
    jac = np.zeros((x.size, x.size))
    for k in range(x.size):
        e = np.zeros(x.size)
        e[k] = h
        up = brute_field((x + e).reshape(p.shape), paper).ravel()
        down = brute_field((x - e).reshape(p.shape), paper).ravel()
        jac[:, k] = (up - down) / (2 * h)
    np.testing.assert_allclose(potential_hessian(p, paper), -jac, atol=1e-7)


def test_potential_differs_from_quadrature_by_a_constant(paper: Design) -> None:
    rng = np.random.default_rng(3)
    energy = potential_function(paper)
    a, b = rng.uniform(0.0, 40.0, size=(2, 6, 2))
    assert energy(a)[0] - energy(b)[0] == pytest.approx(
        quad_potential(a, paper) - quad_potential(b, paper), abs=1e-9
    )
    np.testing.assert_allclose(energy(a)[1], -brute_field(a, paper), atol=1e-12)


def test_rigid_motions_keep_an_equilibrium(paper: Design, search_2d: EquilibriumSearch) -> None:
    stable = next(e for e in search_2d.equilibria if e.stable)
    p = np.array(stable.positions)
    th = 0.7
    rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    moved = p @ rot.T + np.array([123.0, -45.0])
    moved = moved[::-1]  # a permutation too
    assert np.max(np.abs(brute_field(moved, paper))) <= 1e-9
    centred = moved - moved.mean(axis=0)
    assert float(np.max(np.linalg.norm(centred, axis=1))) == pytest.approx(stable.radius)
    assert stability(moved, paper).stable


def test_equilibria_are_distinct_up_to_rigid_motions(search_2d: EquilibriumSearch) -> None:
    keys = []
    for eq in search_2d.equilibria:
        p = np.array(eq.positions)
        s = [np.linalg.norm(p[i] - p[j]) for i in range(len(p)) for j in range(i + 1, len(p))]
        keys.append(np.sort(s))
    for i in range(len(keys)):
        for j in range(i + 1, len(keys)):
            assert np.max(np.abs(keys[i] - keys[j])) > 1e-6
    radii = [e.radius for e in search_2d.equilibria]
    assert radii == sorted(radii, reverse=True)


@pytest.mark.slow
def test_budgets_are_counts(paper: Design) -> None:
    small = find_equilibria(paper, robots=6, dim=2, starts=0, descent_steps=0, continuation=0)
    more = find_equilibria(paper, robots=6, dim=2, starts=3, descent_steps=50, continuation=2)
    assert more.starts == small.starts + 3 + 1  # three random starts, one continuation chain
    assert small.worst_radius == pytest.approx(more.worst_radius)
    again = find_equilibria(paper, robots=6, dim=2, starts=3, descent_steps=50, continuation=2)
    assert again == more  # deterministic for a seed


def test_summary_and_validation(paper: Design, search_2d: EquilibriumSearch) -> None:
    out = search_2d.as_dict()
    assert {"worst_radius", "stable", "found", "residual", "worst_stable_radius"} <= set(out)
    assert "worst_positions" not in out
    assert len(search_2d.as_dict(include_positions=True)["worst_positions"]) == 10
    with pytest.raises(InputError, match="robots must be an integer >= 2, got 1") as info:
        find_equilibria(paper, robots=1)
    assert info.value.key == "robots"
    with pytest.raises(InputError, match="dim"):
        find_equilibria(paper, robots=3, dim=4)
    with pytest.raises(InputError, match="starts"):
        find_equilibria(paper, robots=3, starts=-1)


@pytest.mark.slow
def test_centroid_design_without_exact_pieces() -> None:
    design = load_design(EXAMPLES / "gaussian.yaml")
    res = find_equilibria(design, robots=4, dim=1, starts=1, descent_steps=100, continuation=2)
    assert res.status == "found"
    for eq in res.equilibria:
        assert np.max(np.abs(brute_field(np.array(eq.positions), design))) <= res.threshold


def test_nothing_accepted_gives_status_none(paper: Design) -> None:
    res = find_equilibria(
        paper, robots=4, dim=1, starts=0, spacings=(), continuation=0, descent_steps=0, max_nfev=1
    )
    assert (
        res.status == "none" and res.found == 0 and res.failed == res.starts == 3
    )  # line + two clusters
    assert math.isnan(res.worst_radius) and res.worst_positions == ()
    assert res.worst_stable_radius is None and not res.stable


def test_slope_takes_the_smaller_side_at_breakpoints(paper: Design) -> None:
    # paper.yaml: F(u) = u/10 on [-10, 0], u/50 on [0, 50], constant outside
    u = np.array([-20.0, -10.0, -5.0, 0.0, 1e-13, 20.0, 50.0, 70.0])
    expected = [0.0, 0.0, 0.1, 0.02, 0.02, 0.02, 0.0, 0.0]
    np.testing.assert_allclose(force_slope(paper, u), expected, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize(("name", "dim"), [("paper", 2), ("weak", 3), ("wiggly", 3)])
def test_no_gap_wider_than_d_in_any_projection(name: str, dim: int) -> None:
    """Lemma G of docs/eventual.rst: at an equilibrium the sorted projections on any direction
    have consecutive gaps at most ``d`` (the cut across a wider gap is attracted only). Checked
    on every equilibrium found, in random directions and along the farthest robot."""
    design = load_design(EXAMPLES / f"{name}.yaml")
    res = find_equilibria(design, robots=7, dim=dim, **SMALL)
    assert res.status == "found" and res.dim == dim
    rng = np.random.default_rng(3)
    for eq in res.equilibria:
        p = np.array(eq.positions)
        assert p.shape == (7, dim)
        e = p - p.mean(axis=0)
        far = e[int(np.argmax((e * e).sum(axis=1)))]
        dirs = [far / np.linalg.norm(far), *rng.normal(size=(40, dim))]
        for u in dirs:
            x = np.sort(p @ (u / np.linalg.norm(u)))
            assert float(np.max(np.diff(x))) <= design.distance * (1 + 1e-9), (eq.label, x)
