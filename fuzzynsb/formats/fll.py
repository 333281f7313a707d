"""fuzzylite's FuzzyLite Language (``.fll``): read and write.

Reads ``Engine:``, one ``InputVariable:`` and one ``OutputVariable:`` (``range``, ``term: NAME
Triangle a b c``, ``Trapezoid``, ``Gaussian mean sd``, ``Constant c``, ``defuzzifier``,
``aggregation``) and one ``RuleBlock:`` of ``rule: if u is A then f is B``. ``#`` starts a
comment. ``Constant`` outputs with ``defuzzifier: WeightedAverage`` are eq. (3) of the paper
(``center-average``, exactly); ``Centroid`` with ``aggregation: Maximum`` and ``implication:
Minimum`` is the Mamdani centroid (fuzzylite integrates it with its own resolution, so it
agrees with scikit-fuzzy's discrete centroid only approximately). See ``docs/formats-fll.rst``.

Examples
--------
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> spec = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
>>> text = fll_text(spec)
>>> [line for line in text.splitlines() if "term:" in line][:2]
['  term: B1 Triangle -10 -10 0', '  term: B2 Triangle -10 0 10']
>>> parse_fll(text).centers_exact == spec.centers_exact
True
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

from fuzzynsb.formats.draft import PARAM_COUNT, Draft, DraftTerm, DraftVariable, draft_to_spec, fail
from fuzzynsb.formats.metadata import check_names, number_text, read_metadata, spec_metadata
from fuzzynsb.fuzzy.spec import Defuzzify, RuleSpec

__all__ = ["FLL_SHAPES", "fll_draft", "fll_text", "parse_fll"]

#: fuzzylite terms read, with fuzzynsb's shape.
FLL_SHAPES = {
    "Triangle": "trimf",
    "Trapezoid": "trapmf",
    "Gaussian": "gaussmf",
    "Constant": "constant",
}
_SECTIONS = ("Engine", "InputVariable", "OutputVariable", "RuleBlock")
_HEDGES = ("any", "extremely", "not", "seldom", "somewhat", "very")


def _term(src: Path | None, value: str, line: int, is_input: bool) -> DraftTerm:
    parts = value.split()
    if len(parts) < 2:
        raise fail(src, line, "term", f"cannot read term {value!r}", "term: NAME Shape parameters")
    name, shape, params = parts[0], parts[1], parts[2:]
    construct = f"term {name}"
    if shape == "Linear":
        raise fail(
            src,
            line,
            construct,
            "a Linear output term (first-order Takagi-Sugeno)",
            "Constant outputs (zero-order)",
        )
    if shape not in FLL_SHAPES or (shape == "Constant" and is_input):
        allowed = "Triangle, Trapezoid, Gaussian" + ("" if is_input else " or Constant")
        raise fail(src, line, construct, f"unsupported membership shape {shape!r}", allowed)
    kind = FLL_SHAPES[shape]
    count = PARAM_COUNT[kind]
    if len(params) == count + 1 and kind != "constant":  # fuzzylite's optional height
        try:
            height = Fraction(params[-1])
        except ValueError:
            height = Fraction(-1)
        if height != 1:
            raise fail(src, line, construct, f"height {params[-1]}", "terms of height 1")
        params = params[:-1]
    if len(params) != count:
        raise fail(
            src, line, construct, f"{shape} with {len(params)} parameters", f"{count} parameters"
        )
    return DraftTerm(name, kind, tuple(params), line)  # type: ignore[arg-type]


def _rule(
    src: Path | None, value: str, line: int, inp: DraftVariable, out: DraftVariable
) -> tuple[str, str, int]:
    words = value.split()
    low = [w.lower() for w in words]
    construct = "rule"
    if "with" in low:
        k = low.index("with")
        w = words[k + 1] if k + 1 < len(words) else ""
        try:
            weight = Fraction(w)
        except ValueError:
            weight = Fraction(-1)
        if weight != 1:
            raise fail(src, line, construct, f"rule weight {w!r}", "rule weights of 1")
        words, low = words[:k], low[:k]
    for bad, what in (("or", "OR in a rule"), ("and", "AND in a rule (one condition per rule)")):
        if bad in low:
            raise fail(src, line, construct, what, "rule: if u is A then f is B")
    if len(low) > 2 and low[0] == "if" and low[2] == "is" and len(low) > 4 and low[3] in _HEDGES:
        raise fail(src, line, construct, f"the hedge {words[3]!r}", "no hedges")
    if len(words) != 8 or [low[i] for i in (0, 2, 4, 6)] != ["if", "is", "then", "is"]:
        raise fail(src, line, construct, f"cannot read {value!r}", "rule: if u is A then f is B")
    for v, var in ((words[1], inp), (words[5], out)):
        if v != var.name:
            raise fail(src, line, construct, f"unknown variable {v!r}", repr(var.name))
    return words[3], words[7], line


def fll_draft(text: str, *, source: str | Path | None = None) -> Draft:
    """Read FLL text into a :class:`~fuzzynsb.formats.draft.Draft` (no validation yet)."""
    src = Path(source) if source is not None else None
    meta = ""
    sections: list[tuple[str, str, int, list[tuple[str, str, int]]]] = []
    for no, raw in enumerate(text.splitlines(), start=1):
        line, hash_, comment = raw.partition("#")
        if hash_ and "fuzzynsb:" in comment:
            meta = comment
        line = line.strip()
        if not line:
            continue
        key, colon, value = line.partition(":")
        key, value = key.strip(), value.strip()
        if not colon:
            raise fail(src, no, "FLL", f"not a 'key: value' line: {line!r}", "key: value")
        if key in _SECTIONS:
            sections.append((key, value, no, []))
        elif not sections:
            raise fail(src, no, "FLL", f"{key!r} before any section", "Engine: NAME first")
        else:
            sections[-1][3].append((key, value, no))
    kinds = [s[0] for s in sections]
    for kind in ("InputVariable", "OutputVariable", "RuleBlock"):
        if kinds.count(kind) != 1:
            where = (
                sections[[i for i, k in enumerate(kinds) if k == kind][1]][2]
                if kinds.count(kind) > 1
                else None
            )
            raise fail(
                src,
                where,
                kind,
                f"{kinds.count(kind)} {kind} sections",
                f"exactly one {kind} (fuzzynsb designs are single-input single-output)",
            )
    variables: dict[str, DraftVariable] = {}
    settings: dict[str, dict[str, tuple[str, int]]] = {}
    rules: list[tuple[str, str, int | None]] = []
    rules_line: int | None = None
    description: str | None = None
    for kind, name, line0, body in sections:
        values: dict[str, tuple[str, int]] = {}
        for k, v, no in body:
            if k in ("term", "rule"):
                continue
            if k in values:
                raise fail(
                    src,
                    no,
                    f"{kind} {k}",
                    f"{k} given twice (first at line {values[k][1]})",
                    f"one {k}: line",
                )
            values[k] = (v, no)
        settings[kind] = values
        if values.get("enabled", ("true", 0))[0] != "true":
            what = "rule block" if kind == "RuleBlock" else "variable"
            raise fail(
                src,
                values["enabled"][1],
                f"{kind} enabled",
                f"a disabled {what} (fuzzylite computes nothing from it)",
                "enabled: true",
            )
        if kind == "Engine":
            description = values.get("description", (name, 0))[0] or name or None
        elif kind in ("InputVariable", "OutputVariable"):
            var = DraftVariable(name, None, line0)
            if "range" in values:
                bounds = values["range"][0].split()
                if len(bounds) != 2:
                    raise fail(
                        src,
                        values["range"][1],
                        f"{kind} range",
                        f"range: {values['range'][0]}",
                        "range: low high",
                    )
                var.universe = (bounds[0], bounds[1])
            var.terms = [
                _term(src, v, no, kind == "InputVariable") for k, v, no in body if k == "term"
            ]
            variables[kind] = var
    inp, out = variables["InputVariable"], variables["OutputVariable"]
    for kind, _, line0, body in sections:
        if kind == "RuleBlock":
            rules_line = line0
            rules = [_rule(src, v, no, inp, out) for k, v, no in body if k == "rule"]
    defuzzify = _methods(src, settings, out)
    return Draft(src, inp, out, rules, defuzzify, description, read_metadata(meta), rules_line)


def _methods(
    src: Path | None, settings: dict[str, dict[str, tuple[str, int]]], out: DraftVariable
) -> Defuzzify:
    ov, rb = settings["OutputVariable"], settings["RuleBlock"]
    defuzz, line = ov.get("defuzzifier", ("", out.line or 0))
    name = defuzz.split()[0] if defuzz.split() else ""
    if name == "WeightedAverage":
        if any(t.shape != "constant" for t in out.terms):
            bad = next(t for t in out.terms if t.shape != "constant")
            raise fail(
                src,
                bad.line,
                f"term {bad.name}",
                "a non-Constant term with WeightedAverage",
                "Constant output terms",
            )
        return "center-average"
    if name != "Centroid":
        raise fail(
            src,
            line,
            "defuzzifier",
            f"defuzzifier: {defuzz}",
            "WeightedAverage (Constant outputs: eq. (3)) or Centroid",
        )
    for key, table, want in (("aggregation", ov, "Maximum"), ("implication", rb, "Minimum")):
        value, no = table.get(key, (want, 0))
        if value != want:
            raise fail(
                src,
                no,
                key,
                f"{key}: {value} with Centroid",
                f"{key}: {want} (scikit-fuzzy's Mamdani centroid)",
            )
    return "centroid"


def fll_text(spec: RuleSpec) -> str:
    """``spec`` as FLL, as fuzzylite writes it (``Constant`` terms for centre-average)."""
    check_names(spec, "FLL")
    tsk = spec.defuzzify == "center-average"
    meta = spec_metadata(spec)
    desc = (spec.description or "").replace("#", "").replace("\n", " ")
    lines = [f"# {meta}", "Engine: fuzzynsb"]
    if desc:
        lines.append(f"  description: {desc}")
    shapes = {"trimf": "Triangle", "trapmf": "Trapezoid", "gaussmf": "Gaussian"}
    for kind, name, var in (
        ("InputVariable", "u", spec.input),
        ("OutputVariable", "f", spec.output),
    ):
        lo, hi = var.universe_exact
        lines += [
            f"{kind}: {name}",
            "  enabled: true",
            f"  range: {number_text(lo)} {number_text(hi)}",
            "  lock-range: false",
        ]
        if kind == "OutputVariable":
            lines += [
                f"  aggregation: {'none' if tsk else 'Maximum'}",
                "  defuzzifier: "
                + ("WeightedAverage TakagiSugeno" if tsk else f"Centroid {spec.output.points - 1}"),
                "  default: nan",
                "  lock-previous: false",
            ]
        for t in var.terms:
            if kind == "OutputVariable" and tsk:
                body = f"Constant {number_text(t.peak_exact)}"
            else:
                body = shapes[t.shape] + " " + " ".join(number_text(x) for x in t.exact)
            lines.append(f"  term: {t.name} {body}")
    lines += [
        "RuleBlock: rules",
        "  enabled: true",
        "  conjunction: none",
        "  disjunction: none",
        f"  implication: {'none' if tsk else 'Minimum'}",
        "  activation: General",
    ]
    lines += [f"  rule: if u is {a} then f is {b}" for a, b in spec.rules]
    return "\n".join(lines) + "\n"


def parse_fll(
    text: str, *, source: str | Path | None = None, distance: Fraction | None = None
) -> RuleSpec:
    """Read and validate FLL text (``distance`` overrides the file's metadata comment)."""
    return draft_to_spec(fll_draft(text, source=source), distance=distance)
