"""Independent checks that travel with a solution.

- :mod:`esail_ocp.verification.resimulation`: the control history re-integrated (compiled RK4,
  DOP853 when it cannot reach its tolerance), the terminal miss in km and m/s;
- :mod:`esail_ocp.verification.comparison`: a direct solution against the indirect one
  (flight times, costates from the defect multipliers, trajectories).
"""
