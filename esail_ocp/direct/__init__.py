"""The direct solution: one phase-based Opti core and the problems posed on it.

- :mod:`esail_ocp.direct.core`: phases (dynamics, mesh, transcription, duration) and boundary
  conditions built once into an Opti problem, cached, and solved many times with IPOPT;
- :mod:`esail_ocp.direct.multistart`: the verb, :func:`solve`: every start a mission supplies, the best kept;
- :mod:`esail_ocp.direct.solver`: one solve of the minimum-time problem (:func:`solve_one`), one phase;
- :mod:`esail_ocp.direct.refine`: the switching-structure refinement, one phase per arc, on
  :mod:`~esail_ocp.direct.structure` (the arcs, detected and checked),
  :mod:`~esail_ocp.direct.mesh_refinement` (the local errors), :mod:`~esail_ocp.direct.phases`
  (the multi-phase problem) and :mod:`~esail_ocp.direct.refined` (what it returns);
- :mod:`esail_ocp.direct.radial`: the radial-thrust missions, two phases.

The solver module's public names are re-exported here.
"""

from esail_ocp.direct.multistart import StartResult, solve
from esail_ocp.direct.solver import (
    AUTO_INTERVALS_PER_REV,
    DEFAULT_NODES,
    MAX_AUTO_NODES,
    MIN_INTERVALS_PER_REV,
    OBJECTIVE_SCALE,
    RETRY_POLICY,
    WARM_START_OPTIONS,
    plain_problem,
    solve_one,
)
from esail_ocp.options import MIN_NODES

__all__ = [
    "AUTO_INTERVALS_PER_REV",
    "DEFAULT_NODES",
    "MAX_AUTO_NODES",
    "MIN_INTERVALS_PER_REV",
    "MIN_NODES",
    "OBJECTIVE_SCALE",
    "RETRY_POLICY",
    "WARM_START_OPTIONS",
    "StartResult",
    "plain_problem",
    "solve",
    "solve_one",
]
