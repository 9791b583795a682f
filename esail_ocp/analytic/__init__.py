"""Closed-form answers for radial-thrust missions (Mengali, Quarta & Aliasi 2012): the missions'
minimum accelerations (:mod:`esail_ocp.analytic.radial`), the flight times by quadrature
(:mod:`~esail_ocp.analytic.flight_times`), the trajectories integrated
(:mod:`~esail_ocp.analytic.trajectory`), the energy plane and its potential well
(:mod:`~esail_ocp.analytic.well`) and the parking orbit (:mod:`~esail_ocp.analytic.parking`)."""
