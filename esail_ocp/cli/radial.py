"""Command line of the radial-thrust missions: ``esail-ocp escape | distance | resonance``.

Every run prints the closed-form potential-well answer (Mengali, Quarta & Aliasi 2012, any kappa):
the minimum characteristic acceleration with the thrust radial and on until one jettison.
``--direct`` adds the two-phase collocation answer to the same question and its difference.
``--a0-mm-s2`` (with ``--alpha-max-deg``, 20 by default) adds the minimum-time version for that
sail, solved by collocation and checked by Pontryagin shooting; ``--refine`` refines that
collocation solution (:mod:`esail_ocp.direct.refine`). ``--propulsion esail-huo`` flies the
minimum-time version with the E-sail's attitude model (``--a0-mm-s2`` its a_c, its cone its own,
``--pitch-max-deg`` its pitch limit); the closed form is radial thrust, the same for both models.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from esail_ocp._validate import positive
from esail_ocp.cli.refine import add_refine_arguments, check_refine_arguments, require_a0, run_refinement
from esail_ocp.models.by_name import PROPULSIONS, make_sail
from esail_ocp.models.esail import KAPPA_DEFAULT
from esail_ocp.options import DEFAULT_MAX_POWERED_DAYS

EXIT_OK, EXIT_FAILED = 0, 1


def add_parsers(sub) -> None:
    """Add the three sub-commands to an argparse sub-parser collection."""
    helps = {
        "escape": "minimum acceleration (radial thrust) and minimum time (steered) to escape from the Sun",
        "distance": "minimum acceleration (radial thrust) and minimum time (steered) to reach a Sun distance",
        "resonance": "minimum acceleration (radial thrust) and minimum time (steered) to reach an orbit of given period ratio",
    }
    for name, text in helps.items():
        p = sub.add_parser(name, help=text)
        p.add_argument(
            "--kappa", type=float, default=KAPPA_DEFAULT, help="thrust-law exponent (7/6; 1 reproduces Mengali et al. 2012)"
        )
        p.add_argument("--a-au", type=float, default=1.0, help="parking-orbit semimajor axis [AU] (1)")
        p.add_argument("--e0", type=float, default=0.0, help="parking-orbit eccentricity (0; escape only)")
        p.add_argument(
            "--theta0-deg", type=float, default=None, help="switch-on polar angle from perihelion [deg], with --e0 > 0 (0)"
        )
        if name == "escape":
            p.add_argument("--v-inf-km-s", type=float, default=0.0, help="hyperbolic excess speed [km/s] (0)")
        elif name == "distance":
            p.add_argument("--distance-au", type=float, required=True, help="target Sun distance [AU]")
        else:
            p.add_argument("--ratio", type=str, required=True, help="period ratio T/T0, e.g. 3:2 or 1.5")
        p.add_argument("--direct", action="store_true", help="also solve the minimum-acceleration problem by collocation")
        p.add_argument(
            "--max-powered-days",
            type=float,
            default=None,
            help=f"with --direct: bound on its thrust-on time [days] ({DEFAULT_MAX_POWERED_DAYS:g})",
        )
        p.add_argument(
            "--a0-mm-s2", type=float, default=None, help="sail acceleration at 1 AU [mm/s^2]: solve the minimum-time version"
        )
        p.add_argument(
            "--propulsion",
            choices=list(PROPULSIONS),
            default=None,
            help="propulsion of the minimum-time version: the E-sail's cone model (esail, the default), its attitude "
            "model (Huo et al. 2018: esail-huo) or a flat solar sail (solar-ideal, solar-optical)",
        )
        p.add_argument(
            "--alpha-max-deg",
            type=float,
            default=None,
            help="thrust-cone half-angle of the minimum-time version [deg] (20); refused with esail-huo, whose cone is its own",
        )
        p.add_argument(
            "--pitch-max-deg",
            type=float,
            default=None,
            help="largest pitch of the sail normal [deg] of the minimum-time version: esail-huo (none) or a solar sail",
        )
        add_refine_arguments(p)
        p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
        p.add_argument("--plot", type=Path, help="write the energy plane (and the trajectory) to this figure")


def _analysis(args, orbit):
    from esail_ocp.analytic import radial

    if args.command == "escape":
        return radial.escape(orbit, args.kappa, args.v_inf_km_s)
    if args.command == "distance":
        return radial.distance(args.distance_au, orbit, args.kappa)
    return radial.resonance(args.ratio, orbit, args.kappa)


def _direct(args, orbit):
    from esail_ocp.direct import radial as radial_direct

    bound = DEFAULT_MAX_POWERED_DAYS if args.max_powered_days is None else args.max_powered_days
    common = {"kappa": args.kappa, "max_powered_days": bound}
    if args.command == "escape":
        return radial_direct.solve_escape(orbit, v_inf_km_s=args.v_inf_km_s, **common)
    if args.command == "distance":
        return radial_direct.solve_distance(args.distance_au, orbit, **common)
    return radial_direct.solve_resonance(args.ratio, orbit, **common)


def _mission(args, orbit):
    from esail_ocp.missions import DistanceMission, EscapeMission, ResonanceMission

    if args.command == "escape":
        return EscapeMission(orbit, args.v_inf_km_s)
    if args.command == "distance":
        return DistanceMission(args.distance_au, orbit)
    return ResonanceMission(args.ratio, orbit)


def _finite(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _clean(value):
    """The JSON-ready copy of ``value``: every non-finite float becomes null (JSON has no inf)."""
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return _finite(float(value)) if isinstance(value, (float, np.floating)) else value


def _sail(args):
    """The minimum-time version's sail (``ValueError`` on a bad combination, before any solve)."""
    propulsion = args.propulsion or "esail"
    if propulsion.startswith("solar") and args.kappa != KAPPA_DEFAULT:
        raise ValueError(
            f"--kappa = {args.kappa!r} is out of range with --propulsion {propulsion}: a solar sail's thrust falls as "
            "(1 AU / r)^2; --kappa applies to the E-sail and to the closed form"
        )
    return make_sail(propulsion, args.a0_mm_s2, args.alpha_max_deg, kappa=args.kappa, pitch_max_deg=args.pitch_max_deg)


def _min_time(args, orbit, sail) -> tuple[dict, int]:
    from esail_ocp.direct import solve
    from esail_ocp.indirect import solve_indirect
    from esail_ocp.missions import Unreachable
    from esail_ocp.verification.comparison import compare

    try:
        mission = _mission(args, orbit)
    except Unreachable as exc:
        return {"status": "unreachable", "reason": str(exc)}, EXIT_FAILED
    direct = solve(mission, sail)
    out = {
        "propulsion": sail.propulsion,
        "a0_mm_s2": sail.a0_mm_s2,
        # the attitude model's cone is its own, not an input: null, as the rendezvous command's
        "alpha_max_deg": None if sail.propulsion == "esail-huo" else sail.alpha_max_deg,
        "pitch_max_deg": getattr(sail, "pitch_max_deg", None),
        "direct": {
            "status": direct.status,
            "message": direct.message,
            "hint": direct.hint,
            "tf_days": direct.tf_days,
            "coast_arcs_days": [list(a) for a in direct.coast_arcs_days],
            "nodes": direct.nodes,
            "iterations": direct.iterations,
            "verification": None if direct.verification is None else direct.verification.to_dict(),
        },
    }
    if direct.status == "unreachable":
        out["status"] = "unreachable"
        out["reason"] = direct.hint
        return out, EXIT_FAILED
    if not direct.success:
        out["status"] = "failed"
        out["indirect"] = {"status": "not_attempted"}
        return out, EXIT_FAILED
    indirect = solve_indirect(mission, sail, direct)
    out["indirect"] = {
        "status": indirect.status,
        "message": indirect.message,
        "tf_days": indirect.tf_days,
        "residual": _finite(indirect.residual),
        "switch_times_days": list(indirect.switch_times_days),
    }
    if not indirect.success:
        out["status"] = "failed"
        return out, EXIT_FAILED
    cmp = compare(direct, indirect)
    out["status"] = "optimal"
    out["relative_difference_tf"] = cmp.relative_difference_tf
    refined = run_refinement(args, direct)
    if refined is not None:
        out["refinement"] = refined.refinement_dict()
        if not refined.success:
            out["status"] = "failed"
            return out, EXIT_FAILED
        out["refinement"]["relative_difference_tf"] = (indirect.tf_days - refined.tf_days) / refined.tf_days
    return out, EXIT_OK


def run(args) -> int:
    """Run ``escape``, ``distance`` or ``resonance``; returns the exit status."""
    from esail_ocp.analytic import parking

    check_refine_arguments(args)
    if args.max_powered_days is not None and not args.direct:
        raise ValueError(
            f"--max-powered-days = {args.max_powered_days!r} is out of range without --direct: it bounds the "
            "collocation answer's thrust-on time (the closed form has none)"
        )
    if args.max_powered_days is not None:
        positive("--max-powered-days", args.max_powered_days)
    if args.theta0_deg is not None and args.e0 == 0.0:
        raise ValueError(
            f"--theta0-deg = {args.theta0_deg!r} is out of range with --e0 0: a circular parking orbit has no "
            "perihelion to measure the switch-on angle from"
        )
    if args.refine and args.a0_mm_s2 is None:
        raise ValueError("--refine refines the minimum-time solve: it needs --a0-mm-s2 (the closed form needs no refinement)")
    require_a0(
        args,
        ("propulsion", "alpha_max_deg", "pitch_max_deg"),
        "the minimum-time version's sail (the closed form is radial thrust)",
    )
    sail = _sail(args) if args.a0_mm_s2 is not None else None
    orbit = parking.ParkingOrbit(args.a_au, args.e0, 0.0 if args.theta0_deg is None else args.theta0_deg)
    result = _analysis(args, orbit)
    out = {"case": result.case, **result.to_dict()}
    status = EXIT_OK if result.reachable else EXIT_FAILED
    direct = None
    if args.direct:
        if not result.reachable:
            out["direct"] = {"status": "not_attempted", "reason": result.reason}
        else:
            direct = _direct(args, orbit)
            d = direct.to_dict()
            if direct.success:
                d["relative_difference_beta"] = (direct.beta_min - result.beta_min) / result.beta_min
            out["direct"] = d
            if not direct.success:
                status = EXIT_FAILED
    if args.a0_mm_s2 is not None:
        out["min_time"], code = _min_time(args, orbit, sail)
        status = max(status, code)
    if args.plot is not None:
        _plot(args.plot, result, direct)
        out["figure"] = str(args.plot)
    if args.json:
        print(json.dumps(_clean(out), allow_nan=False))
    else:
        _print_text(out, result, direct)
    return status


def _plot(path: Path, result, direct) -> None:
    from esail_ocp.plotting import check_figure_path, plot_energy_plane, plot_radial_trajectory, save_figure, subplots

    path = check_figure_path("--plot", path)
    with_direct = direct is not None and direct.success
    fig, axes = subplots(1, 2 if with_direct else 1, figsize=(13, 5.5))
    axes = list(axes) if with_direct else [axes]
    plot_energy_plane(result, ax=axes[0])
    if with_direct:
        plot_radial_trajectory(direct, ax=axes[1], label=f"direct, beta = {direct.beta_min:.6f}")
    save_figure(fig, path)


def _print_text(out: dict, result, direct) -> None:
    target = {k: v for k, v in result.target.items() if k != "ratio_label"}
    print(f"{result.mission} {target} from {result.orbit.to_dict()}, kappa = {result.kappa:g}")
    if not result.reachable:
        print(f"  {result.reason}")
    else:
        kind = "minimum (attained)" if result.attained else "infimum (approached, never attained)"
        print(f"  case {result.case}: beta_min = {result.beta_min:.6g} ({result.a0_min_mm_s2:.6g} mm/s^2), {kind}")
        if result.jettison_au is not None:
            r_t = (
                "none (the supremum is reached as r -> infinity)"
                if result.tangency.r_t_au is None
                else f"{result.tangency.r_t_au:.6g} AU"
            )
            print(f"  jettison at r = {result.jettison_au:.6g} AU; beta* = {result.tangency.beta_star:.6g}, r_t = {r_t}")
        if result.flight_days is not None:
            print(
                f"  flight time {result.flight_days:.2f} days (thrust {result.powered_days:.2f}, coast {result.coast_days or 0.0:.2f})"
            )
    if "direct" in out:
        d = out["direct"]
        if d.get("status") == "optimal":
            bound = " (powered-time bound active: the infimum is approached from above)" if d["bound_active"] else ""
            print(f"  direct: beta = {d['beta_min']:.8f}, relative difference {d['relative_difference_beta']:+.2e}{bound}")
        else:
            print(f"  direct: {d.get('status')} {d.get('message', d.get('reason', ''))}")
    if "min_time" in out:
        m = out["min_time"]
        if m.get("status") == "optimal":
            cone = (
                f"alpha_max = {m['alpha_max_deg']:g} deg"
                if m["alpha_max_deg"] is not None
                else "attitude model" + ("" if m["pitch_max_deg"] is None else f", pitch <= {m['pitch_max_deg']:g} deg")
            )
            print(
                f"  minimum time at a0 = {m['a0_mm_s2']:g} mm/s^2, {m['propulsion']}, {cone}: direct "
                f"{m['direct']['tf_days']:.4f} days, indirect {m['indirect']['tf_days']:.4f} days "
                f"(relative difference {m['relative_difference_tf']:+.1e})"
            )
            if "refinement" in m:
                r = m["refinement"]
                print(
                    f"  refined: tf = {r['tf_days']:.6f} days, relative difference to the indirect "
                    f"{r['relative_difference_tf']:+.1e}, switches [days]: "
                    f"{', '.join(f'{t:.4f}' for t in r['switch_times_days']) or 'none'}"
                )
        else:
            print(
                f"  minimum time: {m.get('status')}: {m.get('reason') or m.get('direct', {}).get('hint') or m.get('indirect', {}).get('message')}"
            )
    if "figure" in out:
        print(f"  figure: {out['figure']}")


def demo() -> int:
    """The radial part of ``esail-ocp demo``: closed form against collocation, kappa = 1 and 7/6."""
    from esail_ocp.analytic import parking, radial, well
    from esail_ocp.direct import radial as radial_direct

    print("Radial thrust, minimum a0 with one jettison (Mengali, Quarta & Aliasi 2012, kappa = 1; 7/6 is new)")
    status = EXIT_OK
    cases = (
        ("distance 1.524 AU", radial.distance, radial_direct.solve_distance, 1.524, "0.140291"),
        ("resonance 3:2", radial.resonance, radial_direct.solve_resonance, "3:2", "0.1776"),
    )
    for label, analytic_fn, direct_fn, target, paper in cases:
        for kappa in (1.0, 7.0 / 6.0):
            analytic = analytic_fn(target, kappa=kappa)
            direct = direct_fn(target, kappa=kappa)
            published = f" (paper {paper})" if kappa == 1.0 else ""
            if not direct.success:
                print(
                    f"  {label}, kappa = {kappa:.4g}: closed form beta_min = {analytic.beta_min:.6f}{published}; direct FAILED ({direct.message})"
                )
                status = EXIT_FAILED
                continue
            print(
                f"  {label + ',':18s} kappa = {kappa:.4g}: closed form beta_min = {analytic.beta_min:.7f}{published}, "
                f"direct {direct.beta_min:.7f} (relative difference {(direct.beta_min - analytic.beta_min) / analytic.beta_min:+.1e}), "
                f"jettison at {direct.jettison_au:.4f} AU"
            )
    tan = well.tangency(parking.ParkingOrbit(), 1.0)
    print(
        f"  escape from 1 AU: beta* = {tan.beta_star:.6f} (paper 0.203632), an infimum: never attained, approached "
        "as the flight time grows"
    )
    return status
