"""Steered minimum-time missions from a parking orbit: direct against indirect, and quadrature.

No paper gives these (kappa = 7/6, alpha_max > 0), so the check is the independent one the
package is built on: the collocation answer against Pontryagin shooting, to <= 1e-4 relative
(the acceptance threshold of docs/method.md, section 10). With alpha_max = 0 and the thrust on throughout, the minimum time to
reach a distance, or an energy, is the quadrature of the radial motion (Mengali et al. 2012,
Eqs. (1) and (7)).
"""

from __future__ import annotations

import math

import pytest

from esail_ocp import Sail, compare, solve, solve_indirect
from esail_ocp.analytic import flight_times, radial, well
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.missions import DistanceMission, EscapeMission, ResonanceMission
from esail_ocp.options import SolveOptions

MISSIONS = {
    "escape": EscapeMission(),
    "escape_vinf5": EscapeMission(v_inf_km_s=5.0),
    "distance_1.524": DistanceMission(1.524),
    "distance_5.2": DistanceMission(5.2),
    "distance_0.723": DistanceMission(0.723),
    "resonance_3:2": ResonanceMission("3:2"),
    "resonance_3": ResonanceMission(3),
}


#: Missions whose indirect solve takes about a quarter of a minute: run with -m slow; the distance
#: mission is checked by default at 5.2 and 0.723 AU.
SLOW_MISSIONS = {"distance_1.524"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_MISSIONS else n for n in MISSIONS])
def test_direct_and_indirect_agree(name):
    mission = MISSIONS[name]
    sail = Sail(a0_mm_s2=1.5, alpha_max_deg=20.0)
    # the mission's own first start: one extremal, direct against indirect on the default mesh (a
    # steered escape's dive start passes close to the Sun, where the uniform mesh needs the
    # refinement: tests/test_esail_huo.py checks it refined)
    direct = solve(mission, sail, SolveOptions(multi_start=False))
    assert direct.success, direct.hint
    indirect = solve_indirect(mission, sail, direct)
    assert indirect.success, indirect.message
    cmp = compare(direct, indirect)
    assert abs(cmp.relative_difference_tf) <= 1e-4
    assert indirect.max_hamiltonian_error < 1e-8
    assert abs(float(mission.terminal_constraints(indirect.x[:, -1])[0])) < 1e-9


@pytest.mark.parametrize("name", ["escape", "distance_1.524", "distance_5.2", "resonance_3"])
def test_radial_thrust_time_is_the_quadrature(name):
    mission = MISSIONS[name]
    sail = Sail(a0_mm_s2=2.0, alpha_max_deg=0.0)
    orbit, beta, k = ParkingOrbit(), sail.a0, sail.kappa
    if isinstance(mission, EscapeMission):
        r_end = well.escape_distance(beta, orbit, k)
    elif isinstance(mission, DistanceMission):
        r_end = mission.distance_au
    else:
        gap = -0.5 / mission.a_k_au - orbit.energy0  # E~ target - E~0 (r0 = 1)
        b = well.slope(beta, orbit, k)
        x = math.log1p((1 - k) * gap / b) / (1 - k)  # g(x) = gap / b, the generalised Eq. (40)
        r_end = math.exp(x)
    t_quad = flight_times.powered_time_days(beta, r_end, orbit, k)
    direct = solve(mission, sail)
    indirect = solve_indirect(mission, sail, direct)
    assert direct.success and indirect.success
    assert indirect.tf_days == pytest.approx(t_quad, rel=1e-9)
    assert direct.tf_days == pytest.approx(t_quad, rel=1e-6)


def test_radial_thrust_below_beta_star_is_unreachable():
    """With radial thrust below beta* (Eq. (20), 0.2274 for kappa = 7/6) the energy line meets the
    well: no escape. The solve says so, with the reason, instead of returning a number."""
    sail = Sail(a0_mm_s2=1.2, alpha_max_deg=0.0)  # beta = 0.202 < 0.2274
    result = solve(EscapeMission(), sail)
    assert result.status == "unreachable" and not result.success and result.tf_days is None
    assert "beta*" in result.hint and "unreachable" in result.hint
    # ... while a steered sail of the same a0 escapes by spiralling out
    assert solve(EscapeMission(), Sail(a0_mm_s2=1.2, alpha_max_deg=20.0)).success


def test_mission_input_is_checked():
    with pytest.raises(ValueError, match="distance_au"):
        DistanceMission(-1.0)
    with pytest.raises(ValueError, match="distance_au"):
        DistanceMission(1.0)  # the switch-on distance itself
    with pytest.raises(ValueError, match="v_inf_km_s"):
        EscapeMission(v_inf_km_s=float("nan"))
    with pytest.raises(ValueError, match="ratio"):
        ResonanceMission(1.0)
    with pytest.raises(ValueError, match="e0"):
        EscapeMission(ParkingOrbit(e0=1.2))


def test_slow_radial_escape_near_beta_star_is_resolved():
    """a0 = 1.5 mm/s^2 (beta = 0.253, 11 % above beta* = 0.2274): a 1931-day climb past r_t. The
    automatic mesh (intervals of at most 10 days for these missions) matches the quadrature."""
    sail = Sail(a0_mm_s2=1.5, alpha_max_deg=0.0)
    orbit = ParkingOrbit()
    t_quad = flight_times.powered_time_days(sail.a0, well.escape_distance(sail.a0, orbit, sail.kappa), orbit, sail.kappa)
    direct = solve(EscapeMission(), sail)
    assert direct.success and direct.nodes >= 190
    assert direct.tf_days == pytest.approx(t_quad, rel=1e-6)
    assert direct.coast_arcs_days == ()


def test_shorter_period_needs_steering():
    """A 2:3 resonance (shorter period) needs retrograde thrust: a steered sail reaches it, direct and
    indirect agreeing; a radial-only sail cannot, and the solve says so."""
    mission = ResonanceMission("2:3")
    sail = Sail(a0_mm_s2=1.5, alpha_max_deg=20.0)
    direct = solve(mission, sail)
    indirect = solve_indirect(mission, sail, direct)
    assert direct.success and indirect.success
    assert abs(compare(direct, indirect).relative_difference_tf) <= 1e-4
    radial_only = solve(mission, Sail(a0_mm_s2=1.5, alpha_max_deg=0.0))
    assert radial_only.status == "unreachable" and "raises" in radial_only.hint


@pytest.mark.parametrize("alpha_max_deg", [0.0, 20.0])
def test_elliptic_start_with_a_coast(alpha_max_deg):
    """Escape from e0 = 0.3, switched on at theta0 = 270 deg (falling inwards): the optimum coasts
    first, then thrusts. The switch makes collocation first order; the automatic mesh (>= 201
    nodes for these missions) keeps direct and indirect within 1e-4."""
    mission = EscapeMission(ParkingOrbit(1.0, 0.3, 270.0))
    sail = Sail(a0_mm_s2=2.0, alpha_max_deg=alpha_max_deg)
    direct = solve(mission, sail)
    indirect = solve_indirect(mission, sail, direct)
    assert direct.success and indirect.success, indirect.message
    assert abs(compare(direct, indirect).relative_difference_tf) <= 1e-4


def test_radial_thrust_below_the_targets_need_names_it():
    """An a0 below what the target needs: 0.5 mm/s^2 radial cannot reach 1.524 AU, which
    needs beta >= 0.145275 with kappa = 7/6 (the closed form of test_radial.py's method; with
    kappa = 1 it is the paper's 0.140291). The answer says unreachable and names the need."""
    result = solve(DistanceMission(1.524), Sail(a0_mm_s2=0.5, alpha_max_deg=0.0))
    assert result.status == "unreachable" and result.tf_days is None
    need = radial.distance(1.524, kappa=7.0 / 6.0).beta_min
    assert f"beta >= {need:.6g}" in result.hint
    paper = solve(DistanceMission(1.524), Sail(a0_mm_s2=0.5, alpha_max_deg=0.0, kappa=1.0))
    assert paper.status == "unreachable" and "beta >= 0.140292" in paper.hint  # Eq. (28): 0.1402916
