"""Files written the way MATLAB, fuzzylite and jFuzzyLogic write them, against ``rules.yaml``.

Each fixture under ``data/`` is the same controller as one of the bundled ``examples/*.yaml``
(typed by hand in that tool's style); the derived constants and ``F(u)`` must agree, exactly
where the design is exact. Independent evaluators: scikit-fuzzy's own ``ControlSystem`` built
from the file's numbers (typed again here, not read by fuzzynsb), a plain loop of eq. (3), and
fuzzylite itself (when installed) on exported ``.fll`` files.
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from fuzzynsb.formats import design_text, load_design, load_spec, parse_design
from fuzzynsb.fuzzy.constants import derive_constants
from fuzzynsb.fuzzy.design import build_design
from fuzzynsb.fuzzy.rules import load_rules
from tests.reference import skfuzzy_outputs

DATA = Path(__file__).resolve().parent / "data"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

#: fixture -> the bundled design it writes
PAIRS = {
    "paper_matlab.fis": "paper",
    "paper_fuzzylite.fis": "paper",
    "gaussian_mamdani.fis": "gaussian",
    "paper_points.fcl": "paper",
    "trapezoids_jfuzzylogic.fcl": "trapezoids",
    "gaussian_fuzzylite.fcl": "gaussian",
    "paper.fll": "paper",
    "gaussian.fll": "gaussian",
    # each tool's own style: fuzzylite 6's FCL exporter (rules without ';', DEFAULT := nan | NC),
    # jFuzzyLogic's examples (/* */ comments, RANGE after a declaration), Octave's .fis and
    # fuzzylite's FLL exporter
    "paper_fuzzylite6.fcl": "paper",
    "gaussian_fuzzylite6.fcl": "gaussian",
    "trapezoids_jfuzzylogic_range.fcl": "trapezoids",
    "paper_octave.fis": "paper",
    "trapezoids_fuzzylite.fll": "trapezoids",
}
#: fixture -> the .fll file fuzzylite writes for the same engine (its twin), read by fuzzylite
TWINS = {
    "paper_fuzzylite6.fcl": "paper.fll",
    "paper_fuzzylite.fis": "paper.fll",
    "paper_matlab.fis": "paper.fll",
    "paper_octave.fis": "paper.fll",
    "paper_points.fcl": "paper.fll",
    "gaussian_fuzzylite6.fcl": "gaussian.fll",
    "gaussian_fuzzylite.fcl": "gaussian.fll",
    "gaussian_mamdani.fis": "gaussian.fll",
    "trapezoids_jfuzzylogic.fcl": "trapezoids_fuzzylite.fll",
    "trapezoids_jfuzzylogic_range.fcl": "trapezoids_fuzzylite.fll",
    "paper.fll": "paper.fll",
    "gaussian.fll": "gaussian.fll",
    "trapezoids_fuzzylite.fll": "trapezoids_fuzzylite.fll",
}


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_fixture_matches_yaml(name: str) -> None:
    spec = load_spec(DATA / name, distance=Fraction(10))
    ref = load_rules(EXAMPLES / f"{PAIRS[name]}.yaml")
    got, want = build_design(spec), build_design(ref)
    assert derive_constants(got).to_dict() == derive_constants(want).to_dict()
    assert spec.rules == ref.rules
    assert got.exact == want.exact
    u = np.linspace(-12.0, 55.0, 1341)
    if want.exact:
        assert got.pieces == want.pieces  # exact rational pieces, term by term
        assert np.array_equal(got.force(u), want.force(u))
        for x in (Fraction(-7, 3), Fraction(0), Fraction(13, 7), Fraction(40)):
            assert got.force_exact(x) == want.force_exact(x)
    else:
        np.testing.assert_allclose(got.force(u), want.force(u), rtol=0, atol=1e-12)


def test_fixture_needs_a_distance() -> None:
    from fuzzynsb.errors import RuleFileError

    with pytest.raises(RuleFileError, match=r"paper_matlab\.fis: distance: .*--distance"):
        load_spec(DATA / "paper_matlab.fis")


def _mamdani_reference(u: np.ndarray) -> np.ndarray:
    """gaussian_mamdani.fis rebuilt with scikit-fuzzy's ControlSystem from its numbers."""
    import skfuzzy
    from skfuzzy import control as ctrl

    uin = ctrl.Antecedent(np.linspace(-10, 50, 601), "u")
    fout = ctrl.Consequent(np.linspace(-1, 1, 201), "f")
    # MATLAB's gaussmf parameters are [sigma mean]: the file's lines, swapped here by hand
    sets = {
        uin: {"NB": (-10, 2.5), "NS": (-4, 2), "ZE": (0, 3), "PS": (12, 6), "PB": (50, 12.5)},
        fout: {
            "NB": (-1, 0.25),
            "NS": (-0.4, 0.15),
            "ZE": (0, 0.1),
            "PS": (0.4, 0.15),
            "PB": (1, 0.25),
        },
    }
    for var, table in sets.items():
        for name, (mean, sigma) in table.items():
            var[name] = skfuzzy.gaussmf(var.universe, mean, sigma)
    rules = [ctrl.Rule(uin[n], fout[n]) for n in ("NB", "NS", "ZE", "PS", "PB")]
    return skfuzzy_outputs(ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules)), u)


def test_imported_mamdani_against_scikit_fuzzy_control_system() -> None:
    design = load_design(DATA / "gaussian_mamdani.fis", distance=Fraction(10))
    u = np.linspace(-10.0, 50.0, 97)
    np.testing.assert_allclose(design.force(u), _mamdani_reference(u), rtol=0, atol=1e-9)


def test_imported_sugeno_against_a_loop_of_eq3() -> None:
    import skfuzzy

    design = load_design(DATA / "paper_matlab.fis", distance=Fraction(10))
    feet = {
        "NB": [-10, -10, -6],
        "NM": [-10, -6, -3],
        "NS": [-6, -3, 0],
        "ZE": [-3, 0, 10],
        "PS": [0, 10, 25],
        "PM": [10, 25, 50],
        "PB": [25, 50, 50],
    }
    out = {"NB": -1, "NM": -0.6, "NS": -0.3, "ZE": 0, "PS": 0.2, "PM": 0.5, "PB": 1}
    u = np.linspace(-10.0, 50.0, 601)
    mu = {k: skfuzzy.trimf(u, v) for k, v in feet.items()}
    want = sum(out[k] * mu[k] for k in feet) / sum(mu.values())
    np.testing.assert_allclose(design.force(u), want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("example", ["paper", "trapezoids", "wiggly", "gaussian", "nf2"])
def test_exported_fll_evaluates_the_same_in_fuzzylite(example: str) -> None:
    fl = pytest.importorskip("fuzzylite")
    design = build_design(load_rules(EXAMPLES / f"{example}.yaml"))
    engine = fl.FllImporter().from_string(design_text(design.spec, "fll"))
    u = np.linspace(*design.universe, 241)
    engine.input_variable("u").value = u
    engine.process()
    got = np.asarray(engine.output_variable("f").value, dtype=float)
    # centre-average is eq. (3) in both; fuzzylite integrates the centroid with its own
    # resolution, scikit-fuzzy sums on the discrete universe: close, not equal
    tol = 1e-12 if design.spec.defuzzify == "center-average" else 1e-3
    np.testing.assert_allclose(got, design.force(u), rtol=0, atol=tol)


def test_bundled_fixture_fll_in_fuzzylite() -> None:
    fl = pytest.importorskip("fuzzylite")
    engine = fl.FllImporter().from_file(DATA / "paper.fll")
    design = load_design(DATA / "paper.fll", distance=Fraction(10))
    u = np.linspace(-10.0, 50.0, 121)
    engine.input_variable("u").value = u
    engine.process()
    got = np.asarray(engine.output_variable("f").value, dtype=float)
    np.testing.assert_allclose(got, design.force(u), rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "name", ["paper.fis", "paper.fcl", "paper.fll", "gaussian.fis", "trapezoids.fcl"]
)
def test_bundled_examples_match_their_yaml(name: str) -> None:
    # written by `fuzzynsb convert`: the distance is in the file's fuzzynsb: comment
    got = load_design(EXAMPLES / name)
    want = build_design(load_rules(EXAMPLES / f"{name.split('.')[0]}.yaml"))
    assert derive_constants(got).to_dict() == derive_constants(want).to_dict()
    assert got.pieces == want.pieces


@pytest.mark.parametrize("name", ["paper_matlab.fis", "paper_points.fcl", "paper.fll"])
def test_windows_line_ends_and_bom(name: str, tmp_path: Path) -> None:
    path = tmp_path / name
    path.write_bytes(b"\xef\xbb\xbf" + (DATA / name).read_bytes().replace(b"\n", b"\r\n"))
    assert load_spec(path, distance=10).input == load_spec(DATA / name, distance=10).input


@pytest.mark.parametrize("fmt", ["yaml", "fis", "fcl", "fll"])
@pytest.mark.parametrize("name", sorted(PAIRS))
def test_fixture_round_trips_through_every_format(name: str, fmt: str) -> None:
    spec = load_spec(DATA / name, distance=Fraction(10))
    back = parse_design(design_text(spec, fmt), fmt)
    a, b = build_design(spec), build_design(back)
    assert back.distance_exact == spec.distance_exact
    assert back.rules == spec.rules
    assert back.input == spec.input
    assert derive_constants(a).to_dict() == derive_constants(b).to_dict()
    if a.exact:
        assert a.pieces == b.pieces
    u = np.linspace(-12.0, 55.0, 671)
    np.testing.assert_array_equal(a.force(u), b.force(u))


def _fuzzylite_force(fl: Any, fll: Path, u: np.ndarray) -> np.ndarray:
    engine = fl.FllImporter().from_file(fll)
    engine.input_variable("u").value = u
    engine.process()
    return np.asarray(engine.output_variable("f").value, dtype=float)


@pytest.mark.parametrize("name", sorted(TWINS))
def test_fixture_against_its_twin_in_fuzzylite(name: str) -> None:
    """fuzzylite evaluates the FLL twin (it reads no FCL or .fis); fuzzynsb reads the fixture."""
    fl = pytest.importorskip("fuzzylite")
    design = load_design(DATA / name, distance=Fraction(10))
    u = np.linspace(*design.universe, 241)
    got = _fuzzylite_force(fl, DATA / TWINS[name], u)
    # centre-average is eq. (3) in both; fuzzylite integrates the centroid with its own
    # resolution (200 points here), scikit-fuzzy sums on the discrete universe
    tol = 1e-12 if design.spec.defuzzify == "center-average" else 1e-3
    np.testing.assert_allclose(got, design.force(u), rtol=0, atol=tol)


@pytest.mark.parametrize("name", sorted(PAIRS))
def test_fixture_converted_to_fll_in_fuzzylite(name: str, tmp_path: Path) -> None:
    """What `convert` writes from each fixture evaluates in fuzzylite as the fixture does."""
    fl = pytest.importorskip("fuzzylite")
    design = load_design(DATA / name, distance=Fraction(10))
    path = tmp_path / "converted.fll"
    path.write_text(design_text(design.spec, "fll"))
    u = np.linspace(*design.universe, 241)
    tol = 1e-12 if design.spec.defuzzify == "center-average" else 1e-3
    np.testing.assert_allclose(_fuzzylite_force(fl, path, u), design.force(u), rtol=0, atol=tol)


def _exact_centroid(u: np.ndarray, inputs: list[tuple[float, float]], outputs: list[Any]) -> Any:
    """The centroid of the true max-min set (gaussian cuts, fine trapezoid quadrature)."""
    z = np.linspace(-1.0, 1.0, 400_001)
    sets = np.array([np.exp(-((z - m) ** 2) / (2 * s * s)) for m, s in outputs])
    out = []
    for x in u:
        cut = np.array([np.exp(-((x - m) ** 2) / (2 * s * s)) for m, s in inputs])
        g = np.max(np.minimum(cut[:, None], sets), axis=0)
        out.append(np.trapezoid(z * g, z) / np.trapezoid(g, z))
    return np.array(out)


@pytest.mark.parametrize("q", [51, 101, 201])
def test_centroid_accuracy_of_the_output_grid(q: int) -> None:
    """docs/formats.rst: the output grid's error is about c W / (Q - 1)**2, c = 1.2 .. 1.4 here."""
    text = (EXAMPLES / "gaussian.yaml").read_text()
    text = text.replace("points: 601", "points: 2401").replace("points: 201", f"points: {q}")
    design = build_design(parse_design(text, "yaml"))
    u = np.linspace(-10.0, 50.0, 61)
    inputs = [(-10, 2.5), (-4, 2), (0, 3), (12, 6), (50, 12.5)]
    outputs = [(-1, 0.25), (-0.4, 0.15), (0, 0.1), (0.4, 0.15), (1, 0.25)]
    err = np.max(np.abs(design.force(u) - _exact_centroid(u, inputs, outputs)))
    width = 2.0
    assert 0.5 * width / (q - 1) ** 2 < err < 2.0 * width / (q - 1) ** 2, err
