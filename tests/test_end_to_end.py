"""End-to-end: every problems/ script, every notebook and the benchmarks (the README's and the site's code: test_docs)."""

from __future__ import annotations

import importlib.util
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = sorted((ROOT / "problems").glob("*.py"))
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

# Published flight times the scripts must reproduce, Mengali et al. 2008, "Numerical Simulations"
# (whole days; tolerance 1 day).
PAPER_TF_DAYS = {"rendezvous_earth_mars": 587.0, "rendezvous_earth_venus": 327.0}


def _load(path: Path):
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses defined in a script look their module up here
    spec.loader.exec_module(module)
    return module


def test_there_is_something_to_run():
    assert PROBLEMS and NOTEBOOKS


#: Scripts whose main() takes minutes: run with -m slow; each has a fast test of its own below.
SLOW_PROBLEMS = {
    "dates_earth_mars",
    "rendezvous_fig13",
    "rendezvous_attitude_model",
    "transfer_earth_mars",
    "transfer_earth_eros",
    "transfer_inclination_sweep",
}


@pytest.mark.parametrize(
    "path",
    [pytest.param(p, marks=pytest.mark.slow) if p.stem in SLOW_PROBLEMS else p for p in PROBLEMS],
    ids=lambda p: p.stem,
)
def test_problem_script(path, tmp_path):
    module = _load(path)
    assert callable(module.setup) and callable(module.main)
    figure = tmp_path / f"{path.stem}.png"
    solution = module.main(str(figure))
    assert solution.success
    if path.stem in PAPER_TF_DAYS:
        assert solution.tf_days == pytest.approx(PAPER_TF_DAYS[path.stem], abs=1.0)
    else:
        # the radial-mission scripts name their published reference value and its source
        reference = module.REFERENCE
        if reference is not None:
            assert reference["source"]
            assert module.figure_of_merit(solution) == pytest.approx(reference["value"], rel=reference["rel_tol"])
    assert figure.stat().st_size > 10_000


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes(path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(path, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), "commit notebooks without outputs"
    nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}).execute()


#: Notebooks with a quick variant, run in full only under -m slow.
QUICK_NOTEBOOKS = (
    "02_rendezvous",
    "03_radial_missions",
    "04_direct_vs_indirect",
    "06_near_earth_asteroids",
    "07_three_dimensions",
)


@pytest.mark.slow
@pytest.mark.parametrize("name", QUICK_NOTEBOOKS)
def test_notebook_executes_in_full(name, monkeypatch):
    monkeypatch.setenv("ESAIL_OCP_QUICK", "0")
    test_notebook_executes(ROOT / "notebooks" / f"{name}.ipynb")


def _run_benchmark(script: str, *args: str) -> dict:
    """Run a benchmarks/ script; return the JSON object on its last line."""
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), *args], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_benchmark_quick():
    """Small, always-run version of benchmarks/bench_rendezvous.py (one cold run, no rockit)."""
    result = _run_benchmark("bench_rendezvous.py", "--quick", "--no-rockit")
    assert result["esail_ocp_s"] > 0
    assert result["esail_ocp_tf_days"] == pytest.approx(587.0, abs=1.0)  # paper value, as above
    assert result["esail_ocp_tf_rel_error"] < 1e-4  # the mesh-convergence criterion (docs/method.md, section 10)
    assert result["speedup_vs_rockit"] is None
    # measured and reported (the targets are judged on the full run: one quick run is too noisy)
    assert result["ipopt_iterations"] > 0
    breakdown = result["cold_overhead_breakdown"]
    assert breakdown["solver_origin"] == "disk"  # the earlier process filled the cache
    assert result["cold_overhead_ratio"] == pytest.approx(breakdown["total_s"] / breakdown["ipopt_s"], rel=0.05)
    parts = breakdown["solver_s"] + breakdown["solve_call_s"] + breakdown["pack_s"] + breakdown["resimulation_s"]
    assert parts <= breakdown["total_s"] * (1 + 1e-9)  # the parts are inside the whole


def test_cli_benchmark_quick():
    """Small, always-run version of benchmarks/bench_cli.py: every case ends with its expected exit
    status (a refused input with 2), and the times are measured and reported (the 0.3 s target is
    judged on the full run: two quick runs on a shared machine are too noisy)."""
    result = _run_benchmark("bench_cli.py", "--quick")
    assert result["repeats"] == 2
    assert 0 < result["interpreter_s"] < result["refusal_s"]
    assert result["refusal_over_interpreter"] == pytest.approx(result["refusal_s"] / result["interpreter_s"])


def test_ci_runs_the_readme_test_command():
    """.ci/run calls exactly the README's "install everything and run the tests" command."""
    readme = (ROOT / "README.md").read_text()
    commands = re.findall(r"```bash\n(.*?)\n```", readme, flags=re.S)
    lines = [ln for c in commands for ln in c.splitlines() if not ln.startswith("#")]  # a block may say why it is not executed
    test_command = next(ln for ln in lines if "pytest" in ln)
    ci_lines = [ln.strip() for ln in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert test_command.strip() in ci_lines


def test_indirect_benchmark_quick():
    """Small, always-run version of benchmarks/bench_indirect.py (the paper's two cases)."""
    result = _run_benchmark("bench_indirect.py", "--quick")
    # the indirect benchmark's acceptance criteria (docs/method.md, section 10)
    assert result["cases"] == result["converged"] == 2
    assert result["max_abs_relative_difference_tf"] <= 1e-4
    assert result["max_residual"] < 1e-9
    assert result["max_h_error"] <= 1e-8


def test_radial_benchmark_quick():
    """Small, always-run version of benchmarks/bench_radial.py."""
    result = _run_benchmark("bench_radial.py", "--quick")
    # the radial benchmark's acceptance criteria (docs/method.md, section 10)
    assert result["minima"] == result["minima_converged"] == 4
    assert result["max_abs_relative_difference_beta"] <= 1e-5
    assert result["steered"] == result["steered_converged"] == 2
    assert result["max_abs_relative_difference_tf"] <= 1e-4


def test_refine_benchmark_quick():
    """Small, always-run version of benchmarks/bench_refine.py (the paper's two cases)."""
    result = _run_benchmark("bench_refine.py", "--quick")
    # the refinement's acceptance criteria (docs/method.md, section 10), against the indirect extremal
    assert result["cases"] == result["refined_and_confirmed"] == 2
    assert result["max_abs_rel_tf_refined"] <= 1e-7
    assert result["max_switch_diff_days"] <= 1e-3
    assert result["max_final_state_error"] <= 1e-6
    # the primal-dual warm start saves IPOPT iterations on a continuation step
    assert all(d < p for d, p in zip(result["warm_start_iterations_primal_dual"], result["warm_start_iterations_primal"]))


def test_fig13_script_quick(tmp_path):
    """The Fig. 13 procedure of problems/rendezvous_fig13.py on 2.7 and 2.8 AU, where the plain solve
    stops being the fastest (no published numbers: every point is confirmed by the indirect
    solver to the refined-indirect 1e-7 (docs/method.md, section 10), and the flight time must increase with r_f).
    The whole curve runs under -m slow (test_problem_script[rendezvous_fig13])."""
    module = _load(ROOT / "problems" / "rendezvous_fig13.py")
    result = module.main(str(tmp_path / "fig13.png"), rf_values=(2.7, 2.8))
    assert result.success, result.to_dataframe()
    best = result.best()
    assert all(c.confirmed for c in best.values())
    # At 2.8 AU the plain solve lands on a slower local optimum (two coast arcs); the family
    # carried by continuation from 2.7 AU is faster, and confirmed.
    table = result.to_dataframe()
    at = table[table["rf_au"] == 2.8]
    plain = at[at["source"] == "plain"]
    assert at[at["best"]]["source"].item() != "plain"
    assert at[at["best"]]["tf_days"].item() < plain["tf_days"].min()
    assert (tmp_path / "fig13.png").stat().st_size > 10_000


@pytest.mark.parametrize("name, start_deg", [("transfer_earth_mars", 90.0), ("transfer_earth_eros", 120.0)])
def test_transfer_scripts_quick(name, start_deg, tmp_path, capsys):
    """problems/transfer_earth_mars.py and transfer_earth_eros.py from one start of their scan (the
    twelve run under -m slow, test_problem_script): no published numbers, so the direct answers
    are checked by the 3D indirect solution to the issue's criteria, <= 1e-4 plain and <= 1e-7
    refined, and re-simulated to a final-state error <= 1e-6."""
    module = _load(ROOT / "problems" / f"{name}.py")
    result = module.main(str(tmp_path / f"{name}.png"), longitudes_deg=(start_deg,))
    assert result.success, result.summary(name)
    row = result.row()
    assert abs(row["rel_plain"]) <= 1e-4 and abs(row["rel_refined"]) <= 1e-7
    assert row["fse_plain"] <= 1e-6 and row["fse_refined"] <= 1e-6
    assert "refined:" in capsys.readouterr().out
    assert (tmp_path / f"{name}.png").stat().st_size > 10_000


def test_dates_script_quick(tmp_path, capsys):
    """problems/dates_earth_mars.py on [2031-05-05, 2031-06-04] every 15 days, its orbit-to-orbit
    reference from the 4 starts of the many-target search (the 2030-2032 window every 10 days, the
    reference from 12 starts, runs under -m slow): the free-date optimum, refined, agrees with the
    indirect solution to 1e-7 and is re-simulated to a final-state error <= 1e-6; the figure is drawn."""
    from esail_ocp.studies.departures import TARGET_REFERENCE_LONGITUDES_DEG

    module = _load(ROOT / "problems" / "dates_earth_mars.py")
    result = module.main(
        str(tmp_path / "dates.png"),
        step_days=15.0,
        start="2031-05-05",
        end="2031-06-04",
        reference_longitudes_deg=TARGET_REFERENCE_LONGITUDES_DEG,
    )
    assert result.success
    assert abs(result.indirect.tf_days - result.best.tf_days) / result.best.tf_days <= 1e-7
    assert result.best.verification.final_state_error <= 1e-6
    assert "indirect:" in capsys.readouterr().out
    assert (tmp_path / "dates.png").stat().st_size > 10_000


def test_targets_benchmark_quick(capsys):
    """benchmarks/bench_targets.py --quick: two targets on two processes, on Dask and serially; the tables agree."""
    module = _load(ROOT / "benchmarks" / "bench_targets.py")
    result = module.main(["--quick"])
    assert result["tables_agree"] and result["targets"] == 2
    assert result["processes_over_serial"] > 0.0 and result["dask_over_serial"] > 0.0
    assert "processes / serial" in capsys.readouterr().out


def test_inclination_sweep_script_quick(tmp_path):
    """problems/transfer_inclination_sweep.py on two inclinations from two starts (the whole
    2-30 deg curve runs under -m slow): every point confirmed by the indirect solution, the flight
    time increasing with the inclination."""
    module = _load(ROOT / "problems" / "transfer_inclination_sweep.py")
    sweep = module.main(str(tmp_path / "sweep.png"), inclinations_deg=(6.0, 10.0), longitudes_deg=(0.0, 90.0))
    assert sweep.success, sweep.to_dataframe().to_string()
    assert (tmp_path / "sweep.png").stat().st_size > 10_000


def test_sweep_benchmark_quick():
    """Small, always-run version of benchmarks/bench_sweep.py (3 Earth-Venus points in one chain, serial
    cold and warm; the parallel backends' tables are compared with the serial one in tests/test_sweep.py)."""
    result = _run_benchmark("bench_sweep.py", "--quick")
    assert result["points"] == 3 and result["failed"] == 0 and result["not_confirmed"] == 0
    assert result["iterations_warm"] < result["iterations_cold"]  # continuation saves iterations
    assert result["max_rel_difference_serial_parallel"] is None and result["max_rel_difference_serial_dask"] is None
    # measured and reported (the target is judged on the full run): over warm-started points only
    assert result["warm_overhead_points"] > 0 and math.isfinite(result["warm_overhead_ratio"])


def test_cone3d_benchmark_quick():
    """Small, always-run version of benchmarks/bench_cone3d.py: the default "pair" form on the
    coplanar Earth-Mars case converges with both barrier updates to Mengali et al. 2008's 587 days
    (whole days: tolerance 1 day), inside the cone to round-off."""
    result = _run_benchmark("bench_cone3d.py", "--quick")
    assert result["summary"]["pair"]["monotone"]["converged"] == result["summary"]["pair"]["adaptive"]["converged"] == 1
    for row in result["rows"]:
        assert row["tf_days"] == pytest.approx(587.0, abs=1.0)
        assert row["cone_violation_deg"] < 1e-3  # IPOPT's constraint tolerance on throttled-down samples


def test_3d_speed_benchmark_quick():
    """Small, always-run version of benchmarks/bench_3d_speed.py: both models solve the paper's
    Earth-Mars case (587 days, tolerance 1 day) and the ratio is measured (the target is judged on
    the full run)."""
    result = _run_benchmark("bench_3d_speed.py", "--repeats", "1")
    assert result["tf_days_planar"] == pytest.approx(587.0, abs=1.0)
    assert result["tf_days_3d"] == pytest.approx(587.0, abs=1.0)
    assert result["tf_days_3d_cartesian"] == pytest.approx(587.0, abs=1.0)
    assert result["ratio_3d_planar"] > 0 and isinstance(result["meets_target"], bool)
    assert result["ratio_3d_cartesian_planar"] > 0


def test_attitude_model_script_quick(tmp_path, capsys):
    """problems/rendezvous_attitude_model.py on two steps, 1 and 0.8 mm/s^2 (the whole walk, down to
    0.5, runs under -m slow in test_problem_script): no published numbers, so the refined solution
    at 0.8 must be the indirect extremal shot from it to 1e-7 (docs/refinement.md; measured
    1.7e-9), the walk's plain solve within 1e-4 of it, and both are drawn."""
    module = _load(ROOT / "problems" / "rendezvous_attitude_model.py")
    refined = module.main(str(tmp_path / "attitude.png"), steps_a0_mm_s2=(1.0, 0.8))
    assert refined.success and refined.sail.a0_mm_s2 == 0.8
    a0, plain, again, indirect = module.continued_family(refined.mission, (1.0, 0.8))[-1]
    assert a0 == 0.8 and indirect.success
    assert again.tf_days == pytest.approx(indirect.tf_days, rel=1e-7)
    assert plain.tf_days == pytest.approx(indirect.tf_days, rel=1e-4)
    assert "refined - indirect" in capsys.readouterr().out
    assert (tmp_path / "attitude.png").stat().st_size > 10_000
