"""The missions: boundary conditions, objective and first guess of each problem.

Today's missions are planar and heliocentric (:mod:`esail_ocp.missions.planar`); their names are
re-exported here.
"""

from esail_ocp.missions.planar import (
    MAX_GUESS_TU,
    TARGETS_AU,
    DistanceMission,
    EscapeMission,
    Guess,
    NodalFlybyMission,
    Rendezvous,
    ResonanceMission,
    Unreachable,
)

__all__ = [
    "MAX_GUESS_TU",
    "TARGETS_AU",
    "DistanceMission",
    "EscapeMission",
    "Guess",
    "NodalFlybyMission",
    "Rendezvous",
    "ResonanceMission",
    "Unreachable",
]
