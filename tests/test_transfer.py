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
from esail_ocp.missions.transfer import ONE_AU_CIRCLE, OrbitTransfer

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


def test_plane_change_direct_and_indirect_agree_with_a_free_departure():
    """A 10-deg plane change of the 1 AU circle at 1 mm/s^2, 30 deg, the departure anomaly free:
    the indirect solution (with the departure's transversality condition) confirms the plain
    direct one to 1e-4 (docs/method.md, section 10), and both depart at the same longitude."""
    mission = OrbitTransfer(PLANE_10)
    direct = solve(mission, Sail(1.0, 30.0))
    assert direct.success, direct.message
    indirect = solve_indirect(direct)
    assert indirect.success, indirect.message
    assert direct.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    found = math.degrees(indirect.departure_anomaly) % 360.0
    assert departure_longitude_deg(direct) == pytest.approx(mission.departure_longitude_of(indirect.departure_anomaly), abs=0.5)
    assert 0.0 <= found < 360.0
    # lambda(0) . dx0/df0 = 0 at the extremal: the sensitivity of tf to the departure anomaly
    dx0 = mission.departure.state(indirect.departure_anomaly + 1e-6) - mission.departure.state(indirect.departure_anomaly - 1e-6)
    assert abs(float(indirect.lam0 @ dx0) / 2e-6) < 1e-8
    df = direct.to_dataframe()
    assert {"out_of_plane_deg", "inclination_deg", "accel_n_mm_s2"} <= set(df.columns)
    assert df["inclination_deg"].iloc[0] == pytest.approx(0.0, abs=1e-9)
    assert df["inclination_deg"].iloc[-1] == pytest.approx(10.0, abs=1e-6)  # the arrival orbit's plane
    assert direct.verification.final_state_error < 1e-5


def test_the_departure_scan_keeps_the_fastest_and_lists_every_start():
    mission = OrbitTransfer(PLANE_10)
    best = solve_transfer(mission, Sail(1.0, 30.0), longitudes_deg=(0.0, 90.0, 180.0))
    assert best.success
    assert [s.start_longitude_deg for s in best.starts] == [0.0, 90.0, 180.0]
    found = [s.tf_days for s in best.starts if s.status == "optimal"]
    assert found and best.tf_days == min(found)
    assert best.to_dict()["starts"][0]["start_longitude_deg"] == 0.0
    with pytest.raises(ValueError, match="longitudes_deg"):
        solve_transfer(mission, Sail(1.0, 30.0), longitudes_deg=())


def test_arrival_conditions_and_terminal_miss():
    """Every arrival's conditions vanish on the target (by construction of the orbit's state,
    docs/method.md, section 13) and not elsewhere; the miss is 0 there."""
    target = KeplerOrbit(1.3, 0.2, 12.0, 40.0, 70.0, "t")
    on = target.state(1.1)
    for arrival, kw in (("orbit", {}), ("plane", {}), ("inclination", {"inclination_deg": 12.0})):
        m = OrbitTransfer(target, arrival=arrival, **kw)
        assert max(abs(float(v)) for v in m.terminal_constraints(on)) < 1e-14
        assert m.terminal_miss(on)[0] < 1e-6 and m.terminal_miss(on)[1] < 1e-6  # km, m/s
        assert max(abs(float(v)) for v in m.terminal_constraints(ONE_AU_CIRCLE.state(0.3))) > 1e-3
    fixed = OrbitTransfer(target, arrival_anomaly_deg=math.degrees(1.1))
    assert max(abs(float(v)) for v in fixed.terminal_constraints(on)) < 1e-14
    assert len(fixed.terminal_constraints(on)) == 6


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"arrival": "apoapsis"}, "arrival = 'apoapsis'"),
        ({"arrival": "inclination"}, "inclination_deg = None"),
        ({"arrival": "inclination", "inclination_deg": 181.0}, "inclination_deg = 181.0"),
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
    assert [t["start_longitude_deg"] for t in tried] == [0.0, 90.0]
    assert report["tf_days"] == min(t["tf_days"] for t in tried if t["status"] == "optimal")
    assert 0.0 <= report["departure_longitude_deg"] < 360.0
    assert report["indirect"]["status"] == "optimal"
    assert abs(report["relative_difference_tf"]) <= 1e-4
    assert "inclination_deg" in csv.read_text().splitlines()[0]


@pytest.mark.parametrize(
    "args, match",
    [
        (["--to", "marz"], "nearest planets: mars"),
        (["--to-elements", "1.5", "1.2", "5", "0", "0"], "e = 1.2"),
        (["--to-elements", "-1", "0.1", "5", "0", "0"], "a_au = -1.0"),
        (["--to-elements", "1.5", "0.1", "nan", "0", "0"], "i_deg = nan"),
        (["--to", "mars", "--inclination-deg", "200"], "inclination_deg = 200.0"),
        (["--to", "mars", "--plane-only", "--arrival-anomaly-deg", "10"], "arrival_anomaly_deg = 10.0"),
        (["--to", "mars", "--alpha-max-deg", "0"], "alpha_max_deg = 0.0"),
        (["--to", "mars", "--propulsion", "solar-ideal"], "in three dimensions so far"),
    ],
)
def test_cli_transfer_bad_input_exits_2_with_one_line(capsys, args, match):
    from esail_ocp.cli.main import main

    base = ["transfer", "--a0-mm-s2", "1", "--alpha-max-deg", "30"]
    assert main([*base, *args]) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1
