"""Minimum-time Earth-Venus rendezvous of Mengali, Quarta & Janhunen 2008 (Fig. 8b).

a0 = 0.5 mm/s^2, alpha_max = 20 deg, kappa = 7/6; the paper reports 327 days.

Run: ``python problems/rendezvous_earth_venus.py [figure.png]``
"""

from __future__ import annotations

import sys

from esail_ocp import Rendezvous, Sail, Solution, solve


def setup() -> tuple[Rendezvous, Sail]:
    """The mission and the sail of the paper's low-performance Earth-Venus case."""
    return Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)


def main(plot_path: str | None = None) -> Solution:
    """Solve, print the figures of merit, optionally write the figure; return the Solution."""
    mission, sail = setup()
    solution = solve(mission, sail)
    if not solution.success:
        raise RuntimeError(f"Earth-Venus solve failed: {solution.message}: {solution.hint}")
    print(f"Earth-Venus: tf = {solution.tf_days:.2f} days (paper: 327), coast arcs [days]: {solution.coast_arcs_days}")
    if plot_path:
        plot(solution, plot_path)
    return solution


def plot(solution: Solution, path: str) -> None:
    """Trajectory and control history (as paper Figs. 9-11 show for Mars)."""
    from esail_ocp.plotting import plot_rendezvous, save_figure

    save_figure(plot_rendezvous(solution), path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
