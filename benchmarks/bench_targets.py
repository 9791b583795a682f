"""Benchmark: the best departure to many asteroids, serial against every core and against Dask.

The many-target search (:func:`esail_ocp.studies.departures.best_departures`): Earth to each of
the asteroids of the shipped MPC catalogue nearest the Earth's orbit by the rule of
:func:`esail_ocp.studies.departures.nearest_asteroids` among those whose synodic period with the
Earth is no longer than the window (so that it holds a phasing), E-sail 1 mm/s^2 and 30 deg, departure
free in [2030-01-01, 2032-03-11], one task per target. It runs three ways in one process: on a
process pool of one worker per core, on a Dask LocalCluster of one worker per core, and serially,
in that order (every target is the same problem shape, its numbers parameters: the first run pays
the few builds, so the ratios are, if anything, against the parallel back-ends). It prints each
back-end's wall time as a ratio to the serial run's (the machine is shared: the ratios, measured
in one run, are the result), checks that the three tables agree, and can write the table. The
last line is one JSON object.

    python benchmarks/bench_targets.py                     # 100 targets (hours on 2 cores: some take minutes each)
    python benchmarks/bench_targets.py --quick             # 2 fixed targets, the same three ways, for the test suite
    python benchmarks/bench_targets.py --out table.csv     # also write the table
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time

from esail_ocp.io import write_csv
from esail_ocp.models.esail import Sail
from esail_ocp.options import Execution
from esail_ocp.studies.departures import best_departures, nearest_asteroids

DEPART, WINDOW_DAYS = "2030-01-01", 800.0
#: The quick variant's targets: the rule's first (9 s in the 100-target table) and 433 Eros (the issue's).
QUICK_TARGETS = ("2022 WA11", "433 Eros")


def _same(a, b) -> bool:
    """Two tables agree: the same statuses, flight times to 1e-6 relative."""
    if list(a["status"]) != list(b["status"]):
        return False
    for x, y in zip(a["tf_days"], b["tf_days"]):
        if not (isinstance(x, float) and math.isnan(x) and isinstance(y, float) and math.isnan(y)):
            if x is None or y is None or abs(x - y) > 1e-6 * abs(y):
                return False
    return True


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="2 fixed targets of short solves")
    parser.add_argument("--count", type=int, default=None, help="targets (100; 2 with --quick)")
    parser.add_argument("--out", default=None, help="write the table (CSV)")
    args = parser.parse_args(argv)
    count = args.count or (2 if args.quick else 100)
    if args.quick and args.count is None:
        # two targets of known, short solves (a target of the rule can take minutes: 2014 HM187, 1160 s)
        targets = list(QUICK_TARGETS)
    else:
        targets = nearest_asteroids(count, max_synodic_days=WINDOW_DAYS)  # a phasing inside the window
    sail = Sail(a0_mm_s2=1.0, alpha_max_deg=30.0)
    cores = os.cpu_count() or 1
    options = dict(depart=DEPART, window_days=WINDOW_DAYS)
    times, tables = {}, {}
    backends = ("processes", "dask", "serial")
    for backend in backends:
        t0 = time.perf_counter()
        tables[backend] = best_departures(targets, sail, execution=Execution(backend, workers=cores), **options)
        times[backend] = time.perf_counter() - t0
        print(f"{backend:>9}: {times[backend]:8.1f} s", flush=True)
    serial = tables["serial"]
    result = {
        "targets": count,
        "cores": cores,
        "optimal": int((serial["status"] == "optimal").sum()),
        "processes_over_serial": times["processes"] / times["serial"],
        "dask_over_serial": times["dask"] / times["serial"] if "dask" in times else None,
        "tables_agree": all(_same(tables[b], serial) for b in backends),
    }
    print(
        f"{count} targets on {cores} cores: processes / serial = {result['processes_over_serial']:.2f}"
        + (f", dask / serial = {result['dask_over_serial']:.2f}" if "dask" in times else "")
        + f"; {result['optimal']} optimal; "
        f"tables agree: {result['tables_agree']}"
    )
    if args.out:
        write_csv(serial, args.out)
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
