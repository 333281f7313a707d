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

from fuzzynsb.swarm.dynamics import (
    AggregationRun,
    ForceFunction,
    SwarmShape,
    aggregate,
    aggregation_velocity,
    euler,
    min_pair_distance,
    pair_field,
    swarm_shape,
)
from fuzzynsb.swarm.nsb import DEFAULT_RCOND, NSBVelocity, nsb_velocity
from fuzzynsb.swarm.scenario import Scenario, load_scenario
from fuzzynsb.swarm.simulate import SimulationResult, obstacle_clearance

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
