"""Minimum acceleration to escape from the Sun with radial thrust, Mengali, Quarta & Aliasi 2012.

Circular parking orbit r0 = 1 AU, thrust law a0 (1 AU / r) (kappa = 1, the paper's law), thrust
on for the whole flight. The energy plane gives the answer in closed form: the energy line tangent
to the potential well, beta* = 0.203632 (Eq. (20)), r_t = 3.512862 r0 (Eq. (21)). beta* is an
infimum: at beta* the spacecraft creeps towards the unstable circular orbit r_t for ever, so the
direct (collocation) problem bounds the powered time and its answer falls towards beta* from
above as the bound grows. The closed-form analysis gives that bounded answer too
(:func:`esail_ocp.analytic.flight_times.escape_beta_for_time`, a quadrature), so each bound is checked.

Run: ``python problems/escape_radial.py [figure.png]``
"""

from __future__ import annotations

import sys

from esail_ocp.analytic import flight_times, radial
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.direct.radial import RadialDirectSolution, solve_escape

#: The paper's minimum dimensionless acceleration to escape from a circular orbit of 1 AU.
REFERENCE = {"value": 0.203632, "rel_tol": 1e-3, "source": "Mengali et al. 2012, Eq. (20)"}

#: Bounds on the powered time [days]: 2, 4, 8 and 16 years.
BOUNDS_DAYS = (730.0, 1461.0, 2922.0, 5844.0)
#: Mesh points per phase: the longest bound needs more than the package default of 101.
NODES = 251


def setup() -> dict:
    """Parking orbit, thrust-law exponent and powered-time bounds."""
    return {"orbit": ParkingOrbit(a_au=1.0), "kappa": 1.0, "bounds_days": BOUNDS_DAYS, "nodes": NODES}


def figure_of_merit(result: RadialDirectSolution) -> float:
    """The direct minimum beta at the longest bound, compared with beta* of Eq. (20)."""
    return float(result.beta_min)


def main(figure_path: str | None = None) -> RadialDirectSolution:
    """Solve for each bound, print the table, optionally write the figure; return the last solution."""
    inputs = setup()
    orbit, kappa = inputs["orbit"], inputs["kappa"]
    analytic = radial.escape(orbit, kappa=kappa)
    tan = analytic.tangency
    print(f"Escape from a circular orbit of {orbit.a_au:g} AU, radial thrust, kappa = {kappa:g}")
    print(
        f"  analytic: beta* = {tan.beta_star:.6f} (paper 0.203632), r_t = {tan.r_t_au:.6f} r0 (paper 3.512862), "
        f"E_t = {tan.energy_t:.6f} (paper -0.244150), a0* = {tan.a0_star_mm_s2:.4f} mm/s^2"
    )
    print(f"  {'bound [d]':>9} {'direct beta':>12} {'analytic beta(T)':>17} {'rel. diff':>10} {'beta - beta*':>13}")
    solution = None
    for bound in inputs["bounds_days"]:
        solution = solve_escape(orbit, kappa=kappa, max_powered_days=bound, nodes=inputs["nodes"])
        if not solution.success:
            raise RuntimeError(f"direct escape solve failed for the {bound:g}-day bound: {solution.message}")
        exact = flight_times.escape_beta_for_time(bound, orbit, kappa)
        print(
            f"  {bound:9.0f} {solution.beta_min:12.8f} {exact:17.8f} {(solution.beta_min - exact) / exact:10.2e} "
            f"{solution.beta_min - tan.beta_star:13.3e}"
        )
    rel = (figure_of_merit(solution) - REFERENCE["value"]) / REFERENCE["value"]
    print(
        f"  longest bound: direct beta = {solution.beta_min:.6f} vs paper beta* = {REFERENCE['value']} "
        f"(relative difference {rel:.2e}; the bound is active: {solution.bound_active})"
    )
    if figure_path:
        plot(solution, figure_path)
    return solution


def plot(solution: RadialDirectSolution, path: str) -> None:
    """Energy plane with the tangent energy line (Fig. 1) and the direct trajectory (as Fig. 2)."""
    import matplotlib.pyplot as plt

    from esail_ocp.plotting import plot_energy_plane, plot_radial_trajectory, save_figure

    fig, (ax_e, ax_t) = plt.subplots(1, 2, figsize=(13, 5.5), layout="constrained")
    plot_energy_plane(radial.escape(solution.orbit, kappa=solution.kappa), ax=ax_e)
    plot_radial_trajectory(
        solution, ax=ax_t, label=f"direct, beta = {solution.beta_min:.6f}, {solution.max_powered_days:g}-day bound"
    )
    ax_t.set_title("escape trajectory, thrust always on")
    ax_t.legend(loc="lower left", fontsize=8)
    save_figure(fig, path)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
