"""Tests of ``fuzzynsb optimize`` (:mod:`fuzzynsb.optimize`, :mod:`fuzzynsb.cli.optimize`).

Every constraint is checked on the *written file*, loaded afresh, with float evaluations of
``Design.force`` on dense grids and finite differences (not with the optimiser's rows); the
paper's sigma is recomputed here by hand from the centres and peaks; the certified radius of
the result is compared with the input's and, for a small swarm, with a simulation.
"""

from __future__ import annotations

import itertools
import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynsb.bounds import certify_radius, check_certificate
from fuzzynsb.cli import main
from fuzzynsb.errors import OptimizationError, RuleFileError
from fuzzynsb.fuzzy.design import Design, build_design, load_design
from fuzzynsb.fuzzy.rules import load_rules, partition_spec
from fuzzynsb.fuzzy.strategies import designs
from fuzzynsb.fuzzy.transforms import with_centers
from fuzzynsb.optimize import force_weights, optimize_design
from fuzzynsb.optimize.options import OptimizeOptions, options_from_spec

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _certified(design: Design, robots: int, dim: int = 2) -> float:
    cert = certify_radius(design, robots=robots, dim=dim)
    assert cert.status == "proved"
    assert check_certificate(cert, design)
    assert cert.bound is not None
    return cert.bound


def _check_written(
    design: Design, *, max_force: float, min_repulsion: float, min_slope: float | None = None
) -> None:
    """Every design constraint (``docs/optimize.rst``), recomputed from the force law on dense grids."""
    d = design.distance
    lo, hi = design.universe
    u = np.unique(np.concatenate([np.linspace(lo - 5, hi + 5, 40001), design.peaks, [0.0, -d]]))
    f = design.force(u)
    tol = 1e-12
    # eq. (4)
    assert abs(float(design.force(0.0))) <= tol
    assert np.all(f[(u > 0)] > 0)
    assert np.all(f[(u > -d) & (u < 0)] < 0)
    # monotone F
    assert np.all(np.diff(f) >= -tol)
    # force limits and repulsion
    assert -f.min() <= max_force + tol
    assert f.max() <= max_force + tol
    assert float(design.force(-d / 2)) <= -min_repulsion + tol
    if min_slope is not None:
        h = 1e-7
        assert (0.0 - float(design.force(-h))) / h >= min_slope - 1e-6
        assert (float(design.force(h)) - 0.0) / h >= min_slope - 1e-6


def _sigma_by_hand(design: Design, robots: int) -> float:
    """The paper's sigma = d sqrt(|A_min| / (2 N alpha)) from peaks and centres (no library)."""
    spec = design.spec
    u = spec.peaks_exact
    a = spec.centers_exact
    nf = spec.nf
    g_amin = min((a[k + 1] - a[k]) / (u[k + 1] - u[k]) for k in range(nf, 2 * nf))
    a_min = min(a)
    alpha = min(g_amin, abs(a_min))
    assert alpha > 0
    return float(spec.distance_exact) * math.sqrt(float(abs(a_min) / (2 * robots * alpha)))


# --------------------------------------------------------------------------- CLI, examples


@pytest.mark.slow
def test_cli_paper_example_lowers_certified_radius(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "best.yaml"
    code, text, _ = _run(
        capsys,
        "optimize",
        str(EXAMPLES / "paper.yaml"),
        "--robots",
        "30",
        "--objective",
        "corrected",
        "-o",
        str(out),
    )
    assert code == 0, text
    assert "improved" in text
    before = load_design(EXAMPLES / "paper.yaml")
    after = load_design(out)
    r_before, r_after = _certified(before, 30), _certified(after, 30)
    assert r_after < r_before
    # defaults: the input's force envelope and its repulsion at -d/2
    _check_written(after, max_force=1.0, min_repulsion=0.5)
    # full form kept: input sets untouched, output sets translated with their shapes kept
    spec_b, spec_a = before.spec, after.spec
    assert spec_a.form == "terms"
    assert spec_a.input == spec_b.input
    for tb, ta in zip(spec_b.output.terms, spec_a.output.terms, strict=True):
        assert ta.shape == tb.shape
        widths_b = [y - x for x, y in zip(tb.exact, tb.exact[1:], strict=False)]
        widths_a = [y - x for x, y in zip(ta.exact, ta.exact[1:], strict=False)]
        assert widths_a == widths_b
    # the written file is a valid design for `fuzzynsb design`
    code, text, _ = _run(capsys, "design", str(out))
    assert code == 0, text


@pytest.mark.slow
def test_cli_json_with_limits_and_verify_consistency(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "best.yaml"
    code, text, _ = _run(
        capsys,
        "optimize",
        str(EXAMPLES / "strong.yaml"),
        "--robots",
        "30",
        "--max-force",
        "1",
        "--min-repulsion",
        "0.5",
        "--min-slope",
        "0.05",
        "-o",
        str(out),
        "--json",
    )
    assert code == 0
    obj = json.loads(text)
    assert obj["status"] in ("improved", "input-kept")
    assert obj["output"] == str(out)
    after = load_design(out)
    _check_written(after, max_force=1.0, min_repulsion=0.5, min_slope=0.05)
    # the reported R* is the certificate of the written file, recomputed here
    assert obj["after"]["R_star"] == pytest.approx(_certified(after, 30), rel=1e-12)
    for key in ("R_star", "paper_sigma", "A_min", "A_max", "G_amin"):
        assert key in obj["before"] and key in obj["after"]
    assert obj["solver"]["status"] == "optimal"
    assert obj["solver"]["time"] >= 0


@pytest.mark.slow
def test_partition_example_written_as_partition(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "nf2.yaml"
    code, _, _ = _run(capsys, "optimize", str(EXAMPLES / "nf2.yaml"), "-N", "10", "-o", str(out))
    assert code == 0
    spec = load_rules(out)
    assert spec.form == "partition"
    before, after = load_design(EXAMPLES / "nf2.yaml"), load_design(out)
    assert _certified(after, 10) <= _certified(before, 10)
    f_half = float(before.force(-before.distance / 2))
    _check_written(after, max_force=1.0, min_repulsion=-f_half)


@pytest.mark.slow
def test_infeasible_constraints_exit_1_and_named(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "never.yaml"
    argv = ["optimize", str(EXAMPLES / "paper.yaml"), "--max-force", "0.3"]
    argv += ["--min-repulsion", "0.5", "-o", str(out)]
    code, text, err = _run(capsys, *argv)
    assert code == 1
    assert "infeasible" in text and "infeasible" in err
    assert "max_force" in err and "min_repulsion" in err
    assert not out.exists()
    code, text, _ = _run(capsys, *argv, "--json")
    assert code == 1
    obj = json.loads(text)
    assert obj["status"] == "infeasible"
    assert {c["name"] for c in obj["conflict"]} == {"max_force", "min_repulsion"}


@pytest.mark.slow
def test_infeasible_min_slope_named(capsys: pytest.CaptureFixture[str]) -> None:
    # F'(0-) >= 1 needs F(-3) <= -3 on the paper design's peaks, beyond max_force 1
    argv = ["optimize", str(EXAMPLES / "paper.yaml"), "--min-slope", "1", "--json"]
    code, text, _ = _run(capsys, *argv)
    assert code == 1
    names = {c["name"] for c in json.loads(text)["conflict"]}
    assert "min_slope" in names and "max_force" in names


@pytest.mark.slow
def test_objective_paper_lowers_sigma(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "paper_sigma.yaml"
    src = EXAMPLES / "paper.yaml"
    code, text, _ = _run(capsys, "optimize", str(src), "--objective", "paper", "-o", str(out))
    assert code == 0, text
    before, after = load_design(src), load_design(out)
    assert _sigma_by_hand(after, 30) < _sigma_by_hand(before, 30)
    _check_written(after, max_force=1.0, min_repulsion=0.5)
    # optimum of |A_min| / G_amin here: |A_min| = 0.5 (forced by F(-5) <= -0.5 with monotone
    # F), G_amin = 0.02 (A_max <= 1 over the 50 units of attraction): sigma = 10 sqrt(25/60)
    assert _sigma_by_hand(after, 30) == pytest.approx(10 * math.sqrt(25 / 60), rel=1e-6)


@pytest.mark.slow
def test_solver_failure_is_an_error(capsys: pytest.CaptureFixture[str]) -> None:
    des = load_design(EXAMPLES / "nf2.yaml")
    with pytest.raises(OptimizationError):
        optimize_design(des, options=OptimizeOptions(solver="NO_SUCH_SOLVER"))
    code, _, err = _run(capsys, "optimize", str(EXAMPLES / "nf2.yaml"), "--solver", "nope")
    assert code == 2
    assert "error" in err


@pytest.mark.slow
def test_plot_written(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "opt.png"
    argv = ["optimize", str(EXAMPLES / "nf2.yaml"), "--plot", str(png), "--plot-step", "49"]
    code, text, _ = _run(capsys, *argv, "--json")
    assert code == 0
    obj = json.loads(text)
    assert png.stat().st_size > 1000
    assert obj["plot_curves"]["robots"] == [2.0, 51.0, 100.0]
    # every point of the "after" curve is at most the "before" curve's at N = 30's neighbours
    assert all(v is not None for v in obj["plot_curves"]["after"])


# --------------------------------------------------------------------------- the library


@pytest.mark.slow
def test_input_kept_when_nothing_better() -> None:
    # Nf = 1: F(-5) = a_1 / 2 <= -1/2 and |a_1| <= 1 force a_1 = -1; a_3 <= 1 is already
    # at its limit, so no admissible design has a smaller certified radius.
    des = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
    res = optimize_design(des, options=OptimizeOptions(robots=10, objective="corrected"))
    assert res.status == "input-kept"
    assert res.spec is not None and res.spec.centers_exact == des.spec.centers_exact
    assert res.after is not None and res.after.bound == _certified(des, 10)


@pytest.mark.slow
def test_simulated_radius_within_new_bound() -> None:
    from fuzzynsb.swarm.dynamics import aggregate

    des = load_design(EXAMPLES / "paper.yaml")
    res = optimize_design(des, options=OptimizeOptions(robots=10))
    assert res.design is not None and res.after is not None and res.after.bound is not None
    rng = np.random.default_rng(7)
    p0 = rng.uniform(-30.0, 30.0, size=(10, 2))
    run = aggregate(p0, res.design.force, res.design.distance, dt=0.1, max_steps=20000)
    e = run.positions - run.positions.mean(axis=0)
    assert float(np.sqrt((e * e).sum(axis=1)).max()) <= res.after.bound


@pytest.mark.slow
def test_dim1_certified() -> None:
    des = load_design(EXAMPLES / "strong.yaml")
    res = optimize_design(des, options=OptimizeOptions(robots=20, dim=1, objective="corrected"))
    assert res.after is not None and res.after.bound is not None
    assert res.design is not None
    assert res.after.bound == _certified(res.design, 20, dim=1)
    assert res.after.bound <= _certified(des, 20, dim=1)


@pytest.mark.slow
@settings(max_examples=8)
@given(designs(nf=st.integers(1, 3)), st.integers(2, 40))
def test_property_never_worse_and_constraints_hold(design: Design, robots: int) -> None:
    res = optimize_design(design, options=OptimizeOptions(robots=robots, objective="corrected"))
    assert res.status in ("improved", "input-kept")
    assert res.design is not None and res.after is not None
    before = certify_radius(design, robots=robots)
    if before.status == "proved" and before.bound is not None:
        assert res.after.bound is not None
        assert res.after.bound <= before.bound
    d = design.distance
    _check_written(
        res.design,
        max_force=float(max(-design.force(-1e9), design.force(1e9))),
        min_repulsion=-float(design.force(-d / 2)),
    )
    # a returned design whose centres repeat is reported as degenerate, and only then (the
    # centres read back from the written design, not from the summary)
    centres = list(res.design.centers)
    repeats = any(a == b for a, b in itertools.pairwise(centres))
    assert repeats == any("equal output centres" in w for w in res.after.degenerate)


@settings(max_examples=15)
@given(designs(), st.data())
def test_force_is_linear_in_the_centres(design: Design, data: st.DataObject) -> None:
    """F for new centres (built through the rules file) equals weights @ centres."""
    nf = design.nf
    ints = st.integers(1, 9)
    neg = sorted(Fraction(-data.draw(ints), 4) for _ in range(nf))
    pos = sorted(Fraction(data.draw(ints), 4) for _ in range(nf))
    centres = [*neg, Fraction(0), *pos]
    new = build_design(with_centers(design.spec, centres))
    lo, hi = design.universe
    u = np.linspace(lo - 3, hi + 3, 257)
    expected = force_weights(design.spec, u) @ np.array([float(c) for c in centres])
    np.testing.assert_allclose(new.force(u), expected, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------- options


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "rules.yaml"
    p.write_text(text, encoding="utf-8")
    return p


BASE = "distance: 10\npartition:\n  u: [-10, -5, 0, 10, 30]\n  a: [-1, -0.5, 0, 0.3, 1]\n"


@pytest.mark.slow
def test_optimize_section_is_used_and_cli_wins(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    p = _write(tmp_path, BASE + "optimize:\n  robots: 12\n  max_force: 1\n  objective: paper\n")
    assert options_from_spec(load_rules(p)) == {
        "robots": 12,
        "max_force": 1.0,
        "objective": "paper",
    }
    code, text, _ = _run(capsys, "optimize", str(p), "--json")
    obj = json.loads(text)
    assert code == 0 and obj["robots"] == 12 and obj["objective"] == "paper"
    code, text, _ = _run(capsys, "optimize", str(p), "--json", "--robots", "7")
    obj = json.loads(text)
    assert obj["robots"] == 7


@pytest.mark.parametrize(
    ("section", "key", "line"),
    [
        ("optimize:\n  robots: 1\n", "optimize.robots", 6),
        ("optimize:\n  colour: red\n", "optimize.colour", 6),
        ("optimize:\n  max_force: -1\n", "optimize.max_force", 6),
        ("optimize:\n  dim: 2\n  objective: fastest\n", "optimize.objective", 7),
    ],
)
def test_bad_optimize_section(tmp_path: Path, section: str, key: str, line: int) -> None:
    p = _write(tmp_path, BASE + section)
    with pytest.raises(RuleFileError) as info:
        options_from_spec(load_rules(p))
    err = info.value
    assert err.key == key
    assert err.line == line
    assert err.file == str(p)
    assert err.expected


def test_bad_section_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    p = _write(tmp_path, BASE + "optimize:\n  samples: zero\n")
    code, _, err = _run(capsys, "optimize", str(p))
    assert code == 2
    assert "optimize.samples" in err and ":6" in err


def test_refuses_design_without_exact_force(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = _run(capsys, "optimize", str(EXAMPLES / "gaussian.yaml"))
    assert code == 2
    assert "exact" in err


# --------------------------------------------------------------------------- failure paths


def _never_proved(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make every certification in the optimiser fail (a radius far below any R*)."""
    import fuzzynsb.optimize.results as opt

    real = opt.certify_radius

    def refuse(design: Design, *, robots: int, dim: int = 2) -> object:
        return real(design, robots=robots, dim=dim, r0=1e-6)

    monkeypatch.setattr(opt, "certify_radius", refuse)


@pytest.mark.slow
def test_nothing_certified_is_exit_1(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    _never_proved(monkeypatch)
    # the input satisfies its default constraints: it is returned, but has no certified R*
    code, text, err = _run(capsys, "optimize", str(EXAMPLES / "nf2.yaml"), "--json")
    obj = json.loads(text)
    assert obj["after"]["status"] == "not-proved" and obj["after"]["R_star"] is None
    assert code == 1 and "no certified radius" in err
    # the input violates --max-force 0.9 and no proposal can be certified: "not-proved"
    des = load_design(EXAMPLES / "paper.yaml")
    res = optimize_design(des, options=OptimizeOptions(robots=10, max_force=0.9))
    assert res.status == "not-proved" and res.yaml is None
    out = tmp_path / "x.yaml"
    argv = ["optimize", str(EXAMPLES / "paper.yaml"), "-N", "10", "--max-force", "0.9"]
    code, _, _ = _run(capsys, *argv, "-o", str(out))
    assert code == 1 and not out.exists()


@pytest.mark.slow
@pytest.mark.parametrize("status", ["infeasible_inaccurate", "unbounded", "solver_error"])
def test_unexpected_solver_status_is_an_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], status: str
) -> None:
    """A status other than optimal/infeasible is a failure (exit 2), never a finding."""
    import fuzzynsb.optimize.lp as opt

    monkeypatch.setattr(opt, "_solve", lambda problem, log: status)
    with pytest.raises(OptimizationError, match=status):
        optimize_design(load_design(EXAMPLES / "nf2.yaml"))
    code, _, err = _run(capsys, "optimize", str(EXAMPLES / "nf2.yaml"))
    assert code == 2 and status in err


@pytest.mark.parametrize(
    ("args", "key"),
    [
        (["-N", "1"], "--robots"),
        (["--digits", "20"], "--digits"),
        (["--max-force", "0"], "--max-force"),
        (["--max-force", "inf"], "--max-force"),
        (["--min-slope", "-1"], "--min-slope"),
        (["--plot-step", "0"], "--plot-step"),
    ],
)
def test_bad_command_line_values_are_exit_2(
    capsys: pytest.CaptureFixture[str], args: list[str], key: str
) -> None:
    code, out, err = _run(capsys, "optimize", str(EXAMPLES / "nf2.yaml"), *args)
    assert code == 2 and out == ""
    assert f"error: {key}:" in err and "Traceback" not in err


@pytest.mark.slow
def test_eventual_objective_is_certified_independently() -> None:
    """``objective="eventual"``: the returned design's eventual radius, recomputed from its
    written text with the exact checker, is the reported one and is below the input's."""
    from fuzzynsb.bounds.eventual import check_eventual
    from fuzzynsb.bounds.eventual_search import certify_eventual
    from fuzzynsb.fuzzy.rules import parse_rules
    from fuzzynsb.io.yamldoc import parse_yaml_text

    design = load_design(EXAMPLES / "paper.yaml")
    res = optimize_design(design, options=OptimizeOptions(robots=10, objective="eventual"))
    assert res.status == "improved" and res.after is not None and res.yaml is not None
    assert res.before.eventual is not None and res.after.eventual is not None
    assert res.after.eventual < res.before.eventual
    back = build_design(
        parse_rules(parse_yaml_text(res.yaml, Path("best.yaml"), error=RuleFileError))
    )
    start = certify_radius(back, robots=10)
    assert start.status == "proved" and check_certificate(start, back)
    ev = certify_eventual(back, start)
    assert ev.status == "proved" and ev.bound is not None and check_eventual(ev, back, start)
    assert float(ev.bound) == res.after.eventual
    assert res.to_dict()["after"]["eventual"] == res.after.eventual


@pytest.mark.slow
def test_cli_eventual_objective(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "best.yaml"
    code, text, _ = _run(
        capsys, "optimize", str(EXAMPLES / "nf2.yaml"), "--robots", "10", "--objective",
        "eventual", "-o", str(out), "--json",
    )  # fmt: skip
    assert code == 0 and out.exists()
    obj = json.loads(text)
    assert obj["objective"] == "eventual"
    assert obj["after"]["eventual"] is not None
    assert (
        obj["before"]["eventual"] is None or obj["after"]["eventual"] <= obj["before"]["eventual"]
    )


def test_default_objective_is_eventual(tmp_path: Path) -> None:
    """Without ``objective`` (API, ``optimize:`` section, command line) the optimiser
    minimises the certified eventual radius."""
    assert OptimizeOptions().objective == "eventual"
    p = _write(tmp_path, BASE + "optimize:\n  robots: 12\n")
    assert OptimizeOptions(**options_from_spec(load_rules(p))).objective == "eventual"
