"""The ``partition:`` shorthand of ``rules.yaml``: breakpoints ``u`` and centres ``a``.

``partition: {u: [u_1, ..., u_n], a: [a_1, ..., a_n]}`` stands for ``n`` triangular input sets
``B_k`` peaking at ``u_k`` whose feet are the neighbouring breakpoints (so they form a partition
of unity on ``[u_1, u_n]``), ``n`` triangular output sets ``A_k`` centred on ``a_k`` and the
identity rule table ``B_k -> A_k``.

Examples
--------
>>> from fractions import Fraction
>>> inputs, outputs, universe = partition_terms(
...     (Fraction(-10), Fraction(0), Fraction(10)), (Fraction(-1), Fraction(0), Fraction(1))
... )
>>> [t.params for t in inputs]
[(-10.0, -10.0, 0.0), (-10.0, 0.0, 10.0), (0.0, 10.0, 10.0)]
>>> outputs[0].params, universe
((-2.0, -1.0, 0.0), (Fraction(-1, 1), Fraction(1, 1)))
"""

from __future__ import annotations

from collections.abc import Sized
from fractions import Fraction

from fuzzynsb.fuzzy.membership import Term
from fuzzynsb.fuzzy.spec import DEFAULT_INPUT_POINTS, DEFAULT_OUTPUT_POINTS, Variable
from fuzzynsb.io.limits import MAX_INPUT_POINTS, MAX_OUTPUT_POINTS, MAX_SETS, check_count
from fuzzynsb.io.validate import Reader
from fuzzynsb.io.yamldoc import KeyPath, format_key

__all__ = [
    "PARTITION_KEYS",
    "Partition",
    "check_set_count",
    "partition_terms",
    "read_partition",
    "read_points",
]

#: Keys of the ``partition:`` section.
PARTITION_KEYS = ("u", "a", "input_points", "output_points")

#: What :func:`read_partition` returns: input and output variables, the rules, and ``(u, a)``.
Partition = tuple[
    Variable,
    Variable,
    tuple[tuple[str, str], ...],
    tuple[tuple[Fraction, ...], tuple[Fraction, ...]],
]


def _fmt(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else str(float(x))


def _triangle(name: str, feet: tuple[Fraction, Fraction, Fraction]) -> Term:
    return Term(name, "trimf", tuple(float(x) for x in feet), feet)


def partition_terms(
    u: tuple[Fraction, ...], a: tuple[Fraction, ...]
) -> tuple[tuple[Term, ...], tuple[Term, ...], tuple[Fraction, Fraction]]:
    """Input sets ``B_k``, output sets ``A_k`` and the output universe of a partition.

    The output set ``A_k`` reaches from the previous centre to the next one (mirrored at the
    ends); where two neighbouring centres coincide, the mean spacing of the centres is used.
    """
    n = len(u)
    inputs: list[Term] = []
    outputs: list[Term] = []
    spread = (max(a) - min(a)) / (n - 1) if max(a) > min(a) else Fraction(1)
    for k in range(n):
        left = u[k - 1] if k > 0 else u[0]
        right = u[k + 1] if k < n - 1 else u[-1]
        inputs.append(_triangle(f"B{k + 1}", (left, u[k], right)))
        wl = abs(a[k] - a[k - 1]) if k > 0 else abs(a[1] - a[0])
        wr = abs(a[k + 1] - a[k]) if k < n - 1 else abs(a[-1] - a[-2])
        wl = wl or spread
        wr = wr or spread
        outputs.append(_triangle(f"A{k + 1}", (a[k] - wl, a[k], a[k] + wr)))
    lo, hi = min(a), max(a)
    if lo == hi:
        lo, hi = lo - 1, hi + 1
    return tuple(inputs), tuple(outputs), (lo, hi)


def check_set_count(reader: Reader, path: KeyPath, value: object, *, what: str) -> None:
    """Refuse more than :data:`~fuzzynsb.io.limits.MAX_SETS` sets (or rules) at ``path``.

    Checked on the list or mapping as read, before any of its items is validated.
    """
    if isinstance(value, Sized) and not isinstance(value, str):
        check_count(
            len(value),
            limit=MAX_SETS,
            key=format_key(path),
            what=what,
            file=reader.source,
            line=reader.line(path),
            hint=f"at most {MAX_SETS} {what} (Nf <= {(MAX_SETS - 1) // 2})",
        )


def read_points(reader: Reader, path: KeyPath, value: object, is_input: bool) -> int:
    """Number of points of a discrete universe (``None``: the default of that variable)."""
    if value is None:
        return DEFAULT_INPUT_POINTS if is_input else DEFAULT_OUTPUT_POINTS
    limit = MAX_INPUT_POINTS if is_input else MAX_OUTPUT_POINTS
    return reader.integer(
        path, value, minimum=3, maximum=limit, expected=f"an integer number of points in 3..{limit}"
    )


def read_partition(reader: Reader, value: object) -> Partition:
    """Validate the ``partition:`` section ``value`` into variables, rules and ``(u, a)``."""
    path: KeyPath = ("partition",)
    m = reader.mapping(
        path,
        value,
        keys=PARTITION_KEYS,
        required=("u", "a"),
    )
    check_set_count(reader, (*path, "u"), m["u"], what="breakpoints")
    check_set_count(reader, (*path, "a"), m["a"], what="centres")
    u = reader.numbers((*path, "u"), m["u"])
    a = reader.numbers((*path, "a"), m["a"])
    if len(u) != len(a):
        raise reader.fail(
            path, f"u has {len(u)} numbers but a has {len(a)}", "u and a of equal length"
        )
    if len(u) < 3 or len(u) % 2 == 0:
        raise reader.fail(
            (*path, "u"), f"{len(u)} breakpoints", "an odd number 2*Nf+1 >= 3 of breakpoints"
        )
    for k in range(len(u) - 1):
        if not u[k] < u[k + 1]:
            raise reader.fail(
                (*path, "u", k + 1),
                f"breakpoint {_fmt(u[k + 1])} does not exceed {_fmt(u[k])}",
                "strictly increasing breakpoints",
            )
    inputs, outputs, out_universe = partition_terms(u, a)
    in_points = read_points(reader, (*path, "input_points"), m.get("input_points"), True)
    out_points = read_points(reader, (*path, "output_points"), m.get("output_points"), False)
    inp = Variable((float(u[0]), float(u[-1])), (u[0], u[-1]), inputs, in_points)
    out = Variable(
        (float(out_universe[0]), float(out_universe[1])), out_universe, outputs, out_points
    )
    rules = tuple((t.name, s.name) for t, s in zip(inputs, outputs, strict=True))
    return inp, out, rules, (u, a)
