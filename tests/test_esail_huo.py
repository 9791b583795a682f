"""The attitude-based E-sail thrust model (esail_ocp.models.esail_huo): geometry and control law.

Reference: Huo, Mengali & Quarta 2018 (J. Guid. Control Dyn. 41(3)), the thrust of a sail plane
with unit normal n, a = (tau a_c / 2) (1 AU / r)^kappa [r_hat + (r_hat . n) n]; every expected
value here follows from that definition (sail_thrust) by arithmetic or by a brute-force search
over attitudes, never from the model's own closed forms. Tolerances are round-off unless noted.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import minimize, minimize_scalar

from esail_ocp import Sail
from esail_ocp.models.control_law import ArcMode
from esail_ocp.models.esail_huo import (
    WIDEST_CONE,
    WIDEST_PITCH,
    HuoSail,
    _planar_initial,
    _planar_set,
    attitude_thrust,
    cone_half_angle,
    sail_thrust,
    throttle_and_pitch,
)
from esail_ocp.options import RefineOptions, SolveOptions

RNG = np.random.default_rng(18)


def _normal(pitch, azimuth=None):
    """Unit sail normal at ``pitch`` from the Sun line: in the plane (2,), or turned by ``azimuth`` (3,)."""
    if azimuth is None:
        return np.array([math.cos(pitch), math.sin(pitch)])
    return np.array([math.cos(pitch), math.sin(pitch) * math.cos(azimuth), math.sin(pitch) * math.sin(azimuth)])


def _cone_angle(u) -> float:
    return math.atan2(float(np.linalg.norm(u[1:])), float(u[0]))


def test_the_thrust_is_a_c_at_zero_pitch_half_edge_on_and_widest_at_asin_one_third():
    """|a| = a_c at psi = 0 and a_c / 2 edge-on (psi = 90 deg); the cone angle of the thrust is
    largest, asin(1/3) = 19.47 deg, at psi = arctan(sqrt 2) = 54.74 deg (found by maximising the
    definition's angle over psi, to the optimiser's 1e-10 rad)."""
    np.testing.assert_allclose(sail_thrust(_normal(0.0)), [1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(sail_thrust(_normal(math.pi / 2)), [0.5, 0.0], atol=1e-15)
    best = minimize_scalar(
        lambda psi: -_cone_angle(sail_thrust(_normal(psi))), bounds=(0.0, math.pi / 2), method="bounded", options={"xatol": 1e-12}
    )
    assert best.x == pytest.approx(math.atan(math.sqrt(2.0)), abs=1e-6)
    assert -best.fun == pytest.approx(math.asin(1.0 / 3.0), abs=1e-10)
    assert abs(np.linalg.norm(sail_thrust(_normal(best.x))) - 1.0 / math.sqrt(2.0)) < 1e-6
    assert (WIDEST_PITCH, WIDEST_CONE) == pytest.approx((math.atan(math.sqrt(2.0)), math.asin(1.0 / 3.0)), abs=1e-15)
    # the closed form of the planar thrust, and of the pitch-limited cone, against the definition
    for psi in np.linspace(-1.5, 1.5, 13):
        np.testing.assert_allclose(attitude_thrust(psi), sail_thrust(_normal(psi)), atol=1e-15)
    for psi_max in (0.2, 0.6, 0.9):
        widest = max(_cone_angle(sail_thrust(_normal(psi))) for psi in np.linspace(0.0, psi_max, 2001))
        assert cone_half_angle(psi_max) == pytest.approx(widest, abs=1e-12)
    assert cone_half_angle(None) == cone_half_angle(1.2) == WIDEST_CONE


def test_radial_thrust_is_the_cone_models_so_radial_results_are_unchanged():
    """At zero pitch the attitude model's acceleration is the cone model's radial one, a0 (1 AU /
    r)^kappa r_hat, at every distance and exponent: the radial missions' closed-form potential
    well (Mengali, Quarta & Aliasi 2012), written in a0 and kappa only, is the same for both."""
    for kappa in (1.0, 7.0 / 6.0):
        huo, cone = HuoSail(1.3, kappa=kappa), Sail(1.3, 20.0, kappa=kappa)
        r = np.linspace(0.3, 5.0, 9)
        thrust = huo.acceleration(r) * sail_thrust(_normal(0.0))[:, None]
        np.testing.assert_allclose(thrust[0], cone.acceleration(r), rtol=1e-15)
        np.testing.assert_allclose(thrust[1], 0.0, atol=0.0)


def _in_hull(u) -> bool:
    """Whether ``u`` (2,) is tau times a full-throttle thrust of the definition for some tau in
    [0, 1] and attitude: the ray along u meets the far boundary of the attainable set beyond u.
    The far boundary along a direction is found by maximising over attitudes (brute force)."""
    norm = float(np.linalg.norm(u))
    if norm == 0.0:
        return True
    direction = u / norm
    psis = np.linspace(0.0, math.pi / 2, 90001)
    full = attitude_thrust(np.sign(direction[1] or 1.0) * psis)
    lengths = np.sum(full * direction[:, None], axis=0)
    off_ray = np.abs(full[0] * direction[1] - full[1] * direction[0])
    on_ray = lengths[off_ray < 1e-5]
    return on_ray.size > 0 and norm <= float(np.max(on_ray)) + 1e-4


def test_the_direct_set_is_the_hull_of_what_throttle_and_attitude_attain():
    """Every point of the direct set is tau times a full-throttle thrust (the attitude recovered
    by throttle_and_pitch, the thrust rebuilt from the definition, to round-off), every attained
    thrust lies in the set, and its full-throttle boundary is the sphere where the pitch is at
    most arctan(sqrt 2) plus the asin(1/3) cone (a point just outside either is not in it)."""
    ur, ut, tau_s, chi_s = (ca.SX.sym(name) for name in ("u_r", "u_t", "tau", "chi"))

    def residuals(tan_cone):
        cons = _planar_set(ur, ut, tau_s, chi_s, tan_cone)
        kinds = [c.is_op(ca.OP_EQ) for c in cons]
        return ca.Function("g", [ur, ut, tau_s, chi_s], [ca.vertcat(*[c.dep(0) - c.dep(1) for c in cons])]), kinds

    checks = {None: residuals(None)}

    def feasible(u, tan_cone=None) -> bool:
        if tan_cone not in checks:
            checks[tan_cone] = residuals(tan_cone)
        g, kinds = checks[tan_cone]
        tau, chi = _planar_initial(np.array([u[0]]), np.array([u[1]]))
        values = np.asarray(g(u[0], u[1], tau[0], chi[0])).ravel()
        return all((abs(v) < 1e-12) if eq else (v <= 1e-12) for v, eq in zip(values, kinds))

    # attained -> in the set, and recovered
    for _ in range(200):
        tau, psi = RNG.uniform(0.0, 1.0), RNG.uniform(-math.pi / 2, math.pi / 2)
        u = tau * sail_thrust(_normal(psi))
        assert feasible(u)
        tau_back, psi_back = throttle_and_pitch(u[:, None])
        rebuilt = tau_back[0] * sail_thrust(_normal(psi_back[0]))
        np.testing.assert_allclose(rebuilt, u, atol=1e-12)
        assert 0.0 <= tau_back[0] <= 1.0 + 1e-12 and abs(psi_back[0]) <= WIDEST_PITCH + 1e-12
    # in the set <-> in the hull of the attained (brute force), for random points of a box; the
    # set's membership also by a search over its own variables (tau, chi), not the model's witness
    g, kinds = checks[None]
    taus, chis = np.meshgrid(np.linspace(-0.2, 1.5, 171), np.radians(np.arange(-180.0, 180.0, 1.0)))
    taus, chis = taus.ravel(), chis.ravel()
    grid = g.map(taus.size)
    for _ in range(40):
        u = np.array([RNG.uniform(0.0, 1.05), RNG.uniform(-0.4, 0.4)])
        if abs(_cone_angle(u) - WIDEST_CONE) < 4e-2 or abs(np.linalg.norm(u - [0.75, 0.0]) - 0.25) < 4e-2:
            continue  # too close to the boundary for the brute force's and the grid's resolution
        assert feasible(u) == _in_hull(u), u
        values = np.asarray(grid(np.full(taus.size, u[0]), np.full(taus.size, u[1]), taus, chis))
        # grid steps 0.01 in tau and 1 deg in chi leave violations below 1e-2 at the nearest point
        slack = np.max(np.where(np.array(kinds)[:, None], np.abs(values) - 1e-2, values - 1e-2), axis=0)
        assert bool(np.min(slack) <= 0.0) == _in_hull(u), u
    # the boundary: the far sphere up to pitch arctan(sqrt 2), then the cone of asin(1/3)
    for psi in np.linspace(0.0, WIDEST_PITCH, 7)[:-1]:  # at arctan(sqrt 2) the ray is tangent to the sphere
        edge = attitude_thrust(psi)
        assert feasible(edge) and not feasible(edge * (1.0 + 1e-6))
    for t in (0.1, 0.4, 0.7):
        on_cone = t * np.array([math.cos(WIDEST_CONE), math.sin(WIDEST_CONE)])
        assert feasible(on_cone)
        out = t * np.array([math.cos(WIDEST_CONE + 1e-6), math.sin(WIDEST_CONE + 1e-6)])
        assert not feasible(out)
    # a pitch limit cuts the set by its cone
    tan_cone = math.tan(cone_half_angle(0.4))
    assert feasible(attitude_thrust(0.4), tan_cone) and not feasible(attitude_thrust(0.41), tan_cone)


def _brute_force_hamiltonian(p, pitch_max=None) -> float:
    """max(0, max over attitudes of p . u): a 1-degree grid over the sail normal, then polished."""
    limit = math.pi / 2 if pitch_max is None else pitch_max
    if p.size == 2:
        grid = np.radians(np.arange(-90.0, 90.0 + 1e-9, 1.0))
        grid = grid[np.abs(grid) <= limit + 1e-12]
        values = [float(p @ sail_thrust(_normal(psi))) for psi in grid]
        start = float(grid[int(np.argmax(values))])
        polished = minimize_scalar(
            lambda psi: -float(p @ sail_thrust(_normal(psi))),
            bounds=(max(-limit, start - 0.02), min(limit, start + 0.02)),
            method="bounded",
            options={"xatol": 1e-12},
        )
        return max(0.0, max(values), -polished.fun)
    best, start = -math.inf, None
    for psi in np.radians(np.arange(0.0, 90.0 + 1e-9, 1.0)):
        if psi > limit + 1e-12:
            break
        for az in np.radians(np.arange(0.0, 360.0, 1.0)):
            value = float(p @ sail_thrust(_normal(psi, az)))
            if value > best:
                best, start = value, (psi, az)
    polished = minimize(
        lambda z: -float(p @ sail_thrust(_normal(min(max(z[0], 0.0), limit), z[1]))),
        np.array(start),
        method="Nelder-Mead",
        options={"xatol": 1e-12, "fatol": 1e-15, "maxiter": 4000},
    )
    bounded = minimize(
        lambda z: -float(p @ sail_thrust(_normal(z[0], z[1]))),
        np.array(start),
        method="L-BFGS-B",
        bounds=[(0.0, limit), (start[1] - 0.05, start[1] + 0.05)],
        options={"ftol": 1e-16, "gtol": 1e-12},
    )
    candidates = [best, -polished.fun, -bounded.fun]
    if pitch_max is not None:  # an optimum on the pitch limit: polish the azimuth there too
        on_limit = minimize_scalar(
            lambda az: -float(p @ sail_thrust(_normal(limit, az))),
            bounds=(start[1] - 0.02, start[1] + 0.02),
            method="bounded",
            options={"xatol": 1e-12},
        )
        candidates.append(-on_limit.fun)
    return max(0.0, *candidates)


@pytest.mark.parametrize("pitch_max_deg", [None, 35.0])
def test_the_control_law_maximises_the_hamiltonian(pitch_max_deg):
    """The PMP law's p . u (full throttle where S > 0, else 0) equals a brute-force maximisation
    over sail attitudes (1-degree grid, then polished) to 1e-9, in the plane and in 3D, with and
    without a pitch limit; the planar law's u is an attained thrust at the pitch it reports."""
    sail = HuoSail(1.0, pitch_max_deg)
    planar, spatial = sail.control_law(), sail.control_law_3d()
    pitch_max = None if pitch_max_deg is None else math.radians(pitch_max_deg)
    for _ in range(40):
        p = RNG.normal(size=2)
        p /= np.linalg.norm(p)
        u = planar.arc_control(p[:, None], planar.mode_of(p))[:, 0]
        assert float(p @ u) == pytest.approx(_brute_force_hamiltonian(p, pitch_max), abs=1e-9)
        alpha, tau, switching = planar.control(p)
        assert tau == (1.0 if switching > 0 else 0.0) and max(switching, 0.0) == pytest.approx(float(p @ u), abs=1e-12)
    for _ in range(6):
        p = RNG.normal(size=3)
        p /= np.linalg.norm(p)
        u = spatial.arc_control(p[:, None], spatial.mode_of(p))[:, 0]
        assert float(p @ u) == pytest.approx(_brute_force_hamiltonian(p, pitch_max), abs=1e-9)


def test_thrust_is_on_while_the_primer_is_within_109_47_deg_of_the_sun_line():
    """S = (3/4) p_r + (1/4) |p| changes sign where cos(theta_p) = -1/3 (theta_p = 180 deg - 70.53
    deg), and the optimal normal bisects r_hat and p (pitch theta_p / 2)."""
    law = HuoSail(1.0).control_law()
    edge = math.acos(-1.0 / 3.0)
    for theta, on in ((edge - 1e-6, 1.0), (edge + 1e-6, 0.0)):
        assert law.control(np.array([math.cos(theta), math.sin(theta)]))[1] == on
    for theta in (0.3, 1.0, 1.8):
        p = np.array([math.cos(theta), math.sin(theta)])
        u = law.arc_control(p[:, None], law.mode_of(p))
        assert throttle_and_pitch(u)[1][0] == pytest.approx(theta / 2, abs=1e-12)


@pytest.mark.parametrize("pitch_max_deg", [None, 35.0])
def test_the_law_is_one_definition_numeric_and_symbolic_with_derivative_event_gradients(pitch_max_deg):
    """symbolic() and arc_control() agree on every mode (round-off), and the event gradients
    equal central differences (step 1e-6: error ~1e-10)."""
    law = HuoSail(1.0, pitch_max_deg).control_law()
    p_sym, mode_sym = ca.SX.sym("p", 2), ca.SX.sym("m", 3)
    f = ca.Function("u", [p_sym, mode_sym], [law.symbolic(p_sym, mode_sym)])
    p = np.array([0.3, -0.7])
    for mode in (ArcMode(True, False, 1), ArcMode(True, True, -1), ArcMode(False, True, 1), ArcMode(False, False, 1)):
        np.testing.assert_allclose(
            np.asarray(f(p, mode.as_vector())).ravel(), law.arc_control(p[:, None], mode)[:, 0], atol=1e-15
        )
        for which in range(3):
            numeric = [
                (law.event_values(p + 1e-6 * e, mode)[which] - law.event_values(p - 1e-6 * e, mode)[which]) / 2e-6
                for e in np.eye(2)
            ]
            np.testing.assert_allclose(law.event_gradient(p, mode, which), numeric, atol=1e-8)
    if pitch_max_deg is None:
        assert law.events(ArcMode(True, False, 1)) == [(0, -1.0, "switch")]
    else:
        assert {kind for _, _, kind in law.events(ArcMode(True, True, 1))} == {"switch", "saturation", "sign"}


def test_the_law_modes_and_their_violations():
    """mode_of picks the branch the law's closed form selects; on a coast with a pitch limit the
    violation check uses the law's switching function whatever the mode's side, so a missed
    change of side cannot hide a switch back on (the case found in review: psi_max = 35 deg,
    theta_p = 100 deg, p_t < 0, a coast mode on the other side)."""
    free, limited = HuoSail(1.0).control_law(), HuoSail(1.0, 35.0).control_law()
    p_on = np.array([math.cos(1.0), math.sin(1.0)])
    p_off = np.array([math.cos(2.2), math.sin(2.2)])  # 126 deg > 109.47: coast
    assert free.mode_of(p_on) == ArcMode(True, False, 1) and free.mode_of(p_off) == ArcMode(False, False, 1)
    assert limited.mode_of(p_on) == ArcMode(True, False, 1)  # 57 deg < 2 x 35 deg: free
    assert limited.mode_of(np.array([math.cos(0.5), -math.sin(0.5)])) == ArcMode(True, False, -1)
    assert limited.mode_of(np.array([math.cos(1.5), math.sin(1.5)])) == ArcMode(True, True, 1)
    assert limited.mode_of(p_off) == ArcMode(False, True, 1)
    theta = math.radians(100.0)
    p = np.array([[math.cos(theta)], [-math.sin(theta)]])
    assert limited.control(p[:, 0])[1] == 1.0  # the law thrusts here
    assert limited.law_violation(p, ArcMode(False, True, 1))[0]
    assert not limited.law_violation(p, ArcMode(True, True, -1))[0]
    assert free.next_mode(ArcMode(True, False, 1), "switch", p_off) == ArcMode(False, False, 1)
    assert limited.next_mode(ArcMode(True, False, 1), "saturation", np.array([0.1, -1.0])) == ArcMode(True, True, -1)
    assert limited.next_mode(ArcMode(True, True, 1), "sign", p_on) == ArcMode(True, True, -1)


def test_bad_input_is_refused_at_the_boundary():
    for kwargs, name in (
        ({"a0_mm_s2": 0.0}, "a0_mm_s2"),
        ({"a0_mm_s2": float("nan")}, "a0_mm_s2"),
        ({"a0_mm_s2": 1.0, "pitch_max_deg": 0.0}, "pitch_max_deg"),
        ({"a0_mm_s2": 1.0, "pitch_max_deg": 95.0}, "pitch_max_deg"),
        ({"a0_mm_s2": 1.0, "kappa": -1.0}, "kappa"),
    ):
        with pytest.raises(ValueError, match=name):
            HuoSail(**kwargs)


# -- missions ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "target, a0",
    [("mars", 1.0), ("mars", 2.0), ("venus", 0.5), ("venus", 1.0), ("venus", 2.0)],
)
def test_direct_and_indirect_agree_on_the_papers_rendezvous(target, a0):
    """Mengali et al. 2008's Earth-Mars and Earth-Venus rendezvous under the attitude model: the
    plain direct flight time (default mesh) agrees with the indirect solution seeded by its
    costates to 1e-4 relative (docs/method.md, section 10; measured 1e-7 to 1.3e-5), and the
    attitude model is slower than the cone model at its own widest cone angle (asin(1/3)), whose
    thrust reaches that angle at full magnitude."""
    from esail_ocp import Rendezvous, solve, solve_indirect

    mission = Rendezvous.to_target(target)
    direct = solve(mission, HuoSail(a0))
    assert direct.success, direct.message
    indirect = solve_indirect(direct)
    assert indirect.success, indirect.message
    assert direct.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    assert direct.verification.final_state_error < 1e-5
    cone = solve(mission, Sail(a0, math.degrees(WIDEST_CONE)))
    assert direct.tf_days > cone.tf_days
    df = direct.to_dataframe()
    thrusting = df["throttle"] > 0.5  # within IPOPT's constraint tolerance (measured 1.4e-6 deg beyond)
    assert np.all(np.abs(df["alpha_deg"][thrusting]) <= math.degrees(WIDEST_CONE) + 1e-4)
    assert np.all(np.abs(df["pitch_deg"][thrusting]) <= math.degrees(WIDEST_PITCH) + 1e-2)
    assert np.all(np.isnan(df["pitch_deg"][df["throttle"] < 1e-2]))


def test_cli_rendezvous_with_the_attitude_model(capsys):
    """--propulsion esail-huo: alpha_max_deg null in the JSON, --alpha-max-deg refused (exit 2)."""
    import json

    from esail_ocp.cli.main import main

    assert main(["rendezvous", "--target", "venus", "--propulsion", "esail-huo", "--a0-mm-s2", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "optimal" and out["propulsion"] == "esail-huo"
    assert out["alpha_max_deg"] is None and out["pitch_max_deg"] is None
    argv = ["rendezvous", "--target", "venus", "--propulsion", "esail-huo", "--a0-mm-s2", "1"]
    assert main([*argv, "--alpha-max-deg", "20"]) == 2
    assert "--alpha-max-deg = 20.0 is out of range for propulsion 'esail-huo'" in capsys.readouterr().err
    assert main([*argv, "--refine", "--json"]) == 0  # the refinement knows the model's arcs
    assert json.loads(capsys.readouterr().out)["refinement"]["status"] == "optimal"
    assert main(["rendezvous", "--target", "venus", "--a0-mm-s2", "1", "--pitch-max-deg", "30"]) == 2


def test_the_attitude_model_in_three_dimensions():
    """Coplanar Earth-Venus at 1 mm/s^2: the 3D direct flight time is the planar one on the same
    mesh (1e-10: IPOPT's tolerance; measured 4e-16), confirmed by the 3D indirect solution; and
    Mars's J2000 mean orbit from one start of the departure scan (90 deg): direct against the 3D
    indirect solution to 1e-4 (docs/method.md, section 10; measured 3.4e-5), refined to 1e-7, the
    thrust within the model's cone."""
    from esail_ocp import KeplerOrbit, OrbitTransfer, Rendezvous, solve, solve_indirect, solve_transfer
    from esail_ocp.direct.refine import refine
    from esail_ocp.missions.orbits import body_orbit

    sail = HuoSail(1.0)
    planar = solve(Rendezvous.to_target("venus"), sail)
    spatial = solve(OrbitTransfer(KeplerOrbit(0.723332, 0.0, name="circle"), departure_anomaly_deg=0.0), sail)
    assert planar.success and spatial.success
    assert spatial.tf_days == pytest.approx(planar.tf_days, rel=1e-10)
    indirect = solve_indirect(spatial)
    assert indirect.success and spatial.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    mars = solve_transfer(OrbitTransfer(body_orbit("mars")), sail, longitudes_deg=(90.0,))
    assert mars.success, mars.message
    refined = refine(mars)  # the 3D attitude arcs (esail_ocp.direct.arcs.AttitudeArcs)
    assert refined.success, refined.message
    check = solve_indirect(refined)
    assert check.success, check.message
    assert mars.tf_days == pytest.approx(check.tf_days, rel=1e-4)
    assert refined.tf_days == pytest.approx(check.tf_days, rel=1e-7)  # measured 3.7e-9
    df = mars.to_dataframe()
    assert np.nanmax(np.abs(df["alpha_deg"][df["throttle"] > 0.5])) <= math.degrees(WIDEST_CONE) + 1e-4
    assert np.nanmax(np.abs(df["out_of_plane_deg"])) > 0.1  # it steers out of the ecliptic


def test_an_indirect_solution_is_a_first_guess():
    """solve(guess=IndirectSolution) starts from its trajectory (the samples on both sides of a
    switch counted once) and lands on the same optimum: Earth-Venus at 1 mm/s^2, to 1e-8
    (IPOPT's tolerance, the same mesh); anything else is refused with a clear error."""
    from esail_ocp import Rendezvous, solve, solve_indirect

    mission, sail = Rendezvous.to_target("venus"), HuoSail(1.0)
    direct = solve(mission, sail)
    indirect = solve_indirect(direct)
    again = solve(mission, sail, guess=indirect)
    assert again.success and again.tf_days == pytest.approx(direct.tf_days, rel=1e-8)
    with pytest.raises(ValueError, match="must be a Guess, a Solution or an IndirectSolution"):
        solve(mission, sail, guess=42)


def test_the_refinements_arcs_are_the_models_thrust():
    """The refinement's arcs (esail_ocp.direct.arcs.AttitudeArcs): the free arc's w = tan(pitch)
    (3D: times the transverse direction) gives the sail's thrust at that pitch (sail_thrust, the
    model's definition), w back from u inverts it, the edge is the thrust at the pitch limit, and
    direct samples are classified by throttle and pitch. Round-off tolerances."""
    from esail_ocp.direct.arcs import arcs_for
    from esail_ocp.models.cylindrical3d import CYLINDRICAL_3D
    from esail_ocp.models.polar import PLANAR_POLAR

    pitch = np.radians([-80.0, -54.7356, -30.0, 0.0, 10.0, 45.0, 70.0])
    planar = arcs_for(PLANAR_POLAR, HuoSail(1.0))
    u = planar.numeric("free", 0, np.tan(pitch)[None, :], planar.limit(HuoSail(1.0)))
    expected = np.stack([sail_thrust(_normal(p)) for p in pitch], axis=1)
    assert np.allclose(u, expected, atol=1e-15)
    assert np.allclose(planar.w_of("free", u, WIDEST_PITCH)[0], np.tan(pitch), atol=1e-12)  # every pitch below 90 deg
    limited = HuoSail(1.0, pitch_max_deg=30.0)
    edge_arcs = arcs_for(PLANAR_POLAR, limited)
    edge = edge_arcs.numeric("edge", -1, np.zeros((0, 2)), edge_arcs.limit(limited))
    assert np.allclose(edge[:, 0], sail_thrust(_normal(-math.radians(30.0))), atol=1e-15)
    samples = np.column_stack([np.zeros(2), 0.5 * sail_thrust(_normal(0.2)), sail_thrust(_normal(math.radians(-30.0)))])
    assert edge_arcs.branches(samples, edge_arcs.limit(limited)) == [("coast", 0), ("free", 0), ("edge", -1)]
    assert planar.branches(samples, WIDEST_PITCH) == [("coast", 0), ("free", 0), ("free", 0)]

    spatial = arcs_for(CYLINDRICAL_3D, HuoSail(1.0))
    azimuth = RNG.uniform(-math.pi, math.pi, 5)
    psi = RNG.uniform(0.0, WIDEST_PITCH, 5)
    w = np.tan(psi) * np.vstack([np.cos(azimuth), np.sin(azimuth)])
    u3 = spatial.numeric("free", 0, w, WIDEST_PITCH)
    expected3 = np.stack([sail_thrust(_normal(p, a)) for p, a in zip(psi, azimuth)], axis=1)
    assert np.allclose(u3, expected3, atol=1e-15)
    assert np.allclose(spatial.w_of("free", u3, WIDEST_PITCH), w, atol=1e-12)


@pytest.mark.parametrize(
    "target, a0, pitch_max_deg",
    [
        ("mars", 0.5, None),
        ("mars", 1.0, None),
        ("mars", 2.0, None),
        ("venus", 0.5, None),
        ("venus", 1.0, None),
        ("venus", 2.0, None),
        ("mars", 1.0, 45.0),
        ("venus", 2.0, 45.0),
    ],
)
def test_refined_and_indirect_agree_on_the_papers_rendezvous(target, a0, pitch_max_deg):
    """The refinement (switches as phase boundaries, local error <= 1e-9) against the indirect
    solution shot from it: <= 1e-7 relative (measured <= 2.7e-8 without a pitch limit, 1.0e-8
    with one). With a 45-deg pitch limit (cone 18.43 deg) the pitch saturates: edge arcs."""
    from esail_ocp import Rendezvous, solve, solve_indirect

    sail = HuoSail(a0, pitch_max_deg=pitch_max_deg)
    refined = solve(Rendezvous.to_target(target), sail, SolveOptions(refine=RefineOptions()))
    assert refined.success, refined.message
    assert refined.max_local_error <= refined.tolerance
    indirect = solve_indirect(refined)
    assert indirect.success, indirect.message
    assert refined.tf_days == pytest.approx(indirect.tf_days, rel=1e-7)
    kinds = {arc.kind for arc in refined.arcs}
    assert ("edge" in kinds) == (pitch_max_deg is not None) and "coast" in kinds


def test_earth_mars_at_half_a_mm_s2_the_default_mesh_coasts_where_the_extremal_does_not():
    """Earth-Mars at 0.5 mm/s^2: on the default mesh the direct solve finds a second coast arc
    near 50 days (where the extremal's switching function comes within 1 % of zero), 0.5 days
    slower; the refinement removes it and lands on the one-coast extremal (confirmed to 1e-7,
    measured 8.7e-9). (The plain solve on 1201 nodes finds it too: the slow test below.)"""
    from esail_ocp import Rendezvous, solve, solve_indirect

    mission, sail = Rendezvous.to_target("mars"), HuoSail(0.5)
    refined = solve(mission, sail, SolveOptions(refine=RefineOptions()))
    assert refined.success, refined.message
    assert len(refined.plain.coast_arcs_days) == 2 and len(refined.coast_arcs_days) == 1
    indirect = solve_indirect(refined)
    assert indirect.success and refined.tf_days == pytest.approx(indirect.tf_days, rel=1e-7)
    assert refined.plain.tf_days > indirect.tf_days * (1 + 1e-4)  # the plain default mesh misses it


@pytest.mark.slow
def test_earth_mars_at_half_a_mm_s2_on_a_fine_mesh_the_plain_solve_finds_the_extremal():
    """The plain direct solve on 1201 nodes (about 30 s) finds the one-coast extremal: against
    the indirect solution shot from the refinement, 1e-4 (the plain criterion; measured 1.7e-7)."""
    from esail_ocp import Rendezvous, solve, solve_indirect

    mission, sail = Rendezvous.to_target("mars"), HuoSail(0.5)
    indirect = solve_indirect(solve(mission, sail, SolveOptions(refine=RefineOptions())))
    assert indirect.success, indirect.message
    fine = solve(mission, sail, SolveOptions(nodes=1201))
    assert fine.success and fine.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    assert len(fine.coast_arcs_days) == 1


def test_a_dive_towards_the_sun_leaves_the_cone_models_escape_spiral():
    """Escape from the 1 AU circle at 1 mm/s^2 (C3 = 0 at the end) with the cone model at
    asin(1/3): its own first guess (a prograde spiral at the cone edge) stays on a local optimum
    (1271.5 days); the dive guess (EscapeMission.dive_guess: retrograde until the perihelion is
    0.7 AU, coast, prograde) falls towards the Sun, where the thrust is stronger ((1 AU /
    r)^(7/6)), and is 1.9 times faster, refined and confirmed by the indirect solution shot from
    it to 1e-7 (docs/refinement.md; measured 1.3e-9). Bad dives are refused."""
    from esail_ocp import solve, solve_indirect
    from esail_ocp.missions.planar import EscapeMission

    mission, sail = EscapeMission(), Sail(1.0, math.degrees(WIDEST_CONE))
    spiral = solve(mission, sail, SolveOptions(multi_start=False))  # the spiral start alone
    dive = solve(mission, sail, SolveOptions(refine=RefineOptions()), guess=mission.dive_guess(sail, 0.7))
    assert spiral.success and dive.success, dive.message
    check = solve_indirect(dive)
    assert check.success and dive.tf_days == pytest.approx(check.tf_days, rel=1e-7)
    assert dive.tf_days < 0.6 * spiral.tf_days
    with pytest.raises(ValueError, match="perihelion_au"):
        mission.dive_guess(sail, 1.2)
    with pytest.raises(ValueError, match="alpha_max_deg"):
        mission.dive_guess(Sail(1.0, 0.0), 0.5)


@pytest.mark.slow
def test_escape_under_the_attitude_model_is_slower_than_its_cone():
    """The attitude model's escape at 1 mm/s^2 (its own first guess already dives, to about
    0.7 AU; about 20 s): refined and confirmed by the indirect solution to 1e-7 (measured 1e-9),
    and slower than the cone model at asin(1/3), whose set contains its own (measured 867.81
    against 661.87 days)."""
    from esail_ocp import solve, solve_indirect
    from esail_ocp.missions.planar import EscapeMission

    mission, cone_sail = EscapeMission(), Sail(1.0, math.degrees(WIDEST_CONE))
    attitude = solve(mission, HuoSail(1.0), SolveOptions(refine=RefineOptions()))
    assert attitude.success, attitude.message
    check = solve_indirect(attitude)
    assert check.success and attitude.tf_days == pytest.approx(check.tf_days, rel=1e-7)
    dive = solve(mission, cone_sail, SolveOptions(refine=RefineOptions()), guess=mission.dive_guess(cone_sail, 0.7))
    assert dive.success and dive.tf_days < attitude.tf_days


def test_the_pitch_limits_edge_in_three_dimensions():
    """Coplanar Earth-Venus at 2 mm/s^2 with a 45-deg pitch limit, posed in 3D: the refinement's
    3D edge arcs (the angle beta about the Sun line) give the planar refined flight time (1e-8:
    the refinement's tolerance; measured 2.2e-9) and the 3D indirect solution's (1e-7; measured 2.6e-9)."""
    from esail_ocp import KeplerOrbit, OrbitTransfer, Rendezvous, solve, solve_indirect

    sail = HuoSail(2.0, pitch_max_deg=45.0)
    planar = solve(Rendezvous.to_target("venus"), sail, SolveOptions(refine=RefineOptions()))
    spatial = solve(
        OrbitTransfer(KeplerOrbit(0.723332, 0.0, name="circle"), departure_anomaly_deg=0.0),
        sail,
        SolveOptions(refine=RefineOptions()),
    )
    assert planar.success and spatial.success, spatial.message
    assert "edge" in {arc.kind for arc in spatial.arcs}
    assert spatial.tf_days == pytest.approx(planar.tf_days, rel=1e-8)
    check = solve_indirect(spatial)
    assert check.success and spatial.tf_days == pytest.approx(check.tf_days, rel=1e-7)
