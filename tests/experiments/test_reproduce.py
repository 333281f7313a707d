"""Tests of ``fuzzynsb reproduce`` (quick run) and :mod:`fuzzynsb.experiments`.

The quick run is executed once per module, in-process, through the CLI. Its outputs are checked
against independent computations: the paper's sigma from the literal constants, the farthest
radius of one row re-simulated by a separately written Euler loop of eq. (8), the printed table
parsed from the paper's extracted text, the scaled force law against ``np.interp``.
"""

from __future__ import annotations

import csv
import doctest
import importlib
import itertools
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from PIL import Image

import fuzzynsb.experiments as rp
from fuzzynsb.cli import main
from fuzzynsb.errors import ScenarioError
from fuzzynsb.experiments.reproduce import reproduce
from fuzzynsb.fuzzy.design import load_design

#: Every test here builds or reads certificates of real searches (module fixtures): not in the
#: quick subset (``-m "not slow"``).
pytestmark = pytest.mark.slow

ROOT = Path(__file__).resolve().parents[2]
PAPER_TXT = Path("/work/shared/reference/paper-micromachines-2017-8-357.txt")
U = np.array([-10, -6, -3, 0, 10, 25, 50], dtype=float)
A = np.array([-1, -0.6, -0.3, 0, 0.2, 0.5, 1], dtype=float)

EXPECTED_COLUMNS = [
    "N", "sigma_s", "alpha", "beta", "sigma_paper",
    "R_nearest_median", "R_nearest_min", "R_nearest_max",
    "max_radius_median", "max_radius_min", "max_radius_max",
    "R_star", "R_star_status", "sum_sq_median", "diameter_median",
    "verdict_sum_sq", "holds_sum_sq", "verdict_max_radius", "holds_max_radius",
    "verdict_diameter", "holds_diameter", "seeds", "converged",
    "paper_alpha", "paper_beta", "paper_sigma", "paper_sigma_from_formula", "paper_R",
]  # fmt: skip


@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    out = tmp_path_factory.mktemp("reproduce")
    import contextlib
    import io

    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["reproduce", "--quick", "--out", str(out), "--json"])
    return {"out": out, "code": code, "stdout": stdout.getvalue(), "stderr": stderr.getvalue()}


def _csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.slow
def test_quick_writes_every_file(quick: dict[str, Any]) -> None:
    assert quick["code"] == 0, quick["stderr"]
    # not a terminal: no progress bar drawn
    assert quick["stderr"] == ""
    summary = json.loads(quick["stdout"])
    assert summary["status"] == "ok" and summary["quick"] is True
    names = {
        "table1.csv", "table1.md", "table1.json", "fig5.png", "fig6.png", "fig7.png",
        "figures.json",
    }  # fmt: skip
    out: Path = quick["out"]
    assert {p.name for p in out.iterdir()} == names  # nothing else (no temp files left)
    assert {Path(f).name for f in summary["files"]} == names
    for fig in ("fig5.png", "fig6.png", "fig7.png"):
        with Image.open(out / fig) as im:
            assert im.format == "PNG" and im.size[0] > 300 and im.size[1] > 300


@pytest.mark.slow
def test_table_columns_and_rows(quick: dict[str, Any]) -> None:
    out: Path = quick["out"]
    with open(out / "table1.csv", newline="", encoding="utf-8") as fh:
        header = next(csv.reader(fh))
    assert header == EXPECTED_COLUMNS
    rows = _csv(out / "table1.csv")
    assert [(int(r["N"]), float(r["sigma_s"])) for r in rows] == [
        (n, float(d)) for n, d in itertools.product((10, 20, 30), (10, 30))
    ]
    data = json.loads((out / "table1.json").read_text(encoding="utf-8"))
    assert len(data["rows"]) == 6
    md = (out / "table1.md").read_text(encoding="utf-8").strip().splitlines()
    assert len(md) == 2 + 6 and md[1].startswith("|") and "---" in md[1]
    for line, r in zip(md[2:], rows, strict=True):
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[0] == r["N"] and float(cells[1]) == float(r["sigma_s"])
    for r, j in zip(rows, data["rows"], strict=True):
        assert int(r["seeds"]) == 2 == len(j["runs"])
        radii = [run["max_radius"] for run in j["runs"]]
        assert float(r["max_radius_max"]) == pytest.approx(max(radii), rel=1e-5)
        assert float(r["max_radius_median"]) == pytest.approx(float(np.median(radii)), rel=1e-5)
        nearest = [run["nearest_radius"] for run in j["runs"]]
        assert float(r["R_nearest_min"]) == pytest.approx(min(nearest), rel=1e-5, abs=1e-9)
        for name in ("sum_sq", "max_radius", "diameter"):
            assert r[f"verdict_{name}"] in {"holds", "fails", "mixed"}
            assert int(r[f"holds_{name}"]) == sum(run["holds"][name] for run in j["runs"])


def test_certified_radius_dominates_observed(quick: dict[str, Any]) -> None:
    rows = _csv(quick["out"] / "table1.csv")
    for r in rows:
        assert r["R_star_status"] == "proved"
        assert int(r["converged"]) == int(r["seeds"])
        assert float(r["R_star"]) >= float(r["max_radius_max"])


def test_sigma_against_literal_constants(quick: dict[str, Any]) -> None:
    # scaled design: A_min = -c, G_amin = 0.02, c = sigma_s/10; the paper's
    # sigma = sqrt(beta sigma_s / (2 N alpha)) with beta = |A_min| sigma_s, alpha = 0.02
    for r in _csv(quick["out"] / "table1.csv"):
        n, d = int(r["N"]), float(r["sigma_s"])
        c = d / 10
        assert float(r["alpha"]) == pytest.approx(0.02)
        assert float(r["beta"]) == pytest.approx(c * d)
        assert float(r["sigma_paper"]) == pytest.approx(math.sqrt(c * d * d / (2 * n * 0.02)))


def _reference_final(positions: np.ndarray, c: float, dt: float, tol: float, steps: int) -> float:
    """Independent Euler loop of eq. (8) with F_c(u) = c * interp(u / c); farthest radius."""
    p = positions.copy()
    d = 10.0 * c
    for _ in range(steps + 1):
        diff = p[None, :, :] - p[:, None, :]  # p_j - p_i at [i, j]
        s = np.sqrt((diff**2).sum(axis=2))
        np.fill_diagonal(s, 1.0)
        f = c * np.interp((s - d) / c, U, A)
        np.fill_diagonal(f, 0.0)
        v = ((f / s)[:, :, None] * diff).sum(axis=1)
        if np.sqrt((v**2).sum(axis=1)).max() < tol * d:
            break
        p = p + dt * v
    e = p - p.mean(axis=0)
    return float(np.sqrt((e**2).sum(axis=1)).max())


def test_one_row_against_independent_simulation(quick: dict[str, Any]) -> None:
    data = json.loads((quick["out"] / "table1.json").read_text(encoding="utf-8"))
    opts = data["options"]
    row = data["rows"][0]
    assert (row["N"], row["sigma_s"]) == (10, 10.0)
    run = row["runs"][0]
    side = opts["box_factor"] * 10.0
    p0 = side * np.random.default_rng(run["seed"]).random((10, 2))
    ref = _reference_final(p0, 1.0, opts["dt"], opts["tol"], opts["table_steps"])
    assert run["max_radius"] == pytest.approx(ref, rel=1e-6)


def test_printed_table_matches_paper_text() -> None:
    if not PAPER_TXT.exists():
        pytest.skip("the paper's extracted text is not available")
    text = PAPER_TXT.read_text(encoding="utf-8")
    pat = re.compile(r"^(10|20|30)(10|30)(0\.02)(\d+\.\d\d)(\d+\.\d\d)(\d+\.\d\d)$", re.M)
    parsed = [tuple(float(x) for x in m.groups()) for m in pat.finditer(text)]
    assert len(parsed) == 6
    ours = [
        (p.robots, p.distance, p.alpha, p.beta, p.sigma, p.nearest_radius) for p in rp.PAPER_TABLE1
    ]
    assert parsed == ours
    # four printed rows follow the printed formula, the N = 30 rows do not
    ok = [abs(p.sigma_from_formula - p.sigma) < 0.011 for p in rp.PAPER_TABLE1]
    assert ok == [True, True, True, True, False, False]


def test_bundled_design_is_examples_paper_yaml() -> None:
    file_design = load_design(ROOT / "examples" / "paper.yaml")
    u = np.linspace(-30, 80, 2201)
    assert np.allclose(rp.paper_design().force(u), file_design.force(u), rtol=0, atol=1e-12)
    assert np.allclose(rp.paper_design().force(u), np.interp(u, U, A), rtol=0, atol=1e-12)


def test_field_is_examples_obstacles_yaml() -> None:
    data = yaml.safe_load((ROOT / "examples" / "obstacles.yaml").read_text(encoding="utf-8"))
    obs = tuple(
        (tuple(float(x) for x in o["at"]), float(o["safe_distance"])) for o in data["obstacles"]
    )
    assert obs == rp.FIELD_OBSTACLES
    assert (tuple(data["goal"]["at"]), data["goal"]["tolerance"]) == rp.FIELD_GOAL


def test_make_scenario_validation() -> None:
    des = rp.paper_design()
    with pytest.raises(ScenarioError, match="inside an obstacle"):
        rp.make_scenario(
            des, robots=5, seed=1, box=([0, 0], [10, 10]), dt=0.05, steps=1,
            obstacles=[([5.0, 5.0], 20.0)],
        )  # fmt: skip
    with pytest.raises(ScenarioError):
        rp.make_scenario(des, robots=5, seed=1, box=([0, 0], [10, 10]), dt=0.05, steps=1, k_vo=1.0)
    with pytest.raises(ScenarioError):
        rp.make_scenario(des, robots=0, seed=1, box=([0, 0], [10, 10]), dt=0.05, steps=1)


def test_plan_size_counts_simulations() -> None:
    opts = rp.default_options(quick=True)
    calls: list[int] = []
    small = rp.ReproduceOptions(
        quick=True, robots=(3,), distances=(10,), seeds=(1,), box_factor=3.0,
        table_steps=200, fig5_robots=3, fig5_steps=100, fig6_robots=(3,), fig6_steps=50,
        fig7_robots=3, fig7_steps=50, k_vo=(-1.0,), k_vg=(0.05, 0.1),
    )  # fmt: skip
    res = reproduce(options=small, progress=calls.append)
    assert sum(calls) == rp.plan_size(small) == 1 + 1 + 1 + 2
    assert rp.plan_size(opts) == 6 * 2 + 1 + 2 + 4
    assert len(res.table.rows) == 1 and len(res.fig7.runs) == 2


@pytest.mark.parametrize("name", ["data", "options", "scenarios", "figures"])
def test_module_doctests(name: str) -> None:
    module = importlib.import_module(f"fuzzynsb.experiments.{name}")
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


COMMITTED = ROOT / "docs" / "_static" / "reproduce"


def test_committed_outputs_are_a_full_default_run() -> None:
    # docs/_static/reproduce is what the reproduce page shows: one full run with the defaults
    table = json.loads((COMMITTED / "table1.json").read_text(encoding="utf-8"))
    assert table["options"] == rp.default_options().to_dict()
    assert table["status"] == "ok"
    for row in table["rows"]:
        assert row["R_star_status"] == "proved" and row["converged"] == row["seeds"] == 5
        assert row["R_star"] >= max(run["max_radius"] for run in row["runs"])
    assert (COMMITTED / "table1.md").read_text(encoding="utf-8") == rp.markdown_table(table)
    names = {p.name for p in COMMITTED.iterdir()}
    assert names == {"table1.csv", "table1.md", "table1.json", "fig5.png", "fig6.png",
                     "fig7.png", "figures.json"}  # fmt: skip


def test_reproduce_page_quotes_the_committed_figures() -> None:
    figures = json.loads((COMMITTED / "figures.json").read_text(encoding="utf-8"))
    runs = {(r["k_vo"], r["k_vg"]): r for r in figures["fig7"]}
    page = (ROOT / "docs" / "reproduce.rst").read_text(encoding="utf-8")
    page = " ".join(page.split())
    times = [runs[(-1.0, k)]["time_to_goal"] for k in (0.01, 0.02, 0.05)]
    assert "the times to goal are {:g}, {:g} and {:g}".format(*times) in page
    at_02 = [runs[(k, 0.02)]["time_to_goal"] for k in (-0.5, -1.0, -2.0)]
    assert "({:g}, {:g}, {:g} for".format(*at_02) in page
    spread = max(at_02) / min(at_02) - 1
    assert 0.10 < spread <= 0.15  # "at most 15 %"
    switches = [runs[(k, 0.01)]["obstacle_switches"] for k in (-0.5, -1.0, -2.0)]
    assert "({}, {}, {} at".format(*switches) in page
    for k_vg in (0.01, 0.02, 0.05):  # "grows with |k_vo| at every k_vg"
        s = [runs[(k, k_vg)]["obstacle_switches"] for k in (-0.5, -1.0, -2.0)]
        assert s == sorted(s)
    assert sum(r["reached_goal"] == 0.95 for r in runs.values()) == 2  # "in two runs"
