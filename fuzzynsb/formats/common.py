"""What every format shares: a parsed draft of a design, and its one way into a ``RuleSpec``.

Each reader (:mod:`~fuzzynsb.formats.fis`, :mod:`~fuzzynsb.formats.fcl`,
:mod:`~fuzzynsb.formats.fll`) turns its text into a :class:`Draft` -- variables, terms, rules and
the defuzzification, every item with the line it came from -- and :func:`draft_to_spec` hands
it to :func:`fuzzynsb.fuzzy.rules.parse_rules` as the structure of ``rules.yaml``, so the
design is validated by the same code as a YAML file and its errors name the line of the
original file. The writers share :func:`number_text` and the metadata comment
(:func:`metadata_text`, :func:`read_metadata`) that carries what the formats have no place for:
the desired distance ``d``, the discretisation and the exact value of every number that no
finite decimal writes.

Examples
--------
>>> from fractions import Fraction
>>> number_text(Fraction(1, 4)), number_text(Fraction(-3)), number_text(Fraction(1, 3))
('0.25', '-3', '0.3333333333333333')
>>> meta = metadata_text(distance=Fraction(10), exact={"0.3333333333333333": Fraction(1, 3)})
>>> meta
'fuzzynsb: distance=10 exact=0.3333333333333333:1/3'
>>> read_metadata(meta).distance, read_metadata(meta).exact
(Fraction(10, 1), {'0.3333333333333333': Fraction(1, 3)})
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.spec import (
    DEFAULT_INPUT_POINTS,
    DEFAULT_OUTPUT_POINTS,
    RuleSpec,
)
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument

__all__ = [
    "PLACEHOLDER_NAME",
    "Draft",
    "DraftTerm",
    "DraftVariable",
    "Metadata",
    "collect_exact",
    "draft_to_spec",
    "fail",
    "metadata_text",
    "number_text",
    "parse_number",
    "read_metadata",
    "spec_numbers",
]

#: The shapes a draft term may have: fuzzynsb's own, and a constant (singleton) output.
DraftShape = Literal["trimf", "trapmf", "gaussmf", "constant"]

#: The system name a writer gives a design without a description (read back as none).
PLACEHOLDER_NAME = "fuzzynsb"

_META = re.compile(r"fuzzynsb:\s*(.*)$")


def fail(
    source: Path | None, line: int | None, construct: str, message: str, expected: str
) -> RuleFileError:
    """The error (to ``raise``) for ``construct`` at ``line`` of ``source``."""
    return RuleFileError(message, file=source, line=line, key=construct, expected=expected)


def parse_number(text: str, *, source: Path | None, line: int | None, construct: str) -> Fraction:
    """The finite number written ``text`` (``1``, ``-0.25``, ``1e-3``), exactly."""
    t = text.strip()
    try:
        if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d{1,3})?", t) is None:
            raise ValueError(t)
        return Fraction(t)
    except ValueError:
        raise fail(
            source, line, construct, f"{text.strip()!r} is not a number", "a finite number"
        ) from None


def number_text(x: Fraction) -> str:
    """The shortest decimal text of ``x`` as a float: exact when ``x`` is a short decimal."""
    if x.denominator == 1:
        return str(x.numerator)
    return repr(float(x))


def collect_exact(values: Iterable[Fraction]) -> dict[str, Fraction]:
    """The numbers among ``values`` that :func:`number_text` does not write exactly."""
    out: dict[str, Fraction] = {}
    for x in values:
        text = number_text(x)
        if Fraction(text) != x:
            out[text] = x
    return out


@dataclass(frozen=True)
class Metadata:
    """What the metadata comment carries (every field optional)."""

    distance: Fraction | None = None
    input_points: int | None = None
    output_points: int | None = None
    exact: dict[str, Fraction] = field(default_factory=dict)


def metadata_text(
    *,
    distance: Fraction,
    input_points: int = DEFAULT_INPUT_POINTS,
    output_points: int = DEFAULT_OUTPUT_POINTS,
    exact: dict[str, Fraction] | None = None,
) -> str:
    """The one-line comment body: ``fuzzynsb: distance=D``, then points and exact values.

    Non-default ``input_points=N`` / ``output_points=N``, and ``exact=TEXT:P/Q,...`` for the
    numbers written as a decimal ``TEXT`` that is not their exact value ``P/Q``.
    """
    parts = [
        f"distance={distance.numerator}"
        if distance.denominator == 1
        else f"distance={distance.numerator}/{distance.denominator}"
    ]
    if input_points != DEFAULT_INPUT_POINTS:
        parts.append(f"input_points={input_points}")
    if output_points != DEFAULT_OUTPUT_POINTS:
        parts.append(f"output_points={output_points}")
    if exact:
        parts.append(
            "exact=" + ",".join(f"{k}:{v.numerator}/{v.denominator}" for k, v in exact.items())
        )
    return "fuzzynsb: " + " ".join(parts)


def read_metadata(comment: str) -> Metadata:
    """Read a metadata comment body (anything else: empty :class:`Metadata`).

    A field that does not parse is ignored: the comment is a convenience, the file's own
    content is what counts.
    """
    m = _META.search(comment)
    if m is None:
        return Metadata()
    distance: Fraction | None = None
    points: dict[str, int] = {}
    exact: dict[str, Fraction] = {}
    for item in m.group(1).split():
        key, _, value = item.partition("=")
        try:
            if key == "distance":
                distance = Fraction(value)
            elif key in ("input_points", "output_points"):
                points[key] = int(value)
            elif key == "exact":
                for pair in value.split(","):
                    text, _, rational = pair.partition(":")
                    # only a rational whose float is the written decimal: a stale entry (the
                    # number was edited since) never applies
                    q = Fraction(rational)
                    if repr(float(q)) == text:
                        exact[text] = q
        except (ValueError, ZeroDivisionError):
            continue
    return Metadata(
        distance=distance if distance is not None and distance > 0 else None,
        input_points=points.get("input_points"),
        output_points=points.get("output_points"),
        exact=exact,
    )


# --------------------------------------------------------------------------- the draft


@dataclass
class DraftTerm:
    """One term as read: its name, shape, parameters as written, and line."""

    name: str
    shape: DraftShape
    params: tuple[str, ...]
    line: int | None


@dataclass
class DraftVariable:
    """One variable as read."""

    name: str
    universe: tuple[str, str] | None
    line: int | None
    terms: list[DraftTerm] = field(default_factory=list)


@dataclass
class Draft:
    """A design as read from a file, before validation.

    ``defuzzify`` is what the file's methods map to; ``distance`` the file's own value
    (from the metadata comment), if any.
    """

    source: Path | None
    input: DraftVariable
    output: DraftVariable
    rules: list[tuple[str, str, int | None]]
    defuzzify: Literal["center-average", "centroid"]
    description: str | None = None
    meta: Metadata = field(default_factory=Metadata)
    rules_line: int | None = None


def _exact(draft: Draft, text: str, line: int | None, construct: str) -> Fraction:
    x = parse_number(text, source=draft.source, line=line, construct=construct)
    return draft.meta.exact.get(text.strip(), x)


def _peak(shape: str, params: tuple[Fraction, ...]) -> Fraction:
    if shape == "trimf":
        return params[1]
    if shape == "trapmf":
        return (params[1] + params[2]) / 2
    return params[0]


def _singletons(values: list[Fraction]) -> list[tuple[Fraction, Fraction, Fraction]]:
    """Triangles standing for singleton outputs: only the peak enters eq. (3)."""
    distinct = sorted(set(values))
    spread = (distinct[-1] - distinct[0]) / (len(distinct) - 1) if len(distinct) > 1 else 1
    out = []
    for c in values:
        i = distinct.index(c)
        left = c - distinct[i - 1] if i > 0 else spread
        right = distinct[i + 1] - c if i + 1 < len(distinct) else spread
        out.append((c - left, c, c + right))
    return out


def _variable_data(
    draft: Draft, var: DraftVariable, key: str, lines: dict[KeyPath, int], points: int | None
) -> dict[str, Any]:
    construct = f"{key} {var.name}"
    if var.universe is None:
        raise fail(draft.source, var.line, construct, "no range", "a range [low, high]")
    universe = [_exact(draft, t, var.line, construct) for t in var.universe]
    if not var.terms:
        raise fail(draft.source, var.line, construct, "no terms", "at least one term")
    seen: set[str] = set()
    terms: list[tuple[Fraction, str, list[Any], int | None]] = []
    constants = [t for t in var.terms if t.shape == "constant"]
    if constants and len(constants) != len(var.terms):
        bad = next(t for t in var.terms if t.shape != "constant")
        raise fail(
            draft.source,
            bad.line,
            f"term {bad.name}",
            "constant and non-constant output terms mixed",
            "all output terms constant (zero-order Sugeno) or none",
        )
    if constants and draft.defuzzify != "center-average":
        raise fail(
            draft.source,
            constants[0].line,
            f"term {constants[0].name}",
            "a constant (singleton) term with centroid defuzzification",
            "constant outputs with weighted average (COGS, wtaver, WeightedAverage)",
        )
    values = [[_exact(draft, p, t.line, f"term {t.name}") for p in t.params] for t in var.terms]
    tri = _singletons([v[0] for v in values]) if constants else []
    for k, t in enumerate(var.terms):
        if t.name in seen:
            raise fail(
                draft.source,
                t.line,
                f"term {t.name}",
                f"duplicate term name {t.name!r}",
                "each term name once in a variable",
            )
        seen.add(t.name)
        if t.shape == "constant":
            shape, params = "trimf", list(tri[k])
        else:
            shape, params = t.shape, values[k]
        terms.append((_peak(shape, tuple(params)), t.name, [shape, *params], t.line))
    if key == "input":  # rules.yaml lists input sets by increasing peak; files need not
        terms.sort(key=lambda item: item[0])
    data: dict[str, Any] = {"universe": universe, "terms": {}}
    if points is not None:
        data["points"] = points
    if var.line is not None:
        lines[(key,)] = lines[(key, "universe")] = lines[(key, "terms")] = var.line
    for _, name, value, line in terms:
        data["terms"][name] = value
        if line is not None:
            lines[(key, "terms", name)] = line
    return data


def draft_to_spec(draft: Draft, *, distance: Fraction | None = None) -> RuleSpec:
    """Validate ``draft`` with the ``rules.yaml`` parser (``distance`` overrides the file's).

    Raises
    ------
    RuleFileError
        Naming the file, the line and the construct: no distance given nor in the file, or
        whatever :func:`~fuzzynsb.fuzzy.rules.parse_rules` refuses.
    """
    d = distance if distance is not None else draft.meta.distance
    if d is None:
        raise fail(
            draft.source,
            None,
            "distance",
            "the format has no desired distance d and the file gives none",
            "--distance D (or distance=D in a 'fuzzynsb:' comment)",
        )
    lines: dict[KeyPath, int] = {}
    inp = _variable_data(draft, draft.input, "input", lines, draft.meta.input_points)
    out = _variable_data(draft, draft.output, "output", lines, draft.meta.output_points)
    rules = []
    for i, (a, b, line) in enumerate(draft.rules):
        rules.append([a, b])
        if line is not None:
            lines[("rules", i)] = lines[("rules", i, 0)] = lines[("rules", i, 1)] = line
    if draft.rules_line is not None:
        lines[("rules",)] = draft.rules_line
    data: dict[str, Any] = {"distance": d, "defuzzify": draft.defuzzify}
    if draft.description and draft.description != PLACEHOLDER_NAME:
        data["description"] = draft.description
    data.update(input=inp, output=out, rules=rules)
    doc = YamlDocument(path=draft.source or Path("<string>"), data=data, lines=lines)
    return parse_rules(doc, source=draft.source)


def spec_numbers(spec: RuleSpec) -> list[Fraction]:
    """Every number a writer writes for ``spec``.

    The universes, the input sets, and the output sets (only their peaks for centre-average:
    the writers write singletons).
    """
    out: list[Fraction] = [*spec.input.universe_exact, *spec.output.universe_exact]
    for t in spec.input.terms:
        out.extend(t.exact)
    for t in spec.output.terms:
        out.extend([t.peak_exact] if spec.defuzzify == "center-average" else t.exact)
    return out
