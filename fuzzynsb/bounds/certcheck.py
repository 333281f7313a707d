r"""Re-check a certificate file in exact arithmetic, running no search (``fuzzynsb check``).

:func:`check_file` takes a :class:`~fuzzynsb.bounds.certfile.CertificateFile` and the design it
is about, and re-checks every proved statement with the exact checkers of
:mod:`fuzzynsb.bounds`: the lower envelope (:func:`~fuzzynsb.fuzzy.envelope.envelope_failures`),
the radius and entry certificates (:func:`~fuzzynsb.bounds.check.explain_certificate`), the
V-based statement (recomputed exactly by :func:`~fuzzynsb.bounds.vbound.vdot_sum_sq_bound`:
a closed form, no search), the eventual bootstrap
(:func:`~fuzzynsb.bounds.eventual.explain_eventual`) and the bound over equilibria
(:func:`~fuzzynsb.bounds.cutbalance.explain_cut_balance`, each cell by
:func:`~fuzzynsb.bounds.cutbalance.cell_failures`). Each checker validates the force itself
(:func:`~fuzzynsb.bounds.certificate.usable_pieces`). The verdict of each statement names its
failed conditions; a statement the file does not claim (``not-proved``) is reported as such.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from fuzzynsb.bounds.certfile import CertificateFile
from fuzzynsb.bounds.certificate import ExactForce, RadiusCertificate, usable_pieces
from fuzzynsb.bounds.check import explain_certificate
from fuzzynsb.bounds.cutbalance import cell_failures, explain_cut_balance
from fuzzynsb.bounds.eventual import Start, explain_eventual
from fuzzynsb.bounds.vbound import VdotBound, vdot_sum_sq_bound
from fuzzynsb.fuzzy.design import Design
from fuzzynsb.fuzzy.envelope import envelope_failures

__all__ = ["FileCheck", "Verdict", "check_file"]


@dataclass(frozen=True)
class Verdict:
    """One statement's verdict.

    Attributes
    ----------
    statement:
        ``force``, ``radius``, ``entry``, ``vbound``, ``eventual`` or ``equilibria``.
    status:
        ``"valid"`` (every condition holds), ``"invalid"`` or ``"not-claimed"`` (the file
        does not claim it: absent or not proved).
    failures:
        The failed conditions, the first one first (empty unless invalid).
    """

    statement: str
    status: Literal["valid", "invalid", "not-claimed"]
    failures: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {"statement": self.statement, "status": self.status, "failures": list(self.failures)}


@dataclass(frozen=True)
class FileCheck:
    """The verdicts of every statement of one file.

    Attributes
    ----------
    status:
        ``"valid"`` when no statement is invalid and at least one is valid, else ``"invalid"``.
    verdicts:
        One per statement, in the order of the file.
    """

    status: Literal["valid", "invalid"]
    verdicts: tuple[Verdict, ...]

    @property
    def first_failure(self) -> str | None:
        """``statement: condition`` of the first failed condition, or ``None``."""
        for v in self.verdicts:
            if v.status == "invalid":
                return f"{v.statement}: {v.failures[0]}"
        if not any(v.status == "valid" for v in self.verdicts):
            return "the file claims no proved statement"
        return None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form (``fuzzynsb check --json``)."""
        return {
            "status": self.status,
            "first_failure": self.first_failure,
            "statements": [v.to_dict() for v in self.verdicts],
        }


def _verdict(name: str, claimed: bool, failures: tuple[str, ...]) -> Verdict:
    if not claimed:
        return Verdict(name, "not-claimed")
    return Verdict(name, "invalid", failures) if failures else Verdict(name, "valid")


def _vbound_failures(vb: VdotBound, force: ExactForce, robots: int) -> tuple[str, ...]:
    if vb.robots != robots:
        return (f"robots: {vb.robots}, the file is about N = {robots}",)
    again = vdot_sum_sq_bound(force, robots)
    if again.status != "proved" or again.bound_sum_sq != vb.bound_sum_sq:
        return (f"B: {vb.bound_sum_sq} is not the exact recomputation {again.bound_sum_sq}",)
    if (again.c, again.k1) != (vb.c, vb.k1):
        return ("c, k1: not those of the exact recomputation",)
    return ()


def check_file(cf: CertificateFile, design: Design) -> FileCheck:
    """Re-check every statement of ``cf`` for ``design`` (the caller matched their digests).

    Returns
    -------
    FileCheck
        Per statement: valid, invalid (with the failed conditions) or not claimed.
    """
    verdicts: list[Verdict] = []
    force: ExactForce = design
    if cf.envelope is not None:
        bad = envelope_failures(cf.envelope, design)
        verdicts.append(_verdict("force", True, tuple(f"lower envelope: {b}" for b in sorted(bad))))
        force = cf.envelope
    usable = usable_pieces(force)
    if isinstance(usable, str):
        verdicts.append(Verdict("force", "invalid", (usable,)))
    else:
        stored = tuple((p.lo, p.hi, p.p, p.q, p.r, p.s) for p in usable[0])
        if stored != cf.pieces or usable[1] != cf.distance:
            verdicts.append(Verdict("force", "invalid", ("the stored pieces are not F's",)))
    if any(v.status == "invalid" for v in verdicts):
        return FileCheck("invalid", tuple(verdicts))

    def radius_failures(cert: RadiusCertificate) -> tuple[str, ...]:
        if cert.robots != cf.robots or cert.dim != cf.dim:
            return (f"size: N = {cert.robots}, dim = {cert.dim} (file: {cf.robots}, {cf.dim})",)
        return explain_certificate(cert, force)

    rad = cf.radius
    rad_v = _verdict("radius", rad.status == "proved", radius_failures(rad))
    verdicts.append(rad_v)
    entry = cf.entry
    claimed = entry is not None and entry.status == "proved"
    verdicts.append(_verdict("entry", claimed, radius_failures(entry) if claimed and entry else ()))
    vb = cf.vbound
    vb_fail = _vbound_failures(vb, force, cf.robots) if vb.status == "proved" else ()
    vb_v = _verdict("vbound", vb.status == "proved", vb_fail)
    verdicts.append(vb_v)
    ev = cf.eventual
    start: Start = rad if cf.eventual_start == "radius" else vb
    start_v = rad_v if cf.eventual_start == "radius" else vb_v
    ev_fail: tuple[str, ...] = ()
    if ev.status == "proved":
        ev_fail = tuple(explain_eventual(ev, force, start))
        if ev.robots != cf.robots:
            ev_fail = (f"robots: {ev.robots} (file: {cf.robots})", *ev_fail)
        if start_v.status != "valid":
            ev_fail = (f"start: the {cf.eventual_start} statement it starts from is not valid",)
    verdicts.append(_verdict("eventual", ev.status == "proved", ev_fail))
    eq = cf.equilibria
    if eq is not None and eq.status == "proved":
        eq_fail = tuple(explain_cut_balance(eq, force, start, ev))
        if eq.robots != cf.robots or eq.line != (cf.dim == 1):
            eq_fail = (f"size: N = {eq.robots}, line = {eq.line} (file: dim {cf.dim})", *eq_fail)
        if eq_fail:
            eq_fail = (*_first_cells(eq_fail, cf, force), *eq_fail)
        verdicts.append(_verdict("equilibria", True, eq_fail))
    else:
        verdicts.append(Verdict("equilibria", "not-claimed"))
    ok = all(v.status != "invalid" for v in verdicts) and any(v.status == "valid" for v in verdicts)
    return FileCheck("valid" if ok else "invalid", tuple(verdicts))


def _first_cells(failures: tuple[str, ...], cf: CertificateFile, force: ExactForce) -> list[str]:
    """The first cell of the bound over equilibria that fails, named with its conditions."""
    eq = cf.equilibria
    if eq is None or not any(f in failures for f in _CELL_CONDITIONS):
        return []
    for k, cell in enumerate(eq.cells):
        bad = cell_failures(cell, force, eq.robots, line=eq.line)
        if bad:
            return [f"cell {k} [{cell.r_lo}, {cell.r_hi}]: {', '.join(sorted(bad))}"]
    return []


_CELL_CONDITIONS = (
    "band",
    "cell-shape",
    "cell-size",
    "dominance",
    "enumeration",
    "lambda-sign",
    "margin-sign",
    "tau-sign",
)
