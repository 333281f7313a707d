"""``docs/getting-started.rst`` runs top to bottom as a script, from the repository root, with
nothing the documentation build defines (no global set-up): what a notebook user pastes."""

from __future__ import annotations

import doctest
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_getting_started_runs_as_a_script(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    failed, attempted = doctest.testfile(
        str(ROOT / "docs" / "getting-started.rst"),
        module_relative=False,
        globs={},
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE,
        report=True,
    )
    assert attempted > 10 and failed == 0
