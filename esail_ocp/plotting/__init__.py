"""Figures of solutions and of studies. The only package of esail_ocp that imports matplotlib.

Importing it leaves matplotlib as the user set it up: it never selects a backend (matplotlib
picks a non-interactive one by itself where there is no screen) and never closes a figure it did
not make (:func:`save_figure` closes the figure it saved).

- :mod:`esail_ocp.plotting.solutions`: one solution's trajectory, controls and comparison with
  the indirect solution;
- :mod:`esail_ocp.plotting.studies`: sweeps, the papers' parametric figures and tables, the
  near-Earth asteroid counts, the departure-date scan;
- :mod:`esail_ocp.plotting._figure`: what they share (the figure path's check, saving, axes).

Every public name is imported from here: ``esail_ocp.plotting.plot_rendezvous``.
"""

from esail_ocp.plotting._figure import check_figure_path, save_figure, subplots
from esail_ocp.plotting.solutions import (
    plot_attitude_history,
    plot_comparison,
    plot_control_history,
    plot_dated_transfer,
    plot_energy_plane,
    plot_radial_trajectory,
    plot_rendezvous,
    plot_sail_rate,
    plot_transfer_3d,
    plot_transfer_orbit,
)
from esail_ocp.plotting.studies import (
    CurveStyle,
    plot_aphelion_curves,
    plot_cumulative_curves,
    plot_curves,
    plot_departure_scan,
    plot_flight_time_curve,
    plot_inclination_sweep,
    plot_model_comparison,
    plot_propulsion_comparison,
    plot_sweep_curves,
    plot_table,
    plot_unreachable_curve,
)

__all__ = [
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
]
