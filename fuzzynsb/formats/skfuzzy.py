"""scikit-fuzzy ``ControlSystem`` objects: a design from one, and one from a design.

:func:`from_control_system` reads a SISO system -- one ``Antecedent``, one ``Consequent``, one
rule ``Rule(u[A], f[B])`` per input term -- and recovers each membership function's shape
and parameters from its sampled values (scikit-fuzzy keeps only the samples): a candidate
``trimf``, ``trapmf`` or ``gaussmf`` is accepted only if scikit-fuzzy's own function gives back
the same samples (to 1e-9). The desired distance ``d`` is not part of a control system: pass
it. The consequent's ``defuzzify_method`` must be ``centroid`` (fuzzynsb's ``centroid``); pass
``defuzzify="center-average"`` to read the consequent sets' peaks as the centres of eq. (3)
instead. :func:`to_control_system` is :func:`fuzzynsb.fuzzy.design.control_system`.

Examples
--------
>>> from fuzzynsb.fuzzy.rules import partition_spec
>>> spec = partition_spec([-10, 0, 10], [-1, 0, 1], distance=10)
>>> back = from_control_system(to_control_system(spec), distance=10, defuzzify="center-average")
>>> back.input == spec.input, back.centers_exact == spec.centers_exact
(True, True)
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from fuzzynsb.errors import InputError
from fuzzynsb.formats.draft import Draft, DraftTerm, DraftVariable, draft_to_spec
from fuzzynsb.formats.metadata import Metadata
from fuzzynsb.fuzzy.design import control_system
from fuzzynsb.fuzzy.spec import Defuzzify, RuleSpec

__all__ = ["from_control_system", "recover_term", "to_control_system"]

FloatArray = NDArray[np.float64]

#: Largest difference from the given samples of a recovered membership function.
TOLERANCE = 1e-9


def to_control_system(spec: RuleSpec) -> Any:
    """scikit-fuzzy's ``ControlSystem`` of ``spec`` (antecedent ``u``, consequent ``f``)."""
    return control_system(spec)


def _snap(v: float) -> str:
    """The shortest decimal within 1e-9 (relative) of ``v``."""
    for digits in range(13):
        r = round(v, digits)
        if abs(r - v) <= 1e-9 * max(1.0, abs(v)):
            return repr(float(r)) if digits else str(int(r))
    return repr(v)


def _reproduces(shape: str, params: list[str], x: FloatArray, y: FloatArray) -> bool:
    import skfuzzy

    p = [float(Fraction(v)) for v in params]
    if shape == "gaussmf":
        if p[1] <= 0:
            return False
        z = skfuzzy.gaussmf(x, p[0], p[1])
    elif any(b < a for a, b in itertools.pairwise(p)) or p[0] == p[-1]:
        return False
    else:
        z = (skfuzzy.trimf if shape == "trimf" else skfuzzy.trapmf)(x, p)
    return bool(np.max(np.abs(z - y)) <= TOLERANCE)


def _line_root(x: FloatArray, y: FloatArray, idx: list[int], level: float) -> float | None:
    """Where the line through the first and last samples ``idx`` reaches ``level``."""
    if len(idx) < 2:
        return None
    i, j = idx[0], idx[-1]
    slope = (y[j] - y[i]) / (x[j] - x[i])
    return None if slope == 0 else float(x[i] + (level - y[i]) / slope)


def recover_term(x: FloatArray, y: FloatArray) -> tuple[str, tuple[str, ...]] | None:
    """The shape and parameters (decimal texts) whose samples on ``x`` are ``y``, or ``None``."""
    top = np.nonzero(y >= 1.0 - 1e-12)[0]
    candidates: list[tuple[str, list[str]]] = []
    if top.size:
        b_i, c_i = int(top[0]), int(top[-1])
        rise = [i for i in range(b_i) if 0 < y[i] < 1]
        fall = [i for i in range(c_i + 1, len(x)) if 0 < y[i] < 1]
        pos = np.nonzero(y > 0)[0]
        first, last = int(pos[0]), int(pos[-1])
        a = _line_root(x, y, rise, 0.0)
        if a is None:
            a = float(x[first - 1]) if first > 0 else float(x[0])
        b = _line_root(x, y, rise, 1.0) if rise else float(x[b_i])
        d = _line_root(x, y, fall, 0.0)
        if d is None:
            d = float(x[last + 1]) if last + 1 < len(x) else float(x[-1])
        c = _line_root(x, y, fall, 1.0) if fall else float(x[c_i])
        if b is not None and c is not None:
            pts = [_snap(v) for v in (a, b, c, d)]
            if pts[1] == pts[2]:
                candidates.append(("trimf", [pts[0], pts[1], pts[3]]))
            candidates.append(("trapmf", pts))
    pos = np.nonzero(y > 0)[0]
    if pos.size >= 4:  # the lines through the first two and the last two positive samples
        i, j = int(pos[0]), int(pos[-1])
        a2 = _line_root(x, y, [i, i + 1], 0.0)
        b2 = _line_root(x, y, [i, i + 1], 1.0)
        c2 = _line_root(x, y, [j - 1, j], 1.0)
        d2 = _line_root(x, y, [j - 1, j], 0.0)
        if y[i] >= 1.0 - 1e-12:  # a left shoulder: flat from the universe's start
            a2 = b2 = float(x[0])
        if y[j] >= 1.0 - 1e-12:
            c2 = d2 = float(x[-1])
        if None not in (a2, b2, c2, d2):
            pts = [_snap(float(v)) for v in (a2, b2, c2, d2)]  # type: ignore[arg-type]
            if pts[1] == pts[2]:
                candidates.append(("trimf", [pts[0], pts[1], pts[3]]))
            candidates.append(("trapmf", pts))
    keep = y > 1e-6
    if np.count_nonzero(keep) >= 3:
        with np.errstate(all="ignore"):
            coef = np.polyfit(x[keep], np.log(y[keep]), 2)
        if coef[0] < 0:
            s2 = -1.0 / (2.0 * coef[0])
            candidates.append(("gaussmf", [_snap(coef[1] * s2), _snap(float(np.sqrt(s2)))]))
    for shape, params in candidates:
        if _reproduces(shape, params, x, y):
            return shape, tuple(params)
    return None


def _variable(var: Any, role: str) -> DraftVariable:
    x = np.asarray(var.universe, dtype=np.float64)
    out = DraftVariable(str(var.label), (_snap(float(x[0])), _snap(float(x[-1]))), None)
    for name, term in var.terms.items():
        found = recover_term(x, np.asarray(term.mf, dtype=np.float64))
        if found is None:
            raise InputError(
                f"the membership function of {role} term {name!r} is not a trimf, trapmf or "
                "gaussmf on its universe",
                key=f"{var.label}[{name}]",
                expected="terms built with skfuzzy.trimf, trapmf or gaussmf",
            )
        out.terms.append(DraftTerm(str(name), found[0], found[1], None))  # type: ignore[arg-type]
    return out


def from_control_system(
    system: Any, *, distance: float | Fraction | str, defuzzify: Defuzzify | None = None
) -> RuleSpec:
    """A validated design from a scikit-fuzzy ``ControlSystem``.

    Raises
    ------
    InputError
        For more than one antecedent or consequent, a rule that is not ``u[A] -> f[B]``
        (AND, OR, NOT, a weight other than 1), a consequent method other than centroid with
        maximum accumulation (unless ``defuzzify`` is given), or an unrecognised membership.
    """
    ants, cons = list(system.antecedents), list(system.consequents)
    if len(ants) != 1 or len(cons) != 1:
        raise InputError(
            f"{len(ants)} antecedents and {len(cons)} consequents",
            key="ControlSystem",
            expected="one antecedent and one consequent",
        )
    (ant,), (con,) = ants, cons
    if defuzzify is None:
        from skfuzzy.control import accumulation_max

        if con.defuzzify_method != "centroid" or con.accumulation_method is not accumulation_max:
            raise InputError(
                f"consequent defuzzify_method {con.defuzzify_method!r}",
                key=str(con.label),
                expected="centroid with the default maximum accumulation, or defuzzify= given",
            )
        defuzzify = "centroid"
    rules: list[tuple[str, str, int | None]] = []
    for k, rule in enumerate(system.rules):
        antecedent = rule.antecedent
        consequent = list(rule.consequent)
        term = getattr(antecedent, "parent", None)
        if term is not ant or len(consequent) != 1 or consequent[0].term.parent is not con:
            raise InputError(
                f"rule {k} is {rule}",
                key=f"rules[{k}]",
                expected="Rule(u[A], f[B]): one antecedent term, one consequent term",
            )
        if consequent[0].weight != 1:
            raise InputError(
                f"rule {k} has weight {consequent[0].weight}",
                key=f"rules[{k}]",
                expected="rule weights of 1",
            )
        rules.append((str(antecedent.label), str(consequent[0].term.label), None))
    draft = Draft(
        source=None,
        input=_variable(ant, "antecedent"),
        output=_variable(con, "consequent"),
        rules=rules,
        defuzzify=defuzzify,
    )
    draft.meta = Metadata(input_points=len(ant.universe), output_points=len(con.universe))
    d = distance if isinstance(distance, Fraction) else Fraction(str(distance))
    return draft_to_spec(draft, distance=d)
