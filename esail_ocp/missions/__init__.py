"""The missions: boundary conditions, objective and first guess of each problem.

The papers' missions are planar and heliocentric: the first paper's rendezvous
(:mod:`esail_ocp.missions.rendezvous`) and the missions from a parking orbit of the others
(:mod:`esail_ocp.missions.planar`). Each hands the solver a first guess
(:mod:`esail_ocp.missions.guess`), flown on the sail's own dynamics where it can be
(:mod:`esail_ocp.missions.first_guess`). The orbit-to-orbit transfers are three-dimensional
(:mod:`esail_ocp.missions.transfer`, on the orbits of :mod:`esail_ocp.missions.orbits`); where a
body is at a date is :mod:`esail_ocp.missions.ephemeris`, and the missions between bodies on
dates are :mod:`esail_ocp.missions.dated`. Their names are re-exported here, each imported on
first use.
"""

from esail_ocp import _lazy

#: Where each re-exported name lives; imported on first use (:mod:`esail_ocp._lazy`), so that
#: importing one mission's module does not import every other's (the dated missions load pandas).
_NAMES = {
    "BodyTransfer": "esail_ocp.missions.dated",
    "body_transfer": "esail_ocp.missions.dated",
    "Ephemeris": "esail_ocp.missions.ephemeris",
    "EphemerisWarning": "esail_ocp.missions.ephemeris",
    "asteroid_ephemeris": "esail_ocp.missions.ephemeris",
    "body_ephemeris": "esail_ocp.missions.ephemeris",
    "format_date": "esail_ocp.missions.ephemeris",
    "parse_date": "esail_ocp.missions.ephemeris",
    "planet_ephemeris": "esail_ocp.missions.ephemeris",
    "MAX_GUESS_TU": "esail_ocp.missions.first_guess",
    "Guess": "esail_ocp.missions.guess",
    "Unreachable": "esail_ocp.missions.guess",
    "KeplerOrbit": "esail_ocp.missions.orbits",
    "body_orbit": "esail_ocp.missions.orbits",
    "planet": "esail_ocp.missions.orbits",
    "DistanceMission": "esail_ocp.missions.planar",
    "EscapeMission": "esail_ocp.missions.planar",
    "NodalFlybyMission": "esail_ocp.missions.planar",
    "ResonanceMission": "esail_ocp.missions.planar",
    "TARGETS_AU": "esail_ocp.missions.rendezvous",
    "Rendezvous": "esail_ocp.missions.rendezvous",
    "OrbitTransfer": "esail_ocp.missions.transfer",
}
__getattr__, __dir__ = _lazy.attach(__name__, _NAMES)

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
