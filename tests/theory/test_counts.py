"""Tests of fuzzynsb.theory.counts: the count budgets and their defaults by swarm size."""

from __future__ import annotations

import pytest

from fuzzynsb.errors import InputError
from fuzzynsb.theory.counts import DEFAULT_COUNTS, Counts, counts_for, default_counts


def pair_work(c: Counts, robots: int, fixed: int = 7) -> float:
    """Pair interactions of a search with these counts, at most: every evaluation and step
    visits all N(N-1)/2 pairs; at most ``fixed`` adversarial starts take ``continued`` pieces,
    the other runs one."""
    pieces = fixed * c.continued + max(c.runs - fixed, 0)
    return (c.evaluations + pieces * c.steps) * robots * (robots - 1) / 2


@pytest.mark.parametrize("robots", [2, 3, 10, 50, 100])
def test_small_swarms_get_the_default_counts(robots: int) -> None:
    assert default_counts(robots) == DEFAULT_COUNTS == Counts()


@pytest.mark.parametrize("robots", [101, 150, 300, 1000, 1414, 1415, 3000, 10_000, 100_000])
def test_large_swarms_get_no_more_work_than_n_100(robots: int) -> None:
    """Above N = 100 the default work stays within that of N = 100 (up to the floors of one
    step and six evaluations, which only the largest swarms reach)."""
    c = default_counts(robots)
    floor = (6 + 7 * 1) * robots * (robots - 1) / 2  # one step of each start, six evaluations
    assert pair_work(c, robots) <= max(pair_work(DEFAULT_COUNTS, 100) * 1.02, floor)
    assert c.steps >= 1 and c.evaluations >= 6


def test_default_counts_shrink_with_n() -> None:
    sizes = [100, 101, 200, 500, 1000, 2000, 10_000, 100_000]
    steps = [default_counts(n).steps for n in sizes]
    assert steps == sorted(steps, reverse=True) and steps[0] == DEFAULT_COUNTS.steps


def test_counts_for() -> None:
    given = Counts(20, 2, 2000, 1)
    assert counts_for(10_000, given) is given
    assert counts_for(30) == DEFAULT_COUNTS
    assert counts_for(30, {"runs": 3}) == Counts(runs=3)
    with pytest.raises(InputError, match="'budget'"):
        counts_for(30, {"budget": 3})
    with pytest.raises(InputError, match="steps"):
        counts_for(30, {"steps": 0})


@pytest.mark.parametrize("field", ["evaluations", "runs", "steps", "continued"])
@pytest.mark.parametrize("value", [0, -1, 10**12, 2.5, True, "3"])
def test_counts_are_validated(field: str, value: object) -> None:
    with pytest.raises(InputError, match=field):
        Counts(**{field: value})  # type: ignore[arg-type]
