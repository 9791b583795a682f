"""Benchmark: the first paper's Fig. 8 sweep, warm against cold and serial against parallel.

Fig. 8 of Mengali, Quarta & Janhunen 2008 is 2 targets (Mars, Venus) x 4 cone angles (20, 25,
30, 35 deg) x 12 accelerations (0.5 to 6 mm/s^2): 96 direct solves, each checked by the indirect
solver. The sweep runs four ways in one process: serial and cold (every point from the
mission's own guess), serial with continuation (each point warm-started from its neighbour),
with continuation on every core (processes), and the same on a Dask LocalCluster of one worker
per core. It prints the wall times, IPOPT iterations and failures. The
last line is one JSON object.

Target (issue 7): <= 60 s for the whole sweep with indirect checks on the project's 2-core machine.

    python benchmarks/bench_sweep.py            # the 96-point sweep, four ways (about 4 minutes)
    python benchmarks/bench_sweep.py --quick    # 2 x 2 x 3 points, for the test suite
"""

from __future__ import annotations

import argparse
import json
import os
import time

from esail_ocp.constants import R_MARS_AU, R_VENUS_AU
from esail_ocp.figures import FIG8_A0_MM_S2, FIG8_ALPHA_MAX_DEG
from esail_ocp.sweep import sweep


def run(grid: dict, label: str, **kwargs) -> dict:
    t0 = time.perf_counter()
    table = sweep(grid, indirect=True, **kwargs)
    wall = time.perf_counter() - t0
    return {
        "mode": label,
        "points": len(table),
        "failed": int((table["status"] != "optimal").sum()),
        "not_confirmed": int((table["indirect_status"] != "optimal").sum()),
        "ipopt_iterations": int(table["iterations"].sum()),
        "wall_s": wall,
        "tf_days": table["tf_days"].tolist(),
    }


def main() -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="2 x 2 x 3 points")
    args = parser.parse_args()
    if args.quick:
        grid = {"rf_au": [R_VENUS_AU, R_MARS_AU], "alpha_max_deg": [20.0, 35.0], "a0_mm_s2": [0.5, 1.0, 2.0]}
    else:
        grid = {"rf_au": [R_VENUS_AU, R_MARS_AU], "alpha_max_deg": list(FIG8_ALPHA_MAX_DEG), "a0_mm_s2": list(FIG8_A0_MM_S2)}
    rows = [
        run(grid, "serial, cold", continuation=False, backend="serial"),
        run(grid, "serial, warm", continuation=True, backend="serial"),
        run(grid, "processes, warm", continuation=True, backend="processes"),
        run(grid, "dask, warm", continuation=True, backend="dask", workers=os.cpu_count()),
    ]
    for r in rows:
        print(
            f"{r['mode']:16s} {r['points']:4d} points, {r['failed']} failed, {r['not_confirmed']} not confirmed, "
            f"{r['ipopt_iterations']:6d} IPOPT iterations, {r['wall_s']:6.1f} s"
        )
    cold, warm, parallel, dask = rows
    same = max(abs(a - b) / b for a, b in zip(warm["tf_days"], parallel["tf_days"]))
    same_dask = max(abs(a - b) / b for a, b in zip(warm["tf_days"], dask["tf_days"]))
    result = {
        "points": warm["points"],
        "failed": max(r["failed"] for r in rows),
        "not_confirmed": max(r["not_confirmed"] for r in rows),
        "cold_serial_s": cold["wall_s"],
        "warm_serial_s": warm["wall_s"],
        "warm_parallel_s": parallel["wall_s"],
        "warm_dask_s": dask["wall_s"],
        "iterations_cold": cold["ipopt_iterations"],
        "iterations_warm": warm["ipopt_iterations"],
        "max_rel_difference_serial_parallel": same,
        "max_rel_difference_serial_dask": same_dask,
        "target_s": 60.0,
    }
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
