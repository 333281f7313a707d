"""Designs from scikit-fuzzy ``ControlSystem`` objects built by hand, and back."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import skfuzzy
from skfuzzy import control as ctrl

from fuzzynsb.errors import InputError
from fuzzynsb.formats import from_control_system, to_control_system
from fuzzynsb.fuzzy.constants import derive_constants
from fuzzynsb.fuzzy.design import build_design
from fuzzynsb.fuzzy.rules import load_rules

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _system(extra_rule: object = None, weight: float = 1.0) -> ctrl.ControlSystem:
    u = ctrl.Antecedent(np.linspace(-10, 30, 401), "u")
    f = ctrl.Consequent(np.linspace(-1, 1, 201), "f")
    u["N"] = skfuzzy.trimf(u.universe, [-10, -10, 0])
    u["Z"] = skfuzzy.trapmf(u.universe, [-10, -1, 1, 10])
    u["P"] = skfuzzy.gaussmf(u.universe, 30, 8)
    f["N"] = skfuzzy.trimf(f.universe, [-1, -0.5, 0])
    f["Z"] = skfuzzy.trimf(f.universe, [-0.5, 0, 0.5])
    f["P"] = skfuzzy.trimf(f.universe, [0, 0.5, 1])
    rules = [ctrl.Rule(u[n], f[n]) for n in ("N", "Z")]
    rules.append(ctrl.Rule(u["P"], f["P"] % weight))
    if extra_rule == "or":
        rules[0] = ctrl.Rule(u["N"] | u["Z"], f["N"])
    return ctrl.ControlSystem(rules)


def test_hand_built_system_is_read_with_its_shapes() -> None:
    spec = from_control_system(_system(), distance=10)
    assert [(t.shape, t.params) for t in spec.input.terms] == [
        ("trimf", (-10.0, -10.0, 0.0)),
        ("trapmf", (-10.0, -1.0, 1.0, 10.0)),
        ("gaussmf", (30.0, 8.0)),
    ]
    assert spec.defuzzify == "centroid" and spec.input.points == 401
    # and it computes what scikit-fuzzy computes
    sim = ctrl.ControlSystemSimulation(_system())
    design = build_design(spec)
    for x in (-8.0, -2.5, 0.0, 4.0, 17.0, 29.0):
        sim.input["u"] = x
        sim.compute()
        assert design.force([x])[0] == pytest.approx(sim.output["f"], abs=1e-9)


@pytest.mark.parametrize("name", ["paper", "trapezoids", "wiggly", "gaussian", "nf2"])
def test_examples_round_trip_through_control_system(name: str) -> None:
    spec = load_rules(EXAMPLES / f"{name}.yaml")
    back = from_control_system(
        to_control_system(spec), distance=spec.distance_exact, defuzzify=spec.defuzzify
    )
    a, b = build_design(spec), build_design(back)
    assert derive_constants(a).to_dict() == derive_constants(b).to_dict()
    u = np.linspace(*spec.input.universe, 301)
    np.testing.assert_allclose(a.force(u), b.force(u), rtol=0, atol=1e-12)


def test_refusals() -> None:
    with pytest.raises(InputError, match="one antecedent term"):
        from_control_system(_system("or"), distance=10)
    with pytest.raises(InputError, match="weight"):
        from_control_system(_system(weight=0.5), distance=10)
    u = ctrl.Antecedent(np.linspace(-10, 10, 201), "u")
    f = ctrl.Consequent(np.linspace(-1, 1, 201), "f")
    u["N"] = skfuzzy.sigmf(u.universe, 0, -1)
    u["Z"] = skfuzzy.trimf(u.universe, [-10, 0, 10])
    u["P"] = skfuzzy.sigmf(u.universe, 0, 1)
    f["A"] = skfuzzy.trimf(f.universe, [-1, 0, 1])
    system = ctrl.ControlSystem([ctrl.Rule(u[n], f["A"]) for n in ("N", "Z", "P")])
    with pytest.raises(InputError, match="not a trimf, trapmf or gaussmf"):
        from_control_system(system, distance=10)
    f.defuzzify_method = "mom"
    with pytest.raises(InputError, match="mom"):
        from_control_system(system, distance=10)
