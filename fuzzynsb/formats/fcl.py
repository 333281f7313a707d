"""IEC 61131-7 Fuzzy Control Language (``.fcl``): read and write.

Reads one ``FUNCTION_BLOCK`` with ``VAR_INPUT``/``VAR_OUTPUT`` declarations (a ``RANGE`` may
follow a variable, as jFuzzyLogic writes it), a ``FUZZIFY`` and a ``DEFUZZIFY`` block
(``RANGE := (lo .. hi);``, ``TERM``, ``METHOD``, ``ACCU``, ``DEFAULT``, ``LOCK``,
``ENABLED``) and a ``RULEBLOCK`` of ``RULE n : IF u IS A THEN f IS B;``. Keywords are
case-insensitive; comments are ``(* ... *)``, ``/* ... */``, ``//`` and ``#``. A ``;`` at the
end of a line may be left out (fuzzylite writes its rules without one). Terms may be written

* as the standard's point lists ``(x, y) (x, y) ...``: a triangle, a trapezoid or a shoulder
  (a list starting or ending at height 1) maps to ``trimf``/``trapmf`` exactly; any other
  piecewise-linear shape is refused;
* as jFuzzyLogic writes them, ``TRIAN a b c``, ``TRAPE a b c d``, ``GAUSS mean sigma``;
* as fuzzylite writes them, ``Triangle``, ``Trapezoid``, ``Gaussian``, ``Constant``;
* as a singleton ``TERM PB := 1;`` (an output).

The whole file is read first, by the grammar of both tools; a file that does not follow it is
refused at the first place it breaks, and a file that does is then refused, if at all, for its
first construct that fuzzynsb does not represent, named (``SIGM``, ``FUNCTION``, ``OR``, a second
input, ...). ``METHOD : COGS`` with singleton outputs is eq. (3) of the paper
(``center-average``, exactly); ``METHOD : COG`` with ``ACCU : MAX`` and ``ACT : MIN`` is
scikit-fuzzy's Mamdani centroid. See ``docs/formats-fcl.rst``.

Examples
--------
>>> spec = parse_fcl('''
... FUNCTION_BLOCK pair  (* d = 10 comes from the caller *)
... VAR_INPUT u : REAL; END_VAR
... VAR_OUTPUT f : REAL; END_VAR
... FUZZIFY u
...   TERM N := (-10, 1) (0, 0);
...   TERM Z := (-10, 0) (0, 1) (10, 0);
...   TERM P := (0, 0) (10, 1);
...   RANGE := (-10 .. 10);
... END_FUZZIFY
... DEFUZZIFY f
...   TERM N := -1; TERM Z := 0; TERM P := 1;
...   METHOD : COGS;
...   DEFAULT := nan | NC;
... END_DEFUZZIFY
... RULEBLOCK rules
...   RULE 1 : IF u IS N THEN f IS N;
...   RULE 2 : if u is Z then f is Z
...   RULE 3 : IF u IS P THEN f IS P;
... END_RULEBLOCK
... END_FUNCTION_BLOCK
... ''', distance=10)
>>> [t.params for t in spec.input.terms], spec.defuzzify
([(-10.0, -10.0, 0.0), (-10.0, 0.0, 10.0), (0.0, 10.0, 10.0)], 'center-average')
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats.draft import Draft, DraftVariable, draft_to_spec, fail
from fuzzynsb.formats.fclsyntax import (
    FCL_SHAPES,
    FclBlock,
    FclFile,
    FclParser,
    FclRuleBlock,
    Token,
    read_rule,
    read_structure,
    strip_comments,
    tokenize,
)
from fuzzynsb.formats.metadata import check_names, number_text, read_metadata, spec_metadata
from fuzzynsb.formats.points import points_term, term_points
from fuzzynsb.fuzzy.spec import Defuzzify, RuleSpec

__all__ = ["FCL_SHAPES", "fcl_draft", "fcl_text", "parse_fcl"]


def _variable(p: FclParser, file: FclFile, kind: str) -> tuple[DraftVariable, FclBlock]:
    """The input (``VAR_INPUT``) or output variable with its FUZZIFY/DEFUZZIFY block."""
    declared = file.variables[kind]
    block_kind = "FUZZIFY" if kind == "VAR_INPUT" else "DEFUZZIFY"
    if not declared:
        raise p.stop(
            p.error(None, kind, f"no {kind} variable", f"a {kind} block with one variable")
        )
    for (k, name), other in file.blocks.items():
        if k == block_kind and name not in {v.name.lower() for v in declared}:
            raise p.stop(
                p.error(
                    other.name,
                    f"{k} {other.name.text}",
                    f"{other.name.text!r} is not declared",
                    f"a variable declared in a {kind}",
                )
            )
    var = declared[0]
    block = file.blocks.get((block_kind, var.name.lower()))
    if block is None:
        missing = Token("id", var.name, var.line)
        raise p.stop(
            p.error(
                missing, kind, f"no {block_kind} block for {var.name!r}", f"{block_kind} {var.name}"
            )
        )
    if block.range is not None and var.range is not None:
        raise p.stop(
            p.error(
                Token("id", "RANGE", block.range[2]),
                f"{block_kind} {var.name}",
                f"RANGE given twice (first at line {var.range[2]})",
                "one RANGE",
            )
        )
    universe = block.range or var.range
    draft = DraftVariable(
        block.name.text, None if universe is None else universe[:2], block.name.line, block.terms
    )
    return draft, block


def _disabled(p: FclParser, construct: str, settings: dict[str, tuple[str, int]]) -> None:
    if settings.get("ENABLED", ("TRUE", 0))[0] != "TRUE":
        value, line = settings["ENABLED"]
        if value != "FALSE":
            raise fail(p.src, line, f"{construct} ENABLED", f"ENABLED : {value}", "TRUE or FALSE")
        p.refuse(
            Token("id", value, line),
            f"{construct} ENABLED",
            "disabled (ENABLED : FALSE)",
            "ENABLED : TRUE (fuzzylite computes nothing from a disabled one)",
        )


def fcl_draft(text: str, *, source: str | Path | None = None) -> Draft:
    """Read FCL text into a :class:`~fuzzynsb.formats.draft.Draft` (no validation yet).

    The structure is read first (a syntax error is raised where it occurs); then the first
    construct fuzzynsb does not represent, in file order, is refused by name.
    """
    src = Path(source) if source is not None else None
    body, meta = strip_comments(text, src)
    p = FclParser(tokenize(body, src), src)
    file = read_structure(p)
    for kind, what in (("VAR_INPUT", "input"), ("VAR_OUTPUT", "output")):
        if len(file.variables[kind]) > 1:  # the obstacle, whatever else the file holds
            v = file.variables[kind][1]
            p.refuse(
                Token("id", v.name, v.line),
                kind,
                f"a second {what} variable {v.name!r}",
                f"one {what} variable (fuzzynsb designs are single-input single-output)",
            )
            raise p.stop()
    inp, inb = _variable(p, file, "VAR_INPUT")
    out, outb = _variable(p, file, "VAR_OUTPUT")
    rb = file.ruleblock
    if rb is None:
        raise p.stop(
            p.error(None, "RULEBLOCK", "no RULEBLOCK", "a RULEBLOCK with one rule per input term")
        )
    for construct, settings in (
        (f"FUZZIFY {inp.name}", inb.settings),
        (f"DEFUZZIFY {out.name}", outb.settings),
        ("RULEBLOCK", rb.settings),
    ):
        _disabled(p, construct, settings)
    rules: list[tuple[str, str, int | None]] = []
    others = {v.name.lower() for vs in file.variables.values() for v in vs}
    for tok, words in rb.rules:
        try:
            rule = read_rule(p, tok, words, inp.name, out.name, others)
        except RuleFileError as exc:
            raise p.stop(exc) from None
        if rule is not None:
            rules.append(rule)
    defuzzify = _methods(p, outb, rb)
    if p.refused:
        raise p.stop()
    for var, block in ((inp, inb), (out, outb)):
        _resolve_points(src, var, block)
    return Draft(src, inp, out, rules, defuzzify, file.name or None, read_metadata(meta), rb.line)


def _methods(p: FclParser, outb: FclBlock, rb: FclRuleBlock) -> Defuzzify:
    construct = f"DEFUZZIFY {outb.name.text}"
    method, line = outb.settings.get("METHOD", ("COG", outb.name.line))
    if method == "COGS":
        return "center-average"
    if method != "COG":
        p.refuse(
            Token("id", method, line),
            f"{construct} METHOD",
            f"METHOD : {method}",
            "COGS (singletons: eq. (3)) or COG (Mamdani centroid)",
        )
        return "centroid"
    for key, value, want in (
        ("ACCU", outb.settings.get("ACCU"), "MAX"),
        ("ACCU", rb.settings.get("ACCU"), "MAX"),
        ("ACT", rb.settings.get("ACT"), "MIN"),
    ):
        if value is not None and value[0] != want:
            p.refuse(
                Token("id", value[0], value[1]),
                key,
                f"{key} : {value[0]} with METHOD : COG",
                f"{key} : {want} (scikit-fuzzy's Mamdani centroid)",
            )
    return "centroid"


def _resolve_points(src: Path | None, var: DraftVariable, block: FclBlock) -> None:
    if var.universe is None:
        if not block.points and any(t.shape == "gaussmf" for t in var.terms):
            raise fail(
                src,
                var.line,
                f"{var.name} RANGE",
                "no RANGE for gaussian terms",
                "RANGE := (low .. high);",
            )
        # no RANGE: the span of the terms (jFuzzyLogic's rule)
        xs = [x for _, pts in block.points for x, _ in pts]
        xs += [x for t in var.terms if t.shape in ("trimf", "trapmf", "constant") for x in t.params]
        if not xs:
            raise fail(src, var.line, f"{var.name} RANGE", "no RANGE", "RANGE := (low .. high);")
        var.universe = (min(xs, key=Fraction), max(xs, key=Fraction))
    where = {id(t): k for k, t in enumerate(var.terms)}
    for term, pts in block.points:
        var.terms[where[id(term)]] = points_term(src, term, pts, var.universe)


def parse_fcl(
    text: str, *, source: str | Path | None = None, distance: Fraction | None = None
) -> RuleSpec:
    """Read and validate FCL text (``distance`` overrides the file's metadata comment)."""
    return draft_to_spec(fcl_draft(text, source=source), distance=distance)


def fcl_text(spec: RuleSpec) -> str:
    """``spec`` as FCL: point lists where they are exact, ``TRIAN``/``TRAPE``/``GAUSS`` else."""
    check_names(spec, "FCL")
    singletons = spec.defuzzify == "center-average"
    out = [
        f"(* {spec_metadata(spec)} *)",
        "FUNCTION_BLOCK fuzzynsb",
        "",
        "VAR_INPUT",
        "    u : REAL;",
        "END_VAR",
        "",
        "VAR_OUTPUT",
        "    f : REAL;",
        "END_VAR",
        "",
    ]
    for kind, name, var in (("FUZZIFY", "u", spec.input), ("DEFUZZIFY", "f", spec.output)):
        lo, hi = var.universe_exact
        out += [f"{kind} {name}", f"    RANGE := ({number_text(lo)} .. {number_text(hi)});"]
        for t in var.terms:
            if kind == "DEFUZZIFY" and singletons:
                body = number_text(t.peak_exact)
            else:
                body = term_points(lo, hi, t.shape, t.exact) or (
                    {"trimf": "TRIAN", "trapmf": "TRAPE", "gaussmf": "GAUSS"}[t.shape]
                    + " "
                    + " ".join(number_text(x) for x in t.exact)
                )
            out.append(f"    TERM {t.name} := {body};")
        if kind == "DEFUZZIFY":
            out += [
                f"    METHOD : {'COGS' if singletons else 'COG'};",
                "    ACCU : MAX;",
                "    DEFAULT := 0;",
            ]
        out += [f"END_{kind}", ""]
    out += ["RULEBLOCK rules", "    AND : MIN;", "    ACT : MIN;"]
    for k, (a, b) in enumerate(spec.rules, start=1):
        out.append(f"    RULE {k} : IF u IS {a} THEN f IS {b};")
    out += ["END_RULEBLOCK", "", "END_FUNCTION_BLOCK"]
    return "\n".join(out) + "\n"
