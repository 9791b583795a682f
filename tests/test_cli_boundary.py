"""The command line's boundary: bad input is refused before any solve, exit status 2, one line on
stderr naming the flag (not the library's parameter), its value and what is allowed."""

from __future__ import annotations

import time

import pytest

from esail_ocp.cli import main

#: A refusal comes before any solve, so it takes milliseconds in-process; the bound leaves room
#: for a loaded machine and is far below the solves the refusals replace (35-48 s measured).
REFUSAL_S = 2.0
#: A body name that is no planet is looked up in the shipped MPC catalogue, read once per
#: process (2.7 s measured on a loaded machine): a refusal of a name may take that long.
LOOKUP_S = 30.0


@pytest.fixture
def no_solve(monkeypatch):
    """Every solve the commands can start fails the test: a refusal must come first."""

    def solve(*args, **kwargs):
        raise AssertionError("a solve started: the input should have been refused before it")

    # The commands import their solvers when they run, once the input is checked: replace them
    # where they are defined.
    import esail_ocp.direct as direct
    import esail_ocp.direct.core as core
    import esail_ocp.direct.dated as dated
    import esail_ocp.direct.radial as radial
    import esail_ocp.direct.transfer as transfer
    import esail_ocp.studies.departures as departures
    import esail_ocp.studies.sweep as sweep

    for module, name in (
        (core.Problem, "solve"),  # every IPOPT run, wherever a command imports its solver from
        (direct, "solve"),
        (dated, "orbit_to_orbit"),
        (dated, "solve_arriving"),
        (departures, "scan_departures"),
        (transfer, "solve_transfer"),
        (radial, "solve_escape"),
        (radial, "solve_distance"),
        (radial, "solve_resonance"),
        (sweep, "sweep"),
    ):
        monkeypatch.setattr(module, name, solve)


def refused(capsys, argv: list[str], within: float = REFUSAL_S) -> str:
    """The one stderr line of a refusal of ``argv`` (exit 2, nothing on stdout, within ``within`` s)."""
    start = time.perf_counter()
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    elapsed = time.perf_counter() - start
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert code == 2, captured.err
    assert captured.out == "" and len(lines) == 1, captured.err
    assert elapsed < within, f"refused after {elapsed:.2f} s"
    return lines[0]


# -- one mechanism: the library's parameter names rendered as the subcommand's flags -----------


def test_library_parameter_names_are_rendered_as_flags():
    from esail_ocp.cli.flags import with_flags

    flags = {"a0_mm_s2": "--a0-mm-s2", "kappa": "--kappa", "skip_malformed": "--skip-malformed", "out": "--out"}
    switches = {"skip_malformed"}
    assert with_flags("a0_mm_s2 = -1.0 is out of range: must be finite and > 0", flags) == (
        "--a0-mm-s2 = -1.0 is out of range: must be finite and > 0"
    )
    # a plain word is a flag only where it is a parameter (name = value); a snake_case name anywhere
    assert with_flags("kappa = 2.0 with a0_mm_s2 = 0.5 leaves no usable kappa; raise a0_mm_s2", flags) == (
        "--kappa = 2.0 with --a0-mm-s2 = 0.5 leaves no usable kappa; raise --a0-mm-s2"
    )
    assert with_flags("3 malformed records (pass skip_malformed=True to skip them)", flags, switches) == (
        "3 malformed records (pass --skip-malformed to skip them)"
    )
    # file names, quoted column names and attribute paths are left alone; numpy scalars print plain
    assert with_flags("out = '/tmp/a0_mm_s2.csv' has no column(s) ['a0_mm_s2']", flags) == (
        "--out = '/tmp/a0_mm_s2.csv' has no column(s) ['a0_mm_s2']"
    )
    assert with_flags("v0_v = np.float64(76702.2) is out of\n  range", {}) == "v0_v = 76702.2 is out of range"


@pytest.mark.parametrize(
    "argv, name, flag",
    [
        (["transfer", "--to", "mars", "--a0-mm-s2", "1"], "step_days", "--scan-step-days"),
        (["transfer", "--to", "mars", "--a0-mm-s2", "1"], "depart_days", "--depart"),
        (["transfer", "--to", "mars", "--a0-mm-s2", "1"], "origin", "--from"),
        (["transfer", "--to", "mars", "--a0-mm-s2", "1"], "target", "--to"),
        (["transfer", "--to-elements", "1.5", "0", "1", "0", "0", "--a0-mm-s2", "1"], "target", "--to-elements"),
        (["rendezvous", "--target", "mars"], "target", "--target"),
        (["reproduce", "mqa2012-table2"], "out_dir", "--out"),
        (["reproduce", "mqa2012-table2"], "parameters['catalogue']", "--catalogue"),
        (["design", "--wire-radius-um", "10"], "rho_w_kg_m3", "--rho-w-kg-m3"),
    ],
)
def test_each_subcommand_knows_the_flag_of_a_library_name(argv, name, flag):
    from esail_ocp.cli.flags import flags_of
    from esail_ocp.cli.main import _build_parser

    parser = _build_parser()
    flags, _ = flags_of(parser, parser.parse_args(argv))
    assert flags[name] == flag


# -- sweep: every point's mission and sail built before the sweep starts -----------------------


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--a0-mm-s2", "-1"], "--a0-mm-s2 = -1.0 is out of range"),
        (["--a0-mm-s2", "nan"], "--a0-mm-s2 = nan is out of range"),
        (["--a0-mm-s2", "0.5", "1", "-2"], "--a0-mm-s2 = -2.0 is out of range"),
        (["--rf-au", "0"], "--rf-au = 0.0 is out of range"),
        (["--kappa", "inf"], "--kappa = inf is out of range"),
        (["--alpha-max-deg", "100"], "--alpha-max-deg = 100.0 is out of range"),
        (["--alpha-max-deg", "0"], "--alpha-max-deg = 0.0 is out of range"),
        (["--rf-au", "1e6"], "--a0-mm-s2 = 0.5 leaves no usable thrust"),  # the first guess's own check
        (["--retry-failed"], "--retry-failed is out of range without --out"),
    ],
)
def test_sweep_refuses_a_bad_grid_value_before_it_starts(capsys, no_solve, args, needle):
    line = refused(capsys, ["sweep", "--backend", "serial", *args])
    assert needle in line


def test_sweep_refuses_an_out_table_it_cannot_read(capsys, no_solve, tmp_path):
    out = tmp_path / "table.csv"
    out.write_bytes(bytes(range(256)) * 8)  # not UTF-8, not a table
    line = refused(capsys, ["sweep", "--backend", "serial", "--out", str(out)])
    assert f"--out = {str(out)!r} is not a CSV table" in line  # esail_ocp.io.read_table's words, naming the flag


# -- transfer between bodies on dates: the whole date span checked first -----------------------

DATED = ["transfer", "--to", "mars", "--a0-mm-s2", "1"]


@pytest.mark.parametrize(
    "args, needle",
    [
        # at the very end of the elements' validity: any flight arrives after it
        (["--depart", "2051-01-01"], "--depart = '2051-01-01' is out of range: a flight of at least"),
        (["--depart", "2051-01-01", "--flyby"], "--depart = '2051-01-01' is out of range: any flight arrives after"),
        (["--depart", "2060-01-01"], "--depart = '2060-01-01' is out of range for Earth-Moon barycentre"),
        (["--depart", "2049-01-01", "--window-days", "1000"], "--window-days = 1000 is out of range with --depart 2049-01-01"),
        (["--depart", "2050-01-01", "--window-days", "300"], "--window-days = 300 is out of range with --depart 2050-01-01"),
        (["--depart", "2030-01-01", "--arrive", "2060-01-01"], "--arrive = '2060-01-01' is out of range for Mars"),
        (["--depart", "2030-01-01", "--window-days", "100", "--scan", "--scan-step-days", "-1"], "--scan-step-days = -1.0"),
        (["--depart", "2030-01-01", "--window-days", "100", "--scan", "--scan-step-days", "0"], "--scan-step-days = 0.0"),
        (["--depart", "2030-01-01", "--window-days", "100", "--scan", "--scan-step-days", "nan"], "--scan-step-days = nan"),
        (["--depart", "2030-01-01", "--window-days", "5", "--scan"], "--scan-step-days = 10.0"),
    ],
)
def test_dated_transfer_refuses_dates_before_any_solve(capsys, no_solve, args, needle):
    line = refused(capsys, [*DATED, *args])
    assert needle in line
    assert "depart_days" not in line and "step_days" not in line.replace("--scan-step-days", "")


def test_the_latest_departure_leaves_room_for_the_shortest_flight():
    from esail_ocp import Sail, body_transfer
    from esail_ocp.constants import TU_DAYS
    from esail_ocp.missions.dated import EARLIEST_FLIGHT_FRACTION
    from esail_ocp.missions.ephemeris import parse_date

    sail = Sail(1.0, 20.0)
    mission = body_transfer("earth", "mars", "2030-01-01")
    flight = mission.earliest_flight_days(sail)
    assert flight == pytest.approx(EARLIEST_FLIGHT_FRACTION * TU_DAYS * mission.flight_time_estimate(sail))
    assert mission.latest_departure_days(sail) == pytest.approx(parse_date("2050-12-31") + 1.0 - flight)
    # a flyby or a launcher may beat the orbit-to-orbit optimum: only "a flight takes time" is assumed
    assert body_transfer("earth", "mars", "2030-01-01", flyby=True).earliest_flight_days(sail) == 0.0
    assert body_transfer("earth", "mars", "2030-01-01", launch_v_inf_km_s=3.0).earliest_flight_days(sail) == 0.0
    assert body_transfer("earth", "433 Eros", "2030-01-01").latest_departure_days(sail) is None  # no end


def test_scan_step_is_checked_by_one_function():
    from esail_ocp.missions.dated import MIN_STEP_DAYS, check_step

    assert check_step("--scan-step-days", MIN_STEP_DAYS, 10.0) == MIN_STEP_DAYS
    for bad in (-1.0, 0.0, float("nan"), 10.5):
        with pytest.raises(ValueError, match="--scan-step-days"):
            check_step("--scan-step-days", bad, 10.0)


# -- rendezvous: the constructors run before the solve --------------------------------------


@pytest.mark.parametrize("a0, shown", [("-1", "-1.0"), ("nan", "nan"), ("0", "0.0")])
def test_rendezvous_refuses_a_bad_a0_naming_the_flag(capsys, no_solve, a0, shown):
    line = refused(capsys, ["rendezvous", "--target", "mars", "--a0-mm-s2", a0])
    assert f"--a0-mm-s2 = {shown} is out of range" in line


# -- orbital elements: which orbit, which element; plain numbers ------------------------------


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--to-elements", "1.5", "1.2", "0", "0", "0"], "--to-elements 1.5 1.2 0 0 0: E = 1.2 is out of range"),
        (["--from-elements", "1.5", "0.1", "200", "0", "0", "--to", "mars"], "--from-elements 1.5 0.1 200 0 0: I_DEG = 200.0"),
        (["--from-elements", "nan", "0", "0", "0", "0", "--to", "mars"], "--from-elements nan 0 0 0 0: A_AU = nan"),
        (["--to-elements", "1e6", "0.1", "0", "inf", "0"], "--to-elements 1e+06 0.1 0 inf 0: NODE_DEG = inf"),
    ],
)
def test_element_errors_name_the_orbit_and_the_element(capsys, no_solve, args, needle):
    line = refused(capsys, ["transfer", "--a0-mm-s2", "1", *args])
    assert needle in line


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--to", "no such body"], "--to = 'no such body'"),
        (["--from", "no such body", "--to", "mars"], "--from = 'no such body'"),
        (["--to", "no such body", "--depart", "2030-01-01"], "--to = 'no such body'"),
        (["--from", "no such body", "--to", "mars", "--depart", "2030-01-01"], "--from = 'no such body'"),
    ],
)
def test_an_unknown_body_names_its_flag(capsys, no_solve, args, needle):
    line = refused(capsys, ["transfer", "--a0-mm-s2", "1", *args], within=LOOKUP_S)
    assert needle in line and "query" not in line


def test_a_message_prints_plain_numbers(capsys, no_solve):
    # the sheath model's message carries a numpy number (esail_ocp.models.physics)
    argv = ["design", "--wire-radius-um", "10", "--payload-fraction", "0.5", "--v-sw-km-s", "1e6"]
    line = refused(capsys, argv)
    assert "v0_v = 76702.2" in line and "np." not in line


# -- options that would do nothing are refused -------------------------------------------------


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["escape", "--max-powered-days", "100"], "--max-powered-days = 100.0 is out of range without --direct"),
        (["distance", "--distance-au", "2", "--max-powered-days", "100"], "without --direct"),
        (["escape", "--direct", "--max-powered-days", "-1"], "--max-powered-days = -1.0 is out of range"),
        (["rendezvous", "--target", "mars", "--indirect-max-iterations", "5"], "--indirect-max-iterations = 5"),
        (["transfer", "--to", "mars", "--a0-mm-s2", "1", "--indirect-max-iterations", "5"], "without --indirect"),
    ],
)
def test_an_option_that_would_do_nothing_is_refused(capsys, no_solve, argv, needle):
    line = refused(capsys, argv)
    assert needle in line


def test_theta0_is_refused_on_a_circular_parking_orbit_only(capsys, no_solve):
    """A circle has no perihelion: the switch-on angle would be dropped without a word
    (esail_ocp.analytic.parking sets it to 0); on an ellipse it is the closed form's input."""
    line = refused(capsys, ["escape", "--theta0-deg", "30"])
    assert "--theta0-deg = 30.0 is out of range with --e0 0" in line
    assert "--theta0-deg = 10.0" in refused(capsys, ["resonance", "--ratio", "3:2", "--theta0-deg", "10"])
    assert main(["escape", "--e0", "0.2", "--theta0-deg", "30", "--json"]) == 0
    assert '"theta0_deg": 30.0' in capsys.readouterr().out


def test_an_ephemeris_message_prints_plain_numbers():
    import numpy as np

    from esail_ocp.missions.ephemeris import Ephemeris

    with pytest.raises(ValueError, match=r"e of x = 2\.0 is out of range") as refusal:
        Ephemeris("x", 0.0, (np.float64(1.5), np.float64(2.0), 0.0, 0.0, 0.0, 0.0))
    assert "np." not in str(refusal.value)


# -- found by the generated harness (tests/test_hostile_cli.py) ---------------------------------


@pytest.mark.parametrize(
    "argv, flag",
    [
        (["transfer", "--to", "mars", "--a0-mm-s2", "1", "--depart", "2030-01-01", "--window-days=--"], "--window-days"),
        (["sweep", "--target", "mars", "--a0-mm-s2=--"], "--a0-mm-s2"),
        (["rendezvous", "--target", "mars", "--max-iter=--"], "--max-iter"),
    ],
)
def test_an_option_given_only_a_double_dash_is_refused(capsys, no_solve, argv, flag):
    """argparse drops a value "--" and handed the option an empty list unconverted (a TypeError
    traceback for --window-days, a list where a number belongs elsewhere): a missing value."""
    line = refused(capsys, argv)
    assert f"argument {flag}: expected a value" in line


@pytest.mark.parametrize("value", ["inf", "nan", "-1"])
def test_a_window_of_no_finite_length_is_refused(capsys, no_solve, value):
    line = refused(capsys, ["transfer", "--to", "mars", "--a0-mm-s2", "1", "--depart", "2030-01-01", f"--window-days={value}"])
    assert line.startswith("esail-ocp: error: --window-days = ")


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["nea", "--q", "-1"], "--q = '-1' is out of range"),
        (["nea", "--kappa", "inf"], "--kappa = inf is out of range"),
    ],
)
def test_the_nea_study_refuses_its_inputs_before_reading_the_catalogue(capsys, monkeypatch, argv, needle):
    from esail_ocp.data import catalogues

    def read(*args, **kwargs):
        raise AssertionError("the catalogue was read before the input was refused")

    monkeypatch.setattr(catalogues, "read_catalogue", read)
    assert needle in refused(capsys, argv)


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["transfer", "--to", "mars", "--a0-mm-s2", "1", "--longitudes-deg", "nan"], "--longitudes-deg = nan"),
        (["design", "--wire-radius-um", "10", "--v-sw-km-s", "-1"], "--v-sw-km-s = -1.0"),
    ],
)
def test_library_names_of_other_spelling_name_their_flag(capsys, no_solve, argv, needle):
    assert needle in refused(capsys, argv)
