"""Parameter sweeps (the serial engine, continuation, failures, resume).

Reference values and tolerances:
  * Mengali, Quarta & Janhunen 2008, "Numerical Simulations": 587 days to Mars at a0 = 0.5 mm/s^2,
    alpha_max = 20 deg (whole days; tolerance 1 day).
  * A warm-started point solves the same NLP as a cold one: the two flight times agree to IPOPT's
    tolerance (tol = 1e-10 on the scaled problem; 1e-8 relative is a safe bound).
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from esail_ocp import Rendezvous, Sail, solve
from esail_ocp.options import Execution
from esail_ocp.studies.grid import snake_order
from esail_ocp.studies.sweep import SweepOptions, chains, sweep

GRID = {"alpha_max_deg": [20.0, 30.0], "a0_mm_s2": [0.5, 0.75, 1.0]}


@pytest.fixture(scope="module")
def serial_table():
    """``sweep(GRID, execution=Execution("serial"))``, solved once for the tests that need it (per xdist worker)."""
    return sweep(GRID, execution=Execution("serial"))


def test_snake_order_steps_one_parameter_at_a_time():
    grid = {"a": [1, 2, 3], "b": [10, 20], "c": [0, 1, 2, 3]}
    points = snake_order(grid)
    assert len(points) == 24 and len({tuple(p.values()) for p in points}) == 24
    index = [{k: grid[k].index(p[k]) for k in grid} for p in points]
    for a, b in zip(index[:-1], index[1:]):
        assert sum(abs(a[k] - b[k]) for k in grid) == 1
    with pytest.raises(ValueError, match="grid"):
        snake_order({"a": []})


def test_sweep_continues_from_neighbours_and_matches_cold_solves(serial_table):
    table = serial_table
    assert list(table["status"]) == ["optimal"] * 6
    first = table.iloc[0]
    assert (first["alpha_max_deg"], first["a0_mm_s2"]) == (20.0, 0.5)
    assert first["tf_days"] == pytest.approx(587.0, abs=1.0)
    # each continuation chain (one alpha_max, a0 running) starts cold, then warm from its neighbour
    heads = [c[0] for c in chains(snake_order(GRID))]
    assert heads == [0, 3]
    assert not table["dual_warm_start"].iloc[heads].any()
    assert table["dual_warm_start"].drop(index=heads).all()
    for _, row in table.iterrows():
        cold = solve(Rendezvous.to_target("mars"), Sail(row["a0_mm_s2"], row["alpha_max_deg"]))
        assert row["tf_days"] == pytest.approx(cold.tf_days, rel=1e-8)


def test_a_failed_point_is_recorded_and_the_sweep_goes_on():
    table = sweep(
        {"alpha_max_deg": [20.0], "a0_mm_s2": [0.5, -1.0, 1.0]},
        options=SweepOptions(indirect=True),
        execution=Execution("serial"),
    )
    assert list(table["status"]) == ["optimal", "invalid", "optimal"]
    assert "a0_mm_s2" in table["message"].iloc[1]
    # the direct-indirect agreement on the default mesh (docs/method.md, section 10)
    assert table["relative_difference_tf"].dropna().abs().max() <= 1e-4


def _children(pid: int) -> list[int]:
    """Processes whose parent is ``pid`` (Linux /proc; empty elsewhere)."""
    out = []
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            fields = dict(line.split(":\t", 1) for line in status.read_text().splitlines() if ":\t" in line)
        except OSError:
            continue
        if fields.get("PPid", "").strip() == str(pid):
            out.append(int(status.parent.name))
    return out


@pytest.mark.parametrize("backend", ["serial", "processes"])
def test_stopped_sweep_resumes_without_loss_or_duplicates(tmp_path, backend):
    """Kill a sweep midway (SIGKILL), run it again: every point once, the finished ones kept.
    With the processes back-end (the default) the killed parent's workers are orphaned; the rows
    the parent had recorded are what counts."""
    out = tmp_path / "sweep.csv"
    code = (
        "from esail_ocp.options import Execution; from esail_ocp.studies.sweep import sweep; "
        f"sweep({GRID!r}, execution=Execution(backend={backend!r}, out={str(out)!r}))"
    )
    proc = subprocess.Popen([sys.executable, "-c", code])
    seen = 0
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if out.exists():
                seen = len(pd.read_csv(out))  # written whole or not at all: always parseable
                if seen >= 2:
                    break
            time.sleep(0.05)
        helpers = _children(proc.pid)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert 2 <= seen < 6, "the sweep must be stopped midway for this test to mean anything"
    # the killed sweep's helper processes (pool workers, queue manager) end with it
    assert helpers or backend == "serial"
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and any(Path(f"/proc/{pid}").exists() for pid in helpers):
        time.sleep(0.2)
    assert not [pid for pid in helpers if Path(f"/proc/{pid}").exists()], "orphaned sweep workers"
    before = pd.read_csv(out)
    table = sweep(GRID, execution=Execution("serial", out=out))
    after = pd.read_csv(out)
    assert len(table) == len(after) == 6
    assert not after.duplicated(subset=list(GRID)).any()
    # the finished rows are kept as they were (with processes they need not be a prefix of the grid)
    keys = list(GRID)
    kept = after.set_index(keys).loc[before.set_index(keys).index]
    pd.testing.assert_frame_equal(kept, before.set_index(keys), check_dtype=False)
    assert list(after["status"]) == ["optimal"] * 6


def test_out_of_another_sweep_is_refused(tmp_path):
    out = tmp_path / "other.csv"
    pd.DataFrame({"kappa": [1.0], "status": ["optimal"]}).to_csv(out, index=False)
    with pytest.raises(ValueError, match="another sweep"):
        sweep(GRID, execution=Execution("processes", out=out))
    with pytest.raises(ValueError, match="not known"):
        sweep({"voltage_kv": [20.0]})
    assert Path(out).read_text().startswith("kappa")


def test_process_backend_gives_the_serial_table(serial_table):
    """Chains spread over processes: the same rows, in the same (grid) order, bit for bit."""
    serial = serial_table
    parallel = sweep(GRID, execution=Execution("processes", workers=2))
    columns = ["alpha_max_deg", "a0_mm_s2", "status", "tf_days", "iterations", "dual_warm_start"]
    pd.testing.assert_frame_equal(serial[columns], parallel[columns])
    with pytest.raises(ValueError, match="backend"):
        sweep(GRID, execution=Execution("threads"))
    with pytest.raises(ValueError, match="workers"):
        sweep(GRID, execution=Execution("processes", workers=0))


#: Fig. 8b on the coarse grid of fig8a's coarse test (test_figures.py): 4 of the 48 points, the
#: paper's 0.5 mm/s^2, 20 deg among them, two of each parameter for the monotonicity checks. The
#: full 48 points run under -m slow.
FIG8B_COARSE = {"alpha_max_deg": (20.0, 35.0), "a0_mm_s2": (0.5, 1.0)}


def _check_reproduce_fig8b(tmp_path, capsys, points: int) -> None:
    """Mengali et al. 2008, Fig. 8b through the command line: every Earth-Venus point converged and
    confirmed by the indirect solver (to 1e-4, docs/method.md, section 10); the paper's 327 days at a0 = 0.5 mm/s^2,
    20 deg (tolerance 1 day); the minimum time cannot grow with a0 or alpha_max (a larger control
    set contains the smaller one), checked to 1e-6 relative."""
    from esail_ocp.cli import main

    assert main(["reproduce", "fig8b", "--out", str(tmp_path)]) == 0
    assert f"{points} of {points} points converged, {points} confirmed by the indirect solver" in capsys.readouterr().out
    table = pd.read_csv(tmp_path / "fig8b.csv")
    assert len(table) == points and (table["status"] == "optimal").all() and (table["indirect_status"] == "optimal").all()
    assert table["relative_difference_tf"].abs().max() <= 1e-4
    paper = table[(table["a0_mm_s2"] == 0.5) & (table["alpha_max_deg"] == 20.0)]["tf_days"].item()
    assert paper == pytest.approx(327.0, abs=1.0)
    pivot = table.pivot(index="a0_mm_s2", columns="alpha_max_deg", values="tf_days")
    assert (pivot.diff(axis=0).dropna() <= 1e-6 * pivot.iloc[1:]).all().all()
    assert (pivot.diff(axis=1).dropna(axis=1) <= 1e-6 * pivot.iloc[:, 1:]).all().all()
    assert (tmp_path / "fig8b.png").stat().st_size > 10_000
    assert main(["reproduce", "--list"]) == 0 and "fig8a" in capsys.readouterr().out
    assert main(["reproduce", "fig99", "--out", str(tmp_path)]) == 2


def test_reproduce_fig8b(tmp_path, capsys, monkeypatch):
    """Fig. 8b on a coarse grid (the figure's defaults swapped for FIG8B_COARSE), all checks."""
    from dataclasses import replace

    from esail_ocp.studies.figures import FIGURES

    monkeypatch.setitem(FIGURES, "fig8b", replace(FIGURES["fig8b"], parameters={**FIGURES["fig8b"].parameters, **FIG8B_COARSE}))
    _check_reproduce_fig8b(tmp_path, capsys, points=4)


@pytest.mark.slow
def test_reproduce_fig8b_full(tmp_path, capsys):
    """Fig. 8b at full size: 48 Earth-Venus points, the same checks."""
    _check_reproduce_fig8b(tmp_path, capsys, points=48)


def test_dask_local_cluster_gives_the_serial_table(tmp_path, serial_table):
    """The same sweep through a Dask LocalCluster (on loopback) gives the serial table."""
    pytest.importorskip("dask.distributed", reason="dask[distributed] is part of the [test] extra")
    serial = serial_table
    out = tmp_path / "dask.csv"
    distributed = sweep(GRID, execution=Execution("dask", workers=2, out=out))
    columns = ["alpha_max_deg", "a0_mm_s2", "status", "tf_days", "iterations", "dual_warm_start"]
    pd.testing.assert_frame_equal(serial[columns], distributed[columns])
    pd.testing.assert_frame_equal(pd.read_csv(out)[columns], serial[columns], check_dtype=False)
    with pytest.raises(ValueError, match="scheduler"):
        sweep(GRID, execution=Execution(scheduler="tcp://127.0.0.1:8786"))


def test_cli_sweep_table_progress_and_resume(tmp_path, capsys):
    from esail_ocp.cli import main

    out = tmp_path / "table.csv"
    argv = [
        "sweep",
        "--target",
        "venus",
        "--a0-mm-s2",
        "0.5",
        "0.01",
        "--alpha-max-deg",
        "20",
        "--backend",
        "serial",
        "--out",
        str(out),
        "--progress",
    ]
    assert main(argv) == 1  # one failed point (too many revolutions to attempt): recorded, reported, and the exit status says so
    captured = capsys.readouterr()
    assert "1 of 2 points failed" in captured.err and "sweep" in captured.err  # the tqdm bar is on stderr
    first = pd.read_csv(out)
    assert list(first["status"]) == ["optimal", "failed"]
    assert first["tf_days"].iloc[0] == pytest.approx(327.0, abs=1.0)  # Mengali et al. 2008, Venus
    assert main(argv[:-1]) == 1  # resumed from the file: nothing solved again
    pd.testing.assert_frame_equal(pd.read_csv(out), first)
    with pytest.raises(SystemExit) as usage:  # argparse's own usage error
        main(["sweep", "--backend", "threads"])
    assert usage.value.code == 2


def test_parquet_output_resumes_and_bad_suffixes_are_refused(tmp_path):
    """CSV or Parquet, written atomically; a rerun resumes from either."""
    pytest.importorskip("pyarrow", reason="pyarrow is part of the [test] extra")
    out = tmp_path / "sweep.parquet"
    grid = {"alpha_max_deg": [20.0], "a0_mm_s2": [0.5, 1.0]}
    first = sweep(grid, execution=Execution("serial", out=out))
    stored = pd.read_parquet(out)
    assert list(stored["status"]) == ["optimal", "optimal"]
    assert stored["tf_days"].iloc[0] == pytest.approx(587.0, abs=1.0)  # Mengali et al. 2008, Mars
    again = sweep({"alpha_max_deg": [20.0], "a0_mm_s2": [0.5, 1.0, 1.5]}, execution=Execution("serial", out=out))
    assert len(pd.read_parquet(out)) == 3 and not again.duplicated(subset=list(grid)).any()
    # the two points already there were not solved again: their rows are the stored ones
    pd.testing.assert_frame_equal(again.iloc[:2][first.columns].reset_index(drop=True), first, check_dtype=False)
    for bad in ("sweep.xlsx", "sweep"):
        with pytest.raises(ValueError, match="unknown table format"):
            sweep(grid, execution=Execution("processes", out=tmp_path / bad))


def test_retry_failed_solves_recorded_failures_again(tmp_path):
    out = tmp_path / "sweep.csv"
    grid = {"alpha_max_deg": [20.0], "a0_mm_s2": [0.5, 1.0]}
    sweep(grid, execution=Execution("serial", out=out))
    table = pd.read_csv(out)
    table.loc[1, ["status", "tf_days"]] = ["maxiter", float("nan")]  # as a failed point would be stored
    table.to_csv(out, index=False)
    kept = sweep(grid, execution=Execution("serial", out=out))
    assert list(kept["status"]) == ["optimal", "maxiter"]  # by default a recorded point is finished
    retried = sweep(grid, execution=Execution("serial", out=out), retry_failed=True)
    assert list(retried["status"]) == ["optimal", "optimal"]
    assert len(pd.read_csv(out)) == 2
    with pytest.raises(ValueError, match="retry_failed"):
        sweep(grid, execution=Execution("serial"), retry_failed=True)  # nothing to resume from
