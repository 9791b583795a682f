"""Minimum-time Earth-Mars rendezvous of Mengali, Quarta & Janhunen 2008 (Figs. 9-11).

a0 = 0.5 mm/s^2, alpha_max = 20 deg, kappa = 7/6; the paper reports 587 days with one coast arc
of about 85 days and alpha = alpha_max on both thrust arcs.

Run: ``python problems/rendezvous_earth_mars.py [figure.png]``
"""

from __future__ import annotations

import sys

from esail_ocp import Rendezvous, Sail, Solution, solve


def setup() -> tuple[Rendezvous, Sail]:
    """The mission and the sail of the paper's low-performance Earth-Mars case."""
    return Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)


def main(plot_path: str | None = None) -> Solution:
    """Solve, print the figures of merit, optionally write the figure; return the Solution."""
    mission, sail = setup()
    solution = solve(mission, sail)
    if not solution.success:
        raise RuntimeError(f"Earth-Mars solve failed: {solution.message}: {solution.hint}")
    print(f"Earth-Mars: tf = {solution.tf_days:.2f} days (paper: 587), coast arcs [days]: {solution.coast_arcs_days}")
    if plot_path:
        plot(solution, plot_path)
    return solution


def plot(solution: Solution, path: str) -> None:
    """Trajectory and control history (paper Figs. 9-11)."""
    from esail_ocp.plotting import plot_rendezvous, save_figure

    save_figure(plot_rendezvous(solution), path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
