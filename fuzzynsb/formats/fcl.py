"""IEC 61131-7 Fuzzy Control Language (``.fcl``): read and write.

Reads one ``FUNCTION_BLOCK`` with ``VAR_INPUT``/``VAR_OUTPUT`` declarations, a ``FUZZIFY`` and
a ``DEFUZZIFY`` block (``RANGE := (lo .. hi);``, ``TERM``, ``METHOD``, ``ACCU``, ``DEFAULT``)
and a ``RULEBLOCK`` of ``RULE n : IF u IS A THEN f IS B;``. Keywords are case-insensitive;
comments are ``(* ... *)`` and ``//``. Terms may be written

* as the standard's point lists ``(x, y) (x, y) ...``: a triangle, a trapezoid or a shoulder
  (a list starting or ending at height 1) maps to ``trimf``/``trapmf`` exactly; any other
  piecewise-linear shape is refused;
* as jFuzzyLogic writes them, ``TRIAN a b c``, ``TRAPE a b c d``, ``GAUSS mean sigma``;
* as fuzzylite writes them, ``Triangle``, ``Trapezoid``, ``Gaussian``, ``Constant``;
* as a singleton ``TERM PB := 1;`` (an output).

``METHOD : COGS`` with singleton outputs is eq. (3) of the paper (``center-average``, exactly);
``METHOD : COG`` with ``ACCU : MAX`` and ``ACT : MIN`` is scikit-fuzzy's Mamdani centroid.
See ``docs/formats-fcl.rst``.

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
...   DEFAULT := 0;
... END_DEFUZZIFY
... RULEBLOCK rules
...   RULE 1 : IF u IS N THEN f IS N;
...   RULE 2 : IF u IS Z THEN f IS Z;
...   RULE 3 : IF u IS P THEN f IS P;
... END_RULEBLOCK
... END_FUNCTION_BLOCK
... ''', distance=10)
>>> [t.params for t in spec.input.terms], spec.defuzzify
([(-10.0, -10.0, 0.0), (-10.0, 0.0, 10.0), (0.0, 10.0, 10.0)], 'center-average')
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats.draft import PARAM_COUNT, Draft, DraftTerm, DraftVariable, draft_to_spec, fail
from fuzzynsb.formats.metadata import check_names, number_text, read_metadata, spec_metadata
from fuzzynsb.formats.points import points_term, term_points
from fuzzynsb.fuzzy.spec import Defuzzify, RuleSpec

__all__ = ["FCL_SHAPES", "fcl_draft", "fcl_text", "parse_fcl"]

#: Shape keywords read (lower case), with fuzzynsb's shape.
FCL_SHAPES: dict[str, str] = {
    "trian": "trimf",
    "triangle": "trimf",
    "trape": "trapmf",
    "trapezoid": "trapmf",
    "gauss": "gaussmf",
    "gaussian": "gaussmf",
    "constant": "constant",
}

_TOKEN = re.compile(
    r"\s*(?:(?P<num>[-+]?(?:\d+(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?)|(?P<id>[A-Za-z_]\w*)"
    r"|(?P<sym>:=|\.\.|[():;,]))"
)


@dataclass(frozen=True)
class _Tok:
    kind: str
    text: str
    line: int

    @property
    def upper(self) -> str:
        return self.text.upper()


def _strip_comments(text: str) -> tuple[str, str]:
    """``text`` with comments blanked (newlines kept) and the metadata comment, if any."""
    out: list[str] = []
    meta = ""
    i = 0
    while i < len(text):
        if text.startswith("(*", i):
            j = text.find("*)", i + 2)
            j = len(text) if j < 0 else j + 2
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = len(text) if j < 0 else j
        else:
            out.append(text[i])
            i += 1
            continue
        body = text[i:j]
        if "fuzzynsb:" in body:
            meta = body.strip("(*/) \n")
        out.append("".join(c if c == "\n" else " " for c in body))
        i = j
    return "".join(out), meta


def _tokens(text: str, src: Path | None) -> list[_Tok]:
    toks: list[_Tok] = []
    line = 1
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            rest = text[pos:]
            if not rest.strip():
                break
            line += text.count("\n", pos, pos + len(rest) - len(rest.lstrip()))
            bad = rest.strip().split()[0]
            raise fail(src, line, "FCL", f"unexpected text {bad!r}", "FCL keywords and numbers")
        line += text.count("\n", pos, m.start(m.lastgroup or 0))
        kind = m.lastgroup or "sym"
        toks.append(_Tok(kind, m.group(kind), line))
        line += text.count("\n", m.start(kind), m.end())
        pos = m.end()
    return toks


class _Parser:
    def __init__(self, toks: list[_Tok], src: Path | None) -> None:
        self.toks = toks
        self.i = 0
        self.src = src

    def error(self, tok: _Tok | None, construct: str, message: str, expected: str) -> RuleFileError:
        line = tok.line if tok is not None else (self.toks[-1].line if self.toks else None)
        return fail(self.src, line, construct, message, expected)

    def peek(self) -> _Tok | None:
        return self.toks[self.i] if self.i < len(self.toks) else None

    def next(self, construct: str, expected: str) -> _Tok:
        tok = self.peek()
        if tok is None:
            raise self.error(None, construct, "unexpected end of file", expected)
        self.i += 1
        return tok

    def expect(self, text: str, construct: str) -> _Tok:
        tok = self.next(construct, repr(text))
        if tok.upper != text.upper():
            raise self.error(tok, construct, f"found {tok.text!r}", repr(text))
        return tok

    def ident(self, construct: str) -> _Tok:
        tok = self.next(construct, "a name")
        if tok.kind != "id":
            raise self.error(tok, construct, f"found {tok.text!r}", "a name")
        return tok

    def number(self, construct: str) -> str:
        tok = self.next(construct, "a number")
        if tok.kind != "num":
            raise self.error(tok, construct, f"found {tok.text!r}", "a number")
        return tok.text

    def until(self, end: str, construct: str) -> list[_Tok]:
        """Tokens up to (not including) ``end``, which is consumed."""
        out: list[_Tok] = []
        while True:
            tok = self.next(construct, repr(end))
            if tok.upper == end:
                return out
            out.append(tok)


@dataclass
class _Block:
    var: DraftVariable
    points: list[tuple[DraftTerm, list[tuple[str, str]]]]
    method: tuple[str, int] | None = None
    accu: tuple[str, int] | None = None


def _term(p: _Parser, block: _Block, construct: str) -> None:
    name = p.ident(construct)
    p.expect(":=", construct)
    head = p.next(construct, "a term definition")
    tname = f"TERM {name.text}"
    if head.kind == "num":
        block.var.terms.append(DraftTerm(name.text, "constant", (head.text,), name.line))
    elif head.text == "(":
        pts: list[tuple[str, str]] = []
        p.i -= 1
        while (tok := p.peek()) is not None and tok.text == "(":
            p.i += 1
            x = p.number(tname)
            p.expect(",", tname)
            y = p.number(tname)
            p.expect(")", tname)
            pts.append((x, y))
        term = DraftTerm(name.text, "trimf", (), name.line)
        block.var.terms.append(term)
        block.points.append((term, pts))
    elif head.kind == "id" and head.text.lower() in FCL_SHAPES:
        shape = FCL_SHAPES[head.text.lower()]
        count = PARAM_COUNT[shape]
        params = []
        while (tok := p.peek()) is not None and tok.kind == "num":
            params.append(p.number(tname))
        if len(params) != count:
            raise p.error(
                head, tname, f"{head.text} with {len(params)} parameters", f"{count} parameters"
            )
        block.var.terms.append(DraftTerm(name.text, shape, tuple(params), name.line))  # type: ignore[arg-type]
    else:
        known = ", ".join(k.upper() for k in FCL_SHAPES)
        raise p.error(
            head,
            tname,
            f"unknown membership shape {head.text!r}",
            f"a point list, a number, or one of {known}",
        )
    p.expect(";", tname)


def _block(p: _Parser, kind: str, name: _Tok, blocks: dict[str, _Block]) -> None:
    construct = f"{kind} {name.text}"
    block = blocks.get(name.text.lower())
    if block is None:
        raise p.error(
            name,
            construct,
            f"{name.text!r} is not declared in a "
            f"{'VAR_INPUT' if kind == 'FUZZIFY' else 'VAR_OUTPUT'}",
            "a declared variable",
        )
    block.var.line = name.line
    end = "END_" + kind
    while True:
        tok = p.next(construct, end)
        key = tok.upper
        if key == end:
            return
        if key == "TERM":
            _term(p, block, construct)
        elif key == "RANGE":
            p.expect(":=", construct)
            p.expect("(", construct)
            lo = p.number(f"{construct} RANGE")
            p.expect("..", f"{construct} RANGE")
            hi = p.number(f"{construct} RANGE")
            p.expect(")", construct)
            p.expect(";", construct)
            block.var.universe = (lo, hi)
        elif kind == "DEFUZZIFY" and key in ("METHOD", "ACCU"):
            p.expect(":", construct)
            value = p.ident(f"{construct} {key}")
            p.expect(";", construct)
            setattr(block, key.lower(), (value.upper, value.line))
        elif kind == "DEFUZZIFY" and key in ("DEFAULT", "LOCK"):
            p.until(";", construct)  # used only where no rule fires: fuzzynsb refuses that
        else:
            raise p.error(
                tok,
                construct,
                f"unknown statement {tok.text!r}",
                "TERM, RANGE" + (", METHOD, ACCU, DEFAULT" if kind == "DEFUZZIFY" else ""),
            )


def _rule(
    p: _Parser, rule_tok: _Tok, inp: DraftVariable, out: DraftVariable
) -> tuple[str, str, int]:
    body = p.until(";", "RULE")
    construct = "RULE " + (body[0].text if body else "")
    words = [t.upper for t in body]
    for bad, what in (
        ("OR", "OR in a rule"),
        ("NOT", "NOT in a rule"),
        ("AND", "AND in a rule (one input: one condition per rule)"),
        ("(", "a parenthesised condition"),
    ):
        if bad in words:
            tok = body[words.index(bad)]
            raise p.error(tok, construct, what, "RULE n : IF u IS A THEN f IS B;")
    if "WITH" in words:
        k = words.index("WITH")
        w = body[k + 1].text if k + 1 < len(body) else ""
        try:
            weight = Fraction(w)
        except ValueError:
            weight = Fraction(-1)
        if weight != 1:
            raise p.error(body[k], construct, f"rule weight {w!r}", "rule weights of 1")
        body, words = body[:k], words[:k]
    if len(body) != 10 or [words[i] for i in (1, 2, 4, 6, 8)] != [":", "IF", "IS", "THEN", "IS"]:
        shape = " ".join(t.text for t in body)
        hedge = len(body) > 10 and words[2] == "IF"
        raise p.error(
            body[0] if body else rule_tok,
            construct,
            ("a hedge or extra words in " if hedge else "cannot read ") + repr(shape),
            "RULE n : IF u IS A THEN f IS B;",
        )
    v_in, t_in, v_out, t_out = body[3], body[5], body[7], body[9]
    for v, var in ((v_in, inp), (v_out, out)):
        if v.text.lower() != var.name.lower():
            raise p.error(v, construct, f"unknown variable {v.text!r}", f"{var.name!r}")
    return t_in.text, t_out.text, rule_tok.line


def fcl_draft(text: str, *, source: str | Path | None = None) -> Draft:
    """Read FCL text into a :class:`~fuzzynsb.formats.draft.Draft` (no validation yet)."""
    src = Path(source) if source is not None else None
    body, meta = _strip_comments(text)
    p = _Parser(_tokens(body, src), src)
    first = p.expect("FUNCTION_BLOCK", "FUNCTION_BLOCK")
    name = ""
    if (
        (tok := p.peek()) is not None
        and tok.kind == "id"
        and not tok.upper.startswith(("VAR_", "FUZZIFY"))
    ):
        name = p.ident("FUNCTION_BLOCK").text
    blocks: dict[str, _Block] = {}
    order: dict[str, list[_Block]] = {"VAR_INPUT": [], "VAR_OUTPUT": []}
    rules: list[tuple[str, str, int | None]] = []
    rules_line: int | None = None
    methods: dict[str, tuple[str, int]] = {}
    while True:
        tok = p.next("FUNCTION_BLOCK", "END_FUNCTION_BLOCK")
        key = tok.upper
        if key == "END_FUNCTION_BLOCK":
            break
        if key in order:
            while (nxt := p.peek()) is not None and nxt.upper != "END_VAR":
                v = p.ident(key)
                p.expect(":", key)
                p.ident(key)
                p.expect(";", key)
                if order[key]:
                    raise p.error(
                        v,
                        key,
                        f"a second {'input' if key == 'VAR_INPUT' else 'output'} "
                        f"variable {v.text!r}",
                        "one input and one output variable",
                    )
                block = _Block(DraftVariable(v.text, None, v.line), [])
                order[key].append(block)
                blocks[v.text.lower()] = block
            p.expect("END_VAR", key)
        elif key in ("FUZZIFY", "DEFUZZIFY"):
            _block(p, key, p.ident(key), blocks)
        elif key == "RULEBLOCK":
            rules_line = tok.line
            if (
                (nxt := p.peek()) is not None
                and nxt.kind == "id"
                and nxt.upper not in ("AND", "OR", "ACT", "ACCU", "RULE")
            ):
                p.i += 1
            if not order["VAR_INPUT"] or not order["VAR_OUTPUT"]:
                raise p.error(
                    tok,
                    "RULEBLOCK",
                    "rules before the variables are declared",
                    "VAR_INPUT and VAR_OUTPUT first",
                )
            while (nxt := p.next("RULEBLOCK", "END_RULEBLOCK")).upper != "END_RULEBLOCK":
                if nxt.upper == "RULE":
                    rules.append(
                        _rule(p, nxt, order["VAR_INPUT"][0].var, order["VAR_OUTPUT"][0].var)
                    )
                elif nxt.upper in ("AND", "OR", "ACT", "ACCU"):
                    p.expect(":", "RULEBLOCK")
                    value = p.ident(f"RULEBLOCK {nxt.upper}")
                    p.expect(";", "RULEBLOCK")
                    methods[nxt.upper] = (value.upper, value.line)
                else:
                    raise p.error(
                        nxt,
                        "RULEBLOCK",
                        f"unknown statement {nxt.text!r}",
                        "AND, OR, ACT, ACCU or RULE",
                    )
        else:
            raise p.error(
                tok,
                "FUNCTION_BLOCK",
                f"unknown block {tok.text!r}",
                "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY or RULEBLOCK",
            )
    for key in ("VAR_INPUT", "VAR_OUTPUT"):
        if not order[key]:
            raise p.error(first, key, f"no {key} variable", f"a {key} block with one variable")
    inb, outb = order["VAR_INPUT"][0], order["VAR_OUTPUT"][0]
    defuzzify = _methods(p, outb, methods)
    for block in (inb, outb):
        _resolve_points(src, block)
    if rules_line is None:
        raise p.error(
            first, "RULEBLOCK", "no RULEBLOCK", "a RULEBLOCK with one rule per input term"
        )
    return Draft(
        src, inb.var, outb.var, rules, defuzzify, name or None, read_metadata(meta), rules_line
    )


def _methods(p: _Parser, outb: _Block, methods: dict[str, tuple[str, int]]) -> Defuzzify:
    construct = f"DEFUZZIFY {outb.var.name}"
    method, line = outb.method if outb.method is not None else ("COG", outb.var.line or 0)
    if method == "COGS":
        return "center-average"
    if method != "COG":
        raise fail(
            p.src,
            line,
            f"{construct} METHOD",
            f"METHOD : {method}",
            "COGS (singletons: eq. (3)) or COG (Mamdani centroid)",
        )
    accu = outb.accu or methods.get("ACCU")
    for key, value, want in (("ACCU", accu, "MAX"), ("ACT", methods.get("ACT"), "MIN")):
        if value is not None and value[0] != want:
            raise fail(
                p.src,
                value[1],
                key,
                f"{key} : {value[0]} with METHOD : COG",
                f"{key} : {want} (scikit-fuzzy's Mamdani centroid)",
            )
    return "centroid"


def _resolve_points(src: Path | None, block: _Block) -> None:
    var = block.var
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
    for term, pts in block.points:
        k = var.terms.index(term)
        var.terms[k] = points_term(src, term, pts, var.universe)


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
