"""Parse and validate a ``rules.yaml`` design file into a :class:`RuleSpec`.

A design file describes the SISO Mamdani controller of the paper: the input ``u = s - d``
(distance error), ``2*Nf + 1`` input sets listed in increasing order of their peak, output sets,
and one rule ``IF u is B_k THEN f is A_{r(k)}`` per input set. Two forms are accepted:

* the full form with ``input``, ``output`` and ``rules``;
* the shorthand ``partition: {u: [...], a: [...]}``, which generates triangular input sets that
  form a partition of unity, output sets centred on ``a`` and the identity rule table.

Numbers are kept twice: as floats, and exactly as written in the file (``0.1`` is 1/10; a
string ``"1/3"`` is also accepted as an exact rational). Every problem raises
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

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal

import numpy as np

from fuzzynsb.errors import RuleFileError
from fuzzynsb.fuzzy.membership import membership, membership_exact
from fuzzynsb.io.yamldoc import KeyPath, YamlDocument, format_key, load_yaml

__all__ = [
    "DEFAULT_INPUT_POINTS",
    "DEFAULT_OUTPUT_POINTS",
    "DEFUZZIFY_METHODS",
    "SHAPES",
    "RuleSpec",
    "Term",
    "Variable",
    "input_knots",
    "load_rules",
    "parse_rules",
    "partition_spec",
    "spec_to_dict",
    "spec_to_yaml",
]

#: Membership shapes and their parameter names (scikit-fuzzy's meaning).
SHAPES: dict[str, tuple[str, ...]] = {
    "trimf": ("a", "b", "c"),
    "trapmf": ("a", "b", "c", "d"),
    "gaussmf": ("mean", "sigma"),
}
#: Defuzzification methods: eq. (3) of the paper, or scikit-fuzzy's Mamdani centroid.
DEFUZZIFY_METHODS = ("center-average", "centroid")
#: Default number of points of the discrete universes handed to scikit-fuzzy.
DEFAULT_INPUT_POINTS = 601
DEFAULT_OUTPUT_POINTS = 201

Defuzzify = Literal["center-average", "centroid"]

_TOP_KEYS = {
    "distance",
    "defuzzify",
    "input",
    "output",
    "rules",
    "partition",
    "optimize",
    "description",
}
_VAR_KEYS = {"universe", "terms", "points"}
_PARTITION_KEYS = {"u", "a", "input_points", "output_points"}


@dataclass(frozen=True)
class Term:
    """One fuzzy set.

    Attributes
    ----------
    name:
        Label used by the rules.
    shape:
        ``trimf``, ``trapmf`` or ``gaussmf``.
    params:
        Parameters as floats, in scikit-fuzzy's order.
    exact:
        The same parameters as exact rationals, read from the file's text.
    line:
        Line of the definition in the file, if known.
    """

    name: str
    shape: str
    params: tuple[float, ...]
    exact: tuple[Fraction, ...]
    line: int | None = field(default=None, compare=False)

    @property
    def peak_exact(self) -> Fraction:
        """Peak (trimf), middle of the plateau (trapmf) or mean (gaussmf), exactly."""
        if self.shape == "trimf":
            return self.exact[1]
        if self.shape == "trapmf":
            return (self.exact[1] + self.exact[2]) / 2
        return self.exact[0]

    @property
    def peak(self) -> float:
        """:attr:`peak_exact` as a float."""
        return float(self.peak_exact)

    @property
    def piecewise_linear(self) -> bool:
        """Whether the membership function is piecewise linear."""
        return self.shape in ("trimf", "trapmf")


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
        The raw ``optimize:`` section (validated by :mod:`fuzzynsb.optimize.search`), or ``None``.
    warnings:
        Non-fatal remarks (unused output sets, ...).
    source:
        File the spec came from, if any.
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


# --------------------------------------------------------------------------- parsing helpers


class _Ctx:
    """Error context: the document (for lines) and the source name."""

    def __init__(self, doc: YamlDocument | None, source: Path | None) -> None:
        self.doc = doc
        self.source = source

    def line(self, path: KeyPath) -> int | None:
        return None if self.doc is None else self.doc.line(path)

    def raw(self, path: KeyPath) -> str | None:
        return None if self.doc is None else self.doc.raw.get(path)

    def error(self, path: KeyPath, message: str, expected: str | None = None) -> RuleFileError:
        return RuleFileError(
            message,
            file=self.source,
            line=self.line(path),
            key=format_key(path) or None,
            expected=expected,
        )


def _type_name(value: object) -> str:
    if value is None:
        return "nothing (null)"
    return type(value).__name__


def _number(ctx: _Ctx, path: KeyPath, value: object) -> tuple[float, Fraction]:
    """Read a finite number as (float, exact Fraction from its text)."""
    if isinstance(value, bool) or value is None:
        raise ctx.error(path, f"got {_type_name(value)} {value!r}", "a finite number")
    exact: Fraction
    if isinstance(value, Fraction):
        exact = value
    elif isinstance(value, int):
        exact = Fraction(value)
    elif isinstance(value, float):
        if not math.isfinite(value):
            raise ctx.error(path, f"got non-finite number {value!r}", "a finite number")
        raw = ctx.raw(path)
        try:
            exact = Fraction(raw.strip()) if raw is not None else Fraction(repr(value))
        except (ValueError, ZeroDivisionError):
            exact = Fraction(repr(value))
        if float(exact) != value:  # the text did not denote this float: trust the float
            exact = Fraction(repr(value))
    elif isinstance(value, str):
        text = value.strip()
        try:
            exact = Fraction(text)
        except (ValueError, ZeroDivisionError):
            low = text.lower().lstrip("+-")
            if low in {"inf", "infinity", "nan", ".inf", ".nan"}:
                raise ctx.error(
                    path, f"got non-finite number {value!r}", "a finite number"
                ) from None
            raise ctx.error(
                path, f"got text {value!r}", "a finite number (or an exact rational like '1/3')"
            ) from None
    else:
        raise ctx.error(path, f"got {_type_name(value)}", "a finite number")
    return float(exact), exact


def _mapping(ctx: _Ctx, path: KeyPath, value: object, what: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise ctx.error(path, f"got {_type_name(value)}", what)
    return value


def _sequence(ctx: _Ctx, path: KeyPath, value: object, what: str) -> Sequence[Any]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise ctx.error(path, f"got {_type_name(value)}", what)
    return value


def _check_keys(
    ctx: _Ctx, path: KeyPath, value: Mapping[str, Any], allowed: set[str], required: set[str]
) -> None:
    for key in value:
        if not isinstance(key, str) or key not in allowed:
            raise ctx.error(
                (*path, str(key)), f"unknown key {key!r}", "one of " + ", ".join(sorted(allowed))
            )
    for key in sorted(required):
        if key not in value:
            raise ctx.error(path, f"missing key {key!r}", f"a {key!r} entry")


def _points(ctx: _Ctx, path: KeyPath, value: object, default: int) -> int:
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, int) or value < 3:
        raise ctx.error(path, f"got {value!r}", "an integer number of points >= 3")
    return value


def _universe(
    ctx: _Ctx, path: KeyPath, value: object
) -> tuple[tuple[float, float], tuple[Fraction, Fraction]]:
    seq = _sequence(ctx, path, value, "a list [low, high]")
    if len(seq) != 2:
        raise ctx.error(path, f"got {len(seq)} numbers", "exactly two numbers [low, high]")
    lo, lo_x = _number(ctx, (*path, 0), seq[0])
    hi, hi_x = _number(ctx, (*path, 1), seq[1])
    if not lo_x < hi_x:
        raise ctx.error(path, f"low {lo} is not below high {hi}", "low < high")
    return (lo, hi), (lo_x, hi_x)


def _term(ctx: _Ctx, path: KeyPath, name: str, value: object) -> Term:
    seq = _sequence(ctx, path, value, "a list [shape, parameters...] such as [trimf, -1, 0, 1]")
    if not seq:
        raise ctx.error(path, "empty definition", "[shape, parameters...]")
    shape = seq[0]
    if not isinstance(shape, str) or shape not in SHAPES:
        raise ctx.error((*path, 0), f"unknown shape {shape!r}", "one of " + ", ".join(SHAPES))
    names = SHAPES[shape]
    params = seq[1:]
    if len(params) != len(names):
        raise ctx.error(
            path,
            f"{shape} takes {len(names)} parameters, got {len(params)}",
            f"[{shape}, {', '.join(names)}]",
        )
    pairs = [_number(ctx, (*path, i + 1), v) for i, v in enumerate(params)]
    floats = tuple(p[0] for p in pairs)
    exact = tuple(p[1] for p in pairs)
    if shape in ("trimf", "trapmf"):
        if any(exact[i] > exact[i + 1] for i in range(len(exact) - 1)):
            raise ctx.error(
                path,
                f"{shape} parameters {list(floats)} are not sorted",
                " <= ".join(names) + " (scikit-fuzzy's order)",
            )
        if exact[0] == exact[-1]:
            raise ctx.error(path, f"{shape} has zero width", f"{names[0]} < {names[-1]}")
    elif exact[1] <= 0:
        raise ctx.error((*path, 2), f"gaussmf sigma is {floats[1]}", "sigma > 0")
    return Term(name=name, shape=shape, params=floats, exact=exact, line=ctx.line(path))


def _variable(ctx: _Ctx, path: KeyPath, value: object, default_points: int) -> Variable:
    m = _mapping(ctx, path, value, "a mapping with 'universe' and 'terms'")
    _check_keys(ctx, path, m, _VAR_KEYS, {"universe", "terms"})
    universe, universe_x = _universe(ctx, (*path, "universe"), m["universe"])
    terms_map = _mapping(
        ctx, (*path, "terms"), m["terms"], "a mapping NAME: [shape, parameters...]"
    )
    if not terms_map:
        raise ctx.error((*path, "terms"), "no terms", "at least one term")
    terms = tuple(
        _term(ctx, (*path, "terms", str(name)), str(name), v) for name, v in terms_map.items()
    )
    points = _points(ctx, (*path, "points"), m.get("points"), default_points)
    return Variable(universe=universe, universe_exact=universe_x, terms=terms, points=points)


def _rules(ctx: _Ctx, value: object) -> tuple[tuple[str, str], ...]:
    path: KeyPath = ("rules",)
    seq = _sequence(ctx, path, value, "a list of [input term, output term] pairs")
    out: list[tuple[str, str]] = []
    for i, rule in enumerate(seq):
        rp: KeyPath = (*path, i)
        pair = _sequence(ctx, rp, rule, "a pair [input term, output term]")
        if len(pair) != 2 or not all(isinstance(x, str) for x in pair):
            raise ctx.error(rp, f"got {rule!r}", "a pair of term names [input term, output term]")
        out.append((str(pair[0]), str(pair[1])))
    return tuple(out)


def _fmt(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else str(float(x))


def _partition_terms(
    u: tuple[Fraction, ...], a: tuple[Fraction, ...]
) -> tuple[tuple[Term, ...], tuple[Term, ...], tuple[Fraction, Fraction]]:
    n = len(u)
    inputs: list[Term] = []
    outputs: list[Term] = []
    spread = (max(a) - min(a)) / (n - 1) if max(a) > min(a) else Fraction(1)
    for k in range(n):
        left = u[k - 1] if k > 0 else u[0]
        right = u[k + 1] if k < n - 1 else u[-1]
        ex = (left, u[k], right)
        inputs.append(Term(f"B{k + 1}", "trimf", tuple(float(x) for x in ex), ex))
        wl = abs(a[k] - a[k - 1]) if k > 0 else abs(a[1] - a[0])
        wr = abs(a[k + 1] - a[k]) if k < n - 1 else abs(a[-1] - a[-2])
        wl = wl or spread
        wr = wr or spread
        ey = (a[k] - wl, a[k], a[k] + wr)
        outputs.append(Term(f"A{k + 1}", "trimf", tuple(float(x) for x in ey), ey))
    lo, hi = min(a), max(a)
    if lo == hi:
        lo, hi = lo - 1, hi + 1
    return tuple(inputs), tuple(outputs), (lo, hi)


def _partition(
    ctx: _Ctx, value: object
) -> tuple[
    Variable,
    Variable,
    tuple[tuple[str, str], ...],
    tuple[tuple[Fraction, ...], tuple[Fraction, ...]],
]:
    path: KeyPath = ("partition",)
    m = _mapping(ctx, path, value, "a mapping {u: [...], a: [...]}")
    _check_keys(ctx, path, m, _PARTITION_KEYS, {"u", "a"})
    vals: dict[str, tuple[Fraction, ...]] = {}
    for key in ("u", "a"):
        seq = _sequence(ctx, (*path, key), m[key], "a list of numbers")
        vals[key] = tuple(_number(ctx, (*path, key, i), v)[1] for i, v in enumerate(seq))
    u, a = vals["u"], vals["a"]
    if len(u) != len(a):
        raise ctx.error(
            path, f"u has {len(u)} numbers but a has {len(a)}", "u and a of equal length"
        )
    if len(u) < 3 or len(u) % 2 == 0:
        raise ctx.error(
            (*path, "u"), f"{len(u)} breakpoints", "an odd number 2*Nf+1 >= 3 of breakpoints"
        )
    for k in range(len(u) - 1):
        if not u[k] < u[k + 1]:
            raise ctx.error(
                (*path, "u", k + 1),
                f"breakpoint {_fmt(u[k + 1])} does not exceed {_fmt(u[k])}",
                "strictly increasing breakpoints",
            )
    inputs, outputs, out_universe = _partition_terms(u, a)
    in_points = _points(ctx, (*path, "input_points"), m.get("input_points"), DEFAULT_INPUT_POINTS)
    out_points = _points(
        ctx, (*path, "output_points"), m.get("output_points"), DEFAULT_OUTPUT_POINTS
    )
    inp = Variable((float(u[0]), float(u[-1])), (u[0], u[-1]), inputs, in_points)
    out = Variable(
        (float(out_universe[0]), float(out_universe[1])), out_universe, outputs, out_points
    )
    rules = tuple((t.name, s.name) for t, s in zip(inputs, outputs, strict=True))
    return inp, out, rules, (u, a)


# --------------------------------------------------------------------------- coverage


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


def _check_coverage(ctx: _Ctx, spec_input: Variable, path: KeyPath) -> None:
    """Raise if some input of the universe fires no rule (total membership zero)."""
    lo, hi = spec_input.universe_exact
    if all(t.piecewise_linear for t in spec_input.terms):
        knots = input_knots(spec_input)

        def total(x: Fraction) -> Fraction:
            return sum((membership_exact(t, x) for t in spec_input.terms), Fraction(0))

        def fail(x: Fraction) -> RuleFileError:
            return ctx.error(
                path,
                f"no rule fires at u = {float(x):g}: every input set has zero membership there",
                "input sets that cover the whole input universe",
            )

        for x in knots:
            if total(x) <= 0:
                raise fail(x)
        for x0, x1 in itertools.pairwise(knots):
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
        raise ctx.error(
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
    raw: Any = doc.data if doc is not None else data
    src = Path(source) if source is not None else (doc.path if doc is not None else None)
    ctx = _Ctx(doc, src)
    root = _mapping(
        ctx, (), raw, "a mapping with 'distance' and 'partition' or 'input'/'output'/'rules'"
    )
    _check_keys(ctx, (), root, _TOP_KEYS, {"distance"})
    distance, distance_x = _number(ctx, ("distance",), root["distance"])
    if distance_x <= 0:
        raise ctx.error(("distance",), f"got {distance:g}", "a desired distance > 0")
    defuzzify = root.get("defuzzify", "center-average")
    if defuzzify not in DEFUZZIFY_METHODS:
        raise ctx.error(("defuzzify",), f"got {defuzzify!r}", "center-average or centroid")
    description = root.get("description")
    if description is not None and not isinstance(description, str):
        raise ctx.error(("description",), f"got {_type_name(description)}", "a string")
    optimize = root.get("optimize")
    if optimize is not None:
        optimize = dict(_mapping(ctx, ("optimize",), optimize, "a mapping of optimiser options"))

    form: Literal["terms", "partition"]
    partition = None
    if "partition" in root:
        clash = sorted({"input", "output", "rules"} & set(root))
        if clash:
            raise ctx.error(
                (clash[0],),
                "given together with 'partition'",
                "either 'partition' or input/output/rules",
            )
        inp, out, rules, partition = _partition(ctx, root["partition"])
        form = "partition"
    else:
        missing = [k for k in ("input", "output", "rules") if k not in root]
        if missing:
            raise ctx.error(
                (), f"missing key {missing[0]!r}", "'partition', or 'input', 'output' and 'rules'"
            )
        inp = _variable(ctx, ("input",), root["input"], DEFAULT_INPUT_POINTS)
        out = _variable(ctx, ("output",), root["output"], DEFAULT_OUTPUT_POINTS)
        rules = _rules(ctx, root["rules"])
        form = "terms"

    in_path: KeyPath = ("partition", "u") if form == "partition" else ("input", "terms")
    # ---- input sets: odd count, increasing peaks, zero in the middle
    n = len(inp.terms)
    if n < 3 or n % 2 == 0:
        raise ctx.error(in_path, f"{n} input sets", "an odd number 2*Nf+1 >= 3 of input sets")
    peaks = [t.peak_exact for t in inp.terms]
    for k in range(n - 1):
        if not peaks[k] < peaks[k + 1]:
            name = inp.terms[k + 1].name
            p = (*in_path, name) if form == "terms" else (*in_path, k + 1)
            raise ctx.error(
                p,
                f"peak {float(peaks[k + 1]):g} of {name} does not exceed peak "
                f"{float(peaks[k]):g} of {inp.terms[k].name}",
                "input sets listed in strictly increasing order of their peak",
            )
    mid = inp.terms[n // 2]
    if peaks[n // 2] != 0:
        p = (*in_path, mid.name) if form == "terms" else (*in_path, n // 2)
        raise ctx.error(
            p,
            f"the middle input set {mid.name} peaks at {float(peaks[n // 2]):g}",
            "the middle (Nf+1-th) input set to peak at u = 0",
        )
    lo, hi = inp.universe_exact
    uni_path: KeyPath = ("partition", "u") if form == "partition" else ("input", "universe")
    if not (lo <= -distance_x and hi > 0):
        raise ctx.error(
            uni_path,
            f"input universe [{float(lo):g}, {float(hi):g}] does not contain [-distance, 0] = "
            f"[{-distance:g}, 0] with room for attraction",
            "alpha_b <= -distance and beta_b > 0",
        )
    # ---- rules: known terms, one per input term, in input order
    warnings: list[str] = []
    in_names, out_names = set(inp.names), set(out.names)
    seen: dict[str, int] = {}
    for i, (a, b) in enumerate(rules):
        if a not in in_names:
            raise ctx.error(
                ("rules", i, 0), f"unknown input term {a!r}", "one of " + ", ".join(inp.names)
            )
        if b not in out_names:
            raise ctx.error(
                ("rules", i, 1), f"unknown output term {b!r}", "one of " + ", ".join(out.names)
            )
        if a in seen:
            raise ctx.error(
                ("rules", i, 0),
                f"input term {a!r} already has a rule (rules[{seen[a]}])",
                "exactly one rule per input term",
            )
        seen[a] = i
    for t in inp.terms:
        if t.name not in seen:
            raise ctx.error(
                ("rules",),
                f"input term {t.name!r} has no rule: where it alone fires, no rule fires",
                "exactly one rule per input term",
            )
    used = {b for _, b in rules}
    for t in out.terms:
        if t.name not in used:
            warnings.append(f"output set {t.name!r} is used by no rule")
    rules = tuple(sorted(rules, key=lambda r: inp.names.index(r[0])))
    # ---- output sets must have some membership on the (discrete) output universe
    if defuzzify == "centroid":
        grid = np.linspace(out.universe[0], out.universe[1], out.points)
        for t in out.terms:
            if t.name in used and float(np.max(membership(t, grid))) <= 0.0:
                raise ctx.error(
                    ("output", "terms", t.name),
                    f"output set {t.name} has zero membership on the output universe",
                    "output sets that overlap the output universe",
                )
    _check_coverage(ctx, inp, ("input", "terms") if form == "terms" else ("partition",))
    return RuleSpec(
        distance=distance,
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
        source=src,
        lines=dict(doc.lines) if doc is not None else {},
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


# --------------------------------------------------------------------------- writing


def _yaml_number(x: Fraction) -> float | int | str:
    if x.denominator == 1:
        return int(x)
    f = float(x)
    if Fraction(repr(f)) == x:
        return f
    return f"{x.numerator}/{x.denominator}"


def spec_to_dict(spec: RuleSpec) -> dict[str, Any]:
    """A plain mapping that :func:`parse_rules` turns back into ``spec`` (exact numbers kept)."""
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


def spec_to_yaml(spec: RuleSpec) -> str:
    """Render ``spec`` as ``rules.yaml`` text (round-trips through :func:`parse_rules`)."""
    import yaml

    class _Dumper(yaml.SafeDumper):
        pass

    def _list(dumper: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
        flow = all(not isinstance(x, (list, dict)) for x in data)
        return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)

    _Dumper.add_representer(list, _list)
    return yaml.dump(spec_to_dict(spec), Dumper=_Dumper, sort_keys=False, allow_unicode=True)
