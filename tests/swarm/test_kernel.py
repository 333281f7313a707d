"""The compiled pair kernel against independent computations (full N x N numpy, plain loops)."""

from __future__ import annotations

import math
import subprocess
import sys
import tracemalloc
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from fuzzynsb.errors import InputError
from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.swarm import kernel, loops
from fuzzynsb.swarm.dynamics import min_pair_distance, numpy_pair_field, pair_field
from fuzzynsb.theory.paper import diameter, vdot

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


@pytest.fixture(scope="module")
def designs() -> dict[str, Design]:
    # paper: affine pieces; trapezoids: linear-fractional pieces; gaussian: centroid (no table)
    return {
        name: load_design(EXAMPLES / f"{name}.yaml") for name in ("paper", "trapezoids", "gaussian")
    }


def full_matrix_field(p: np.ndarray, design: Design) -> tuple[np.ndarray, float]:
    """Eq. (8) from the whole N x N matrix of pairs (small N only), coincident rule included."""
    n = p.shape[0]
    diff = p[None, :, :] - p[:, None, :]  # [i, j] = p_j - p_i
    s = np.sqrt(np.sum(diff * diff, axis=2))
    f = design.force(s - design.distance)
    off = ~np.eye(n, dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(off & (s > 0), f / s, 0.0)
    v = np.sum(g[:, :, None] * diff, axis=1)
    same = off & (s == 0)
    sign = np.sign(np.arange(n)[None, :] - np.arange(n)[:, None])
    v[:, 0] += np.sum(np.where(same, f * sign, 0.0), axis=1)
    return v, float(s[off].min())


def configurations(dim: int, seed: int) -> list[np.ndarray]:
    rng = np.random.default_rng([dim, seed])
    spread = rng.uniform(-30, 30, (40, dim)) + 500.0  # far from the origin on purpose
    tight = rng.normal(0, 3, (25, dim))  # most pairs on the repulsive side
    dup = rng.uniform(0, 80, (30, dim))
    dup[[3, 11, 12]] = dup[7]  # coincident robots
    dup[20] = dup[21] + 1e-9  # nearly coincident
    return [spread, tight, dup]


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("name", ["paper", "trapezoids", "gaussian"])
def test_field_matches_full_matrix(designs: dict[str, Design], name: str, dim: int) -> None:
    design = designs[name]
    assert (kernel.force_table(design.force) is None) == (name == "gaussian")
    for p in configurations(dim, 0):
        got, smin = pair_field(p, design.force, design.distance)
        ref, rmin = full_matrix_field(p, design)
        scale = np.sum(np.abs(design.force(np.linspace(-10, 50, 7)))) * p.shape[0]
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * scale)
        assert smin == pytest.approx(rmin, rel=1e-12, abs=1e-300)


def test_plain_loop_paper_by_hand(designs: dict[str, Design]) -> None:
    """Robot by robot, pair by pair, with F written out: 0.1 u below 0, 0.02 u above, clipped."""
    design = designs["paper"]

    def f(u: float) -> float:
        u = min(max(u, -10.0), 50.0)
        return 0.1 * u if u < 0 else 0.02 * u

    p = np.random.default_rng(5).uniform(0, 70, (23, 2))
    got, _ = pair_field(p, design.force, 10.0)
    for i in range(len(p)):
        v = [0.0, 0.0]
        for j in range(len(p)):
            if j != i:
                dx, dy = p[j] - p[i]
                s = math.hypot(dx, dy)
                v[0] += f(s - 10.0) * dx / s
                v[1] += f(s - 10.0) * dy / s
        assert got[i] == pytest.approx(v, rel=1e-12, abs=1e-12)


def test_table_is_the_exact_force(designs: dict[str, Design]) -> None:
    # each row of the table reproduces the exact rational pieces at their ends and middle
    for name in ("paper", "trapezoids"):
        design = designs[name]
        table = kernel.force_table(design)
        assert table is not None and design.pieces is not None
        for k, pc in enumerate(design.pieces):
            c = table.coef[k]
            for x in (pc.lo, (pc.lo + pc.hi) / 2, pc.hi):
                exact = design.force_exact(Fraction(x))
                val = (c[0] * float(x) + c[1]) / (c[2] * float(x) + c[3])
                assert val == pytest.approx(float(exact), rel=1e-14, abs=1e-15)


def test_numpy_path_agrees_with_kernel(designs: dict[str, Design]) -> None:
    design = designs["trapezoids"]
    p = np.random.default_rng(3).uniform(0, 150, (700, 2))
    got, smin = pair_field(p, design.force, design.distance)
    ref, rmin = numpy_pair_field(p, design.force, design.distance, chunk=50)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    assert smin == pytest.approx(rmin, rel=1e-12)


def exact_field(p: np.ndarray, design: Design) -> list[list[Fraction]]:
    """Eq. (8) summed exactly in rationals: each term from the float distance, F exact."""
    n, dim = p.shape
    d = Fraction(design.distance)
    lo, hi = (Fraction(v) for v in design.universe)
    out = [[Fraction(0)] * dim for _ in range(n)]
    for i in range(n):
        for j in range(n):
            if j == i:
                continue
            s = math.sqrt(sum(float(p[j, k] - p[i, k]) ** 2 for k in range(dim)))
            f = design.force_exact(min(max(Fraction(s) - d, lo), hi))
            for k in range(dim):
                out[i][k] += f * (Fraction(p[j, k]) - Fraction(p[i, k])) / Fraction(s)
    return out


@pytest.mark.slow
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_symmetric_kernel_against_exact_rationals(designs: dict[str, Design], dim: int) -> None:
    """Tiny N: each robot's velocity within 1e-13 of its terms' size from the exact sum."""
    design = designs["paper"]
    table = kernel.force_table(design.force)
    assert table is not None
    p = np.random.default_rng([7, dim]).uniform(0, 40, (9, dim))
    for symmetric in (True, False):
        got, _ = kernel.field(p, table, design.distance, symmetric=symmetric)
        exact = exact_field(p, design)
        for i in range(p.shape[0]):
            s = np.sqrt(np.sum((p - p[i]) ** 2, axis=1))
            s[i] = np.inf
            size = float(np.sum(np.abs(design.force(s - design.distance))))
            for k in range(dim):
                assert abs(Fraction(got[i, k]) - exact[i][k]) <= Fraction(1e-13) * Fraction(size)


@pytest.mark.slow
def test_symmetric_kernel_across_blocks_and_chunks(designs: dict[str, Design]) -> None:
    """N = 1100 (3 column blocks, 69 row groups over 8 chunks), coincident robots at the seams."""
    rows, cols = loops.ROWS, loops.COLS
    p = np.random.default_rng(4).uniform(0, 300, (1100, 2))
    for a, b in ((rows - 1, rows), (cols - 1, cols), (cols, 2 * cols + 3), (0, 1099)):
        p[b] = p[a]  # coincident pairs across a group seam, a block seam, far apart
    for name in ("paper", "trapezoids"):
        design = designs[name]
        table = kernel.force_table(design.force)
        assert table is not None
        got, smin = kernel.field(p, table, design.distance)
        rows_v, rows_min = kernel.field(p, table, design.distance, symmetric=False)
        ref, rmin = full_matrix_field(p, design)
        scale = float(np.abs(ref).max())
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(rows_v, ref, rtol=0, atol=1e-12 * scale)
        assert smin == rmin == rows_min == 0.0
        assert abs(float(got.sum(axis=0).max())) < 1e-9 * scale  # the centroid stays put


def test_thread_count_and_serial_build_do_not_change_the_result(
    designs: dict[str, Design], monkeypatch: pytest.MonkeyPatch
) -> None:
    design = designs["trapezoids"]
    table = kernel.force_table(design.force)
    assert table is not None
    p = np.random.default_rng(8).uniform(0, 400, (1200, 3))  # above PARALLEL_PAIRS
    assert p.shape[0] ** 2 >= kernel.PARALLEL_PAIRS
    one, m1 = kernel.field(p, table, design.distance, workers=1)
    row, m4 = kernel.field(p, table, design.distance, workers=1, symmetric=False)
    e1 = kernel.pair_energy(p, table, design.distance, workers=1)
    x1 = kernel.pair_extremes(p, workers=1)
    for w in range(2, kernel.max_threads() + 1):
        other, m2 = kernel.field(p, table, design.distance, workers=w)
        assert np.array_equal(one, other) and m1 == m2
        other, m2 = kernel.field(p, table, design.distance, workers=w, symmetric=False)
        assert np.array_equal(row, other) and m4 == m2
        assert kernel.pair_energy(p, table, design.distance, workers=w) == e1
        assert kernel.pair_extremes(p, workers=w) == x1
    monkeypatch.setattr(kernel, "ROW_PAIRS", 7 * p.shape[0])  # 7 rows per call
    monkeypatch.setattr(kernel, "PARALLEL_PAIRS", 1 << 62)  # the serial build
    serial, m3 = kernel.field(p, table, design.distance)
    assert np.array_equal(one, serial) and m1 == m3
    serial, m3 = kernel.field(p, table, design.distance, symmetric=False)
    assert np.array_equal(row, serial) and m4 == m3
    assert kernel.pair_energy(p, table, design.distance) == e1
    assert kernel.pair_extremes(p) == x1
    with pytest.raises(InputError, match="workers"):
        kernel.field(p, table, design.distance, workers=0)


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_energy_and_extremes_brute_force(designs: dict[str, Design], dim: int) -> None:
    for name in ("paper", "trapezoids", "gaussian"):
        design = designs[name]
        for p in configurations(dim, 1):
            iu, ju = np.triu_indices(p.shape[0], k=1)
            s = np.linalg.norm(p[ju] - p[iu], axis=1)
            ref = -math.fsum((design.force(s - design.distance) * s).tolist())
            assert vdot(p, design.force, design.distance) == pytest.approx(ref, rel=1e-12)
            assert diameter(p) == pytest.approx(float(s.max()), rel=1e-14)
            assert min_pair_distance(p) == pytest.approx(float(s.min()), rel=1e-12, abs=1e-300)
    wide = np.random.default_rng(1).normal(size=(30, 5))  # five columns: the numpy fallback
    iu, ju = np.triu_indices(30, k=1)
    s = np.linalg.norm(wide[ju] - wide[iu], axis=1)
    assert kernel.pair_extremes(wide) == pytest.approx((s.min(), s.max()), rel=1e-14)


def test_small_and_non_finite_inputs(designs: dict[str, Design]) -> None:
    design = designs["paper"]
    v, smin = pair_field(np.array([[1.0, 2.0]]), design.force, 10.0)
    assert v.tolist() == [[0.0, 0.0]] and smin == math.inf
    assert kernel.pair_energy(np.zeros((1, 2)), design.force, 10.0) == 0.0
    bad = np.array([[0.0, 0.0], [np.nan, 1.0], [3.0, 4.0]])
    v, _ = pair_field(bad, design.force, 10.0)  # the numpy path: NaN, as before
    assert np.isnan(v).any()
    assert math.isnan(vdot(bad, design.force, 10.0)) and math.isnan(diameter(bad))


def test_no_pair_sized_allocation(designs: dict[str, Design]) -> None:
    """N = 3000: an N x N float64 array would be 72 MB; Python-side peak stays tiny."""
    design = designs["paper"]
    p = np.random.default_rng(2).uniform(0, 1500, (3000, 2))
    for part in (p[:100], p[:1000]):  # compile / load both builds outside the measurement
        pair_field(part, design.force, 10.0)
        vdot(part, design.force, 10.0)
        diameter(part)
    tracemalloc.start()
    pair_field(p, design.force, 10.0)
    vdot(p, design.force, 10.0)
    diameter(p)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 2_000_000 < 3000**2 * 8


@pytest.mark.slow
def test_no_pair_sized_allocation_inside_the_kernels() -> None:
    """The compiled buffers are not traced by tracemalloc: the process's peak RSS is."""
    code = (
        "import resource, numpy as np\n"
        "from fuzzynsb.fuzzy.design import load_design\n"
        "from fuzzynsb.swarm.dynamics import pair_field\n"
        "from fuzzynsb.theory.paper import diameter, vdot\n"
        f"d = load_design({str(EXAMPLES / 'paper.yaml')!r})\n"
        "p = np.random.default_rng(2).uniform(0, 3000, (6000, 2))\n"
        "pair_field(p[:1000], d.force, 10.0); vdot(p[:1000], d.force, 10.0); diameter(p[:1000])\n"
        "before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        "pair_field(p, d.force, 10.0); vdot(p, d.force, 10.0); diameter(p)\n"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    grown_kib = int(out.stdout.split()[-1])
    assert grown_kib * 1024 < 6000**2 * 8 / 20  # far below one N x N array (288 MB)


def test_importing_compiles_nothing() -> None:
    code = "import sys, fuzzynsb, fuzzynsb.swarm\nprint('numba' in sys.modules)\n"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "False"


def test_parallel_and_serial_builds_are_distinct_cache_entries() -> None:
    """numba's disk cache keys a function by its name, not ``parallel=``: the names differ."""
    builds = kernel.compiled()
    for name in ("pairs", "field", "energy", "extremes"):
        par, ser = builds[name], builds[name + "-serial"]
        assert par.targetoptions["parallel"] is True  # type: ignore[attr-defined]
        assert not ser.targetoptions.get("parallel")  # type: ignore[attr-defined]
        assert par.py_func.__qualname__ != ser.py_func.__qualname__  # type: ignore[attr-defined]
        assert par.py_func.__code__ is ser.py_func.__code__  # type: ignore[attr-defined]
