"""Parse and validate a ``rules.yaml`` design file into a :class:`~fuzzynsb.fuzzy.spec.RuleSpec`.

A design file describes the SISO Mamdani controller of the paper: the input ``u = s - d``
(distance error), ``2*Nf + 1`` input sets listed in increasing order of their peak, output sets,
and one rule ``IF u is B_k THEN f is A_{r(k)}`` per input set. Two forms are accepted:

* the full form with ``input``, ``output`` and ``rules``;
* the shorthand ``partition: {u: [...], a: [...]}`` (:mod:`fuzzynsb.fuzzy.partition`), which
  generates triangular input sets that form a partition of unity, output sets centred on ``a``
  and the identity rule table.

Numbers are kept twice: as floats, and exactly as written in the file (``0.1`` is 1/10; a
string ``"1/3"`` is also accepted as an exact rational), read by
:class:`fuzzynsb.io.validate.Reader`. Every problem raises
:class:`~fuzzynsb.errors.RuleFileError` naming the file, the line, the key path and what was
expected. This module does no mathematics beyond validation; see :mod:`fuzzynsb.fuzzy.design`.

Examples
--------
>>> spec = parse_rules({"distance": 10, "partition": {"u": [-10, 0, 10], "a": [-1, 0, 1]}})
>>> spec.nf, [t.name for t in spec.input.terms], spec.rules[0]
(1, ['B1', 'B2', 'B3'], ('B1', 'A1'))
>>> spec.input.terms[0].params
(-10.0, -10.0, 0.0)
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal, cast

import numpy as np

from fuzzynsb.errors import InputError, RuleFileError
from fuzzynsb.fuzzy.membership import SHAPES, Term, membership, membership_exact
from fuzzynsb.fuzzy.partition import check_set_count, read_partition, read_points
from fuzzynsb.fuzzy.spec import (
    DEFUZZIFY_METHODS,
    Defuzzify,
    RuleSpec,
    Variable,
    input_knots,
)
from fuzzynsb.io.limits import MAX_MAGNITUDE
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, load_yaml

__all__ = ["TOP_KEYS", "VARIABLE_KEYS", "load_rules", "parse_rules", "partition_spec"]

#: Top-level keys of a rules file.
TOP_KEYS = (
    "defuzzify",
    "description",
    "distance",
    "input",
    "optimize",
    "output",
    "partition",
    "rules",
)
#: Keys of the ``input:`` and ``output:`` sections.
VARIABLE_KEYS = ("points", "terms", "universe")


# --------------------------------------------------------------------------- sections


def _universe(
    reader: Reader, path: KeyPath, value: object
) -> tuple[tuple[float, float], tuple[Fraction, Fraction]]:
    lo_x, hi_x = reader.numbers(path, value, length=2, expected="exactly two numbers [low, high]")
    if not lo_x < hi_x:
        raise reader.fail(
            path, f"low {float(lo_x):g} is not below high {float(hi_x):g}", "low < high"
        )
    return (float(lo_x), float(hi_x)), (lo_x, hi_x)


def _term(reader: Reader, path: KeyPath, name: str, value: object) -> Term:
    seq = reader.sequence(
        path, value, expected="a list [shape, parameters...] such as [trimf, -1, 0, 1]"
    )
    if not seq:
        raise reader.fail(path, "empty definition", "[shape, parameters...]")
    shape = seq[0]
    if not isinstance(shape, str) or shape not in SHAPES:
        raise reader.fail((*path, 0), f"unknown shape {shape!r}", "one of " + ", ".join(SHAPES))
    names = SHAPES[shape]
    params = seq[1:]
    if len(params) != len(names):
        raise reader.fail(
            path,
            f"{shape} takes {len(names)} parameters, got {len(params)}",
            f"[{shape}, {', '.join(names)}]",
        )
    exact = tuple(reader.number((*path, i + 1), v) for i, v in enumerate(params))
    floats = tuple(float(x) for x in exact)
    if shape in ("trimf", "trapmf"):
        if any(exact[i] > exact[i + 1] for i in range(len(exact) - 1)):
            raise reader.fail(
                path,
                f"{shape} parameters {list(floats)} are not sorted",
                " <= ".join(names) + " (scikit-fuzzy's order)",
            )
        if exact[0] == exact[-1]:
            raise reader.fail(path, f"{shape} has zero width", f"{names[0]} < {names[-1]}")
    elif exact[1] <= 0:
        raise reader.fail((*path, 2), f"gaussmf sigma is {floats[1]}", "sigma > 0")
    return Term(name=name, shape=shape, params=floats, exact=exact, line=reader.line(path))


def _variable(reader: Reader, path: KeyPath, value: object, is_input: bool) -> Variable:
    m = reader.mapping(
        path,
        value,
        keys=VARIABLE_KEYS,
        required=("terms", "universe"),
    )
    universe, universe_x = _universe(reader, (*path, "universe"), m["universe"])
    terms_map = reader.mapping(
        (*path, "terms"), m["terms"], expected="a mapping NAME: [shape, parameters...]"
    )
    check_set_count(reader, (*path, "terms"), terms_map, what="sets")
    if not terms_map:
        raise reader.fail((*path, "terms"), "no terms", "at least one term")
    terms = tuple(
        _term(reader, (*path, "terms", str(name)), str(name), v) for name, v in terms_map.items()
    )
    points = read_points(reader, (*path, "points"), m.get("points"), is_input)
    return Variable(universe=universe, universe_exact=universe_x, terms=terms, points=points)


def _rules(reader: Reader, value: object) -> tuple[tuple[str, str], ...]:
    path: KeyPath = ("rules",)
    seq = reader.sequence(path, value, expected="a list of [input term, output term] pairs")
    check_set_count(reader, path, seq, what="rules")
    out: list[tuple[str, str]] = []
    for i, rule in enumerate(seq):
        rp: KeyPath = (*path, i)
        pair = reader.sequence(rp, rule, expected="a pair [input term, output term]")
        if len(pair) != 2 or not all(isinstance(x, str) for x in pair):
            raise reader.fail(rp, f"got {rule!r}", "a pair of term names [input term, output term]")
        out.append((str(pair[0]), str(pair[1])))
    return tuple(out)


# --------------------------------------------------------------------------- checks


def _check_input_sets(
    reader: Reader, inp: Variable, distance: Fraction, form: Literal["terms", "partition"]
) -> None:
    """Odd count, strictly increasing peaks, the middle one at 0, a universe around [-d, 0]."""
    in_path: KeyPath = ("partition", "u") if form == "partition" else ("input", "terms")

    def where(k: int) -> KeyPath:
        return (*in_path, inp.terms[k].name) if form == "terms" else (*in_path, k)

    n = len(inp.terms)
    if n < 3 or n % 2 == 0:
        raise reader.fail(in_path, f"{n} input sets", "an odd number 2*Nf+1 >= 3 of input sets")
    peaks = [t.peak_exact for t in inp.terms]
    for k in range(n - 1):
        if not peaks[k] < peaks[k + 1]:
            raise reader.fail(
                where(k + 1),
                f"peak {float(peaks[k + 1]):g} of {inp.terms[k + 1].name} does not exceed peak "
                f"{float(peaks[k]):g} of {inp.terms[k].name}",
                "input sets listed in strictly increasing order of their peak",
            )
    if peaks[n // 2] != 0:
        raise reader.fail(
            where(n // 2),
            f"the middle input set {inp.terms[n // 2].name} peaks at {float(peaks[n // 2]):g}",
            "the middle (Nf+1-th) input set to peak at u = 0",
        )
    lo, hi = inp.universe_exact
    if not (lo <= -distance and hi > 0):
        raise reader.fail(
            ("partition", "u") if form == "partition" else ("input", "universe"),
            f"input universe [{float(lo):g}, {float(hi):g}] does not contain [-distance, 0] = "
            f"[{-float(distance):g}, 0] with room for attraction",
            "alpha_b <= -distance and beta_b > 0",
        )


def _check_rules(
    reader: Reader, inp: Variable, out: Variable, rules: tuple[tuple[str, str], ...]
) -> tuple[tuple[tuple[str, str], ...], list[str]]:
    """Known terms, exactly one rule per input set; the rules in input order and warnings."""
    seen: dict[str, int] = {}
    in_names, out_names = set(inp.names), set(out.names)
    for i, (a, b) in enumerate(rules):
        if a not in in_names:
            raise reader.fail(
                ("rules", i, 0), f"unknown input term {a!r}", "one of " + ", ".join(inp.names)
            )
        if b not in out_names:
            raise reader.fail(
                ("rules", i, 1), f"unknown output term {b!r}", "one of " + ", ".join(out.names)
            )
        if a in seen:
            raise reader.fail(
                ("rules", i, 0),
                f"input term {a!r} already has a rule (rules[{seen[a]}])",
                "exactly one rule per input term",
            )
        seen[a] = i
    for t in inp.terms:
        if t.name not in seen:
            raise reader.fail(
                ("rules",),
                f"input term {t.name!r} has no rule: where it alone fires, no rule fires",
                "exactly one rule per input term",
            )
    used = {b for _, b in rules}
    warnings = [
        f"output set {t.name!r} is used by no rule" for t in out.terms if t.name not in used
    ]
    position = {name: k for k, name in enumerate(inp.names)}
    return tuple(sorted(rules, key=lambda r: position[r[0]])), warnings


def _check_outputs_visible(reader: Reader, out: Variable, used: set[str]) -> None:
    """For the centroid: every used output set has some membership on the discrete universe."""
    grid = np.linspace(out.universe[0], out.universe[1], out.points)
    for t in out.terms:
        if t.name in used and float(np.max(membership(t, grid))) <= 0.0:
            raise reader.fail(
                ("output", "terms", t.name),
                f"output set {t.name} has zero membership on the output universe",
                "output sets that overlap the output universe",
            )


def _sweep_total(terms: Sequence[Term]) -> Callable[[Fraction], Fraction]:
    """The exact total membership of piecewise-linear ``terms``, asked at increasing points.

    Each term is zero outside its support ``[first foot, last foot]``, so only the terms whose
    support holds the point are summed: a sweep adds a term when the points reach its support
    and drops it once they pass it, so a partition costs a few terms per point, not all.
    """
    order = sorted(terms, key=lambda t: t.exact[0])
    active: list[tuple[Fraction, int, Term]] = []  # a heap by the support's right end
    nxt = 0

    def total(x: Fraction) -> Fraction:
        nonlocal nxt
        while nxt < len(order) and order[nxt].exact[0] <= x:
            heapq.heappush(active, (order[nxt].exact[-1], nxt, order[nxt]))
            nxt += 1
        while active and active[0][0] < x:
            heapq.heappop(active)
        return sum((membership_exact(t, x) for _, _, t in active), Fraction(0))

    return total


def _check_coverage(reader: Reader, spec_input: Variable, path: KeyPath) -> None:
    """Raise if some input of the universe fires no rule (total membership zero)."""
    lo, hi = spec_input.universe_exact
    if all(t.piecewise_linear for t in spec_input.terms):
        knots = input_knots(spec_input)
        total = _sweep_total(spec_input.terms)  # asked below at increasing points only

        def fail(x: Fraction) -> InputError:
            return reader.fail(
                path,
                f"no rule fires at u = {float(x):g}: every input set has zero membership there",
                "input sets that cover the whole input universe",
            )

        for k, x0 in enumerate(knots):
            if total(x0) <= 0:
                raise fail(x0)
            if k + 1 == len(knots):
                break
            x1 = knots[k + 1]
            # the total is linear on the open interval (x0, x1): its end limits follow
            # exactly from two interior values
            p1, p2 = x0 + (x1 - x0) / 3, x0 + 2 * (x1 - x0) / 3
            v1, v2 = total(p1), total(p2)
            left, right = 2 * v1 - v2, 2 * v2 - v1
            if left < 0 or right < 0 or (left == 0 and right == 0):
                raise fail(x0 if left <= 0 else x1)
        return
    grid = np.linspace(float(lo), float(hi), 20001)
    strength = np.zeros_like(grid)
    for t in spec_input.terms:
        strength += membership(t, grid)
    bad = np.nonzero(strength < 1e-12)[0]
    if bad.size:
        raise reader.fail(
            path,
            f"no rule fires near u = {grid[bad[0]]:g} (total membership below 1e-12)",
            "input sets that cover the whole input universe",
        )


# --------------------------------------------------------------------------- entry points


def parse_rules(
    data: Mapping[str, Any] | YamlDocument, *, source: str | Path | None = None
) -> RuleSpec:
    """Validate a design given as a mapping (or a parsed :class:`YamlDocument`).

    Parameters
    ----------
    data:
        The design (the structure of ``rules.yaml``). Numbers may be ints, floats,
        :class:`fractions.Fraction` or rational strings such as ``"1/3"``.
    source:
        File name used in error messages (default: the document's path, if any).

    Returns
    -------
    RuleSpec

    Raises
    ------
    RuleFileError
        With the file, line, key path and expectation of the first problem found.
    """
    doc = data if isinstance(data, YamlDocument) else None
    reader = Reader.of(doc, source=source, error=RuleFileError, magnitude=MAX_MAGNITUDE)
    raw = data.data if isinstance(data, YamlDocument) else data
    if isinstance(raw, Mapping) and {"robots", "time"} & set(raw) and "input" not in raw:
        raise reader.fail(  # a scenario given where a design is wanted
            (),
            "this is a scenario file (it has robots/time), not a rules file",
            "a rules.yaml with distance, input, output and rules (docs/rules.rst); run a"
            " scenario with fuzzynsb simulate",
        )
    root = reader.mapping(
        (),
        data.data if isinstance(data, YamlDocument) else data,
        keys=TOP_KEYS,
        required=("distance",),
        expected="a mapping with 'distance' and 'partition' or 'input'/'output'/'rules'",
    )
    distance_x = reader.number(("distance",), root["distance"], above=0)
    defuzzify = cast(
        Defuzzify,
        reader.choice(
            ("defuzzify",),
            root.get("defuzzify", "center-average"),
            DEFUZZIFY_METHODS,
            expected="center-average or centroid",
        ),
    )
    description = root.get("description")
    if description is not None:
        description = reader.string(("description",), description)
    optimize = root.get("optimize")
    if optimize is not None:
        optimize = dict(
            reader.mapping(("optimize",), optimize, expected="a mapping of optimiser options")
        )

    form: Literal["terms", "partition"]
    partition = None
    if "partition" in root:
        clash = [k for k in ("input", "output", "rules") if k in root]
        if clash:
            raise reader.fail(
                (clash[0],),
                "given together with 'partition'",
                "either 'partition' or input/output/rules",
            )
        inp, out, rules, partition = read_partition(reader, root["partition"])
        form = "partition"
    else:
        missing = [k for k in ("input", "output", "rules") if k not in root]
        if missing:
            raise reader.fail(
                (), f"missing key {missing[0]!r}", "'partition', or 'input', 'output' and 'rules'"
            )
        inp = _variable(reader, ("input",), root["input"], True)
        out = _variable(reader, ("output",), root["output"], False)
        rules = _rules(reader, root["rules"])
        form = "terms"
    _check_input_sets(reader, inp, distance_x, form)
    rules, warnings = _check_rules(reader, inp, out, rules)
    if defuzzify == "centroid":
        _check_outputs_visible(reader, out, {b for _, b in rules})
    _check_coverage(reader, inp, ("input", "terms") if form == "terms" else ("partition",))
    return RuleSpec(
        distance=float(distance_x),
        distance_exact=distance_x,
        defuzzify=defuzzify,
        input=inp,
        output=out,
        rules=rules,
        form=form,
        partition=partition,
        optimize=optimize,
        description=description,
        warnings=tuple(warnings),
        source=reader.source,
        lines=dict(reader.lines),
    )


def load_rules(path: str | Path) -> RuleSpec:
    """Read and validate a ``rules.yaml`` file.

    Raises
    ------
    RuleFileError
        If the file cannot be read, is not valid YAML, or does not describe a valid design.
    """
    return parse_rules(load_yaml(path, error=RuleFileError))


def partition_spec(
    u: Sequence[float | Fraction | str],
    a: Sequence[float | Fraction | str],
    *,
    distance: float | Fraction | str,
    defuzzify: Defuzzify = "center-average",
) -> RuleSpec:
    """Build a validated partition-of-unity design from breakpoints ``u`` and centres ``a``.

    >>> partition_spec([-10, 0, 10], [-1, 0, 1], distance=10).centers_exact
    (Fraction(-1, 1), Fraction(0, 1), Fraction(1, 1))
    """
    return parse_rules(
        {"distance": distance, "defuzzify": defuzzify, "partition": {"u": list(u), "a": list(a)}}
    )
