"""Command line of the near-Earth-asteroid study: ``esail-ocp nea``.

The nodal-flyby study of Mengali, Quarta & Aliasi 2012, section 6 (:mod:`esail_ocp.studies.nea`) over a
catalogue (:mod:`esail_ocp.data.catalogues`), for each resonance ratio ``--q`` and thrust exponent
``--kappa``: counts of infeasible, unreachable and reachable asteroids, and how many are reachable
with each ``--a0-max-mm-s2``. ``--name`` shows one body; with ``--a0-mm-s2`` (and
``--alpha-max-deg``) it also solves that body's steered minimum-time flyby, direct and indirect
(exit status 1 when no node converges or an indirect check fails).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from esail_ocp.cli.refine import require_a0
from esail_ocp.models.by_name import make_sail
from esail_ocp.models.esail import KAPPA_DEFAULT

EXIT_OK, EXIT_FAILED = 0, 1

#: Columns of the per-body lines printed with ``--name``.
_BODY_COLUMNS = (
    "q_label",
    "status",
    "r_asc_au",
    "r_desc_au",
    "r_p_au",
    "r_a_au",
    "case",
    "beta_min",
    "a0_min_mm_s2",
    "jettison_au",
)


def add_parser(sub) -> None:
    """Add ``nea`` to an argparse sub-parser collection."""
    p = sub.add_parser("nea", help="nodal flyby of near-Earth asteroids with radial thrust (Mengali et al. 2012, section 6)")
    p.add_argument(
        "--catalogue",
        default="gtoc5",
        help="gtoc5 (the 2010 GTOC5 list, shipped), mpc (the MPC's nea_extended.json.gz, shipped) or a file: "
        "MPC JSON(.gz), GTOC5 table, JPL SBDB CSV or API JSON (gtoc5)",
    )
    p.add_argument("--q", nargs="+", default=["1", "3:2", "2"], help="resonance ratios T_k / T_n, numbers or p:q (1 3:2 2)")
    p.add_argument("--kappa", type=float, default=KAPPA_DEFAULT, help="thrust-law exponent (7/6; 1 reproduces the paper)")
    p.add_argument(
        "--a0-max-mm-s2",
        type=float,
        nargs="+",
        default=None,  # the study's TABLE_2_A0_MM_S2, read when the command runs
        help="count the asteroids reachable with a0_min <= each value [mm/s^2] (Table 2's of Mengali et al. 2012)",
    )
    p.add_argument("--name", default=None, help='one asteroid, e.g. "433 Eros", "433", "Eros", "2002 AT15"')
    p.add_argument(
        "--a0-mm-s2",
        type=float,
        default=None,
        help="with --name: also solve the steered minimum-time flyby at this a0 [mm/s^2], direct and indirect",
    )
    p.add_argument(
        "--propulsion",
        choices=["esail", "esail-huo"],
        default="esail",
        help="E-sail model of the steered flyby: the cone model or the attitude model (Huo et al. 2018) (esail)",
    )
    p.add_argument(
        "--alpha-max-deg",
        type=float,
        default=None,
        help="thrust-cone half-angle of the steered flyby [deg] (20); refused with esail-huo, whose cone is its own",
    )
    p.add_argument(
        "--pitch-max-deg", type=float, default=None, help="largest pitch of the sail normal [deg], esail-huo only (none)"
    )
    p.add_argument("--skip-malformed", action="store_true", help="skip malformed catalogue records (counted) instead of stopping")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--out", type=Path, default=None, help="write the per-body table (.csv, or .parquet with pyarrow)")


def _finite(value):
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


def run(args) -> int:
    """Run ``esail-ocp nea``; ValueError (bad input) is turned into exit status 2 by the caller."""
    from esail_ocp._validate import positive
    from esail_ocp.data.catalogues import read_catalogue
    from esail_ocp.io import check_table_path, write_table
    from esail_ocp.studies.flyby import steered_flyby
    from esail_ocp.studies.nea import TABLE_2_A0_MM_S2, check_inputs, nodal_study

    check_inputs(args.q, args.kappa)  # before the catalogue is read (a second or two)
    values = [positive("--a0-max-mm-s2", v) for v in (args.a0_max_mm_s2 or TABLE_2_A0_MM_S2)]
    if args.a0_mm_s2 is not None and args.name is None:
        raise ValueError("--a0-mm-s2 = {!r} needs --name: the steered flyby is solved for one asteroid".format(args.a0_mm_s2))
    require_a0(args, ("alpha_max_deg", "pitch_max_deg"), "the steered flyby's sail")
    sail = None
    if args.a0_mm_s2 is not None:  # a bad sail is refused before the catalogue is read
        if args.propulsion == "esail" and args.alpha_max_deg is not None:
            positive("alpha_max_deg", args.alpha_max_deg)  # the steered flyby needs a cone (0: the radial study)
        sail = make_sail(args.propulsion, args.a0_mm_s2, args.alpha_max_deg, args.kappa, pitch_max_deg=args.pitch_max_deg)
    out = check_table_path("--out", args.out) if args.out is not None else None
    catalogue = read_catalogue(args.catalogue, skip_malformed=args.skip_malformed)
    study = nodal_study(catalogue, q=args.q, kappa=args.kappa)
    summary = study.summary(values)
    status = EXIT_OK
    if args.name is not None:
        body = catalogue.get(args.name)
        rows = study.for_body(args.name)
        summary["body"] = {
            "designation": body["designation"],
            "a_au": float(body["a_au"]),
            "e": float(body["e"]),
            "i_deg": float(body["i_deg"]),
            "argp_deg": float(body["argp_deg"]),
            "rows": [{k: _finite(v) for k, v in r.items()} for r in rows[list(_BODY_COLUMNS)].to_dict("records")],
        }
        if sail is not None:
            flights = []
            for q in study.q:
                if abs(float(rows[np.isclose(rows["q"], q)]["period_ratio"].iloc[0]) - 1.0) <= 1e-9:
                    flights.append({"q": q, "status": "not posed: q T_n = T_0, the parking orbit's own period"})
                    continue
                flight = steered_flyby(body, q, sail)
                flights.append(flight.to_dict())
                # exit 1 when no node converged, or when an indirect check of a converged one failed
                if not flight.success or any(a.tf_days is not None and a.indirect_status != "optimal" for a in flight.attempts):
                    status = EXIT_FAILED
            summary["steered"] = flights
    if out is not None:
        write_table(study.table.assign(status=study.table["status"].astype(str)), out)
    if args.json:
        print(json.dumps(summary, default=_finite))
    else:
        _print_text(summary)
    return status


def _print_text(summary: dict) -> None:
    print(
        f"catalogue {summary['catalogue']}: {summary['n_bodies']} NEAs ({summary['skipped_malformed']} malformed records "
        f"skipped, {summary['excluded_not_nea']} not NEAs left out); kappa = {summary['kappa']:g}, beta* = {summary['beta_star']:.6f}"
    )
    for s in summary["studies"]:
        counts = ", ".join(f"<= {c['a0_max_mm_s2']:g}: {c['count']}" for c in s["reachable_with_a0"])
        frac = "n/a" if s["case_b_fraction"] is None else f"{s['case_b_fraction']:.1%}"
        print(
            f"q = {s['q_label']}: unreachable {s['unreachable']} ({s['unreachable_percent']:.2f} %; infeasible {s['infeasible']}, "
            f"no node in range {s['no_node_in_range']}), both nodes inside 0.5 AU {s['both_nodes_inside_half_au']}, "
            f"reachable {s['reachable']} ({frac} need beta*); reachable with a0 [mm/s^2] {counts}"
        )
    if "body" in summary:
        b = summary["body"]
        print(
            f"{b['designation']}: a = {b['a_au']:.6g} AU, e = {b['e']:.6g}, i = {b['i_deg']:.4g} deg, w = {b['argp_deg']:.6g} deg"
        )
        for r in b["rows"]:
            if r["status"] == "reachable":
                print(
                    f"  q = {r['q_label']}: nodes {r['r_asc_au']:.4f} / {r['r_desc_au']:.4f} AU in [{r['r_p_au']:.4f}, {r['r_a_au']:.4f}]; "
                    f"case {r['case']}, beta_min {r['beta_min']:.6f} ({r['a0_min_mm_s2']:.4f} mm/s^2), r_j {r['jettison_au']:.4f} AU"
                )
            else:
                print(f"  q = {r['q_label']}: {r['status']}")
    for f in summary.get("steered", []):
        if "attempts" not in f:
            print(f"  steered, q = {f['q']:g}: {f['status']}")
            continue
        print(
            f"  steered, q = {f['q_label']}, a0 = {f['a0_mm_s2']:g} mm/s^2, "
            + (
                f"alpha_max = {f['alpha_max_deg']:g} deg: "
                if f["alpha_max_deg"] is not None
                else "attitude model" + ("" if f["pitch_max_deg"] is None else f", pitch <= {f['pitch_max_deg']:g} deg") + ": "
            )
            + (f"{f['tf_days']:.3f} days via the {f['best_node']} node" if f["tf_days"] is not None else "no node converged")
        )
        for a in f["attempts"]:
            rel = (
                ""
                if a["relative_difference_tf"] is None
                else f", indirect {a['indirect_status']} (relative difference {a['relative_difference_tf']:.1e})"
            )
            tf = (
                ""
                if a["tf_days"] is None
                else f" {a['tf_days']:.3f} days, re-simulated final-state error {a['final_state_error']:.1e}"
            )
            print(
                f"    {a['node']} node at {a['node_au']:.4f} AU: {a['status']}{tf}{rel}{'' if not a['hint'] else ' - ' + a['hint']}"
            )
    print(summary["notice"])
