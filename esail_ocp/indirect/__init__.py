"""The indirect solution: Pontryagin's conditions (:mod:`esail_ocp.indirect.pmp`) solved by shooting
(:mod:`esail_ocp.indirect.shooting`, :func:`esail_ocp.indirect.solver.solve_indirect`), seeded by a
direct solution's costate estimates (:mod:`esail_ocp.indirect.costates`).

The public names of the shooting's modules are re-exported here.
"""

from esail_ocp.indirect.costates import MAX_TF, CostateEstimate, ShootingGuess, costates_from_direct
from esail_ocp.indirect.propagation import ATOL, MAX_EVENTS, R_LIMITS, RTOL
from esail_ocp.indirect.result import INDIRECT_COLUMNS, LAW_CHECK_PER_DAY, PARTIAL_THROTTLE, SINGULAR_SHARE, IndirectSolution
from esail_ocp.indirect.shooting import TF_GROWTH_LIMIT, Shooting
from esail_ocp.indirect.solver import solve_indirect
from esail_ocp.indirect.strategies import MULTIPLE_SHOOTING_ARC, MULTIPLE_SHOOTING_ARCS

__all__ = [
    "ATOL",
    "INDIRECT_COLUMNS",
    "LAW_CHECK_PER_DAY",
    "MAX_EVENTS",
    "MAX_TF",
    "MULTIPLE_SHOOTING_ARC",
    "MULTIPLE_SHOOTING_ARCS",
    "PARTIAL_THROTTLE",
    "R_LIMITS",
    "RTOL",
    "SINGULAR_SHARE",
    "TF_GROWTH_LIMIT",
    "CostateEstimate",
    "IndirectSolution",
    "Shooting",
    "ShootingGuess",
    "costates_from_direct",
    "solve_indirect",
]
