"""Minimum acceleration to reach 1.524 AU with radial thrust, Mengali, Quarta & Aliasi 2012 (Figs. 9-10).

Circular parking orbit r0 = 1 AU, thrust on from switch-on until one jettison, then a Keplerian
coast. R = 1.524 AU lies inside the tangency radius r_t, so the cheapest energy line ends on the
potential well at R (section 4.1, case a): the spacecraft reaches R at the aphelion of the
transfer and the sail is jettisoned there. Eq. (28) gives beta_min = 0.140291 (a0 = 0.832 mm/s^2)
for the paper's law a0 (1 AU / r) (kappa = 1). The direct two-phase problem
(:func:`esail_ocp.direct.radial.solve_distance`) is solved independently and compared; the
package-default kappa = 7/6 counterpart is printed as well (no published value).

Run: ``python problems/distance_radial.py [figure.png]``
"""

from __future__ import annotations

import sys

import numpy as np

from esail_ocp.analytic import radial, trajectory
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.direct.radial import RadialDirectSolution, solve_distance
from esail_ocp.models.esail import KAPPA_DEFAULT

#: The paper's minimum dimensionless acceleration to reach R = 1.524 AU from 1 AU.
REFERENCE = {"value": 0.140291, "rel_tol": 1e-5, "source": "Mengali et al. 2012, Eq. (28) and section 4.1"}


def setup() -> dict:
    """Target distance, parking orbit and thrust-law exponent (plus the kappa = 7/6 counterpart)."""
    return {"distance_au": 1.524, "orbit": ParkingOrbit(a_au=1.0), "kappa": 1.0, "kappa_counterpart": KAPPA_DEFAULT}


def figure_of_merit(result: RadialDirectSolution) -> float:
    """The direct minimum beta, compared with Eq. (28)."""
    return float(result.beta_min)


def _solve_and_report(R: float, orbit: ParkingOrbit, kappa: float) -> RadialDirectSolution:
    direct = solve_distance(R, orbit, kappa=kappa)
    if not direct.success:
        raise RuntimeError(f"direct distance solve failed for kappa = {kappa:g}: {direct.message}")
    exact = radial.distance(R, orbit, kappa=kappa)
    print(
        f"  kappa = {kappa:.6g}: case {exact.case}; beta_min direct {direct.beta_min:.8f}, analytic {exact.beta_min:.8f} "
        f"(rel. diff {(direct.beta_min - exact.beta_min) / exact.beta_min:.1e}); a0 = {direct.a0_mm_s2:.4f} mm/s^2; "
        f"jettison at {direct.jettison_au:.6f} AU (analytic {exact.jettison_au:.6f}); "
        f"powered {direct.powered_days:.2f} d (quadrature {exact.powered_days:.2f} d)"
    )
    return direct


def main(figure_path: str | None = None) -> RadialDirectSolution:
    """Solve (kappa = 1 and 7/6), print the comparison, optionally write the figure; return the kappa = 1 solution."""
    inputs = setup()
    R, orbit, kappa = inputs["distance_au"], inputs["orbit"], inputs["kappa"]
    print(
        f"Distance {orbit.a_au:g} AU -> {R:g} AU, radial thrust, one jettison "
        f"(R~ = log(R/r0) = {np.log(R / orbit.r0_au):.6f}, paper 0.421338)"
    )
    solution = _solve_and_report(R, orbit, kappa)
    rel = (figure_of_merit(solution) - REFERENCE["value"]) / REFERENCE["value"]
    print(f"  paper: beta_min = {REFERENCE['value']}, a0 = 0.832 mm/s^2; direct - paper relative difference {rel:.1e}")
    _solve_and_report(R, orbit, inputs["kappa_counterpart"])
    if figure_path:
        plot(solution, figure_path)
    return solution


def plot(solution: RadialDirectSolution, path: str) -> None:
    """Energy plane (Fig. 9) and transfer trajectory with the coast orbit after the jettison (Fig. 10)."""
    import matplotlib.pyplot as plt

    from esail_ocp.plotting import plot_energy_plane, plot_radial_trajectory, save_figure

    fig, (ax_e, ax_t) = plt.subplots(1, 2, figsize=(13, 5.5), layout="constrained")
    R = solution.target["distance_au"]
    plot_energy_plane(radial.distance(R, solution.orbit, kappa=solution.kappa), ax=ax_e)
    plot_radial_trajectory(solution, ax=ax_t, label=f"thrust on, beta = {solution.beta_min:.6f}")
    jet = solution.x[:, np.flatnonzero(solution.phase == 0)[-1]]
    ax_t.plot(*trajectory.keplerian_orbit_xy(jet), color="C1", lw=1.0, ls="--", label="Keplerian orbit after the jettison")
    ax_t.plot([jet[0] * np.cos(jet[1])], [jet[0] * np.sin(jet[1])], "D", color="C1")
    ax_t.set_title(f"transfer to R = {R:g} AU (jettison at R)")
    ax_t.legend(loc="upper right", fontsize=8)
    save_figure(fig, path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
