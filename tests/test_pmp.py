"""Unit tests of the necessary conditions (esail_ocp.indirect.pmp) against Mengali et al. 2008.

The Hamiltonian and the Euler-Lagrange equations below are typed from the paper (Eqs. 20-24,
canonical units, mu_sun = 1, r_earth = 1); the package generates its own by automatic
differentiation, so the comparison checks both the single dynamics definition and the AD.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, ShootingGuess, solve, solve_indirect
from esail_ocp.constants import TU_DAYS
from esail_ocp.indirect.costates import costates_from_direct
from esail_ocp.indirect.pmp import ArcMode, PMPSystem, hamiltonian, optimal_control
from esail_ocp.indirect.propagation import _Propagation
from esail_ocp.indirect.result import _law_violation
from esail_ocp.indirect.shooting import Shooting
from esail_ocp.options import IndirectOptions

RNG = np.random.default_rng(20081)


def random_points(n=50):
    """Random states (r in [0.3, 3] AU, any theta, speeds of order 1), costates, controls."""
    x = np.vstack([RNG.uniform(0.3, 3.0, n), RNG.uniform(-np.pi, np.pi, n), RNG.normal(0, 0.3, n), RNG.uniform(0.3, 1.5, n)])
    lam = RNG.normal(0, 5.0, (4, n))
    alpha = RNG.uniform(-0.6, 0.6, n)
    tau = RNG.uniform(0.0, 1.0, n)
    return x, lam, alpha, tau


def paper_hamiltonian(x, lam, alpha, tau, a0, kappa=7 / 6):
    """Mengali et al. 2008, Eq. (20) (exponent 7/6 generalised to kappa)."""
    r, _, vr, vt = x
    lr, lt, lvr, lvt = lam
    return (
        lr * vr
        + lt * vt / r
        + lvr * (vt**2 / r - 1 / r**2)
        - lvt * vr * vt / r
        + a0 * tau * (lvr * np.cos(alpha) + lvt * np.sin(alpha)) * (1 / r) ** kappa
    )


def paper_costate_rates(x, lam, alpha, tau, a0, kappa=7 / 6):
    """Mengali et al. 2008, Eqs. (21)-(24) (the 7/6 of Eq. (21) generalised to kappa)."""
    r, _, vr, vt = x
    lr, lt, lvr, lvt = lam
    s = lvr * np.cos(alpha) + lvt * np.sin(alpha)
    dlr = (
        lt * vt / r**2 + lvr * (vt**2 / r**2 - 2 / r**3) - lvt * vr * vt / r**2 + kappa * a0 * tau / r * (1 / r) ** kappa * s
    )  # Eq. (21)
    dlt = np.zeros_like(r)  # Eq. (22)
    dlvr = -lr + lvt * vt / r  # Eq. (23)
    dlvt = -lt / r - 2 * lvr * vt / r + lvt * vr / r  # Eq. (24)
    return np.array([dlr, dlt, dlvr, dlvt])


@pytest.mark.parametrize("kappa", [7 / 6, 1.0])
def test_hamiltonian_and_costate_equations_match_eqs_20_to_24(kappa):
    sail = Sail(a0_mm_s2=2.0, alpha_max_deg=35.0, kappa=kappa)
    system = PMPSystem(sail)
    x, lam, alpha, tau = random_points()
    u = tau * np.vstack([np.cos(alpha), np.sin(alpha)])
    for k in range(x.shape[1]):
        H = float(system.hamiltonian_fn(x[:, k], lam[:, k], u[:, k]))
        rates = np.asarray(system.costate_fn(x[:, k], lam[:, k], u[:, k])).ravel()
        # Both sides are the same formula evaluated differently: agreement to rounding.
        assert H == pytest.approx(paper_hamiltonian(x[:, k], lam[:, k], alpha[k], tau[k], sail.a0, kappa), rel=1e-12, abs=1e-12)
        np.testing.assert_allclose(
            rates, paper_costate_rates(x[:, k], lam[:, k], alpha[k], tau[k], sail.a0, kappa), rtol=1e-11, atol=1e-11
        )
    # and the vectorised numpy Hamiltonian agrees too
    np.testing.assert_allclose(hamiltonian(x, lam, u, sail), paper_hamiltonian(x, lam, alpha, tau, sail.a0, kappa), rtol=1e-12)


def test_lambda_theta_rate_is_structurally_zero():
    """theta is cyclic (Eq. (22)): the AD graph has no dependence at all, not merely a small one."""
    system = PMPSystem(Sail(0.5, 20.0))
    assert system.costate_fn.sparsity_out(0).nnz() == 3  # entry 1 (lambda_theta') is a structural zero


@pytest.mark.parametrize("alpha_max_deg", [5.0, 20.0, 35.0, 60.0])
def test_control_law_maximises_over_the_cone(alpha_max_deg):
    """Eqs. (26)-(28) against brute force: lambda_v . u over 20001 directions and tau in {0, 1}."""
    alpha_max = np.radians(alpha_max_deg)
    grid = np.linspace(-alpha_max, alpha_max, 20001)
    lam = RNG.normal(0, 1, (2, 400))
    alpha, tau, switching = optimal_control(lam[0], lam[1], alpha_max)
    value = tau * (lam[0] * np.cos(alpha) + lam[1] * np.sin(alpha))
    brute = np.maximum(0.0, np.max(np.outer(lam[0], np.cos(grid)) + np.outer(lam[1], np.sin(grid)), axis=1))
    assert np.all(np.abs(alpha) <= alpha_max + 1e-15)
    # the closed form is never beaten by the grid, and the grid comes within its resolution
    assert np.all(value >= brute - 1e-12)
    np.testing.assert_allclose(value, brute, atol=1e-7 * np.max(np.abs(lam)))


def test_control_law_without_cone_is_lawden_primer():
    """alpha_max = pi: Eqs. (26)-(27) reduce to Lawden's primer-vector law (paper, after Eq. (27))."""
    lam = RNG.normal(0, 1, (2, 100))
    alpha, tau, switching = optimal_control(lam[0], lam[1], np.pi)
    np.testing.assert_allclose(alpha, np.arctan2(lam[1], lam[0]), atol=1e-12)
    np.testing.assert_allclose(switching, np.hypot(lam[0], lam[1]), rtol=1e-12)
    assert np.all(tau == 1.0)


@pytest.mark.parametrize("a0, alpha_max_deg, kinds", [(0.5, 20.0, {"switch"}), (1.0, 35.0, {"switch", "saturation", "sign"})])
def test_shooting_jacobian_matches_finite_differences(a0, alpha_max_deg, kinds):
    """The variational equations with saltation at the thrust switches (none at the saturation
    events, none at a change of cone edge while coasting) give the Jacobian: checked against central differences (step 1e-6
    relative) of the residual itself; the integration tolerance (1e-12) limits the agreement
    to about 1e-6."""
    direct = solve(Rendezvous.to_target("mars"), Sail(a0, alpha_max_deg))
    shooting = Shooting(direct.mission, direct.sail)
    p = costates_from_direct(direct).guess.unknowns()
    _, jac = shooting.residual(p, jacobian=True)
    fd = np.zeros_like(jac)
    for k in range(p.size):
        e = np.zeros_like(p)
        e[k] = 1e-6 * max(1.0, abs(p[k]))
        fd[:, k] = (shooting.residual(p + e) - shooting.residual(p - e)) / (2 * e[k])
    assert np.max(np.abs(jac - fd)) <= 1e-6 * np.max(np.abs(jac))
    # the Jacobian was carried across events of these kinds
    assert {kind for _, kind, _ in shooting.propagate(p[:4], p[4]).events} == kinds


def test_costate_estimate_against_the_extremal(mars_solution, mars_indirect):
    """The direct estimate (defect multipliers, normalised to H = 1) against two independent
    references: the direct solution's own thrust direction (the maximum principle puts the
    thrust along the primer projected onto the cone, Eq. (26); on Earth-Mars it is alpha_max on
    both thrust arcs, Fig. 9, checked to 0.05 deg as in test_rendezvous_paper) and the shooting's
    converged lambda(0). The estimates are first-order in the interval length h (docs/method.md,
    section 8): 2 h / tf = 2 % on the default 100 intervals."""
    est = costates_from_direct(mars_solution)
    mid = ~mars_solution.is_node
    u = mars_solution.u[:, mid]
    thrusting = np.hypot(*u) > 0.99
    alpha_law, tau_law, _ = optimal_control(est.lam[2], est.lam[3], mars_solution.sail.alpha_max)
    np.testing.assert_allclose(np.degrees(alpha_law[thrusting]), np.degrees(np.arctan2(u[1], u[0])[thrusting]), atol=0.05)
    assert np.all(tau_law[thrusting] == 1.0)
    extremal = mars_indirect  # solve_indirect from mars_solution (tests/conftest.py)
    lam0 = est.guess.lam0
    for k in (0, 2, 3):
        assert lam0[k] == pytest.approx(extremal.lam0[k], rel=2e-2, abs=2e-2 * np.max(np.abs(extremal.lam0)))
    assert est.guess.nu.shape == (3,)  # one multiplier per terminal constraint of Eq. (25)


def test_zero_primer_vector_fails_instead_of_hanging(mars_solution):
    """lambda_v = 0: no thrust direction exists; the shot must end, not integrate NaNs for ever."""
    guess = ShootingGuess(lam0=[1.0, 0.0, 0.0, 0.0], tf=10.0, nu=[0.0, 0.0, 0.0])
    result = solve_indirect(mars_solution.mission, mars_solution.sail, guess, options=IndirectOptions(max_iterations=3))
    assert result.status == "failed" and result.tf_days is None


def test_control_law_check_catches_a_missed_switch():
    """An arc declared 'thrust, saturated' whose switching function dips below zero inside it
    (as an event missed within one integration step would leave it) is reported."""
    alpha_max = np.radians(20.0)

    def costates(dip):
        # lambda_vtheta = 1, lambda_vr just below -tan(alpha_max) + ...: the primer stays outside
        # the cone (saturated), and S = cos(alpha_max) (lambda_vr + tan(alpha_max)) is
        # 0.5 (|t - 0.5| - 0.01) < 0 for |t - 0.5| < 0.01 when ``dip``, else positive throughout.
        def dense(ts):
            lam_vr = -np.tan(alpha_max) + 0.5 * (np.abs(ts - 0.5) - (0.01 if dip else -0.01))
            return np.vstack([np.zeros((6, ts.size)), lam_vr, np.ones_like(ts)])

        return dense

    mode = ArcMode(thrust=True, saturated=True, sign=1)
    prop = _Propagation(True, "", np.zeros(8), mode, None, (), ((0.0, 1.0, mode, costates(True)),))
    system = PMPSystem(Sail(0.5, 20.0))  # the check is the system's: E-sail, alpha_max = 20 deg
    report = _law_violation(prop, system)
    assert "violated" in report and "thrust arc" in report
    t_days = float(report.split("t = ")[1].split()[0])
    assert abs(t_days / TU_DAYS - 0.5) < 0.01  # at the dip, not elsewhere
    clean = _Propagation(True, "", np.zeros(8), mode, None, (), ((0.0, 1.0, mode, costates(False)),))
    assert _law_violation(clean, system) == ""


def test_nonfinite_right_hand_side_ends_the_shot(mars_solution):
    """The guard inside the integrator: a NaN derivative (DOP853 would shrink its step for ever)
    ends the propagation with a message instead."""
    shooting = Shooting(mars_solution.mission, mars_solution.sail)
    z, mode = ca.SX.sym("z", 8), ca.SX.sym("mode", 3)
    shooting.propagator._f_dense = ca.Function("nan_rhs", [z, mode], [z * np.nan])  # what the integration evaluates
    prop = shooting.propagate(np.array([1.0, 0.0, 1.0, 1.0]), 1.0)
    assert not prop.ok and "non-finite" in prop.message


def test_buffered_evaluation_equals_the_function_call(mars_solution):
    """The integrator's buffered right-hand side (no argument conversion) returns exactly what the
    CasADi Function call does, state-costate and STM alike, as a new array each time."""
    from esail_ocp.indirect.propagation import _Buffered

    shooting = Shooting(mars_solution.mission, mars_solution.sail)
    rng = np.random.default_rng(1)
    propagator = shooting.propagator
    for f, size in ((propagator._f_dense, 8), (propagator._f_stm, 8 + 64)):
        fast = _Buffered(f)
        for mode in ((1.0, 1.0, 0.0), (0.0, 0.0, 0.0), (1.0, -1.0, 1.0)):
            y = rng.normal(size=size)
            y[0] = 1.0 + abs(y[0])  # a radius
            expected = np.asarray(f(y, mode), dtype=float).ravel()
            first = fast(y, mode)
            assert np.array_equal(first, expected)
            assert fast(y, mode) is not first
    assert np.array_equal(_Buffered(propagator._f_dense)(y[:8], mode), np.asarray(propagator._f(y[:8], mode)).ravel())
    with pytest.raises(ValueError, match="dense"):  # lambda_theta' is structurally zero: it would be read shifted
        _Buffered(propagator._f)
