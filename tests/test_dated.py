"""Missions between bodies on dates (docs/method.md, section 22): the mission's ends, the shooting's
end conditions, the direct solution against the indirect one, and bad input.

The reference values here are independent of the code under test: the indirect (Pontryagin)
solution against the direct one; the derivative of the fixed-date flight time, by central
differences, against the one section 22 derives from the extremal; and the orbit-to-orbit minimum
(the 3D issue's problem, the same sail, the planets' J2000 mean orbits) as a lower bound.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import casadi as ca
import numpy as np
import pandas as pd
import pytest

from esail_ocp.cli import main
from esail_ocp.constants import TU_DAYS
from esail_ocp.direct import solve
from esail_ocp.direct.dated import solve_arriving, solve_dated
from esail_ocp.direct.refine import refine
from esail_ocp.indirect import Shooting, costates_from_direct, solve_indirect
from esail_ocp.missions.dated import BodyTransfer, body_transfer
from esail_ocp.missions.ephemeris import body_ephemeris, ephemeris_state, parse_date
from esail_ocp.missions.orbits import planet
from esail_ocp.missions.phasing import phased_guess
from esail_ocp.missions.transfer import DEFAULT_DEPARTURE_LONGITUDES_DEG, OrbitTransfer
from esail_ocp.models.esail import Sail
from esail_ocp.options import Execution, SolveOptions
from esail_ocp.studies.departures import best_departures, nearest_asteroids, scan_departures

#: The issue's Mars window, [2030-01-01, 2032-12-31]: longer than the Earth-Mars synodic period (780 days).
MARS_START, MARS_END = "2030-01-01", "2032-12-31"
MARS_WINDOW_DAYS = parse_date(MARS_END) - parse_date(MARS_START)
#: Direct (plain) and indirect flight times must agree to this (the issue's bound; the plain
#: mesh's own error is about 1e-6 here).
AGREE_REL = 1e-4
#: The re-simulated terminal residual (canonical) must be below this (the issue's bound).
FINAL_STATE_ERROR = 1e-6


@pytest.fixture(scope="module")
def mean_orbit_optimum():
    """The orbit-to-orbit minimum from the Earth's J2000 mean orbit to Mars's, 1 mm/s^2, 20 deg,
    departure and arrival points free (twelve starts, the 3D issue's default)."""
    sail = Sail(a0_mm_s2=1.0, alpha_max_deg=20.0)
    solution = solve(OrbitTransfer(target=planet("mars"), departure=planet("earth")), sail)  # the verb: the mission's starts
    assert solution.success
    return solution


def test_the_verb_starts_an_orbit_transfer_at_every_longitude(mean_orbit_optimum):
    """``solve(OrbitTransfer)`` starts at the twelve default longitudes (held, then released) and
    keeps the fastest: the orbit-to-orbit minimum that ``solve_transfer`` found before
    (docs/method.md, section 22: 427.628 days, to its 1e-3 days), never slower than its first
    start alone (``SolveOptions(multi_start=False)``, a local search)."""
    starts = mean_orbit_optimum.starts
    assert [s.start for s in starts] == list(DEFAULT_DEPARTURE_LONGITUDES_DEG)
    converged = [s.tf_days for s in starts if s.status == "optimal"]
    assert mean_orbit_optimum.tf_days == min(converged)
    assert mean_orbit_optimum.tf_days == pytest.approx(427.628, abs=1e-3)
    mission, sail = OrbitTransfer(target=planet("mars"), departure=planet("earth")), mean_orbit_optimum.sail
    single = solve(mission, sail, SolveOptions(multi_start=False))
    assert [s.start for s in single.starts] == [0.0]  # the local search says so: one start
    assert mean_orbit_optimum.tf_days <= single.tf_days * (1.0 + 1e-9)


@pytest.fixture(scope="module")
def mars_window(mean_orbit_optimum):
    """Earth to Mars, 1 mm/s^2, 20 deg, departure free in the window: plain, refined, indirect."""
    sail = mean_orbit_optimum.sail
    mission = body_transfer("earth", "mars", MARS_START, window_days=MARS_WINDOW_DAYS)
    plain = solve_dated(mission, sail, reference=mean_orbit_optimum)
    assert plain.success, plain.hint
    refined = refine(plain)
    return plain, refined, solve_indirect(refined)


def _check_against_indirect(plain, refined, indirect):
    assert indirect.success, indirect.attempts
    assert abs(indirect.tf_days - plain.tf_days) / indirect.tf_days <= AGREE_REL
    assert abs(indirect.tf_days - refined.tf_days) / indirect.tf_days <= AGREE_REL
    assert refined.verification.final_state_error <= FINAL_STATE_ERROR
    # the departure date is free: the shooting's transversality condition puts it where the direct
    # optimum is (the flight time is flat there: an hour moves it by ~1e-9 relative)
    assert abs(indirect.mission.solved_departure_days - refined.mission.solved_departure_days) <= 1.0 / 24.0
    # H is constant along the extremal at 1 - nu . dpsi/dtf, not 1: the target moves
    assert indirect.max_hamiltonian_error <= 1e-8


def test_the_verb_solves_a_dated_window_from_phased_starts(mars_window, mean_orbit_optimum):
    """``solve(BodyTransfer)`` starts on the phasing dates of the orbit-to-orbit optimum (before,
    ``solve`` used the unphased spiral and ``solve_dated`` the phased starts): the window's best,
    docs/method.md, section 22's table (429.3451 days, to its 1e-4 days)."""
    plain, _, _ = mars_window
    assert plain.starts and all(isinstance(s.start, str) and s.start.startswith("20") for s in plain.starts)
    assert plain.tf_days == min(s.tf_days for s in plain.starts if s.status == "optimal")
    assert plain.tf_days == pytest.approx(429.3451, abs=1e-4)
    assert plain.tf_days >= mean_orbit_optimum.tf_days


def test_mars_window_direct_against_indirect(mars_window):
    """The issue's first case: Earth to Mars rendezvous at 1 mm/s^2, 20 deg, departure free in
    [2030-01-01, 2032-12-31]."""
    _check_against_indirect(*mars_window)


def test_mars_window_is_never_faster_than_orbit_to_orbit(mars_window, mean_orbit_optimum):
    """Phasing only adds conditions: the best dated flight time over a window longer than a synodic
    period is at least the orbit-to-orbit minimum between the mean orbits (to 1e-4: the planets'
    elements drift from J2000 by their rates). It comes within half a per cent (docs/guide/dated.md)."""
    _, refined, indirect = mars_window
    assert MARS_WINDOW_DAYS > 780.0
    assert indirect.tf_days >= mean_orbit_optimum.tf_days * (1.0 - 1e-4)
    assert refined.tf_days >= mean_orbit_optimum.tf_days * (1.0 - 1e-4)
    # and close (measured 0.40 %, docs/guide/dated.md): a regression guard against a start that misses the phasing
    assert indirect.tf_days <= 1.01 * mean_orbit_optimum.tf_days


def test_flyby_direct_against_indirect(mean_orbit_optimum):
    """A flyby of Mars (position only, free final velocity), 1 mm/s^2, 20 deg, departure free in
    the window: the relative speed is reported, and direct and indirect agree."""
    mission = body_transfer("earth", "mars", MARS_START, window_days=MARS_WINDOW_DAYS, flyby=True)
    plain = solve_dated(mission, mean_orbit_optimum.sail, reference=mean_orbit_optimum)
    assert plain.success, plain.hint
    refined = refine(plain)
    _check_against_indirect(plain, refined, solve_indirect(refined))
    assert plain.verification.final_state_error <= FINAL_STATE_ERROR
    speed = plain.mission.relative_speed_km_s(plain.x[:, -1])
    assert 0.1 < speed < 30.0  # a flyby, not a rendezvous: the velocity is not matched
    assert len(plain.mission.terminal_constraints(plain.x[:, -1])) == 3


def test_an_excess_speed_direct_against_indirect(mean_orbit_optimum, mars_window):
    """A launcher's 2 km/s in any direction (|w| <= V, the direction the shooting's unknowns with
    the stationarity of lambda_v(0) . w on the sphere): direct and indirect agree, and the
    flight is shorter than without it."""
    mission = body_transfer("earth", "mars", MARS_START, window_days=MARS_WINDOW_DAYS, launch_v_inf_km_s=2.0)
    plain = solve_dated(mission, mean_orbit_optimum.sail, reference=mean_orbit_optimum)
    assert plain.success, plain.hint
    refined = refine(plain)
    _check_against_indirect(plain, refined, solve_indirect(refined))
    # the bound is active (to IPOPT's constraint tolerance)
    assert float(np.linalg.norm(refined.mission.solved_v_inf)) == pytest.approx(mission.v_inf, rel=1e-5)
    assert refined.tf_days < mars_window[1].tf_days


def test_the_earliest_arrival_is_no_later_than_the_fastest_flight(mean_orbit_optimum, mars_window):
    """objective='arrival' minimises the arrival date: it departs earlier than the fastest flight
    and arrives earlier, flying longer. Its optimum departs where the switching function is 0
    (section 22: lambda(t0) . (f - xdot_E) = 0 with the thrust's own term alone), the end of a
    waiting arc, and the shooting does not converge there: no indirect check (docs/method.md)."""
    _, fastest, _ = mars_window
    mission = body_transfer("earth", "mars", MARS_START, window_days=MARS_WINDOW_DAYS, objective="arrival")
    earliest = refine(solve_dated(mission, mean_orbit_optimum.sail, reference=mean_orbit_optimum))
    assert earliest.success and earliest.verification.final_state_error <= FINAL_STATE_ERROR
    arrival = earliest.mission.solved_departure_days + earliest.tf_days
    assert arrival < fastest.mission.solved_departure_days + fastest.tf_days - 1.0
    assert earliest.mission.solved_departure_days < fastest.mission.solved_departure_days
    assert earliest.tf_days > fastest.tf_days


@pytest.mark.slow
@pytest.mark.parametrize(
    "target, a0, alpha_max, end",
    [("mars", 0.5, 20.0, MARS_END), ("433 Eros", 1.0, 30.0, "2032-03-11")],
)
def test_the_issues_other_cases_direct_against_indirect(target, a0, alpha_max, end):
    """Earth to Mars at 0.5 mm/s^2, 20 deg, and Earth to 433 Eros at 1 mm/s^2, 30 deg, departure
    free in the issue's windows."""
    sail = Sail(a0_mm_s2=a0, alpha_max_deg=alpha_max)
    mission = body_transfer("earth", target, MARS_START, window_days=parse_date(end) - parse_date(MARS_START))
    plain = solve_dated(mission, sail)
    assert plain.success, plain.hint
    refined = refine(plain)
    _check_against_indirect(plain, refined, solve_indirect(refined))


def test_the_free_date_condition_is_the_derivative_of_the_flight_time(mean_orbit_optimum):
    """Section 22's departure-date condition, checked without the free-date shooting: the minimum
    flight time T*(t0) of fixed-date problems (each shot indirectly, to 1e-10), differentiated
    over t0 by Richardson's extrapolation of the central differences at +- 1 and +- 2 days
    (error O(h^4); the central difference at 2 days alone is 3e-4 off, its h^2 T'''(t0) / 6),
    against -lambda(t0) . dx0/dt0 + H - 1 of the extremal at t0."""
    sail = mean_orbit_optimum.sail
    window = body_transfer("earth", "mars", MARS_START, window_days=MARS_WINDOW_DAYS)
    # after the window's best date (2031-05-15): dT/dt0 is not 0, and the fixed-date optimum is bang-bang
    # (before it, the fixed-date optimum coasts first and then throttles: a singular arc the shooting cannot fly)
    t0 = parse_date("2031-06-01")
    times = {}
    centre = None
    for offset in (0.0, -1.0, 1.0, -2.0, 2.0):
        mission = window.at_date(t0 + offset)
        guess = centre if centre is not None else phased_guess(window, mean_orbit_optimum, t0)
        direct = solve(mission, sail, guess=guess)
        assert direct.success
        extremal = solve_indirect(direct)
        assert extremal.success
        times[offset] = extremal.tf_days
        if offset == 0.0:
            centre, at_centre = direct, extremal
    central = {h: (times[h] - times[-h]) / (2.0 * h) for h in (1.0, 2.0)}
    finite_difference = (4.0 * central[1.0] - central[2.0]) / 3.0
    tau = ca.SX.sym("tau")
    x0 = ca.vertcat(window.at_date(t0).departure_state(tau))
    dx0 = np.asarray(ca.Function("dx0", [tau], [ca.jacobian(x0, tau)])(0.0), dtype=float).ravel()
    hamiltonian = float(np.median(at_centre.hamiltonian))
    predicted = -float(at_centre.lam0 @ dx0) + hamiltonian - 1.0  # canonical time per canonical time
    assert abs(finite_difference) > 0.01  # a date where the condition is not trivially 0
    assert finite_difference == pytest.approx(predicted, abs=1e-5)


def test_shooting_jacobian_with_a_free_date_and_an_excess_speed(mars_window):
    """The shooting's Jacobian with the departure's unknowns (date, excess velocity's direction)
    and the moving target's terms: against central differences of the residual (step 1e-6
    relative; the integration tolerance, 1e-12, limits the agreement to about 1e-6)."""
    plain, _, _ = mars_window
    mission = BodyTransfer(
        plain.mission.origin, plain.mission.target, plain.mission.depart_days, plain.mission.window_days, launch_v_inf_km_s=2.0
    )
    shooting = Shooting(mission, plain.sail)
    assert shooting.ends.names == ("departure_offset", "v_inf_longitude", "v_inf_latitude")
    guess = costates_from_direct(plain).guess
    p = np.concatenate([guess.lam0, [guess.tf], guess.nu, guess.departure(), [1.0, 0.1]])
    _, jac = shooting.residual(p, jacobian=True)
    fd = np.zeros_like(jac)
    for k in range(p.size):
        e = np.zeros_like(p)
        e[k] = 1e-6 * max(1.0, abs(p[k]))
        fd[:, k] = (shooting.residual(p + e) - shooting.residual(p - e)) / (2 * e[k])
    assert np.max(np.abs(jac - fd)) <= 1e-6 * np.max(np.abs(jac))


def test_departure_state_is_the_bodys_and_theta_does_not_jump():
    """x(0) is the origin's ephemeris state at the date plus the excess velocity, in the
    cylindrical model with theta within half a turn of the mean longitude, continuous over years."""
    mission = body_transfer("earth", "mars", "2030-01-01", window_days=1000.0, launch_v_inf_km_s=1.0)
    w = np.array([0.01, -0.02, 0.005])
    x = np.asarray(mission.state_model.to_cartesian(np.asarray(mission.departure_state(3.0, w), dtype=float)), dtype=float)
    expected = ephemeris_state(mission.origin.vector(), mission.depart_days + 3.0 * TU_DAYS) + np.r_[0.0, 0.0, 0.0, w]
    np.testing.assert_allclose(x, expected, atol=1e-14)
    tau = ca.SX.sym("tau")
    theta = ca.Function("theta", [tau], [ca.vertcat(mission.departure_state(tau))[1]])
    values = np.array([float(theta(t)) for t in np.linspace(0.0, 1000.0 / TU_DAYS, 400)])
    assert np.max(np.abs(np.diff(values))) < 0.05  # 2.5 days a step: the Earth moves 0.043 rad


def test_fixed_arrival_gives_the_smallest_a0(mean_orbit_optimum):
    """With the arrival date fixed, the answer is the a0 whose earliest arrival is that date: a
    slower sail arrives later. From a fixed departure date the earliest arrival is the shortest
    flight, so the smallest a0 arrives on the date to the tolerance and 0.98 times it arrives later."""
    sail = mean_orbit_optimum.sail
    mission = body_transfer("earth", "mars", "2031-05-15")
    fastest = solve_dated(mission, sail, reference=mean_orbit_optimum)
    arrive = mission.depart_days + fastest.tf_days + 30.0
    found = solve_arriving(replace(mission, reference_solution=mean_orbit_optimum), sail, arrive)
    assert found.success, found.hint
    assert found.sail.a0_mm_s2 < sail.a0_mm_s2
    assert abs(mission.depart_days + found.tf_days - arrive) <= 1e-3
    slower = solve(mission, Sail(a0_mm_s2=0.98 * found.sail.a0_mm_s2, alpha_max_deg=20.0), guess=found)
    assert slower.success and mission.depart_days + slower.tf_days > arrive


def test_a_flyby_that_cannot_make_its_date_is_an_explicit_failure(mean_orbit_optimum):
    """A flyby of Mars a month after departure: no a0 up to the bound arrives, and the answer says
    so (status failed, No_A0_Found), without a flight time."""
    mission = body_transfer("earth", "mars", "2031-05-01", flyby=True)
    found = solve_arriving(
        replace(mission, reference_solution=mean_orbit_optimum),
        mean_orbit_optimum.sail,
        parse_date("2031-06-01"),
        a0_max_mm_s2=1.5,
    )
    assert found.status == "failed" and found.message == "No_A0_Found"
    assert found.tf_days is None and "not a proof" in found.hint


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"window_days": -1.0}, "window_days"),
        ({"launch_v_inf_km_s": 20.0}, "launch_v_inf_km_s"),
        ({"objective": "arrival"}, "objective"),
        ({"objective": "soonest", "window_days": 10.0}, "objective"),
        ({"departure_guess_days": 0.0, "window_days": 10.0}, "departure_guess_days"),
    ],
)
def test_bad_missions_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        body_transfer("earth", "mars", "2030-01-01", **kwargs)


def test_bad_bodies_and_dates_are_refused():
    with pytest.raises(ValueError, match="vulcan"):
        body_transfer("earth", "vulcan", "2030-01-01")
    with pytest.raises(ValueError, match="out of range for"):
        body_transfer("earth", "mars", "2051-06-01")  # Standish's elements end with 2050
    with pytest.raises(ValueError, match="out of range for"):
        body_transfer("earth", "mars", "2050-06-01", window_days=400.0)  # the window's end
    with pytest.raises(ValueError, match="origin"):
        BodyTransfer(body_ephemeris("mars"), body_ephemeris("mars"), 11000.0)
    with pytest.raises(ValueError, match="ISO"):
        body_transfer("earth", "mars", "2030-02-30")


def test_an_arrival_outside_the_ephemeris_is_a_failed_status(mean_orbit_optimum):
    """A departure late in 2050: the solve converges, but the arrival falls after the elements'
    validity, so the answer is a failure that says why, not a number."""
    mission = body_transfer("earth", "mars", "2050-06-01")
    solution = solve_dated(mission, mean_orbit_optimum.sail, reference=mean_orbit_optimum)
    assert solution.status == "failed" and solution.message == "Outside_Ephemeris"
    assert solution.tf_days is None and "2050-12-31" in solution.hint


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--depart", "2030-01-01", "--window-days", "0"], "--window-days"),
        (["--depart", "2030-01-01", "--window-days", "-5"], "--window-days"),
        (["--window-days", "100"], "without --depart"),
        (["--depart", "2030-01-01", "--plane-only"], "--plane-only"),
        (["--depart", "2030-01-01", "--arrive", "2029-06-01"], "after the departure"),
        (["--depart", "2051-03-01"], "out of range for"),
        (["--depart", "2030-01-01", "--earliest-arrival"], "--earliest-arrival"),
    ],
)
def test_the_command_line_refuses_bad_dates(argv, match, capsys):
    code = main(["transfer", "--to", "mars", "--a0-mm-s2", "1", "--alpha-max-deg", "20", *argv])
    assert code != 0
    assert match in capsys.readouterr().err


DATED_COMMAND = [
    "transfer",
    "--from",
    "earth",
    "--to",
    "mars",
    "--depart",
    "2031-05-25",
    "--window-days",
    "20",
    "--a0-mm-s2",
    "1",
    "--alpha-max-deg",
    "20",
    "--indirect",
    "--json",
]


def _check_dated_report(report) -> None:
    """The issue's JSON fields of a dated transfer, and the free date's optimum on the window's start."""
    for key in ("status", "tf_days", "departure_date", "arrival_date", "indirect", "relative_difference_tf"):
        assert key in report
    assert report["status"] == "optimal" and report["departure_date"].startswith("2031-05-25")
    assert abs(report["relative_difference_tf"]) <= AGREE_REL
    assert report["indirect"]["departure_date"].startswith("2031-05-25")
    arrival = parse_date(report["arrival_date"][:10])
    assert math.isclose(arrival - parse_date("2031-05-25"), report["tf_days"], abs_tol=1.0)


def test_the_command_line_reports_a_dated_transfer_as_json_quick(capsys):
    """``transfer --depart --window-days --indirect --json`` (the default run's variant: no scan).
    The window [2031-05-25, 2031-06-14] lies after the best date (2031-05-15): its optimum is on the
    window's start, where the shooting holds the date (a bound, docs/method.md, section 22)."""
    assert main(DATED_COMMAND) == 0
    _check_dated_report(json.loads(capsys.readouterr().out))


@pytest.mark.slow
def test_the_command_line_reports_a_dated_transfer_as_json(capsys):
    """``transfer --depart --window-days --scan`` with the issue's JSON fields and the indirect
    check. The window [2031-05-25, 2031-06-14] lies after the best date (2031-05-15): its optimum
    is on the window's start, where the shooting holds the date (a bound, docs/method.md, section 22)."""
    code = main([*DATED_COMMAND, "--scan", "--scan-step-days", "10"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0
    _check_dated_report(report)
    assert "scan" in report
    assert [p["departure_date"][:10] for p in report["scan"]] == ["2031-05-25", "2031-06-04", "2031-06-14"]
    assert all(p["status"] == "optimal" for p in report["scan"])
    # the free date's optimum is the scan's first date, and the scan's flight time grows after it
    assert report["scan"][0]["tf_days"] == pytest.approx(report["tf_days"], rel=1e-5)
    assert report["scan"][0]["tf_days"] < report["scan"][1]["tf_days"] < report["scan"][2]["tf_days"]


@pytest.fixture(scope="module")
def short_scan(mean_orbit_optimum):
    """A serial scan of [2031-05-05, 2031-06-04] every 10 days, each point checked."""
    mission = body_transfer("earth", "mars", "2031-05-05", window_days=30.0)
    return scan_departures(mission, mean_orbit_optimum.sail, step_days=10.0, reference=mean_orbit_optimum)


def test_a_scan_is_never_faster_than_the_free_date(short_scan, mars_window):
    """Every date of the scan is a fixed-date problem: none beats the free-date optimum of the
    window (429.35 days, within this scan's dates), and after the best date the points are
    confirmed by the indirect solution (before it the fixed-date optimum waits on a coast along
    the Earth's orbit, which the shooting cannot fly)."""
    _, refined, _ = mars_window
    table = short_scan.table
    assert sorted(table["depart_days"].unique()) == pytest.approx(short_scan.mission.depart_days + np.arange(0.0, 31.0, 10.0))
    ok = table[table["status"] == "optimal"]
    assert len(ok["depart_days"].unique()) == 4
    assert ok["tf_days"].min() >= refined.tf_days * (1.0 - 1e-6)
    after = ok[(ok["depart_days"] > refined.mission.solved_departure_days) & ok["best"].astype(bool)]
    assert len(after) == 2 and (after["indirect_status"] == "optimal").all()
    assert (after["relative_difference_tf"].abs() <= AGREE_REL).all()
    assert short_scan.best_solution is not None and short_scan.best_solution.success


def test_a_stopped_scan_resumes_on_the_processes_back_end(short_scan, mean_orbit_optimum, tmp_path):
    """A scan stopped after two dates resumes from its table: those rows are kept as written and
    the other dates solved on two processes give the serial scan's flight times."""
    out = tmp_path / "scan.csv"
    serial = short_scan.table
    first = serial[serial["depart_days"] <= serial["depart_days"].unique()[1]]
    first.to_csv(out, index=False)
    resumed = scan_departures(
        short_scan.mission,
        mean_orbit_optimum.sail,
        step_days=10.0,
        reference=mean_orbit_optimum,
        execution=Execution("processes", workers=2, out=out),
    )
    table = resumed.table
    assert len(table["depart_days"].unique()) == 4
    kept = table[table["depart_days"] <= serial["depart_days"].unique()[1]]
    np.testing.assert_array_equal(kept["tf_days"].to_numpy(), first["tf_days"].to_numpy())
    best = lambda t: t[t["best"].astype(bool)].sort_values("depart_days")["tf_days"].to_numpy()  # noqa: E731
    np.testing.assert_allclose(best(table), best(serial), rtol=1e-6)
    assert len(pd.read_csv(out)) == len(table)  # the file holds the whole table


def test_the_many_target_table_records_every_target():
    """The best departure per target, one row each in the order given: 433 Eros solved (its
    flight time no shorter than its orbit-to-orbit reference), an unknown body recorded as
    invalid without stopping the search."""
    table = best_departures(["433 Eros", "vulcan"], Sail(a0_mm_s2=1.0, alpha_max_deg=30.0), window_days=800.0)
    assert list(table["target"]) == ["433 Eros", "vulcan"]
    eros, vulcan = table.iloc[0], table.iloc[1]
    assert eros["status"] == "optimal"
    assert eros["tf_days"] >= eros["orbit_to_orbit_tf_days"] * (1.0 - 1e-4)
    assert parse_date("2030-01-01") <= parse_date(eros["departure_date"][:10]) <= parse_date("2032-03-11")
    assert eros["final_state_error"] <= 1e-5
    assert vulcan["status"] == "invalid" and "vulcan" in vulcan["message"]


def test_nearest_asteroids_rank_by_their_rule_on_a_made_up_catalogue():
    """Four made-up orbits ranked by hand (canonical speed changes): the 1 AU circle in the
    ecliptic (0), a circle at 1.21 AU (1 - 1/1.1 = 0.0909), an eccentric 1 AU orbit (e v = 0.5)
    and the 1 AU circle inclined by 30 deg (Edelbaum, the angle in radians:
    sqrt(2 - 2 cos(pi^2 / 12)) = 0.7996)."""

    class Made:
        elements = pd.DataFrame(
            {
                "designation": ["eccentric", "inclined", "outer", "circle"],
                "a_au": [1.0, 1.0, 1.21, 1.0],
                "e": [0.5, 0.0, 0.0, 0.0],
                "i_deg": [0.0, 30.0, 0.0, 0.0],
            }
        )

    assert nearest_asteroids(4, catalogue=Made()) == ["circle", "outer", "eccentric", "inclined"]
    assert nearest_asteroids(1, catalogue=Made()) == ["circle"]
    # synodic periods with the Earth: infinite at 1 AU; 1.21 AU: T = 486.2 days, 1 / (1/365.256 - 1/486.2) = 1468 days
    assert nearest_asteroids(4, catalogue=Made(), max_synodic_days=1500.0) == ["outer"]
    assert nearest_asteroids(4, catalogue=Made(), max_synodic_days=1400.0) == []


def test_nearest_asteroids_follow_their_rule():
    """The rule of nearest_asteroids, recomputed from the catalogue's elements: the first ten are
    in increasing order of the Edelbaum speed change and no other body has a smaller one."""
    from esail_ocp.missions.orbits import _shipped_mpc

    names = nearest_asteroids(10)
    elements = _shipped_mpc().elements.set_index("designation")
    a, e, i = (elements[k].to_numpy(dtype=float) for k in ("a_au", "e", "i_deg"))
    v = 1.0 / np.sqrt(a)
    dv = pd.Series(np.sqrt(1.0 + v**2 - 2.0 * v * np.cos(0.5 * np.pi * np.radians(i))) + e * v, index=elements.index)
    chosen = dv.loc[names].to_numpy()
    assert len(set(names)) == 10 and np.all(np.diff(chosen) >= 0.0)
    assert chosen[-1] <= dv.drop(names).min()


def test_shipped_many_target_table_follows_its_rule_and_the_lower_bound():
    """docs/data/best_departures_100.csv (docs/data/README.md): its targets are the stated rule's
    100, in its order; every solved flight time is no shorter than its orbit-to-orbit time (the
    phasing only adds constraints; the same lower bound as for Mars above, where the shipped
    table's closest is 0.31 % above it), its dates are in the window and the arrival follows."""
    from pathlib import Path

    table = pd.read_csv(Path(__file__).resolve().parents[1] / "docs" / "data" / "best_departures_100.csv")
    assert list(table["target"]) == nearest_asteroids(100, max_synodic_days=800.0)
    solved = table[table["status"] == "optimal"]
    assert len(solved) >= 99  # a failed target keeps its row with IPOPT's message
    assert (solved["tf_days"] >= solved["orbit_to_orbit_tf_days"] * (1 - 1e-4)).all()
    depart = pd.to_datetime(solved["departure_date"])
    second = pd.Timedelta(seconds=1)  # the dates are written to the second: a date on a bound may round past it
    assert depart.min() >= pd.Timestamp("2030-01-01") - second and depart.max() <= pd.Timestamp("2032-03-11") + second
    flown = (pd.to_datetime(solved["arrival_date"]) - depart).dt.total_seconds() / 86400.0
    assert np.allclose(flown, solved["tf_days"], atol=1.0 / 86400.0 * 2)  # ISO dates to the second
