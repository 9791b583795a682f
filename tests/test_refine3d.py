"""The switching-structure refinement in three dimensions (docs/method.md, section 17).

References: the package's refined planar solutions (tests/test_refine.py checks those against
Mengali, Quarta & Janhunen 2008 and the planar indirect solution) for the coplanar cases, and the
3D indirect (Pontryagin) solution for every case; the tolerances are the issue's acceptance
criteria, with the measured margins noted at each assertion.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, solve
from esail_ocp.direct.arcs import PLANAR_ARCS, SPATIAL_ARCS, arcs_for, law_branch
from esail_ocp.direct.transfer import solve_transfer
from esail_ocp.indirect import solve_indirect
from esail_ocp.missions.orbits import KeplerOrbit, body_orbit
from esail_ocp.missions.transfer import OrbitTransfer
from esail_ocp.models.cartesian3d import CARTESIAN_3D
from esail_ocp.models.cylindrical3d import CYLINDRICAL_3D
from esail_ocp.models.polar import PLANAR_POLAR
from esail_ocp.options import RefineOptions, SolveOptions

ALPHA_MAX = math.radians(30.0)


# -- the arcs' controls ------------------------------------------------------------------------


ARC_KINDS = [(PLANAR_ARCS, k, s) for k, s in (("free", 0), ("edge", 1), ("edge", -1), ("coast", 0))] + [
    (SPATIAL_ARCS, k, 0)
    for k in ("free", "edge", "coast")  # a 3D edge has no sign
]


@pytest.mark.parametrize("arcs, kind, sign", ARC_KINDS, ids=[f"{type(a).__name__}-{k}{s:+d}" for a, k, s in ARC_KINDS])
def test_symbolic_and_numeric_controls_agree_and_invert(arcs, kind, sign):
    """u(w) as CasADi builds it equals the numpy one, lies in the control set, and w_of(u)
    recovers w (round-off: 1e-12)."""
    n_w = arcs.n_w(kind, radial=False)
    rng = np.random.default_rng(3)
    w = rng.uniform(-0.4, 0.4, size=(n_w, 7))  # inside the 30-deg cone (tan 30 = 0.577)
    u = arcs.numeric(kind, sign, w, ALPHA_MAX)
    ws = ca.SX.sym("w", n_w)
    f = ca.Function("u", [ws], [arcs.symbolic(kind, sign, ws, ALPHA_MAX)])
    for j in range(w.shape[1]):
        np.testing.assert_allclose(f(w[:, j]).full().ravel(), u[:, j], atol=1e-14)
    norm = np.sqrt(np.sum(u**2, axis=0))
    if kind == "coast":
        assert np.all(norm == 0.0)
        return
    np.testing.assert_allclose(norm, 1.0, atol=1e-14)
    cone = np.arccos(np.clip(u[0], -1.0, 1.0))
    if kind == "edge":
        np.testing.assert_allclose(cone, ALPHA_MAX, atol=1e-12)
    else:
        assert np.all(cone < ALPHA_MAX)
    np.testing.assert_allclose(arcs.w_of(kind, u, ALPHA_MAX), w, atol=1e-12)


def test_a_coplanar_spatial_free_arc_is_the_planar_one():
    """(a, b) = (tan alpha, 0) is u = (cos alpha, sin alpha, 0): the planar free arc."""
    alpha = np.linspace(-0.5, 0.5, 5)
    spatial = SPATIAL_ARCS.numeric("free", 0, np.vstack([np.tan(alpha), np.zeros(5)]), ALPHA_MAX)
    planar = PLANAR_ARCS.numeric("free", 0, alpha[None, :], ALPHA_MAX)
    np.testing.assert_allclose(spatial[:2], planar, atol=1e-15)
    assert np.all(spatial[2] == 0.0)


def test_branches_and_the_law_agree_in_3d():
    """Samples inside the cone are free, on its edge (within EDGE_TOL) edge, at zero throttle
    coast; the 3D law (ConeLaw3D) picks the same branches for primers along those directions."""
    c, s = math.cos(ALPHA_MAX), math.sin(ALPHA_MAX)
    u = np.array([[1.0, 0.0, 0.0], [c, s * 0.6, s * 0.8], [math.cos(0.2), 0.0, -math.sin(0.2)], [0.0, 0.0, 0.0]]).T
    assert SPATIAL_ARCS.branches(u, ALPHA_MAX) == [("free", 0), ("edge", 0), ("free", 0), ("coast", 0)]
    assert law_branch(SPATIAL_ARCS, np.array([1.0, 0.1, 0.0]), ALPHA_MAX) == ("free", 0)
    assert law_branch(SPATIAL_ARCS, np.array([0.2, 0.6, 0.8]), ALPHA_MAX) == ("edge", 0)
    assert law_branch(SPATIAL_ARCS, np.array([-1.0, 0.1, 0.0]), ALPHA_MAX) == ("coast", 0)
    assert law_branch(PLANAR_ARCS, np.array([0.2, -0.9]), ALPHA_MAX) == ("edge", -1)
    # alpha_max = 0: the edge is the Sun line, with no angle to steer
    assert SPATIAL_ARCS.n_w("edge", radial=True) == 0
    np.testing.assert_array_equal(SPATIAL_ARCS.numeric("edge", 0, np.zeros((0, 2)), 0.0), [[1.0, 1.0], [0.0, 0.0], [0.0, 0.0]])


def test_the_edge_angle_of_a_coasting_sample_comes_from_its_neighbours():
    """beta is undefined where u_t = u_n = 0 (a coasting sample of a guess, next to a switch):
    it takes its neighbours' value rather than atan2(0, 0) = 0 on the wrong side of a retrograde
    edge; and it is unwrapped across +-pi."""
    c, s = math.cos(ALPHA_MAX), math.sin(ALPHA_MAX)
    beta = np.array([math.pi - 0.01, -math.pi + 0.01, 0.0])  # the last is a coasting sample
    u = np.vstack([np.full(3, c), s * np.cos(beta), s * np.sin(beta)])
    u[:, 2] = 0.0
    w = SPATIAL_ARCS.w_of("edge", u, ALPHA_MAX)[0]
    np.testing.assert_allclose(w, [math.pi - 0.01, math.pi + 0.01, math.pi + 0.01], atol=1e-12)


def test_the_refinement_knows_the_planar_and_the_3d_controls_only():
    assert arcs_for(PLANAR_POLAR) is PLANAR_ARCS and arcs_for(CARTESIAN_3D) is SPATIAL_ARCS

    class Other:
        n_controls = 2
        in_plane_steering = False

    with pytest.raises(ValueError, match="out of range for refine"):
        arcs_for(Other())


# -- coplanar: the 3D refinement is the planar one --------------------------------------------


@pytest.mark.parametrize(
    "target, radius_au, a0, alpha_max, state_model",
    [
        ("mars", 1.52368, 0.5, 20.0, CYLINDRICAL_3D),
        ("venus", 0.723332, 0.5, 20.0, CYLINDRICAL_3D),
        ("mars", 1.52368, 6.0, 35.0, CYLINDRICAL_3D),
        ("mars", 1.52368, 0.5, 20.0, CARTESIAN_3D),
    ],
    ids=["mars", "venus", "mars-free-arc", "mars-cartesian"],
)
def test_coplanar_refined_3d_is_the_refined_planar(target, radius_au, a0, alpha_max, state_model):
    """Coplanar circles (Mengali et al. 2008's Earth-Mars and Earth-Venus at 0.5 mm/s^2, 20 deg,
    and a case with a free-steering arc), in the default cylindrical model and in the Cartesian
    one: the refined 3D flight time equals the package's refined planar one to 1e-6 relative
    (measured: 1.5e-10, 2.9e-10, 1.8e-10 cylindrical; 8e-9 Cartesian), with the same arcs (3D
    edges have no sign); the 3D indirect solution seeded from the refined one agrees with it to
    1e-7 (measured: 3.4e-9, 1.2e-9, 4.7e-9; 1.2e-8)."""
    sail = Sail(a0, alpha_max)
    planar = solve(Rendezvous.to_target(target), sail, SolveOptions(refine=RefineOptions()))
    mission = OrbitTransfer(KeplerOrbit(radius_au, 0.0, name="circle"), departure_anomaly_deg=0.0, state_model=state_model)
    spatial = solve(mission, sail, SolveOptions(refine=RefineOptions()))
    assert planar.success and spatial.success, (planar.hint, spatial.hint)
    assert spatial.tf_days == pytest.approx(planar.tf_days, rel=1e-6)
    assert [a.kind for a in spatial.arcs] == [a.kind for a in planar.arcs]
    assert all(a.label in ("coast", "edge", "free") for a in spatial.arcs)
    indirect = solve_indirect(spatial)
    assert indirect.success, indirect.message
    assert spatial.tf_days == pytest.approx(indirect.tf_days, rel=1e-7)
    assert spatial.verification.final_state_error <= 1e-6
    assert np.max(np.abs(spatial.x[2])) < 1e-12  # nothing pushed it out of the ecliptic


# -- inclined, elliptic targets: refined against indirect ---------------------------------------


@pytest.mark.parametrize(
    "target, a0, alpha_max, start_deg",
    [
        (body_orbit("mars"), 0.5, 20.0, 90.0),
        (KeplerOrbit(1.0, 0.0, 10.0, name="1 AU circle at 10 deg"), 1.0, 30.0, 90.0),
        (body_orbit("433 Eros"), 1.0, 30.0, 120.0),
    ],
    ids=["mars-j2000", "plane-change-10", "eros"],
)
def test_inclined_refined_transfers_meet_the_indirect_solution(target, a0, alpha_max, start_deg):
    """Mars's J2000 mean orbit (0.5 mm/s^2, 20 deg), a 10-deg plane change of the 1 AU circle and
    433 Eros's orbit from the shipped MPC catalogue (1 mm/s^2, 30 deg), each from one start of
    the departure scan (a start of the default set whose release reaches the scan's best, the
    whole scan being in tests/test_transfer.py and docs/guide/three_dimensions.md), in the default (cylindrical)
    model: direct against the 3D indirect solution, <= 1e-4 plain (measured 4.9e-7, 1.2e-8,
    1.7e-8) and <= 1e-7 refined at tolerance 1e-10 (measured 4.7e-10, 8.1e-9, 1.2e-9);
    re-simulated final_state_error <= 1e-6 (measured <= 1.5e-7)."""
    mission = OrbitTransfer(target)
    refined = solve_transfer(
        mission, Sail(a0, alpha_max), SolveOptions(refine=RefineOptions(tolerance=1e-10)), longitudes_deg=(start_deg,)
    )
    assert refined.success, refined.hint
    plain = refined.plain
    assert [s.start for s in refined.starts] == [start_deg]
    indirect = solve_indirect(refined)
    assert indirect.success, indirect.message
    assert plain.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    assert refined.tf_days == pytest.approx(indirect.tf_days, rel=1e-7)
    assert refined.verification.final_state_error <= 1e-6
    assert plain.verification.final_state_error <= 1e-6
    # the refined flight departs where the extremal does (docs/method.md, section 16)
    gap = (mission.departure_anomaly_of(refined.x[:, 0]) - indirect.departure_anomaly + math.pi) % (2 * math.pi) - math.pi
    assert abs(gap) < 1e-4
    df = refined.to_dataframe()
    assert {"phase", "inclination_deg", "out_of_plane_deg"} <= set(df.columns)
