r"""Design transforms: a design rewritten with scaled numbers or new output centres.

Both transforms rewrite the rule specification (:class:`~fuzzynsb.fuzzy.spec.RuleSpec`) and
parse it back with :func:`~fuzzynsb.fuzzy.rules.parse_rules`, so the result passes every check
a rules file passes and keeps its numbers exact.

* :func:`scale_design` multiplies every input number by :math:`c = \sigma_s^*/d` (and, by
  default, every output number too): :math:`F_c(u) = c\,F(u/c)`, the geometrically similar
  design (``docs/reproduce.rst``).
* :func:`with_centers` gives the output sets new centres (the input sets are kept), the
  decision variables of :mod:`fuzzynsb.optimize`.

Examples
--------
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> from fuzzynsb.fuzzy.design import build_design
>>> base = build_design(partition_spec([-10, 0, 10], [-1, 0, 1], distance=10))
>>> d30 = scale_design(base, 30)
>>> d30.distance, d30.peaks, d30.centers
(30.0, (-30.0, 0.0, 30.0), (-3.0, 0.0, 3.0))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from fuzzynsb.errors import InputError, OptimizationError
from fuzzynsb.fuzzy.design import Design, build_design
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.spec import RuleSpec, spec_to_dict

__all__ = ["scale_design", "with_centers"]

_ONE = Fraction(1)


def _rewrite(
    spec: RuleSpec,
    *,
    c: Fraction = _ONE,
    oc: Fraction = _ONE,
    centers: Sequence[Fraction] | None = None,
    description: str | None = None,
    source: Path | None = None,
    keep_options: bool = True,
) -> RuleSpec:
    r"""``spec`` with inputs scaled by ``c``, outputs by ``oc``, then output centres set.

    Every input number (and :math:`d`) is multiplied by ``c``, every output number by ``oc``.
    With ``centers`` (one per input set) the output sets are then *translated* so that each
    centre (peak, plateau middle or mean) lands on the centre given for the rules that fire
    it; shapes and widths are kept and the output universe is widened if a centre would
    leave it. The partition shorthand simply gets the new ``a`` list.
    """
    data = spec_to_dict(spec)
    if description is not None:
        data["description"] = description
    if not keep_options:
        data.pop("optimize", None)
    data["distance"] = spec.distance_exact * c
    if spec.form == "partition" and spec.partition is not None:
        u, a = spec.partition
        data["partition"]["u"] = [x * c for x in u]
        data["partition"]["a"] = list(centers) if centers is not None else [x * oc for x in a]
        return parse_rules(data, source=source)
    data["input"]["universe"] = [x * c for x in spec.input.universe_exact]
    data["input"]["terms"] = {
        t.name: [t.shape, *(x * c for x in t.exact)] for t in spec.input.terms
    }
    target: dict[str, Fraction] = {}
    for t, centre in zip(spec.input.terms, centers or (), strict=False):
        name = spec.consequent(t.name).name
        if name in target and target[name] != centre:
            raise OptimizationError(
                f"rules sharing output set {name!r} were given different centres"
            )
        target[name] = centre
    terms: dict[str, list[Any]] = {}
    peaks: list[Fraction] = []
    for ot in spec.output.terms:
        peak = ot.peak_exact * oc
        delta = target[ot.name] - peak if ot.name in target else Fraction(0)
        params = [x * oc for x in ot.exact]
        if ot.shape == "gaussmf":
            params[0] += delta  # the mean moves, the width stays
        else:
            params = [x + delta for x in params]
        terms[ot.name] = [ot.shape, *params]
        peaks.append(peak + delta)
    lo, hi = (x * oc for x in spec.output.universe_exact)
    data["output"]["terms"] = terms
    data["output"]["universe"] = [min(lo, *peaks), max(hi, *peaks)]
    return parse_rules(data, source=source)


def _fraction(x: float | int | Fraction | str) -> Fraction:
    if isinstance(x, Fraction):
        return x
    if isinstance(x, float):
        if not math.isfinite(x):
            raise InputError(f"distance must be finite, got {x!r}", key="distance")
        return Fraction(repr(x))
    return Fraction(x)


def scale_design(
    design: Design, distance: float | int | Fraction | str, *, scale_output: bool = True
) -> Design:
    r"""The design scaled to the desired distance ``distance``.

    With :math:`c = \text{distance}/d`, every input number (universe, set parameters) is
    multiplied by :math:`c`; with ``scale_output`` (the default) every output number too, so
    :math:`F_c(u) = c\,F(u/c)` (the geometrically similar design, same slopes). With
    ``scale_output=False``, :math:`F_c(u) = F(u/c)` (same force range, slopes divided by
    :math:`c`). Both give the same trajectories up to a time scale (``docs/reproduce.rst``).
    The ``optimize:`` section of a rules file is dropped (its limits are in the old units).

    Parameters
    ----------
    design:
        Any design (:func:`fuzzynsb.fuzzy.design.load_design`).
    distance:
        The new :math:`\sigma_s^* > 0`.
    scale_output:
        Scale the output sets as well.

    Returns
    -------
    Design

    Raises
    ------
    InputError
        If ``distance`` is not a finite positive number.

    Examples
    --------
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> spec = partition_spec([-10, -5, 0, 10, 30], [-1, -0.5, 0, 0.4, 1], distance=10)
    >>> base = build_design(spec)
    >>> d = scale_design(base, 30, scale_output=False)
    >>> float(d.force(60.0)), float(base.force(20.0))
    (0.7, 0.7)
    """
    target = _fraction(distance)
    if target <= 0:
        raise InputError(f"distance must be positive, got {distance!r}", key="distance")
    c = target / design.spec.distance_exact
    if c == 1:
        return design
    spec = _rewrite(design.spec, c=c, oc=c if scale_output else _ONE, keep_options=False)
    return build_design(spec)


def with_centers(
    spec: RuleSpec, centers: Sequence[Fraction], *, note: str | None = None
) -> RuleSpec:
    """The design ``spec`` with new output centres (input sets unchanged).

    The partition shorthand gets the new ``a`` list. In the full form every output set is
    *translated* so that its centre (peak, plateau middle or mean) lands on the new centre of
    the rules that fire it; shapes and widths are kept, and the output universe is widened if
    a centre would leave it. Rules that share an output set must get equal centres.

    Parameters
    ----------
    spec:
        The design to change.
    centers:
        One centre per input set, in input-set order.
    note:
        Appended to the description in brackets (or the description, when there is none).

    Raises
    ------
    OptimizationError
        If the number of centres is wrong, or two rules sharing one output set are given
        different centres.

    Examples
    --------
    >>> from fractions import Fraction as Q
    >>> from fuzzynsb.fuzzy.rules import partition_spec
    >>> s = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
    >>> with_centers(s, [Q(-1, 2), Q(0), Q(2)]).centers_exact
    (Fraction(-1, 2), Fraction(0, 1), Fraction(2, 1))
    """
    cs = [Fraction(c) for c in centers]
    if len(cs) != len(spec.input.terms):
        raise OptimizationError(f"{len(cs)} centres for {len(spec.input.terms)} input sets")
    description = None
    if note is not None:
        description = f"{spec.description} [{note}]" if spec.description else note
    return _rewrite(spec, centers=cs, description=description, source=spec.source)
