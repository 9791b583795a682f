"""Benchmark: direct against indirect over the rendezvous design grid.

For each case (a0 in {0.2, 1, 6} mm/s^2 x alpha_max in {20, 35} deg, plus a0 = 3 mm/s^2 at
27.5 deg, Mars and Venus; with ``--quick`` only the paper's two cases) the direct solution on
the default mesh seeds the shooting; the table gives both flight times, their relative
difference, the collocation error estimate 2 |tf(N) - tf(2N - 1)| of the direct answer, the
shooting residual, Newton iterations, max |H - 1| and the wall times. The last line is one JSON
object.

Acceptance (docs/method.md, section 10): every shooting converges with residual < 1e-9, |relative difference|
<= 1e-4, |H - 1| <= 1e-8.

    python benchmarks/bench_indirect.py           # paper cases + the 14-case grid (about 25 s on 2 cores)
    python benchmarks/bench_indirect.py --quick   # the paper's two cases, for the test suite
"""

from __future__ import annotations

import argparse
import itertools
import json
import time

import pandas as pd

from esail_ocp import Rendezvous, Sail, solve, solve_indirect
from esail_ocp.options import SolveOptions

GRID = list(itertools.product(["mars", "venus"], [0.2, 1.0, 6.0], [20.0, 35.0])) + [("mars", 3.0, 27.5), ("venus", 3.0, 27.5)]
PAPER = [("mars", 0.5, 20.0), ("venus", 0.5, 20.0)]


def run_case(target: str, a0: float, alpha_max: float) -> dict:
    mission, sail = Rendezvous.to_target(target), Sail(a0, alpha_max)
    t0 = time.perf_counter()
    direct = solve(mission, sail)
    t_direct = time.perf_counter() - t0
    row = {"target": target, "a0_mm_s2": a0, "alpha_max_deg": alpha_max, "direct_status": direct.status}
    if not direct.success:
        return {**row, "indirect_status": "not_attempted"}
    finer = solve(mission, sail, SolveOptions(nodes=2 * direct.nodes - 1))
    t0 = time.perf_counter()
    indirect = solve_indirect(mission, sail, direct)
    t_indirect = time.perf_counter() - t0
    row.update(
        nodes=direct.nodes,
        tf_direct_days=direct.tf_days,
        indirect_status=indirect.status,
        tf_indirect_days=indirect.tf_days,
        relative_difference_tf=(indirect.tf_days - direct.tf_days) / direct.tf_days if indirect.success else None,
        collocation_error_rel=2 * abs(direct.tf_days - finer.tf_days) / direct.tf_days if finer.success else None,
        residual=indirect.residual,
        newton_iterations=indirect.iterations,
        max_h_error=indirect.max_hamiltonian_error if indirect.success else None,
        switches=len(indirect.switch_times_days),
        direct_s=t_direct,
        indirect_s=t_indirect,
    )
    return row


def main() -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the paper's two cases only")
    args = parser.parse_args()
    rows = [run_case(*case) for case in (PAPER if args.quick else PAPER + GRID)]
    table = pd.DataFrame(rows)
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        print(table.to_string(index=False, float_format=lambda v: f"{v:.6g}"))
    ok = [r for r in rows if r.get("indirect_status") == "optimal"]
    result = {
        "cases": len(rows),
        "converged": len(ok),
        "max_abs_relative_difference_tf": max((abs(r["relative_difference_tf"]) for r in ok), default=None),
        "max_residual": max((r["residual"] for r in ok), default=None),
        "max_h_error": max((r["max_h_error"] for r in ok), default=None),
        "median_indirect_s": float(pd.Series([r["indirect_s"] for r in ok]).median()) if ok else None,
        "max_newton_iterations": max((r["newton_iterations"] for r in ok), default=None),
    }
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
