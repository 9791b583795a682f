"""Every optimal direct solution carries its own re-simulation (docs/method.md, section 6).

The tolerances are the first paper's boundary tolerances (Mengali et al. 2008, "Numerical
Simulations": 100 km and 0.1 m/s), in canonical units: 100 km = 6.7e-7 AU, 0.1 m/s = 3.4e-6 AU/TU.
"""

from __future__ import annotations

import math

from esail_ocp import DistanceMission, Rendezvous, Sail, solve
from esail_ocp.constants import AU_M, VU_M_S
from esail_ocp.options import SolveOptions
from esail_ocp.verification.resimulation import resimulate


def test_optimal_solution_carries_its_verification():
    solution = solve(Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    check = solution.verification
    assert solution.success and check is not None
    assert 0.0 < check.final_state_error < 0.1 / VU_M_S
    assert check.terminal_radius_error_km < 100.0 and check.terminal_velocity_error_m_s < 0.1
    # the same numbers as an explicit re-simulation, and in the JSON summary
    again = resimulate(solution)
    assert math.isclose(again.final_state_error, check.final_state_error, rel_tol=1e-9, abs_tol=1e-15)
    assert solution.to_dict()["verification"]["max_state_deviation"] == check.max_state_deviation
    # max_state_deviation is the larger of the position [AU] and velocity [AU/TU] differences
    assert check.max_state_deviation >= check.max_position_error_km * 1e3 / AU_M


def test_failed_solution_has_no_verification():
    failed = solve(
        Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0), SolveOptions(ipopt_options={"max_iter": 3})
    )
    assert not failed.success and failed.verification is None
    assert failed.to_dict()["verification"] is None


def test_parking_orbit_missions_are_verified_too():
    solution = solve(DistanceMission(1.524), Sail(a0_mm_s2=1.5, alpha_max_deg=20.0))
    assert solution.success
    # psi = r - R at the integrated final state, canonical (AU): within the paper's 100 km
    assert solution.verification.final_state_error < 100e3 / AU_M


def test_retry_policy_rescues_a_failed_solve_and_says_so():
    """Earth-Mars needs 30 IPOPT iterations with the monotone barrier update and 19 with the
    adaptive one (measured, objective scale 10). Capped at 26 the first solve fails; the retry
    policy's next try, the adaptive update with the caller's cap kept, converges, and the Solution
    lists both tries."""
    sail = Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    mission = Rendezvous.to_target("mars")
    assert not solve(mission, sail, SolveOptions(ipopt_options={"max_iter": 26}, retries=False)).success
    rescued = solve(mission, sail, SolveOptions(ipopt_options={"max_iter": 26}))
    assert rescued.success and len(rescued.attempts) == 2
    assert "Maximum_Iterations_Exceeded" in rescued.attempts[0] and "adaptive" in rescued.attempts[1]
    assert rescued.to_dict()["attempts"] == list(rescued.attempts)
    # the policy is deterministic: the same inputs give the same answer, bit for bit
    again = solve(mission, sail, SolveOptions(ipopt_options={"max_iter": 26}))
    assert again.tf_days == rescued.tf_days and again.attempts == rescued.attempts


def test_when_every_retry_fails_the_hint_lists_them():
    failed = solve(
        Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0), SolveOptions(ipopt_options={"max_iter": 3})
    )
    assert not failed.success and failed.message == "Maximum_Iterations_Exceeded"
    assert len(failed.attempts) == 4 and "Tried:" in failed.hint
    for description in ("adaptive", "last iterate", "stretched"):
        assert description in failed.hint


def test_one_time_and_many_times_give_the_same_control_and_dynamics():
    """The scalar fast paths (an ODE right-hand side asks for one time, one state) agree with the
    vectorised ones exactly, inside the mesh and past its ends (held to the end intervals)."""
    import numpy as np

    from esail_ocp.models.polar import polar_dynamics
    from esail_ocp.transcriptions.hermite_simpson import HermiteSimpson

    t = np.linspace(0.0, 2.0, 9)  # 4 intervals: nodes at 0, 0.5, ..., midpoints between
    u = np.vstack([np.sin(3 * t), np.cos(t) ** 2])
    queries = np.array([-0.1, 0.0, 0.13, 0.5, 1.26, 1.999, 2.0, 2.2])
    many = HermiteSimpson.interpolate_controls(t, u, queries)
    one = np.column_stack([HermiteSimpson.interpolate_controls(t, u, q) for q in queries])
    assert np.array_equal(many, one)
    # through its samples, to round-off (values of order 1: a few ulps of the Lagrange basis)
    assert np.allclose(HermiteSimpson.interpolate_controls(t, u, t), u, rtol=0.0, atol=1e-15)
    x = np.array([[1.0, 1.3], [0.2, 0.4], [0.01, -0.02], [1.0, 0.8]])
    uu = np.array([[0.6, 0.0], [0.8, 1.0]])

    def accel(r):
        return 0.01 / r**2

    both = polar_dynamics(x, uu, accel)
    column = both[:, 1]
    assert np.array_equal(column, polar_dynamics(list(x[:, 1]), list(uu[:, 1]), accel))  # numpy scalars
    assert np.array_equal(column, polar_dynamics([float(v) for v in x[:, 1]], [float(v) for v in uu[:, 1]], accel))
    assert np.array_equal(column, polar_dynamics([np.asarray(v) for v in x[:, 1]], uu[:, 1], accel))  # 0-d arrays
    mixed = polar_dynamics(x[:, 1], uu, accel)  # one state, two controls: broadcast, as before
    assert mixed.shape == (4, 2) and np.array_equal(mixed[:, 1], column)
    wide = polar_dynamics(x.astype(np.float32), uu.astype(np.float32), accel)  # the dtype the array path keeps
    assert polar_dynamics(x[:, 1].astype(np.float32), uu[:, 1].astype(np.float32), accel).dtype == wide.dtype
