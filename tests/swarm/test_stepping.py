"""Adaptive sub-steps: every velocity evaluation counts against the pair-interaction limit."""

from __future__ import annotations

import numpy as np
import pytest

from fuzzynsb.errors import LimitError
from fuzzynsb.swarm.stepping import substep_euler


def _run(n: int, budget: int, calls: list[int]) -> None:
    def velocity(p: np.ndarray, k: int, grid: bool) -> np.ndarray:
        calls.append(k)
        return -p  # fast: a step of dt = 1 moves each robot its distance to 0, split in ten

    substep_euler(
        np.linspace(1.0, 10.0, n).reshape(n, 1) * 100,
        velocity,
        dt=1.0,
        max_steps=3,
        threshold=0.0,
        max_travel=0.1,
        max_substeps=100_000,
        max_pair_steps=budget,
    )


@pytest.mark.parametrize(("n", "evaluations"), [(2, 40), (5, 7), (30, 1)])
def test_the_run_stops_when_its_evaluations_pass_the_limit(n: int, evaluations: int) -> None:
    pairs = n * (n - 1)
    calls: list[int] = []
    with pytest.raises(LimitError, match="over the limit") as err:
        _run(n, evaluations * pairs, calls)
    # the evaluation that would pass the budget is refused before it runs
    assert len(calls) == evaluations
    assert f"{(evaluations + 1) * pairs:.3g} pair interactions" in str(err.value)


def test_within_the_limit_nothing_changes() -> None:
    unlimited: list[int] = []
    _run(4, 10**12, unlimited)
    limited: list[int] = []
    _run(4, len(unlimited) * 12, limited)  # exactly the evaluations the run needs
    assert limited == unlimited and len(unlimited) > 3  # sub-steps were taken
