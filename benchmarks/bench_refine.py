"""Benchmark: what refinement costs and what it buys, against the plain solve and the indirect one.

For the paper's two cases and the 12-case grid of tests/test_indirect.py (Mars and Venus, a0 in
{0.2, 1, 6} mm/s^2, alpha_max in {20, 35} deg) it runs, in one process:

* the plain direct solve (default mesh) and its time;
* the refinement of that solution (:func:`esail_ocp.direct.refine.refine`, default tolerance) and its time;
* the indirect extremal seeded by the plain solution;

and prints, per case, the relative flight-time difference of each direct answer to the indirect
one, the largest thrust-switch and saturation-junction time differences, the re-simulated
final-state error, the nodes and the wall times. A second table compares a continuation step
(a0 -> 1.1 a0 on the same mesh) warm-started with the neighbour's trajectory only and with its
multipliers too. The last line is one JSON object.

Acceptance (docs/method.md, section 10): refined vs indirect |relative tf difference| <= 1e-7, thrust switch times
within 1e-3 days, re-simulated final-state error <= 1e-6 (canonical).

    python benchmarks/bench_refine.py                       # 14 cases, about 1 minute on 2 cores
    python benchmarks/bench_refine.py --markdown docs/refinement_table.md
    python benchmarks/bench_refine.py --quick               # the paper's two cases, for the test suite
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import time
from pathlib import Path

import numpy as np
import pandas as pd

from esail_ocp import Rendezvous, Sail, solve, solve_indirect
from esail_ocp.direct.refine import refine
from esail_ocp.io import write_atomic
from esail_ocp.options import SolveOptions

PAPER = [("mars", 0.5, 20.0), ("venus", 0.5, 20.0)]
GRID = list(itertools.product(["mars", "venus"], [0.2, 1.0, 6.0], [20.0, 35.0]))


def indirect_junctions(indirect) -> list:
    """Saturation junctions of the extremal (cone edge <-> free steering) on thrust arcs, days."""
    return [t for t, kind in indirect.events if kind == "saturation"]


def refined_junctions(refined) -> list:
    return [t for t, label in refined.junction_times_days if "coast" not in label and "free" in label]


def run_case(target: str, a0: float, alpha_max: float) -> dict:
    mission, sail = Rendezvous.to_target(target), Sail(a0, alpha_max)
    t0 = time.perf_counter()
    plain = solve(mission, sail)
    t_plain = time.perf_counter() - t0
    row = {"case": f"{target} {a0:g} mm/s^2 {alpha_max:g} deg", "plain_status": plain.status}
    if not plain.success:
        return row
    t0 = time.perf_counter()
    refined = refine(plain)
    t_refine = time.perf_counter() - t0
    indirect = solve_indirect(mission, sail, plain)
    row.update(refined_status=refined.status, indirect_status=indirect.status)
    if not (refined.success and indirect.success):
        return row
    tf_i = indirect.tf_days
    sw_r, sw_i = refined.switch_times_days, indirect.switch_times_days
    j_r, j_i = refined_junctions(refined), indirect_junctions(indirect)
    row.update(
        structure=" | ".join(a.label for a in refined.arcs),
        tf_indirect_days=tf_i,
        tf_refined_days=refined.tf_days,
        rel_tf_plain=(plain.tf_days - tf_i) / tf_i,
        rel_tf_refined=(refined.tf_days - tf_i) / tf_i,
        max_switch_diff_days=float(np.max(np.abs(np.subtract(sw_r, sw_i)), initial=0.0)) if len(sw_r) == len(sw_i) else math.inf,
        max_junction_diff_days=float(np.max(np.abs(np.subtract(j_r, j_i)), initial=0.0)) if len(j_r) == len(j_i) else math.inf,
        final_state_error=refined.verification.final_state_error,
        plain_final_state_error=plain.verification.final_state_error,
        nodes_plain=plain.nodes,
        nodes_refined=refined.nodes,
        solves=len(refined.steps),
        plain_s=t_plain,
        refine_s=t_refine,
    )
    return row


def warm_start_case(target: str, a0: float, alpha_max: float) -> dict:
    """A continuation step a0 -> 1.1 a0 from a solved neighbour, primal only vs primal-dual."""
    mission = Rendezvous.to_target(target)
    base = solve(mission, Sail(a0, alpha_max))
    sail = Sail(1.1 * a0, alpha_max)
    out = {"case": f"{target} {a0:g} -> {1.1 * a0:g} mm/s^2 {alpha_max:g} deg"}
    for label, dual in (("primal", False), ("primal_dual", True)):
        t0 = time.perf_counter()
        s = solve(mission, sail, SolveOptions(dual_warm_start=dual), guess=base)
        out[f"{label}_s"] = time.perf_counter() - t0
        out[f"{label}_iterations"] = s.iterations if s.success else None
        out[f"{label}_tf_days"] = s.tf_days
    return out


def markdown(table: pd.DataFrame) -> str:
    cols = [
        "case",
        "structure",
        "tf_indirect_days",
        "rel_tf_plain",
        "rel_tf_refined",
        "max_switch_diff_days",
        "max_junction_diff_days",
        "final_state_error",
        "nodes_plain",
        "nodes_refined",
        "plain_s",
        "refine_s",
    ]
    head = [
        "case",
        "refined arcs",
        "tf indirect [d]",
        "plain - indirect (rel.)",
        "refined - indirect (rel.)",
        "max switch diff [d]",
        "max saturation-junction diff [d]",
        "re-sim final-state error",
        "nodes plain",
        "nodes refined",
        "plain [s]",
        "refine [s]",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in table[cols].iterrows():
        cells = [
            r["case"],
            r["structure"].replace(" | ", ", "),
            f"{r['tf_indirect_days']:.6f}",
            f"{r['rel_tf_plain']:+.2e}",
            f"{r['rel_tf_refined']:+.2e}",
            f"{r['max_switch_diff_days']:.1e}",
            "-" if r["max_junction_diff_days"] == 0.0 else f"{r['max_junction_diff_days']:.1e}",
            f"{r['final_state_error']:.1e}",
            f"{int(r['nodes_plain'])}",
            f"{int(r['nodes_refined'])}",
            f"{r['plain_s']:.2f}",
            f"{r['refine_s']:.2f}",
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the paper's two cases only")
    parser.add_argument("--markdown", type=Path, help="also write the table as Markdown to this file")
    args = parser.parse_args()
    rows = [run_case(*case) for case in (PAPER if args.quick else PAPER + GRID)]
    table = pd.DataFrame(rows)
    with pd.option_context("display.width", 250, "display.max_columns", 40):
        print(table.drop(columns=["structure"], errors="ignore").to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    warm = pd.DataFrame(
        [warm_start_case(*case) for case in (PAPER if args.quick else PAPER + [("mars", 1.0, 35.0), ("venus", 6.0, 20.0)])]
    )
    print()
    print(warm.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    ok = [r for r in rows if r.get("refined_status") == "optimal" and r.get("indirect_status") == "optimal"]
    if args.markdown and ok:
        text = markdown(pd.DataFrame(ok))
        write_atomic(args.markdown, lambda tmp: tmp.write_text(text))  # whole or not at all
    result = {
        "cases": len(rows),
        "refined_and_confirmed": len(ok),
        "max_abs_rel_tf_refined": max((abs(r["rel_tf_refined"]) for r in ok), default=None),
        "max_abs_rel_tf_plain": max((abs(r["rel_tf_plain"]) for r in ok), default=None),
        "max_switch_diff_days": max((r["max_switch_diff_days"] for r in ok), default=None),
        "max_junction_diff_days": max((r["max_junction_diff_days"] for r in ok), default=None),
        "max_final_state_error": max((r["final_state_error"] for r in ok), default=None),
        "median_refine_over_plain_time": float(np.median([r["refine_s"] / r["plain_s"] for r in ok])) if ok else None,
        "warm_start_iterations_primal": [int(v) if v == v else None for v in warm["primal_iterations"]],
        "warm_start_iterations_primal_dual": [int(v) if v == v else None for v in warm["primal_dual_iterations"]],
    }
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
