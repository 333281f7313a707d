"""Grid expansion and content hashes."""

from __future__ import annotations

import itertools
from pathlib import Path

from fuzzynsb.sweep.points import expand
from fuzzynsb.sweep.spec import load_sweep
from tests.sweep.conftest import EXAMPLES, write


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
