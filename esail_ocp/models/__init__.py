"""The models: the E-sail's physics, its thrust law and that of a solar sail, and the state model.

- :mod:`esail_ocp.models.physics`: the tether's force per length in the solar wind (Janhunen &
  Sandroos 2007, Mengali et al. 2008), and the thrust law it gives with distance;
- :mod:`esail_ocp.models.mass_budget`: the mass budget on that force, to the characteristic
  acceleration and the optimal voltage;
- :mod:`esail_ocp.models.design`: from a sail design (tethers, voltage, payload) to its figures
  and the sail it flies as;
- :mod:`esail_ocp.models.esail`: the E-sail propulsion model (the thrust law a0 (r0/r)^kappa,
  the thrust cone, the direct control set);
- :mod:`esail_ocp.models.esail_huo`: the E-sail's thrust from its attitude (Huo, Mengali &
  Quarta 2018), the same interface;
- :mod:`esail_ocp.models.solar_sail`: the ideal and optical solar sail, the same interface;
- :mod:`esail_ocp.models.polar`: the planar polar state model (heliocentric r, theta, u, v).

Nothing here imports a solver: the direct, indirect and re-simulation code all call these.
"""
