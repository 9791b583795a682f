"""Minimum-time escape from the Sun with a steered E-sail, solved directly and indirectly.

The steered counterpart of the radial-thrust escape of Mengali, Quarta & Aliasi 2012: start on
the circular orbit of 1 AU, reach the parabolic energy (V_inf = 0) as fast as possible with
a0 = 1.0 mm/s^2, the thrust vector free inside the cone alpha <= alpha_max = 20 deg, and the
package-default thrust law a0 (1 AU / r)^(7/6) (Mengali, Quarta & Janhunen 2008, Eq. (9)).
No published flight time exists for this case, so the check is between two independent
solvers: direct collocation (:func:`esail_ocp.solve`) and Pontryagin shooting
(:func:`esail_ocp.solve_indirect`), compared with :func:`esail_ocp.verification.comparison`.

Run: ``python problems/escape_min_time.py [figure.png]``
"""

from __future__ import annotations

import sys

from esail_ocp import Sail, Solution, compare, solve, solve_indirect
from esail_ocp.missions import EscapeMission
from esail_ocp.options import SolveOptions

#: No published value: the figure of merit is checked direct against indirect instead.
REFERENCE = None
#: Mesh points of the direct solve: 201 brings it within ~2e-7 of the indirect extremal (101: ~2e-6).
NODES = 201


def setup() -> tuple[EscapeMission, Sail]:
    """Escape from the 1 AU circular orbit with a0 = 1 mm/s^2, alpha_max = 20 deg, kappa = 7/6."""
    return EscapeMission(), Sail(a0_mm_s2=1.0, alpha_max_deg=20.0)


def figure_of_merit(result: Solution) -> float:
    """The direct minimum flight time, days."""
    return float(result.tf_days)


def main(figure_path: str | None = None) -> Solution:
    """Solve both ways, print the comparison, optionally write the figure; return the direct Solution."""
    mission, sail = setup()
    direct = solve(mission, sail, SolveOptions(nodes=NODES))
    if not direct.success:
        raise RuntimeError(f"direct escape solve failed: {direct.message}: {direct.hint}")
    indirect = solve_indirect(mission, sail, direct)
    if not indirect.success:
        raise RuntimeError(f"indirect escape solve failed: {indirect.message}")
    comparison = compare(direct, indirect)
    print(
        f"Minimum-time {mission.name}: a0 = {sail.a0_mm_s2:g} mm/s^2, alpha_max = {sail.alpha_max_deg:g} deg, "
        f"kappa = {sail.kappa:.6g}"
    )
    print(f"  direct   tf = {direct.tf_days:.4f} days ({direct.nodes} nodes), coast arcs {direct.coast_arcs_days}")
    print(f"  indirect tf = {indirect.tf_days:.4f} days (residual {indirect.residual:.1e})")
    print(
        f"  relative difference (indirect - direct) / direct = {comparison.relative_difference_tf:.2e}; "
        f"max position difference {comparison.max_position_difference_km:.3g} km"
    )
    if figure_path:
        plot(direct, figure_path)
    return direct


def plot(solution: Solution, path: str) -> None:
    """The direct trajectory in the ecliptic plane."""
    from esail_ocp.plotting import plot_radial_trajectory, save_figure

    fig = plot_radial_trajectory(solution, label=f"direct, tf = {solution.tf_days:.1f} days")
    fig.axes[0].set_title("minimum-time escape, alpha_max = 20 deg, a0 = 1 mm/s^2")
    save_figure(fig, path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
