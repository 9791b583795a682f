"""Benchmark: the ways of writing the E-sail's thrust cone in three dimensions, measured.

docs/method.md, section 15: the cone |(u_t, u_n)| <= u_r tan(alpha_max) has its apex where a coast
arc puts the control (u = 0), and each way of writing it for IPOPT pays for that differently. For
the default form ("pair") on every case below, and every other form of
:data:`esail_ocp.models.cone3d.CONE_FORMS` on the first and the third (a failing form runs to the
iteration limit at up to half a second an iteration, and all of them everywhere would take an
hour), with each of IPOPT's barrier strategies (monotone, adaptive), it solves in one process the
3D direct problem on the default mesh (101 nodes), without the solver's retries, and prints per
case: converged or not, the IPOPT iterations, the flight time's relative difference to the
"pair" form's answer (the reference: it is exact at the apex) and the largest cone violation of the
answer, asin(|(u_t, u_n)| / |u|) - alpha_max over the samples with throttle > 1e-3 [deg]. A
failure is recorded and the run goes on. The last line is one JSON object.

Cases: the coplanar Earth-Mars and Earth-Venus circles (0.5 mm/s^2, 20 deg, departure at
longitude 0), a 5-deg inclined circle at 1.52368 AU (same sail), Mars's J2000 mean orbit from a
fixed and from a free departure, a 10-deg plane change of the 1 AU circle and 433 Eros's orbit
(1 mm/s^2, 30 deg, free departure).

    python benchmarks/bench_cone3d.py            # ~15 minutes
    python benchmarks/bench_cone3d.py --quick    # the "pair" form on the coplanar Earth-Mars case
"""

from __future__ import annotations

import argparse
import json
import math
import time

import numpy as np

from esail_ocp import Sail
from esail_ocp.direct import solve
from esail_ocp.missions.orbits import KeplerOrbit, body_orbit, planet
from esail_ocp.missions.transfer import OrbitTransfer
from esail_ocp.models.cone3d import CONE_FORMS
from esail_ocp.options import SolveOptions

#: Iterations and wall time [s] allowed to each solve: a form that needs more is counted as
#: failing (the "pair" form needs at most 414 iterations and 17 s on these cases).
MAX_ITER = 500
MAX_WALL_S = 60.0
#: The cases (by label) on which the forms other than "pair" are measured too.
ALL_FORMS_CASES = ("coplanar mars", "5 deg circle")


def cases(quick: bool) -> list:
    """(label, mission, (a0_mm_s2, alpha_max_deg))."""
    mars_circle = OrbitTransfer(KeplerOrbit(1.52368, 0.0, name="mars circle"), departure_anomaly_deg=0.0)
    if quick:
        return [("coplanar mars", mars_circle, (0.5, 20.0))]
    return [
        ("coplanar mars", mars_circle, (0.5, 20.0)),
        (
            "coplanar venus",
            OrbitTransfer(KeplerOrbit(0.723332, 0.0, name="venus circle"), departure_anomaly_deg=0.0),
            (0.5, 20.0),
        ),
        ("5 deg circle", OrbitTransfer(KeplerOrbit(1.52368, 0.0, 5.0, name="i5"), departure_anomaly_deg=0.0), (0.5, 20.0)),
        ("mars j2000 fixed", OrbitTransfer(planet("mars"), departure_anomaly_deg=0.0), (0.5, 20.0)),
        ("mars j2000 free", OrbitTransfer(planet("mars")), (0.5, 20.0)),
        ("10 deg plane", OrbitTransfer(KeplerOrbit(1.0, 0.0, 10.0, name="plane 10")), (1.0, 30.0)),
        ("433 eros", OrbitTransfer(body_orbit("433 Eros")), (1.0, 30.0)),
    ]


def cone_violation_deg(solution, alpha_max_deg: float) -> float:
    u = solution.u
    throttle = np.sqrt(np.sum(u**2, axis=0))
    on = throttle > 1e-3
    if not np.any(on):
        return 0.0
    angle = np.degrees(np.arctan2(np.hypot(u[1, on], u[2, on]), u[0, on]))
    return float(np.max(angle) - alpha_max_deg)


def run(form: str, strategy: str, mission, sail_numbers) -> dict:
    sail = Sail(*sail_numbers, cone_form=form)
    t0 = time.perf_counter()
    options = {"max_iter": MAX_ITER, "max_wall_time": MAX_WALL_S, "mu_strategy": strategy}
    s = solve(mission, sail, SolveOptions(ipopt_options=options, retries=False))
    row = {
        "form": form,
        "strategy": strategy,
        "ok": s.success,
        "message": s.message,
        "iterations": s.iterations,
        "time_s": time.perf_counter() - t0,
    }
    if s.success:
        row.update(tf_days=s.tf_days, cone_violation_deg=cone_violation_deg(s, sail.alpha_max_deg))
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the 'pair' form on the coplanar Earth-Mars case only")
    args = parser.parse_args()
    forms = ("pair",) if args.quick else CONE_FORMS
    strategies = ("monotone", "adaptive")
    summary = {form: {s: {"cases": 0, "converged": 0, "iterations": 0} for s in strategies} for form in forms}
    rows = []
    for label, mission, numbers in cases(args.quick):
        reference = None
        for form in forms:
            if form != "pair" and label not in ALL_FORMS_CASES:
                continue
            for strategy in strategies:
                row = {"case": label, **run(form, strategy, mission, numbers)}
                if form == "pair" and strategy == "monotone" and row["ok"]:
                    reference = row["tf_days"]
                if row["ok"] and reference is not None:
                    row["relative_tf_difference"] = (row["tf_days"] - reference) / reference
                rows.append(row)
                cell = summary[form][strategy]
                cell["cases"] += 1
                cell["converged"] += int(row["ok"])
                cell["iterations"] += row["iterations"] if row["ok"] else 0
                print(
                    f"{label:18s} {form:9s} {strategy:9s} {'ok' if row['ok'] else row['message'][:28]:28s} "
                    f"{row['iterations']:5d} it {row['time_s']:7.1f} s"
                    + (
                        f"  tf {row['tf_days']:.6f} d  diff {row.get('relative_tf_difference', math.nan):+.1e}"
                        f"  cone violation {row['cone_violation_deg']:+.1e} deg"
                        if row["ok"]
                        else ""
                    ),
                    flush=True,
                )
    n = len(cases(args.quick))
    print()
    for form in forms:
        for strategy in strategies:
            cell = summary[form][strategy]
            print(
                f"{form:9s} {strategy:9s} converged {cell['converged']}/{cell['cases']}, "
                f"iterations of the converged {cell['iterations']}"
            )
    print(json.dumps({"cases": n, "summary": summary, "rows": rows}, default=float))


if __name__ == "__main__":
    main()
