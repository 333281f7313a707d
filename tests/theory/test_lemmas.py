"""Tests of fuzzynsb.theory.lemmas: verdicts handed in by ``fuzzynsb verify`` are reused."""

from __future__ import annotations

import pytest

from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.recheck import recheck_certificate
from fuzzynsb.theory import lemmas
from fuzzynsb.theory.lemmas import LemmaContext, get_lemma, run_lemma


def _boom(*args: object, **kwargs: object) -> object:
    raise AssertionError("re-ran a check whose verdict was handed in")


def test_farthest_lemma_reuses_the_verdicts(paper, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    cert = certify_radius(paper, robots=10)
    rc = recheck_certificate(cert, paper)
    lem = get_lemma("farthest_robot")
    monkeypatch.setattr(lemmas, "check_certificate", _boom)
    monkeypatch.setattr(lemmas, "recheck_certificate", _boom)
    ok = run_lemma(lem, LemmaContext(paper, 10, certificate=cert, checked=True, recheck=rc))
    assert ok.status == "holds" and f"{rc.inequalities} inequalities" in ok.detail
    # the verdict handed in decides: a failed exact check is not overridden
    no = run_lemma(lem, LemmaContext(paper, 10, certificate=cert, checked=False, recheck=rc))
    assert no.status == "not-proved"


def test_farthest_lemma_standalone_runs_the_checks(paper) -> None:  # type: ignore[no-untyped-def]
    """The ``proofs/`` path: nothing handed in, everything computed."""
    res = run_lemma(get_lemma("farthest_robot"), LemmaContext(paper, 10))
    assert res.status == "holds" and "agree" in res.detail
