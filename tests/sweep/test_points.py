"""Grid expansion and content hashes."""

from __future__ import annotations

import itertools
from pathlib import Path

from fuzzynsb.sweep.points import PointJob, expand, probes
from fuzzynsb.sweep.spec import load_sweep
from tests.sweep.conftest import EXAMPLES, aggregation, write


def _sweep(tmp_path: Path, grid: str, rules: Path | None = None, extra: str = "") -> Path:
    rules = rules or EXAMPLES / "strong.yaml"
    return write(tmp_path / "s.yaml", f"task: certify\nrules: {rules}\n{extra}grid:\n{grid}")


def test_cartesian_product_first_key_slowest(tmp_path: Path) -> None:
    jobs = expand(
        load_sweep(_sweep(tmp_path, "  robots: [3, 4]\n  dim: [1, 2, 3]\n", extra="repeat: 2\n"))
    )
    want = list(itertools.product([3, 4], [1, 2, 3], [0, 1]))
    assert [(j.robots, j.dim, j.seed) for j in jobs] == want
    assert [j.index for j in jobs] == list(range(12))
    assert len({j.key for j in jobs}) == 12


def test_hash_follows_design_text_and_values(tmp_path: Path) -> None:
    rules = write(tmp_path / "r.yaml", (EXAMPLES / "strong.yaml").read_text())
    first = [j.key for j in expand(load_sweep(_sweep(tmp_path, "  robots: [3, 4]\n", rules)))]
    again = [j.key for j in expand(load_sweep(_sweep(tmp_path, "  robots: [3, 4]\n", rules)))]
    assert first == again
    # another value keeps the other point's hash
    other = [j.key for j in expand(load_sweep(_sweep(tmp_path, "  robots: [3, 5]\n", rules)))]
    assert other[0] == first[0] and other[1] != first[1]
    # a comment changes the design text: every point is new
    rules.write_text(rules.read_text() + "# edited\n")
    edited = [j.key for j in expand(load_sweep(_sweep(tmp_path, "  robots: [3, 4]\n", rules)))]
    assert set(edited).isdisjoint(first)


def test_values_as_written_are_hashed(tmp_path: Path) -> None:
    a = expand(load_sweep(_sweep(tmp_path, "  partition.a[4]: [0.4]\n")))[0]
    b = expand(load_sweep(_sweep(tmp_path, "  partition.a[4]: [2/5]\n")))[0]
    assert a.design_edits == (("partition.a[4]", "0.4"),)
    assert b.design_edits == (("partition.a[4]", '"2/5"'),)
    assert a.key != b.key


def _values(jobs: list[PointJob]) -> set[tuple[tuple[str, object], ...]]:
    return {j.values for j in jobs}


def test_probes_see_every_value_once(tmp_path: Path) -> None:
    spec = load_sweep(
        _sweep(tmp_path, "  robots: [3, 4, 5]\n  distance: [10, 20]\n", extra="repeat: 50\n")
    )
    probed = _values(probes(spec))
    first = (("robots", 3), ("distance", 10.0), ("seed", 0))
    # the first point and each value of one axis with the others at their first values; the
    # 50 seeds of repeat are not varied
    want = {first}
    want |= {(("robots", n), ("distance", 10.0), ("seed", 0)) for n in (3, 4, 5)}
    want |= {(("robots", 3), ("distance", d), ("seed", 0)) for d in (10.0, 20.0)}
    assert probed == want
    every = _values(expand(spec))
    assert probed <= every and len(every) == 300


def test_probes_cover_every_size_combination_of_simulate(tmp_path: Path) -> None:
    scenario = aggregation(tmp_path / "sc.yaml", "{box: [[0, 0], [30, 30]]}", 50)
    f = write(
        tmp_path / "s.yaml",
        f"task: simulate\nscenario: {scenario}\ngrid:\n  robots: [3, 4]\n"
        "  gains.k_vg: [0.0, 0.1, 0.2]\n  time.steps: [10, 20]\n",
    )
    probed = {tuple(v for _, v in j.values) for j in probes(load_sweep(f))}
    sizes = set(itertools.product([3, 4], [0.0], [10, 20]))  # robots x time.steps, all
    gains = {(3, g, 10) for g in (0.0, 0.1, 0.2)}  # the other axis, once each
    assert probed == sizes | gains
