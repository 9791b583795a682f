"""Reproduction of Mengali, Quarta & Janhunen 2008, section "Numerical Simulations".

Reference values, a0 = 0.5 mm/s^2, alpha_max = 20 deg, kappa = 7/6, C3 = 0 departure from 1 AU:
  * Earth-Mars (r_f = 1.52368 AU) in 587 days; Earth-Venus (r_f = 0.723332 AU) in 327 days.
    The paper quotes whole days and solved its boundary conditions to 100 km and 0.1 m/s, so
    the tolerance is 1 day.
  * Earth-Mars has one coast arc "of about 85 days" (Fig. 9); tolerance 5 days, because the
    paper gives no more digits and its loose boundary tolerance moves the switching times far
    more than the flight time (tf is stationary with respect to the switching times).
  * Earth-Mars: alpha = alpha_max at all times on both thrust arcs (Fig. 9).
  * Earth-Mars: the sail's inertial angular rate is always below 1 deg/day (Fig. 11).
"""

from __future__ import annotations

import numpy as np
import pytest

from esail_ocp import DEFAULT_NODES, Rendezvous, Sail, solve
from esail_ocp.options import SolveOptions
from esail_ocp.solution import DATAFRAME_COLUMNS


def test_earth_mars_flight_time(mars_solution):
    assert mars_solution.status == "optimal"
    assert mars_solution.tf_days == pytest.approx(587.0, abs=1.0)


def test_earth_venus_flight_time(venus_solution):
    assert venus_solution.status == "optimal"
    assert venus_solution.tf_days == pytest.approx(327.0, abs=1.0)


def test_earth_mars_single_coast_arc(mars_solution):
    ((start, end),) = mars_solution.coast_arcs_days
    assert end - start == pytest.approx(85.0, abs=5.0)
    assert 0.0 < start < end < mars_solution.tf_days  # thrust, coast, thrust


def test_earth_mars_thrust_angle_at_cone_edge(mars_solution):
    df = mars_solution.to_dataframe()
    thrusting = df[df["throttle"] > 0.99]
    # every full-throttle sample, on both arcs (before and after the coast)
    ((start, end),) = mars_solution.coast_arcs_days
    assert (thrusting["t_days"] < start).sum() > 10 and (thrusting["t_days"] > end).sum() > 10
    np.testing.assert_allclose(thrusting["alpha_deg"], 20.0, atol=0.05)


def test_earth_mars_sail_rate_below_one_deg_per_day(mars_solution):
    rate = mars_solution.to_dataframe()["sail_rate_deg_day"].dropna()
    assert len(rate) > 100
    assert rate.abs().max() < 1.0


def test_dataframe_columns_and_units(mars_solution):
    df = mars_solution.to_dataframe()
    assert tuple(df.columns) == DATAFRAME_COLUMNS
    first, last = df.iloc[0], df.iloc[-1]
    # Eq. (19) and Eq. (25) in mission units: circular speeds 29.78 km/s at 1 AU and
    # 29.78 / sqrt(1.52368) = 24.13 km/s at Mars' orbit.
    assert first["r_au"] == pytest.approx(1.0, abs=1e-9)
    assert first["vtheta_km_s"] == pytest.approx(29.78, abs=0.01)
    assert last["r_au"] == pytest.approx(1.52368, abs=1e-9)
    assert last["vtheta_km_s"] == pytest.approx(24.13, abs=0.01)
    assert last["vr_km_s"] == pytest.approx(0.0, abs=1e-9)
    assert last["t_days"] == pytest.approx(mars_solution.tf_days, rel=1e-12)
    # thrust at 1 AU with tau = 1 is a0 = 0.5 mm/s^2
    assert np.hypot(first["accel_r_mm_s2"], first["accel_theta_mm_s2"]) == pytest.approx(0.5, rel=1e-6)


def test_lambda_theta_multiplier_vanishes(mars_solution):
    # docs/method.md, section 8 / Eqs. (22), (25): lambda_theta = 0 with the final polar angle free.
    lam = mars_solution.defect_multipliers
    assert lam.shape == (4, DEFAULT_NODES - 1)
    assert np.abs(lam[1]).max() < 1e-8 * np.abs(lam).max()


@pytest.mark.parametrize("target", ["mars", "venus"])
def test_mesh_convergence(target, mars_solution, venus_solution):
    """tf changes by < 1e-4 relative between the default mesh and one twice as fine."""
    default = mars_solution if target == "mars" else venus_solution
    assert default.nodes == DEFAULT_NODES
    fine = solve(Rendezvous.to_target(target), Sail(0.5, 20), SolveOptions(nodes=2 * (DEFAULT_NODES - 1) + 1))
    assert fine.status == "optimal"
    assert abs(fine.tf_days - default.tf_days) / fine.tf_days < 1e-4


def test_solver_failure_is_reported_not_a_flight_time():
    sol = solve(Rendezvous.to_target("mars"), Sail(0.5, 20), SolveOptions(ipopt_options={"max_iter": 3}))
    assert sol.status == "failed" and not sol.success
    assert sol.message == "Maximum_Iterations_Exceeded"  # IPOPT's own return status
    assert sol.tf_days is None
    assert sol.iterations == 3
    assert "max_iter" in sol.hint
    with pytest.raises(RuntimeError, match="Maximum_Iterations_Exceeded"):
        sol.to_dataframe()
    assert len(sol.to_dataframe(allow_failed=True)) == 2 * (DEFAULT_NODES - 1) + 1


def test_too_coarse_mesh_is_not_trusted():
    # a0 = 0.05 mm/s^2 to Mars spirals ~10 times: 100 intervals are < 20 per revolution.
    sol = solve(Rendezvous.to_target("mars"), Sail(0.05, 20), SolveOptions(nodes=101))
    assert sol.status == "failed" and sol.message == "Mesh_Too_Coarse" and sol.tf_days is None
    assert "nodes >=" in sol.hint


def test_too_long_spiral_fails_with_what_to_change():
    """A spiral too long for the automatic mesh (2001 nodes) is not attempted; the hint offers an
    explicit mesh only where the solver accepts one (MAX_NODES = 4001), and a stronger sail always."""
    sol = solve(Rendezvous(rf_au=0.3), Sail(0.15, 5))  # about 3100 nodes: within MAX_NODES
    assert sol.status == "failed" and sol.message == "Not_Attempted" and sol.tf_days is None
    assert "nodes=" in sol.hint and "a0_mm_s2" in sol.hint
    sol = solve(Rendezvous(rf_au=0.3), Sail(0.05, 5))  # about 9400 nodes: beyond it
    assert sol.message == "Not_Attempted" and "nodes=" not in sol.hint
    assert "MAX_NODES" in sol.hint and "a0_mm_s2" in sol.hint


def test_warm_start_from_neighbour(mars_solution):
    neighbour = solve(Rendezvous.to_target("mars"), Sail(0.55, 20), guess=mars_solution)
    assert neighbour.status == "optimal"
    assert neighbour.iterations < mars_solution.iterations
    assert neighbour.tf_days < mars_solution.tf_days  # more thrust, shorter flight


@pytest.mark.parametrize("target", ["mars", "venus"])
def test_resimulation_meets_paper_tolerance(target, mars_solution, venus_solution):
    """Integrating the collocated control with DOP853 reaches the target orbit within the
    paper's own boundary tolerances: 100 km and 0.1 m/s (Mengali et al. 2008, "Numerical
    Simulations")."""
    from esail_ocp.verification.resimulation import resimulate

    check = resimulate(mars_solution if target == "mars" else venus_solution)
    assert check.terminal_radius_error_km < 100.0
    assert check.terminal_velocity_error_m_s < 0.1
    df = check.to_dataframe()
    assert list(df.columns) == ["t_days", "position_error_km", "velocity_error_m_s"]
    assert df["position_error_km"].iloc[0] == pytest.approx(0.0, abs=1e-6)


def test_resimulation_refuses_failed_solution():
    from esail_ocp.verification.resimulation import resimulate

    failed = solve(Rendezvous.to_target("mars"), Sail(0.5, 20), SolveOptions(ipopt_options={"max_iter": 3}))
    with pytest.raises(ValueError, match="status = 'failed'"):
        resimulate(failed)
