"""The flat notebook API of ``fuzzynsb``: the names, and short ``repr``s and HTML views."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import fuzzynsb

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def test_every_public_name_loads() -> None:
    for name in fuzzynsb.__all__:
        assert getattr(fuzzynsb, name) is not None, name
    assert set(dir(fuzzynsb)) >= set(fuzzynsb.__all__)


def test_import_loads_nothing_heavy() -> None:
    code = "import sys, fuzzynsb; print(sorted(m for m in ('numpy', 'scipy') if m in sys.modules))"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "[]"


@pytest.mark.slow
def test_design_simulate_verify_in_memory() -> None:
    """A scenario built in memory, simulated and verified, each with a one-line ``repr`` that
    names its numbers and an HTML table for notebooks."""
    design = fuzzynsb.load_design(EXAMPLES / "paper.yaml")
    scenario = fuzzynsb.make_scenario(
        design, robots=6, seed=0, box=((0.0, 0.0), (40.0, 40.0)), dt=0.05, steps=100
    )
    run = fuzzynsb.simulate(scenario)
    report = fuzzynsb.verify_design(design, 4, counts=fuzzynsb.Counts(20, 2, 2000, 1))
    assert report.eventual.bound is not None and report.bound is not None
    for obj, words in (
        (design, ["Design(", "d=10", "7 sets", "exact"]),
        (run, ["robots: 6 in 2-D", f"{run.steps} steps"]),
        (report, ["N, n: 4, 2", f"{float(report.eventual.bound):.6g}", f"{report.bound:.6g}"]),
    ):
        text = repr(obj)
        assert "\n" not in text and len(text) < 300, text
        assert all(w in text for w in words), text
        page = obj._repr_html_()
        assert page.startswith("<table>") and page.endswith("</table>")
