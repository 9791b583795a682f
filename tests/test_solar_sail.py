"""Flat solar sails on the E-sail's missions.

Reference values and tolerances:
  * McInnes 1999, *Solar Sailing*, ch. 2: the optical force model
    F_n = P A [(1 + r s) cos^2 a + B_f (1 - s) r cos a + (1 - r) (e_f B_f - e_b B_b) / (e_f + e_b) cos a],
    F_t = P A (1 - r s) cos a sin a; an ideal sail F = 2 P A cos^2 a n; and the JPL square sail's
    coefficients r = 0.88, s = 0.94, e_f = 0.05, e_b = 0.55, B_f = 0.79, B_b = 0.55 (from Wright
    1992). Identities, checked to 1e-12.
  * The ideal sail's largest circumferential force is at tan(a) = 1 / sqrt(2), 35.26 deg
    (d/da [cos^2 a sin a] = 0; McInnes 1999, ch. 4): to 1e-9 rad.
  * Mengali, Quarta & Janhunen 2008 (MQJ), text after Eq. (13): payload fractions 72.3 % (E-sail,
    r_w = 10 um, 0.5 mm/s^2) and 45.2 % (solar sail, 10 g/m^2), decrease 37.5 %; three printed
    digits, tolerance half a unit of the last one.
  * MQJ, text on Fig. 12: crossovers a0 ~ 0.55 mm/s^2 (alpha_max = 20 deg) and ~1.6 mm/s^2
    (30 deg), read off a plot against an optical sail whose coefficients the paper does not give:
    tolerance 0.05 and 0.1 mm/s^2.
  * docs/method.md, section 10: ideal-sail Earth-Mars and Earth-Venus, direct and indirect to <= 1e-4 relative.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from esail_ocp import Rendezvous, Sail, solve, solve_indirect
from esail_ocp.cli import main
from esail_ocp.direct.refine import refine
from esail_ocp.indirect.pmp import pmp_system
from esail_ocp.models.by_name import make_sail
from esail_ocp.models.solar_sail import IDEAL_OPTICS, JPL_SQUARE_SAIL, SailOptics, SolarSail, solar_payload_fraction
from esail_ocp.options import RefineOptions, SolveOptions
from esail_ocp.studies.propulsion import CrossoverSearch, crossover_acceleration, payload_comparison

ALPHA = np.radians(np.linspace(-89.0, 89.0, 37))


def _normal_transverse(sail: SolarSail, a):
    """(F_n, F_t) / (P A) of thrust_shape at cone angle a, back in the sail's own frame."""
    g_r, g_t = sail.thrust_shape([np.cos(a), np.sin(a)])
    total = sum(sail.optics.coefficients)
    # n = (cos a, sin a); t = the in-plane direction of the Sun line's projection, (sin a, -cos a)
    return total * (g_r * np.cos(a) + g_t * np.sin(a)), total * (g_r * np.sin(a) - g_t * np.cos(a))


def test_ideal_sail_is_two_p_a_cos_squared_along_the_normal():
    sail = SolarSail(1.0)
    assert IDEAL_OPTICS.coefficients == (0.0, 2.0, 0.0)
    g_r, g_t = sail.thrust_shape([np.cos(ALPHA), np.sin(ALPHA)])
    np.testing.assert_allclose(g_r, np.cos(ALPHA) ** 3, atol=1e-12)
    np.testing.assert_allclose(g_t, np.cos(ALPHA) ** 2 * np.sin(ALPHA), atol=1e-12)


def test_optical_model_is_mcinnes_with_the_jpl_coefficients():
    o = JPL_SQUARE_SAIL
    assert (
        o.reflectivity,
        o.specularity,
        o.emissivity_front,
        o.emissivity_back,
        o.nonlambertian_front,
        o.nonlambertian_back,
    ) == (0.88, 0.94, 0.05, 0.55, 0.79, 0.55)
    sail = SolarSail(1.0, optics=o)
    r, s, e_f, e_b, B_f, B_b = 0.88, 0.94, 0.05, 0.55, 0.79, 0.55
    c = np.cos(ALPHA)
    f_n = (1 + r * s) * c**2 + B_f * (1 - s) * r * c + (1 - r) * (e_f * B_f - e_b * B_b) / (e_f + e_b) * c
    f_t = (1 - r * s) * c * np.sin(ALPHA)
    ours_n, ours_t = _normal_transverse(sail, ALPHA)
    np.testing.assert_allclose(ours_n, f_n, atol=1e-12)
    np.testing.assert_allclose(ours_t, f_t, atol=1e-12)
    # the characteristic acceleration is the acceleration at alpha = 0 (MQJ, text on Fig. 12)
    assert math.hypot(*sail.thrust_shape([1.0, 0.0])) == pytest.approx(1.0, abs=1e-12)


def test_largest_circumferential_thrust_of_an_ideal_sail():
    assert SolarSail(1.0).guess_angle() == pytest.approx(math.atan(1 / math.sqrt(2)), abs=2e-3)  # a 2001-point grid
    assert SolarSail(1.0, alpha_max_deg=20.0).guess_angle() == pytest.approx(math.radians(20.0), abs=1e-12)


@pytest.mark.parametrize("optics", [IDEAL_OPTICS, JPL_SQUARE_SAIL], ids=["ideal", "optical"])
def test_control_law_maximises_the_primer_projection(optics):
    """The indirect solver's sail angle maximises h = lambda_v . g(alpha) over [-90, 90] deg: no
    attitude on a fine grid, polished by a bounded search around its best point, does better
    (to 1e-12 in h). With the primer turned far enough sunward the optical sail's best attitude
    is edge-on (h = 0)."""
    sail = SolarSail(1.0, optics=optics)
    system = pmp_system(sail)
    grid = np.linspace(-math.pi / 2, math.pi / 2, 20001)

    def h(a, lam):
        g = sail.thrust_shape([np.cos(a), np.sin(a)])
        return lam[2] * g[0] + lam[3] * g[1]

    rng = np.random.default_rng(7)
    for phi in np.concatenate([rng.uniform(-math.pi, math.pi, 60), [0.0, math.pi / 2, -math.pi / 2, 2.9]]):
        lam = np.array([0.0, 0.0, math.cos(phi), math.sin(phi)])
        alpha, tau, value = system.control(lam)
        k = int(np.argmax(h(grid, lam)))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        best = minimize_scalar(lambda a: -h(a, lam), bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        assert h(alpha, lam) >= -best.fun - 1e-12, phi
        if tau == 1.0:
            assert value == pytest.approx(h(alpha, lam), abs=1e-12)
        else:  # feathered: no attitude pushes along the primer (the switching function is negative)
            assert optics is JPL_SQUARE_SAIL and value <= 0.0 and abs(h(alpha, lam)) <= 1e-12
    lam = np.array([0.0, 0.0, 0.0, 1.0])  # a transverse primer: 35.26 deg for the ideal sail
    if optics is IDEAL_OPTICS:
        assert system.control(lam)[0] == pytest.approx(math.atan(1 / math.sqrt(2)), abs=1e-9)
    else:  # sunward primer, phi = 166 deg: every attitude but edge-on pushes against it
        lam = np.array([0.0, 0.0, math.cos(2.9), math.sin(2.9)])
        alpha, tau, value = system.control(lam)
        assert abs(alpha) == pytest.approx(math.pi / 2, abs=1e-12) and tau == 0.0 and value < 0.0


def test_payload_fractions_as_printed():
    p = payload_comparison()  # MQJ: 0.5 mm/s^2, r_w = 10 um, 10 g/m^2
    assert p.esail_payload_fraction == pytest.approx(0.723, abs=5e-4)
    assert p.solar_payload_fraction == pytest.approx(0.452, abs=5e-4)
    assert p.relative_decrease == pytest.approx(0.375, abs=5e-4)
    assert solar_payload_fraction(1.0, 10.0) < p.solar_payload_fraction  # a faster sail carries less
    assert len(p.to_dataframe()) == 1


@pytest.mark.parametrize(
    "optics, target",
    [
        pytest.param(IDEAL_OPTICS, "mars", id="ideal-mars"),
        pytest.param(IDEAL_OPTICS, "venus", id="ideal-venus"),
        pytest.param(JPL_SQUARE_SAIL, "mars", id="optical-mars"),
        # about a quarter of a minute (the other three take a few seconds): the optical sail is checked on Mars by default
        pytest.param(JPL_SQUARE_SAIL, "venus", id="optical-venus", marks=pytest.mark.slow),
    ],
)
def test_direct_and_indirect_agree(optics, target):
    """Ideal-sail minimum-time rendezvous, direct and indirect to <= 1e-4 (docs/method.md, section 10; the optical
    sail too, to Venus under -m slow), the sail normal a unit vector within its cone."""
    mission, sail = Rendezvous.to_target(target), SolarSail(0.5, optics=optics)
    direct = solve(mission, sail)
    assert direct.success, direct.message
    indirect = solve_indirect(mission, sail, direct)
    assert indirect.success, indirect.message
    assert abs(direct.tf_days - indirect.tf_days) <= 1e-4 * indirect.tf_days
    np.testing.assert_allclose(np.hypot(direct.u[0], direct.u[1]), 1.0, atol=1e-6)
    assert direct.u[0].min() >= -1e-8  # never facing away from the Sun
    assert not direct.coast_arcs_days and not indirect.coast_arcs_days  # a sail cannot switch off
    assert direct.verification.final_state_error <= 1e-6
    assert np.max(np.abs(indirect.hamiltonian - 1.0)) <= 1e-8


@pytest.mark.parametrize("a0", [3.0, pytest.param(1.5, marks=pytest.mark.slow)])
def test_feathered_arc_of_an_optical_sail(a0):
    """Earth-Mars at 3 mm/s^2 (1.5 mm/s^2 under -m slow: its several first guesses take twice as
    long): the optical sail turns edge-on (no thrust) for a while, where no
    attitude pushes along the primer; the indirect solver treats it as a coast arc, and the
    direct solution flies alpha = -90 deg there. The 1e-4 direct-indirect criterion (docs/method.md, section 10)."""
    mission, sail = Rendezvous.to_target("mars"), SolarSail(a0, optics=JPL_SQUARE_SAIL)
    direct = solve(mission, sail)
    indirect = solve_indirect(mission, sail, direct)
    assert indirect.success, indirect.message
    assert abs(direct.tf_days - indirect.tf_days) <= 1e-4 * indirect.tf_days
    assert len(indirect.coast_arcs_days) == 1
    start, end = indirect.coast_arcs_days[0]
    inside = (direct.t_days > start + 2.0) & (direct.t_days < end - 2.0)
    assert inside.sum() >= 3  # a feathered arc longer than the 2-day margins, seen on the direct mesh
    assert np.all(np.abs(np.degrees(direct.alpha[inside])) > 89.0)


def test_a_bounded_cone_is_respected():
    mission, sail = Rendezvous.to_target("venus"), SolarSail(0.5, alpha_max_deg=20.0)
    direct = solve(mission, sail)
    assert direct.success
    assert np.max(np.abs(np.degrees(direct.alpha))) <= 20.0 + 1e-6
    indirect = solve_indirect(mission, sail, direct)
    assert indirect.success and abs(direct.tf_days - indirect.tf_days) <= 1e-4 * indirect.tf_days


@pytest.mark.slow
def test_crossover_at_20_deg(tmp_path):
    """MQJ Fig. 12: beyond ~0.55 mm/s^2 the optical solar sail beats the E-sail at alpha_max = 20 deg.
    Slow: the same crossover, against the same reading, is found by the always-run
    tests/test_figures.py::test_sweep_figures_on_a_coarse_grid[fig12]; this one adds the signs of
    the difference on each side."""
    # Brent to 1e-2 mm/s^2, five times inside the 0.05 read off the plot: one evaluation (an E-sail
    # and four solar-sail solves) fewer than 5e-3
    c = crossover_acceleration(
        Rendezvous.to_target("mars"), 20.0, search=CrossoverSearch(bracket_mm_s2=(0.45, 0.65), xtol_mm_s2=1e-2)
    )
    assert c.a0_mm_s2 == pytest.approx(0.55, abs=0.05), c.message
    table = c.to_dataframe()
    below, above = table[table["a0_mm_s2"] < c.a0_mm_s2], table[table["a0_mm_s2"] > c.a0_mm_s2]
    assert (below["difference_days"] < 0).all() and (above["difference_days"] > 0).all()


def test_crossover_takes_known_ends_without_solving_them():
    """Bracket ends already solved (a sweep's, as tests/test_figures.py's Fig. 12 passes them) are
    not solved again: with both ends known and of one sign (made-up flight times, the E-sail faster
    at both), the answer comes from them alone, without a solve."""
    mars = Rendezvous.to_target("mars")
    c = crossover_acceleration(
        mars, 20.0, search=CrossoverSearch(bracket_mm_s2=(0.5, 0.6), known={0.5: (500.0, 600.0), 0.6: (450.0, 550.0)})
    )
    assert c.a0_mm_s2 is None and "the E-sail is faster at both ends" in c.message
    assert [e[0] for e in c.evaluations] == [0.5, 0.6]
    with pytest.raises(ValueError, match="known"):
        crossover_acceleration(mars, 20.0, search=CrossoverSearch(known={0.5: (math.nan, 600.0)}))
    with pytest.raises(ValueError, match="known"):
        crossover_acceleration(mars, 20.0, search=CrossoverSearch(known={0.5: 600.0}))


@pytest.mark.slow
def test_crossover_at_30_deg():
    c = crossover_acceleration(
        Rendezvous.to_target("mars"), 30.0, search=CrossoverSearch(bracket_mm_s2=(1.2, 2.0), xtol_mm_s2=5e-3)
    )
    assert c.a0_mm_s2 == pytest.approx(1.6, abs=0.1), c.message


def test_min_time_keeps_the_fastest_start_and_flies_only_it_again(monkeypatch):
    """Ideal sail, Earth-Mars at 1.6 mm/s^2, where local optima with feathered arcs exist: the
    minimum time cannot exceed that at 1.5 mm/s^2 (the relaxed control set, whose optimum is the
    sail's, grows with a_c), checked to 1e-6. Each solve tries several starts and a relaxed problem
    first; the re-simulation runs once, on the solution returned, and travels with it."""
    from esail_ocp.direct import solver  # where solve() looks the re-simulation up

    flown = []
    original = solver.resimulate
    monkeypatch.setattr(solver, "resimulate", lambda solution, **kw: flown.append(solution) or original(solution, **kw))
    mission = Rendezvous.to_target("mars")
    solutions = [solve(mission, SolarSail(a0)) for a0 in (1.5, 1.6)]
    assert solutions[1].tf_days <= solutions[0].tf_days * (1 + 1e-6)
    assert len(flown) == 2
    for solution, flight in zip(solutions, flown):
        assert solution.success and solution.timings["starts"] > 1
        assert flight.x is solution.x and solution.verification.x_direct is solution.x
        assert solution.timings["resimulation_s"] > 0.0


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="alpha_max_deg"):
        SolarSail(0.5, 95.0)
    with pytest.raises(ValueError, match="a0_mm_s2"):
        SolarSail(-0.5)
    with pytest.raises(ValueError, match="reflectivity"):
        SailOptics(1.2, 1.0, 0.0, 0.0, 0.5, 0.5)
    with pytest.raises(ValueError, match="emissivity"):
        SailOptics(0.5, 1.0, 0.0, 0.0, 0.5, 0.5)
    with pytest.raises(ValueError, match="optics"):
        SolarSail(0.5, optics="aluminium")
    with pytest.raises(ValueError, match="propulsion"):
        make_sail("ion", 0.5, 20.0)
    with pytest.raises(ValueError, match="bracket"):
        crossover_acceleration(Rendezvous.to_target("mars"), 20.0, search=CrossoverSearch(bracket_mm_s2=(0.6, 0.5)))
    with pytest.raises(ValueError, match="Rendezvous"):
        crossover_acceleration("mars", 20.0)
    with pytest.raises(ValueError, match="esail_alpha_max_deg"):
        crossover_acceleration(Rendezvous.to_target("mars"), 90.0)
    with pytest.raises(ValueError, match="sail_loading_g_m2"):
        solar_payload_fraction(0.5, 0.0)
    solution = solve(Rendezvous.to_target("venus"), SolarSail(0.5))
    with pytest.raises(ValueError, match="refine"):
        refine(solution)
    with pytest.raises(ValueError, match="refine"):
        solve(Rendezvous.to_target("venus"), SolarSail(0.5), SolveOptions(refine=RefineOptions()))


def test_command_line_propulsion(capsys):
    argv = ["rendezvous", "--target", "venus", "--propulsion", "solar-ideal", "--alpha-max-deg", "90", "--indirect", "--json"]
    assert main(argv) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["propulsion"] == "solar-ideal" and report["kappa"] == 2.0
    assert abs(report["relative_difference_tf"]) <= 1e-4
    assert main(["rendezvous", "--target", "venus", "--propulsion", "solar-optical", "--kappa", "1"]) == 2
    assert main(["rendezvous", "--target", "venus", "--propulsion", "solar-ideal", "--refine"]) == 2
    assert main(["rendezvous", "--target", "venus", "--propulsion", "solar-ideal", "--alpha-max-deg", "95"]) == 2
    assert "kappa" in capsys.readouterr().err
    esail = make_sail("esail", 0.5, 20.0)
    assert isinstance(esail, Sail) and esail.can_coast


@pytest.mark.parametrize("optics", [IDEAL_OPTICS, JPL_SQUARE_SAIL], ids=["ideal", "optical"])
@pytest.mark.parametrize(
    "mission",
    [
        # the distance mission's indirect solve takes about a quarter of a minute per sail: under -m slow
        pytest.param("distance_1.524", marks=pytest.mark.slow),
        "resonance_3:2",
    ],
)
def test_parking_orbit_missions_with_a_solar_sail(mission, optics):
    """The minimum-time missions of the third paper flown by a solar sail, direct and
    indirect to <= 1e-4 (docs/method.md, section 10): a given distance (1.524 AU) and the 3:2 resonance from 1 AU."""
    from esail_ocp.missions import DistanceMission, ResonanceMission

    mission = {"distance_1.524": DistanceMission(1.524), "resonance_3:2": ResonanceMission(1.5)}[mission]
    sail = SolarSail(1.0, optics=optics)
    direct = solve(mission, sail)
    assert direct.success, direct.message
    indirect = solve_indirect(mission, sail, direct)
    assert indirect.success, indirect.message
    assert abs(direct.tf_days - indirect.tf_days) <= 1e-4 * indirect.tf_days


@pytest.mark.parametrize("optics", [IDEAL_OPTICS, JPL_SQUARE_SAIL], ids=["ideal", "optical"])
def test_escape_at_one_mm_s2_is_not_claimed_impossible(optics):
    """Escape at 1 mm/s^2: the first guess does not get there; said so, not claimed impossible."""
    from esail_ocp.missions import EscapeMission

    escape = solve(EscapeMission(), SolarSail(1.0, optics=optics))
    assert escape.status == "unreachable" and "not a proof" in escape.hint + escape.message


def test_escape_with_an_ideal_sail():
    """Escape from 1 AU at 2 mm/s^2 (beta = 0.34), direct and indirect to <= 1e-4 (docs/method.md, section 10)."""
    from esail_ocp.missions import EscapeMission

    sail = SolarSail(2.0)
    direct = solve(EscapeMission(), sail)
    assert direct.success, direct.message
    indirect = solve_indirect(EscapeMission(), sail, direct)
    assert indirect.success and abs(direct.tf_days - indirect.tf_days) <= 1e-4 * indirect.tf_days


def test_sweep_over_propulsion(tmp_path, capsys):
    """A sweep grid may name the propulsion; the rows say which (MQJ 2008: 327 days E-sail, Venus)."""
    out = tmp_path / "sweep.csv"
    argv = [
        "sweep",
        "--target",
        "venus",
        "--propulsion",
        "esail",
        "solar-ideal",
        "--a0-mm-s2",
        "0.5",
        "--backend",
        "serial",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    import pandas as pd

    table = pd.read_csv(out)
    assert list(table["propulsion"]) == ["esail", "solar-ideal"]
    assert table["tf_days"].iloc[0] == pytest.approx(327.0, abs=1.0)
    assert main(["sweep", "--propulsion", "solar-optical", "--kappa", "1"]) == 2
