"""Minimum acceleration to reach a 3:2 resonant orbit with radial thrust, Mengali, Quarta & Aliasi 2012.

Circular parking orbit r0 = 1 AU; the target is the Keplerian orbit whose period is 3/2 of the
parking orbit's (section 5). Radial thrust keeps the angular momentum, so the target orbit has
the parking orbit's semilatus rectum: a_k = (3/2)^(2/3) r0 (Eq. (37)), aphelion r_a = 1.9481 r0
(Eq. (36)). Its aphelion lies inside the tangency radius r_t, so the cheapest energy line ends on
the potential well at r_a and the sail is jettisoned there (case a, Eq. (39)): Table 1 prints
beta_min = 0.1776 for the paper's law a0 (1 AU / r) (kappa = 1). The direct two-phase problem
(:func:`esail_ocp.direct.radial.solve_resonance`) is solved independently and compared; the
package-default kappa = 7/6 counterpart is printed as well (no published value).

Run: ``python problems/resonance_radial.py [figure.png]``
"""

from __future__ import annotations

import sys

import numpy as np

from esail_ocp.analytic import radial, trajectory
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.direct.radial import RadialDirectSolution, solve_resonance
from esail_ocp.models.esail import KAPPA_DEFAULT

#: Table 1's minimum dimensionless acceleration for the 3:2 resonance (printed to 4 digits).
REFERENCE = {"value": 0.1776, "rel_tol": 5e-4, "source": "Mengali et al. 2012, Table 1"}


def setup() -> dict:
    """Period ratio, parking orbit and thrust-law exponent (plus the kappa = 7/6 counterpart)."""
    return {"ratio": "3:2", "orbit": ParkingOrbit(a_au=1.0), "kappa": 1.0, "kappa_counterpart": KAPPA_DEFAULT}


def figure_of_merit(result: RadialDirectSolution) -> float:
    """The direct minimum beta, compared with Table 1."""
    return float(result.beta_min)


def _solve_and_report(ratio, orbit: ParkingOrbit, kappa: float) -> RadialDirectSolution:
    direct = solve_resonance(ratio, orbit, kappa=kappa)
    if not direct.success:
        raise RuntimeError(f"direct resonance solve failed for kappa = {kappa:g}: {direct.message}")
    exact = radial.resonance(ratio, orbit, kappa=kappa)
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
    ratio, orbit, kappa = inputs["ratio"], inputs["orbit"], inputs["kappa"]
    exact = radial.resonance(ratio, orbit, kappa=kappa)
    r_p, r_a = exact.target_apsides_au
    print(
        f"Resonance {ratio} with the {orbit.a_au:g} AU orbit, radial thrust, one jettison: target "
        f"r_p = {r_p / orbit.r0_au:.4f} r0, r_a = {r_a / orbit.r0_au:.4f} r0 (Table 1: 0.6726, 1.9481)"
    )
    solution = _solve_and_report(ratio, orbit, kappa)
    rel = (figure_of_merit(solution) - REFERENCE["value"]) / REFERENCE["value"]
    print(f"  Table 1: beta_min = {REFERENCE['value']}, r_j = 1.9481 r0; direct - paper relative difference {rel:.1e}")
    _solve_and_report(ratio, orbit, inputs["kappa_counterpart"])
    if figure_path:
        plot(solution, figure_path)
    return solution


def plot(solution: RadialDirectSolution, path: str) -> None:
    """Energy plane (Fig. 16a) and transfer trajectory with the target orbit after the jettison."""
    import matplotlib.pyplot as plt

    from esail_ocp.plotting import plot_energy_plane, plot_radial_trajectory, save_figure

    fig, (ax_e, ax_t) = plt.subplots(1, 2, figsize=(13, 5.5), layout="constrained")
    ratio = solution.target["ratio"]
    plot_energy_plane(radial.resonance(ratio, solution.orbit, kappa=solution.kappa), ax=ax_e)
    plot_radial_trajectory(solution, ax=ax_t, label=f"thrust on, beta = {solution.beta_min:.6f}")
    jet = solution.x[:, np.flatnonzero(solution.phase == 0)[-1]]
    ax_t.plot(
        *trajectory.keplerian_orbit_xy(jet),
        color="C1",
        lw=1.0,
        ls="--",
        label=f"target orbit, T/T0 = {radial.ratio_label(ratio)}",
    )
    ax_t.plot([jet[0] * np.cos(jet[1])], [jet[0] * np.sin(jet[1])], "D", color="C1")
    ax_t.set_title("transfer to the resonant orbit (jettison at its aphelion)")
    ax_t.legend(loc="upper right", fontsize=8)
    save_figure(fig, path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
