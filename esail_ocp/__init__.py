"""esail_ocp: electric solar-wind sail mission design by optimal control.

The public API:

>>> from esail_ocp import Sail, Rendezvous, compare, solve, solve_indirect
>>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
>>> sol.status, round(sol.tf_days)  # doctest: +SKIP
('optimal', 587)
>>> ind = solve_indirect(sol)  # Pontryagin shooting, seeded by sol (its mission and sail)  # doctest: +SKIP
>>> compare(sol, ind).relative_difference_tf  # doctest: +SKIP
5.7e-07

Radial-thrust missions (Mengali, Quarta & Aliasi 2012), closed form and direct, any kappa:

>>> from esail_ocp.analytic import radial
>>> from esail_ocp.direct import radial as radial_direct
>>> round(radial.distance(1.524, kappa=1.0).beta_min, 6)
0.140292
>>> radial_direct.solve_distance(1.524, kappa=1.0).beta_min  # doctest: +SKIP
0.1402915593...

Orbit-to-orbit transfers in three dimensions, the departure longitude scanned:

>>> from esail_ocp import OrbitTransfer, planet, solve_transfer
>>> best = solve_transfer(OrbitTransfer(planet("mars")), Sail(0.5, 20.0))  # doctest: +SKIP
>>> len(best.starts)  # every start tried, with what it found  # doctest: +SKIP
12

Between bodies on dates, their places from Standish's mean elements or an asteroid catalogue:

>>> from esail_ocp import body_transfer, format_date, read_catalogue
>>> mission = body_transfer("earth", "mars", "2030-01-01", window_days=1095)
>>> format_date(mission.depart_days), mission.free_date
('2030-01-01T00:00:00', True)
>>> read_catalogue("gtoc5").n_bodies  # the asteroids of the GTOC5 problem
7075

The studies (sweeps, departure scans, the papers' figures) and the figures
(:mod:`esail_ocp.plotting`, the only module that imports matplotlib) are imported on first use,
so ``import esail_ocp`` stays as light as a solve needs:

>>> from esail_ocp import SweepOptions, plot_rendezvous, sweep
"""

import importlib

from esail_ocp._version import __version__ as __version__
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.radial import RadialResult
from esail_ocp.constants import AU_M, GM_SUN_M3_S2, TU_DAYS
from esail_ocp.direct import DEFAULT_NODES, solve
from esail_ocp.direct.dated import solve_arriving, solve_dated
from esail_ocp.direct.multistart import StartResult
from esail_ocp.direct.radial import RadialDirectSolution
from esail_ocp.direct.refined import RefinedSolution
from esail_ocp.direct.transfer import solve_transfer
from esail_ocp.indirect import IndirectSolution, ShootingGuess, solve_indirect
from esail_ocp.missions import (
    TARGETS_AU,
    BodyTransfer,
    DistanceMission,
    Ephemeris,
    EscapeMission,
    Guess,
    KeplerOrbit,
    NodalFlybyMission,
    OrbitTransfer,
    Rendezvous,
    ResonanceMission,
    Unreachable,
    asteroid_ephemeris,
    body_ephemeris,
    body_orbit,
    body_transfer,
    format_date,
    parse_date,
    planet,
    planet_ephemeris,
)
from esail_ocp.models.esail import KAPPA_DEFAULT, Sail
from esail_ocp.models.esail_huo import HuoSail
from esail_ocp.options import Execution, IndirectOptions, RefineOptions, SolveOptions
from esail_ocp.solution import Solution
from esail_ocp.verification.comparison import Comparison, compare

#: The names imported from their modules on first use (PEP 562), by the module that defines each:
#: the catalogues, the studies and the figures, which a solve does not need (the figures import
#: matplotlib, the studies' runner Dask), so that ``import esail_ocp`` stays light.
_LAZY = {
    "Catalogue": "esail_ocp.data.table",
    "read_catalogue": "esail_ocp.data.catalogues",
    "read_gtoc5": "esail_ocp.data.catalogues",
    "read_mpc": "esail_ocp.data.catalogues",
    "read_sbdb": "esail_ocp.data.catalogues",
    "SweepOptions": "esail_ocp.studies.sweep",
    "sweep": "esail_ocp.studies.sweep",
    "DepartureScan": "esail_ocp.studies.departures",
    "ScanOptions": "esail_ocp.studies.departures",
    "best_departures": "esail_ocp.studies.departures",
    "nearest_asteroids": "esail_ocp.studies.departures",
    "scan_departures": "esail_ocp.studies.departures",
    "Reproduction": "esail_ocp.studies.figures",
    "reproduce": "esail_ocp.studies.figures",
    "InclinationOptions": "esail_ocp.studies.inclination",
    "InclinationSweep": "esail_ocp.studies.inclination",
    "inclination_sweep": "esail_ocp.studies.inclination",
    "FlybyOptions": "esail_ocp.studies.flyby",
    "SteeredFlyby": "esail_ocp.studies.flyby",
    "steered_flyby": "esail_ocp.studies.flyby",
    "Crossover": "esail_ocp.studies.propulsion",
    "CrossoverSearch": "esail_ocp.studies.propulsion",
    "PayloadComparison": "esail_ocp.studies.propulsion",
    "crossover_acceleration": "esail_ocp.studies.propulsion",
    "make_sail": "esail_ocp.studies.propulsion",
    "payload_comparison": "esail_ocp.studies.propulsion",
    **{
        name: "esail_ocp.plotting"
        for name in (
            "CurveStyle",
            "check_figure_path",
            "plot_aphelion_curves",
            "plot_attitude_history",
            "plot_comparison",
            "plot_control_history",
            "plot_cumulative_curves",
            "plot_curves",
            "plot_dated_transfer",
            "plot_departure_scan",
            "plot_energy_plane",
            "plot_flight_time_curve",
            "plot_inclination_sweep",
            "plot_model_comparison",
            "plot_propulsion_comparison",
            "plot_radial_trajectory",
            "plot_rendezvous",
            "plot_sail_rate",
            "plot_sweep_curves",
            "plot_table",
            "plot_transfer_3d",
            "plot_transfer_orbit",
            "plot_unreachable_curve",
            "save_figure",
            "subplots",
        )
    },
}


def __getattr__(name: str):
    """A name of :data:`_LAZY`, imported from its module on first use (then kept here)."""
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "AU_M",
    "GM_SUN_M3_S2",
    "TU_DAYS",
    "DEFAULT_NODES",
    "KAPPA_DEFAULT",
    "TARGETS_AU",
    "BodyTransfer",
    "Comparison",
    "DistanceMission",
    "Ephemeris",
    "Execution",
    "IndirectOptions",
    "RefineOptions",
    "SolveOptions",
    "StartResult",
    "EscapeMission",
    "NodalFlybyMission",
    "ParkingOrbit",
    "RadialDirectSolution",
    "RefinedSolution",
    "RadialResult",
    "ResonanceMission",
    "Unreachable",
    "Guess",
    "HuoSail",
    "IndirectSolution",
    "KeplerOrbit",
    "OrbitTransfer",
    "Rendezvous",
    "Sail",
    "ShootingGuess",
    "Solution",
    "asteroid_ephemeris",
    "body_ephemeris",
    "body_orbit",
    "body_transfer",
    "compare",
    "format_date",
    "parse_date",
    "planet",
    "planet_ephemeris",
    "solve",
    "solve_arriving",
    "solve_dated",
    "solve_indirect",
    "solve_transfer",
    *_LAZY,
]
