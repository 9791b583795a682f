"""Switching-structure and mesh refinement.

Reference values and tolerances:
  * The independent check is the indirect (Pontryagin shooting) extremal of the same problem,
    integrated with DOP853 at rtol = atol = 1e-12 and converged to a residual below 1e-10: its
    flight time and switch times are accurate far beyond the tolerances below.
  * docs/method.md, section 10: refined direct and indirect flight times agree to <= 1e-7
    relative, thrust switch times to <= 1e-3 days, and the re-simulated final-state error
    (largest |psi_i| of the terminal constraints, canonical) is <= 1e-6 after refinement; on the
    paper cases and the first 12 cases of the design grid of tests/helpers.py (Mars and Venus,
    a0 in {0.2, 1, 6} mm/s^2, alpha_max in {20, 35} deg).
  * Mengali, Quarta & Janhunen 2008, "Numerical Simulations": 587 days to Mars and 327 days to
    Venus at a0 = 0.5 mm/s^2, alpha_max = 20 deg, a thrust-coast-thrust structure (Fig. 9 for
    Mars); whole days, tolerance 1 day.
  * Hermite-Simpson on a non-uniform mesh is checked against the exact solution of the harmonic
    oscillator, x(t) = (cos t, -sin t): the method is fourth-order (Betts 2010, "Practical
    Methods for Optimal Control", Sec. 4.6.4), so halving every interval divides the error by 16
    (tolerance: a factor 1.5 on that ratio).
"""

from __future__ import annotations

import json
import math

import casadi as ca
import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, compare, solve, solve_indirect
from esail_ocp.cli import main
from esail_ocp.direct import core
from esail_ocp.direct.refine import refine
from esail_ocp.direct.refined import Arc, RefinedSolution
from esail_ocp.direct.structure import detect_structure
from esail_ocp.missions import DistanceMission
from esail_ocp.options import RefineOptions, SolveOptions
from esail_ocp.transcriptions import check_mesh

from helpers import REFINED_IN_TEST_REFINE, check_design_point

REL_TF_MAX = 1e-7
SWITCH_DAYS_MAX = 1e-3
FINAL_STATE_ERROR_MAX = 1e-6


def check_against_indirect(refined: RefinedSolution, indirect) -> None:
    assert refined.status == "optimal", (refined.message, refined.hint, refined.steps)
    assert indirect.status == "optimal", indirect.attempts
    assert abs(refined.tf_days - indirect.tf_days) / indirect.tf_days <= REL_TF_MAX
    assert len(refined.switch_times_days) == len(indirect.switch_times_days)
    assert np.max(np.abs(np.subtract(refined.switch_times_days, indirect.switch_times_days)), initial=0.0) <= SWITCH_DAYS_MAX
    assert refined.verification.final_state_error <= FINAL_STATE_ERROR_MAX
    assert refined.max_local_error <= refined.tolerance


@pytest.mark.parametrize("case, paper_tf_days", [("mars", 587.0), ("venus", 327.0)])
def test_paper_cases_refined(case, paper_tf_days, request):
    plain = request.getfixturevalue(f"{case}_solution")
    refined = request.getfixturevalue(f"{case}_refined")  # refine(plain) (tests/conftest.py)
    indirect = request.getfixturevalue(f"{case}_indirect")  # solve_indirect from plain
    check_against_indirect(refined, indirect)
    assert refined.tf_days == pytest.approx(paper_tf_days, abs=1.0)
    # thrust - coast - thrust at the cone edge (Fig. 9)
    assert [a.kind for a in refined.arcs] == ["edge", "coast", "edge"]
    # the plain solve is limited by the switches; refinement gains orders of magnitude
    plain_error = abs(plain.tf_days - indirect.tf_days)
    assert abs(refined.tf_days - indirect.tf_days) < 1e-2 * plain_error


@pytest.mark.parametrize("target, a0, alpha_max", REFINED_IN_TEST_REFINE, ids=lambda v: str(v))
def test_design_grid_refined_meets_indirect(target, a0, alpha_max):
    """Also the design-grid checks of tests/test_indirect.py (check_design_point, tests/helpers.py:
    the acceptance criteria of the plain direct solution against the indirect one, and the
    collocation-error bound) on the same plain solve and indirect solve, which that file does not
    repeat for these points."""
    mission, sail = Rendezvous.to_target(target), Sail(a0, alpha_max)
    refined = solve(mission, sail, SolveOptions(refine=RefineOptions()))
    plain = getattr(refined, "plain", refined)  # a failed plain solve is returned unrefined
    assert plain.success, plain.message
    indirect = solve_indirect(mission, sail, plain)
    check_design_point(mission, sail, plain, indirect)
    check_against_indirect(refined, indirect)
    # The structure found by the direct side matches the extremal's thrust arcs.
    assert np.ravel(refined.coast_arcs_days) == pytest.approx(np.ravel(indirect.coast_arcs_days), abs=SWITCH_DAYS_MAX)


def test_refined_costates_and_comparison(mars_solution, mars_refined, mars_refined_indirect):
    """compare() and the costate estimate work on a refined solution, and are much closer."""
    refined = mars_refined  # refine(mars_solution) (tests/conftest.py)
    indirect = mars_refined_indirect  # solve_indirect seeded from it
    assert indirect.success and indirect.attempts[0].endswith("converged")
    plain_cmp = compare(mars_solution, indirect)
    refined_cmp = compare(refined, indirect)
    assert refined_cmp.same_structure and refined_cmp.max_switch_time_difference_days <= SWITCH_DAYS_MAX
    assert max(refined_cmp.costate_difference.values()) < 0.1 * max(plain_cmp.costate_difference.values())
    assert refined_cmp.max_position_difference_km < 0.1 * plain_cmp.max_position_difference_km


def test_steered_parking_orbit_mission_is_refined():
    """Refinement is mission-generic: a minimum-time distance mission with a cone-edge / free structure."""
    mission, sail = DistanceMission(2.0), Sail(0.5, 20.0)
    refined = solve(mission, sail, SolveOptions(refine=RefineOptions()))
    indirect = solve_indirect(mission, sail, refined.plain)
    check_against_indirect(refined, indirect)
    assert "free" in [a.kind for a in refined.arcs]


def test_detect_structure_of_the_plain_solution(mars_solution):
    arcs = detect_structure(mars_solution)
    assert [a.label for a in arcs] == ["edge +", "coast", "edge +"]
    assert arcs[0].start_days == 0.0 and arcs[-1].end_days == pytest.approx(mars_solution.tf_days)
    # the coast arc is "about 85 days" (Fig. 9 of Mengali et al. 2008), within one mesh interval
    h_days = mars_solution.tf_days / (mars_solution.nodes - 1)
    coast = mars_solution.coast_arcs_days[0]
    assert arcs[1].start_days == pytest.approx(coast[0], abs=h_days)
    assert arcs[1].end_days == pytest.approx(coast[1], abs=h_days)


def test_mesh_refinement_meets_each_tolerance(venus_solution, venus_indirect):
    loose = refine(venus_solution, RefineOptions(tolerance=1e-6))
    tight = refine(venus_solution, RefineOptions(tolerance=1e-11))
    assert loose.success and tight.success
    assert loose.max_local_error <= 1e-6 and tight.max_local_error <= 1e-11
    assert tight.nodes > loose.nodes
    indirect = venus_indirect  # solve_indirect from venus_solution (tests/conftest.py)
    assert abs(tight.tf_days - indirect.tf_days) < abs(loose.tf_days - indirect.tf_days)
    assert any("mesh refined" in step.action for step in tight.steps)


def test_refined_solution_is_a_usable_solution(mars_solution, mars_refined):
    refined = mars_refined  # refine(mars_solution) (tests/conftest.py)
    df = refined.to_dataframe()
    assert df["phase"].nunique() == 3
    assert np.all(np.isfinite(df.drop(columns=["alpha_deg", "sail_rate_deg_day"])))
    report = refined.to_dict()
    json.dumps(report, allow_nan=False)
    r = report["refinement"]
    assert r["tf_days"] == refined.tf_days and r["switch_times_days"] == list(refined.switch_times_days)
    assert r["verification"]["final_state_error"] <= FINAL_STATE_ERROR_MAX
    # as a guess for a neighbouring problem
    neighbour = solve(mars_solution.mission, Sail(0.52, 20.0), guess=refined)
    assert neighbour.success and neighbour.tf_days < refined.tf_days


def test_identical_inputs_give_identical_outputs(venus_solution):
    a = refine(venus_solution)
    b = refine(venus_solution)
    assert a.tf_days == b.tf_days and a.switch_times_days == b.switch_times_days
    assert np.array_equal(a.x, b.x)
    # the plain solve too, also when the retry policy runs (max_iter 36 fails first)
    for options in (None, {"max_iter": 36}):
        first = solve(venus_solution.mission, venus_solution.sail, SolveOptions(ipopt_options=options))
        again = solve(venus_solution.mission, venus_solution.sail, SolveOptions(ipopt_options=options))
        assert first.status == again.status and first.attempts == again.attempts
        assert first.tf_days == again.tf_days and np.array_equal(first.x, again.x)


def test_refinement_failure_is_reported_with_ipopt_message(mars_solution):
    failed = refine(mars_solution, RefineOptions(ipopt_options={"max_iter": 1}, tolerance=1e-11))
    assert failed.status == "failed" and failed.tf_days is None
    assert failed.message == "Maximum_Iterations_Exceeded"
    assert "refinement stopped" in failed.hint and failed.steps
    assert failed.plain is mars_solution and mars_solution.success
    json.dumps(failed.to_dict(), allow_nan=False)


def test_refinement_out_of_iterations_is_not_converged(mars_solution):
    # one solve cannot both find the structure and meet 1e-11 on the initial mesh
    failed = refine(mars_solution, RefineOptions(tolerance=1e-11, max_iterations=1))
    assert failed.status == "failed" and failed.message == "Refinement_Not_Converged"
    assert "max_iterations = 1" in failed.hint


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"tolerance": 0.0}, "tolerance"),
        ({"tolerance": 1.0}, "tolerance"),
        ({"tolerance": math.nan}, "tolerance"),
        ({"max_iterations": 0}, "max_iterations"),
    ],
)
def test_bad_refinement_input(mars_solution, kwargs, match):
    with pytest.raises(ValueError, match=match):
        refine(mars_solution, RefineOptions(**kwargs))


def test_refine_rejects_failed_solutions_and_stray_tolerance(mars_solution):
    failed = solve(mars_solution.mission, mars_solution.sail, SolveOptions(ipopt_options={"max_iter": 2}, retries=False))
    with pytest.raises(ValueError, match="solution.status"):
        refine(failed)
    with pytest.raises(ValueError, match="refine = 1e-08"):  # a tolerance where the refinement's options belong
        solve(mars_solution.mission, mars_solution.sail, SolveOptions(refine=1e-8))
    # a plain failure is returned as it is
    assert (
        solve(
            mars_solution.mission,
            mars_solution.sail,
            SolveOptions(ipopt_options={"max_iter": 2}, retries=False, refine=RefineOptions()),
        ).status
        == "failed"
    )


def _oscillator_error(mesh: np.ndarray) -> float:
    """Final-node error of Hermite-Simpson on x'' = -x over [0, 1] with no control (nu = 0)."""
    x = ca.SX.sym("x", 2)
    w = ca.SX.sym("w", 0)
    p = ca.SX.sym("p", 0)
    f = ca.Function("f", [x, w, p], [ca.vertcat(x[1], -x[0])])

    def define(b: core.Builder) -> None:
        phase = b.phase("oscillator", f, mesh.size - 1, 1.0)
        b.subject_to("initial", phase.x_nodes[:, 0] == [1.0, 0.0])
        b.minimize(0)

    problem = core.problem(f"test: harmonic oscillator on {mesh.size - 1} intervals", define)
    run = problem.solve(
        {"oscillator.mesh": mesh},
        lambda pr: pr.phase_initial("oscillator", mesh, lambda s: np.vstack([np.ones_like(s), np.zeros_like(s)]), None),
        {"print_level": 0, "sb": "yes", "tol": 1e-14},
    )
    assert run.converged
    samples = run.phase_samples("oscillator", mesh)
    assert np.array_equal(samples.s[samples.is_node], mesh)
    return float(np.max(np.abs(samples.x[:, -1] - [math.cos(1.0), -math.sin(1.0)])))


def test_hermite_simpson_on_a_nonuniform_mesh_is_fourth_order():
    """Halving every interval of a graded mesh divides the error by 2^4 (Hermite-Simpson is
    fourth-order, Betts 2010, Sec. 4.6.4); tolerance a factor 1.5 on the ratio."""
    mesh = np.array([0.0, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.62, 0.75, 0.9, 1.0])
    halved = np.sort(np.concatenate([mesh, 0.5 * (mesh[:-1] + mesh[1:])]))
    coarse, fine = _oscillator_error(mesh), _oscillator_error(halved)
    assert coarse < 1e-6
    assert 16.0 / 1.5 <= coarse / fine <= 16.0 * 1.5
    with pytest.raises(ValueError, match="mesh"):
        check_mesh([0.0, 0.5, 0.4, 1.0], 3)


def test_warm_start_from_a_neighbour_uses_its_multipliers(mars_solution):
    """Primal-dual warm start: same answer as a cold start (to IPOPT's tolerance), fewer iterations."""
    sail = Sail(0.55, 20.0)
    warm = solve(mars_solution.mission, sail, guess=mars_solution)
    primal = solve(mars_solution.mission, sail, SolveOptions(dual_warm_start=False), guess=mars_solution)
    assert warm.dual_warm_start and not primal.dual_warm_start
    assert warm.tf_days == pytest.approx(primal.tf_days, rel=1e-9)
    assert warm.iterations < primal.iterations
    # another mesh: the multipliers do not fit, so only the trajectory is used
    other = solve(mars_solution.mission, sail, SolveOptions(nodes=121), guess=mars_solution)
    assert other.success and not other.dual_warm_start


def test_cli_refine_json(capsys):
    code = main(["rendezvous", "--target", "venus", "--refine", "--tolerance", "1e-9", "--indirect", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0
    ref = out["refinement"]
    assert ref["status"] == "optimal" and len(ref["switch_times_days"]) == 2
    assert abs(ref["relative_difference_tf"]) <= REL_TF_MAX
    assert ref["verification"]["final_state_error"] <= FINAL_STATE_ERROR_MAX
    assert set(out["verification"]) >= {"final_state_error", "max_state_deviation"}


def test_cli_refine_text_and_bad_tolerance(capsys):
    assert main(["rendezvous", "--target", "mars", "--refine"]) == 0
    assert "refined: tf = " in capsys.readouterr().out
    assert main(["rendezvous", "--target", "mars", "--tolerance", "1e-8"]) == 2
    assert "--tolerance" in capsys.readouterr().err
    assert main(["rendezvous", "--target", "mars", "--refine", "--tolerance", "0"]) == 2
    assert main(["distance", "--distance-au", "2", "--refine"]) == 2
    assert "--a0-mm-s2" in capsys.readouterr().err


def test_cli_refine_failure_exit_status(capsys, monkeypatch):
    import esail_ocp.direct.refine as direct_refine  # the command imports it when it runs

    # one multi-phase solve cannot both settle the structure and meet 1e-11
    monkeypatch.setattr(
        direct_refine, "refine", lambda solution, options: refine(solution, RefineOptions(tolerance=1e-11, max_iterations=1))
    )
    code = main(["rendezvous", "--target", "mars", "--refine", "--json"])
    captured = capsys.readouterr()
    assert code == 1
    assert json.loads(captured.out)["refinement"]["status"] == "failed"
    assert "refinement failed" in captured.err


def test_arc_labels():
    assert Arc("edge", -1).label == "edge -" and Arc("coast").label == "coast" and not Arc("coast").thrust


def test_continue_refined_input_checks(mars_solution, mars_refined, mars_refined_indirect):
    from esail_ocp.direct.refine import continue_refined

    refined = mars_refined  # refine(mars_solution) (tests/conftest.py)
    with pytest.raises(ValueError, match="previous"):
        continue_refined(mars_solution, mars_solution.mission)
    with pytest.raises(ValueError, match="mission"):
        continue_refined(refined, None)
    with pytest.raises(ValueError, match="guess"):
        continue_refined(refined, mars_solution.mission, guess=mars_solution)
    # the same problem again from its own refinement (on a fresh uniform mesh per arc): within
    # 1e-7 (docs/method.md, section 10) of the indirect extremal
    again = continue_refined(refined, mars_solution.mission)
    assert again.success and again.plain is None
    indirect = mars_refined_indirect  # solve_indirect seeded from refined
    assert abs(again.tf_days - indirect.tf_days) <= REL_TF_MAX * indirect.tf_days
