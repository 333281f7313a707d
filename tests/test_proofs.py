"""Run every proof obligation in proofs/ and compare with its documented status."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

import pytest

from fuzzynsb.theory.counts import Counts
from fuzzynsb.theory.lemmas import LEMMAS

ROOT = Path(__file__).resolve().parent.parent
PROOFS = sorted((ROOT / "proofs").glob("lemma_*.py"))


def _load(path: Path) -> ModuleType:
    spec = importlib.util.spec_from_file_location(f"proofs_{path.stem}", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_lemma_has_a_proof_module() -> None:
    names = {_load(p).LEMMA.name for p in PROOFS}
    assert names == {lem.name for lem in LEMMAS}


@pytest.mark.slow
@pytest.mark.parametrize("path", PROOFS, ids=[p.stem for p in PROOFS])
def test_proof_obligation(path: Path, paper) -> None:  # type: ignore[no-untyped-def]
    mod = _load(path)
    res = mod.check(paper, robots=30, dim=2, seed=0, counts=Counts(100, 6, 1000, 1))
    assert res.status == mod.LEMMA.expected, res.detail
    if res.status == "fails":
        # a false lemma carries its counterexample
        assert res.counterexample is not None


def test_eq18_counterexample_by_hand(paper) -> None:  # type: ignore[no-untyped-def]
    # g(15) = F(5)/15 with F(5) = 5/50 (interpolation between (0, 0) and (10, 0.2))
    res = _load(ROOT / "proofs" / "lemma_paper_eq18.py").check(paper)
    assert res.counterexample["s"] == "15"
    assert res.counterexample["g"] == "1/150"
