"""The missions: boundary conditions, objective and first guess of each problem.

The papers' missions are planar and heliocentric: the first paper's rendezvous
(:mod:`esail_ocp.missions.rendezvous`) and the missions from a parking orbit of the others
(:mod:`esail_ocp.missions.planar`). Each hands the solver a first guess
(:mod:`esail_ocp.missions.guess`), flown on the sail's own dynamics where it can be
(:mod:`esail_ocp.missions.first_guess`). The orbit-to-orbit transfers are three-dimensional
(:mod:`esail_ocp.missions.transfer`, on the orbits of :mod:`esail_ocp.missions.orbits`); where a
body is at a date is :mod:`esail_ocp.missions.ephemeris`, and the missions between bodies on
dates are :mod:`esail_ocp.missions.dated`. Their names are re-exported here.
"""

from esail_ocp.missions.dated import BodyTransfer, body_transfer
from esail_ocp.missions.ephemeris import (
    Ephemeris,
    EphemerisWarning,
    asteroid_ephemeris,
    body_ephemeris,
    format_date,
    parse_date,
    planet_ephemeris,
)
from esail_ocp.missions.first_guess import MAX_GUESS_TU
from esail_ocp.missions.guess import Guess, Unreachable
from esail_ocp.missions.orbits import KeplerOrbit, body_orbit, planet
from esail_ocp.missions.planar import DistanceMission, EscapeMission, NodalFlybyMission, ResonanceMission
from esail_ocp.missions.rendezvous import TARGETS_AU, Rendezvous
from esail_ocp.missions.transfer import OrbitTransfer

__all__ = [
    "BodyTransfer",
    "Ephemeris",
    "EphemerisWarning",
    "MAX_GUESS_TU",
    "TARGETS_AU",
    "DistanceMission",
    "EscapeMission",
    "Guess",
    "KeplerOrbit",
    "OrbitTransfer",
    "NodalFlybyMission",
    "Rendezvous",
    "ResonanceMission",
    "Unreachable",
    "asteroid_ephemeris",
    "body_ephemeris",
    "body_transfer",
    "body_orbit",
    "format_date",
    "parse_date",
    "planet",
    "planet_ephemeris",
]
