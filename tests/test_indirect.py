"""The indirect (shooting) solution and its comparison with the direct one.

Reference values and tolerances:
  * Mengali, Quarta & Janhunen 2008, "Numerical Simulations": 587 days to Mars and 327 days to
    Venus at a0 = 0.5 mm/s^2, alpha_max = 20 deg (whole days; tolerance 1 day).
  * The acceptance criteria of docs/method.md, section 10: shooting residual < 1e-9; direct and indirect flight times
    within 1e-4 relative at the default mesh; |H - 1| <= 1e-8 along the extremal (H(tf) = 1
    normalisation and H constant for an autonomous system); lambda_theta = 0 (free final polar
    angle, Eqs. (22) and (25)).
  * Collocation error: across a thrust switch Hermite-Simpson converges at first order
    (docs/method.md, section 7), so the error of tf on N nodes is estimated as 2 |tf(N) - tf(2N - 1)|.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, solve
from esail_ocp.cli import main
from esail_ocp.constants import TU_DAYS
from esail_ocp.indirect import INDIRECT_COLUMNS, ShootingGuess, costates_from_direct, solve_indirect
from esail_ocp.options import IndirectOptions, RefineOptions, SolveOptions
from esail_ocp.verification.comparison import COMPARISON_COLUMNS, compare

from helpers import (  # the acceptance criteria, shared with tests/test_refine.py
    DESIGN_GRID,
    H_ERROR_MAX,
    REFINED_IN_TEST_REFINE,
    REL_TF_MAX,
    RESIDUAL_MAX,
    check_design_point,
    check_extremal,
)

# mars_indirect and venus_indirect: session fixtures of tests/conftest.py


@pytest.mark.parametrize("case, paper_tf_days", [("mars", 587.0), ("venus", 327.0)])
def test_paper_cases(case, paper_tf_days, request):
    direct = request.getfixturevalue(f"{case}_solution")
    indirect = request.getfixturevalue(f"{case}_indirect")
    check_extremal(direct, indirect)
    assert indirect.tf_days == pytest.approx(paper_tf_days, abs=1.0)
    # single shot from the direct estimate, no continuation needed
    assert len(indirect.attempts) == 1 and indirect.attempts[0].endswith("converged")
    # thrust - coast - thrust, as the direct solution (and Fig. 9 for Mars)
    assert len(indirect.switch_times_days) == 2 and len(indirect.coast_arcs_days) == 1


def test_earth_mars_coast_length(mars_indirect):
    ((start, end),) = mars_indirect.coast_arcs_days
    assert end - start == pytest.approx(85.0, abs=5.0)  # Fig. 9: "about 85 days"; see test_rendezvous_paper


@pytest.mark.parametrize(
    "target, a0, alpha_max", [p for p in DESIGN_GRID if p not in REFINED_IN_TEST_REFINE], ids=lambda v: str(v)
)
def test_design_grid_direct_and_indirect_agree(target, a0, alpha_max):
    """The design grid (DESIGN_GRID); its first 12 points are checked the same way in tests/test_refine.py."""
    mission, sail = Rendezvous.to_target(target), Sail(a0, alpha_max)
    direct = solve(mission, sail)
    assert direct.success, direct.message
    indirect = solve_indirect(mission, sail, direct)
    check_design_point(mission, sail, direct, indirect)


def test_every_design_point_is_checked():
    """Every point of DESIGN_GRID is checked, here or in tests/test_refine.py (which refines
    REFINED_IN_TEST_REFINE, the points this file leaves out)."""
    assert set(REFINED_IN_TEST_REFINE) <= set(DESIGN_GRID)


def test_comparison_table(mars_solution, mars_indirect):
    cmp = compare(mars_solution, mars_indirect)
    df = cmp.to_dataframe()
    assert tuple(df.columns) == COMPARISON_COLUMNS
    row = df.set_index("quantity")
    assert abs(row.loc["flight time, relative difference", "difference"]) <= REL_TF_MAX
    assert cmp.same_structure and len(cmp.switch_times_indirect_days) == 2
    # A collocation solution locates a switch within one mesh interval h = tf / (nodes - 1).
    h_days = mars_solution.tf_days / (mars_solution.nodes - 1)
    assert cmp.max_switch_time_difference_days < h_days
    # Costates from the defect multipliers are first-order estimates: within a few h / tf.
    assert max(cmp.costate_difference.values()) < 3.0 / (mars_solution.nodes - 1)
    # Trajectories: both reach the same orbit; the difference stays below the Sun-Mars scale
    # by orders of magnitude (it is dominated by the switch-time offsets).
    assert 0.0 < cmp.max_position_difference_km < 1e4
    json.dumps(cmp.to_dict())


def test_comparison_rejects_failed_or_mismatched(mars_solution, venus_solution, mars_indirect):
    with pytest.raises(ValueError, match="different problems"):
        compare(venus_solution, mars_indirect)
    failed = solve_indirect(mars_solution.mission, mars_solution.sail, mars_solution, options=IndirectOptions(max_iterations=1))
    with pytest.raises(ValueError, match="indirect.status"):
        compare(mars_solution, failed)


def test_non_converged_shooting_is_reported_not_a_number(mars_solution):
    result = solve_indirect(mars_solution.mission, mars_solution.sail, mars_solution, options=IndirectOptions(max_iterations=1))
    assert result.status == "failed" and result.tf_days is None
    assert math.isfinite(result.residual) and result.residual > 1e-10
    assert "Newton" in result.message and result.hint
    report = result.to_dict()
    assert report["tf_days"] is None and report["residual"] == result.residual
    # no structure is reported for a trajectory that is not an extremal
    assert result.switch_times_days == () and result.coast_arcs_days == () and result.events == ()
    assert report["switch_times_days"] == [] and report["lambda0"] is None
    with pytest.raises(RuntimeError, match="allow_failed"):
        result.to_dataframe()
    assert tuple(result.to_dataframe(allow_failed=True).columns) == INDIRECT_COLUMNS


GARBAGE = dict(lam0=[0.0, 0.0, -1.0, 0.1], tf=10.0, nu=[0.0, 0.0, 0.0])  # the primer points at the Sun: the sail coasts


def test_garbage_guess_fails_cleanly(mars_solution):
    """Nothing can be matched from a guess that coasts: a failed status, not a number. Two Newton
    iterations (the small variant: the default 40 take half a minute of failing line searches)."""
    result = solve_indirect(
        mars_solution.mission, mars_solution.sail, ShootingGuess(**GARBAGE), options=IndirectOptions(max_iterations=2)
    )
    assert result.status == "failed" and result.tf_days is None
    assert result.residual > 1e-3
    assert result.attempts and "single shot" in result.attempts[0]


@pytest.mark.slow
def test_garbage_guess_fails_cleanly_with_every_iteration(mars_solution):
    result = solve_indirect(mars_solution.mission, mars_solution.sail, ShootingGuess(**GARBAGE))
    assert result.status == "failed" and result.tf_days is None
    assert result.residual > 1e-3
    assert result.attempts and "single shot" in result.attempts[0]


@pytest.mark.parametrize("a0, alpha_max", [(0.6, 20.0), pytest.param(1.0, 25.0, marks=pytest.mark.slow)])
def test_continuation_from_a_solved_neighbour(mars_solution, mars_indirect, a0, alpha_max):
    """A single shot from a bad guess fails; continuation from (0.5, 20) succeeds: to (0.6, 20) by
    default (three steps), to (1.0, 25) under -m slow (about 20 s: its first step fails and is halved)."""
    mission, sail = mars_solution.mission, Sail(a0, alpha_max)
    bad = ShootingGuess(lam0=[0.0, 0.0, -1.0, 0.1], tf=10.0, nu=[0.0, 0.0, 0.0])
    result = solve_indirect(mission, sail, bad, neighbour=mars_indirect)
    assert result.success, result.attempts
    assert not result.attempts[0].endswith("converged")
    assert any(a.startswith("continuation") for a in result.attempts)
    direct = solve(mission, sail)
    check_extremal(direct, result)


def test_stalled_continuation_keeps_the_single_shot_result(mars_solution, mars_indirect):
    """One Newton iteration per step cannot finish any continuation step: the result is the
    single shot's, with its own residual, not an intermediate sail's."""
    mission, sail = mars_solution.mission, Sail(1.0, 25.0)
    bad = ShootingGuess(lam0=[0.0, 0.0, -1.0, 0.1], tf=10.0, nu=[0.0, 0.0, 0.0])
    alone = solve_indirect(mission, sail, bad, options=IndirectOptions(max_iterations=1))
    result = solve_indirect(mission, sail, bad, neighbour=mars_indirect, options=IndirectOptions(max_iterations=1))
    assert result.status == "failed" and result.tf_days is None
    assert "stalled" in result.attempts[-1]
    assert result.residual == alone.residual


def test_plot_comparison(mars_solution, mars_indirect, tmp_path):
    from esail_ocp.plotting import plot_comparison, save_figure

    fig = plot_comparison(compare(mars_solution, mars_indirect))
    assert len(fig.axes) == 3
    costate_lines = [ln for ln in fig.axes[0].lines if ln.get_label().endswith("(indirect)")]
    assert len(costate_lines) == 4
    path = tmp_path / "comparison.png"
    save_figure(fig, path)
    assert path.stat().st_size > 10_000


@pytest.mark.parametrize("arcs", [3, pytest.param(4, marks=pytest.mark.slow)])
def test_multiple_shooting_jacobian_and_solution(mars_solution, mars_indirect, arcs):
    """Multiple shooting (3 arcs, the middle one between two cuts; 4 arcs under -m slow: the
    central differences take 64 propagations) from the direct solution: its Jacobian against central
    differences (as the single-shooting one in test_pmp), and the same extremal as the single
    shot (the two solve the same equations; tf to 1e-9 relative)."""
    from esail_ocp.indirect.shooting import Shooting
    from esail_ocp.indirect.strategies import _multiple_then_single

    shooting = Shooting(mars_solution.mission, mars_solution.sail)
    est = costates_from_direct(mars_solution)
    fractions = np.linspace(0.0, 1.0, arcs + 1)
    t_cuts = fractions[1:-1] * est.guess.tf
    cuts = np.vstack(
        [
            np.vstack([np.interp(t_cuts, mars_solution.t, r) for r in mars_solution.x]),
            np.vstack([np.interp(t_cuts, est.t, r) for r in est.lam]),
        ]
    ).T.ravel()
    P = np.concatenate([est.guess.lam0, cuts, [est.guess.tf], est.guess.nu])
    _, jac = shooting.multiple_residual(P, fractions, jacobian=True)
    fd = np.zeros_like(jac)
    for k in range(P.size):
        e = np.zeros_like(P)
        e[k] = 1e-6 * max(1.0, abs(P[k]))
        fd[:, k] = (shooting.multiple_residual(P + e, fractions) - shooting.multiple_residual(P - e, fractions)) / (2 * e[k])
    assert np.max(np.abs(jac - fd)) <= 1e-6 * np.max(np.abs(jac))
    p, norm, _, message, steps, multiple = _multiple_then_single(
        shooting, mars_solution, IndirectOptions(tolerance=1e-10, max_iterations=40)
    )
    assert norm < 1e-10 and message == "converged" and len(steps) == 2 and multiple is not None
    assert p[4] * TU_DAYS == pytest.approx(mars_indirect.tf_days, rel=1e-9)


@pytest.mark.slow
def test_multiple_shooting_rescues_a_long_spiral():
    """1 AU -> 2.5 AU at a0 = 0.1 mm/s^2, alpha_max = 35 deg (11 years, 3 coast arcs): the single
    shot from the direct estimate diverges; multiple shooting converges and its lambda(0) then
    converges as a single shot. Agreement with the direct tf: 1e-4 (docs/method.md, section 10)."""
    mission, sail = Rendezvous(rf_au=2.5), Sail(0.1, 35.0)
    direct = solve(mission, sail)
    indirect = solve_indirect(mission, sail, direct)
    assert not indirect.attempts[0].endswith("converged")
    assert indirect.attempts[1].startswith("multiple shooting") and indirect.attempts[1].endswith("converged")
    check_extremal(direct, indirect)


@pytest.mark.parametrize("max_iterations", [pytest.param(40, marks=pytest.mark.slow), 3])
def test_singular_arc_is_named_in_the_hint(max_iterations):
    """1 AU -> 2 AU at a0 = 3 mm/s^2, alpha_max = 20 deg: the direct solution throttles partially
    over most of a 600-day 'coast' (a singular or nearly singular arc, which the bang-bang law of
    Eq. (28) does not cover); the shooting fails and says why, instead of returning a number.
    The default 40 Newton iterations take most of a minute; 3 always run."""
    mission, sail = Rendezvous(rf_au=2.0), Sail(3.0, 20.0)
    direct = solve(mission, sail)
    partial = (direct.throttle > 0.05) & (direct.throttle < 0.95)
    assert partial.mean() > 0.2  # the direct solution itself is not bang-bang here
    result = solve_indirect(mission, sail, direct, options=IndirectOptions(max_iterations=max_iterations))
    assert result.status == "failed" and result.tf_days is None
    assert "singular" in result.hint


def test_bad_arguments(mars_solution, mars_indirect):
    mission, sail = mars_solution.mission, mars_solution.sail
    with pytest.raises(ValueError, match="tol"):
        solve_indirect(mission, sail, mars_solution, options=IndirectOptions(tolerance=0.0))
    with pytest.raises(ValueError, match="max_iter"):
        solve_indirect(mission, sail, mars_solution, options=IndirectOptions(max_iterations=0))
    with pytest.raises(ValueError, match="options"):
        solve_indirect(mission, sail, mars_solution, options={"tolerance": 1e-9})
    with pytest.raises(ValueError, match="guess"):
        solve_indirect(mission, sail, "mars")
    with pytest.raises(ValueError, match="nu"):
        solve_indirect(mission, sail, ShootingGuess([1, 0, 1, 1], 10.0, [0.0]))
    with pytest.raises(ValueError, match="lam0"):
        ShootingGuess([1, 0, 1, math.nan], 10.0, [0, 0, 0])
    for tf in (-1.0, 0.0, math.inf, 1e5):  # 1e5 TU: an integration of minutes, not a mission
        with pytest.raises(ValueError, match="tf"):
            ShootingGuess([1, 0, 1, 1], tf, [0, 0, 0])
    failed_direct = solve(mission, sail, SolveOptions(ipopt_options={"max_iter": 2}))
    with pytest.raises(ValueError, match="status"):
        solve_indirect(mission, sail, failed_direct)
    with pytest.raises(ValueError, match="mission"):
        solve_indirect(
            Rendezvous.to_target("venus"),
            Sail(1.0, 25.0),
            ShootingGuess([0, 0, -1, 0.1], 5.0, [0, 0, 0]),
            neighbour=mars_indirect,
        )


def test_cli_indirect(capsys):
    assert main(["rendezvous", "--target", "venus", "--json", "--indirect"]) == 0
    out = json.loads(capsys.readouterr().out)
    ind = out["indirect"]
    assert ind["status"] == "optimal"
    assert ind["residual"] < RESIDUAL_MAX
    assert ind["tf_days"] == pytest.approx(327.0, abs=1.0)  # paper: 327 days
    assert abs(out["relative_difference_tf"]) <= REL_TF_MAX
    assert out["relative_difference_tf"] == pytest.approx((ind["tf_days"] - out["tf_days"]) / out["tf_days"])


def test_cli_indirect_failure_is_reported(capsys):
    code = main(["rendezvous", "--target", "mars", "--json", "--indirect", "--indirect-max-iterations", "1"])
    assert code == 1
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "optimal"  # the direct solve itself succeeded
    assert out["indirect"]["status"] == "failed" and out["indirect"]["tf_days"] is None
    assert out["indirect"]["residual"] > 1e-10
    assert out["relative_difference_tf"] is None


def test_cli_indirect_not_attempted_after_direct_failure(capsys):
    assert main(["rendezvous", "--target", "mars", "--json", "--indirect", "--max-iter", "2"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "failed" and out["tf_days"] is None
    assert out["indirect"]["status"] == "not_attempted" and out["indirect"]["tf_days"] is None
    assert out["relative_difference_tf"] is None


def test_multiple_shooting_extremal_is_adopted_when_every_single_shot_fails(mars_solution, mars_indirect, monkeypatch):
    """The small variant of the next test (which takes minutes): Earth-Mars with every single shot
    made to fail, so the multiple-shooting extremal from the direct solution must be adopted after
    its own check of the control law. It is the single shot's extremal: tf within 1e-9 of it (the
    two solve the same equations), and the same acceptance criteria (docs/method.md, section 10)."""
    from esail_ocp.indirect.shooting import Shooting

    def failing_single_shot(self, p0, **_):
        return np.asarray(p0, dtype=float), math.inf, 1, "diverged (made to fail by the test)"

    monkeypatch.setattr(Shooting, "newton", failing_single_shot)
    result = solve_indirect(mars_solution)
    assert result.success, result.attempts
    assert result.attempts[0].startswith("single shot") and "made to fail" in result.attempts[0]
    assert result.attempts[-1].startswith("adopted the multiple-shooting extremal")
    assert result.residual < RESIDUAL_MAX and result.max_hamiltonian_error <= H_ERROR_MAX
    assert result.tf_days == pytest.approx(mars_indirect.tf_days, rel=1e-9)


@pytest.mark.slow
def test_multiple_shooting_extremal_is_adopted_when_the_single_shot_fails():
    """Fig. 13 range of Mengali et al. 2008 at r_f = 3.9 AU (a0 = 0.5 mm/s^2, alpha_max = 30 deg,
    1.8 revolutions, two coast arcs): single shots from lambda(0) diverge, multiple shooting
    converges and is adopted. Checks (docs/method.md, section 10): residual < 1e-9 and |H - 1| <= 1e-8; the
    refined direct flight time within 1e-7."""
    mission, sail = Rendezvous(rf_au=3.9), Sail(0.5, 30.0)
    refined = solve(mission, sail, SolveOptions(refine=RefineOptions()))
    assert refined.success, refined.hint
    indirect = solve_indirect(mission, sail, refined)
    assert indirect.success, indirect.attempts
    assert indirect.attempts[-1].startswith("adopted the multiple-shooting extremal")
    assert indirect.residual < RESIDUAL_MAX and indirect.max_hamiltonian_error <= H_ERROR_MAX
    assert abs(indirect.tf_days - refined.tf_days) / indirect.tf_days <= 1e-7
    assert len(indirect.switch_times_days) == len(refined.switch_times_days) == 4


@pytest.mark.slow
def test_overflowing_saltation_is_a_failure_not_an_exception():
    """1 AU -> 2.7 AU at a0 = 0.5 mm/s^2, alpha_max = 30 deg from the 101-node direct solution (a
    non-global two-coast optimum): a multiple-shooting trial once produced a non-finite
    variational state at a nearly grazing switch and solve_ivp raised. It must end as a failed
    status with the attempts listed."""
    mission, sail = Rendezvous(rf_au=2.7), Sail(0.5, 30.0)
    direct = solve(mission, sail, SolveOptions(nodes=101))
    result = solve_indirect(mission, sail, direct)
    assert result.status in ("optimal", "failed") and result.attempts
    if not result.success:
        assert result.tf_days is None and math.isfinite(result.residual)
