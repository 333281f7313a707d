"""Tests of fuzzynsb.theory.falsify: counterexamples re-verified independently, replayable scenarios."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from fuzzynsb.theory.counts import Counts
from fuzzynsb.theory.falsify import falsify_paper
from fuzzynsb.theory.lyapunov import search_vdot
from fuzzynsb.theory.results import SearchBudget, counterexample_scenario

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

#: Search budgets in counts, not seconds: the same result on a loaded machine.
SHORT = Counts(evaluations=100, runs=6, steps=1000, continued=1)
SMALL_SWARM = Counts(evaluations=100, runs=6, steps=5000, continued=1)
#: The Lyapunov search alone: 100 evaluations of V', seed 0.
BUDGET_100 = SearchBudget(Counts(evaluations=100), seed=0)


def _vdot_ref(p: np.ndarray, design) -> float:  # type: ignore[no-untyped-def]
    """Reference V' by the double sum over ordered pairs and np.interp for F."""
    total = 0.0
    for i in range(len(p)):
        for j in range(len(p)):
            if i != j:
                s = math.dist(p[i], p[j])
                total += float(np.interp(s - 10.0, design.peaks, design.centers)) * s
    return -0.5 * total


@pytest.fixture(scope="module")
def result30(paper):  # type: ignore[no-untyped-def]
    return falsify_paper(paper, 30, 2, budget=SearchBudget(SHORT, seed=1))


def test_vdot_counterexample_rechecked(paper) -> None:  # type: ignore[no-untyped-def]
    vs = search_vdot(paper, 30, 2, budget=BUDGET_100)
    assert vs.status == "falsified"
    cx = vs.counterexample
    assert cx is not None
    p = np.array(cx.positions)
    c = p.mean(axis=0)
    ss = float(sum(np.dot(x - c, x - c) for x in p))
    sigma2 = 100 / (2 * 30 * 0.02)  # |A_min| d^2 / (2 N alpha) by hand
    assert ss > sigma2
    assert _vdot_ref(p, paper) >= 0


@pytest.mark.slow
def test_simulation_counterexample_converged(result30) -> None:  # type: ignore[no-untyped-def]
    sigma = math.sqrt(100 / (2 * 30 * 0.02))
    assert result30.sigma == pytest.approx(sigma)
    v = result30.readings["max_radius"]
    assert v.status == "falsified"
    cx = v.counterexample
    assert cx.kind == "simulation" and cx.converged
    fin = np.array(cx.final_positions)
    c = fin.mean(axis=0)
    assert max(math.dist(x, c) for x in fin) > sigma
    # the final state really is (near) an equilibrium: reference velocity is tiny
    vel = np.zeros_like(fin)
    for i in range(len(fin)):
        for j in range(len(fin)):
            if i != j:
                s = math.dist(fin[i], fin[j])
                f = float(
                    np.interp(
                        s - 10.0, [-10, -6, -3, 0, 10, 25, 50], [-1, -0.6, -0.3, 0, 0.2, 0.5, 1]
                    )
                )
                vel[i] += f * (fin[j] - fin[i]) / s
    assert float(np.max(np.linalg.norm(vel, axis=1))) < 1e-4
    assert result30.status == "falsified"
    for name in ("sum_sq", "diameter"):
        assert result30.readings[name].status == "falsified"


def test_small_swarm_not_falsified(paper) -> None:  # type: ignore[no-untyped-def]
    # N = 2: sigma = 50/sqrt(2) = 35.4, equilibrium at distance d = 10: nothing to find
    res = falsify_paper(paper, 2, 2, budget=SearchBudget(SMALL_SWARM, seed=0))
    assert res.status == "not-falsified"
    assert all(v.counterexample is None for v in res.readings.values())
    assert res.observed["diameter"] == pytest.approx(10.0, abs=1e-3)


@pytest.mark.slow
def test_scenario_replays(result30, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from fuzzynsb.cli import main

    cx = result30.readings["sum_sq"].counterexample
    rules = tmp_path / "paper.yaml"
    rules.write_text((EXAMPLES / "paper.yaml").read_text())
    scen = counterexample_scenario(cx, rules="paper.yaml")
    path = tmp_path / "cx.yaml"
    path.write_text(yaml.safe_dump(scen))
    out = tmp_path / "run"
    assert main(["simulate", str(path), "--out", str(out)]) == 0
    import json

    metrics = json.loads((out / "metrics.json").read_text())
    if cx.kind == "simulation":
        assert metrics["sum_sq"] == pytest.approx(cx.value, rel=1e-3)
    assert metrics["robots"] == 30


@pytest.mark.slow
def test_count_budget_is_reproducible(paper, result30) -> None:  # type: ignore[no-untyped-def]
    """On counts the engine never reads the clock: a second run finds exactly the same."""
    again = falsify_paper(paper, 30, 2, budget=SearchBudget(SHORT, seed=1))
    assert again.counts == SHORT
    assert [(o.start, o.steps, o.converged) for o in again.observations] == [
        (o.start, o.steps, o.converged) for o in result30.observations
    ]
    assert again.observed == result30.observed
    assert all(o.steps <= SHORT.steps * SHORT.continued for o in again.observations)
    one, two = (search_vdot(paper, 30, 2, budget=BUDGET_100) for _ in range(2))
    assert (one.evaluations, one.best_vdot) == (two.evaluations, two.best_vdot)
    assert one.counterexample is not None and two.counterexample is not None
    assert one.counterexample.positions == two.counterexample.positions


def test_counts_are_validated() -> None:
    with pytest.raises(ValueError, match="steps"):
        Counts(steps=0)
