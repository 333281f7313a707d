"""A validated design (:class:`RuleSpec`, its :class:`Variable` s) and its writer.

:func:`fuzzynsb.fuzzy.rules.parse_rules` builds a :class:`RuleSpec`; :func:`spec_to_dict` and
:func:`spec_to_yaml` turn one back into the structure of ``rules.yaml``, exact numbers kept, so
that parsing the result gives the same spec again.

Examples
--------
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> spec = partition_spec([-10, 0, 10], [-1, "1/3", 1], distance=10)
>>> spec_to_dict(spec)["partition"]
{'u': [-10, 0, 10], 'a': [-1, '1/3', 1]}
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal

import yaml

from fuzzynsb.fuzzy.membership import Term
from fuzzynsb.io.yamldoc import KeyPath

__all__ = [
    "DEFAULT_INPUT_POINTS",
    "DEFAULT_OUTPUT_POINTS",
    "DEFUZZIFY_METHODS",
    "Defuzzify",
    "RuleSpec",
    "Variable",
    "input_knots",
    "spec_to_dict",
    "spec_to_yaml",
]

#: Defuzzification methods: eq. (3) of the paper, or scikit-fuzzy's Mamdani centroid.
DEFUZZIFY_METHODS = ("center-average", "centroid")
#: Default number of points of the discrete universes handed to scikit-fuzzy.
DEFAULT_INPUT_POINTS = 601
DEFAULT_OUTPUT_POINTS = 201

Defuzzify = Literal["center-average", "centroid"]


@dataclass(frozen=True)
class Variable:
    """A fuzzy variable: universe, discretisation for scikit-fuzzy, and its sets."""

    universe: tuple[float, float]
    universe_exact: tuple[Fraction, Fraction]
    terms: tuple[Term, ...]
    points: int

    def term(self, name: str) -> Term:
        """The term called ``name`` (``KeyError`` if absent)."""
        for t in self.terms:
            if t.name == name:
                return t
        raise KeyError(name)

    @property
    def names(self) -> tuple[str, ...]:
        """Term names in file order."""
        return tuple(t.name for t in self.terms)


@dataclass(frozen=True)
class RuleSpec:
    """A validated design file.

    Attributes
    ----------
    distance, distance_exact:
        Desired inter-robot distance ``d = σ_s*`` (float and exact).
    defuzzify:
        ``"center-average"`` (paper eq. 3) or ``"centroid"`` (scikit-fuzzy's engine).
    input, output:
        The two variables. Input terms are in increasing order of their peak.
    rules:
        ``(input term, output term)`` pairs, one per input term, in input-term order.
    form:
        ``"terms"`` (full form) or ``"partition"`` (shorthand).
    partition:
        For the shorthand, the exact breakpoints ``u`` and centres ``a`` as written.
    optimize:
        The raw ``optimize:`` section (validated by :mod:`fuzzynsb.optimize.options`), or
        ``None``.
    warnings:
        Non-fatal remarks (unused output sets, ...).
    source:
        File the spec came from, if any.
    lines:
        1-based line of each key path of the file (for errors found later, such as in the
        ``optimize:`` section).
    """

    distance: float
    distance_exact: Fraction
    defuzzify: Defuzzify
    input: Variable
    output: Variable
    rules: tuple[tuple[str, str], ...]
    form: Literal["terms", "partition"] = "terms"
    partition: tuple[tuple[Fraction, ...], tuple[Fraction, ...]] | None = None
    optimize: Mapping[str, Any] | None = None
    description: str | None = None
    warnings: tuple[str, ...] = ()
    source: Path | None = None
    lines: Mapping[KeyPath, int] = field(default_factory=dict, repr=False, compare=False)

    @property
    def nf(self) -> int:
        """``Nf``: the input has ``2*Nf + 1`` sets."""
        return (len(self.input.terms) - 1) // 2

    def consequent(self, input_term: str) -> Term:
        """Output term that the rule of ``input_term`` fires."""
        for a, b in self.rules:
            if a == input_term:
                return self.output.term(b)
        raise KeyError(input_term)

    @property
    def centers_exact(self) -> tuple[Fraction, ...]:
        """Centres ``a_k`` of the consequents of ``B_1 .. B_{2Nf+1}``, exactly."""
        return tuple(self.consequent(t.name).peak_exact for t in self.input.terms)

    @property
    def peaks_exact(self) -> tuple[Fraction, ...]:
        """Peaks ``u_k`` of the input sets, exactly."""
        return tuple(t.peak_exact for t in self.input.terms)


def input_knots(variable: Variable, *extra: Fraction) -> list[Fraction]:
    """Sorted breakpoints of the piecewise-linear sets of ``variable`` inside its universe.

    The universe ends and any ``extra`` points inside it are included. Between consecutive
    knots every piecewise-linear membership is affine.
    """
    lo, hi = variable.universe_exact
    pts = {lo, hi, *extra}
    for t in variable.terms:
        if t.piecewise_linear:
            pts.update(t.exact)
    return sorted(x for x in pts if lo <= x <= hi)


# --------------------------------------------------------------------------- writing


def _yaml_number(x: Fraction) -> float | int | str:
    if x.denominator == 1:
        return int(x)
    f = float(x)
    if Fraction(repr(f)) == x:
        return f
    return f"{x.numerator}/{x.denominator}"


def spec_to_dict(spec: RuleSpec) -> dict[str, Any]:
    """A plain mapping that :func:`~fuzzynsb.fuzzy.rules.parse_rules` turns back into ``spec``.

    Exact numbers are kept: as integers, as floats whose shortest text is the number, or as
    rational strings such as ``"1/3"``.
    """
    out: dict[str, Any] = {}
    if spec.description is not None:
        out["description"] = spec.description
    out["distance"] = _yaml_number(spec.distance_exact)
    out["defuzzify"] = spec.defuzzify
    if spec.form == "partition" and spec.partition is not None:
        u, a = spec.partition
        part: dict[str, Any] = {
            "u": [_yaml_number(x) for x in u],
            "a": [_yaml_number(x) for x in a],
        }
        if spec.input.points != DEFAULT_INPUT_POINTS:
            part["input_points"] = spec.input.points
        if spec.output.points != DEFAULT_OUTPUT_POINTS:
            part["output_points"] = spec.output.points
        out["partition"] = part
    else:
        for key, var in (("input", spec.input), ("output", spec.output)):
            out[key] = {
                "universe": [_yaml_number(x) for x in var.universe_exact],
                "points": var.points,
                "terms": {
                    t.name: [t.shape, *(_yaml_number(x) for x in t.exact)] for t in var.terms
                },
            }
        out["rules"] = [list(r) for r in spec.rules]
    if spec.optimize is not None:
        out["optimize"] = dict(spec.optimize)
    return out


class _Dumper(yaml.SafeDumper):
    """Flow style (``[trimf, -1, 0, 1]``) for lists of scalars, block style otherwise."""


def _represent_list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    flow = all(not isinstance(x, (list, dict)) for x in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


_Dumper.add_representer(list, _represent_list)


def spec_to_yaml(spec: RuleSpec) -> str:
    """Render ``spec`` as ``rules.yaml`` text (round-trips through ``parse_rules``)."""
    return yaml.dump(spec_to_dict(spec), Dumper=_Dumper, sort_keys=False, allow_unicode=True)
