"""The swarm: pair dynamics (eq. 8), the NSB composition and the simulation engine.

Holds the vectorised pair field and pure aggregation, the null-space-based composition of the
obstacle, goal and swarm tasks, the ``scenario.yaml`` parser and the step loop with its
metrics. The public API is re-exported here, except
:func:`fuzzynsb.swarm.simulate.simulate` (a package attribute of that name would hide its
module).

May import: :mod:`fuzzynsb.errors`, :mod:`fuzzynsb.io`, :mod:`fuzzynsb.fuzzy`,
:mod:`fuzzynsb.bounds`, numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from fuzzynsb.io.lazy import lazy_exports

# Explicit re-exports for type checkers and IDEs; at run time each name is imported on first
# use (:pep:`562`), so importing one module of this package does not import the others.
if TYPE_CHECKING:
    from fuzzynsb.swarm.dynamics import AggregationRun as AggregationRun
    from fuzzynsb.swarm.dynamics import ForceFunction as ForceFunction
    from fuzzynsb.swarm.dynamics import SwarmShape as SwarmShape
    from fuzzynsb.swarm.dynamics import aggregate as aggregate
    from fuzzynsb.swarm.dynamics import aggregation_velocity as aggregation_velocity
    from fuzzynsb.swarm.dynamics import euler as euler
    from fuzzynsb.swarm.dynamics import min_pair_distance as min_pair_distance
    from fuzzynsb.swarm.dynamics import pair_field as pair_field
    from fuzzynsb.swarm.dynamics import swarm_shape as swarm_shape
    from fuzzynsb.swarm.nsb import DEFAULT_RCOND as DEFAULT_RCOND
    from fuzzynsb.swarm.nsb import NSBVelocity as NSBVelocity
    from fuzzynsb.swarm.nsb import nsb_velocity as nsb_velocity
    from fuzzynsb.swarm.scenario import Scenario as Scenario
    from fuzzynsb.swarm.scenario import load_scenario as load_scenario
    from fuzzynsb.swarm.simulate import SimulationResult as SimulationResult
    from fuzzynsb.swarm.simulate import obstacle_clearance as obstacle_clearance

#: Where each lazily exported name lives.
_EXPORTS: dict[str, str] = {
    "AggregationRun": "fuzzynsb.swarm.dynamics",
    "ForceFunction": "fuzzynsb.swarm.dynamics",
    "SwarmShape": "fuzzynsb.swarm.dynamics",
    "aggregate": "fuzzynsb.swarm.dynamics",
    "aggregation_velocity": "fuzzynsb.swarm.dynamics",
    "euler": "fuzzynsb.swarm.dynamics",
    "min_pair_distance": "fuzzynsb.swarm.dynamics",
    "pair_field": "fuzzynsb.swarm.dynamics",
    "swarm_shape": "fuzzynsb.swarm.dynamics",
    "DEFAULT_RCOND": "fuzzynsb.swarm.nsb",
    "NSBVelocity": "fuzzynsb.swarm.nsb",
    "nsb_velocity": "fuzzynsb.swarm.nsb",
    "Scenario": "fuzzynsb.swarm.scenario",
    "load_scenario": "fuzzynsb.swarm.scenario",
    "SimulationResult": "fuzzynsb.swarm.simulate",
    "obstacle_clearance": "fuzzynsb.swarm.simulate",
}

__all__ = [
    "DEFAULT_RCOND",
    "AggregationRun",
    "ForceFunction",
    "NSBVelocity",
    "Scenario",
    "SimulationResult",
    "SwarmShape",
    "aggregate",
    "aggregation_velocity",
    "euler",
    "load_scenario",
    "min_pair_distance",
    "nsb_velocity",
    "obstacle_clearance",
    "pair_field",
    "swarm_shape",
]

__getattr__, __dir__ = lazy_exports("fuzzynsb.swarm", _EXPORTS, globals(), __all__)
