"""proofs/independent_check.py agrees with fuzzynsb's checkers, on genuine and tampered files."""

from __future__ import annotations

import copy
import importlib.util
import json
from fractions import Fraction
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from fuzzynsb.bounds.certcheck import check_file
from fuzzynsb.bounds.certfile import CertificateFile
from fuzzynsb.fuzzy.design import Design, build_design, load_design
from fuzzynsb.fuzzy.rules import partition_spec
from tests.reference import make_file

ROOT = Path(__file__).resolve().parents[1]
CHECKED = ("radius", "entry", "eventual", "equilibria")


def _load() -> ModuleType:
    path = ROOT / "proofs" / "independent_check.py"
    spec = importlib.util.spec_from_file_location("independent_check", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def independent() -> ModuleType:
    return _load()


def test_imports_nothing_from_fuzzynsb() -> None:
    text = (ROOT / "proofs" / "independent_check.py").read_text()
    assert "fuzzynsb." not in text.replace("fuzzynsb check", "").split('"""', 2)[2]
    assert len(text.splitlines()) < 500  # reviewable in one sitting


@pytest.fixture(scope="module")
def files() -> list[tuple[Design, dict[str, Any]]]:
    """Paper design N = 3 (starts from R*), a weak design N = 4 (from the V-based bound), and
    the paper design N = 5 with the bound over equilibria (multiplier and exhaustion cells)."""
    paper = load_design(ROOT / "examples" / "paper.yaml")
    weak = build_design(
        partition_spec([-10, -5, 0, 10, 80], [-1, -0.4, 0, 0.02, 0.08], distance=10)
    )
    out = []
    for design, n, eq in ((paper, 3, False), (weak, 4, False), (paper, 5, True)):
        cf = make_file(design, n, 2, equilibria=eq)
        out.append((design, json.loads(json.dumps(cf.to_dict()))))
    return out


def _ours(design: Design, doc: dict[str, Any]) -> dict[str, str]:
    got = check_file(CertificateFile.from_dict(doc), design)
    return {v.statement: v.status for v in got.verdicts if v.statement in CHECKED}


def _theirs(mod: ModuleType, doc: dict[str, Any]) -> dict[str, str]:
    return {k: s for k, (s, _) in mod.check(doc).items()}


def _rational_paths(obj: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Key paths of every exact rational (a "p/q" string) under ``obj``."""
    if isinstance(obj, dict):
        return [p for k, v in obj.items() for p in _rational_paths(v, (*path, k))]
    if isinstance(obj, list):
        return [p for i, v in enumerate(obj) for p in _rational_paths(v, (*path, i))]
    if isinstance(obj, str):
        try:
            Fraction(obj)
        except ValueError:
            return []
        return [path]
    return []


@pytest.mark.slow
def test_genuine_files_agree(independent: ModuleType, files: list[Any]) -> None:
    for design, doc in files:
        assert CertificateFile.from_dict(doc).to_dict() == doc  # lossless, whatever the start
        ours, theirs = _ours(design, doc), _theirs(independent, doc)
        assert ours == theirs
        assert ours["eventual"] == "valid"
    assert _ours(*files[2])["equilibria"] == "valid"


def _targets(doc: dict[str, Any]) -> list[tuple[str, tuple[Any, ...]]]:
    """Every rational of the checked statements, but the window width of an exhaustion cell:
    ``fuzzynsb check`` repeats that search within its recorded node budget, the independent
    checker searches without one, so a changed width may exhaust the budget of one only."""
    out = []
    for name in ("radius", "eventual", "equilibria"):
        if doc["statements"][name] is None:
            continue
        cert = doc["statements"][name]["certificate"]
        for path in _rational_paths(cert):
            width = name == "equilibria" and path[0] == "cells" and path[-1] == "width"
            if not width or cert["cells"][path[1]]["method"] == "multipliers":
                out.append((name, path))
    return out


@pytest.mark.slow
def test_tampered_files_agree(independent: ModuleType, files: list[Any]) -> None:
    """Change one number (a cell end, a bound, a multiplier, ...): the same verdicts."""
    invalid = 0
    for design, doc in files:
        paths = _targets(doc)
        # the bound over equilibria takes seconds per check: fewer copies of that file
        step = max(1, len(paths) // (6 if doc["statements"]["equilibria"] else 15))
        for name, path in paths[::step]:
            forged = copy.deepcopy(doc)
            node = forged["statements"][name]["certificate"]
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = str(Fraction(node[path[-1]]) * Fraction(1001, 1000) + Fraction(1, 7))
            ours, theirs = _ours(design, forged), _theirs(independent, forged)
            assert ours == theirs, (name, path)
            invalid += "invalid" in ours.values()
    assert invalid > 20  # the tampering is caught, not merely agreed upon
