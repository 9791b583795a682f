"""Benchmark: the radial-thrust missions (docs/method.md, section 9), both checks, with wall times.

Part 1, minimum a0 with radial thrust and one jettison: the closed form (esail_ocp.analytic.radial)
against the two-phase collocation (esail_ocp.direct.radial), at kappa = 1 and 7/6.
Part 2, steered minimum time at a given a0 (kappa = 7/6): collocation (esail_ocp.solve) against
Pontryagin shooting (esail_ocp.solve_indirect), over 16 cases: escape (V_inf 0 and 5 km/s),
distances 1.524, 5.2 and 0.723 AU, resonances 3:2, 3 and 2:3 at 1.5 mm/s^2 and 20 deg, an
elliptic start (e0 = 0.3, theta0 = 270 deg) at 0 and 20 deg, and radial-only sails.
The last line is one JSON object.

Acceptance (docs/method.md, section 10): |relative difference| <= 1e-5 for the attained minima, <= 1e-4 for the
steered minimum times.

    python benchmarks/bench_radial.py           # everything (about 30 s on 2 cores)
    python benchmarks/bench_radial.py --quick   # two cases of each part, for the test suite
"""

from __future__ import annotations

import argparse
import json
import time

import pandas as pd

from esail_ocp import DistanceMission, EscapeMission, ParkingOrbit, ResonanceMission, Sail, solve, solve_indirect
from esail_ocp.analytic import radial
from esail_ocp.direct import radial as radial_direct
from esail_ocp.options import SolveOptions

MINIMA = [
    ("distance", 1.524),
    ("distance", 0.723),
    ("distance", 3.0),
    ("resonance", "4:3"),
    ("resonance", "3:2"),
    ("resonance", "2"),
    ("resonance", "5:2"),
]
STEERED = [
    (EscapeMission(), 1.5, 20.0),
    (EscapeMission(v_inf_km_s=5.0), 1.5, 20.0),
    (DistanceMission(1.524), 1.5, 20.0),
    (DistanceMission(5.2), 1.5, 20.0),
    (DistanceMission(0.723), 1.5, 20.0),
    (ResonanceMission("3:2"), 1.5, 20.0),
    (ResonanceMission(3), 1.5, 20.0),
    (ResonanceMission("2:3"), 1.5, 20.0),
    (EscapeMission(ParkingOrbit(1.0, 0.3, 270.0)), 2.0, 0.0),
    (EscapeMission(ParkingOrbit(1.0, 0.3, 270.0)), 2.0, 20.0),
    (EscapeMission(), 2.0, 0.0),
    (DistanceMission(1.524), 2.0, 0.0),
    (DistanceMission(5.2), 2.0, 0.0),
    (ResonanceMission(3), 2.0, 0.0),
    (DistanceMission(0.723), 2.0, 0.0),
    (EscapeMission(), 1.5, 0.0),
]


def minimum_row(kind: str, target, kappa: float) -> dict:
    analytic = (radial.distance if kind == "distance" else radial.resonance)(target, kappa=kappa)
    t0 = time.perf_counter()
    direct = (radial_direct.solve_distance if kind == "distance" else radial_direct.solve_resonance)(target, kappa=kappa)
    elapsed = time.perf_counter() - t0
    rel = (direct.beta_min - analytic.beta_min) / analytic.beta_min if direct.success else None
    return {
        "mission": f"{kind} {target}",
        "kappa": round(kappa, 4),
        "case": analytic.case,
        "beta_closed_form": analytic.beta_min,
        "beta_direct": direct.beta_min,
        "relative_difference": rel,
        "direct_s": elapsed,
    }


def steered_row(mission, a0: float, alpha_max: float) -> dict:
    sail = Sail(a0, alpha_max)
    t0 = time.perf_counter()
    direct = solve(mission, sail, SolveOptions(multi_start=False))  # the spiral start: one extremal, both ways
    t1 = time.perf_counter()
    indirect = solve_indirect(mission, sail, direct) if direct.success else None
    t2 = time.perf_counter()
    ok = indirect is not None and indirect.success
    return {
        "mission": mission.name,
        "a0_mm_s2": a0,
        "alpha_max_deg": alpha_max,
        "nodes": direct.nodes,
        "tf_direct_days": direct.tf_days,
        "tf_indirect_days": indirect.tf_days if ok else None,
        "relative_difference": (direct.tf_days - indirect.tf_days) / indirect.tf_days if ok else None,
        "direct_s": t1 - t0,
        "indirect_s": t2 - t1,
    }


def main() -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two cases of each part")
    args = parser.parse_args()
    minima = MINIMA[:2] if args.quick else MINIMA
    steered = STEERED[:2] if args.quick else STEERED
    part1 = pd.DataFrame([minimum_row(k, t, kappa) for k, t in minima for kappa in (1.0, 7.0 / 6.0)])
    part2 = pd.DataFrame([steered_row(*case) for case in steered])
    with pd.option_context("display.width", 220, "display.max_columns", 30, "display.max_colwidth", 70):
        print(part1.to_string(index=False, float_format=lambda v: f"{v:.7g}"))
        print()
        print(part2.to_string(index=False, float_format=lambda v: f"{v:.7g}"))
    result = {
        "minima": len(part1),
        "minima_converged": int(part1["relative_difference"].notna().sum()),
        "max_abs_relative_difference_beta": float(part1["relative_difference"].abs().max()),
        "steered": len(part2),
        "steered_converged": int(part2["relative_difference"].notna().sum()),
        "max_abs_relative_difference_tf": float(part2["relative_difference"].abs().max()),
        "median_direct_s": float(part2["direct_s"].median()),
        "median_indirect_s": float(part2["indirect_s"].median()),
    }
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
