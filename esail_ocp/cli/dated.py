"""``esail-ocp transfer --depart DATE``: a minimum-time transfer between bodies on dates.

The departure is from a body (``--from``, the Earth-Moon barycentre by default) on ``--depart``,
or free in [DATE, DATE + ``--window-days``]; the arrival at ``--to`` is a rendezvous, or with
``--flyby`` a flyby (position only). ``--launch-v-inf-km-s`` lets a launcher add an excess speed
up to that, in any direction. ``--arrive DATE`` fixes the arrival date: then the answer is the
smallest a0 that makes it, ``--a0-mm-s2`` being where the search starts
(:func:`esail_ocp.direct.dated.solve_arriving`). Dates are ISO (TDB) at this boundary.
"""

from __future__ import annotations

import json
from dataclasses import replace

from esail_ocp.cli.refine import failure_status, refine_and_check, refined_line
from esail_ocp.direct import solve
from esail_ocp.direct.dated import orbit_to_orbit, solve_arriving
from esail_ocp.missions.dated import body_transfer
from esail_ocp.missions.ephemeris import parse_date
from esail_ocp.options import SolveOptions
from esail_ocp.studies.departures import scan_departures

EXIT_OK = 0
#: The orbit-to-orbit options that have no meaning between bodies on dates.
ORBIT_ONLY = ("from_elements", "to_elements", "plane_only", "inclination_deg", "departure_anomaly_deg", "arrival_anomaly_deg")
#: The options that need --depart.
DATED_ONLY = ("window_days", "arrive", "launch_v_inf_km_s", "flyby", "earliest_arrival", "scan", "scan_step_days")


def add_dated_arguments(p) -> None:
    """The dated options of ``transfer``."""
    p.add_argument("--depart", help="departure date (ISO, TDB), or the start of the window with --window-days")
    p.add_argument("--window-days", type=float, default=None, help="with --depart: the departure is free in [DATE, DATE + D]")
    p.add_argument("--arrive", help="with --depart: fixed arrival date (ISO, TDB); the answer is the smallest a0 that makes it")
    p.add_argument(
        "--launch-v-inf-km-s", type=float, default=None, help="with --depart: the launcher's largest excess speed [km/s] (0)"
    )
    p.add_argument("--flyby", action="store_true", help="with --depart: arrive at the target's position only")
    p.add_argument(
        "--earliest-arrival",
        action="store_true",
        help="with --depart and --window-days: minimise the arrival date rather than the flight time",
    )
    p.add_argument(
        "--scan",
        action="store_true",
        help="with --window-days: also the flight time at every --scan-step-days of the window, each checked "
        "indirectly (JSON: 'scan')",
    )
    p.add_argument("--scan-step-days", type=float, default=None, help="with --scan: the step of the dates [days] (10)")


def check_dated_arguments(args) -> None:
    """``ValueError`` for a dated option without ``--depart``, or an orbit-to-orbit one with it."""
    given = [name for name in DATED_ONLY if getattr(args, name, None) not in (None, False)]
    if args.depart is None:
        if given:
            option = "--" + given[0].replace("_", "-")
            raise ValueError(
                f"{option} = {getattr(args, given[0])!r} is out of range without --depart: it applies to a dated mission"
            )
        return
    orbit = [name for name in ORBIT_ONLY if getattr(args, name, None) not in (None, False)]
    if orbit or args.longitudes_deg is not None:
        option = "--" + (orbit[0] if orbit else "longitudes_deg").replace("_", "-")
        raise ValueError(
            f"{option} is out of range with --depart: a mission between bodies on dates takes bodies "
            "(--from, --to), not orbits or anomalies"
        )
    if args.window_days is not None and not args.window_days > 0.0:
        raise ValueError(
            f"--window-days = {args.window_days!r} is out of range: must be > 0 (omit it for a fixed departure date)"
        )
    if args.earliest_arrival and args.window_days is None:
        raise ValueError("--earliest-arrival is out of range without --window-days: from a fixed date it is the shortest flight")
    if args.earliest_arrival and args.arrive is not None:
        raise ValueError("--earliest-arrival is out of range with --arrive: the arrival date is given")
    if (args.scan or args.scan_step_days is not None) and args.window_days is None:
        raise ValueError("--scan is out of range without --window-days: it scans the departure window")
    if args.scan_step_days is not None and not args.scan:
        raise ValueError(f"--scan-step-days = {args.scan_step_days!r} is out of range without --scan")


def mission_of(args):
    """The dated mission the arguments ask for."""
    return body_transfer(
        args.origin or "earth",
        args.target,
        parse_date(args.depart, "--depart"),
        window_days=args.window_days or 0.0,
        flyby=args.flyby,
        launch_v_inf_km_s=args.launch_v_inf_km_s or 0.0,
        objective="arrival" if args.earliest_arrival else "flight_time",
    )


def run_dated(args, sail) -> int:
    """Solve, check and report one dated transfer; the exit status."""
    check_dated_arguments(args)
    mission = mission_of(args)
    mission.check_sail(sail)
    arrive = parse_date(args.arrive, "--arrive") if args.arrive is not None else None
    if arrive is not None and arrive <= mission.depart_days:
        raise ValueError(f"--arrive = {args.arrive!r} is out of range: must be after the departure (--depart {args.depart})")
    options = SolveOptions(nodes=args.nodes, ipopt_options={"max_iter": args.max_iter} if args.max_iter else None)
    reference = orbit_to_orbit(mission, sail)
    mission = replace(mission, reference_solution=reference)
    if arrive is None:
        solution = solve(mission, sail, options)
    else:
        solution = solve_arriving(mission, sail, arrive, options=options)
    report = solution.to_dict()
    report["orbit_to_orbit_tf_days"] = reference.tf_days
    report["departure_dates_tried"] = [start.to_dict() for start in solution.starts]
    report.pop("starts", None)
    if arrive is not None:
        report["a0_min_mm_s2"] = solution.sail.a0_mm_s2 if solution.success else None
    if mission.flyby:
        report["flyby_relative_speed_km_s"] = (
            solution.mission.relative_speed_km_s(solution.x[:, -1]) if solution.success else None
        )
    scan = None
    if args.scan:
        step = 10.0 if args.scan_step_days is None else args.scan_step_days
        scan = scan_departures(mission, sail, step_days=step, reference=reference)
        report["scan"] = scan.scan_list()
    refined, indirect = refine_and_check(args, solution, report)
    if args.json:
        print(json.dumps(report))
    elif solution.success:
        dated = solution.mission
        print(
            f"{dated.name}: tf = {solution.tf_days:.3f} days, departs {dated.departure_date()}, arrives "
            f"{dated.arrival_date()} ({solution.iterations} IPOPT iterations)"
        )
        if arrive is not None:
            print(f"  smallest a0 that arrives on {args.arrive}: {solution.sail.a0_mm_s2:.6f} mm/s^2")
        if mission.flyby:
            print(f"  flyby relative speed {report['flyby_relative_speed_km_s']:.3f} km/s")
        print(f"  orbit to orbit (no phasing): {reference.tf_days:.3f} days")
        for start in solution.starts:
            found = f"{start.tf_days:.3f} days, departs {start.found}" if start.tf_days else start.message
            print(f"  start on {start.start[:10]}: {found}")
        if scan is not None:
            for point in scan.scan_list():
                found = f"{point['tf_days']:.3f} days" if point["tf_days"] is not None else point["status"]
                print(f"  scan: departs {point['departure_date'][:10]}: {found}")
        print(f"  re-simulated: largest terminal-condition residual {solution.verification.final_state_error:.1e} (canonical)")
        if refined is not None and refined.success:
            print(refined_line(refined))
        if indirect is not None and indirect.success:
            print(
                f"  indirect (shooting): tf = {indirect.tf_days:.6f} days, departs {indirect.mission.departure_date()}, "
                f"relative difference {report['relative_difference_tf']:.2e}"
            )
    failed = failure_status(solution, refined, indirect)
    return EXIT_OK if failed is None else failed
