"""Benchmark: what the third dimension costs, the coplanar Earth-Mars case in both state models.

Mengali, Quarta & Janhunen 2008's Earth-Mars rendezvous (0.5 mm/s^2, 20 deg) is solved on the same
mesh (101 nodes) as the planar polar problem (esail_ocp.Rendezvous) and as the 3D one
(esail_ocp.OrbitTransfer to the coplanar 1.52368 AU circle, departure at longitude 0) in both 3D
state models: the cylindrical one (the default) and the Cartesian one, in one process,
interleaved, the built problems warm (the first solve of each, which builds or loads it, is not
counted). It prints the median wall time of each solve, IPOPT's iterations and its own time, and
the ratios 3D / planar; the target is a 3D solve (the default model) no more than 3 times the
planar one.
Absolute times are not results on these shared machines; the ratios, measured in one run, are.
The last line is one JSON object.

    python benchmarks/bench_3d_speed.py              # 5 repeats
    python benchmarks/bench_3d_speed.py --repeats 1  # the always-run variant in the test suite
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from esail_ocp import OrbitTransfer, Rendezvous, Sail, solve
from esail_ocp.missions.orbits import KeplerOrbit
from esail_ocp.models.cartesian3d import CARTESIAN_3D
from esail_ocp.options import SolveOptions

#: The 3D solve should take no more than this multiple of the planar one.
TARGET_RATIO = 3.0


def timed(mission, sail) -> tuple[float, int, float, float]:
    t0 = time.perf_counter()
    s = solve(mission, sail, SolveOptions(nodes=101))
    if not s.success:
        raise SystemExit(f"{mission.name}: {s.message}")
    return time.perf_counter() - t0, s.iterations, s.timings["ipopt_s"], s.tf_days


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed solves of each (5)")
    args = parser.parse_args()
    sail = Sail(0.5, 20.0)
    cases = {
        "planar": Rendezvous.to_target("mars"),
        "3d": OrbitTransfer(KeplerOrbit(1.52368, 0.0, name="mars circle"), departure_anomaly_deg=0.0),
        "3d_cartesian": OrbitTransfer(
            KeplerOrbit(1.52368, 0.0, name="mars circle"), departure_anomaly_deg=0.0, state_model=CARTESIAN_3D
        ),
    }
    for mission in cases.values():  # build or load each problem once, untimed
        timed(mission, sail)
    runs = {name: [] for name in cases}
    for _ in range(max(1, args.repeats)):
        for name, mission in cases.items():
            runs[name].append(timed(mission, sail))
    result = {}
    for name, rows in runs.items():
        result[name] = {
            "wall_s": statistics.median(r[0] for r in rows),
            "iterations": rows[0][1],
            "ipopt_s": statistics.median(r[2] for r in rows),
            "tf_days": rows[0][3],
        }
        print(
            f"{name:12s} median {result[name]['wall_s']:.3f} s, {result[name]['iterations']} iterations, "
            f"IPOPT {result[name]['ipopt_s']:.3f} s, tf {result[name]['tf_days']:.6f} days"
        )
    ratios = {}
    for name in ("3d", "3d_cartesian"):
        ratio = result[name]["wall_s"] / result["planar"]["wall_s"]
        per_iteration = (result[name]["ipopt_s"] / result[name]["iterations"]) / (
            result["planar"]["ipopt_s"] / result["planar"]["iterations"]
        )
        ratios[name] = (ratio, per_iteration)
        print(
            f"{name} / planar: {ratio:.2f}x the wall time"
            + (f" (target <= {TARGET_RATIO:g}x: {'met' if ratio <= TARGET_RATIO else 'NOT met'})" if name == "3d" else "")
            + f", {result[name]['iterations'] / result['planar']['iterations']:.2f}x the iterations, "
            f"{per_iteration:.2f}x IPOPT's time per iteration"
        )
    print(
        json.dumps(
            {
                **{f"{k}_{name}": v for name, d in result.items() for k, v in d.items()},
                "ratio_3d_planar": ratios["3d"][0],
                "ratio_per_iteration": ratios["3d"][1],
                "ratio_3d_cartesian_planar": ratios["3d_cartesian"][0],
                "ratio_per_iteration_cartesian": ratios["3d_cartesian"][1],
                "meets_target": ratios["3d"][0] <= TARGET_RATIO,
                "repeats": max(1, args.repeats),
            }
        )
    )


if __name__ == "__main__":
    main()
