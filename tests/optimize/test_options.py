"""The ``optimize:`` section of a rules file: read like every other value of the file."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.design import load_design
from fuzzynsb.fuzzy.rules import load_rules
from fuzzynsb.optimize.options import OptimizeOptions, options_from_spec
from fuzzynsb.optimize.search import resolve_constraints

BASE = "distance: 10\npartition:\n  u: [-10, -5, 0, 10, 30]\n  a: [-1, -0.5, 0, 0.3, 1]\n"


def _load(tmp_path: Path, section: str) -> dict[str, Any]:
    p = tmp_path / "rules.yaml"
    p.write_text(BASE + section, encoding="utf-8")
    return options_from_spec(load_rules(p))


def test_exponent_without_a_dot_is_a_number(tmp_path: Path) -> None:
    # PyYAML (YAML 1.1) loads `1e-3` as the string "1e-3"; the rules file's other numbers accept
    # it, and so does the optimize section
    opts = _load(tmp_path, "optimize:\n  sign_margin: 1e-3\n  max_force: 2E+0\n")
    assert opts == {"sign_margin": 0.001, "max_force": 2.0}
    assert all(isinstance(v, float) for v in opts.values())
    cons = resolve_constraints(load_design(tmp_path / "rules.yaml"), OptimizeOptions(**opts))
    assert cons.exact["sign_margin"] == Fraction(1, 1000)
    assert cons.exact["max_force"] == 2


def test_same_number_rules_as_the_rest_of_the_file(tmp_path: Path) -> None:
    opts = _load(tmp_path, "optimize:\n  min_slope: '1/4'\n  samples: 1e1\n  digits: 6.0\n")
    assert opts == {"min_slope": 0.25, "samples": 10, "digits": 6}
    assert isinstance(opts["samples"], int) and isinstance(opts["digits"], int)


@pytest.mark.parametrize(
    ("section", "key", "fragment"),
    [
        ("optimize:\n  sign_margin: 0e-3\n", "optimize.sign_margin", "got 0"),
        ("optimize:\n  sign_margin: 1e-99999\n", "optimize.sign_margin", "exponent"),
        ("optimize:\n  max_force: .inf\n", "optimize.max_force", "non-finite"),
        ("optimize:\n  max_force: true\n", "optimize.max_force", "boolean"),
        ("optimize:\n  digits: 16\n", "optimize.digits", "from 4 to 15"),
        ("optimize:\n  samples: 2.5\n", "optimize.samples", "got 2.5"),
        ("optimize:\n  solver: ''\n", "optimize.solver", "cvxpy"),
        ("optimize:\n  objective: 3\n", "optimize.objective", "corrected, eventual, paper"),
        ("optimize: [1, 2]\n", "optimize", "mapping"),
    ],
)
def test_errors_name_key_line_and_expectation(
    tmp_path: Path, section: str, key: str, fragment: str
) -> None:
    with pytest.raises(RuleFileError) as info:
        _load(tmp_path, section)
    err = info.value
    assert err.key == key
    assert err.file == str(tmp_path / "rules.yaml")
    assert err.line is not None and err.line >= 5
    assert fragment in str(err)


def test_solver_is_upper_cased(tmp_path: Path) -> None:
    assert _load(tmp_path, "optimize:\n  solver: highs\n") == {"solver": "HIGHS"}
