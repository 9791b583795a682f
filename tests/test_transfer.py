"""Orbit-to-orbit transfers in three dimensions (esail_ocp.missions.transfer, esail_ocp.direct.transfer).

References: Mengali, Quarta & Janhunen 2008 for the coplanar Earth-Mars case (587 days at
0.5 mm/s^2, 20 deg), which the 3D model must reproduce; for inclined targets, where no published
value exists, the independent check is the indirect (Pontryagin) solution in the same state
model, with the departure anomaly's transversality condition lambda(0) . dx0/df0 = 0
(docs/method.md, section 16), to the package's direct-versus-indirect criterion of
docs/method.md, section 10 (1e-4 relative for a plain direct solve).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from esail_ocp import Rendezvous, Sail, solve, solve_indirect
from esail_ocp.direct.transfer import departure_longitude_deg, solve_transfer
from esail_ocp.missions.orbits import KeplerOrbit
from esail_ocp.missions.transfer import ONE_AU_CIRCLE, STATE_MODELS, OrbitTransfer

MARS_CIRCLE = KeplerOrbit(1.52368, 0.0, name="mars circle")  # Mengali et al. 2008's target radius
PLANE_10 = KeplerOrbit(1.0, 0.0, 10.0, name="1 AU circle at 10 deg")


@pytest.fixture(scope="module")
def coplanar_mars():
    mission = OrbitTransfer(MARS_CIRCLE, departure_anomaly_deg=0.0)
    direct = solve(mission, Sail(0.5, 20.0))
    return mission, direct, solve_indirect(direct)


def test_coplanar_3d_transfer_is_the_papers_earth_mars(coplanar_mars):
    """Mengali et al. 2008: 587 days (whole days: tolerance 1 day), one coast arc (Fig. 9); the 3D
    flight stays in the ecliptic (z = 0 to round-off: nothing pushes it out of the plane)."""
    _, direct, _ = coplanar_mars
    assert direct.success, direct.message
    assert direct.tf_days == pytest.approx(587.0, abs=1.0)
    assert len(direct.coast_arcs_days) == 1
    assert np.max(np.abs(direct.x[2])) < 1e-12 and np.max(np.abs(direct.u[2])) < 1e-9
    # the re-simulated arrival meets the five orbit conditions to the plain mesh's accuracy
    # (Hermite-Simpson on 101 nodes, docs/method.md, section 10: ~1e-6 canonical)
    assert direct.verification.final_state_error < 1e-5


def test_coplanar_3d_extremal_is_the_planar_one(coplanar_mars):
    """The same extremal in two state models: both shootings converge to 1e-10 with DOP853 at
    1e-12, so the flight times agree far inside 1e-8, as do the switch times (1e-4 days); the
    plain 3D direct answer is within docs/method.md section 10's 1e-4 of its own indirect one."""
    _, direct, indirect = coplanar_mars
    planar = solve_indirect(solve(Rendezvous.to_target("mars"), Sail(0.5, 20.0)))
    assert indirect.success, indirect.message
    assert indirect.tf_days == pytest.approx(planar.tf_days, rel=1e-8)
    np.testing.assert_allclose(indirect.switch_times_days, planar.switch_times_days, atol=1e-4)
    assert direct.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    assert indirect.departure_anomaly is None  # the departure was fixed


def test_plane_change_direct_and_indirect_agree_with_a_free_departure(tmp_path):
    """A 10-deg plane change of the 1 AU circle at 1 mm/s^2, 30 deg, the departure anomaly free:
    the indirect solution (with the departure's transversality condition) confirms the plain
    direct one to 1e-4 (docs/method.md, section 10), and both depart at the same longitude."""
    mission = OrbitTransfer(PLANE_10)
    direct = solve(mission, Sail(1.0, 30.0))
    assert direct.success, direct.message
    indirect = solve_indirect(direct)
    assert indirect.success, indirect.message
    assert direct.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    # both depart at the same longitude (the wrapped angular difference, to the plain mesh's accuracy)
    gap = (departure_longitude_deg(direct) - mission.departure_longitude_of(indirect.departure_anomaly) + 180.0) % 360.0 - 180.0
    assert abs(gap) < 0.5
    df = direct.to_dataframe()
    assert {"out_of_plane_deg", "inclination_deg", "accel_n_mm_s2"} <= set(df.columns)
    assert df["inclination_deg"].iloc[0] == pytest.approx(0.0, abs=1e-9)
    assert df["inclination_deg"].iloc[-1] == pytest.approx(10.0, abs=1e-6)  # the arrival orbit's plane
    assert np.all(np.isnan(df["out_of_plane_deg"][df["throttle"] < 1e-2]))  # undefined while coasting
    assert direct.verification.final_state_error < 1e-5
    from esail_ocp.plotting import plot_transfer_3d, save_figure

    save_figure(plot_transfer_3d(direct), tmp_path / "plane.png")
    assert (tmp_path / "plane.png").stat().st_size > 10_000


def test_the_free_departure_jacobians_are_derivatives():
    """The shooting Jacobian with the departure anomaly as the last unknown (its column through
    x(0) and its transversality row, docs/method.md, section 16) against central differences of the
    residual, single and multiple shooting, at a point off the extremal (step 1e-6: truncation
    ~1e-12, integration noise at rtol 1e-12 over 2e-6 ~1e-6 relative: tolerance 1e-5 of the
    largest entry)."""
    from esail_ocp.indirect.shooting import Shooting

    mission = OrbitTransfer(KeplerOrbit(1.3, 0.1, 8.0, 30.0, 60.0, "t"))
    shooting = Shooting(mission, Sail(1.0, 30.0))
    assert shooting.free_departure
    rng = np.random.default_rng(2)
    p = np.concatenate([[0.1, -0.2, 0.05, 1.0, 0.8, 0.3], [3.0], rng.normal(scale=0.1, size=shooting.q), [0.7]])
    fractions = np.array([0.0, 0.5, 1.0])
    z_cut = shooting.propagate(p[:6], 1.5, x0=shooting.start_state(p)).zf
    P = np.concatenate([p[:6], z_cut, p[6:]])
    for fun, point in ((shooting.residual, p), (lambda q, **k: shooting.multiple_residual(q, fractions, **k), P)):
        _, jac = fun(point, jacobian=True)
        numeric = np.column_stack([(fun(point + 1e-6 * e) - fun(point - 1e-6 * e)) / 2e-6 for e in np.eye(point.size)])
        assert np.max(np.abs(jac - numeric)) < 1e-5 * np.max(np.abs(jac))


def test_the_departure_scan_keeps_the_fastest_and_lists_every_start():
    """The 10-deg plane change has two local optima: one with a coast arc, which a free-departure
    solve from the first guess finds, and a faster one thrusting throughout; the scan, each start
    held at its longitude and then released, finds both and keeps the faster. Both are extremals
    (the indirect solution confirms each to docs/method.md section 10's 1e-4), so the faster is not
    a collocation artefact; they differ by more than 3 % (measured 229.39 and 220.80 days)."""
    mission = OrbitTransfer(PLANE_10)
    sail = Sail(1.0, 30.0)
    best = solve_transfer(mission, sail, longitudes_deg=(0.0, 90.0, 180.0))
    assert best.success
    assert [s.start for s in best.starts] == [0.0, 90.0, 180.0]
    found = [s.tf_days for s in best.starts if s.status == "optimal"]
    assert found and best.tf_days == min(found)
    assert all(s.fixed_tf_days is not None and s.fixed_tf_days >= s.tf_days for s in best.starts)
    assert best.to_dict()["starts"][0]["start"] == 0.0
    assert "solution" not in best.to_dict()["starts"][0]
    single = solve(mission, sail, guess=mission.initial_guess(sail))  # the anomaly free from the first guess: the slower optimum
    for solution in (best, single):
        indirect = solve_indirect(solution)
        assert indirect.success and solution.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    assert best.tf_days < 0.97 * single.tf_days
    assert len(best.coast_arcs_days) == 0 and len(single.coast_arcs_days) == 1
    for bad in ((), 5.0):
        with pytest.raises(ValueError, match="longitudes_deg"):
            solve_transfer(mission, Sail(1.0, 30.0), longitudes_deg=bad)
    with pytest.raises(ValueError, match="nothing to scan"):
        solve_transfer(OrbitTransfer(PLANE_10, departure_anomaly_deg=0.0), Sail(1.0, 30.0), longitudes_deg=(0.0,))
    with pytest.raises(ValueError, match="must be an OrbitTransfer"):
        solve_transfer(Rendezvous.to_target("mars"), Sail(1.0, 30.0))


def test_arrival_conditions_and_terminal_miss():
    """Every arrival's conditions vanish on the target (by construction of the orbit's state,
    docs/method.md, section 13) and not elsewhere; the miss is 0 there."""
    target = KeplerOrbit(1.3, 0.2, 12.0, 40.0, 70.0, "t")
    for model in STATE_MODELS:  # the conditions on the Cartesian state, converted from either model
        on, off = model.from_cartesian(target.state(1.1)), model.from_cartesian(ONE_AU_CIRCLE.state(0.3))
        for arrival, kw in (("orbit", {}), ("plane", {}), ("inclination", {"inclination_deg": 12.0})):
            m = OrbitTransfer(target, arrival=arrival, state_model=model, **kw)
            assert max(abs(float(v)) for v in m.terminal_constraints(on)) < 1e-14
            assert m.terminal_miss(on)[0] < 1e-6 and m.terminal_miss(on)[1] < 1e-6  # km, m/s
            assert max(abs(float(v)) for v in m.terminal_constraints(off)) > 1e-3
        fixed = OrbitTransfer(target, arrival_anomaly_deg=math.degrees(1.1), state_model=model)
        assert max(abs(float(v)) for v in fixed.terminal_constraints(on)) < 1e-14
        assert len(fixed.terminal_constraints(on)) == 6


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"arrival": "apoapsis"}, "arrival = 'apoapsis'"),
        ({"arrival": "inclination"}, "inclination_deg = None"),
        ({"arrival": "inclination", "inclination_deg": 181.0}, "inclination_deg = 181.0"),
        ({"arrival": "inclination", "inclination_deg": 0.0}, "inclination_deg = 0.0"),  # LICQ fails there
        ({"arrival": "inclination", "inclination_deg": 180.0}, "inclination_deg = 180.0"),
        ({"inclination_deg": 5.0}, "inclination_deg = 5.0"),
        ({"arrival": "plane", "arrival_anomaly_deg": 10.0}, "arrival_anomaly_deg = 10.0"),
        ({"departure_anomaly_deg": math.nan}, "departure_anomaly_deg = nan"),
        ({"departure_longitude_deg": math.inf}, "departure_longitude_deg = inf"),
    ],
)
def test_bad_transfers_are_refused_by_name(kwargs, match):
    with pytest.raises(ValueError, match=match):
        OrbitTransfer(PLANE_10, **kwargs)


def test_a_transfer_to_its_own_orbit_and_radial_thrust_are_refused():
    with pytest.raises(ValueError, match="it is the departure orbit"):
        OrbitTransfer(KeplerOrbit(1.0, 0.0))
    with pytest.raises(ValueError, match="it is the departure's plane"):
        OrbitTransfer(KeplerOrbit(1.5, 0.0), arrival="plane")
    with pytest.raises(ValueError, match="the departure orbit's inclination"):
        OrbitTransfer(PLANE_10, departure=PLANE_10, arrival="inclination", inclination_deg=10.0)
    # a phasing along the departure orbit itself is a transfer (both anomalies fixed, different)
    assert OrbitTransfer(KeplerOrbit(1.0, 0.0), departure_anomaly_deg=0.0, arrival_anomaly_deg=90.0).arrival == "orbit"
    # symmetric in the departure anomaly: it is then no decision (docs/method.md, section 16)
    assert not OrbitTransfer(MARS_CIRCLE).free_departure
    assert not OrbitTransfer(PLANE_10, arrival="inclination", inclination_deg=5.0).free_departure
    assert OrbitTransfer(PLANE_10).free_departure
    with pytest.raises(ValueError, match="alpha_max_deg = 0.0"):
        solve(OrbitTransfer(PLANE_10), Sail(1.0, 0.0))
    with pytest.raises(ValueError, match="target = "):
        OrbitTransfer("mars")


# -- the command line ------------------------------------------------------------------------


def test_cli_transfer_json_lists_the_starts_and_the_indirect_check(capsys, tmp_path):
    """``esail-ocp transfer``: the plane change from two starts, checked by shooting to
    docs/method.md section 10's 1e-4; the report names what was tried and found."""
    from esail_ocp.cli.main import main

    csv = tmp_path / "plane.csv"
    argv = ["transfer", "--to-elements", "1", "0", "10", "0", "0", "--a0-mm-s2", "1", "--alpha-max-deg", "30"]
    code = main([*argv, "--longitudes-deg", "0", "90", "--indirect", "--json", "--csv", str(csv)])
    assert code == 0
    report = json.loads(capsys.readouterr().out)
    assert report["status"] == "optimal"
    tried = report["departure_longitudes_tried"]
    assert [t["start"] for t in tried] == [0.0, 90.0]
    assert report["tf_days"] == min(t["tf_days"] for t in tried if t["status"] == "optimal")
    assert 0.0 <= report["departure_longitude_deg"] < 360.0
    assert report["indirect"]["status"] == "optimal"
    assert abs(report["relative_difference_tf"]) <= 1e-4
    assert "inclination_deg" in csv.read_text().splitlines()[0]


def test_cli_transfer_refined_and_checked_by_shooting(capsys):
    """``--refine --indirect``: the refined plane change agrees with the indirect solution to 1e-7
    (the issue's criterion; measured 2e-9), the plain one to 1e-4."""
    from esail_ocp.cli.main import main

    argv = ["transfer", "--to-elements", "1", "0", "10", "0", "0", "--a0-mm-s2", "1", "--alpha-max-deg", "30"]
    assert main([*argv, "--longitudes-deg", "90", "--refine", "--indirect", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["refinement"]["status"] == "optimal"
    assert abs(report["refinement"]["relative_difference_tf"]) <= 1e-7
    assert abs(report["relative_difference_tf"]) <= 1e-4
    assert report["refinement"]["verification"]["final_state_error"] <= 1e-6
    assert main([*argv, "--longitudes-deg", "90", "--refine"]) == 0
    assert "refined: tf = " in capsys.readouterr().out


def test_cli_transfer_text_output(capsys):
    from esail_ocp.cli.main import main

    argv = ["transfer", "--to-elements", "1", "0", "10", "0", "0", "--a0-mm-s2", "1", "--alpha-max-deg", "30"]
    assert main([*argv, "--longitudes-deg", "0"]) == 0
    out = capsys.readouterr().out
    assert "transfer 1 AU circle -> " in out and "start at 0 deg" in out and "re-simulated" in out


@pytest.mark.parametrize(
    "args, match",
    [
        (["--to", "marz"], "nearest planets: mars"),
        (["--to", "mars", "--refine", "--tolerance", "1"], "tolerance = 1.0"),
        (["--to-elements", "1.5", "1.2", "5", "0", "0"], "--to-elements 1.5 1.2 5 0 0: E = 1.2"),
        (["--to-elements", "-1", "0.1", "5", "0", "0"], "--to-elements -1 0.1 5 0 0: A_AU = -1.0"),
        (["--to-elements", "1.5", "0.1", "nan", "0", "0"], "--to-elements 1.5 0.1 nan 0 0: I_DEG = nan"),
        (["--to", "mars", "--inclination-deg", "200"], "--inclination-deg = 200.0"),
        (["--to", "mars", "--plane-only", "--arrival-anomaly-deg", "10"], "--arrival-anomaly-deg = 10.0"),
        (["--to", "mars", "--alpha-max-deg", "0"], "--alpha-max-deg = 0.0"),
        (["--to", "mars", "--propulsion", "solar-ideal", "--refine"], "--refine is out of range for --propulsion solar-ideal"),
    ],
)
def test_cli_transfer_bad_input_exits_2_with_one_line(capsys, args, match):
    from esail_ocp.cli.main import main

    base = ["transfer", "--a0-mm-s2", "1", "--alpha-max-deg", "30"]
    assert main([*base, *args]) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1


def test_inclination_sweep_by_continuation_is_confirmed_and_increasing(tmp_path):
    """A small variant of the inclination sweep (1 mm/s^2, 30 deg): every point confirmed by the
    indirect solution to docs/method.md section 10's 1e-4, and the flight time increases with the
    plane change (a larger change of the orbit normal needs a larger velocity change: Edelbaum's
    (pi / 2) v Delta i)."""
    from esail_ocp.plotting import plot_inclination_sweep, save_figure
    from esail_ocp.studies.inclination import InclinationOptions, inclination_sweep

    sweep = inclination_sweep([4.0, 8.0], options=InclinationOptions(longitudes_deg=(0.0, 90.0)))
    table = sweep.to_dataframe()
    assert list(table["start"]) == ["scan", "continuation"]
    # the first scan found two optima (157.17 and 158.42 days, docs/method.md section 16), both
    # continued to the next point; the answer is the fastest family where it stands
    assert len(sweep.points[0].family_tf_days) >= 2 and len(sweep.points[1].family_tf_days) >= 2
    for point in sweep.points:
        assert point.tf_days == min(t for t in point.family_tf_days if t is not None)
    assert sweep.all_confirmed, table.to_string()
    assert sweep.increasing
    save_figure(plot_inclination_sweep(table), tmp_path / "sweep.png")
    assert (tmp_path / "sweep.png").stat().st_size > 10_000
    with pytest.raises(ValueError, match="inclinations_deg = 0.0"):
        inclination_sweep([0.0])
    with pytest.raises(ValueError, match="families = 0"):
        inclination_sweep([4.0], options=InclinationOptions(families=0))
