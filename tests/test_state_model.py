"""The state-model interface (esail_ocp.models.state_model): the planar polar model's pieces, and
a second state model, written here, that the direct solver, re-simulation and the indirect
solver take without a change.

The second model is planar Cartesian, x = (X, Y, V_X, V_Y), with the thrust direction still in
the local (radial, circumferential) frame, so the E-sail's cone law applies unchanged but the
primer vector is the velocity costates rotated into that frame: it depends on the state, which
the planar polar model's does not. Flying Mengali, Quarta & Janhunen 2008's Earth-Mars case in it
must give the paper's answer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, ShootingGuess, compare, solve, solve_indirect
from esail_ocp.constants import AU_M, VU_M_S, canonical_to_km_s
from esail_ocp.missions.base import MissionBase
from esail_ocp.models.base import StateModelBase
from esail_ocp.models.polar import PLANAR_POLAR, circular_state, polar_dynamics
from esail_ocp.models.state_model import state_model_of
from esail_ocp.options import RefineOptions, SolveOptions

# -- the planar polar model ------------------------------------------------------------------


def test_polar_model_is_every_planar_mission_s():
    assert state_model_of(Rendezvous.to_target("mars")) is PLANAR_POLAR
    assert state_model_of(object()) is PLANAR_POLAR  # a mission written before state models: planar polar


def test_polar_distances_are_euclidean():
    """Two points of the unit circle a quarter turn apart are sqrt(2) AU apart; circular
    velocities at opposite points differ by twice the circular speed, 2 x 29.78 km/s (the
    canonical speed unit, IAU AU and GM_sun). Exact geometry: tolerance at rounding level."""
    a, b = circular_state(1.0, 0.0)[:, None], circular_state(1.0, math.pi / 2)[:, None]
    assert PLANAR_POLAR.position_difference_km(a, b)[0] == pytest.approx(math.sqrt(2.0) * AU_M * 1e-3, rel=1e-14)
    c = circular_state(1.0, math.pi)[:, None]
    assert PLANAR_POLAR.velocity_difference_m_s(a, c)[0] == pytest.approx(2.0 * VU_M_S, rel=1e-14)


def test_polar_revolutions_and_radius():
    theta = np.linspace(0.0, 5.0 * math.pi, 7)
    x = np.vstack([np.ones(7), theta, np.zeros(7), np.ones(7)])
    assert PLANAR_POLAR.revolutions(x) == pytest.approx(2.5, rel=1e-15)  # 5 pi / 2 pi
    # on a CasADi matrix of samples the radius is the first row, not the first element
    X = ca.DM(x)
    assert np.asarray(PLANAR_POLAR.radius(X)).shape == (1, 7)
    np.testing.assert_array_equal(PLANAR_POLAR.radius(x), x[0])


def test_polar_primer_is_the_velocity_costates():
    """H = lambda . f: the control enters Eqs. (16)-(17) only, as a(r) (lambda_vr u_r + lambda_vtheta u_theta)
    (Mengali et al. 2008, Eq. (20)), so dH/du / a = (lambda_vr, lambda_vtheta)."""
    x = np.array([1.3, 0.4, 0.05, 0.8])
    lam = np.random.default_rng(11).normal(size=4)
    xs, us = ca.SX.sym("x", 4), ca.SX.sym("u", 2)
    a = 0.2
    dh_du = ca.Function("g", [xs, us], [ca.gradient(ca.dot(ca.DM(lam), polar_dynamics(xs, us, lambda r: a)), us)])
    np.testing.assert_allclose(np.asarray(dh_du(x, [0.3, 0.1])).ravel() / a, PLANAR_POLAR.primer(x, lam), rtol=1e-14)
    # costates one per column, numpy and CasADi alike: rows 2 and 3 of every column
    lams = np.random.default_rng(12).normal(size=(4, 5))
    np.testing.assert_array_equal(PLANAR_POLAR.primer(None, lams), lams[2:4])
    np.testing.assert_array_equal(np.asarray(PLANAR_POLAR.primer(None, ca.DM(lams))), lams[2:4])


# -- a second state model --------------------------------------------------------------------


@dataclass(frozen=True)
class CartesianState(StateModelBase):  # a user-written state model: the contract's defaults from the base
    """Planar heliocentric Cartesian coordinates, the thrust direction in the local frame."""

    n_states = 4
    n_controls = 2
    state_names = ("X", "Y", "V_X", "V_Y")
    costate_names = ("lambda_X", "lambda_Y", "lambda_VX", "lambda_VY")
    in_plane_steering = True
    orbit_conditions = 3

    def shape_key(self) -> str:
        return "tests planar cartesian"

    @staticmethod
    def _frame(x):
        """Radius and the radial and circumferential unit vectors."""
        if isinstance(x, (ca.SX, ca.MX, ca.DM)):
            r = ca.sqrt(x[0] ** 2 + x[1] ** 2)
        else:
            r = np.hypot(x[0], x[1])
        return r, (x[0] / r, x[1] / r), (-x[1] / r, x[0] / r)

    def dynamics(self, x, u, acceleration):
        r, (er_x, er_y), (et_x, et_y) = self._frame(x)
        a = acceleration(r)
        rows = [
            x[2],
            x[3],
            -x[0] / r**3 + a * (u[0] * er_x + u[1] * et_x),
            -x[1] / r**3 + a * (u[0] * er_y + u[1] * et_y),
        ]
        if any(isinstance(v, (ca.SX, ca.MX, ca.DM)) for v in rows):
            return ca.vertcat(*rows)
        return np.stack(np.broadcast_arrays(*rows))

    def primer(self, x, lam):
        _, (er_x, er_y), (et_x, et_y) = self._frame(x)
        rows = [lam[2] * er_x + lam[3] * er_y, lam[2] * et_x + lam[3] * et_y]
        if any(isinstance(v, (ca.SX, ca.MX, ca.DM)) for v in rows):
            return ca.vertcat(*rows)
        return np.stack(np.broadcast_arrays(*rows))

    def radius(self, x):
        if isinstance(x, (ca.SX, ca.MX, ca.DM)):
            return ca.sqrt(x[0, :] ** 2 + x[1, :] ** 2)
        return np.hypot(np.asarray(x)[0], np.asarray(x)[1])

    def polar_angle(self, x):
        return np.unwrap(np.arctan2(x[1], x[0]))

    def revolutions(self, x) -> float:
        angle = self.polar_angle(x)
        return float(abs(angle[-1] - angle[0]) / (2.0 * math.pi))

    def position_difference_km(self, a, b):
        return np.hypot(a[0] - b[0], a[1] - b[1]) * AU_M * 1e-3

    def velocity_difference_m_s(self, a, b):
        return np.hypot(a[2] - b[2], a[3] - b[3]) * VU_M_S

    def columns(self, x) -> dict:
        return {"x_au": x[0], "y_au": x[1], "vx_km_s": canonical_to_km_s(x[2]), "vy_km_s": canonical_to_km_s(x[3])}


CARTESIAN = CartesianState()


def _to_cartesian(x):
    r, theta, v_r, v_theta = x
    c, s = np.cos(theta), np.sin(theta)
    return np.vstack([r * c, r * s, v_r * c - v_theta * s, v_r * s + v_theta * c])


@dataclass(frozen=True)
class CartesianRendezvous(MissionBase):  # a user-written mission: the contract's defaults from the base
    """Mengali et al. 2008's circle-to-circle rendezvous (Eqs. (18)-(19) and (25)) posed in Cartesian states."""

    polar: Rendezvous
    state_model = CARTESIAN

    def check_sail(self, sail):
        self.polar.check_sail(sail)

    @property
    def radius_floor_au(self):
        return self.polar.radius_floor_au

    def initial_state(self):
        return _to_cartesian(self.polar.initial_state()[:, None])[:, 0]

    def target_vector(self):
        return self.polar.target_vector()

    def terminal_constraints(self, xf, target=None):
        """r = rf, v_r = 0 and v_theta = sqrt(1 / rf), the final polar angle free."""
        rf, v_circ = self.target_vector() if target is None else (target[0], target[1])
        return [
            xf[0] ** 2 + xf[1] ** 2 - rf**2,
            xf[0] * xf[2] + xf[1] * xf[3],  # r v_r
            xf[0] * xf[3] - xf[1] * xf[2] - rf * v_circ,  # angular momentum r v_theta
        ]

    def terminal_miss(self, xf):
        r = math.hypot(xf[0], xf[1])
        v_r = (xf[0] * xf[2] + xf[1] * xf[3]) / r
        v_t = (xf[0] * xf[3] - xf[1] * xf[2]) / r
        return self.polar.terminal_miss([r, 0.0, v_r, v_t])

    def initial_guess(self, sail, n: int = 201):
        g = self.polar.initial_guess(sail, n)
        return type(g)(tf=g.tf, s=g.s, x=_to_cartesian(g.x), u=g.u)  # u is in the local frame in both

    def to_dict(self):
        return {**self.polar.to_dict(), "state": CARTESIAN.shape_key()}


def test_cartesian_primer_matches_the_hamiltonian():
    """The second model's primer is dH/du / a, as the interface asks (checked by automatic differentiation)."""
    x = np.array([0.9, 0.6, -0.3, 0.7])
    lam = np.random.default_rng(13).normal(size=4)
    xs, us = ca.SX.sym("x", 4), ca.SX.sym("u", 2)
    a = 0.2
    dh_du = ca.Function("g", [xs, us], [ca.gradient(ca.dot(ca.DM(lam), CARTESIAN.dynamics(xs, us, lambda r: a)), us)])
    np.testing.assert_allclose(np.asarray(dh_du(x, [0.3, 0.1])).ravel() / a, CARTESIAN.primer(x, lam), rtol=1e-13)


@pytest.fixture(scope="module")
def cartesian_mars():
    mission = CartesianRendezvous(Rendezvous.to_target("mars"))
    sail = Sail(0.5, 20.0)
    # 200 intervals: in Cartesian coordinates the position components swing once per revolution
    # where r changes slowly, so the collocation's error is larger than in polar ones on the same
    # mesh; on the default 100 intervals the re-simulated arrival misses Mars' orbit by some 400 km,
    # beyond the paper's 100 km.
    direct = solve(mission, sail, SolveOptions(nodes=201))
    return mission, sail, direct, solve_indirect(direct)


def test_cartesian_earth_mars_direct_reproduces_the_paper(cartesian_mars):
    """Mengali et al. 2008: Earth-Mars at a0 = 0.5 mm/s^2, alpha_max = 20 deg in 587 days (whole
    days, boundary conditions to 100 km and 0.1 m/s: tolerance 1 day), one coast arc of about 85
    days (Fig. 9, tolerance 5 days). Re-simulation, with the Cartesian model's own dynamics, lands
    within the paper's boundary tolerances (docs/method.md, section 10)."""
    mission, _, direct, _ = cartesian_mars
    assert direct.success, direct.message
    assert direct.tf_days == pytest.approx(587.0, abs=1.0)
    ((start, end),) = direct.coast_arcs_days
    assert end - start == pytest.approx(85.0, abs=5.0)
    assert direct.verification.terminal_radius_error_km < 100.0
    assert direct.verification.terminal_velocity_error_m_s < 0.1
    df = direct.to_dataframe()
    assert {"x_au", "y_au", "vx_km_s", "vy_km_s"} <= set(df.columns) and "r_au" not in df.columns
    # the arrival is on Mars' orbit, 1.52368 AU (Mengali et al. 2008), to the paper's 100 km
    assert math.hypot(df["x_au"].iloc[-1], df["y_au"].iloc[-1]) == pytest.approx(1.52368, abs=100e3 / AU_M)
    # Fig. 11: the sail's inertial rate d(polar angle + alpha)/dt stays below 1 deg/day
    rate = df["sail_rate_deg_day"].dropna()
    assert len(rate) > 100 and rate.abs().max() < 1.0


def test_cartesian_and_polar_extremals_agree(cartesian_mars, mars_indirect):
    """The same problem's extremal in two coordinate systems: both shootings are solved to a
    residual below 1e-10 with DOP853 at 1e-12 (docs/method.md, sections 10-11), so their flight
    times agree far inside 1e-8, and so do their switch times (to 1e-4 days)."""
    _, _, _, indirect = cartesian_mars
    assert indirect.tf_days == pytest.approx(mars_indirect.tf_days, rel=1e-8)
    np.testing.assert_allclose(indirect.switch_times_days, mars_indirect.switch_times_days, atol=1e-4)


def test_cartesian_earth_mars_indirect_checks_the_direct_answer(cartesian_mars):
    """The indirect solution in the Cartesian model (costate equations by automatic
    differentiation of its own dynamics, the cone law on its state-dependent primer) meets
    docs/method.md, section 10: residual < 1e-9, max |H - 1| <= 1e-8, and the direct flight time
    within 1e-4 of it."""
    _, _, direct, indirect = cartesian_mars
    assert indirect.success, indirect.message
    assert indirect.residual < 1e-9
    assert indirect.max_hamiltonian_error <= 1e-8
    assert direct.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    assert len(indirect.switch_times_days) == 2  # thrust, coast, thrust (Fig. 9)
    assert set(CARTESIAN.costate_names) <= set(indirect.to_dataframe().columns)
    # The comparison in this model, with the criteria of tests/test_indirect.py: a switch within one
    # mesh interval, the costate estimates within a few h / tf, and no polar angle to report.
    cmp = compare(direct, indirect)
    assert cmp.same_structure
    assert cmp.max_switch_time_difference_days < direct.tf_days / (direct.nodes - 1)
    assert set(cmp.costate_difference) == set(CARTESIAN.costate_names)
    assert max(cmp.costate_difference.values()) < 3.0 / (direct.nodes - 1)
    assert "max |lambda_theta|" not in set(cmp.to_dataframe()["quantity"])
    assert math.isnan(indirect.max_abs_lambda_theta)


def test_refinement_and_guesses_check_the_state_model(mars_solution):
    """A guess in another state's shape, a solution posed in other coordinates, costates of the
    wrong size and a refinement the state model cannot steer are refused at the boundary, naming
    what is wrong."""
    polar = Rendezvous.to_target("mars")
    cartesian = CartesianRendezvous(polar)
    guess = cartesian.initial_guess(Sail(0.5, 20.0))
    bad = type(guess)(tf=guess.tf, s=guess.s, x=guess.x[:3], u=guess.u)
    with pytest.raises(ValueError, match="state model"):
        solve(polar, Sail(0.5, 20.0), guess=bad)
    with pytest.raises(ValueError, match="state model"):  # four states too, but polar ones
        solve(cartesian, Sail(0.5, 20.0), guess=mars_solution)
    with pytest.raises(ValueError, match="lam0"):
        solve_indirect(polar, Sail(0.5, 20.0), ShootingGuess([1.0, 0.0, 1.0], 10.0, [0.0, 0.0, 0.0]))

    @dataclass(frozen=True)
    class NoInPlaneSteering(CartesianState):
        in_plane_steering = False

    @dataclass(frozen=True)
    class Mission(CartesianRendezvous):
        state_model = NoInPlaneSteering()

    with pytest.raises(ValueError, match="in_plane_steering"):
        solve(Mission(polar), Sail(0.5, 20.0), SolveOptions(refine=RefineOptions()))
