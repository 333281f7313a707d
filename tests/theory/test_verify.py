"""Tests of fuzzynsb.theory.verify and the ``fuzzynsb verify`` command (in-process)."""

from __future__ import annotations

import json
import math
import re
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest
import yaml

from fuzzynsb.cli import main
from fuzzynsb.fuzzy.design import load_design
from fuzzynsb.theory.counts import Counts
from fuzzynsb.theory.verify import verify_design
from tests.reference import euler, radius

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

#: Small count budgets of the falsification search (``verify --evaluations ... --continued``).
QUICK = ["--evaluations", "20", "--runs", "2", "--steps", "2000", "--continued", "1"]
SEARCH = ["--evaluations", "100", "--runs", "6", "--steps", "5000", "--continued", "2"]

KEYS = {
    "robots",
    "dim",
    "lemmas",
    "paper",
    "corrected",
    "eventual",
    "equilibria",
    "bracket",
    "observed",
    "tightness",
}


@pytest.mark.slow
def test_report_keys_and_consistency() -> None:
    design = load_design(EXAMPLES / "paper.yaml")
    rep = verify_design(design, 10, 2, seed=0, counts=Counts(100, 6, 5000, 2))
    d = rep.to_dict()
    assert set(d) >= KEYS
    assert set(d["paper"]["readings"]) == {"sum_sq", "max_radius", "diameter"}
    for v in d["paper"]["readings"].values():
        assert {"status", "counterexample"} <= set(v)
    assert {"bound", "status", "theorem", "certificate"} <= set(d["corrected"])
    assert set(d["observed"]) == {"max_radius", "sum_sq", "diameter"}
    assert rep.status == "proved" and rep.consistent
    # tightness is the ratio of two independently reported numbers
    assert d["tightness"] == pytest.approx(d["corrected"]["bound"] / d["observed"]["max_radius"])
    # both ends of the bracket, and its ratio from the two reported numbers
    ev, eq = d["eventual"], d["equilibria"]
    assert {"bound", "status", "theorem", "assumptions", "certificate"} <= set(ev)
    assert {"worst_radius", "stable", "found"} <= set(eq)
    assert ev["status"] == "proved" and ev["bound"] < d["corrected"]["bound"]
    assert eq["worst_radius"] <= ev["bound"]
    assert d["bracket"] == pytest.approx(ev["bound"] / eq["worst_radius"])
    json.dumps(d)  # JSON-ready


@pytest.mark.slow
def test_cli_json_and_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    rules = tmp_path / "paper.yaml"
    rules.write_text((EXAMPLES / "paper.yaml").read_text())
    out = tmp_path / "out"
    code = main(["verify", str(rules), "--robots", "30", *SEARCH, "--json", "--out", str(out)])
    assert code == 0
    obj = json.loads(capsys.readouterr().out.strip())
    assert set(obj) >= KEYS
    assert obj["paper"]["readings"]["max_radius"]["status"] == "falsified"
    assert main(["check", str(out / "N30" / "certificate.json"), str(rules)]) == 0  # lossless
    scen = yaml.safe_load((out / "N30" / "counterexample_max_radius.yaml").read_text())
    assert (out / "N30" / scen["rules"]).resolve() == rules.resolve()
    assert main(["simulate", str(out / "N30" / "counterexample_max_radius.yaml")]) == 0
    # the widest equilibrium replays as an equilibrium: the swarm stays at its radius
    capsys.readouterr()
    eq_file = out / "N30" / "worst_equilibrium.yaml"
    assert main(["simulate", str(eq_file), "--json"]) == 0
    replay = json.loads(capsys.readouterr().out)
    assert replay["final_max_radius"] == pytest.approx(obj["equilibria"]["worst_radius"], rel=1e-6)
    assert replay["final_max_radius"] <= obj["eventual"]["bound"]


@pytest.mark.slow
def test_time_limit_cut_is_reported(capsys: pytest.CaptureFixture[str]) -> None:
    """A cap that ends the search before its counts shows in the JSON and the report."""
    argv = ["verify", str(EXAMPLES / "paper.yaml"), "--robots", "5", *QUICK]
    assert main([*argv, "--json", "--time-limit", "1e-9"]) == 0
    search = json.loads(capsys.readouterr().out)["paper"]["search"]
    assert search["stopped"] == "time-limit" and search["time_limit"] == 1e-9
    assert main([*argv, "--json"]) == 0
    search = json.loads(capsys.readouterr().out)["paper"]["search"]
    assert search == {
        "counts": {"evaluations": 20, "runs": 2, "steps": 2000, "continued": 1},
        "seed": 0,
        "time_limit": None,
        "stopped": "counts",
    }
    assert main([*argv, "--time-limit", "1e-9"]) == 0
    assert "cut short by --time-limit" in capsys.readouterr().out


@pytest.mark.slow
def test_same_counts_same_report(capsys: pytest.CaptureFixture[str]) -> None:
    """On counts the report does not depend on the clock: a second run prints the same JSON,
    elapsed times aside, although the two runs take different times."""

    def timeless(obj: Any) -> Any:
        if isinstance(obj, dict):
            return {k: timeless(v) for k, v in obj.items() if k != "elapsed"}
        if isinstance(obj, list):
            return [timeless(v) for v in obj]
        return obj

    argv = ["verify", str(EXAMPLES / "wiggly.yaml"), "--robots", "4", "--json", *QUICK]
    runs = []
    for _ in range(2):
        assert main(argv) == 0
        runs.append(timeless(json.loads(capsys.readouterr().out)))
    assert runs[0] == runs[1]


@pytest.mark.slow
def test_cli_human(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["verify", str(EXAMPLES / "strong.yaml"), "--robots", "5", *QUICK])
    assert code == 0
    text = capsys.readouterr().out
    assert "farthest_robot" in text and "tightness" in text
    assert "eventual:" in text and "widest equilibrium" in text and "bracket" in text


@pytest.mark.slow
def test_cli_human_answer_first(capsys: pytest.CaptureFixture[str]) -> None:
    """The answer (proved radii, the widest equilibrium, the paper's verdict) comes first, with
    the same numbers as the JSON, and no raw LaTeX anywhere."""
    argv = ["verify", str(EXAMPLES / "paper.yaml"), "--robots", "10", *QUICK]
    assert main([*argv, "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert main(argv) == 0
    text = capsys.readouterr().out
    head = text.splitlines()[:10]
    assert head[0] == "N = 10, n = 2" and "  details:" in head
    first = "\n".join(head)
    assert f"max‖e_i‖ ≤ {obj['eventual']['bound']:.6g} eventually (proved)" in first
    assert f"R ≤ {obj['corrected']['bound']:.6g}" in first
    assert f"widest equilibrium found: {obj['equilibria']['worst_radius']:.6g}" in first
    falsified = [k for k, v in obj["paper"]["readings"].items() if v["status"] == "falsified"]
    assert falsified and "falsified under" in first
    assert "$" not in text and "\\" not in text


@pytest.mark.parametrize(
    "argv",
    [
        ["verify", "does-not-exist.yaml"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--robots", "1"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--dim", "4"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--time-limit", "0"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--time-limit", "nan"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--runs", "0"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--steps", str(10**9)],
        ["verify", str(EXAMPLES / "paper.yaml"), "--evaluations", "-1"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--continued", "1.5"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--min-cell-ratio", "1"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--min-cell-ratio", "1.25"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--min-cell-ratio", "nan"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--band-nodes", "-1"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--band-nodes", str(10**10)],
        ["verify", str(EXAMPLES / "paper.yaml"), "--window-width", "0"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--window-width", "100"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--window-width", "inf"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--max-windows", "89"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--max-windows", "401"],
        ["verify", str(EXAMPLES / "paper.yaml"), "--max-windows", "120.5"],
    ],
)
def test_cli_bad_input(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    assert "error" in capsys.readouterr().err


@pytest.mark.slow
def test_not_proved_exit_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # center-average with gaussian sets: no exact pieces and no certified envelope, so
    # certification must refuse
    path = tmp_path / "gauss_ca.yaml"
    text = (EXAMPLES / "gaussian.yaml").read_text()
    path.write_text(text.replace("defuzzify: centroid", "defuzzify: center-average"))
    code = main(["verify", str(path), "--robots", "3", *QUICK, "--json"])
    obj = json.loads(capsys.readouterr().out.strip())
    assert obj["corrected"]["certificate"]["status"] == "not-proved"
    # no exact pieces: neither the farthest-robot nor the V-based statement can be proved
    assert obj["corrected"]["status"] == "not-proved" and obj["corrected"]["bound"] is None
    assert code == 1


@pytest.mark.slow
def test_centroid_design_is_certified_on_its_envelope() -> None:
    """gaussian.yaml: every bound is certified on the lower envelope, and simulated swarms
    (random, line and two-cluster starts, plain Euler written here) end inside the eventual
    bound."""
    import numpy as np

    from fuzzynsb.bounds.check import check_certificate
    from fuzzynsb.bounds.eventual import check_eventual
    from fuzzynsb.fuzzy.envelope import envelope_failures

    design = load_design(EXAMPLES / "gaussian.yaml")
    rep = verify_design(design, 5, 2, counts=Counts(20, 2, 2000, 1))
    env = rep.envelope
    assert env is not None and envelope_failures(env, design) == set()
    assert rep.status == "proved" and rep.certificate_checked
    assert check_certificate(rep.certificate, env)
    assert rep.eventual.status == "proved" and rep.eventual.bound is not None
    assert check_eventual(rep.eventual, env, rep.certificate)
    d = rep.to_dict()
    assert d["force"]["kind"] == "lower-envelope" and d["force"]["pieces"] == len(env.pieces)
    assert rep.bracket is not None and rep.bracket < 1.5  # measured 1.124
    bound = float(rep.eventual.bound)
    rng = np.random.default_rng(5)
    line = np.stack([np.linspace(0.0, 40.0, 5), np.zeros(5)], axis=1)
    clusters = np.concatenate([rng.normal(0, 0.5, (2, 2)), rng.normal(30, 0.5, (3, 2))])
    for p0 in (rng.uniform(-20, 20, (5, 2)), line, clusters):
        p, _ = euler(design, p0, dt=0.05, steps=60_000, tol=1e-7)
        assert radius(p) <= bound


@pytest.mark.slow
def test_out_writes_the_envelope_of_a_centroid_design(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--out`` writes the envelope the certificates stand on, exactly, and it re-checks."""
    from fuzzynsb.bounds.check import check_certificate
    from fuzzynsb.bounds.farthest import certify_radius
    from fuzzynsb.fuzzy.envelope import LowerEnvelope, envelope_failures

    design = load_design(EXAMPLES / "gaussian.yaml")
    argv = ["verify", str(EXAMPLES / "gaussian.yaml"), "--robots", "3", *QUICK]
    assert main([*argv, "--out", str(tmp_path / "o")]) == 0
    capsys.readouterr()
    data = json.loads((tmp_path / "o" / "N3" / "envelope.json").read_text())
    env = LowerEnvelope.from_dict(data)
    assert envelope_failures(env, design) == set()
    report = json.loads((tmp_path / "o" / "N3" / "report.json").read_text())
    assert report["force"]["kind"] == "lower-envelope"
    cert = certify_radius(env, robots=3)
    assert cert.bound == report["corrected"]["farthest_robot_bound"]
    assert check_certificate(cert, env)
    tampered = dict(data, floors=[str(Fraction(x) + 1) for x in data["floors"]])
    assert "band" in envelope_failures(LowerEnvelope.from_dict(tampered), design)
    # an exact design writes none
    assert (
        main(
            [
                "verify",
                str(EXAMPLES / "paper.yaml"),
                "--robots",
                "3",
                *QUICK,
                "--out",
                str(tmp_path / "p"),
            ]
        )
        == 0
    )
    assert not (tmp_path / "p" / "N3" / "envelope.json").exists()


@pytest.mark.slow
def test_weak_attraction_falls_back_to_v_bound(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # N F(beta_b) <= (N - 2) |F(-d)|: no supporting line can have a positive margin
    rules = tmp_path / "weak.yaml"
    rules.write_text(
        "distance: 10\npartition:\n  u: [-10, -6, -3, 0, 10, 25, 50]\n"
        "  a: [-1, -0.6, -0.3, 0, 0.02, 0.05, 0.1]\n"
    )
    code = main(["verify", str(rules), "--robots", "10", *QUICK, "--json"])
    obj = json.loads(capsys.readouterr().out.strip())
    cert = obj["corrected"]["certificate"]
    assert cert["status"] == "not-proved" and "attraction too weak" in cert["reason"]
    lemmas = {x["name"]: x for x in obj["lemmas"]}
    assert lemmas["farthest_robot"]["status"] == "not-proved"
    # the V-based statement still proves a (much larger) radius: sqrt(B) >= max_i |e_i|
    assert lemmas["vdot_sum_squares"]["status"] == "holds"
    b = Fraction(obj["corrected"]["vdot_sum_sq_bound_exact"])
    bound = obj["corrected"]["bound"]
    assert obj["corrected"]["theorem"].startswith("V-based")
    assert Fraction(bound) ** 2 >= b and bound == pytest.approx(math.sqrt(b), rel=1e-12)
    assert code == 0


@pytest.mark.slow
def test_equilibrium_search_by_size(monkeypatch: pytest.MonkeyPatch) -> None:
    """Full dimension up to EQUILIBRIA_FULL_MAX, on the line only up to EQUILIBRIA_CHAIN_MAX,
    then not searched (reported as such, no bracket)."""
    import fuzzynsb.theory.verify as tv

    design = load_design(EXAMPLES / "strong.yaml")
    monkeypatch.setattr(tv, "EQUILIBRIA_FULL_MAX", 3)
    monkeypatch.setattr(tv, "EQUILIBRIA_CHAIN_MAX", 4)
    counts = Counts(20, 2, 2000, 1)
    line = verify_design(design, 4, 2, counts=counts)
    assert line.equilibria is not None and line.equilibria.dim == 1
    assert line.to_dict()["equilibria"]["dim"] == 1 and line.bracket is not None
    big = verify_design(design, 5, 2, counts=counts)
    d = big.to_dict()
    assert big.equilibria is None and d["equilibria"]["status"] == "not-searched"
    assert d["bracket"] is None and d["eventual"]["status"] == "proved"


@pytest.mark.slow
def test_entry_time_holds_along_a_simulation() -> None:
    """From R(t0) > r1 the swarm is inside r1 by (R(t0) - r1)/mu (plain Euler, written here)."""
    import numpy as np

    from fuzzynsb.bounds.check import check_certificate

    design = load_design(EXAMPLES / "paper.yaml")
    rep = verify_design(design, 10, 2, counts=Counts(20, 2, 2000, 1))
    at = rep.entry
    assert at is not None and at.bound_exact is not None and at.inward_speed is not None
    assert check_certificate(at, design)
    r1, mu = float(at.bound_exact), float(at.inward_speed)
    entry = rep.to_dict()["corrected"]["entry"]
    assert entry["radius"] == r1 and entry["inward_speed"] == mu
    assert rep.certificate.bound is not None and r1 > rep.certificate.bound
    rng = np.random.default_rng(3)
    p = rng.normal(0.0, 1.0, (10, 2))
    p *= 3 * r1 / np.max(np.linalg.norm(p - p.mean(axis=0), axis=1))
    r0 = 3 * r1
    d, dt = float(design.distance), 0.02
    p, _ = euler(design, p, dt=dt, steps=math.ceil((r0 - r1) / mu / dt), tol=0.0)
    assert radius(p) <= r1 + 1e-2 * d


@pytest.mark.slow
@pytest.mark.parametrize("dim", [1, 2])
def test_equilibrium_bound_in_the_report(dim: int) -> None:
    """``--equilibrium-bound``: a proved bound over equilibria between the two other ends
    (in dimension 1 with the exact pair terms of the line)."""
    from fuzzynsb.bounds.cutbalance import check_cut_balance

    design = load_design(EXAMPLES / "wiggly.yaml")
    rep = verify_design(
        design, 5, dim=dim, seed=0, counts=Counts(20, 2, 2000, 1), equilibrium_bound=True
    )
    d = rep.to_dict()
    cb, ev, eq = d["equilibrium_bound"], d["eventual"], d["equilibria"]
    assert {"bound", "status", "theorem", "statement", "assumptions", "certificate"} <= set(cb)
    assert cb["status"] == "proved"
    assert cb["line"] == (dim == 1)
    assert eq["worst_radius"] < cb["bound"] < ev["bound"]
    assert d["bracket_equilibria"] == pytest.approx(cb["bound"] / eq["worst_radius"])
    start = rep.certificate if rep.certificate_checked else rep.vbound
    assert rep.cut_balance is not None
    assert check_cut_balance(rep.cut_balance, design, start, rep.eventual)


@pytest.mark.slow
def test_narrower_cells_give_a_lower_bound(capsys: pytest.CaptureFixture[str]) -> None:
    """``--min-cell-ratio``: the default 1.004 reaches lower than wider cells (measured: wiggly,
    N = 4, on the line, 10.63 with 1.02 and 10.56 with the default)."""
    argv = ["verify", str(EXAMPLES / "wiggly.yaml"), "--robots", "4", "--dim", "1"]
    argv += ["--json", *QUICK, "--equilibrium-bound"]
    bounds = []
    for extra in (["--min-cell-ratio", "1.02"], []):
        assert main([*argv, *extra]) == 0
        cb = json.loads(capsys.readouterr().out)["equilibrium_bound"]
        assert cb["status"] == "proved"
        bounds.append(cb["bound"])
    assert bounds[1] < bounds[0]


def test_band_nodes_help_states_the_default(capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzynsb.bounds.cutbalance_search import BAND_NODES

    assert main(["verify", "--help"]) == 0
    assert f"default {BAND_NODES:,};" in " ".join(capsys.readouterr().out.split())


@pytest.mark.slow
@pytest.mark.parametrize(
    ("option", "keyword", "default", "value"),
    [
        ("--window-width", "min_width", "WINDOW_WIDTH", 0.05),
        ("--max-windows", "max_windows", "MAX_WINDOWS", 120),
    ],
)
def test_window_options_reach_the_search(
    option: str,
    keyword: str,
    default: str,
    value: float,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """``--window-width`` is the search's ``min_width`` (default :data:`WINDOW_WIDTH`),
    ``--max-windows`` its ``max_windows`` (default :data:`MAX_WINDOWS`)."""
    import fuzzynsb.bounds.cutbalance_search as search
    import fuzzynsb.theory.verify as module

    seen: list[float] = []
    real = module.certify_cut_balance

    def spy(*args: Any, **kwargs: Any) -> Any:
        seen.append(kwargs[keyword])
        return real(*args, **kwargs)

    monkeypatch.setattr(module, "certify_cut_balance", spy)
    argv = ["verify", str(EXAMPLES / "wiggly.yaml"), "--robots", "2", "--json", *QUICK]
    for extra in ([], [option, str(value)]):
        assert main([*argv, "--equilibrium-bound", *extra]) == 0
        assert json.loads(capsys.readouterr().out)["equilibrium_bound"] is not None
    assert seen == [getattr(search, default), value]


def test_window_width_help_states_the_default(capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzynsb.bounds.cutbalance_search import WINDOW_WIDTH

    assert main(["verify", "--help"]) == 0
    assert f"(default {WINDOW_WIDTH};" in " ".join(capsys.readouterr().out.split())


@pytest.mark.slow
def test_human_report_names_the_lowest_cell(capsys: pytest.CaptureFixture[str]) -> None:
    """The human report says where the bound stopped: the lowest cell, its window count and
    width (the count is the ceiling of 2 R_b / w, recomputed here from the printed numbers)."""
    argv = ["verify", str(EXAMPLES / "wiggly.yaml"), "--robots", "3", *QUICK]
    assert main([*argv, "--equilibrium-bound"]) == 0
    out = capsys.readouterr().out
    found = re.search(
        r"lowest cell \[([0-9.]+), ([0-9.]+)\]: (\d+) depth windows of width ([0-9.]+)", out
    )
    assert found is not None, out
    r_lo, r_hi, count, width = (float(x) for x in found.groups())
    assert 0 < r_lo < r_hi and count == math.ceil(2 * r_hi / width - 1e-9)
    bound = re.search(r"every equilibrium has max‖e_i‖ < ([0-9.]+)", out)
    assert bound is not None and float(bound.group(1)) == r_lo


def test_max_windows_help_states_the_range(capsys: pytest.CaptureFixture[str]) -> None:
    from fuzzynsb.bounds.cutbalance_search import MAX_WINDOWS, WINDOW_LIMIT

    assert main(["verify", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    assert f"[{MAX_WINDOWS}, {WINDOW_LIMIT}] (default {MAX_WINDOWS};" in help_text


@pytest.mark.slow
def test_equilibrium_bound_is_off_by_default(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["verify", str(EXAMPLES / "paper.yaml"), "--robots", "2", "--json", *QUICK])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["equilibrium_bound"] is None and d["bracket_equilibria"] is None


@pytest.mark.slow
def test_plot_draws_the_reported_numbers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """``--plot``: a PNG, and the figure's points are the JSON's numbers (read from the JSON,
    not from the code that builds the figure)."""
    from matplotlib.figure import Figure

    import fuzzynsb.cli.verify as cli_verify

    drawn: list[Figure] = []
    real = cli_verify._plot

    def spy(path: str, design: Any, reports: Any, dim: int) -> None:
        from fuzzynsb.plotting.verify import verify_figure

        drawn.append(verify_figure(cli_verify.plot_rows(reports), title="t", dim=dim))
        real(path, design, reports, dim)

    argv = ["verify", str(EXAMPLES / "paper.yaml"), "--robots", "3", "--robots", "5", *QUICK]
    out = tmp_path / "bracket.png"
    monkeypatch.setattr(cli_verify, "_plot", spy)
    assert main([*argv, "--json", "--plot", str(out)]) == 0
    reports = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = {ln.get_label(): ln for ln in drawn[0].axes[0].get_lines()}
    assert list(lines["R* (proved, all time)"].get_ydata()) == [
        r["corrected"]["bound"] for r in reports
    ]
    assert list(lines["eventual radius (proved)"].get_ydata()) == [
        r["eventual"]["bound"] for r in reports
    ]
    assert list(lines["the paper's σ"].get_ydata()) == [r["paper"]["sigma"] for r in reports]
    assert list(lines["the paper's σ"].get_xdata()) == [3.0, 5.0]


def test_plot_path_is_checked_first(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["verify", str(EXAMPLES / "paper.yaml"), "--plot", str(tmp_path / "x.txt")]
    assert main(argv) == 2
    assert "--plot" in capsys.readouterr().err
