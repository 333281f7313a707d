r"""The farthest-robot certificate: its data, the theorem it instantiates, the force it is about.

A :class:`RadiusCertificate` is a cover of :math:`[R^*, \infty)` by radius cells
(:class:`CertCell`), each with a supporting line :math:`\ell_R(t) = \alpha + \kappa t/R`.
For aggregation dynamics (eq. 8) with :math:`N \ge 2` robots and
:math:`R = \max_i \lVert e_i\rVert`, a cell :math:`[R_a, R_b]` (or the unbounded tail
:math:`[R_T, \infty)`) with rationals :math:`\alpha < 0 \le \kappa` is certified when,
writing :math:`F = F(s - d)`,

* (i) :math:`F(s-d) - \alpha - \kappa s/R_a > 0` for :math:`0 \le s \le 2R_a`;
* (ii) :math:`s F(s-d) - 2R_a\alpha - \kappa s^2/R_a > 0` for :math:`0 \le s \le 2R_a`
  (omitted in dimension 1, where :math:`t_j = s_j`);
* (iii) :math:`F(s-d) - \alpha - 2\kappa > 0` for :math:`2R_a \le s \le 2R_b`
  (for all :math:`s \ge 2R_T` in the tail, where :math:`F` is the constant
  :math:`F(\beta_b)` beyond :math:`\beta_b + d`: one closed-form inequality);
* (iv) :math:`\mu = (N-1)\alpha + N\kappa > 0`.

Then every farthest robot moves inward at speed at least :math:`\mu` whenever
:math:`R` lies in the cell; the proof is in ``docs/certificate.rst``. The certificate is found
by :func:`fuzzynsb.bounds.farthest.certify_radius` and checked by
:func:`fuzzynsb.bounds.check.check_certificate` (and, with sympy, by
:func:`fuzzynsb.bounds.recheck.recheck_certificate`).

This module also holds what a force must provide (:class:`ExactForce`) and the one place
where its pieces are validated (:func:`usable_pieces`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal, Protocol

from fuzzynsb.io.rational import read_list, read_q, read_q_or_none
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "THEOREM",
    "CertCell",
    "ExactForce",
    "PieceLike",
    "RadiusCertificate",
    "piece_value",
    "usable_pieces",
]

THEOREM = "farthest-robot supporting-line bound (docs/certificate.rst)"
"""Name of the theorem a proved :class:`RadiusCertificate` comes from."""


class PieceLike(Protocol):
    r"""One exact piece: :math:`F(u) = (p u + q)/(r u + s)` on :math:`[lo, hi]`."""

    @property
    def lo(self) -> Fraction: ...
    @property
    def hi(self) -> Fraction: ...
    @property
    def p(self) -> Fraction: ...
    @property
    def q(self) -> Fraction: ...
    @property
    def r(self) -> Fraction: ...
    @property
    def s(self) -> Fraction: ...


class ExactForce(Protocol):
    """What certification needs from a design (:class:`fuzzynsb.fuzzy.design.Design` satisfies it).

    ``pieces`` are contiguous and cover the input universe; outside it :math:`F` is constant
    (its value at the nearer end). ``None`` means no exact description is available.
    """

    @property
    def pieces(self) -> Sequence[PieceLike] | None: ...
    @property
    def distance_exact(self) -> Fraction: ...


@dataclass(frozen=True)
class CertCell:
    r"""One radius cell :math:`[R_a, R_b]` (``r_hi is None``: :math:`[R_a, \infty)`).

    Attributes
    ----------
    r_lo, r_hi:
        The radii covered.
    alpha, kappa:
        The supporting line :math:`\ell_R(t) = \alpha + \kappa t / R`.
    margin:
        :math:`\mu = (N-1)\alpha + N\kappa`: for every configuration whose largest radius
        :math:`R` lies in the cell, every farthest robot moves inward at speed
        :math:`\ge \mu`.
    """

    r_lo: Fraction
    r_hi: Fraction | None
    alpha: Fraction
    kappa: Fraction
    margin: Fraction

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form, exact values as strings."""
        return {
            "r_lo": str(self.r_lo),
            "r_hi": None if self.r_hi is None else str(self.r_hi),
            "alpha": str(self.alpha),
            "kappa": str(self.kappa),
            "margin": str(self.margin),
            "margin_float": float(self.margin),
        }

    @classmethod
    def from_dict(
        cls, data: object, *, reader: Reader | None = None, path: KeyPath = ()
    ) -> CertCell:
        """The cell :meth:`to_dict` wrote (errors name ``path`` through ``reader``)."""
        rd = reader or Reader()
        m = rd.mapping(path, data, keys=_CELL_KEYS, required=_CELL_KEYS[:-1])
        return cls(
            r_lo=read_q(rd, (*path, "r_lo"), m["r_lo"]),
            r_hi=read_q_or_none(rd, (*path, "r_hi"), m["r_hi"]),
            alpha=read_q(rd, (*path, "alpha"), m["alpha"]),
            kappa=read_q(rd, (*path, "kappa"), m["kappa"]),
            margin=read_q(rd, (*path, "margin"), m["margin"]),
        )


_CELL_KEYS = ("r_lo", "r_hi", "alpha", "kappa", "margin", "margin_float")
_CERT_KEYS = (
    "status",
    "bound",
    "bound_exact",
    "theorem",
    "reason",
    "robots",
    "dim",
    "cells",
    "tail_from",
    "checked",
    "inward_speed",
    "notes_tail",
)


@dataclass(frozen=True)
class RadiusCertificate:
    """Result of :func:`fuzzynsb.bounds.farthest.certify_radius`.

    Attributes
    ----------
    status:
        ``"proved"`` only if every inequality was checked exactly and the independent
        re-check (:func:`fuzzynsb.bounds.check.check_certificate`) passed.
    bound:
        :attr:`bound_exact` rounded up to a float (``None`` if not proved).
    bound_exact:
        The rational :math:`R^*` proved: largest radius eventually, see module docstring.
    theorem:
        Name of the theorem used.
    reason:
        Why not proved, or a one-line summary.
    robots, dim:
        :math:`N` and the dimension the statement is made for (any dimension ``>= 2`` gives
        the same certificate; ``dim == 1`` uses the sharper one-dimensional geometry).
    cells:
        The cover of :math:`[R^*, \\infty)`, the last cell unbounded.
    tail_from:
        :math:`R_T`, start of the unbounded tail cell.
    checked:
        Whether :func:`fuzzynsb.bounds.check.check_certificate` passed.
    inward_speed:
        :math:`\\min` of the cell margins: certified inward speed of a farthest robot.
    closed_form_tail:
        The closed-form tail radius of
        :func:`~fuzzynsb.bounds.farthest.closed_form_tail_radius` (for comparison; JSON key
        ``notes_tail``), ``None`` when :math:`N/(N-1) \\le 2\\rho`.
    """

    status: Literal["proved", "not-proved"]
    bound: float | None
    bound_exact: Fraction | None
    theorem: str
    reason: str
    robots: int
    dim: int
    cells: tuple[CertCell, ...] = ()
    tail_from: Fraction | None = None
    checked: bool = False
    inward_speed: Fraction | None = None
    closed_form_tail: Fraction | None = None
    extra: dict[str, float] = field(default_factory=dict, compare=False)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready and lossless (exact values as strings like ``"123/4"``; :meth:`from_dict`
        reads it back; the float keys of ``extra`` are measurements, outside equality)."""

        def q(x: Fraction | None) -> str | None:
            return None if x is None else str(x)

        return {
            "status": self.status,
            "bound": self.bound,
            "bound_exact": q(self.bound_exact),
            "theorem": self.theorem,
            "reason": self.reason,
            "robots": self.robots,
            "dim": self.dim,
            "cells": [c.to_dict() for c in self.cells],
            "tail_from": q(self.tail_from),
            "checked": self.checked,
            "inward_speed": q(self.inward_speed),
            "notes_tail": q(self.closed_form_tail),
            **{k: v for k, v in self.extra.items()},
        }

    @classmethod
    def from_dict(
        cls, data: object, *, reader: Reader | None = None, path: KeyPath = ()
    ) -> RadiusCertificate:
        """The certificate :meth:`to_dict` wrote; a malformed one raises ``reader.error``
        naming the key path (a plain :class:`~fuzzynsb.errors.InputError` without a reader).

        Examples
        --------
        >>> cell = CertCell(Fraction(30), None, Fraction(-11, 10), Fraction(1), Fraction(1, 10))
        >>> cert = RadiusCertificate("proved", 30.0, Fraction(30), "T", "", 10, 2, (cell,),
        ...                          Fraction(30))
        >>> RadiusCertificate.from_dict(cert.to_dict()) == cert
        True
        """
        rd = reader or Reader()
        m = rd.mapping(path, data, required=_CERT_KEYS)
        extra: dict[str, float] = {}
        for k, v in m.items():
            if k not in _CERT_KEYS:
                extra[str(k)] = float(rd.number((*path, str(k)), v))
        bound = m["bound"]
        status = rd.choice((*path, "status"), m["status"], ("proved", "not-proved"))
        checked = m["checked"]
        if not isinstance(checked, bool):
            raise rd.fail((*path, "checked"), f"got {checked!r}", "true or false")
        cells = read_list(rd, (*path, "cells"), m["cells"], expected="a list of cells")
        return cls(
            status="proved" if status == "proved" else "not-proved",
            bound=None if bound is None else float(rd.number((*path, "bound"), bound)),
            bound_exact=read_q_or_none(rd, (*path, "bound_exact"), m["bound_exact"]),
            theorem=rd.string((*path, "theorem"), m["theorem"]),
            reason=rd.string((*path, "reason"), m["reason"]),
            robots=rd.integer((*path, "robots"), m["robots"], minimum=2),
            dim=rd.integer((*path, "dim"), m["dim"], minimum=1, maximum=3),
            cells=tuple(
                CertCell.from_dict(c, reader=rd, path=(*path, "cells", i))
                for i, c in enumerate(cells)
            ),
            tail_from=read_q_or_none(rd, (*path, "tail_from"), m["tail_from"]),
            checked=checked,
            inward_speed=read_q_or_none(rd, (*path, "inward_speed"), m["inward_speed"]),
            closed_form_tail=read_q_or_none(rd, (*path, "notes_tail"), m["notes_tail"]),
            extra=extra,
        )


def piece_value(pc: PieceLike, u: Fraction) -> Fraction:
    """:math:`F(u) = (p u + q)/(r u + s)` on the piece ``pc``."""
    return (pc.p * u + pc.q) / (pc.r * u + pc.s)


def usable_pieces(force: ExactForce) -> tuple[Sequence[PieceLike], Fraction] | str:
    """The pieces and :math:`d` of ``force``, or the reason they cannot be certified.

    The pieces must be non-empty, each with ``lo < hi`` and a positive denominator at both
    ends, contiguous (``hi`` of one is ``lo`` of the next) and continuous across (adjacent
    pieces agree at the shared end: the proof in ``docs/certificate.rst`` needs a continuous
    :math:`F`), and :math:`d > 0`.

    Examples
    --------
    >>> from fuzzynsb.fuzzy.design import Piece
    >>> class Jump:
    ...     distance_exact = Fraction(10)
    ...     pieces = (Piece(Fraction(-10), Fraction(0), Fraction(0), Fraction(-1), Fraction(0),
    ...                     Fraction(1)),
    ...               Piece(Fraction(0), Fraction(50), Fraction(0), Fraction(1), Fraction(0),
    ...                     Fraction(1)))
    >>> usable_pieces(Jump())
    'F is not continuous where pieces 0 and 1 meet (u = 0): -1 != 1'
    """
    pieces = force.pieces
    if pieces is None:
        return "the force has no exact piecewise description (pieces is None)"
    if len(pieces) == 0:
        return "the force has no pieces"
    d = Fraction(force.distance_exact)
    if d <= 0:
        return f"distance d = {d} is not positive"
    for k, pc in enumerate(pieces):
        if not pc.lo < pc.hi:
            return f"piece {k} has lo >= hi"
        if k and pieces[k - 1].hi != pc.lo:
            return f"pieces {k - 1} and {k} are not contiguous"
        if pc.r * pc.lo + pc.s <= 0 or pc.r * pc.hi + pc.s <= 0:
            return f"piece {k} has a non-positive denominator"
        if k:
            prev = pieces[k - 1]
            left, right = piece_value(prev, prev.hi), piece_value(pc, pc.lo)
            if left != right:
                return (
                    f"F is not continuous where pieces {k - 1} and {k} meet "
                    f"(u = {pc.lo}): {left} != {right}"
                )
    return pieces, d
