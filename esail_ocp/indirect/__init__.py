"""The indirect solution: Pontryagin's conditions (:mod:`esail_ocp.indirect.pmp`) solved by shooting
(:mod:`esail_ocp.indirect.shooting`), seeded by a direct solution's costate estimates.

The shooting module's public names are re-exported here.
"""

from esail_ocp.indirect.shooting import (
    ATOL,
    DEFAULT_MAX_ITER,
    DEFAULT_MAX_ITERATIONS,
    DEFAULT_TOL,
    DEFAULT_TOLERANCE,
    INDIRECT_COLUMNS,
    LAW_CHECK_PER_DAY,
    MAX_EVENTS,
    MAX_TF,
    MULTIPLE_SHOOTING_ARC,
    MULTIPLE_SHOOTING_ARCS,
    PARTIAL_THROTTLE,
    R_LIMITS,
    RTOL,
    SINGULAR_SHARE,
    TF_GROWTH_LIMIT,
    CostateEstimate,
    IndirectSolution,
    Shooting,
    ShootingGuess,
    costates_from_direct,
    solve_indirect,
)

__all__ = [
    "ATOL",
    "DEFAULT_MAX_ITER",
    "DEFAULT_MAX_ITERATIONS",
    "DEFAULT_TOL",
    "DEFAULT_TOLERANCE",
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
