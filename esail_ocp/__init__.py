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

Every name here is imported from its module on first use (:mod:`esail_ocp._lazy`), so that
``import esail_ocp`` loads neither CasADi, SciPy nor pandas until something needs them, and only
:mod:`esail_ocp.plotting` imports matplotlib:

>>> from esail_ocp import SweepOptions, plot_rendezvous, sweep
"""

from esail_ocp import _lazy
from esail_ocp._version import __version__ as __version__

#: Every public name, imported from the module that defines it on first use (PEP 562), so that
#: ``import esail_ocp`` costs next to nothing: the command line refuses bad input before CasADi,
#: SciPy or pandas are loaded, a solve loads what a solve needs, and only the figures import
#: matplotlib (the studies' runner, Dask).
_LAZY = {
    "ParkingOrbit": "esail_ocp.analytic.parking",
    "RadialResult": "esail_ocp.analytic.radial",
    "AU_M": "esail_ocp.constants",
    "GM_SUN_M3_S2": "esail_ocp.constants",
    "TU_DAYS": "esail_ocp.constants",
    "DEFAULT_NODES": "esail_ocp.direct",
    "solve": "esail_ocp.direct",
    "solve_arriving": "esail_ocp.direct.dated",
    "solve_dated": "esail_ocp.direct.dated",
    "StartResult": "esail_ocp.direct.multistart",
    "RadialDirectSolution": "esail_ocp.direct.radial",
    "RefinedSolution": "esail_ocp.direct.refined",
    "solve_transfer": "esail_ocp.direct.transfer",
    "IndirectSolution": "esail_ocp.indirect",
    "ShootingGuess": "esail_ocp.indirect",
    "solve_indirect": "esail_ocp.indirect",
    "TARGETS_AU": "esail_ocp.missions",
    "BodyTransfer": "esail_ocp.missions",
    "DistanceMission": "esail_ocp.missions",
    "Ephemeris": "esail_ocp.missions",
    "EscapeMission": "esail_ocp.missions",
    "Guess": "esail_ocp.missions",
    "KeplerOrbit": "esail_ocp.missions",
    "NodalFlybyMission": "esail_ocp.missions",
    "OrbitTransfer": "esail_ocp.missions",
    "Rendezvous": "esail_ocp.missions",
    "ResonanceMission": "esail_ocp.missions",
    "Unreachable": "esail_ocp.missions",
    "asteroid_ephemeris": "esail_ocp.missions",
    "body_ephemeris": "esail_ocp.missions",
    "body_orbit": "esail_ocp.missions",
    "body_transfer": "esail_ocp.missions",
    "format_date": "esail_ocp.missions",
    "parse_date": "esail_ocp.missions",
    "planet": "esail_ocp.missions",
    "planet_ephemeris": "esail_ocp.missions",
    "KAPPA_DEFAULT": "esail_ocp.models.esail",
    "Sail": "esail_ocp.models.esail",
    "HuoSail": "esail_ocp.models.esail_huo",
    "Execution": "esail_ocp.options",
    "IndirectOptions": "esail_ocp.options",
    "RefineOptions": "esail_ocp.options",
    "SolveOptions": "esail_ocp.options",
    "Solution": "esail_ocp.solution",
    "Comparison": "esail_ocp.verification.comparison",
    "compare": "esail_ocp.verification.comparison",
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
    "make_sail": "esail_ocp.models.by_name",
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


__getattr__, __dir__ = _lazy.attach(__name__, _LAZY)

#: Every public name is one of :data:`_LAZY`.
__all__ = list(_LAZY)
