"""Benchmark: the first paper's Fig. 8 sweep, warm against cold and serial against parallel.

Fig. 8 of Mengali, Quarta & Janhunen 2008 is 2 targets (Mars, Venus) x 4 cone angles (20, 25,
30, 35 deg) x 12 accelerations (0.5 to 6 mm/s^2): 96 direct solves, each checked by the indirect
solver. The sweep runs four ways in one process: serial and cold (every point from the
mission's own guess), serial with continuation (each point warm-started from its neighbour),
with continuation on every core (processes), and the same on a Dask LocalCluster of one worker
per core. It prints the wall times, IPOPT iterations and failures. The
last line is one JSON object.

On the warm serial run it also prints the direct solves' own overhead: their whole time (the
solver from memory, IPOPT, packing, re-simulation) over IPOPT's own time, summed over the
warm-started points (target <= 1.2). Without ``--quick``, the serial warm sweep with indirect
checks runs again, in a new process each, for this tree and for the previous main
(``PREVIOUS_MAIN``, checked out in a git worktree, its hash printed), alternately.

Targets: <= 60 s for the whole sweep with indirect checks on the project's 2-core machine; the
warm overhead ratio <= 1.2; faster than the previous main.

    python benchmarks/bench_sweep.py            # the 96-point sweep, four ways, and the previous main
    python benchmarks/bench_sweep.py --quick    # 1 x 1 x 3 points (Earth-Venus), serial only, for the test suite
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from esail_ocp.constants import R_MARS_AU, R_VENUS_AU
from esail_ocp.options import Execution
from esail_ocp.studies.figures_mengali2008 import FIG8_A0_MM_S2, FIG8_ALPHA_MAX_DEG
from esail_ocp.studies.sweep import SweepOptions, sweep

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _previous_main import PREVIOUS_MAIN, compare_with_previous  # noqa: E402 -- the benchmarks' shared helper

TARGET_WARM_OVERHEAD = 1.2

#: Run in a new process: the serial warm sweep with indirect checks; prints its wall time.
NEW_PROCESS_SWEEP = """
import json, sys, time
from pathlib import Path
import esail_ocp
# The tree's own layout (an editable install may resolve a subpackage missing from an older tree
# to this one, so the tree is asked, not the import system).
if (Path(esail_ocp.__file__).parent / "studies").is_dir():
    from esail_ocp.studies import sweep as module
else:  # the previous main's flat layout
    from esail_ocp import sweep as module
grid = json.loads(sys.argv[1])
t0 = time.perf_counter()
if hasattr(module, "SweepOptions"):  # the options objects of this tree
    from esail_ocp.options import Execution

    options = module.SweepOptions(indirect=True, continuation=True)
    table = module.sweep(grid, options=options, execution=Execution("serial"))
else:  # a previous main's keywords
    table = module.sweep(grid, indirect=True, continuation=True, backend="serial")
print(json.dumps({"wall_s": time.perf_counter() - t0, "optimal": int((table["status"] == "optimal").sum())}))
"""


def new_process_sweep(grid: dict, tree: Path, scratch: Path) -> float:
    """:data:`NEW_PROCESS_SWEEP` in a fresh interpreter on ``tree``; its wall time."""
    env = {**os.environ, "PYTHONPATH": str(tree), "ESAIL_OCP_CACHE_DIR": str(scratch)}
    out = subprocess.run(
        [sys.executable, "-c", NEW_PROCESS_SWEEP, json.dumps(grid)],
        capture_output=True,
        text=True,
        env=env,
        cwd=str(tree),
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])["wall_s"]


def warm_overhead(table) -> dict:
    """The warm-started points' direct time over their IPOPT time."""
    warm = table[(table["status"] == "optimal") & table["dual_warm_start"].astype(bool)]
    total, ipopt = float(warm["direct_s"].sum()), float(warm["ipopt_s"].sum())
    per_point = (warm["direct_s"] / warm["ipopt_s"]).to_numpy()
    return {
        "points": len(warm),
        "ratio": total / ipopt if ipopt > 0 else float("nan"),
        "median_point_ratio": float(statistics.median(per_point)) if len(per_point) else float("nan"),
        "direct_s": total,
        "ipopt_s": ipopt,
    }


def run(grid: dict, label: str, continuation: bool, execution: Execution) -> dict:
    t0 = time.perf_counter()
    table = sweep(grid, options=SweepOptions(indirect=True, continuation=continuation), execution=execution)
    wall = time.perf_counter() - t0
    return {
        "mode": label,
        "points": len(table),
        "failed": int((table["status"] != "optimal").sum()),
        "not_confirmed": int((table["indirect_status"] != "optimal").sum()),
        "ipopt_iterations": int(table["iterations"].sum()),
        "wall_s": wall,
        "tf_days": table["tf_days"].tolist(),
        "table": table,
    }


def main() -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick", action="store_true", help="1 x 1 x 3 points, serial cold and warm only, no previous-main comparison"
    )
    parser.add_argument("--previous", default=PREVIOUS_MAIN, help="the commit to compare with (default %(default)s)")
    parser.add_argument("--repeats", type=int, default=1, help="runs of each version in the comparison")
    args = parser.parse_args()
    if args.quick:
        # three neighbouring points of Fig. 8's own a0 grid, so continuation has its real steps (one
        # chain, Earth-Venus, for the test suite's time; on Earth-Mars these three save no iterations)
        grid = {"rf_au": [R_VENUS_AU], "alpha_max_deg": [20.0], "a0_mm_s2": [1.0, 1.5, 2.0]}
    else:
        grid = {"rf_au": [R_VENUS_AU, R_MARS_AU], "alpha_max_deg": list(FIG8_ALPHA_MAX_DEG), "a0_mm_s2": list(FIG8_A0_MM_S2)}
    rows = [
        run(grid, "serial, cold", False, Execution("serial")),
        run(grid, "serial, warm", True, Execution("serial")),
    ]
    if not args.quick:  # the quick run leaves the parallel backends to tests/test_sweep.py, which compares their tables
        rows += [
            run(grid, "processes, warm", True, Execution("processes")),
            run(grid, "dask, warm", True, Execution("dask", workers=os.cpu_count())),
        ]
    for r in rows:
        print(
            f"{r['mode']:16s} {r['points']:4d} points, {r['failed']} failed, {r['not_confirmed']} not confirmed, "
            f"{r['ipopt_iterations']:6d} IPOPT iterations, {r['wall_s']:6.1f} s"
        )
    cold, warm = rows[:2]
    parallel, dask = rows[2:] if len(rows) == 4 else (None, None)
    overhead = warm_overhead(warm["table"])
    print(
        f"warm serial: {overhead['points']} warm-started direct solves took {overhead['direct_s']:.2f} s, IPOPT's own "
        f"{overhead['ipopt_s']:.2f} s: ratio {overhead['ratio']:.3f} (median per point {overhead['median_point_ratio']:.3f}; "
        f"target <= {TARGET_WARM_OVERHEAD})"
    )
    same = None if parallel is None else max(abs(a - b) / b for a, b in zip(warm["tf_days"], parallel["tf_days"]))
    same_dask = None if dask is None else max(abs(a - b) / b for a, b in zip(warm["tf_days"], dask["tf_days"]))
    result = {
        "points": warm["points"],
        "failed": max(r["failed"] for r in rows),
        "not_confirmed": max(r["not_confirmed"] for r in rows),
        "cold_serial_s": cold["wall_s"],
        "warm_serial_s": warm["wall_s"],
        "warm_parallel_s": None if parallel is None else parallel["wall_s"],
        "warm_dask_s": None if dask is None else dask["wall_s"],
        "iterations_cold": cold["ipopt_iterations"],
        "iterations_warm": warm["ipopt_iterations"],
        "max_rel_difference_serial_parallel": same,
        "max_rel_difference_serial_dask": same_dask,
        "target_s": 60.0,
        "warm_overhead_points": overhead["points"],
        "warm_overhead_ratio": overhead["ratio"],
        "warm_overhead_median_point_ratio": overhead["median_point_ratio"],
        "meets_warm_overhead_target": overhead["ratio"] <= TARGET_WARM_OVERHEAD,
        "speedup_vs_previous_main": None,
        "previous_main": None,
    }
    if not args.quick:
        print("serial warm sweep with indirect checks in a new process, this tree against the previous main:")
        previous = compare_with_previous(
            args.previous, args.repeats, lambda tree, scratch: new_process_sweep(grid, tree, scratch)
        )
        result.update(previous or {})
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
