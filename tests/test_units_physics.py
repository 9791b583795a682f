"""Unit tests: constants, thrust law, control set, dynamics."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from esail_ocp import constants as c
from esail_ocp.models.esail import (
    KAPPA_DEFAULT,
    Sail,
    angles_from_control,
    control_from_angles,
    control_set_constraints,
    power_law_acceleration,
)
from esail_ocp.models.polar import circular_state, polar_dynamics

RNG = np.random.default_rng(20080101)


def test_canonical_time_unit():
    # docs/method.md, section 0: TU = sqrt(AU^3 / mu_sun) ~= 58.13 days (IAU AU and GM_sun).
    assert c.TU_DAYS == pytest.approx(58.13, abs=0.005)


def test_canonical_acceleration_unit():
    # Mengali et al. 2008, text after Eq. (10): mu_sun / r_earth^2 ~= 5.93 mm/s^2; docs/method.md, section 0: 5.930.
    assert c.canonical_to_mm_s2(1.0) == pytest.approx(5.930, abs=0.0005)


def test_canonical_velocity_unit():
    # Earth's mean circular orbital speed, 29.78 km/s (any astrodynamics text, e.g. Vallado App. D).
    assert c.canonical_to_km_s(1.0) == pytest.approx(29.78, abs=0.005)


def test_conversions_round_trip():
    assert c.days_to_tu(c.tu_to_days(3.7)) == pytest.approx(3.7, rel=1e-15)
    assert c.mm_s2_to_canonical(c.canonical_to_mm_s2(0.2)) == pytest.approx(0.2, rel=1e-15)
    # 1 rad/TU in deg/day: 180/pi / 58.13 ~= 0.9856 deg/day, Earth's mean motion.
    assert c.rate_canonical_to_deg_day(1.0) == pytest.approx(0.9856, abs=1e-4)


def test_power_law_seven_sixths():
    # Mengali et al. 2008, Eq. (4): the force falls as (r_earth / r)^(7/6).
    assert KAPPA_DEFAULT == pytest.approx(7.0 / 6.0, rel=1e-15)
    assert power_law_acceleration(1.0, 0.3) == pytest.approx(0.3, rel=1e-15)
    assert power_law_acceleration(2.0, 1.0) == pytest.approx(2.0 ** (-7.0 / 6.0), rel=1e-15)
    # Mengali, Quarta & Aliasi 2012 use 1/r.
    assert power_law_acceleration(4.0, 1.0, kappa=1.0) == pytest.approx(0.25, rel=1e-15)


def test_sail_mission_units():
    sail = Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    # 0.5 / 5.930 mm/s^2 (canonical acceleration unit, see above)
    assert sail.a0 == pytest.approx(0.5 / 5.930, rel=1e-4)
    assert sail.alpha_max == pytest.approx(math.radians(20.0), rel=1e-15)
    # At Mars' distance 1.52368 AU the thrust is (1/1.52368)^(7/6) = 0.6119 of a0 (Eq. 9).
    assert sail.acceleration_mm_s2(1.52368) == pytest.approx(0.5 * 0.6119, abs=1e-4)


def test_control_set_cone_and_throttle():
    tan20 = math.tan(math.radians(20.0))
    inside = [(1.0, 0.0), (0.0, 0.0), (math.cos(0.3), math.sin(0.3)), (0.5, -0.1)]
    for ur, ut in inside:
        assert max(control_set_constraints(ur, ut, tan20)) <= 1e-12
    outside = [(1.01, 0.0), (math.cos(0.4), math.sin(0.4)), (-0.1, 0.0), (0.5, 0.2)]
    for ur, ut in outside:
        assert max(control_set_constraints(ur, ut, tan20)) > 0


def test_control_set_radial_only():
    # alpha_max = 0: purely radial thrust, away from the Sun only (Mengali et al. 2012's model).
    for ur, ut in [(0.0, 0.0), (0.4, 0.0), (1.0, 0.0)]:
        assert max(control_set_constraints(ur, ut, 0.0)) <= 0
    for ur, ut in [(-1.0, 0.0), (-0.2, 0.0), (0.5, 1e-3), (0.5, -1e-3)]:
        assert max(control_set_constraints(ur, ut, 0.0)) > 0


def test_angles_round_trip():
    alpha = RNG.uniform(-1.0, 1.0, 50)
    tau = RNG.uniform(0.1, 1.0, 50)
    a, t = angles_from_control(*control_from_angles(alpha, tau))
    np.testing.assert_allclose(a, alpha, rtol=0, atol=1e-14)
    np.testing.assert_allclose(t, tau, rtol=1e-14)


def _paper_rhs(x, alpha, tau, a0, kappa):
    """Mengali et al. 2008, Eqs. (14)-(17) typed from the paper, canonical units, mu = 1."""
    r, theta, vr, vt = x
    a = a0 * tau * (1.0 / r) ** kappa
    return np.array([vr, vt / r, vt**2 / r - 1.0 / r**2 + a * math.cos(alpha), -vr * vt / r + a * math.sin(alpha)])


@pytest.mark.parametrize("kappa", [7.0 / 6.0, 1.0, 2.0])
def test_dynamics_match_paper_equations(kappa):
    sail = Sail(a0_mm_s2=1.3, alpha_max_deg=35.0, kappa=kappa)
    for _ in range(20):
        x = np.array([RNG.uniform(0.3, 5), RNG.uniform(-7, 7), RNG.uniform(-0.5, 0.5), RNG.uniform(0.2, 1.5)])
        alpha, tau = RNG.uniform(-0.6, 0.6), RNG.uniform(0, 1)
        u = np.array(control_from_angles(alpha, tau))
        np.testing.assert_allclose(polar_dynamics(x, u, sail.acceleration), _paper_rhs(x, alpha, tau, sail.a0, kappa), rtol=1e-13)


def test_dynamics_numpy_and_casadi_agree():
    sail = Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    xs, us = ca.SX.sym("x", 4), ca.SX.sym("u", 2)
    f = ca.Function("f", [xs, us], [polar_dynamics(xs, us, sail.acceleration)])
    X = np.vstack([RNG.uniform(0.5, 2, 30), RNG.uniform(0, 6, 30), RNG.normal(0, 0.1, 30), RNG.uniform(0.7, 1.2, 30)])
    U = np.vstack([RNG.uniform(0, 1, 30), RNG.uniform(-0.3, 0.3, 30)])
    vectorised = polar_dynamics(X, U, sail.acceleration)  # numpy, one sample per column
    assert vectorised.shape == (4, 30)
    np.testing.assert_allclose(np.asarray(f.map(30)(X, U)), vectorised, rtol=1e-13)


def test_circular_orbit_is_an_equilibrium_without_thrust():
    # Kepler: on a circular orbit v_theta^2 / r = mu / r^2, so v_r' = v_theta' = 0 when coasting.
    x = circular_state(1.52368)
    rhs = polar_dynamics(x, [0.0, 0.0], Sail(0.5, 20).acceleration)
    np.testing.assert_allclose(rhs[[0, 2, 3]], 0.0, atol=1e-15)
    assert rhs[1] == pytest.approx(1.52368**-1.5, rel=1e-14)  # mean motion sqrt(mu / r^3)
