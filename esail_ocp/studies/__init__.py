"""Studies built on the solvers: sweeps, departure scans, solution families, the papers' figures and the NEA study.

- :mod:`esail_ocp.studies.tasks`: the task runner under every study of many solves (serially,
  on every core or on Dask, as an :class:`esail_ocp.options.Execution` says);
- :mod:`esail_ocp.studies.sweep`: sweeps over (a0, alpha_max, kappa) with warm starts;
- :mod:`esail_ocp.studies.departures`: departure-date scans and the best departure to many targets;
- :mod:`esail_ocp.studies.families`: the families of local optima of a sweep;
- :mod:`esail_ocp.studies.inclination`: minimum time against a target's inclination;
- :mod:`esail_ocp.studies.transfers`: one 3D transfer scanned, refined and shot;
- :mod:`esail_ocp.studies.propulsion`: the E-sail against a solar sail on the same mission;
- :mod:`esail_ocp.studies.nea`: the nodal-flyby study of near-Earth asteroids;
  :mod:`esail_ocp.studies.flyby`: the steered minimum-time flyby of one;
- :mod:`esail_ocp.studies.figures`: the registry of the papers' figures and tables, reproduced by
  :mod:`esail_ocp.studies.figures_mengali2008`, :mod:`esail_ocp.studies.figures_js2007`,
  :mod:`esail_ocp.studies.figures_mqa2012` and :mod:`esail_ocp.studies.figures_nea`.
"""
