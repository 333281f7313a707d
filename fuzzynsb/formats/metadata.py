"""The ``fuzzynsb:`` comment of a written file, and numbers written as text.

The formats have no place for the desired distance ``d``, the discretisation (``points``) or
the exact value of a number that no finite decimal writes (1/3): the writers put them in a
one-line comment (:func:`spec_metadata`), which the readers take back (:func:`read_metadata`).
An exact value applies only while the number in the file is still the decimal written for it,
so an edited number never gets a stale value.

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

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.spec import DEFAULT_INPUT_POINTS, DEFAULT_OUTPUT_POINTS, RuleSpec

__all__ = [
    "Metadata",
    "check_names",
    "collect_exact",
    "metadata_text",
    "number_text",
    "read_metadata",
    "spec_metadata",
    "spec_numbers",
]

_META = re.compile(r"fuzzynsb:\s*(.*)$")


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
    #: The text of a ``distance=`` item that is not a number > 0 (``nan``, ``-1``), if any.
    bad_distance: str | None = None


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
    given = re.search(r"(?:^|\s)distance=(\S*)", m.group(1))
    ok = distance is not None and distance > 0
    return Metadata(
        distance=distance if ok else None,
        bad_distance=None if ok or given is None else given.group(1),
        input_points=points.get("input_points"),
        output_points=points.get("output_points"),
        exact=exact,
    )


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


def spec_metadata(spec: RuleSpec) -> str:
    """The metadata comment body of ``spec`` (:func:`metadata_text` of what is written)."""
    return metadata_text(
        distance=spec.distance_exact,
        input_points=spec.input.points,
        output_points=spec.output.points,
        exact=collect_exact(spec_numbers(spec)),
    )


_NAME = re.compile(r"[A-Za-z_]\w*")


def check_names(spec: RuleSpec, fmt: str) -> None:
    """Raise if a term name of ``spec`` cannot be written in ``fmt`` (an identifier is needed).

    Raises
    ------
    RuleFileError
        Naming the term and the format.
    """
    for var in (spec.input, spec.output):
        for t in var.terms:
            if _NAME.fullmatch(t.name) is None:
                raise RuleFileError(
                    f"term name {t.name!r} cannot be written in {fmt}",
                    file=spec.source,
                    line=t.line,
                    key=t.name,
                    expected="term names that are identifiers (letters, digits, _)",
                )
