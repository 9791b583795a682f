"""``esail-ocp transfer``: a minimum-time transfer between two Keplerian orbits in three dimensions.

The departure is the 1 AU circle in the ecliptic unless ``--from`` names a body or
``--from-elements`` gives an orbit; the target is a body (a planet's J2000 mean orbit, any
asteroid of the shipped MPC catalogue by designation) or ``--to-elements``. A free departure
anomaly (the default) is solved from every departure longitude of ``--longitudes-deg`` and the
fastest kept (:func:`esail_ocp.direct.transfer.solve_transfer`); the report lists them all.
AU and degrees at this boundary. With ``--depart DATE`` it is a mission between the bodies on
dates instead (:mod:`esail_ocp.cli.dated`).
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from esail_ocp.cli.flags import with_flags
from esail_ocp.cli.refine import (
    add_refine_arguments,
    check_indirect_arguments,
    check_refine_arguments,
    failure_status,
    refine_and_check,
    refined_line,
)
from esail_ocp.io import check_output_path
from esail_ocp.missions.orbits import KeplerOrbit, body_orbit
from esail_ocp.missions.transfer import ONE_AU_CIRCLE, OrbitTransfer
from esail_ocp.models.by_name import PROPULSIONS, make_sail
from esail_ocp.options import INDIRECT_MAX_ITERATIONS, SolveOptions

EXIT_OK = 0
ELEMENTS = ("A_AU", "E", "I_DEG", "NODE_DEG", "ARGP_DEG")


def add_parser(sub, positive_int) -> None:
    """The ``transfer`` subcommand's arguments."""
    from esail_ocp.cli.dated import add_dated_arguments

    p = sub.add_parser("transfer", help="minimum-time transfer between two Keplerian orbits in 3D (AU, degrees)")
    start = p.add_mutually_exclusive_group()
    start.add_argument("--from", dest="origin", help="departure body: a planet's J2000 mean orbit (earth, ...) or an asteroid")
    start.add_argument("--from-elements", nargs=5, type=float, metavar=ELEMENTS, help="departure orbit's elements")
    goal = p.add_mutually_exclusive_group(required=True)
    goal.add_argument("--to", dest="target", help="target body: mars, venus, ... (J2000 mean orbits) or '433 Eros', ...")
    goal.add_argument("--to-elements", nargs=5, type=float, metavar=ELEMENTS, help="target orbit's elements")
    arrival = p.add_mutually_exclusive_group()
    arrival.add_argument("--plane-only", action="store_true", help="reach the target's orbit plane only")
    arrival.add_argument("--inclination-deg", type=float, help="reach this inclination only [deg], in [0, 180]")
    p.add_argument("--departure-anomaly-deg", type=float, help="fixed departure true anomaly [deg] (default: free)")
    p.add_argument("--arrival-anomaly-deg", type=float, help="fixed arrival true anomaly on the target [deg] (default: free)")
    p.add_argument(
        "--longitudes-deg",
        nargs="+",
        type=float,
        default=None,
        help="departure longitudes from the target's node tried for a free departure (0 30 ... 330)",
    )
    p.add_argument("--a0-mm-s2", type=float, required=True, help="acceleration at 1 AU [mm/s^2]")
    p.add_argument(
        "--alpha-max-deg",
        type=float,
        default=None,
        help="thrust-cone half-angle [deg] (20); refused with esail-huo, whose cone is its own",
    )
    p.add_argument(
        "--pitch-max-deg",
        type=float,
        default=None,
        help="largest pitch of the sail normal [deg]: esail-huo (none) or a solar sail",
    )
    p.add_argument("--propulsion", choices=list(PROPULSIONS), default="esail", help="propulsion model (esail)")
    p.add_argument("--nodes", type=int, default=None, help="mesh points (default: automatic, >= 101)")
    p.add_argument("--max-iter", type=positive_int, default=None, help="IPOPT iteration limit")
    p.add_argument("--indirect", action="store_true", help="also solve by shooting, seeded by the direct costates")
    p.add_argument(
        "--indirect-max-iterations",
        type=positive_int,
        default=None,
        help=f"with --indirect: Newton iterations of the shooting ({INDIRECT_MAX_ITERATIONS})",
    )
    add_refine_arguments(p)
    add_dated_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--csv", type=Path, help="write the time histories to this CSV file")


def _orbit(flags: tuple, name, elements, default) -> KeplerOrbit:
    """The orbit of a body (``flags[0]``) or of elements (``flags[1]``); a ``ValueError`` names
    the flag, and for elements the element, that is wrong."""
    body_flag, elements_flag = flags
    if elements is not None:
        try:
            return KeplerOrbit(*elements)
        except ValueError as exc:
            given = " ".join(f"{float(v):g}" for v in elements)
            element = dict(zip(("a_au", "e", "i_deg", "node_deg", "argp_deg"), ELEMENTS))
            raise ValueError(f"{elements_flag} {given}: {with_flags(str(exc), element)}") from None
    if name is not None:
        try:
            return body_orbit(name)
        except ValueError as exc:
            raise ValueError(with_flags(str(exc), {"name": body_flag, "query": body_flag})) from None
    return default


def mission_of(args) -> OrbitTransfer:
    """The transfer the arguments ask for (``ValueError`` naming a bad one)."""
    departure = _orbit(("--from", "--from-elements"), args.origin, args.from_elements, ONE_AU_CIRCLE)
    target = _orbit(("--to", "--to-elements"), args.target, args.to_elements, None)
    arrival = "plane" if args.plane_only else "inclination" if args.inclination_deg is not None else "orbit"
    return OrbitTransfer(
        target,
        departure,
        departure_anomaly_deg=args.departure_anomaly_deg,
        arrival_anomaly_deg=args.arrival_anomaly_deg,
        arrival=arrival,
        inclination_deg=args.inclination_deg,
    )


def run(args) -> int:
    """Solve, check and report one transfer; the exit status."""
    from esail_ocp.cli.dated import check_dated_arguments, run_dated

    check_dated_arguments(args)
    if args.csv:
        check_output_path("--csv", args.csv)
    check_refine_arguments(args)
    check_indirect_arguments(args)
    sail = make_sail(args.propulsion, args.a0_mm_s2, args.alpha_max_deg, pitch_max_deg=args.pitch_max_deg)
    if args.depart is not None:
        return run_dated(args, sail)
    mission = mission_of(args)
    if args.longitudes_deg is not None:  # checked by the mission, before any solve
        mission = replace(mission, start_longitudes_deg=tuple(args.longitudes_deg))
    mission.check_sail(sail)
    options = {"max_iter": args.max_iter} if args.max_iter else None
    # The solver is imported once the input is checked: a refusal does not wait for it.
    from esail_ocp.direct.transfer import departure_longitude_deg, solve_transfer

    solution = solve_transfer(mission, sail, SolveOptions(nodes=args.nodes, ipopt_options=options))
    report = solution.to_dict()
    report["departure_longitude_deg"] = departure_longitude_deg(solution) if solution.success else None
    report["departure_longitudes_tried"] = [start.to_dict() for start in solution.starts]
    report.pop("starts", None)
    refined, indirect = refine_and_check(args, solution, report)
    if args.json:
        print(json.dumps(report))
    elif solution.success:
        check = solution.verification
        print(
            f"{mission.name}: tf = {solution.tf_days:.3f} days, departure at {report['departure_longitude_deg']:.2f} deg "
            f"from the target's node ({solution.iterations} IPOPT iterations)"
        )
        for start in solution.starts:
            found = f"{start.tf_days:.3f} days, departs at {start.found:.2f} deg" if start.tf_days else start.message
            print(f"  start at {start.start:g} deg: {found}")
        print(f"  re-simulated: largest terminal-condition residual {check.final_state_error:.1e} (canonical)")
        if refined is not None and refined.success:
            print(refined_line(refined))
        if indirect is not None and indirect.success:
            print(
                f"  indirect (shooting): tf = {indirect.tf_days:.6f} days, residual {indirect.residual:.1e}, "
                f"relative difference {report['relative_difference_tf']:.2e}"
                + (
                    f" (refined: {report['refinement']['relative_difference_tf']:.2e})"
                    if refined is not None and refined.success
                    else ""
                )
            )
    failed = failure_status(solution, refined, indirect)
    return EXIT_OK if failed is None else failed
