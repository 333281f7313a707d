"""FCL's grammar as jFuzzyLogic and fuzzylite read it: comments, tokens, blocks, rules.

:func:`read_structure` reads a whole ``FUNCTION_BLOCK`` -- variable declarations (with
jFuzzyLogic's ``RANGE`` after a variable), ``FUZZIFY``/``DEFUZZIFY`` blocks, one ``RULEBLOCK``
-- and raises a :class:`~fuzzynsb.errors.RuleFileError` at the first place the text breaks the
grammar: an unknown statement, a missing ``:=``, a statement given twice, a comment never
closed. Constructs that are valid FCL but that fuzzynsb does not represent (``SIGM``,
``FUNCTION`` terms, a second ``RULEBLOCK``, ``ENABLED : FALSE``, ``OR`` in a rule, ...) are only
collected in :attr:`FclParser.refused`, so the caller refuses the first of them, by line, once
the structure is known. :func:`read_rule` reads one rule the same way. A ``;`` at the end of
a line may be left out, as fuzzylite does; the rules fuzzylite writes have none.

>>> text, _ = strip_comments("RULE 1 : if u is A then f is B // fuzzylite", None)
>>> p = FclParser(tokenize(text), None)
>>> rule = p.next("RULE", "RULE")
>>> read_rule(p, rule, p.rule_tokens(), "u", "f", set())
('A', 'B', 1)
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from fuzzynsb.errors import RuleFileError
from fuzzynsb.formats.draft import PARAM_COUNT, DraftTerm, fail, parse_number

__all__ = [
    "FCL_SHAPES",
    "MAX_TOKENS",
    "FclBlock",
    "FclFile",
    "FclParser",
    "FclRuleBlock",
    "FclVariable",
    "Token",
    "read_rule",
    "read_structure",
    "strip_comments",
    "tokenize",
]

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
#: fuzzylite's term classes, which may carry a height after their parameters.
_WITH_HEIGHT = ("triangle", "trapezoid", "gaussian")
_HEDGES = ("ANY", "EXTREMELY", "NOT", "SELDOM", "SOMEWHAT", "VERY")
_BLOCKS = ("VAR_INPUT", "VAR_OUTPUT", "FUZZIFY", "DEFUZZIFY", "RULEBLOCK")
#: Words that start a statement or a block (a ``;`` left out at a line's end stops before one).
_STATEMENTS = (
    frozenset(
        (*_BLOCKS, "TERM", "RANGE", "METHOD", "ACCU", "DEFAULT", "LOCK", "ENABLED", "RULE", "ACT")
    )
    | {"END_VAR", "END_FUZZIFY", "END_DEFUZZIFY", "END_RULEBLOCK", "END_FUNCTION_BLOCK"}
    | {"FUNCTION_BLOCK"}
)
#: Most tokens read from one file (a hostile 16 MiB file holds millions; real ones thousands).
MAX_TOKENS = 200_000
_NOT_TERMS = ("THEN", "AND", "OR", "WITH")
_RULE_FORM = "RULE n : IF u IS A THEN f IS B;"
_COMMENT = re.compile(r"\(\*|/\*|//|#")
_TOKEN = re.compile(
    r"(?P<num>[-+]?(?:\d+(?:\.\d+)?|\.\d+)(?:[eE][-+]?\d+)?)|(?P<id>[A-Za-z_]\w*)"
    r"|(?P<sym>:=|\.\.|[():;,|])|(?P<other>\S)"
)


@dataclass(frozen=True, slots=True)
class Token:
    kind: str
    text: str
    line: int

    @property
    def upper(self) -> str:
        return self.text.upper()


def strip_comments(text: str, src: Path | None) -> tuple[str, str]:
    """``text`` with comments blanked (newlines kept) and the metadata comment, if any."""
    out: list[str] = []
    meta = ""
    pos = 0
    while (m := _COMMENT.search(text, pos)) is not None:
        out.append(text[pos : m.start()])
        opener = m.group()
        if opener in ("(*", "/*"):
            close = "*)" if opener == "(*" else "*/"
            j = text.find(close, m.end())
            if j < 0:
                line = text.count("\n", 0, m.start()) + 1
                raise fail(src, line, "FCL", f"a comment {opener!r} never closed", repr(close))
            j += 2
        else:
            j = text.find("\n", m.end())
            j = len(text) if j < 0 else j
        body = text[m.start() : j]
        if "fuzzynsb:" in body:
            meta = body.strip("(*/#) \n")
        out.append(" " + "\n" * body.count("\n") + " ")
        pos = j
    out.append(text[pos:])
    return "".join(out), meta


def tokenize(text: str, src: Path | None = None) -> list[Token]:
    """The tokens of ``text`` (comments stripped), at most :data:`MAX_TOKENS`."""
    toks: list[Token] = []
    line, last = 1, 0
    for m in _TOKEN.finditer(text):
        line += text.count("\n", last, m.start())
        last = m.start()
        if len(toks) == MAX_TOKENS:
            raise fail(
                src,
                line,
                "FCL",
                f"more than {MAX_TOKENS} words and symbols",
                f"at most {MAX_TOKENS} (real controllers have a few thousand)",
            )
        toks.append(Token(m.lastgroup or "other", m.group(), line))
    return toks


@dataclass
class FclVariable:
    name: str
    line: int
    range: tuple[str, str, int] | None = None


@dataclass
class FclBlock:
    """A FUZZIFY or DEFUZZIFY block as read."""

    kind: str
    name: Token
    terms: list[DraftTerm] = field(default_factory=list)
    points: list[tuple[DraftTerm, list[tuple[str, str]]]] = field(default_factory=list)
    settings: dict[str, tuple[str, int]] = field(default_factory=dict)
    range: tuple[str, str, int] | None = None


@dataclass
class FclRuleBlock:
    line: int
    settings: dict[str, tuple[str, int]] = field(default_factory=dict)
    rules: list[tuple[Token, list[Token]]] = field(default_factory=list)


@dataclass
class FclFile:
    name: str = ""
    variables: dict[str, list[FclVariable]] = field(
        default_factory=lambda: {"VAR_INPUT": [], "VAR_OUTPUT": []}
    )
    blocks: dict[tuple[str, str], FclBlock] = field(default_factory=dict)
    ruleblock: FclRuleBlock | None = None


class FclParser:
    """The file's structure, by the grammar; unsupported constructs are collected, not raised."""

    def __init__(self, toks: list[Token], src: Path | None) -> None:
        self.toks = toks
        self.i = 0
        self.src = src
        self.refused: list[RuleFileError] = []

    def error(
        self, tok: Token | None, construct: str, message: str, expected: str
    ) -> RuleFileError:
        line = tok.line if tok is not None else (self.toks[-1].line if self.toks else None)
        return fail(self.src, line, construct, message, expected)

    def refuse(self, tok: Token, construct: str, message: str, expected: str) -> None:
        self.refused.append(self.error(tok, construct, message, expected))

    def stop(self, error: RuleFileError | None = None) -> RuleFileError:
        """The first, by line, of the refusals and ``error`` (to ``raise``)."""
        return min([*self.refused, *([error] if error else [])], key=lambda e: e.line or 0)

    def peek(self, k: int = 0) -> Token | None:
        return self.toks[self.i + k] if self.i + k < len(self.toks) else None

    def next(self, construct: str, expected: str) -> Token:
        tok = self.peek()
        if tok is None:
            raise self.error(None, construct, "unexpected end of file", expected)
        self.i += 1
        return tok

    def expect(self, text: str, construct: str) -> Token:
        tok = self.next(construct, repr(text))
        if tok.upper != text.upper():
            raise self.error(tok, construct, f"found {tok.text!r}", repr(text))
        return tok

    def ident(self, construct: str) -> Token:
        tok = self.next(construct, "a name")
        if tok.kind != "id":
            raise self.error(tok, construct, f"found {tok.text!r}", "a name")
        return tok

    def number(self, construct: str) -> str:
        tok = self.next(construct, "a number")
        if tok.kind != "num":
            raise self.error(tok, construct, f"found {tok.text!r}", "a number")
        parse_number(tok.text, source=self.src, line=tok.line, construct=construct)
        return tok.text

    def atom(self, construct: str) -> str:
        """A parameter: a number, or (refused) a variable's name, as jFuzzyLogic allows."""
        tok = self.peek()
        if tok is not None and tok.kind == "id":
            self.i += 1
            self.refuse(
                tok,
                construct,
                f"the parameter {tok.text!r} is a name, not a number",
                "numbers (jFuzzyLogic's variable parameters are not read)",
            )
            return "0"
        return self.number(construct)

    def new_line(self) -> bool:
        """Whether the next token starts a line (or the file has ended)."""
        tok = self.peek()
        return tok is None or self.i == 0 or tok.line > self.toks[self.i - 1].line

    def end(self, construct: str) -> None:
        """A statement's ``;``, which may be left out at the end of a line."""
        tok = self.peek()
        if tok is None:
            return
        if tok.text == ";":
            self.i += 1
        elif not self.new_line():
            raise self.error(tok, construct, f"found {tok.text!r}", "';'")

    def skip_statement(self) -> None:
        while (tok := self.peek()) is not None:
            if tok.text == ";":
                self.i += 1
                return
            if tok.upper in _STATEMENTS and self.new_line():
                return
            self.i += 1

    def setting(self, settings: dict[str, tuple[str, int]], key: Token, construct: str) -> None:
        k = key.upper
        if k in settings:
            raise self.error(
                key, construct, f"{k} given twice (first at line {settings[k][1]})", f"one {k}"
            )
        self.expect(":", f"{construct} {k}")
        value = self.ident(f"{construct} {k}")
        bar = self.peek()
        if value.upper in ("PREVIOUS", "RANGE") and bar is not None and bar.text == "|":
            self.i += 1
            self.ident(f"{construct} {k}")
        self.end(construct)
        settings[k] = (value.upper, value.line)

    def range(self, construct: str) -> tuple[str, str]:
        construct += " RANGE"
        self.expect(":=", construct)
        self.expect("(", construct)
        lo = self.number(construct)
        self.expect("..", construct)
        hi = self.number(construct)
        self.expect(")", construct)
        self.end(construct)
        return lo, hi

    def default(self, construct: str) -> str:
        """``DEFAULT := value [| NC];`` (the value is used only where no rule fires)."""
        construct += " DEFAULT"
        self.expect(":=", construct)
        if (sign := self.peek()) is not None and sign.text in "+-" and sign.kind == "other":
            self.i += 1
        value = self.next(construct, "a number, nan or NC")
        if value.kind not in ("num", "id"):
            raise self.error(value, construct, f"found {value.text!r}", "a number, nan or NC")
        if (bar := self.peek()) is not None and bar.text == "|":
            self.i += 1
            self.expect("NC", construct)
        self.end(construct)
        return value.text

    def variables(self, kind: str, file: FclFile) -> None:
        """``VAR_INPUT NAME : REAL; [RANGE := (lo .. hi);] ... END_VAR``."""
        last: FclVariable | None = None
        while (tok := self.next(kind, "END_VAR")).upper != "END_VAR":
            if tok.upper == "RANGE" and last is not None:
                if last.range is not None:
                    raise self.error(tok, f"{kind} {last.name}", "RANGE given twice", "one RANGE")
                last.range = (*self.range(f"{kind} {last.name}"), tok.line)
                continue
            if tok.kind != "id" or tok.upper in _STATEMENTS:
                raise self.error(tok, kind, f"found {tok.text!r}", "NAME : REAL; or END_VAR")
            self.expect(":", kind)
            self.ident(kind)
            self.end(kind)
            last = FclVariable(tok.text, tok.line)
            file.variables[kind].append(last)

    def block(self, kind: str, file: FclFile) -> None:
        """A ``FUZZIFY`` or ``DEFUZZIFY`` block."""
        name = self.ident(kind)
        construct = f"{kind} {name.text}"
        key = (kind, name.text.lower())
        if key in file.blocks:
            first = file.blocks[key].name.line
            raise self.error(
                name,
                construct,
                f"a second {kind} {name.text} (first at line {first})",
                f"one {kind}",
            )
        block = file.blocks[key] = FclBlock(kind, name)
        allowed = ["TERM", "RANGE", "ENABLED"]
        if kind == "DEFUZZIFY":
            allowed += ["METHOD", "ACCU", "DEFAULT", "LOCK"]
        end = "END_" + kind
        while (tok := self.next(construct, end)).upper != end:
            k = tok.upper
            if k not in allowed:
                raise self.error(
                    tok, construct, f"unknown statement {tok.text!r}", ", ".join(allowed)
                )
            if k == "TERM":
                self.term(block, construct)
                continue
            if k in block.settings:
                first = block.settings[k][1]
                raise self.error(
                    tok, construct, f"{k} given twice (first at line {first})", f"one {k}"
                )
            if k == "RANGE":
                lo, hi = self.range(construct)
                block.range = (lo, hi, tok.line)
                block.settings[k] = ("", tok.line)
            elif k == "DEFAULT":
                block.settings[k] = (self.default(construct), tok.line)
            else:
                self.setting(block.settings, tok, construct)

    def term(self, block: FclBlock, construct: str) -> None:
        name = self.ident(construct)
        self.expect(":=", construct)
        tname = f"TERM {name.text}"
        head = self.next(tname, "a term definition")
        if head.kind == "num":
            self.i -= 1
            block.terms.append(DraftTerm(name.text, "constant", (self.number(tname),), name.line))
        elif head.text == "(":
            pts: list[tuple[str, str]] = []
            self.i -= 1
            while (tok := self.peek()) is not None and tok.text == "(":
                self.i += 1
                x = self.atom(tname)
                self.expect(",", tname)
                y = self.atom(tname)
                self.expect(")", tname)
                pts.append((x, y))
            term = DraftTerm(name.text, "trimf", (), name.line)
            block.terms.append(term)
            block.points.append((term, pts))
        elif head.kind == "id" and head.text.lower() in FCL_SHAPES:
            shape = FCL_SHAPES[head.text.lower()]
            count = PARAM_COUNT[shape]
            params = []
            while (tok := self.peek()) is not None and (
                tok.kind == "num"
                or (tok.kind == "id" and tok.line == head.line and tok.upper not in _STATEMENTS)
            ):
                params.append(self.atom(tname))
            if len(params) == count + 1 and head.text.lower() in _WITH_HEIGHT:
                if Fraction(params[-1]) != 1:  # fuzzylite's optional height
                    self.refuse(head, tname, f"height {params[-1]}", "terms of height 1")
                params = params[:-1]
            if len(params) != count:
                raise self.error(
                    head, tname, f"{head.text} with {len(params)} parameters", f"{count} parameters"
                )
            block.terms.append(DraftTerm(name.text, shape, tuple(params), name.line))  # type: ignore[arg-type]
        elif head.kind == "id":
            known = ", ".join(k.upper() for k in FCL_SHAPES)
            what = (
                "a FUNCTION term (an output computed from the inputs: first-order Takagi-Sugeno)"
                if head.upper == "FUNCTION"
                else f"unsupported membership shape {head.text!r}"
            )
            self.refuse(head, tname, what, f"a point list, a number, or one of {known}")
            self.skip_statement()
            return
        else:
            raise self.error(
                head, tname, f"found {head.text!r}", "a point list, a number or a shape"
            )
        self.end(tname)

    def ruleblock(self, start: Token, file: FclFile) -> None:
        block = FclRuleBlock(start.line)
        if file.ruleblock is None:
            file.ruleblock = block
        else:
            self.refuse(
                start,
                "RULEBLOCK",
                f"a second RULEBLOCK (first at line {file.ruleblock.line})",
                "one RULEBLOCK",
            )
        tok = self.peek()
        named = tok is not None and tok.kind == "id" and tok.line == start.line
        if named and tok is not None and tok.upper not in _STATEMENTS | {"AND", "OR"}:
            self.i += 1  # its name
        while (tok := self.next("RULEBLOCK", "END_RULEBLOCK")).upper != "END_RULEBLOCK":
            if tok.upper == "RULE":
                block.rules.append((tok, self.rule_tokens()))
            elif tok.upper in ("AND", "OR", "ACT", "ACCU", "ENABLED"):
                self.setting(block.settings, tok, "RULEBLOCK")
            else:
                raise self.error(
                    tok,
                    "RULEBLOCK",
                    f"unknown statement {tok.text!r}",
                    "AND, OR, ACT, ACCU or RULE",
                )

    def rule_tokens(self) -> list[Token]:
        """A rule's tokens: up to its ``;``, or up to the next statement (fuzzylite's rules)."""
        out: list[Token] = []
        while (tok := self.peek()) is not None:
            if tok.text == ";":
                self.i += 1
                break
            nxt = self.peek(1)
            if tok.upper in ("RULE", "END_RULEBLOCK") or (
                tok.upper in ("AND", "OR", "ACT", "ACCU", "ENABLED")
                and nxt is not None
                and nxt.text == ":"
            ):
                break
            out.append(tok)
            self.i += 1
        return out


def _clause(
    p: FclParser, body: list[Token], k: int, var: str, others: set[str], construct: str
) -> tuple[Token | None, int]:
    """``var IS [hedge] TERM`` at ``body[k]``: the term and the next position (None: refused)."""

    def at(i: int) -> Token | None:
        return body[i] if i < len(body) else None

    tok = at(k)
    if tok is None:
        raise p.error(body[-1] if body else None, construct, "the rule ends early", _RULE_FORM)
    if tok.text == "(":
        p.refuse(tok, construct, "a parenthesised condition", _RULE_FORM)
        return None, k
    if tok.upper == "NOT":
        p.refuse(tok, construct, "NOT in a rule", _RULE_FORM)
        return None, k
    if tok.kind == "id" and tok.text.lower() != var.lower() and tok.text.lower() in others:
        p.refuse(tok, construct, f"a rule on a second variable {tok.text!r}", repr(var))
        return None, k
    if tok.kind != "id" or tok.text.lower() != var.lower():
        raise p.error(tok, construct, f"unknown variable {tok.text!r}", repr(var))
    if (is_ := at(k + 1)) is None or is_.upper != "IS":
        raise p.error(is_ or tok, construct, f"no IS after {tok.text!r}", _RULE_FORM)
    term, after = at(k + 2), at(k + 3)
    if (
        term is not None
        and term.upper in _HEDGES
        and after is not None
        and after.kind == "id"
        and after.upper not in _NOT_TERMS
    ):
        what = "NOT in a rule" if term.upper == "NOT" else f"the hedge {term.text!r}"
        p.refuse(term, construct, what, "no hedges: " + _RULE_FORM)
        return None, k
    if term is None or term.kind != "id":
        raise p.error(term or is_, construct, "no term after IS", _RULE_FORM)
    return term, k + 3


def read_rule(
    p: FclParser, rule_tok: Token, body: list[Token], inp: str, out: str, others: set[str]
) -> tuple[str, str, int] | None:
    """One rule, ``RULE n : IF u IS A THEN f IS B [WITH 1]`` (None: refused)."""
    construct = "RULE " + (body[0].text if body else "")
    if not body:
        raise p.error(rule_tok, "RULE", "an empty rule", _RULE_FORM)
    k = 0
    if body[0].upper != "IF":  # a rule name (fuzzylite's may be left out) and ':'
        if len(body) < 2 or body[1].text != ":":
            raise p.error(body[0], construct, f"found {body[0].text!r}", _RULE_FORM)
        k = 2
    if k >= len(body) or body[k].upper != "IF":
        raise p.error(body[min(k, len(body) - 1)], construct, "no IF", _RULE_FORM)
    a, k = _clause(p, body, k + 1, inp, others, construct)
    if a is None:
        return None
    tok = body[k] if k < len(body) else None
    if tok is not None and tok.upper in ("AND", "OR"):
        what = "OR in a rule" if tok.upper == "OR" else "AND in a rule (one input: one condition)"
        p.refuse(tok, construct, what, _RULE_FORM)
        return None
    if tok is None or tok.upper != "THEN":
        raise p.error(tok or body[-1], construct, "no THEN after the condition", _RULE_FORM)
    b, k = _clause(p, body, k + 1, out, others, construct)
    if b is None:
        return None
    if k < len(body) and body[k].upper == "WITH":
        w = body[k + 1].text if k + 1 < len(body) else ""
        try:
            weight = Fraction(w)
        except ValueError:
            weight = Fraction(-1)
        if weight != 1:
            p.refuse(body[k], construct, f"rule weight {w!r}", "rule weights of 1")
            return None
        k += 2
    if k < len(body):
        tok = body[k]
        if tok.text == "," or tok.upper == "AND":
            p.refuse(tok, construct, "a second conclusion", "one conclusion: " + _RULE_FORM)
            return None
        extra = " ".join(t.text for t in body[k:])
        raise p.error(tok, construct, f"extra words after the conclusion: {extra!r}", _RULE_FORM)
    return a.text, b.text, rule_tok.line


def read_structure(p: FclParser) -> FclFile:
    """Read the file's blocks (every syntax error raised here, in file order)."""
    file = FclFile()
    first = p.expect("FUNCTION_BLOCK", "FUNCTION_BLOCK")
    words = []
    while (tok := p.peek()) is not None and tok.line == first.line and tok.upper not in _STATEMENTS:
        words.append(p.next("FUNCTION_BLOCK", "a name").text)  # fuzzylite's names may have spaces
    file.name = " ".join(words)
    while (tok := p.next("FUNCTION_BLOCK", "END_FUNCTION_BLOCK")).upper != "END_FUNCTION_BLOCK":
        key = tok.upper
        if key in ("VAR_INPUT", "VAR_OUTPUT"):
            p.variables(key, file)
        elif key in ("FUZZIFY", "DEFUZZIFY"):
            p.block(key, file)
        elif key == "RULEBLOCK":
            p.ruleblock(tok, file)
        else:
            raise p.error(tok, "FUNCTION_BLOCK", f"unknown block {tok.text!r}", ", ".join(_BLOCKS))
    if (tok := p.peek()) is not None:
        if tok.upper != "FUNCTION_BLOCK":
            raise p.error(tok, "END_FUNCTION_BLOCK", f"text after it: {tok.text!r}", "the end")
        p.refuse(tok, "FUNCTION_BLOCK", "a second FUNCTION_BLOCK", "one FUNCTION_BLOCK")
    return file
