"""Shared test configuration: hypothesis profiles.

``ci`` (default): derandomised and bounded, so CI is reproducible and fast.
``thorough``: many more examples, for long local runs (``HYPOTHESIS_PROFILE=thorough``).
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import pytest
from hypothesis import HealthCheck, settings

from fuzzynsb.fuzzy.design import Design, load_design
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.spec import RuleSpec

matplotlib.use("Agg")

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=25,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("thorough", max_examples=1000, deadline=None)
settings.register_profile("dev", max_examples=10, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

#: Docstring examples that build certificates (seconds each): ``slow`` like the tests that do.
SLOW_DOCTESTS = (
    "fuzzynsb.fuzzy.envelope",
    "fuzzynsb.optimize.search",
    "fuzzynsb.bounds.eventual_search",
)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark the slow doctests (``python -m pytest -m "not slow"`` is the quick subset)."""
    for item in items:
        if isinstance(item, pytest.DoctestItem) and item.name.startswith(SLOW_DOCTESTS):
            item.add_marker(pytest.mark.slow)


@pytest.fixture
def gaussian_center_average() -> RuleSpec:
    """A gaussian design with centre-average defuzzification (no exact description of F)."""
    terms_in = {"N": ["gaussmf", -10, 4], "Z": ["gaussmf", 0, 3], "P": ["gaussmf", 40, 12]}
    terms_out = {"N": ["gaussmf", -1, 0.2], "Z": ["gaussmf", 0, 0.2], "P": ["gaussmf", 1, 0.2]}
    return parse_rules(
        {
            "distance": 10,
            "input": {"universe": [-10, 40], "terms": terms_in},
            "output": {"universe": [-1, 1], "terms": terms_out},
            "rules": [["N", "N"], ["Z", "Z"], ["P", "P"]],
        }
    )


@pytest.fixture(scope="session")
def paper() -> Design:
    """The bundled design ``examples/paper.yaml`` (the reference design of Table 1)."""
    return load_design(Path(__file__).resolve().parent.parent / "examples" / "paper.yaml")
