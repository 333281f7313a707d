"""MATLAB Fuzzy Logic Toolbox ``.fis`` files: read and write.

Reads the text format of ``readfis``/``writefis`` -- sections ``[System]``, ``[Input1]``,
``[Output1]`` and ``[Rules]`` -- both as MATLAB writes it (``Version=2.0``, integer rule lines
``1, 3 (1) : 1``) and as fuzzylite writes it (decimals ``1.000 , 3.000 (1.000) : 1``). Lines
starting with ``%``, ``#`` or ``//`` are comments. How methods map (``docs/formats-fis.rst``):

* ``Type='sugeno'`` with ``constant`` output MFs and ``DefuzzMethod='wtaver'`` is the paper's
  eq. (3) with singleton consequents: ``center-average``, exactly;
* ``Type='mamdani'`` with ``ImpMethod='min'``, ``AggMethod='max'``, ``DefuzzMethod='centroid'``
  is scikit-fuzzy's Mamdani centroid: ``centroid``.

Anything else is refused with the line and the construct. :func:`fis_text` writes a
centre-average design as the zero-order Sugeno system and a centroid design as the Mamdani
one, with the desired distance in a ``% fuzzynsb: distance=...`` comment.

Examples
--------
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> spec = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
>>> text = fis_text(spec)
>>> print(text.splitlines()[0])
% fuzzynsb: distance=10
>>> parse_fis(text).centers_exact == spec.centers_exact
True
"""

from __future__ import annotations

import re
from fractions import Fraction
from pathlib import Path

from fuzzynsb.formats.draft import (
    PARAM_COUNT,
    Draft,
    DraftTerm,
    DraftVariable,
    draft_to_spec,
    fail,
    parse_number,
)
from fuzzynsb.formats.metadata import check_names, number_text, read_metadata, spec_metadata
from fuzzynsb.fuzzy.spec import Defuzzify, RuleSpec

__all__ = ["FIS_SHAPES", "fis_draft", "fis_text", "parse_fis"]

#: MATLAB membership functions read, with fuzzynsb's shape name.
FIS_SHAPES = {"trimf": "trimf", "trapmf": "trapmf", "gaussmf": "gaussmf", "constant": "constant"}

_SECTION = re.compile(r"^\[(\w+)\]$")
_MF = re.compile(r"^MF(\d+)\s*=\s*'([^']*)'\s*:\s*'([^']*)'\s*,\s*\[([^\]]*)\]$")
_NUM = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?"
#: One rule line: input index, output index, (weight) : connection (MATLAB, Octave, fuzzylite).
_RULE = re.compile(rf"^({_NUM})\s*,\s*({_NUM})\s*\(\s*({_NUM})\s*\)\s*:\s*({_NUM})$")
#: What a rule line of more inputs or outputs looks like: numbers, commas, one (weight) : c.
_RULE_LIKE = re.compile(rf"^[-+\d.eE\s,]*\(\s*{_NUM}\s*\)\s*:\s*{_NUM}$")


def _value(text: str, src: Path | None, line: int | None, key: str) -> str:
    """A value with its quotes taken off; a quote left open is refused."""
    v = text.strip()
    if v.count("'") == 0:
        return v
    if len(v) >= 2 and v[0] == v[-1] == "'" and v.count("'") == 2:
        return v[1:-1]
    raise fail(src, line, key, f"unbalanced quotes in {v[:60]!r}", "'text' or a bare value")


def fis_draft(text: str, *, source: str | Path | None = None) -> Draft:
    """Read ``.fis`` text into a :class:`~fuzzynsb.formats.draft.Draft` (no validation yet)."""
    src = Path(source) if source is not None else None
    sections: dict[str, tuple[int, dict[str, tuple[str, int]], list[tuple[str, int]]]] = {}
    current: str | None = None
    meta_comment = ""
    for no, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith(("%", "#", "//")):
            if "fuzzynsb:" in line:
                meta_comment = line
            continue
        m = _SECTION.match(line)
        if m:
            current = m.group(1)
            if current in sections:
                raise fail(src, no, f"[{current}]", "section given twice", "each section once")
            sections[current] = (no, {}, [])
            continue
        if current is None:
            raise fail(
                src,
                no,
                "[System]",
                f"text before the first section: {line!r}",
                "a .fis file starting with [System]",
            )
        _, keys, body = sections[current]
        if current == "Rules":
            body.append((line, no))
            continue
        key, eq, value = line.partition("=")
        if not eq:
            raise fail(src, no, f"[{current}]", f"not a KEY=VALUE line: {line!r}", "KEY=VALUE")
        key = key.strip()
        if key in keys:
            raise fail(
                src,
                no,
                f"[{current}] {key}",
                f"{key} given twice (first at line {keys[key][1]})",
                f"one {key}= line",
            )
        keys[key] = (value.strip(), no)
    for name in ("System", "Input1", "Output1", "Rules"):
        if name not in sections:
            raise fail(src, None, f"[{name}]", "missing section", f"a [{name}] section")

    def get(section: str, key: str, default: str | None = None) -> tuple[str, int | None]:
        line0, keys, _ = sections[section]
        if key in keys:
            return _value(keys[key][0], src, keys[key][1], f"[{section}] {key}"), keys[key][1]
        if default is not None:
            return default, line0
        raise fail(src, line0, f"[{section}] {key}", f"missing {key}", f"a {key}= line")

    for key in ("NumInputs", "NumOutputs"):
        n, at = get("System", key, "1")
        if n.strip() != "1":
            extra = "Input2" if key == "NumInputs" else "Output2"
            raise fail(
                src,
                at,
                f"[System] {key}",
                f"{key}={n}: fuzzynsb designs have one input and one output",
                f"{key}=1 (no [{extra}])",
            )
    for extra in ("Input2", "Output2"):
        if extra in sections:
            raise fail(
                src,
                sections[extra][0],
                f"[{extra}]",
                "a second variable",
                "one input and one output",
            )
    kind, kind_line = get("System", "Type", "mamdani")
    defuzz, defuzz_line = get("System", "DefuzzMethod", "centroid")
    if kind.lower() == "sugeno":
        if defuzz.lower() != "wtaver":
            raise fail(
                src,
                defuzz_line,
                "[System] DefuzzMethod",
                f"Sugeno with {defuzz!r}",
                "wtaver (weighted average: eq. (3) of the paper)",
            )
        defuzzify: Defuzzify = "center-average"
    elif kind.lower() == "mamdani":
        for key, want in (("ImpMethod", "min"), ("AggMethod", "max"), ("DefuzzMethod", "centroid")):
            v, at = get("System", key, want)
            if v.lower() != want:
                raise fail(
                    src,
                    at,
                    f"[System] {key}",
                    f"Mamdani with {key}={v!r}",
                    f"{key}='{want}' (scikit-fuzzy's Mamdani centroid)",
                )
        defuzzify = "centroid"
    else:
        raise fail(src, kind_line, "[System] Type", f"Type={kind!r}", "'mamdani' or 'sugeno'")

    def variable(section: str, is_input: bool) -> DraftVariable:
        line0, keys, _ = sections[section]
        name, _ = get(section, "Name", section)
        rng, rng_line = get(section, "Range")
        bounds = rng.strip().strip("[]").replace(",", " ").split()
        if len(bounds) != 2:
            raise fail(src, rng_line, f"[{section}] Range", f"Range={rng!r}", "Range=[low high]")
        var = DraftVariable(name, (bounds[0], bounds[1]), line0)
        count, count_line = get(section, "NumMFs", "0")
        mfs = sorted((int(k[2:]), v) for k, v in keys.items() if re.fullmatch(r"MF\d+", k))
        for idx, (value, line) in mfs:
            m = _MF.match(f"MF{idx}={value}")
            if m is None:
                raise fail(
                    src,
                    line,
                    f"[{section}] MF{idx}",
                    f"cannot read MF{idx}={value!r}",
                    "MFk='name':'shape',[parameters]",
                )
            shape = m.group(3)
            if shape not in FIS_SHAPES or (shape == "constant" and is_input):
                if shape == "linear":
                    raise fail(
                        src,
                        line,
                        f"[{section}] MF{idx}",
                        "a linear output MF (first-order Sugeno/TSK)",
                        "constant outputs (zero-order Sugeno)",
                    )
                allowed = (
                    "constant"
                    if not is_input and kind.lower() == "sugeno"
                    else ("trimf, trapmf or gaussmf")
                )
                raise fail(
                    src, line, f"[{section}] MF{idx}", f"membership function {shape!r}", allowed
                )
            params = tuple(m.group(4).replace(",", " ").split())
            want = PARAM_COUNT[shape]
            if len(params) != want:
                raise fail(
                    src,
                    line,
                    f"[{section}] MF{idx}",
                    f"{shape} with {len(params)} parameters",
                    f"{want} parameters",
                )
            if shape == "gaussmf":  # MATLAB's order is [sigma mean], scikit-fuzzy's (mean, sigma)
                params = (params[1], params[0])
            var.terms.append(DraftTerm(m.group(2), FIS_SHAPES[shape], params, line))  # type: ignore[arg-type]
        if [i for i, _ in mfs] != list(range(1, len(mfs) + 1)) or str(len(mfs)) != count.strip():
            raise fail(
                src,
                count_line,
                f"[{section}] NumMFs",
                f"NumMFs={count} but {len(mfs)} MF lines numbered {[i for i, _ in mfs]}",
                "MF1..MFn with n = NumMFs",
            )
        return var

    inp = variable("Input1", True)
    out = variable("Output1", False)
    if kind.lower() == "sugeno" and any(t.shape != "constant" for t in out.terms):
        bad = next(t for t in out.terms if t.shape != "constant")
        raise fail(
            src,
            bad.line,
            "[Output1]",
            f"Sugeno output MF {bad.name!r} is not constant",
            "constant output MFs",
        )
    rules_line, _, body = sections["Rules"]
    rules: list[tuple[str, str, int | None]] = []
    for line, no in body:
        rules.append(_rule(src, line, no, inp, out))
    if not rules:
        raise fail(src, rules_line, "[Rules]", "no rules", "one rule per input term")
    if "NumRules" in sections["System"][1]:
        count, count_line = get("System", "NumRules")
        if count.strip() != str(len(rules)):
            raise fail(
                src,
                count_line,
                "[System] NumRules",
                f"NumRules={count[:20]} but {len(rules)} rule lines",
                "NumRules equal to the number of lines in [Rules]",
            )
    description, _ = get("System", "Name", "")
    return Draft(
        src,
        inp,
        out,
        rules,
        defuzzify,
        description or None,
        read_metadata(meta_comment),
        rules_line,
    )


def _rule(
    src: Path | None, line: str, no: int, inp: DraftVariable, out: DraftVariable
) -> tuple[str, str, int]:
    m = _RULE.match(line)
    if m is None:
        groups = line.split("(")[0].split(",")
        if _RULE_LIKE.match(line) and len(groups) == 2:
            for side, group in zip(("input", "output"), groups, strict=True):
                if len(group.split()) != 1:
                    raise fail(
                        src,
                        no,
                        "[Rules]",
                        f"{len(group.split())} {side} indices in {line[:60]!r}",
                        f"one {side} index (one {side} variable)",
                    )
        raise fail(
            src,
            no,
            "[Rules]",
            f"cannot read rule {line[:60]!r}",
            "IN, OUT (WEIGHT) : CONNECTION such as '1, 3 (1) : 1'",
        )
    weight = m.group(3)
    conn = m.group(4)
    vals = [parse_number(x, source=src, line=no, construct="[Rules]") for x in m.groups()]
    a, b, w, c = vals
    if w != 1:
        raise fail(src, no, "[Rules]", f"rule weight {weight.strip()}", "rule weights of 1")
    if c != 1:
        raise fail(src, no, "[Rules]", f"connection {conn} (OR)", "connection 1 (AND)")
    if a < 0 or b < 0:
        raise fail(src, no, "[Rules]", "a negated term (NOT)", "positive term indices")
    for x, var in ((a, inp), (b, out)):
        if x.denominator != 1 or not 1 <= x <= len(var.terms):
            raise fail(
                src,
                no,
                "[Rules]",
                f"term index {float(x):g} of {var.name!r}"
                + (" (a fractional index is Octave's hedge)" if x.denominator != 1 else ""),
                f"an integer from 1 to {len(var.terms)}",
            )
    return inp.terms[int(a) - 1].name, out.terms[int(b) - 1].name, no


def fis_text(spec: RuleSpec) -> str:
    """``spec`` as a MATLAB ``.fis`` file (``Version=2.0``, integer rule lines)."""
    check_names(spec, ".fis")
    sugeno = spec.defuzzify == "center-average"
    meta = spec_metadata(spec)
    name = re.sub(r"[^\w .,=()-]", "", spec.description or "fuzzynsb")
    methods = (
        ("prod", "probor", "prod", "sum", "wtaver")
        if sugeno
        else ("min", "max", "min", "max", "centroid")
    )
    lines = [
        f"% {meta}",
        "[System]",
        f"Name='{name}'",
        f"Type='{'sugeno' if sugeno else 'mamdani'}'",
        "Version=2.0",
        "NumInputs=1",
        "NumOutputs=1",
        f"NumRules={len(spec.rules)}",
        f"AndMethod='{methods[0]}'",
        f"OrMethod='{methods[1]}'",
        f"ImpMethod='{methods[2]}'",
        f"AggMethod='{methods[3]}'",
        f"DefuzzMethod='{methods[4]}'",
    ]
    for section, label, var in (("Input1", "u", spec.input), ("Output1", "f", spec.output)):
        lo, hi = (number_text(x) for x in var.universe_exact)
        lines += [
            "",
            f"[{section}]",
            f"Name='{label}'",
            f"Range=[{lo} {hi}]",
            f"NumMFs={len(var.terms)}",
        ]
        for k, t in enumerate(var.terms, start=1):
            if section == "Output1" and sugeno:
                shape, params = "constant", [t.peak_exact]
            elif t.shape == "gaussmf":
                shape, params = "gaussmf", [t.exact[1], t.exact[0]]
            else:
                shape, params = t.shape, list(t.exact)
            lines.append(f"MF{k}='{t.name}':'{shape}',[{' '.join(number_text(x) for x in params)}]")
    lines += ["", "[Rules]"]
    for a, b in spec.rules:
        lines.append(f"{spec.input.names.index(a) + 1}, {spec.output.names.index(b) + 1} (1) : 1")
    return "\n".join(lines) + "\n"


def parse_fis(
    text: str, *, source: str | Path | None = None, distance: Fraction | None = None
) -> RuleSpec:
    """Read and validate ``.fis`` text (``distance`` overrides the file's metadata comment)."""
    return draft_to_spec(fis_draft(text, source=source), distance=distance)
