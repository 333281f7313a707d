"""The certificate file: lossless round trips of certificates made by the real searches."""

from __future__ import annotations

import dataclasses
import hashlib
import json
from fractions import Fraction
from pathlib import Path

import pytest

from fuzzynsb.bounds.certcheck import check_file
from fuzzynsb.bounds.certfile import SCHEMA_VERSION, CertificateFile, design_digest
from fuzzynsb.bounds.cutbalance import CellCertificate, CutBalanceCertificate, EnumeratedCell
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.farthest import RadiusCertificate
from fuzzynsb.bounds.vbound import VdotBound
from fuzzynsb.errors import CertificateFileError
from fuzzynsb.fuzzy.design import Design, build_design, load_design
from fuzzynsb.fuzzy.rules import partition_spec
from fuzzynsb.fuzzy.spec import spec_to_yaml
from tests.reference import make_file

#: Every test here builds or reads certificates of real searches (module fixtures): not in the
#: quick subset (``-m "not slow"``).
pytestmark = pytest.mark.slow

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture(scope="module")
def paper() -> Design:
    return load_design(EXAMPLES / "paper.yaml")


@pytest.fixture(scope="module")
def paper5(paper: Design) -> CertificateFile:
    """Paper design, N = 5 in the plane, with the bound over equilibria (both kinds of cell)."""
    return make_file(paper, 5, 2, equilibria=True)


@pytest.fixture(scope="module")
def centroid3() -> CertificateFile:
    """A centroid design, N = 3: every certificate is built on its lower envelope."""
    spec = partition_spec(
        [-10, -5, 0, 10, 40], [-1, -0.5, 0, 0.5, 1], distance=10, defuzzify="centroid"
    )
    return make_file(build_design(spec), 3, 2, equilibria=False)


def _json(cf: CertificateFile) -> object:
    return json.loads(json.dumps(cf.to_dict(), allow_nan=False))


@pytest.mark.slow
def test_round_trip_is_exact(paper5: CertificateFile, centroid3: CertificateFile) -> None:
    for cf in (paper5, centroid3):
        back = CertificateFile.from_dict(_json(cf))
        assert back == cf
        assert back.to_dict() == cf.to_dict()


@pytest.mark.slow
def test_each_certificate_round_trips_alone(paper5: CertificateFile) -> None:
    eq = paper5.equilibria
    assert eq is not None and eq.status == "proved"
    kinds = {type(c) for c in eq.cells}
    assert CellCertificate in kinds and EnumeratedCell in kinds  # both kinds exercised
    assert CutBalanceCertificate.from_dict(json.loads(json.dumps(eq.to_dict()))) == eq
    ev = paper5.eventual
    assert ev.status == "proved" and ev.stages
    assert EventualCertificate.from_dict(json.loads(json.dumps(ev.to_dict()))) == ev
    rad = paper5.radius
    assert RadiusCertificate.from_dict(json.loads(json.dumps(rad.to_dict()))) == rad
    vb = paper5.vbound
    assert VdotBound.from_dict(json.loads(json.dumps(vb.to_dict()))) == vb


def test_the_file_names_its_design_theorems_and_rationals(paper5: CertificateFile) -> None:
    d = paper5.to_dict()
    assert d["schema_version"] == SCHEMA_VERSION
    design = d["design"]
    assert isinstance(design, dict)
    assert design["sha256"] == hashlib.sha256(design["rules_yaml"].encode()).hexdigest()
    stmts = d["statements"]
    assert isinstance(stmts, dict)
    for name in ("radius", "vbound", "eventual", "equilibria"):
        assert stmts[name]["theorem"] and stmts[name]["assumptions"]
    cell = stmts["equilibria"]["certificate"]["cells"][0]
    assert Fraction(cell["r_lo"]) == paper5.equilibria.cells[0].r_lo  # type: ignore[union-attr]
    stage = stmts["eventual"]["certificate"]["stages"][0]
    assert all(isinstance(x, str) for x in stage["w"])


@pytest.mark.slow
def test_genuine_files_check(paper5: CertificateFile, centroid3: CertificateFile) -> None:
    paper = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
    assert design_digest(spec_to_yaml(paper.spec)) != paper5.digest
    for cf in (paper5, centroid3):
        design = build_design(_spec_of(cf))
        got = check_file(cf, design)
        assert got.status == "valid", got.first_failure
    kinds = [v.statement for v in check_file(centroid3, build_design(_spec_of(centroid3))).verdicts]
    assert kinds[0] == "force"


def _spec_of(cf: CertificateFile):  # type: ignore[no-untyped-def]
    from fuzzynsb.fuzzy.rules import parse_rules
    from fuzzynsb.io.yamldoc import parse_yaml_text

    return parse_rules(parse_yaml_text(cf.design, Path("embedded")))


def _tampered(cf: CertificateFile, edit) -> CertificateFile:  # type: ignore[no-untyped-def]
    d = _json(cf)
    edit(d)
    return CertificateFile.from_dict(d)


def _eq(d):  # type: ignore[no-untyped-def]
    return d["statements"]["equilibria"]["certificate"]


def _bump(x: str, by: Fraction) -> str:
    return str(Fraction(x) + by)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("where", "edit"),
    [
        (
            "radius",
            lambda d: d["statements"]["radius"]["certificate"].update(
                bound_exact=_bump(d["statements"]["radius"]["certificate"]["bound_exact"], -1)
            ),
        ),
        (
            "radius",
            lambda d: d["statements"]["radius"]["certificate"]["cells"][0].update(
                alpha=_bump(d["statements"]["radius"]["certificate"]["cells"][0]["alpha"], 1)
            ),
        ),
        (
            "vbound",
            lambda d: d["statements"]["vbound"]["certificate"].update(
                bound_sum_sq=_bump(d["statements"]["vbound"]["certificate"]["bound_sum_sq"], -1)
            ),
        ),
        (
            "eventual",
            lambda d: d["statements"]["eventual"]["certificate"]["stages"][0].update(
                r_to=_bump(d["statements"]["eventual"]["certificate"]["stages"][0]["r_to"], -1)
            ),
        ),
        ("equilibria", lambda d: _eq(d).update(bound=_bump(_eq(d)["bound"], Fraction(-1, 10)))),
        (
            "equilibria",
            lambda d: _eq(d)["cells"][-1].update(
                r_hi=_bump(_eq(d)["cells"][-1]["r_hi"], Fraction(-1, 1000))
            ),
        ),
    ],
)
def test_one_changed_number_is_caught(paper5: CertificateFile, where: str, edit) -> None:  # type: ignore[no-untyped-def]
    forged = _tampered(paper5, edit)
    got = check_file(forged, build_design(_spec_of(paper5)))
    assert got.status == "invalid"
    first = got.first_failure
    assert first is not None
    assert any(v.statement == where and v.status == "invalid" for v in got.verdicts), first


@pytest.mark.slow
def test_a_changed_multiplier_is_caught(paper5: CertificateFile) -> None:
    eq = paper5.equilibria
    assert eq is not None
    k = next(i for i, c in enumerate(eq.cells) if isinstance(c, CellCertificate))

    def edit(d):  # type: ignore[no-untyped-def]
        cell = _eq(d)["cells"][k]
        cell["margin"] = _bump(cell["margin"], Fraction(10**6))

    got = check_file(_tampered(paper5, edit), build_design(_spec_of(paper5)))
    assert got.status == "invalid"
    assert got.first_failure is not None and f"cell {k} " in got.first_failure
    assert "dominance" in got.first_failure


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda d: d.update(schema_version=SCHEMA_VERSION + 1), "schema_version"),
        (lambda d: d["design"].update(rules_yaml=d["design"]["rules_yaml"] + "\n"), "sha256"),
        (lambda d: d["statements"]["radius"]["certificate"].update(bound_exact="x"), "bound_exact"),
        (lambda d: d["statements"].pop("eventual"), "statements"),
        (lambda d: _eq(d)["cells"][0].update(width="1/10000000"), "width"),
        (lambda d: d["statements"]["radius"]["certificate"].update(cells=[0] * 100_001), "items"),
    ],
)
def test_malformed_files_are_named(paper5: CertificateFile, edit, key: str) -> None:  # type: ignore[no-untyped-def]
    d = _json(paper5)
    edit(d)
    with pytest.raises(CertificateFileError) as info:
        CertificateFile.from_dict(d, source="c.json")
    assert "c.json" in str(info.value) and key in str(info.value)


@pytest.mark.slow
def test_a_not_proved_statement_is_not_claimed(paper5: CertificateFile) -> None:
    rad = dataclasses.replace(paper5.radius, status="not-proved")
    got = check_file(dataclasses.replace(paper5, radius=rad), build_design(_spec_of(paper5)))
    verdict = {v.statement: v.status for v in got.verdicts}
    assert verdict["radius"] == "not-claimed"
    assert verdict["eventual"] == "invalid"  # it starts from the radius, which is not proved


@pytest.mark.slow
def test_files_follow_the_json_schema(paper5: CertificateFile, centroid3: CertificateFile) -> None:
    """docs/_static/certificate.schema.json describes what to_dict writes (needs jsonschema)."""
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads(
        (EXAMPLES.parent / "docs" / "_static" / "certificate.schema.json").read_text()
    )
    jsonschema.Draft202012Validator.check_schema(schema)
    for cf in (paper5, centroid3):
        jsonschema.validate(_json(cf), schema, cls=jsonschema.Draft202012Validator)
    broken = _json(paper5)
    broken["statements"]["radius"]["certificate"]["bound_exact"] = 1.5  # type: ignore[index]
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, schema, cls=jsonschema.Draft202012Validator)
