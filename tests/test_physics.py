"""E-sail physics against the printed values of its two sources.

J&S = Janhunen & Sandroos 2007 (Ann. Geophys. 25); MQJ = Mengali, Quarta & Janhunen 2008.
Constants are CODATA here; where a printed number differs from ours, the reason is stated next
to the test (found by recomputing the paper's own arithmetic).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, solve
from esail_ocp.models import design as D
from esail_ocp.models import mass_budget as M
from esail_ocp.models import physics as P

WIND = P.SolarWind()  # n = 7.3 cm^-3, T_e = 12 eV, v = 400 km/s (J&S Fig. 1, MQJ Eqs. 2-3)
N0 = WIND.density_m3()


def test_solar_wind_defaults_and_scaling():
    assert (WIND.n_cm3, WIND.te_ev, WIND.v_km_s) == (7.3, 12.0, 400.0)
    # MQJ Eqs. (2)-(3): n ~ r^-2, T_e ~ r^(-1/3)
    assert WIND.density_m3(2.0) == pytest.approx(7.3e6 / 4, rel=1e-15)
    assert WIND.temperature_ev(8.0) == pytest.approx(6.0, rel=1e-15)
    # J&S Sect. 1: the solar-wind dynamic pressure is "about 2 nPa"; ours 1.95 nPa
    assert WIND.dynamic_pressure_pa == pytest.approx(2e-9, rel=0.05)


def test_force_per_length_at_15_kv():
    """J&S abstract: (5 +- 1) x 10^-8 N/m at 15 kV, r_w = 10 um, average 1 AU conditions."""
    force = P.force_per_length_n_m(15e3, N0, 12.0, 4e5, 10e-6)
    assert 4e-8 <= force <= 6e-8  # Eq. (8) gives 5.75e-8
    # MQJ Eq. (1) is J&S Eq. (8) with r0 = 2 Debye lengths written out (6.18 = 2 K)
    lam_d = math.sqrt(P.EPS0 * 12.0 * P.E / (N0 * P.E**2))
    arg = P.M_P * 4e5**2 / (P.E * 15e3) * math.log(2.0 / 10e-6 * lam_d)
    eq1 = 6.18 * P.M_P * 4e5**2 * math.sqrt(N0 * P.EPS0 * 12.0 * P.E) / (P.E * math.sqrt(math.exp(arg) - 1))
    assert force == pytest.approx(eq1, rel=1e-12)


def test_potential_profile_and_sheath():
    r0 = P.sheath_radius_m(N0, 12.0)
    # J&S Sect. 5 quote r0 = 20 m; Eq. (3) with CODATA constants gives 19.06 m (they round; a
    # fit to their PIC potential, Fig. 4, gave 19.97 m): 5 % tolerance.
    assert r0 == pytest.approx(20.0, rel=0.05)
    # Eq. (2): V(r_w) = V0, and V ~ 1/r^2 far away
    assert P.potential_v(10e-6, 15e3, r0, 10e-6) == pytest.approx(15e3, rel=1e-12)
    far = P.potential_v(np.array([1e3, 2e3]), 15e3, r0, 10e-6)
    assert far[0] / far[1] == pytest.approx(4.0, rel=1e-3)


def test_oml_current_and_gun_power():
    """MQJ after Eq. (13): 1.96 nA/m at 20 kV for r_w = 10 um (J&S Eq. 9); x k_t = 4.3 x 1550 km
    = 13 mA; x 20 kV / 90 % = about 290 W."""
    current = P.oml_current_per_length_a_m(20e3, N0, 10e-6)
    assert current == pytest.approx(1.96e-9, abs=0.005e-9)  # printed to 3 digits
    total = 4.3 * current * 1550e3
    assert total == pytest.approx(13e-3, abs=0.5e-3)  # printed to 2 digits
    assert M.gun_power_w(20e3, 10e-6, 1550e3) == pytest.approx(290.0, abs=5.0)  # "about 290 W"


def test_effective_radius_and_heating_time():
    """J&S Appendix A: 0.3 mm for a double wire, r_w = 10 um, h = 1 cm (A7 gives 0.316 mm);
    Eq. (13): tau ~ 0.03 s / eta, 3 s for eta = 0.01 (J&S use r0 = 20 m, V0 = 15 kV)."""
    assert P.effective_radius_m(10e-6, 0.01, 2) == pytest.approx(0.3e-3, rel=0.06)
    assert P.effective_radius_m(10e-6, 0.01, 1) == pytest.approx(10e-6, rel=1e-15)
    assert P.heating_doubling_time_s(15e3, 10e-6, 20.0, 1.0) == pytest.approx(0.03, rel=0.01)
    assert P.heating_doubling_time_s(15e3, 10e-6, 20.0, 0.01) == pytest.approx(3.0, rel=0.01)
    # Eq. (13) is T_e (dN/dz) / (eta V0 dI/dz) with Eqs. (9) and (12): both forms agree
    wind_20m = 20.0  # r0 that J&S use; pick n so that Eq. (3) gives it exactly
    n = P.EPS0 * 12.0 * P.E / (P.E**2 * (wind_20m / 2) ** 2)
    ratio = (
        12.0
        * P.E
        * P.trapped_electrons_per_length(15e3, n, 12.0, 10e-6)
        / (0.01 * 15e3 * P.oml_current_per_length_a_m(15e3, n, 10e-6))
    )
    assert ratio == pytest.approx(P.heating_doubling_time_s(15e3, 10e-6, 20.0, 0.01), rel=1e-12)


def test_section_6_budget():
    """J&S Sect. 6 (12 kV, r_w = 10 um, rho_w = 4000 kg/m^3, 1190 W / 287 kg body).

    The body and wire masses per length reproduce (4.4 and 1.26 mg/m). a0 = 8.4 mm/s^2 and
    v_f = 119 km/s reproduce only with J&S's rounded sheath radius r0 = 20 m (Eq. 3 gives
    19.06 m and hence 7.99 mm/s^2 and 116 km/s): we test both, citing the cause.
    """
    b = M.wire_budget(12e3, 10e-6)
    assert b.body_mass_per_length_kg_m == pytest.approx(4.4e-6, abs=0.05e-6)  # Eq. (17)
    assert b.wire_mass_per_length_kg_m == pytest.approx(1.26e-6, abs=0.005e-6)  # Eq. (18)
    # Eq. (19) with Eq. (3)'s r0 = 19.06 m: 7.99 mm/s^2 (recomputed by hand from Eqs. 3, 8, 17-19
    # with CODATA constants, independently of this package)
    assert b.a0_m_s2 == pytest.approx(7.99e-3, abs=0.01e-3)
    b20 = M.wire_budget(12e3, 10e-6, r0_m=20.0)
    assert b20.a0_m_s2 == pytest.approx(8.4e-3, abs=0.05e-3)  # printed 8.4 (ours 8.35)
    assert b20.final_speed_m_s() == pytest.approx(119e3, abs=0.5e3)  # Eq. (15)
    # equal payload mass halves a0: 4.2 mm/s^2 and 82 km/s (ours 4.18 and 81.3; from the
    # printed 4.2 mm/s^2 exactly, Eq. (15) gives 81.6 km/s)
    assert b20.a0_m_s2 / 2 == pytest.approx(4.2e-3, abs=0.05e-3)
    assert b20.final_speed_m_s(payload_ratio=1.0) == pytest.approx(82e3, abs=1e3)
    assert P.asymptotic_speed_m_s(4.2e-3, 7 / 6, 1.496e11, 5.93e-3) == pytest.approx(81.6e3, abs=0.1e3)
    # with J&S's 0.6 correction on the force: 60 km/s
    b06 = M.wire_budget(12e3, 10e-6, k_force=0.6 * P.K_FORCE, r0_m=20.0)
    assert b06.final_speed_m_s(payload_ratio=1.0) == pytest.approx(60e3, abs=1e3)
    # "2100 km and 2.6 kg of wire": the wire mass is consistent (2100 km x 1.2566 mg/m = 2.64 kg)
    assert 2100e3 * b.wire_mass_per_length_kg_m == pytest.approx(2.6, abs=0.05)
    # but 2100 km does not follow from the 30 kg sail of the same paragraph: 30 kg over
    # 5.655 mg/m (4.398 + 1.257, Eqs. 17-18) is 5300 km, recomputed by hand. The paper's figure is
    # inconsistent with its own budget; we document ours rather than match it.
    assert b.wire_length_m(30.0) == pytest.approx(5305e3, rel=1e-3)


def test_escape_condition_is_stricter_than_printed():
    """J&S Appendix C: Eq. (15) is real for a0 > g0/12, but the energy integral (C3) turns the
    sail back unless a0 > 0.2274 g0 for kappa = 7/6 (checked by J&S's own C3; see physics.py)."""
    g0 = 5.93e-3
    with pytest.raises(ValueError, match="turns back"):
        P.asymptotic_speed_m_s(0.225 * g0, 7 / 6, 1.496e11, g0)
    assert P.asymptotic_speed_m_s(0.23 * g0, 7 / 6, 1.496e11, g0) > 0


def test_seven_sixths_law_within_4_percent():
    """MQJ Fig. 2b: for r_w = 10 um, V = 12 kV, Eq. (4) matches Eq. (1) within 4 % from Venus to Mars."""
    r = np.linspace(0.723332, 1.52368, 200)
    exact = P.force_per_length_at(r, 12e3, 10e-6) / P.force_per_length_at(1.0, 12e3, 10e-6)
    assert np.max(np.abs(r ** (-7 / 6) / exact - 1)) <= 0.04
    law = P.FullPhysicsLaw(12e3, 10e-6)
    np.testing.assert_allclose(law.ratio(r), exact, rtol=1e-12)  # the closed form used by solvers


@pytest.mark.parametrize("rw_um", [5.0, 10.0, 15.0, 20.0, 25.0, 30.0])
def test_optimal_voltage_and_acceleration_fits(rw_um):
    """MQJ Eq. (11): the quadratic fit is within 1.5 % of V*(r_w) on [5, 30] um; Eq. (12): the
    rational fit of the optimal acceleration ("accurately approximated"; we allow 1 %)."""
    v_star = M.optimal_voltage_v(rw_um * 1e-6)
    assert v_star == pytest.approx(M.optimal_voltage_fit_v(rw_um), rel=0.015)
    a_star = M.acceleration_1au_m_s2(v_star, rw_um * 1e-6, 0.0)
    assert a_star == pytest.approx(M.optimal_acceleration_fit_m_s2(rw_um, 0.0), rel=0.01)
    # and V* is a maximum of Eq. (10)
    for factor in (0.97, 1.03):
        assert M.acceleration_1au_m_s2(factor * v_star, rw_um * 1e-6, 0.0) < a_star


def test_payload_fraction_and_tether_length_example():
    """MQJ: r_w = 10 um and a0 = 0.5 mm/s^2 give eta ~ 72.3 % (Eq. 12); m_pay = 100 kg at that eta
    needs 1550 km of tether, 15.5 km for each of 100 tethers (Eq. 13)."""
    eta = 1.0 - 0.5e-3 / M.optimal_acceleration_fit_m_s2(10.0, 0.0)
    assert eta == pytest.approx(0.723, abs=0.0005)
    design = D.SailDesign(10.0, "optimal", payload_fraction=0.723, payload_kg=100.0, tethers=100)
    out = design.summary()
    assert out["a0_mm_s2"] == pytest.approx(0.5, abs=0.002)
    assert out["total_tether_length_km"] == pytest.approx(1550.0, rel=0.01)  # printed to 3 digits
    assert out["tether_length_each_km"] == pytest.approx(15.5, rel=0.01)
    # the inverse: payload mass and length given, eta recovered
    back = D.SailDesign(10.0, "optimal", payload_kg=100.0, tether_length_km=out["total_tether_length_km"])
    assert back.eta == pytest.approx(0.723, rel=1e-9)


def test_voltage_arrays():
    """Eq. (8) over an array of voltages (J&S Fig. 1) equals the scalar evaluations."""
    v = np.array([5e3, 15e3, 30e3])
    arr = P.force_per_length_n_m(v, N0, 12.0, 4e5, 10e-6)
    np.testing.assert_allclose(arr, [P.force_per_length_n_m(x, N0, 12.0, 4e5, 10e-6) for x in v], rtol=1e-15)
    assert np.all(np.diff(arr) > 0)  # J&S Fig. 1: the force grows with the voltage


def test_continuation_keeps_the_thrust_law():
    """A neighbour with another thrust law is refused (continuation moves a0 and alpha_max only)."""
    from esail_ocp import solve_indirect

    mission = Rendezvous.to_target("mars")
    plain = Sail(1.26, 30.0)
    neighbour = solve_indirect(mission, plain, solve(mission, plain))
    full = D.SailDesign(10.0, "optimal", payload_fraction=0.3).sail(30.0, full_physics=True)
    with pytest.raises(ValueError, match="thrust law"):
        solve_indirect(mission, full, solve(mission, full), neighbour=neighbour)


def test_full_physics_law_drives_the_indirect_solver_too():
    """The same Sail(law=...) goes through CasADi's AD in the indirect solver: direct and
    indirect agree (to 1e-4, docs/method.md, section 10) with the full-physics law as with the 7/6 law."""
    from esail_ocp import solve_indirect

    sail = D.SailDesign(10.0, "optimal", payload_fraction=0.723).sail(20.0, full_physics=True)
    mission = Rendezvous.to_target("venus")
    direct = solve(mission, sail)
    indirect = solve_indirect(mission, sail, direct)
    assert indirect.success, indirect.attempts
    assert abs(indirect.tf_days - direct.tf_days) / direct.tf_days <= 1e-4


def test_design_gives_a_sail_and_full_physics_mission():
    design = D.SailDesign(10.0, "optimal", payload_fraction=0.723)
    sail = design.sail(20.0)
    assert isinstance(sail, Sail) and sail.law is None and sail.a0_mm_s2 == pytest.approx(design.a0_mm_s2)
    full = design.sail(20.0, full_physics=True)
    mars = Rendezvous.to_target("mars")
    a, b = solve(mars, sail), solve(mars, full)
    assert a.success and b.success
    # Eq. (1) falls off faster than (1/r)^(7/6) beyond 1 AU (Fig. 2b): the full-physics transfer
    # to Mars is slower, by less than the 4 % the thrust laws differ
    assert a.tf_days < b.tf_days < 1.04 * a.tf_days


@pytest.mark.parametrize(
    "call",
    [
        lambda: P.SolarWind(n_cm3=0.0),
        lambda: P.SolarWind(te_ev=-1.0),
        lambda: P.SolarWind(v_km_s=math.nan),
        lambda: P.force_per_length_n_m(15e3, -1.0, 12.0, 4e5, 10e-6),
        lambda: P.force_per_length_n_m(0.0, N0, 12.0, 4e5, 10e-6),
        lambda: P.force_per_length_n_m(15e3, N0, 12.0, 4e5, 0.0),
        lambda: P.force_per_length_n_m(15e3, N0, 12.0, 4e5, 50.0),  # wire thicker than the sheath
        lambda: P.oml_current_per_length_a_m(20e3, N0, math.inf),
        lambda: P.effective_radius_m(10e-6, 0.01, 0),
        lambda: P.heating_doubling_time_s(15e3, 10e-6, 20.0, 0.0),
        lambda: M.tether_length_m(-100.0, 0.7, 1e-4),
        lambda: D.SailDesign(-10.0, payload_fraction=0.5),
        lambda: D.SailDesign(10.0, voltage_kv=0.0, payload_fraction=0.5),
        lambda: D.SailDesign(10.0, payload_fraction=1.0),
        lambda: D.SailDesign(10.0, payload_kg=100.0),  # neither eta nor the length
        lambda: D.SailDesign(10.0, payload_kg=0.0, tether_length_km=100.0),
        lambda: M.WireBudget(1, 1, 1, 1).final_speed_m_s(payload_ratio=-1.0),
        lambda: P.force_per_length_n_m(np.array([15e3, -1.0]), N0, 12.0, 4e5, 10e-6),  # one bad entry
        lambda: P.force_per_length_n_m(15e3, np.array([N0, np.nan]), 12.0, 4e5, 10e-6),
        lambda: P.force_per_length_n_m(20.0, N0, 12.0, 4e5, 10e-6),  # 20 V: exp() would overflow, force 0
        lambda: P.FullPhysicsLaw(30.0, 10e-6),
        lambda: D.SailDesign(10.0, payload_fraction=0.0, payload_kg=100.0),  # no payload fits
        lambda: D.SailDesign(10.0, payload_kg=1e6, tether_length_km=1e-9),  # eta rounds to 1
        lambda: D.SailDesign(10.0, payload_kg=1e300, tether_length_km=1e-300),
        lambda: D.SailDesign(10.0, mass=M.MassModel(beta_kg_w=1e-6), payload_fraction=0.5),  # V* would sit on the search bound
        lambda: D.SailDesign(10.0, payload_fraction=0.5, wind=None),
        lambda: M.optimal_voltage_v(10e-6, wind=P.SolarWind(n_cm3=1e-30)),
        lambda: M.MassModel(rho_w_kg_m3=-1.0),
        lambda: D.SailDesign(10.0, payload_fraction=0.5, mass=None),
    ],
)
def test_bad_physical_inputs_raise(call):
    with pytest.raises(ValueError, match="out of range|must"):
        call()


def test_cli_design_json(capsys):
    """esail-ocp design: MQJ's example (r_w = 10 um, V*, eta = 72.3 %, m_pay = 100 kg) gives
    a0 = 0.5 mm/s^2 and 1550 km of tether (Eqs. 10-13); V* within 1.5 % of the Eq. (11) fit."""
    from esail_ocp.cli import main

    assert (
        main(
            [
                "design",
                "--wire-radius-um",
                "10",
                "--voltage-kv",
                "optimal",
                "--payload-fraction",
                "0.723",
                "--payload-kg",
                "100",
                "--json",
            ]
        )
        == 0
    )
    out = __import__("json").loads(capsys.readouterr().out)
    for key in ("a0_mm_s2", "voltage_kv", "force_per_length_nN_m", "total_tether_length_km", "power_w"):
        assert out[key] is not None and math.isfinite(out[key])
    assert out["a0_mm_s2"] == pytest.approx(0.5, abs=0.002)
    assert out["total_tether_length_km"] == pytest.approx(1550.0, rel=0.01)
    assert out["voltage_kv"] == pytest.approx(11.855, rel=0.015)
    # the wire density by its flag and by the former one: MQJ's 4000 kg/m^3 is the default; a
    # denser wire makes the tether heavier and the sail slower (Eqs. 7 and 10)
    base = ["design", "--wire-radius-um", "10", "--payload-fraction", "0.723", "--json"]
    a0 = {}
    for flags in (["--rho-w-kg-m3", "4000"], ["--rho-w", "4000"], ["--rho-w-kg-m3", "8000"]):
        assert main(base + flags) == 0
        a0[tuple(flags)] = __import__("json").loads(capsys.readouterr().out)["a0_mm_s2"]
    assert a0[("--rho-w-kg-m3", "4000")] == a0[("--rho-w", "4000")] == pytest.approx(out["a0_mm_s2"], rel=1e-12)
    assert a0[("--rho-w-kg-m3", "8000")] < a0[("--rho-w-kg-m3", "4000")]


def test_cli_design_power_estimate_and_mission(capsys):
    """MQJ's power estimate (20 kV over 1550 km of k_t = 4.3 tether: 13 mA, about 290 W), and a
    rendezvous flown with the designed sail."""
    from esail_ocp.cli import main

    assert (
        main(
            [
                "design",
                "--wire-radius-um",
                "10",
                "--voltage-kv",
                "20",
                "--payload-kg",
                "100",
                "--tether-length-km",
                "1550",
                "--target",
                "mars",
                "--json",
            ]
        )
        == 0
    )
    out = __import__("json").loads(capsys.readouterr().out)
    assert out["current_ma"] == pytest.approx(13.0, abs=0.5)
    assert out["power_w"] == pytest.approx(290.0, abs=5.0)
    assert out["rendezvous"]["status"] == "optimal" and out["rendezvous"]["a0_mm_s2"] == pytest.approx(out["a0_mm_s2"])
    # the same design under the attitude model (Huo et al. 2018; a_c the design's a0): its set of
    # accelerations lies inside the 20-deg cone's, so it cannot be faster
    argv = ["design", "--wire-radius-um", "10", "--voltage-kv", "20", "--payload-kg", "100", "--tether-length-km", "1550"]
    assert main([*argv, "--target", "mars", "--propulsion", "esail-huo", "--pitch-max-deg", "45", "--json"]) == 0
    huo = __import__("json").loads(capsys.readouterr().out)["rendezvous"]
    assert huo["status"] == "optimal" and huo["propulsion"] == "esail-huo" and huo["alpha_max_deg"] is None
    assert huo["a0_mm_s2"] == pytest.approx(out["a0_mm_s2"]) and huo["tf_days"] > out["rendezvous"]["tf_days"]


@pytest.mark.parametrize(
    "argv",
    [
        ["design", "--wire-radius-um", "10", "--payload-fraction", "0.5", "--full-physics"],  # needs --target
        ["design", "--wire-radius-um", "10", "--payload-kg", "1e300", "--tether-length-km", "1e-300", "--json"],
        ["design", "--wire-radius-um", "10", "--payload-fraction", "0.5", "--voltage-kv", "0.02"],
        ["design", "--wire-radius-um", "-1", "--payload-fraction", "0.5"],
        ["design", "--wire-radius-um", "10", "--voltage-kv", "abc", "--payload-fraction", "0.5"],
        ["design", "--wire-radius-um", "10", "--payload-kg", "100"],
        ["design", "--wire-radius-um", "10", "--payload-fraction", "0.5", "--te-ev", "0"],
        ["design", "--wire-radius-um", "10", "--payload-fraction", "0.5", "--propulsion", "esail-huo"],  # needs --target
        ["design", "--wire-radius-um", "10", "--payload-fraction", "0.5", "--target", "mars", "--pitch-max-deg", "30"],
        [
            *["design", "--wire-radius-um", "10", "--payload-fraction", "0.5", "--target", "mars"],
            *["--propulsion", "esail-huo", "--alpha-max-deg", "20"],
        ],
    ],
)
def test_cli_design_bad_input(argv, capsys):
    from esail_ocp.cli import main

    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err


def test_cli_design_text_report(capsys):
    from esail_ocp.cli import main

    assert (
        main(
            [
                "design",
                "--wire-radius-um",
                "10",
                "--payload-fraction",
                "0.723",
                "--payload-kg",
                "100",
                "--target",
                "venus",
                "--full-physics",
            ]
        )
        == 0
    )
    lines = dict(ln.split(None, 1) for ln in capsys.readouterr().out.splitlines() if not ln.startswith("rendezvous"))
    assert float(lines["a0_mm_s2"]) == pytest.approx(0.5, abs=0.002)  # MQJ example, as above
    assert lines["power_w"].strip() != "-"
