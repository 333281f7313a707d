"""What every reader fills in: a draft of the design, and its one way into a ``RuleSpec``.

Each reader (:mod:`~fuzzynsb.formats.fis`, :mod:`~fuzzynsb.formats.fcl`,
:mod:`~fuzzynsb.formats.fll`, :mod:`~fuzzynsb.formats.skfuzzy`) turns its input into a
:class:`Draft` -- variables, terms, rules and the defuzzification, every item with the line it
came from -- and :func:`draft_to_spec` hands it to :func:`fuzzynsb.fuzzy.rules.parse_rules` as
the structure of ``rules.yaml``, so the design is validated by the same code as a YAML file and
its errors name the line of the original file. Constant (singleton) outputs become triangles
peaking at the constant: eq. (3) uses only the peak.

Examples
--------
>>> from pathlib import Path
>>> parse_number("-0.25", source=None, line=3, construct="[Rules]")
Fraction(-1, 4)
>>> parse_number("1/3", source=Path("a.fis"), line=3, construct="[Rules]")
Traceback (most recent call last):
...
fuzzynsb.errors.RuleFileError: a.fis:3: [Rules]: '1/3' is not a number (expected a finite number)
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal

from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats.metadata import Metadata
from fuzzynsb.fuzzy.membership import SHAPES
from fuzzynsb.fuzzy.rules import parse_rules
from fuzzynsb.fuzzy.spec import RuleSpec
from fuzzynsb.io.limits import MAX_MAGNITUDE
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument

__all__ = [
    "MAX_QUOTE",
    "PARAM_COUNT",
    "PLACEHOLDER_NAME",
    "Draft",
    "DraftShape",
    "DraftTerm",
    "DraftVariable",
    "draft_to_spec",
    "fail",
    "parse_number",
]

DraftShape = Literal["trimf", "trapmf", "gaussmf", "constant"]

#: Number of parameters of each draft shape (fuzzynsb's order: scikit-fuzzy's).
PARAM_COUNT: dict[str, int] = {**{k: len(v) for k, v in SHAPES.items()}, "constant": 1}

#: The system name a writer gives a design without a description (read back as none).
PLACEHOLDER_NAME = "fuzzynsb"


#: Longest text of a reader's message (what a hostile file puts in it is cut, then escaped).
MAX_QUOTE = 200
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


def _short(text: str) -> str:
    if len(text) > MAX_QUOTE:
        text = text[: MAX_QUOTE - 3] + "..."
    return _CONTROL.sub(lambda m: f"\\x{ord(m.group()):02x}", text)


def fail(
    source: Path | None, line: int | None, construct: str, message: str, expected: str
) -> RuleFileError:
    """The error (to ``raise``) for ``construct`` at ``line`` of ``source``.

    Each part is cut to :data:`MAX_QUOTE` characters and its control characters escaped, so
    one error stays one short line whatever the file holds.
    """
    return RuleFileError(
        _short(message),
        file=source,
        line=line,
        key=_short(construct),
        expected=_short(expected),
    )


def parse_number(text: str, *, source: Path | None, line: int | None, construct: str) -> Fraction:
    """The finite number written ``text`` (``1``, ``-0.25``, ``1e-3``), exactly.

    Refused where it is written: not a number, or beyond :data:`~fuzzynsb.io.limits.MAX_MAGNITUDE`
    (so the error names the term that holds it, not one computed from it).
    """
    t = text.strip()
    try:
        if re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d{1,3})?", t) is None:
            raise ValueError(t)
        x = Fraction(t)
    except ValueError:
        raise fail(
            source, line, construct, f"{text.strip()!r} is not a number", "a finite number"
        ) from None
    if abs(x) > MAX_MAGNITUDE:
        raise fail(
            source,
            line,
            construct,
            f"{t[:40]!r} is beyond +-{MAX_MAGNITUDE:.0e}",
            f"a number of magnitude at most {MAX_MAGNITUDE:.0e}",
        )
    return x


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
    if d is None and draft.meta.bad_distance is not None:
        raise fail(
            draft.source,
            None,
            "distance",
            f"the comment's distance={draft.meta.bad_distance!r} is not a finite number > 0",
            "a 'fuzzynsb: distance=D' comment with a number D > 0, or --distance D",
        )
    if d is None:
        raise fail(
            draft.source,
            None,
            "distance",
            "the format has no desired distance d and the file gives none",
            "--distance D (a scenario's distance: key; a 'fuzzynsb: distance=D' comment)",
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
