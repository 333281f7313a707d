"""The tasks of one point, against independent computations."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fuzzynsb.fuzzy.design import load_design
from fuzzynsb.sweep.points import expand
from fuzzynsb.sweep.spec import load_sweep
from fuzzynsb.sweep.tasks import run_point
from tests.reference import euler, radius
from tests.sweep.conftest import EXAMPLES, POSITIONS, write


def test_simulate_matches_reference_euler(tmp_path: Path, scenario: Path) -> None:
    f = write(
        tmp_path / "s.yaml",
        f"task: simulate\nscenario: {scenario}\ngrid:\n  time.dt: [0.05, 0.1]\n",
    )
    design = load_design(EXAMPLES / "paper.yaml")
    for job, dt in zip(expand(load_sweep(f)), (0.05, 0.1), strict=True):
        row = run_point(job)
        assert row["status"] == "ok", row["error"]
        p, _ = euler(design, np.array(POSITIONS), dt=dt, steps=300, tol=0.0)
        assert row["result"]["final_max_radius"] == pytest.approx(radius(p), rel=1e-9)
        assert row["result"]["steps"] == 300


@pytest.mark.slow
def test_distance_is_the_scaled_design(tmp_path: Path) -> None:
    # strong.yaml scaled by 3 by hand: every input and output number times 3
    hand = write(
        tmp_path / "strong30.yaml",
        "distance: 30\npartition:\n  u: [-30, -18, -9, 0, 30, 75, 150]\n"
        "  a: [-3, -1.8, -0.9, 0, 1.2, 3, 6]\n",
    )
    scaled = write(
        tmp_path / "a.yaml",
        f"task: certify\nrules: {EXAMPLES / 'strong.yaml'}\ngrid: {{robots: [4], distance: [30]}}\n",
    )
    direct = write(tmp_path / "b.yaml", f"task: certify\nrules: {hand}\ngrid: {{robots: [4]}}\n")
    a = run_point(expand(load_sweep(scaled))[0])["result"]
    b = run_point(expand(load_sweep(direct))[0])["result"]
    assert a == b
    assert a["R_star_status"] == "proved"


@pytest.mark.slow
def test_certified_radius_dominates_a_simulation(tmp_path: Path) -> None:
    f = write(
        tmp_path / "s.yaml",
        f"task: certify\nrules: {EXAMPLES / 'paper.yaml'}\ngrid: {{robots: [4]}}\n",
    )
    row = run_point(expand(load_sweep(f))[0])
    p, converged = euler(
        load_design(EXAMPLES / "paper.yaml"), np.array(POSITIONS), dt=0.05, steps=20000, tol=1e-4
    )
    assert converged
    assert radius(p) <= row["result"]["R_star"]
    assert row["result"]["eventual"] <= row["result"]["R_star"]


@pytest.mark.slow
def test_design_edit_changes_the_force(tmp_path: Path) -> None:
    # a[4] is the output centre at u = 10: 0.4 in strong.yaml, 0.2 in the edited point
    f = write(
        tmp_path / "s.yaml",
        f"task: certify\nrules: {EXAMPLES / 'strong.yaml'}\n"
        "grid:\n  robots: [4]\n  partition.a[4]: [0.4, 0.2]\n",
    )
    same, weaker = (run_point(j)["result"] for j in expand(load_sweep(f)))
    base = write(
        tmp_path / "b.yaml",
        f"task: certify\nrules: {EXAMPLES / 'strong.yaml'}\ngrid: {{robots: [4]}}\n",
    )
    assert same == run_point(expand(load_sweep(base))[0])["result"]
    # weaker attraction: a larger certified radius
    assert weaker["R_star"] > same["R_star"]


def test_failing_point_is_a_row(tmp_path: Path, scenario: Path) -> None:
    # three dimensions do not fit the scenario's 2-D positions: that point fails, alone
    f = write(tmp_path / "s.yaml", f"task: simulate\nscenario: {scenario}\ngrid: {{dim: [2, 3]}}\n")
    ok, bad = (run_point(j) for j in expand(load_sweep(f)))
    assert ok["status"] == "ok"
    assert bad["status"] == "failed" and bad["result"] is None
    assert bad["error"].startswith("ScenarioError: ")
    assert "robots.init.positions" in bad["error"]


def test_rules_axis_replaces_the_scenarios_design(tmp_path: Path, scenario: Path) -> None:
    f = write(
        tmp_path / "s.yaml",
        f"task: simulate\nscenario: {scenario}\ngrid:\n"
        f"  rules: [{EXAMPLES / 'paper.yaml'}, {EXAMPLES / 'strong.yaml'}]\n",
    )
    rows = [run_point(j)["result"] for j in expand(load_sweep(f))]
    for row, name in zip(rows, ("paper.yaml", "strong.yaml"), strict=True):
        p, _ = euler(load_design(EXAMPLES / name), np.array(POSITIONS), dt=0.05, steps=300, tol=0.0)
        assert row["final_max_radius"] == pytest.approx(radius(p), rel=1e-9)
    assert rows[0]["final_max_radius"] != pytest.approx(rows[1]["final_max_radius"])


@pytest.mark.slow
def test_verify_point_agrees_with_certify(tmp_path: Path) -> None:
    rules = EXAMPLES / "paper.yaml"
    counts = "counts: {evaluations: 20, runs: 1, steps: 500, continued: 1}\n"
    ver = write(
        tmp_path / "v.yaml", f"task: verify\nrules: {rules}\n{counts}grid: {{robots: [3]}}\n"
    )
    cer = write(tmp_path / "c.yaml", f"task: certify\nrules: {rules}\ngrid: {{robots: [3]}}\n")
    v = run_point(expand(load_sweep(ver))[0])
    c = run_point(expand(load_sweep(cer))[0])["result"]
    assert v["status"] == "ok", v["error"]
    r = v["result"]
    assert (r["R_star"], r["eventual"], r["sigma_paper"]) == (
        c["R_star"],
        c["eventual"],
        c["sigma_paper"],
    )
    assert r["status"] == "proved" and r["consistent"] is True
    assert r["observed_max_radius"] <= r["bound"]
    assert {r[f"verdict_{k}"] for k in ("sum_sq", "max_radius", "diameter")} <= {
        "falsified",
        "not-falsified",
    }
