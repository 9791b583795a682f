"""Closed-form radial-thrust analysis against Mengali, Quarta & Aliasi 2012 (the third paper).

kappa = 1 reproduces the paper; every reference value below is a number printed in it, with the
tolerance its printed digits allow. Where the paper's printed numbers disagree with its own
equations, the test says which and why. The kappa = 7/6 results are new and are checked against
independent numerical integration here and against the direct solver in test_radial_direct.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail_ocp.analytic import flight_times, radial, trajectory, well
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.constants import ACC_UNIT_M_S2

CIRCLE = ParkingOrbit()
EARTH = ParkingOrbit(1.0, 0.0167102)  # paper section 3.2
MERCURY = ParkingOrbit(0.3870989, 0.2056307)  # paper section 3.2


# -- section 3.1: escape from a circular orbit ------------------------------------------------------
def test_tangency_eq20_eq21():
    tan = well.tangency(CIRCLE, kappa=1.0)
    assert tan.beta_star == pytest.approx(0.203632, abs=1e-6)  # Eq. (20)
    assert tan.x_t == pytest.approx(1.256431, abs=1e-6)  # Eq. (20)
    assert tan.r_t_au == pytest.approx(3.512862, abs=1e-6)  # Eq. (21)
    assert tan.energy_t == pytest.approx(-0.244150, abs=1e-6)  # text after Eq. (20)


def test_tangency_point_is_an_unstable_equilibrium():
    """Text after Eq. (21): r'' = 0 at P_t. Eq. (23) gives d r''/dr = 0.0349 mu / r0^2 > 0 there.

    The value 0.0349 is the derivative with respect to r~ = log(r / r0), not r: Eq. (23)'s right
    side, 2 exp(-2 r~) - 3 exp(-3 r~) - beta exp(-r~), is r d r''/dr (its units, mu / r0^2, are an
    acceleration's). d r''/dr itself is 0.0349 / r_t = 0.00993 mu / r0^3. Both are positive:
    the non-Keplerian orbit is unstable."""
    tan = well.tangency(CIRCLE, kappa=1.0)
    assert well.radial_acceleration(tan.r_t_au, tan.beta_star, CIRCLE, 1.0) == pytest.approx(0.0, abs=1e-12)
    h = 1e-5
    d_dr = (
        well.radial_acceleration(tan.r_t_au + h, tan.beta_star, CIRCLE, 1.0)
        - well.radial_acceleration(tan.r_t_au - h, tan.beta_star, CIRCLE, 1.0)
    ) / (2 * h)
    assert tan.r_t_au * d_dr == pytest.approx(0.0349, abs=5e-5)
    x = tan.x_t  # Eq. (23) typed from the paper
    assert 2 * math.exp(-2 * x) - 3 * math.exp(-3 * x) - tan.beta_star * math.exp(-x) == pytest.approx(
        tan.r_t_au * d_dr, rel=1e-6
    )


def test_escape_distance_at_1p1_beta_star():
    """Fig. 3 caption and text: beta = 1.1 beta* = 0.223995, escape at r_e ~ 9.3 r0 (Eq. (24))."""
    beta = 1.1 * well.tangency(CIRCLE, 1.0).beta_star
    assert beta == pytest.approx(0.223995, abs=1e-6)
    assert well.escape_distance(beta, CIRCLE, 1.0) == pytest.approx(9.3, abs=0.05)
    assert radial.motion(beta, CIRCLE, 1.0)["case"] == "escape"


def test_jettison_distance_eq25_matches_its_formula():
    """Eq. (25) typed from the paper, against the generalised code at kappa = 1 (V_inf = 10 km/s)."""
    beta, v = 0.25, 10.0
    v_c = v * 1e3 / math.sqrt(ACC_UNIT_M_S2 * 1.495978707e11)  # canonical speed
    expected = math.exp((v_c**2 + 1.0) / (2.0 * beta))  # r0 = r_earth = 1, mu = 1
    assert well.escape_distance(beta, CIRCLE, 1.0, v_inf_km_s=v) == pytest.approx(expected, rel=1e-12)


def test_aphelion_below_beta_star():
    """Fig. 5 caption and text: beta = 0.9 beta* = 0.183269, aphelion r_a ~ 2.06 r0; Fig. 4(b):
    r'' < 0 at the aphelion for beta in (0, beta*)."""
    beta = 0.9 * well.tangency(CIRCLE, 1.0).beta_star
    assert beta == pytest.approx(0.183269, abs=1e-6)
    m = radial.motion(beta, CIRCLE, 1.0)
    assert m["case"] == "bounded"
    assert m["aphelion_au"] == pytest.approx(2.06, abs=0.005)
    for b in np.linspace(0.01, 0.2, 12):
        assert radial.motion(b, CIRCLE, 1.0)["aphelion_accel"] < 0.0


def test_escape_result_is_an_infimum():
    result = radial.escape(CIRCLE, kappa=1.0)
    assert result.reachable and not result.attained and result.case == "tangency"
    assert result.beta_min == pytest.approx(0.203632, abs=1e-6)  # Eq. (20)
    # Eq. (24) at beta*: r_e = exp(1 / (2 beta*))
    assert result.jettison_au == pytest.approx(math.exp(1.0 / (2.0 * 0.203632)), rel=1e-5)


# -- section 3.2: elliptic parking orbits -------------------------------------------------------------
def test_earth_and_mercury_beta_star_min():
    """Section 3.2: Earth's orbit beta*_min ~ 0.201 (1.19 mm/s^2); Mercury's ~ 0.449 (2.662 mm/s^2)."""
    earth, th_e = well.beta_star_min(EARTH.a_au, EARTH.e0, kappa=1.0)
    mercury, th_m = well.beta_star_min(MERCURY.a_au, MERCURY.e0, kappa=1.0)
    assert th_e == 0.0 and th_m == 0.0  # the minimum is at switch-on at perihelion (Fig. 7(a))
    assert earth == pytest.approx(0.201, abs=5e-4)
    assert radial.escape(EARTH, 1.0).a0_min_mm_s2 == pytest.approx(1.19, abs=5e-3)
    assert mercury == pytest.approx(0.449, abs=5e-4)
    # 2.6626 with the IAU mu_sun / AU^2 = 5.9301 mm/s^2; the paper's 2.662 is within its rounding
    assert radial.escape(MERCURY, 1.0).a0_min_mm_s2 == pytest.approx(2.662, abs=1e-3)


def test_beta_star_grows_with_theta0():
    """Fig. 7(a) text: for a given (p0, e0), beta* increases with theta0 in [0, 180] deg."""
    for e0 in (0.1, 0.3, 0.5):
        a = 1.0 / (1.0 - e0**2)  # p0 = 1
        betas = [well.tangency(ParkingOrbit(a, e0, th), 1.0).beta_star for th in range(0, 181, 15)]
        assert np.all(np.diff(betas) > 0)
    circular = [well.tangency(ParkingOrbit(1.0, 0.0, th), 1.0).beta_star for th in (0, 90, 180)]
    assert np.ptp(circular) == 0.0  # independent of theta0 on a circle


def test_eq26_fit_disagrees_with_the_papers_own_mercury_value():
    """Eq. (26), beta*_min p0 ~ 0.2036 (1 - e0), is said to be within 0.6 %. At Mercury's e0 it gives
    0.436, while the paper's own exact value (section 3.2) is 0.449; the exact tangency reproduces
    0.449. So the fit, not the analysis, is off: by 2.8 % at e0 = 0.2056."""
    eq26 = 0.2036 * (1.0 - MERCURY.e0) / MERCURY.p0_au
    exact = radial.escape(MERCURY, 1.0).beta_min
    assert exact == pytest.approx(0.449, abs=5e-4)
    assert abs(eq26 - 0.449) / 0.449 > 0.02
    # and near e0 = 0 the fit is as good as claimed
    small = ParkingOrbit(1.0 / (1 - 0.01**2), 0.01)
    assert abs(0.2036 * 0.99 - radial.escape(small, 1.0).beta_min * small.p0_au) / (0.2036 * 0.99) < 0.006


def test_theta0_symmetry():
    """Section 3.2 confines theta0 to [0, 180] 'for symmetry reasons': theta0 and 360 - theta0 agree."""
    for th in (30.0, 100.0):
        a = well.tangency(ParkingOrbit(1.2, 0.3, th), 1.0).beta_star
        b = well.tangency(ParkingOrbit(1.2, 0.3, 360.0 - th), 1.0).beta_star
        assert a == pytest.approx(b, rel=1e-12)


# -- section 4: a given distance --------------------------------------------------------------------
def test_distance_case_a_mars():
    """Section 4.1: R = 1.524 AU, R~ ~ 0.421338, beta_min ~ 0.140291 (a0 ~ 0.832 mm/s^2)."""
    assert math.log(1.524) == pytest.approx(0.421338, abs=1e-6)
    r = radial.distance(1.524, kappa=1.0)
    assert r.case == "a" and r.attained
    # Eq. (28) gives 0.1402916: the paper's 0.140291 is truncated, not rounded
    assert r.beta_min == pytest.approx(0.140291, rel=1e-5)
    assert r.a0_min_mm_s2 == pytest.approx(0.832, abs=5e-4)
    assert r.jettison_au == pytest.approx(1.524, rel=1e-12)


def test_distance_case_b_jupiter():
    """Section 4.2: R = 5.2 AU, R~ ~ 1.648658, beta_min = beta* (Eq. (29)), an infimum.

    The paper prints a0 ~ 1.2087 mm/s^2. That disagrees with its own Eq. (29): 0.203632 times
    mu_sun / AU^2 = 5.9301 mm/s^2 (the factor its other examples use: 0.832 / 0.140291 = 5.9305,
    0.901 / 0.1519 = 5.93) is 1.2076 mm/s^2; 1.2087 would need 5.936. We follow the equation."""
    assert math.log(5.2) == pytest.approx(1.648658, abs=1e-6)
    r = radial.distance(5.2, kappa=1.0)
    assert r.case == "b" and not r.attained
    assert r.beta_min == pytest.approx(0.203632, abs=1e-6)
    assert r.a0_min_mm_s2 == pytest.approx(0.203632 * 5.9301, rel=1e-4)
    assert abs(r.a0_min_mm_s2 - 1.2087) > 1e-3  # the printed value is not reproduced, see above


def test_distance_case_c_venus():
    """Section 4.3: R = 0.723 AU, R~ ~ -0.324346, r~_a ~ 0.483090, beta_min ~ 0.1519 (0.901 mm/s^2)."""
    assert math.log(0.723) == pytest.approx(-0.324346, abs=1e-6)
    r = radial.distance(0.723, kappa=1.0)
    assert r.case == "c (r_a <= r_t)" and r.attained
    assert math.log(r.jettison_au) == pytest.approx(0.483090, abs=1e-6)  # Eq. (31); r_j = r_a, Eq. (30)
    assert r.beta_min == pytest.approx(0.1519, abs=5e-5)  # Eq. (32)
    assert r.a0_min_mm_s2 == pytest.approx(0.901, abs=5e-4)


def test_distance_case_c_beyond_tangency():
    """Section 4.3: R = 0.55 AU (R~ ~ -0.597837): beta*, jettison at r_j ~ 5.174 AU (Eq. (33))."""
    assert math.log(0.55) == pytest.approx(-0.597837, abs=1e-6)
    r = radial.distance(0.55, kappa=1.0)
    assert r.case == "c (r_a > r_t)" and not r.attained
    assert r.beta_min == pytest.approx(0.203632, abs=1e-6)
    assert r.jettison_au == pytest.approx(5.174, abs=5e-4)


@pytest.mark.parametrize("kappa", [1.0, 7.0 / 6.0])
def test_distance_below_half_r0_is_unreachable(kappa):
    """Eq. (30): no distance below r0 / 2 can be reached with outward radial thrust."""
    r = radial.distance(0.5, kappa=kappa)
    assert not r.reachable and r.beta_min is None and r.a0_min_mm_s2 is None and r.jettison_au is None
    assert "unreachable" in r.reason and "r0/2" in r.reason
    assert radial.distance(0.5001, kappa=kappa).reachable


# -- section 5: Table 1 -------------------------------------------------------------------------------
# T_k / T_0, r_p / r0, r_a / r0, beta_min r0 / r_earth, r_j / r0, case (Mengali et al. 2012, Table 1)
TABLE_1 = [
    ("2", 0.6218, 2.5530, 0.1974, 2.5530, "a"),
    ("3", 0.5812, 3.5790, 0.2036, 3.5786, "b"),
    ("4", 0.5629, 4.4768, 0.2036, 4.3972, "b"),
    ("5", 0.5521, 5.2959, 0.2036, 5.0313, "b"),
    ("6", 0.5450, 6.0589, 0.2036, 5.5388, "b"),
    ("7", 0.5398, 6.7788, 0.2036, 5.9560, "b"),
    ("8", 0.5359, 7.4641, 0.2036, 6.3063, "b"),
    ("9", 0.5328, 8.1207, 0.2036, 6.6056, "b"),
    ("10", 0.5303, 8.7529, 0.2036, 6.8648, "b"),
    ("3:2", 0.6726, 1.9481, 0.1776, 1.9481, "a"),
    ("5:2", 0.5966, 3.0874, 0.2027, 3.0874, "a"),
    ("7:2", 0.5706, 4.0398, 0.2036, 4.0159, "b"),
    ("9:2", 0.5569, 4.8945, 0.2036, 4.7330, "b"),
    ("4:3", 0.7053, 1.7175, 0.1613, 1.7175, "a"),
    ("5:3", 0.6505, 2.1609, 0.1873, 2.1609, "a"),
    ("7:3", 0.6035, 2.9149, 0.2017, 2.9149, "a"),
    ("10:3", 0.5738, 3.8891, 0.2036, 3.8769, "b"),
]


@pytest.mark.parametrize("row", TABLE_1, ids=[r[0] for r in TABLE_1])
def test_table_1(row):
    ratio, r_p, r_a, beta, r_j, case = row
    r = radial.resonance(ratio, kappa=1.0)
    tol = 5.1e-5  # four printed decimals
    assert r.case == case
    assert r.target_apsides_au[0] == pytest.approx(r_p, abs=tol)  # Eq. (35)
    assert r.target_apsides_au[1] == pytest.approx(r_a, abs=tol)  # Eq. (36)
    assert r.beta_min == pytest.approx(beta, abs=tol)  # Eqs. (39), (20)
    assert r.jettison_au == pytest.approx(r_j, abs=tol)  # r_a or Eq. (40)
    assert r.attained == (case == "a")


@pytest.mark.parametrize("ratio", [1, 0.5, "1:1", "2:3"])
def test_period_ratio_at_most_one_is_unreachable(ratio):
    r = radial.resonance(ratio, kappa=1.0)
    assert not r.reachable and r.beta_min is None and "unreachable" in r.reason


def test_ratio_parsing():
    assert radial.parse_ratio("3:2") == radial.parse_ratio("1.5") == radial.parse_ratio(1.5) == 1.5
    for bad in ("3:", "a:b", "3:0", "-1", "x", "1:2:3", float("nan"), float("inf"), 0):
        with pytest.raises(ValueError, match="ratio"):
            radial.parse_ratio(bad)


# -- any kappa: the generalised energy line against numerical integration -----------------------
@pytest.mark.parametrize("kappa", [1.0, 7.0 / 6.0, 0.8])
@pytest.mark.parametrize("orbit", [CIRCLE, ParkingOrbit(1.3, 0.2, 40.0)], ids=["circle", "ellipse"])
def test_energy_line_matches_integrated_energy(kappa, orbit):
    """Eq. (9) generalised: the energy along an integrated thrust-on trajectory equals the
    closed-form energy line at the same distance (the package's dynamics, DOP853 at 1e-11)."""
    beta = 0.3
    traj = trajectory.propagate(beta, orbit, kappa, t_days=400.0, samples=50)
    r, vr, vt = traj.x[0], traj.x[2], traj.x[3]
    energy = (0.5 * (vr**2 + vt**2) - 1.0 / r) * orbit.r0_au  # E~ = E / (mu / r0)
    line = well.energy_line(np.log(r / orbit.r0_au), beta, orbit, kappa)
    assert np.max(np.abs(energy - line)) < 1e-9
    # and the angular momentum is kept (Eq. (2))
    assert np.ptp(r * vt) < 1e-10


@pytest.mark.parametrize("kappa", [1.0, 7.0 / 6.0])
def test_quadrature_time_matches_integration(kappa):
    """powered_time_days (quadrature of dr / v_r) against the integrated trajectory's arrival time."""
    beta, R = 0.25, 2.5
    t_quad = flight_times.powered_time_days(beta, R, CIRCLE, kappa)
    traj = trajectory.propagate(beta, CIRCLE, kappa, t_days=1.2 * t_quad, jettison_au=R, samples=4000)
    t_event = traj.t_days[np.argmax(traj.phase == 1)]
    assert t_event == pytest.approx(t_quad, rel=1e-8)


def test_kappa_7_6_tangency_is_a_tangency():
    """New result (no paper value): at beta*, F = E~ - E~_w and dF/dx vanish at x_t, F > 0 elsewhere."""
    k = 7.0 / 6.0
    tan = well.tangency(CIRCLE, k)
    F = lambda x: well.energy_line(x, tan.beta_star, CIRCLE, k) - well.well_energy(x, CIRCLE)  # noqa: E731
    assert F(tan.x_t) == pytest.approx(0.0, abs=1e-14)
    assert (F(tan.x_t + 1e-5) - F(tan.x_t - 1e-5)) / 2e-5 == pytest.approx(0.0, abs=1e-9)
    xs = np.linspace(1e-3, 10, 2000)
    assert np.all(F(xs[np.abs(xs - tan.x_t) > 1e-3]) > 0)


def test_kappa_2_has_no_tangency_and_case_a_everywhere():
    """kappa = 2 from a circle, derived by hand from Eqs. (14)-(15) with g(x) = 1 - exp(-x):
    (E~_w - E~0) / g = (1 - exp(-x)) / 2 rises for ever, so beta* = 1/2 is reached only as
    r -> infinity, and every distance is case a with beta_min = (1 - r0 / R) / 2."""
    tan = well.tangency(CIRCLE, 2.0)
    assert tan.x_t is None and tan.beta_star == pytest.approx(0.5, rel=1e-12)
    for R in (1.524, 5.2, 30.0):
        r = radial.distance(R, kappa=2.0)
        assert r.case == "a" and r.attained
        assert r.beta_min == pytest.approx((1.0 - 1.0 / R) / 2.0, rel=1e-10)


def test_tangency_at_the_switch_on_point():
    """Switch-on at the aphelion (theta0 = 180 deg) of an e0 = 0.9 orbit, kappa = 1: F(0) = 0 and
    F'(0) = b - e0 (Eqs. (14)-(15)), so the thrust must at once hold the spacecraft up:
    beta* = e0 / r0 = 0.9 / 1.9, tangency at P0 itself. Checked by integration: 1.001 beta*
    escapes, 0.999 beta* falls inwards and never gets beyond r0."""
    orbit = ParkingOrbit(1.0, 0.9, 180.0)
    tan = well.tangency(orbit, 1.0)
    assert tan.beta_star == pytest.approx(0.9 / 1.9, rel=1e-12) and tan.x_t == 0.0
    up = trajectory.propagate(1.001 * tan.beta_star, orbit, 1.0, t_days=6000.0)
    energy = 0.5 * (up.x[2] ** 2 + up.x[3] ** 2) - 1.0 / up.x[0]
    assert energy[-1] > 0.0
    down = trajectory.propagate(0.999 * tan.beta_star, orbit, 1.0, t_days=6000.0)
    assert down.x[0].max() <= orbit.r0_au * (1 + 1e-9)


@pytest.mark.parametrize("R", [1 - 1e-7, 1 + 1e-8, 1 - 1e-8, 1 + 2e-9])
def test_targets_next_to_the_parking_orbit_keep_their_digits(R):
    """Eq. (28) (and Eq. (32) inside r0), written with expm1 so it is exact for small R~:
    beta_min = (1 - exp(-R~))^2 / (2 R~_a) -> |R~| / 2."""
    X = math.log(R)
    x_a = X if X > 0 else math.log(R / (2 * R - 1))  # Eq. (31)
    expected = math.expm1(-X) ** 2 / (2 * x_a)
    assert radial.distance(R, kappa=1.0).beta_min == pytest.approx(expected, rel=1e-7)
    assert radial.resonance(1.0 + 1e-7, kappa=1.0).beta_min > 0


# -- bad input ----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: ParkingOrbit(e0=1.0), "e0"),
        (lambda: ParkingOrbit(e0=-0.1), "e0"),
        (lambda: ParkingOrbit(a_au=0.0), "a_au"),
        (lambda: ParkingOrbit(a_au=float("nan")), "a_au"),
        (lambda: ParkingOrbit(theta0_deg=float("inf")), "theta0_deg"),
        (lambda: radial.distance(-1.0), "distance_au"),
        (lambda: radial.distance(0.0), "distance_au"),
        (lambda: radial.distance(float("nan")), "distance_au"),
        (lambda: radial.distance(1.0), "distance_au"),
        (lambda: radial.distance(2.0, ParkingOrbit(1.0, 0.1)), "e0"),
        (lambda: radial.resonance(2, ParkingOrbit(1.0, 0.1)), "e0"),
        (lambda: radial.escape(kappa=0.0), "kappa"),
        (lambda: radial.escape(kappa=float("nan")), "kappa"),
        (lambda: radial.escape(v_inf_km_s=-1.0), "v_inf_km_s"),
        (lambda: well.aphelion(float("nan"), CIRCLE), "beta"),
        (lambda: radial.distance(1e17), "distance_au"),
        (lambda: radial.distance(1.0 + 1e-12), "distance_au"),
        (lambda: radial.resonance(1e25), "ratio"),
        (lambda: radial.escape(v_inf_km_s=1e200), "v_inf_km_s"),
        (lambda: ParkingOrbit(a_au=1e-300), "a_au"),
        (lambda: radial.escape(kappa=3.5), "kappa"),
    ],
)
def test_bad_input_raises(call, name):
    with pytest.raises(ValueError, match=name):
        call()
