"""Unit tests of the E-sail's thrust cone in three dimensions (esail_ocp.models.cone3d).

References: the cone law of Mengali, Quarta & Janhunen 2008, Eqs. (26)-(28), which the 3D law must
reproduce for a primer in the orbit plane, and the definition of the law as the maximiser of
p . u over the control set, checked against a brute-force search over sampled admissible
directions (independent of the closed form).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from esail_ocp import Sail
from esail_ocp.models.cone3d import ConeLaw3D, cone_constraints, cone_initial, optimal_control_3d
from esail_ocp.models.control_law import ArcMode
from esail_ocp.models.esail import ConeLaw

ALPHA_MAX = math.radians(25.0)


def _cone_directions(alpha_max: float, k: int = 4000) -> np.ndarray:
    """Unit directions filling the cone of half-angle alpha_max about the x axis (3, k)."""
    rng = np.random.default_rng(7)
    angle = alpha_max * np.sqrt(rng.uniform(0.0, 1.0, k))
    turn = rng.uniform(-math.pi, math.pi, k)
    edge_turn = np.linspace(-math.pi, math.pi, 721)
    angle = np.concatenate([angle, np.full(edge_turn.size, alpha_max)])
    turn = np.concatenate([turn, edge_turn])
    return np.vstack([np.cos(angle), np.sin(angle) * np.cos(turn), np.sin(angle) * np.sin(turn)])


def test_the_law_maximises_the_primer_projection_over_the_set():
    # Pontryagin: u* maximises p . u over {tau d: tau in [0, 1], d in the cone}; a brute-force
    # search over 4700 admissible directions can only come within its sampling error and never
    # exceed it: 4000 directions in a cone of 25 deg are about 0.7 deg apart, so the nearest lies
    # within ~0.5 deg of the optimum, p . u within 1 - cos(0.5 deg) ~ 4e-5 of |p|; 5e-4 is loose.
    rng = np.random.default_rng(3)
    directions = _cone_directions(ALPHA_MAX)
    for _ in range(200):
        p = rng.normal(size=3)
        u, tau, switching = optimal_control_3d(p, ALPHA_MAX)
        best = max(0.0, float(np.max(p @ directions)))
        assert np.linalg.norm(u) == pytest.approx(1.0, abs=1e-12)
        assert math.degrees(math.atan2(math.hypot(u[1], u[2]), u[0])) <= 25.0 + 1e-9
        assert tau * switching >= best - 1e-9
        assert tau * switching <= best + 5e-4 * np.linalg.norm(p)


def test_a_primer_in_the_orbit_plane_gives_the_planar_law():
    # Mengali et al. 2008, Eqs. (26)-(28): the 3D law with p_n = 0 is the planar one.
    rng = np.random.default_rng(5)
    planar, law = ConeLaw(ALPHA_MAX), ConeLaw3D(ALPHA_MAX)
    for _ in range(100):
        p2 = rng.normal(size=2)
        p3 = np.array([p2[0], p2[1], 0.0])
        alpha, tau, switching = planar.control(p2)
        u3, tau3, switching3 = optimal_control_3d(p3, ALPHA_MAX)
        assert tau3 == tau
        assert switching3 == pytest.approx(float(switching), rel=1e-12, abs=1e-14)
        if tau:
            assert u3 == pytest.approx([math.cos(alpha), math.sin(alpha), 0.0], abs=1e-12)
        mode2, mode3 = planar.mode_of(p2), law.mode_of(p3)
        assert (mode3.thrust, mode3.saturated) == (mode2.thrust, mode2.saturated)


@pytest.mark.parametrize(
    "mode", [ArcMode(True, False, 1), ArcMode(True, True, 1), ArcMode(False, True, 1)], ids=["free", "edge", "coast"]
)
def test_symbolic_and_numeric_law_agree_and_event_gradients_are_derivatives(mode):
    law = ConeLaw3D(ALPHA_MAX)
    p_sym = ca.SX.sym("p", 3)
    u_fn = ca.Function("u", [p_sym], [law.symbolic(p_sym, ca.DM(mode.as_vector()))])
    rng = np.random.default_rng(11)
    for _ in range(20):
        p = rng.normal(size=3)
        assert np.asarray(u_fn(p)).ravel() == pytest.approx(law.arc_control(p[:, None], mode)[:, 0], abs=1e-14)
        for which in range(3):
            # central differences, step 1e-6: truncation error ~1e-12 for these smooth functions
            numeric = np.array(
                [
                    (law.event_values(p + 1e-6 * e, mode)[which] - law.event_values(p - 1e-6 * e, mode)[which]) / 2e-6
                    for e in np.eye(3)
                ]
            )
            assert law.event_gradient(p, mode, which) == pytest.approx(numeric, abs=1e-7)


def test_the_law_has_no_sign_branch_and_refuses_one():
    law = ConeLaw3D(ALPHA_MAX)
    assert all(kind != "sign" for mode in (ArcMode(True, True, 1), ArcMode(False, True, 1)) for _, _, kind in law.events(mode))
    with pytest.raises(ValueError, match="kind = 'sign'"):
        law.next_mode(ArcMode(True, True, 1), "sign", np.array([1.0, 0.1, 0.1]))


@pytest.mark.parametrize("form", ["pair", "smoothed", "squared", "sqrt"])
def test_every_cone_form_admits_the_cone_and_refuses_outside_it(form):
    # The set is |u| <= 1, |(u_t, u_n)| <= u_r tan(alpha_max) (Mengali et al. 2008, Eqs. (16)-(17),
    # turned about the Sun line): feasibility checked by a tiny Opti problem per point.
    def feasible(u_value) -> bool:
        opti = ca.Opti()
        u = opti.variable(3, 1)
        opti.set_initial(u, u_value)  # "sqrt" has no derivative at u = 0, IPOPT's default start
        opti.subject_to(u == u_value)
        for c in cone_constraints(u, math.tan(ALPHA_MAX), form, variable=lambda n, r, k: opti.variable(r, k)):
            opti.subject_to(c)
        opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "max_iter": 200})
        try:
            opti.solve()
            return True
        except RuntimeError:
            return False

    inside = 0.99 * np.array([math.cos(0.9 * ALPHA_MAX), 0.6 * math.sin(0.9 * ALPHA_MAX), -0.8 * math.sin(0.9 * ALPHA_MAX)])
    outside = np.array([math.cos(1.2 * ALPHA_MAX), 0.0, math.sin(1.2 * ALPHA_MAX)])
    assert feasible(inside)
    assert not feasible(outside)
    assert not feasible(np.array([1.01, 0.0, 0.0]))


def test_pair_angle_starts_from_the_guess_and_bad_forms_are_refused():
    u = np.array([[0.9, 0.9], [0.3, 0.0], [0.0, -0.3]])
    assert cone_initial(u, "pair")["control.beta"].ravel() == pytest.approx([0.0, math.pi / 2])  # the line, (-pi/2, pi/2]
    assert cone_initial(-u, "pair")["control.beta"].ravel() == pytest.approx([0.0, math.pi / 2])
    assert cone_initial(u, "squared") == {}
    with pytest.raises(ValueError, match="cone_form = 'cubic'"):
        Sail(0.5, 20.0, cone_form="cubic")
    with pytest.raises(ValueError, match="variable = None"):
        x = ca.MX.sym("u", 3, 2)
        cone_constraints(x, 0.3, "pair")
