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
import math
from dataclasses import replace

from esail_ocp.cli.flags import with_flags
from esail_ocp.missions.dated import body_transfer, check_step
from esail_ocp.missions.ephemeris import body_ephemeris, format_date, parse_date
from esail_ocp.options import SolveOptions

EXIT_OK = 0
#: The step of ``--scan`` when ``--scan-step-days`` is not given [days].
SCAN_STEP_DAYS = 10.0
#: The orbit-to-orbit options that have no meaning between bodies on dates.
ORBIT_ONLY = ("from_elements", "to_elements", "plane_only", "inclination_deg", "departure_anomaly_deg", "arrival_anomaly_deg")
#: The longest departure window, days: the 250 years of Standish's elements (1800-2050), the
#: longest span of any ephemeris the package reads; the window's close is then checked against the
#: bodies' own ephemerides.
MAX_WINDOW_DAYS = 250 * 365.25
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
    if args.window_days is not None and not (math.isfinite(args.window_days) and 0.0 < args.window_days <= MAX_WINDOW_DAYS):
        raise ValueError(
            f"--window-days = {args.window_days!r} is out of range: must be in (0, {MAX_WINDOW_DAYS:g}] "
            "(omit it for a fixed departure date)"
        )
    if args.earliest_arrival and args.window_days is None:
        raise ValueError("--earliest-arrival is out of range without --window-days: from a fixed date it is the shortest flight")
    if args.earliest_arrival and args.arrive is not None:
        raise ValueError("--earliest-arrival is out of range with --arrive: the arrival date is given")
    if (args.scan or args.scan_step_days is not None) and args.window_days is None:
        raise ValueError("--scan is out of range without --window-days: it scans the departure window")
    if args.scan_step_days is not None and not args.scan:
        raise ValueError(f"--scan-step-days = {args.scan_step_days!r} is out of range without --scan")


def _body(flag: str, name: str):
    """The ephemeris of ``--from`` or ``--to``; a ``ValueError`` names the flag."""
    try:
        return body_ephemeris(name)
    except ValueError as exc:
        raise ValueError(with_flags(str(exc), {"name": flag, "query": flag})) from None


def _check_date(flag: str, text: str, days: float, bodies) -> None:
    """``ValueError`` naming ``flag`` and the date as given when it is outside a body's ephemeris."""
    for body in bodies:
        span = body.valid_days
        if span is not None and not span[0] <= days <= span[1]:
            raise ValueError(
                f"{flag} = {text!r} is out of range for {body.name}: its ephemeris is valid from "
                f"{body.valid[0]} to {body.valid[1]}"
            )


def mission_of(args):
    """The dated mission the arguments ask for, its dates checked against the ephemerides: the
    departure window (``--depart``, ``--window-days``) the origin's and the target's."""
    origin, target = _body("--from", args.origin or "earth"), _body("--to", args.target)
    depart = parse_date(args.depart, "--depart")
    _check_date("--depart", args.depart, depart, (origin, target))
    window = args.window_days or 0.0
    for body in (origin, target):
        span = body.valid_days
        if span is not None and depart + window > span[1]:
            raise ValueError(
                f"--window-days = {window:g} is out of range with --depart {args.depart}: the window closes on "
                f"{format_date(depart + window)[:10]}, after the ephemeris of {body.name} ends ({body.valid[1]}); "
                f"at most {span[1] - depart:.0f} days"
            )
    return body_transfer(
        origin,
        target,
        depart,
        window_days=window,
        flyby=args.flyby,
        launch_v_inf_km_s=args.launch_v_inf_km_s or 0.0,
        objective="arrival" if args.earliest_arrival else "flight_time",
    )


def check_dates(args, mission, sail) -> float | None:
    """The ``--arrive`` date (TDB days from J2000, None if not given) after checking, before any
    solve, that the mission can arrive within the target's ephemeris: a fixed arrival in it and
    after the departure, or else every departure of the window early enough that a flight
    (:meth:`~esail_ocp.missions.dated.BodyTransfer.earliest_flight_days`) arrives before it ends."""
    if args.arrive is not None:
        arrive = parse_date(args.arrive, "--arrive")
        if arrive <= mission.depart_days:
            raise ValueError(f"--arrive = {args.arrive!r} is out of range: must be after the departure (--depart {args.depart})")
        _check_date("--arrive", args.arrive, arrive, (mission.target,))
        return arrive
    latest = mission.latest_departure_days(sail)
    if latest is None:
        return None
    flight = mission.earliest_flight_days(sail)
    bound = f"a flight of at least {flight:.0f} days (half the estimated flight time)" if flight > 0.0 else "any flight"
    ends = f"the ephemeris of {mission.target.name} ends ({mission.target.valid[1]})"
    if mission.depart_days >= latest:
        raise ValueError(
            f"--depart = {args.depart!r} is out of range: {bound} arrives after {ends}; depart "
            f"{'by' if flight > 0.0 else 'before'} {format_date(latest)[:10]}"
        )
    if mission.depart_days + mission.window_days >= latest:
        raise ValueError(
            f"--window-days = {mission.window_days:g} is out of range with --depart {args.depart}: from the window's close, "
            f"{bound} arrives after {ends}; at most {latest - mission.depart_days:.0f} days"
        )
    return None


def run_dated(args, sail) -> int:
    """Solve, check and report one dated transfer; the exit status."""
    check_dated_arguments(args)
    mission = mission_of(args)
    mission.check_sail(sail)
    arrive = check_dates(args, mission, sail)
    if args.scan:
        check_step(
            "--scan-step-days", SCAN_STEP_DAYS if args.scan_step_days is None else args.scan_step_days, mission.window_days
        )
    # The solvers are imported once the input is checked: a refusal does not wait for them.
    from esail_ocp.cli.refine import failure_status, refine_and_check, refined_line
    from esail_ocp.direct import solve
    from esail_ocp.direct.dated import orbit_to_orbit, solve_arriving
    from esail_ocp.studies.departures import scan_departures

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
        step = SCAN_STEP_DAYS if args.scan_step_days is None else args.scan_step_days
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
