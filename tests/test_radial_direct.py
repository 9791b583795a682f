"""Direct (two-phase collocation) radial minimum-acceleration answers against the closed form.

The closed form (esail_ocp.analytic.radial) is itself checked against the paper in test_radial.py; here
the direct formulations, which never call it, must agree with it: beta_min to <= 1e-5 relative
where the minimum is attained, and, where it is an infimum, direct values that lie above it and
fall towards it as the flight-time bound grows.
"""

from __future__ import annotations

import pytest

from esail_ocp.analytic import flight_times, radial, well
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.direct import radial as radial_direct

KAPPAS = [1.0, 7.0 / 6.0]  # the third paper's law, and the package default (new results)
REL = 1e-5  # the acceptance threshold of docs/method.md, section 10


@pytest.mark.parametrize("kappa", KAPPAS, ids=["k1", "k7_6"])
@pytest.mark.parametrize("R", [1.524, 3.0, 0.723, 0.8], ids=lambda R: f"R{R}")
def test_distance_attained(kappa, R):
    analytic = radial.distance(R, kappa=kappa)
    # every R here lies inside r_t (3.51 r0 at kappa = 1, 4.31 r0 at 7/6; inward, r_a = R / (2R - 1)
    # inside it too): paper cases a and c (r_a <= r_t), where the minimum is attained
    assert analytic.attained, analytic.case
    direct = radial_direct.solve_distance(R, kappa=kappa)
    assert direct.success, direct.message
    assert not direct.bound_active
    assert direct.beta_min == pytest.approx(analytic.beta_min, rel=REL)
    assert direct.jettison_au == pytest.approx(analytic.jettison_au, rel=REL)
    assert direct.powered_days == pytest.approx(analytic.powered_days, rel=1e-3)  # the time is second order
    assert direct.coast_days == pytest.approx(analytic.coast_days, abs=0.5)
    # re-integrating the solved beta over the solved phases retraces the collocated flight
    # (to 1e-5 of the distance flown; near r_t, R = 3 AU, the motion is sensitive: ~800 km)
    assert direct.max_position_error_km < 1e-5 * max(R, 1.0) * 1.495978707e8
    assert direct.max_velocity_error_m_s < 0.1
    # the table's energy [km^2/s^2] starts at a circular 1 AU orbit's -mu_sun / (2 AU) (IAU 2015
    # GM_sun 1.32712440018e11 km^3/s^2, IAU 2012 AU 1.495978707e8 km; 1e-9 relative: the initial
    # state is a linear equality IPOPT meets to round-off, and the unit conversion) and stays
    # constant over the Keplerian coast (1e-6 relative: Hermite-Simpson does not conserve energy
    # exactly, only to its truncation error; the largest drift on these eight cases is 3e-7, inward
    # to 0.723 AU, where the coast is fastest)
    table = direct.to_dataframe()
    assert table["energy_km2_s2"].iloc[0] == pytest.approx(-1.32712440018e11 / (2 * 1.495978707e8), rel=1e-9)
    coast = table.loc[table["phase"] == "coast", "energy_km2_s2"]
    assert coast.max() - coast.min() < 1e-6 * abs(coast.mean())


@pytest.mark.parametrize("kappa", KAPPAS, ids=["k1", "k7_6"])
@pytest.mark.parametrize("ratio", ["4:3", "3:2", "2", "5:2"])
def test_resonance_attained(kappa, ratio):
    analytic = radial.resonance(ratio, kappa=kappa)
    assert analytic.attained
    direct = radial_direct.solve_resonance(ratio, kappa=kappa)
    assert direct.success, direct.message
    assert direct.beta_min == pytest.approx(analytic.beta_min, rel=REL)
    assert direct.jettison_au == pytest.approx(analytic.jettison_au, rel=REL)


@pytest.mark.parametrize("kappa", KAPPAS, ids=["k1", "k7_6"])
def test_escape_approaches_beta_star_from_above(kappa):
    """docs/method.md, section 9: beta* is an infimum. With the thrust-on time bounded by T the direct
    answer equals the closed-form beta(T) (quadrature, flight_times.escape_beta_for_time) and falls
    towards beta* from above as T grows."""
    beta_star = well.tangency(ParkingOrbit(), kappa).beta_star
    previous = float("inf")
    for T in (730.0, 1461.0, 2922.0):
        direct = radial_direct.solve_escape(kappa=kappa, max_powered_days=T, nodes=201)
        assert direct.success and direct.bound_active
        assert direct.beta_min == pytest.approx(flight_times.escape_beta_for_time(T, ParkingOrbit(), kappa), rel=REL)
        assert beta_star < direct.beta_min < previous
        previous = direct.beta_min
    assert (previous - beta_star) / beta_star < 0.06


@pytest.mark.parametrize("kappa", KAPPAS, ids=["k1", "k7_6"])
def test_elliptic_escape_approaches_beta_star(kappa):
    orbit = ParkingOrbit(0.3870989, 0.2056307)  # Mercury, Mengali et al. 2012 section 3.2
    beta_star = radial.escape(orbit, kappa).beta_min
    previous = float("inf")
    for T, nodes in ((300.0, 201), (600.0, 301)):  # Mercury's orbit winds fast: a finer mesh
        direct = radial_direct.solve_escape(orbit, kappa, max_powered_days=T, nodes=nodes)
        assert direct.success, direct.message
        assert direct.beta_min == pytest.approx(flight_times.escape_beta_for_time(T, orbit, kappa), rel=REL)
        assert beta_star < direct.beta_min < previous
        previous = direct.beta_min


@pytest.mark.parametrize(
    "solve, arg", [(radial_direct.solve_distance, 5.2), (radial_direct.solve_resonance, "5")], ids=["distance_5.2", "resonance_5"]
)
def test_infimum_cases_approach_beta_star(solve, arg):
    """Targets beyond r_t (paper cases 4.2 and 5.2): beta* is not attained; the direct answer
    with a growing bound on the thrust-on time lies above beta* and approaches it."""
    beta_star = well.tangency(ParkingOrbit(), 1.0).beta_star
    betas = []
    for T in (1000.0, 2000.0, 3000.0):
        direct = solve(arg, kappa=1.0, max_powered_days=T, nodes=201)
        assert direct.success, direct.message
        assert direct.bound_active
        betas.append(direct.beta_min)
    assert betas[0] > betas[1] > betas[2] > beta_star
    assert (betas[2] - beta_star) / beta_star < 2e-3


def test_direct_rejects_bad_input():
    with pytest.raises(ValueError, match="distance_au"):
        radial_direct.solve_distance(0.4)
    with pytest.raises(ValueError, match="ratio"):
        radial_direct.solve_resonance(1.0)
    with pytest.raises(ValueError, match="max_powered_days"):
        radial_direct.solve_escape(max_powered_days=-1.0)
    with pytest.raises(ValueError, match="nodes"):
        radial_direct.solve_escape(nodes=3)


def test_direct_failure_is_reported():
    direct = radial_direct.solve_distance(1.524, kappa=1.0, ipopt_options={"max_iter": 2})
    assert not direct.success and direct.beta_min is None
    assert direct.message == "Maximum_Iterations_Exceeded"
    assert direct.to_dict()["beta_min"] is None


def test_a_wrong_converged_answer_is_not_reported_as_optimal():
    """R = 0.52 AU (paper case c with r_a = 13 r0 > r_t): on the default mesh the coast's perihelion
    passage is not resolved, and IPOPT converges to beta = 1.58, eight times the infimum beta*.
    Re-integrating each mesh interval exposes it; the solve must either fail with that reason or
    give an answer just above beta*."""
    beta_star = well.tangency(ParkingOrbit(), 1.0).beta_star
    direct = radial_direct.solve_distance(0.52, kappa=1.0)
    if direct.success:
        assert beta_star < direct.beta_min < 1.01 * beta_star
    else:
        assert direct.beta_min is None and direct.hint
