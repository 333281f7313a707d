"""``fuzzynsb check``: exit codes 0 / 1 / 2, one line naming the failure, --json verdicts."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from fuzzynsb.bounds.certfile import CertificateFile
from fuzzynsb.bounds.check import check_certificate
from fuzzynsb.bounds.eventual_search import certify_eventual
from fuzzynsb.bounds.farthest import certify_radius
from fuzzynsb.bounds.vbound import vdot_sum_sq_bound
from fuzzynsb.cli import main
from fuzzynsb.fuzzy.design import load_design
from fuzzynsb.fuzzy.spec import spec_to_yaml

#: Every test here builds or reads certificates of real searches (module fixtures): not in the
#: quick subset (``-m "not slow"``).
pytestmark = pytest.mark.slow

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def cert_dict() -> dict[str, object]:
    """Paper design, N = 3 in the plane: R*, the V-based bound and the eventual bootstrap."""
    design = load_design(EXAMPLES / "paper.yaml")
    rad = certify_radius(design, robots=3)
    assert check_certificate(rad, design)
    vb = vdot_sum_sq_bound(design, 3)
    ev = certify_eventual(design, rad)
    cf = CertificateFile.of(
        spec_to_yaml(design.spec),
        force=design,
        dim=2,
        radius=rad,
        entry=None,
        vbound=vb,
        eventual=ev,
    )
    return cf.to_dict()


def _write(tmp_path: Path, d: object, name: str = "certificate.json") -> Path:
    p = tmp_path / name
    p.write_text(json.dumps(d))
    return p


@pytest.mark.slow
def test_a_genuine_file_checks(
    tmp_path: Path, cert_dict: dict[str, object], capsys: pytest.CaptureFixture[str]
) -> None:
    p = _write(tmp_path, cert_dict)
    assert main(["check", str(p)]) == 0
    out = capsys.readouterr().out
    assert "radius      valid" in out and "eventual    valid" in out
    assert main(["check", str(p), str(EXAMPLES / "paper.yaml"), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["status"] == "valid" and obj["first_failure"] is None
    got = {s["statement"]: s["status"] for s in obj["statements"]}
    assert got == {
        "radius": "valid",
        "entry": "not-claimed",
        "vbound": "valid",
        "eventual": "valid",
        "equilibria": "not-claimed",
    }


@pytest.mark.slow
def test_a_changed_bound_exits_1_naming_it(
    tmp_path: Path, cert_dict: dict[str, object], capsys: pytest.CaptureFixture[str]
) -> None:
    d = json.loads(json.dumps(cert_dict))
    rad = d["statements"]["radius"]["certificate"]
    rad["bound_exact"] = str(Fraction(rad["bound_exact"]) * Fraction(9, 10))
    p = _write(tmp_path, d)
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "radius: cover: the first cell starts at bound_exact" in err[0]


def test_another_design_exits_2(
    tmp_path: Path, cert_dict: dict[str, object], capsys: pytest.CaptureFixture[str]
) -> None:
    p = _write(tmp_path, cert_dict)
    assert main(["check", str(p), str(EXAMPLES / "strong.yaml")]) == 2
    err = capsys.readouterr().err
    assert "not about" in err and "design.sha256" in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("", "invalid JSON"),
        ("{", "invalid JSON"),
        ("[" * 100_000 + "]" * 100_000, "invalid JSON"),
        ('{"format": NaN}', "invalid JSON"),
        ("[]", "got list"),
        ('{"format": "fuzzynsb-certificate"}', "missing key"),
    ],
)
def test_malformed_files_exit_2_in_one_line(
    tmp_path: Path, text: str, needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    p = tmp_path / "bad.json"
    p.write_text(text)
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(p) in err[0] and needle in err[0]


def test_a_missing_file_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(tmp_path / "none.json")]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_a_bad_embedded_design_exits_2(
    tmp_path: Path, cert_dict: dict[str, object], capsys: pytest.CaptureFixture[str]
) -> None:
    import hashlib

    d = json.loads(json.dumps(cert_dict))
    text = "distance: -1\n"
    d["design"] = {"rules_yaml": text, "sha256": hashlib.sha256(text.encode()).hexdigest()}
    assert main(["check", str(_write(tmp_path, d))]) == 2
    assert "design.rules_yaml" in capsys.readouterr().err
