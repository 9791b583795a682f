"""Benchmark: the vectorised nodal-flyby study against a per-body loop, in one run.

The study (Mengali, Quarta & Aliasi 2012, section 6) of the same bodies two ways:
``esail_ocp.studies.nea.nodal_study`` (one numpy pass per q) and ``esail_ocp.studies.nea.nodal_study_per_body``
(one call of the package's resonance analysis, ``esail_ocp.analytic.radial.resonance``, per body and q).
Both run on the same sample of the MPC population, at the same q and kappa, in this process, one
after the other; the figure of merit is the ratio of their times (the machines are shared, so an
absolute time is not a result), and the two tables must agree. Then the vectorised study runs on
the whole MPC population (about 40,000 NEAs), whose time is printed too: the aim is well under a
second per q. Catalogue reading is timed apart, and not counted in either.

Acceptance: the vectorised study >= 50x faster than the loop; identical statuses and cases;
beta_min and r_j within 1e-12 relative.

    python benchmarks/bench_nea.py            # 2000 bodies in the loop, q = 1, 3:2, 2 (about 30 s)
    python benchmarks/bench_nea.py --quick    # 150 bodies, for the test suite
The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from esail_ocp.data.catalogues import read_catalogue
from esail_ocp.studies.nea import nodal_study, nodal_study_per_body

Q = ("1", "3:2", "2")
KAPPA = 7.0 / 6.0
SPEEDUP_TARGET = 50.0


def _best_of(fn, repeats: int) -> float:
    """Fastest of ``repeats`` calls: the least disturbed by the other jobs on a shared machine."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a small sample, for the test suite")
    parser.add_argument("--sample", type=int, default=None, help="bodies in the loop (2000; 150 with --quick)")
    args = parser.parse_args(argv)
    n_loop = args.sample or (150 if args.quick else 2000)

    t0 = time.perf_counter()
    mpc = read_catalogue("mpc")
    read_s = time.perf_counter() - t0
    sample = mpc.elements.iloc[np.linspace(0, mpc.n_bodies - 1, n_loop).astype(int)].reset_index(drop=True)

    t0 = time.perf_counter()
    reference = nodal_study_per_body(sample, q=Q, kappa=KAPPA)
    loop_s = time.perf_counter() - t0
    vector_s = _best_of(lambda: nodal_study(sample, q=Q, kappa=KAPPA), 5)
    fast = nodal_study(sample, q=Q, kappa=KAPPA).table

    same_status = bool((fast["status"].astype(str).to_numpy() == reference["status"].to_numpy()).all())
    same_case = bool((fast["case"].fillna("-").to_numpy() == reference["case"].fillna("-").to_numpy()).all())
    reach = reference["reachable"].to_numpy()

    def rel(col: str) -> float:
        if not reach.any():
            return 0.0
        a, b = fast[col].to_numpy()[reach], reference[col].to_numpy()[reach]
        return float(np.max(np.abs(a - b) / b))

    rel_beta, rel_rj = rel("beta_min"), rel("jettison_au")

    whole_s = _best_of(lambda: nodal_study(mpc, q=Q, kappa=KAPPA), 3)
    speedup = loop_s / vector_s
    result = {
        "bodies_in_loop": n_loop,
        "q": list(Q),
        "kappa": KAPPA,
        "loop_s": loop_s,
        "vectorised_s": vector_s,
        "speedup": speedup,
        "speedup_target": SPEEDUP_TARGET,
        "loop_ms_per_body_and_q": 1e3 * loop_s / (n_loop * len(Q)),
        "same_status": same_status,
        "same_case": same_case,
        "max_rel_beta_min": rel_beta,
        "max_rel_jettison": rel_rj,
        "mpc_bodies": mpc.n_bodies,
        "mpc_whole_s": whole_s,
        "mpc_whole_s_per_q": whole_s / len(Q),
        "mpc_read_s": read_s,
        "ok": speedup >= SPEEDUP_TARGET and same_status and same_case and rel_beta <= 1e-12 and rel_rj <= 1e-12,
    }
    print(
        f"loop over {n_loop} bodies x {len(Q)} q (radial.resonance per body): {loop_s:.2f} s "
        f"({result['loop_ms_per_body_and_q']:.2f} ms per body and q)"
    )
    print(
        f"vectorised, same bodies: {vector_s * 1e3:.2f} ms (best of 5) -> {speedup:.0f}x faster (target >= {SPEEDUP_TARGET:g}x)"
    )
    print(f"tables agree: statuses {same_status}, cases {same_case}, beta_min to {rel_beta:.1e}, r_j to {rel_rj:.1e}")
    print(
        f"whole MPC population, {mpc.n_bodies} NEAs x {len(Q)} q: {whole_s:.3f} s ({whole_s / len(Q):.3f} s per q; "
        f"reading the catalogue {read_s:.2f} s, not counted)"
    )
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    raise SystemExit(0 if main()["ok"] else 1)
