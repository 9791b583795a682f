"""Studies built on the solvers: sweeps, solution families, the papers' figures and the NEA study.

- :mod:`esail_ocp.studies.sweep`: sweeps over (a0, alpha_max, kappa) with warm starts;
- :mod:`esail_ocp.studies.families`: the families of local optima of a sweep;
- :mod:`esail_ocp.studies.propulsion`: the E-sail against a solar sail on the same mission;
- :mod:`esail_ocp.studies.nea`: the nodal-flyby study of near-Earth asteroids;
- :mod:`esail_ocp.studies.figures`, :mod:`esail_ocp.studies.figures_nea`: the papers' figures
  and tables, reproduced.
"""
