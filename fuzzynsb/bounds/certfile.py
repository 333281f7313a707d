r"""The certificate file: every proved statement of one design and swarm size, lossless.

A :class:`CertificateFile` holds, for one design, :math:`N` and dimension, every certificate
``fuzzynsb verify`` found: the all-time radius :math:`R^*` and its entry statement
(:mod:`fuzzynsb.bounds.certificate`), the V-based statement (:mod:`fuzzynsb.bounds.vbound`),
the eventual bootstrap (:mod:`fuzzynsb.bounds.eventual`), the bound over equilibria
(:mod:`fuzzynsb.bounds.cutbalance`) and, for a centroid design, the lower envelope they were
built on (:mod:`fuzzynsb.fuzzy.envelope`). :meth:`CertificateFile.to_dict` is its JSON form
(``certificate.json``): every rational as a ``"p/q"`` string, a ``schema_version``, each
statement's theorem and assumptions, and the design itself as canonical ``rules.yaml`` text
(:func:`~fuzzynsb.fuzzy.spec.spec_to_yaml`) with its SHA-256 digest.
:meth:`CertificateFile.from_dict` reads it back exactly (``from_dict(to_dict(c)) == c``), and
:func:`fuzzynsb.bounds.certcheck.check_file` re-checks it. No file I/O here
(``fuzzynsb verify --out`` writes the file, ``fuzzynsb check`` reads it); ``docs/checking.rst``
describes the format, ``docs/_static/certificate.schema.json`` is its JSON Schema.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal

from fuzzynsb.bounds.certificate import ExactForce, RadiusCertificate
from fuzzynsb.bounds.cutbalance import CutBalanceCertificate
from fuzzynsb.bounds.eventual import EventualCertificate
from fuzzynsb.bounds.vbound import VdotBound
from fuzzynsb.errors import CertificateFileError
from fuzzynsb.fuzzy.envelope import LowerEnvelope
from fuzzynsb.io.rational import q_list, q_text, read_list, read_q, read_q_list
from fuzzynsb.io.validate import Reader

__all__ = [
    "ENVELOPE_THEOREM",
    "FORMAT",
    "RADIUS_ASSUMPTIONS",
    "SCHEMA_VERSION",
    "VBOUND_THEOREM",
    "CertificateFile",
    "design_digest",
]

#: The ``format`` key of every certificate file.
FORMAT = "fuzzynsb-certificate"

#: The version of the layout :meth:`CertificateFile.to_dict` writes.
SCHEMA_VERSION = 1

#: What the all-time radius (and its entry statement) assumes, in words.
RADIUS_ASSUMPTIONS: tuple[str, ...] = (
    "N robots follow eq. (8) with the design's F (on a line when dim is 1)",
    "the statement holds on the interval where the solution exists with pairwise distinct"
    " positions (existence and the absence of collisions are not proved)",
)

#: The theorem of the V-based statement.
VBOUND_THEOREM = "V-based: V' < 0 whenever sum |e_i|^2 > B (docs/paper.rst)"

#: What the V-based statement assumes, in words.
VBOUND_ASSUMPTIONS: tuple[str, ...] = (
    "N robots follow eq. (8) with the design's F, with pairwise distinct positions",
)

#: The theorem that carries every certificate built on a lower envelope over to F.
ENVELOPE_THEOREM = (
    "Lemmas E and M (docs/eventual.rst): F_l <= F is checked exactly on every interval, and"
    " every certificate uses F only through lower bounds, so it holds for F"
)

_STATEMENTS = ("radius", "entry", "vbound", "eventual", "equilibria")


def design_digest(text: str) -> str:
    """The SHA-256 hex digest of a design's canonical ``rules.yaml`` text (UTF-8)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class CertificateFile:
    """Every certificate of one design, swarm size and dimension.

    Attributes
    ----------
    status:
        ``"proved"`` when at least one statement is proved, else ``"not-proved"``.
    design:
        The design as canonical ``rules.yaml`` text (:func:`~fuzzynsb.fuzzy.spec.spec_to_yaml`).
    robots, dim:
        :math:`N` and the dimension.
    radius:
        The all-time radius :math:`R^*`.
    entry:
        The radius certificate whose inward speed gives the entry time, or ``None``.
    vbound:
        The V-based statement.
    eventual:
        The eventual bootstrap.
    eventual_start:
        What the bootstrap starts from: ``"radius"`` (:attr:`radius`) or ``"vbound"``.
    pieces:
        The exact pieces every certificate was built on, ``(lo, hi, p, q, r, s)`` with
        :math:`F(u) = (pu + q)/(ru + s)` on :math:`[lo, hi]`: the design's own, or its lower
        envelope's (for a checker that does not read designs, such as
        ``proofs/independent_check.py``; :func:`~fuzzynsb.bounds.certcheck.check_file` checks
        that they are the design's).
    distance:
        :math:`d`.
    equilibria:
        The bound over equilibria, or ``None`` when it was not asked for.
    envelope:
        For a centroid design, the certified lower envelope every certificate is built on;
        ``None`` when they use the design's exact pieces.
    """

    status: Literal["proved", "not-proved"]
    design: str
    robots: int
    dim: int
    radius: RadiusCertificate
    entry: RadiusCertificate | None
    vbound: VdotBound
    eventual: EventualCertificate
    eventual_start: Literal["radius", "vbound"]
    pieces: tuple[tuple[Fraction, Fraction, Fraction, Fraction, Fraction, Fraction], ...]
    distance: Fraction
    equilibria: CutBalanceCertificate | None = None
    envelope: LowerEnvelope | None = None

    @classmethod
    def of(
        cls,
        design: str,
        *,
        force: ExactForce,
        dim: int,
        radius: RadiusCertificate,
        entry: RadiusCertificate | None,
        vbound: VdotBound,
        eventual: EventualCertificate,
        equilibria: CutBalanceCertificate | None = None,
        envelope: LowerEnvelope | None = None,
    ) -> CertificateFile:
        """The file of these certificates, built on ``force`` (the design, or ``envelope``);
        the eventual start is read off ``eventual``."""
        from_radius = (
            radius.status == "proved"
            and eventual.start is not None
            and eventual.start == radius.bound_exact
        )
        proved = any(
            s is not None and s.status == "proved"
            for s in (radius, entry, vbound, eventual, equilibria)
        )
        return cls(
            status="proved" if proved else "not-proved",
            design=design,
            robots=radius.robots,
            dim=dim,
            radius=radius,
            entry=entry,
            vbound=vbound,
            eventual=eventual,
            eventual_start="radius" if from_radius else "vbound",
            pieces=tuple((p.lo, p.hi, p.p, p.q, p.r, p.s) for p in force.pieces or ()),
            distance=Fraction(force.distance_exact),
            equilibria=equilibria,
            envelope=envelope,
        )

    @property
    def digest(self) -> str:
        """:func:`design_digest` of :attr:`design`."""
        return design_digest(self.design)

    def to_dict(self) -> dict[str, object]:
        """The JSON form, lossless (``docs/checking.rst``; :meth:`from_dict` reads it)."""

        def stmt(theorem: str, assumptions: tuple[str, ...], cert: Any) -> dict[str, object]:
            return {"theorem": theorem, "assumptions": list(assumptions), "certificate": cert}

        eq = self.equilibria
        return {
            "format": FORMAT,
            "schema_version": SCHEMA_VERSION,
            "status": self.status,
            "design": {"rules_yaml": self.design, "sha256": self.digest},
            "robots": self.robots,
            "dim": self.dim,
            "force": {
                "kind": "exact" if self.envelope is None else "lower-envelope",
                "distance": q_text(self.distance),
                "pieces": [q_list(pc) for pc in self.pieces],
                **(
                    {}
                    if self.envelope is None
                    else {"theorem": ENVELOPE_THEOREM, "envelope": self.envelope.to_dict()}
                ),
            },
            "statements": {
                "radius": stmt(self.radius.theorem, RADIUS_ASSUMPTIONS, self.radius.to_dict()),
                "entry": None
                if self.entry is None
                else stmt(self.entry.theorem, RADIUS_ASSUMPTIONS, self.entry.to_dict()),
                "vbound": stmt(VBOUND_THEOREM, VBOUND_ASSUMPTIONS, self.vbound.to_dict()),
                "eventual": {
                    **stmt(
                        self.eventual.theorem,
                        self.eventual.assumptions,
                        self.eventual.to_dict(),
                    ),
                    "start": self.eventual_start,
                },
                "equilibria": None
                if eq is None
                else stmt(eq.theorem, eq.assumptions, eq.to_dict()),
            },
        }

    @classmethod
    def from_dict(cls, data: object, *, source: str | None = None) -> CertificateFile:
        """The file :meth:`to_dict` wrote.

        Raises
        ------
        CertificateFileError
            Naming ``source``, the key path and what was expected, for a malformed file, an
            unknown format or schema version, or a design whose digest is not the stored one.
        """
        rd = Reader.of(None, source=source, error=CertificateFileError)
        keys = ("format", "schema_version", "status", "design", "robots", "dim", "force")
        top = rd.mapping((), data, keys=(*keys, "statements"), required=(*keys, "statements"))
        rd.choice(("format",), top["format"], (FORMAT,))
        rd.integer(("schema_version",), top["schema_version"], minimum=1, maximum=SCHEMA_VERSION)
        status = rd.choice(("status",), top["status"], ("proved", "not-proved"))
        dm = rd.mapping(("design",), top["design"], keys=("rules_yaml", "sha256"), required=())
        text = rd.string(("design", "rules_yaml"), dm.get("rules_yaml"))
        digest = rd.string(("design", "sha256"), dm.get("sha256"))
        if design_digest(text) != digest:
            raise rd.fail(
                ("design", "sha256"),
                "the digest is not that of design.rules_yaml",
                "the SHA-256 of the embedded design",
            )
        fkeys = ("kind", "distance", "pieces", "theorem", "envelope")
        force = rd.mapping(("force",), top["force"], keys=fkeys, required=fkeys[:3])
        kind = rd.choice(("force", "kind"), force.get("kind"), ("exact", "lower-envelope"))
        rows = read_list(rd, ("force", "pieces"), force["pieces"], expected="a list of pieces")
        pieces = []
        for i, row in enumerate(rows):
            lo, hi, p, q, r, s = read_q_list(rd, ("force", "pieces", i), row, length=6)
            pieces.append((lo, hi, p, q, r, s))
        envelope = None
        if kind == "lower-envelope":
            envelope = LowerEnvelope.from_dict(
                force.get("envelope"), reader=rd, path=("force", "envelope")
            )
        sm = rd.mapping(("statements",), top["statements"], keys=_STATEMENTS, required=_STATEMENTS)

        def body(name: str) -> Mapping[str, Any]:
            value = sm[name]
            extra = ("start",) if name == "eventual" else ()
            want = ("theorem", "assumptions", "certificate", *extra)
            m = rd.mapping(("statements", name), value, keys=want, required=want)
            rd.string(("statements", name, "theorem"), m["theorem"])
            read_list(rd, ("statements", name, "assumptions"), m["assumptions"])
            return m

        def optional(name: str) -> Mapping[str, Any] | None:
            return None if sm[name] is None else body(name)

        def path(name: str) -> tuple[str, ...]:
            return ("statements", name, "certificate")

        radius = body("radius")
        entry = optional("entry")
        vb = body("vbound")
        ev = body("eventual")
        eq = optional("equilibria")
        start = rd.choice(("statements", "eventual", "start"), ev["start"], ("radius", "vbound"))
        return cls(
            status="proved" if status == "proved" else "not-proved",
            design=text,
            robots=rd.integer(("robots",), top["robots"], minimum=2),
            dim=rd.integer(("dim",), top["dim"], minimum=1, maximum=3),
            radius=RadiusCertificate.from_dict(
                radius["certificate"], reader=rd, path=path("radius")
            ),
            entry=None
            if entry is None
            else RadiusCertificate.from_dict(entry["certificate"], reader=rd, path=path("entry")),
            vbound=VdotBound.from_dict(vb["certificate"], reader=rd, path=path("vbound")),
            eventual=EventualCertificate.from_dict(
                ev["certificate"], reader=rd, path=path("eventual")
            ),
            eventual_start="radius" if start == "radius" else "vbound",
            pieces=tuple(pieces),
            distance=read_q(rd, ("force", "distance"), force["distance"]),
            equilibria=None
            if eq is None
            else CutBalanceCertificate.from_dict(
                eq["certificate"], reader=rd, path=path("equilibria")
            ),
            envelope=envelope,
        )
