"""The ``esail-ocp`` command line: JSON output, files, exit statuses."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from esail_ocp.cli import main


def run_cli(*args: str) -> subprocess.CompletedProcess:
    """Run the installed console script (next to this interpreter) as a user would."""
    exe = Path(sys.executable).parent / "esail-ocp"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "esail_ocp"]
    return subprocess.run(cmd + list(args), capture_output=True, text=True, timeout=300)


def exit_status(argv: list[str]) -> int:
    """main()'s return value, or the status of the SystemExit argparse raises on a usage error."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def test_console_script_json_mars():
    proc = run_cli("rendezvous", "--target", "mars", "--json")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == 1  # one JSON object on stdout
    out = json.loads(lines[0])
    assert out["status"] == "optimal"
    # Mengali et al. 2008, "Numerical Simulations": 587 days (whole days; tolerance 1 day)
    assert out["tf_days"] == pytest.approx(587.0, abs=1.0)
    assert out["iterations"] > 0
    ((start, end),) = out["coast_arcs_days"]
    assert end - start == pytest.approx(85.0, abs=5.0)  # Fig. 9, "about 85 days"


def test_rf_au_csv_and_plot(tmp_path, capsys):
    csv, png = tmp_path / "venus.csv", tmp_path / "venus.png"
    code = main(["rendezvous", "--rf-au", "0.723332", "--json", "--csv", str(csv), "--plot", str(png)])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["tf_days"] == pytest.approx(327.0, abs=1.0)  # paper: 327 days
    df = pd.read_csv(csv)
    assert {"t_days", "r_au", "alpha_deg", "throttle", "sail_rate_deg_day"} <= set(df.columns)
    assert df["t_days"].iloc[-1] == pytest.approx(out["tf_days"], rel=1e-9)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["venus.csv", "venus.png"]  # no temp files left
    assert csv.stat().st_mode & 0o044 == 0o044  # readable by others, like any file the user writes


def test_human_readable_output(capsys):
    assert main(["rendezvous", "--target", "venus"]) == 0
    first, second = capsys.readouterr().out.strip().splitlines()
    tf_days = float(first.split("tf = ")[1].split()[0])
    assert tf_days == pytest.approx(327.0, abs=1.0)  # paper: 327 days
    assert first.startswith("rendezvous 1 AU -> 0.723332 AU: tf = ")
    assert "re-simulated" in second


def test_json_reports_resimulation(capsys):
    assert main(["rendezvous", "--target", "mars", "--json"]) == 0
    check = json.loads(capsys.readouterr().out)["verification"]
    # The paper's own boundary tolerances (Mengali et al. 2008, "Numerical Simulations").
    assert check["terminal_radius_error_km"] < 100.0
    assert check["terminal_velocity_error_m_s"] < 0.1
    # canonical: 100 km = 6.7e-7 AU, 0.1 m/s = 3.4e-6 AU/TU
    assert 0.0 < check["final_state_error"] < 3.4e-6
    assert 0.0 < check["max_state_deviation"] < 1e-4


def test_demo_main_job(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    lines = {ln.split(":")[0].strip(): ln for ln in out.splitlines()}
    # Mengali et al. 2008, "Numerical Simulations": 587 and 327 days (whole days; tolerance 1 day)
    mars = float(lines["Earth-Mars"].split("tf =")[1].split()[0])
    venus = float(lines["Earth-Venus"].split("tf =")[1].split()[0])
    assert mars == pytest.approx(587.0, abs=1.0) and venus == pytest.approx(327.0, abs=1.0)
    # each answer is followed by its indirect check: agreement to 1e-4 relative (docs/method.md, section 10)
    checks = [ln for ln in out.splitlines() if "indirect check" in ln]
    assert len(checks) == 2
    for line in checks:
        assert abs(float(line.split("relative difference")[1].split(",")[0])) <= 1e-4
    # and by its refinement: refined and indirect agree to 1e-7 relative (docs/method.md, section 10)
    refined = [ln for ln in out.splitlines() if "refined (switches" in ln]
    assert len(refined) == 2
    for line in refined:
        assert abs(float(line.split("relative difference to the indirect")[1])) <= 1e-7
    assert (tmp_path / "earth_mars_rendezvous.png").read_bytes()[:4] == b"\x89PNG"
    assert len(pd.read_csv(tmp_path / "earth_mars_rendezvous.csv")) > 100
    # the radial part: closed form against collocation, each to 1e-5 (docs/method.md, section 10), and the paper's
    # kappa = 1 values (Mengali et al. 2012, section 4.1 and Table 1, printed digits)
    radial = [ln for ln in out.splitlines() if "closed form beta_min" in ln]
    assert len(radial) == 4
    for line in radial:
        assert abs(float(line.split("relative difference")[1].split(")")[0])) <= 1e-5
    beta = {
        ln.split(",")[0].strip() + ln.split("kappa = ")[1].split(":")[0]: float(ln.split("beta_min = ")[1].split()[0].rstrip(","))
        for ln in radial
    }
    assert beta["distance 1.524 AU1"] == pytest.approx(0.140291, rel=1e-5)
    assert beta["resonance 3:21"] == pytest.approx(0.1776, abs=5.1e-5)


def test_demo_bad_folder(capsys):
    assert main(["demo", "--out", "/no/such/folder"]) == 2
    assert "--out" in capsys.readouterr().err


def test_solver_failure_exits_1(capsys):
    code = main(["rendezvous", "--target", "mars", "--max-iter", "3", "--json"])
    assert code == 1
    captured = capsys.readouterr()
    out = json.loads(captured.out)
    assert out["status"] == "failed" and out["tf_days"] is None
    assert out["message"] == "Maximum_Iterations_Exceeded"
    assert "Maximum_Iterations_Exceeded" in captured.err


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--target", "mars", "--a0-mm-s2", "0"], "--a0-mm-s2"),
        (["--target", "mars", "--a0-mm-s2", "-1"], "--a0-mm-s2"),
        (["--target", "mars", "--a0-mm-s2", "nan"], "--a0-mm-s2 = nan"),
        (["--target", "mars", "--a0-mm-s2", "abc"], "--a0-mm-s2"),
        (["--target", "mars", "--alpha-max-deg", "0"], "--alpha-max-deg = 0.0"),
        (["--target", "mars", "--kappa", "1e308"], "kappa"),
        (["--target", "mars", "--max-iter", "0"], "--max-iter"),
        (["--target", "mars", "--csv", "/"], "is a folder"),
        (["--target", "mars", "--plot", "figure.xyz"], "unknown figure format"),
        (["--target", "mars", "--alpha-max-deg", "90"], "--alpha-max-deg"),
        (["--target", "mars", "--alpha-max-deg", "-5"], "--alpha-max-deg"),
        (["--rf-au", "1.0"], "--rf-au"),
        (["--rf-au", "-2"], "--rf-au"),
        (["--target", "mars", "--kappa", "0"], "kappa"),
        (["--target", "mars", "--nodes", "5"], "nodes"),
        (["--target", "jupiter"], "--target"),
        (["--target", "mars", "--rf-au", "2"], "not allowed with"),
        ([], "required"),
        (["--target", "mars", "--csv", "/no/such/folder/x.csv"], "--csv"),
    ],
)
def test_bad_input_one_line_exit_2(args, needle, capsys):
    assert exit_status(["rendezvous", *args]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], captured.err


def test_bad_input_exit_status_from_shell():
    proc = run_cli("rendezvous", "--target", "mars", "--alpha-max-deg", "95")
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "--alpha-max-deg = 95.0" in proc.stderr and "[0, 90)" in proc.stderr
    proc = run_cli("rendezvous", "--rf-au", "abc")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
