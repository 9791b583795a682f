"""Command line: ``esail-ocp rendezvous | transfer | design | escape | distance | resonance | nea | sweep | reproduce | demo``.

Exit status: 0 on success, 1 when the solve fails (or, with ``--indirect``, when the shooting does
not converge) or the target is unreachable, 2 on invalid input (one line on stderr).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from esail_ocp.cli import nea as cli_nea
from esail_ocp.cli import radial as cli_radial
from esail_ocp.cli import transfer as cli_transfer
from esail_ocp.cli.flags import flags_of, with_flags
from esail_ocp.cli.refine import (
    add_refine_arguments,
    check_indirect_arguments,
    check_refine_arguments,
    failure_status,
    indirect_report,
    refined_line,
    run_refinement,
)
from esail_ocp.constants import R_MARS_AU, R_VENUS_AU
from esail_ocp.io import check_output_path, check_table_path, read_table, write_csv
from esail_ocp.missions import TARGETS_AU, Rendezvous
from esail_ocp.models.by_name import PROPULSIONS, make_sail
from esail_ocp.models.esail import KAPPA_DEFAULT, Sail
from esail_ocp.options import INDIRECT_MAX_ITERATIONS, IndirectOptions, SolveOptions

EXIT_OK, EXIT_SOLVE_FAILED, EXIT_BAD_INPUT = 0, 1, 2


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr and exit status 2, and an option that
    takes values is never left without one."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")

    def _get_values(self, action, arg_strings):
        # argparse drops a value "--" (``--window-days=--``) and then hands the option an empty
        # list without converting it: refuse it as a missing value, naming the option.
        if action.option_strings and action.nargs != 0 and arg_strings and all(a == "--" for a in arg_strings):
            raise argparse.ArgumentError(action, f"expected a value, got {' '.join(arg_strings)!r}")
        return super()._get_values(action, arg_strings)


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return value


def _build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="esail-ocp", description="E-sail mission design by optimal control.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    ren = sub.add_parser("rendezvous", help="minimum-time circle-to-circle rendezvous")
    target = ren.add_mutually_exclusive_group(required=True)
    target.add_argument("--target", choices=sorted(TARGETS_AU), help="the paper's Mars or Venus orbit")
    target.add_argument("--rf-au", type=float, help="target orbit radius [AU]")
    ren.add_argument("--r0-au", type=float, default=1.0, help="departure orbit radius [AU] (1)")
    ren.add_argument(
        "--propulsion",
        choices=list(PROPULSIONS),
        default="esail",
        help="E-sail (cone model), the E-sail's attitude model (Huo et al. 2018: esail-huo), or a flat solar sail "
        "with the ideal or the optical (JPL square sail) force model (esail)",
    )
    ren.add_argument(
        "--a0-mm-s2",
        type=float,
        default=0.5,
        help="acceleration at 1 AU [mm/s^2]; a solar sail's characteristic acceleration (0.5)",
    )
    ren.add_argument(
        "--alpha-max-deg",
        type=float,
        default=None,
        help="thrust-cone half-angle [deg], up to 90 for a solar sail's normal (20); refused with esail-huo, whose cone is its own",
    )
    ren.add_argument(
        "--pitch-max-deg",
        type=float,
        default=None,
        help="largest pitch of the sail normal from the Sun line [deg]: esail-huo (none by default) or a solar sail",
    )
    ren.add_argument("--kappa", type=float, default=KAPPA_DEFAULT, help="thrust-law exponent, E-sail only (7/6)")
    ren.add_argument("--nodes", type=int, default=None, help="mesh points (default: automatic, >= 101)")
    ren.add_argument("--max-iter", type=_positive_int, default=None, help="IPOPT iteration limit")
    ren.add_argument(
        "--indirect", action="store_true", help="also solve by shooting on Pontryagin's conditions, seeded by the direct costates"
    )
    ren.add_argument(
        "--indirect-max-iterations",
        dest="indirect_max_iterations",
        type=_positive_int,
        default=None,
        help=f"with --indirect: Newton iterations of the shooting ({INDIRECT_MAX_ITERATIONS})",
    )
    add_refine_arguments(ren)
    ren.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    ren.add_argument("--csv", type=Path, help="write the time histories to this CSV file (the refined ones with --refine)")
    ren.add_argument("--plot", type=Path, help="write a figure of trajectory and controls (png, pdf, svg)")

    cli_transfer.add_parser(sub, _positive_int)

    des = sub.add_parser("design", help="a0, voltage, tether length and power of a sail design (Mengali et al. 2008)")
    des.add_argument("--wire-radius-um", type=float, required=True, help="radius of each tether wire [um]")
    des.add_argument("--voltage-kv", type=_voltage, default="optimal", help="tether potential [kV] or 'optimal' (V*)")
    des.add_argument(
        "--payload-fraction",
        type=float,
        default=None,
        help="payload mass / total mass, in [0, 1); with --payload-kg it sizes the tethers (Eq. 13)",
    )
    des.add_argument(
        "--payload-kg", type=float, default=None, help="payload mass [kg]; without --payload-fraction give --tether-length-km"
    )
    des.add_argument(
        "--tether-length-km",
        type=float,
        default=None,
        help="total tether length [km], with --payload-kg and no --payload-fraction",
    )
    des.add_argument("--tethers", type=_positive_int, default=100, help="number of tethers (100)")
    des.add_argument("--k-t", type=float, default=4.3, help="multi-wire tether coefficient (4.3)")
    des.add_argument("--beta-kg-w", type=float, default=0.25, help="mass-to-power ratio [kg/W] (0.25)")
    des.add_argument(
        "--rho-w-kg-m3", "--rho-w", dest="rho_w_kg_m3", type=float, default=4000.0, help="wire density [kg/m^3] (4000)"
    )
    des.add_argument("--n-cm3", type=float, default=7.3, help="solar-wind electron density at 1 AU [cm^-3] (7.3)")
    des.add_argument("--te-ev", type=float, default=12.0, help="solar-wind electron temperature at 1 AU [eV] (12)")
    des.add_argument("--v-sw-km-s", type=float, default=400.0, help="solar-wind speed [km/s] (400)")
    des.add_argument("--target", choices=sorted(TARGETS_AU), help="also fly a minimum-time rendezvous with this design")
    des.add_argument(
        "--propulsion",
        choices=["esail", "esail-huo"],
        default=None,
        help="E-sail model of the --target rendezvous: the cone model or the attitude model (Huo et al. 2018), "
        "a_c the design's a0 (esail)",
    )
    des.add_argument(
        "--alpha-max-deg", type=float, default=None, help="thrust-cone half-angle for --target [deg] (20; not with esail-huo)"
    )
    des.add_argument(
        "--pitch-max-deg", type=float, default=None, help="largest pitch of the sail normal for --target [deg], esail-huo (none)"
    )
    des.add_argument("--full-physics", action="store_true", help="with --target: Eq. 1 thrust law instead of (1/r)^(7/6)")
    des.add_argument("--json", action="store_true", help="print one JSON object on stdout")

    cli_radial.add_parsers(sub)
    cli_nea.add_parser(sub)

    swp = sub.add_parser("sweep", help="rendezvous over a grid of a0, alpha_max, kappa and r_f: one table row per point")
    swp_target = swp.add_mutually_exclusive_group()
    swp_target.add_argument("--target", choices=sorted(TARGETS_AU), default=None, help="the paper's Mars or Venus orbit (mars)")
    swp_target.add_argument("--rf-au", type=float, nargs="+", help="target orbit radii [AU]")
    swp.add_argument(
        "--propulsion",
        choices=list(PROPULSIONS),
        nargs="+",
        default=["esail"],
        help="propulsion systems, e.g. esail solar-optical (esail)",
    )
    swp.add_argument("--a0-mm-s2", type=float, nargs="+", default=[0.5], help="accelerations at 1 AU [mm/s^2] (0.5)")
    swp.add_argument(
        "--alpha-max-deg", type=float, nargs="+", default=None, help="thrust-cone half-angles [deg] (20; not with esail-huo)"
    )
    swp.add_argument(
        "--pitch-max-deg", type=float, nargs="+", default=None, help="pitch limits [deg] of esail-huo or a solar sail (none)"
    )
    swp.add_argument("--kappa", type=float, nargs="+", default=[KAPPA_DEFAULT], help="thrust-law exponents (7/6)")
    swp.add_argument("--indirect", action="store_true", help="check every point by the indirect solver")
    swp.add_argument("--refine", action="store_true", help="refine every point (esail_ocp.direct.refine)")
    swp.add_argument(
        "--out", type=Path, help="table (.csv, or .parquet with pyarrow), written after every point; a rerun resumes it"
    )
    swp.add_argument("--retry-failed", action="store_true", help="on resuming --out, solve its failed points again")
    swp.add_argument("--backend", choices=["serial", "processes", "dask"], default="processes", help="where to run (processes)")
    swp.add_argument("--workers", type=_positive_int, default=None, help="processes or Dask workers (every core)")
    swp.add_argument("--scheduler", default=None, help="with --backend dask: scheduler address (default: a LocalCluster)")
    swp.add_argument("--progress", action="store_true", help="progress bar on stderr")

    rep = sub.add_parser("reproduce", help="a figure of the papers: writes OUT/NAME.png and the table OUT/NAME.csv")
    rep.add_argument("name", nargs="?", help="figure name (see --list)")
    rep.add_argument("--list", action="store_true", help="list the figures available")
    rep.add_argument("--all", action="store_true", help="every figure of the list, one after another (about 10 minutes)")
    rep.add_argument("--out", type=Path, default=Path("."), help="folder for the figure and its table (.)")
    rep.add_argument("--serial", action="store_true", help="one process instead of every core")
    rep.add_argument("--progress", action="store_true", help="progress bar on stderr (sweeps and fig13)")
    rep.add_argument(
        "--catalogue",
        default=None,
        help="for the near-Earth-asteroid figures (mqa2012-fig17, -fig18, -table2): gtoc5 (default), mpc or a file",
    )

    demo = sub.add_parser("demo", help="the paper's Earth-Mars and Earth-Venus cases, with a figure")
    demo.add_argument("--out", type=Path, default=Path("."), help="folder for the figure and CSV (.)")
    return parser


def _voltage(text: str):
    if text.strip().lower() == "optimal":
        return "optimal"
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of kV or 'optimal', got {text!r}") from None


def _design(args) -> int:
    from esail_ocp.models.design import SailDesign
    from esail_ocp.models.mass_budget import MassModel
    from esail_ocp.models.physics import SolarWind

    rendezvous_options = {
        "--full-physics": args.full_physics or None,
        "--alpha-max-deg": args.alpha_max_deg,
        "--propulsion": args.propulsion,
        "--pitch-max-deg": args.pitch_max_deg,
    }
    given = [name for name, value in rendezvous_options.items() if value is not None]
    if not args.target and given:
        raise ValueError(f"{', '.join(given)}: options of the rendezvous, they need --target mars|venus")
    wind = SolarWind(args.n_cm3, args.te_ev, args.v_sw_km_s)
    design = SailDesign(
        args.wire_radius_um,
        args.voltage_kv,
        payload_fraction=args.payload_fraction,
        payload_kg=args.payload_kg,
        tether_length_km=args.tether_length_km,
        tethers=args.tethers,
        mass=MassModel(args.k_t, args.beta_kg_w, args.rho_w_kg_m3),
        wind=wind,
    )
    report = design.summary()
    status = EXIT_OK
    if args.target:
        # the combination checked as any command's (make_sail), the sail built with the design's law
        propulsion = args.propulsion or "esail"
        make_sail(propulsion, design.a0_mm_s2, args.alpha_max_deg, pitch_max_deg=args.pitch_max_deg)
        if propulsion == "esail-huo":
            sail = design.attitude_sail(args.pitch_max_deg, full_physics=args.full_physics)
        else:
            sail = design.sail(20.0 if args.alpha_max_deg is None else args.alpha_max_deg, full_physics=args.full_physics)
        from esail_ocp.direct import solve  # once the design is checked

        solution = solve(Rendezvous.to_target(args.target), sail)
        law = "full physics (Eq. 1)" if args.full_physics else "(1/r)^(7/6)"
        report["rendezvous"] = solution.to_dict() | {"thrust_law": law, "propulsion": sail.propulsion}
        status = EXIT_OK if solution.success else EXIT_SOLVE_FAILED
    if args.json:
        print(json.dumps(report))
    else:
        for key, value in report.items():
            if key != "rendezvous":
                print(f"{key:24s} {'-' if value is None else f'{value:.6g}'}")
        if args.target:
            r = report["rendezvous"]
            print(
                f"rendezvous with {args.target}: {r['status']}, tf = {r['tf_days']} days ({r['propulsion']}, {r['thrust_law']})"
            )
    return status


def _rendezvous(args) -> int:
    mission = Rendezvous.to_target(args.target, args.r0_au) if args.target else Rendezvous(args.rf_au, args.r0_au)
    if args.propulsion.startswith("solar") and args.kappa != KAPPA_DEFAULT:
        raise ValueError(
            f"--kappa = {args.kappa!r} is out of range for --propulsion {args.propulsion}: "
            "a solar sail's thrust falls as (1 AU / r)^2; --kappa applies to the E-sail only"
        )
    sail = make_sail(args.propulsion, args.a0_mm_s2, args.alpha_max_deg, args.kappa, pitch_max_deg=args.pitch_max_deg)
    # Check the outputs before spending time on the solve.
    if args.csv:
        check_output_path("--csv", args.csv)
    if args.plot:
        from esail_ocp.plotting import check_figure_path

        check_figure_path("--plot", args.plot)
    check_refine_arguments(args)
    check_indirect_arguments(args)
    options = SolveOptions(nodes=args.nodes, ipopt_options={"max_iter": args.max_iter} if args.max_iter else None)
    # The solver is imported once the input is checked: a refusal does not wait for it.
    from esail_ocp.direct import solve

    # a solar sail's problem has local optima with feathered arcs: several first guesses
    solution = solve(mission, sail, options)
    report = solution.to_dict()
    refined = run_refinement(args, solution)
    if refined is not None:
        report["refinement"] = refined.refinement_dict()
    best = refined if refined is not None and refined.success else solution  # what the files show
    if solution.success:
        check = solution.verification  # the control history flown again (RK4 or DOP853), attached by solve
        if args.csv:
            write_csv(best.to_dataframe(), args.csv)
        if args.plot:
            from esail_ocp.plotting import plot_rendezvous, save_figure

            save_figure(plot_rendezvous(best), args.plot)
    indirect = None
    if args.indirect:
        indirect = _indirect(best, args.indirect_max_iterations or INDIRECT_MAX_ITERATIONS)
        indirect_report(report, solution, refined, indirect)
    if args.json:
        print(json.dumps(report))
    elif solution.success:
        print(
            f"{mission.name}: tf = {solution.tf_days:.2f} days ({solution.iterations} IPOPT iterations), "
            f"coast arcs [days]: {_arcs(solution)}"
        )
        print(
            f"  re-simulated with DOP853: misses the target orbit by {check.terminal_radius_error_km:.2f} km "
            f"and {check.terminal_velocity_error_m_s * 1e3:.2f} mm/s"
        )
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
                + "; switches [days]: "
                + ", ".join(f"{t:.4f}" for t in indirect.switch_times_days)
            )
    failed = failure_status(solution, refined, indirect)
    return EXIT_OK if failed is None else failed


def _indirect(solution, max_iter: int):
    """The shooting solution seeded by ``solution``'s costates; None when the direct solve failed."""
    from esail_ocp.indirect import solve_indirect

    if not solution.success:
        return None
    return solve_indirect(solution, options=IndirectOptions(max_iterations=max_iter))


def _arcs(solution) -> str:
    return ", ".join(f"{a:.1f}-{b:.1f}" for a, b in solution.coast_arcs_days) or "none"


def _demo(args) -> int:
    """The main job: the paper's two cases at a0 = 0.5 mm/s^2, alpha_max = 20 deg."""
    from esail_ocp.direct import solve
    from esail_ocp.direct.refine import refine
    from esail_ocp.plotting import plot_rendezvous, save_figure

    if not args.out.is_dir():
        raise ValueError(f"--out = {str(args.out)!r} is out of range: must be an existing folder")
    check_output_path("--out", args.out / "earth_mars_rendezvous.png")
    sail = Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    status = EXIT_OK
    print("Minimum-time rendezvous, a0 = 0.5 mm/s^2, alpha_max = 20 deg, kappa = 7/6")
    print("(Mengali, Quarta & Janhunen 2008 report 587 days to Mars and 327 days to Venus)")
    for target, radius in (("mars", R_MARS_AU), ("venus", R_VENUS_AU)):
        solution = solve(Rendezvous(rf_au=radius), sail)
        if not solution.success:
            print(f"  Earth-{target.title()}: FAILED ({solution.message}): {solution.hint}")
            status = EXIT_SOLVE_FAILED
            continue
        check = solution.verification
        print(
            f"  Earth-{target.title():5s}: tf = {solution.tf_days:8.3f} days; coast arcs [days]: {_arcs(solution)}; "
            f"build + solve {solution.build_time_s + solution.solve_time_s:.2f} s; re-simulation misses the "
            f"target orbit by {check.terminal_radius_error_km:.1f} km, {check.terminal_velocity_error_m_s * 1e3:.1f} mm/s"
        )
        indirect = _indirect(solution, INDIRECT_MAX_ITERATIONS)
        if indirect.success:
            print(
                f"               indirect check (Pontryagin shooting): tf = {indirect.tf_days:8.3f} days, relative "
                f"difference {(indirect.tf_days - solution.tf_days) / solution.tf_days:+.1e}, shooting residual "
                f"{indirect.residual:.0e}, |H - 1| <= {indirect.max_hamiltonian_error:.0e}"
            )
        else:
            print(f"               indirect check FAILED: {indirect.message} (residual {indirect.residual:.3e})")
            status = EXIT_SOLVE_FAILED
        refined = refine(solution)
        if refined.success and indirect.success:
            print(
                f"               refined (switches as phase boundaries, local error <= {refined.tolerance:g}): "
                f"tf = {refined.tf_days:.6f} days, relative difference to the indirect "
                f"{(indirect.tf_days - refined.tf_days) / refined.tf_days:+.1e}"
            )
        elif not refined.success:
            print(f"               refinement FAILED: {refined.message}: {refined.hint}")
            status = EXIT_SOLVE_FAILED
        if target == "mars":
            figure = args.out / "earth_mars_rendezvous.png"
            save_figure(plot_rendezvous(solution), figure)
            write_csv(solution.to_dataframe(), args.out / "earth_mars_rendezvous.csv")
            print(f"  figure: {figure}")
    return max(status, cli_radial.demo())


def _sweep(args) -> int:
    from esail_ocp.options import Execution
    from esail_ocp.studies.grid import rendezvous_problem, snake_order

    rf = [TARGETS_AU[args.target or "mars"]] if not args.rf_au else args.rf_au
    if args.alpha_max_deg is None and "esail-huo" not in args.propulsion:
        args.alpha_max_deg = [20.0]  # the paper's cone, a column of the table as it always was
    grid = {
        "propulsion": args.propulsion,
        "rf_au": rf,
        "kappa": args.kappa,
        # a cone or a pitch limit only where given: the attitude model has no cone to sweep
        **({} if args.alpha_max_deg is None else {"alpha_max_deg": args.alpha_max_deg}),
        **({} if args.pitch_max_deg is None else {"pitch_max_deg": args.pitch_max_deg}),
        "a0_mm_s2": args.a0_mm_s2,
    }
    if "esail-huo" in args.propulsion and args.alpha_max_deg is not None:
        raise ValueError(
            f"--alpha-max-deg = {args.alpha_max_deg!r} is out of range with --propulsion esail-huo: its thrust cone is "
            "its own (asin(1/3) = 19.47 deg at most); sweep its --pitch-max-deg instead, or sweep the cone model apart"
        )
    if any(p.startswith("solar") for p in args.propulsion) and args.kappa != [KAPPA_DEFAULT]:
        raise ValueError(
            f"--kappa = {args.kappa!r} is out of range with --propulsion {' '.join(args.propulsion)}: "
            "a solar sail's thrust falls as (1 AU / r)^2; --kappa applies to the E-sail only"
        )
    if args.retry_failed and not args.out:
        raise ValueError("--retry-failed is out of range without --out: it solves again the failed points of a table resumed")
    # Every point's mission and sail built before the sweep starts: a bad value is refused (exit 2,
    # naming its flag) rather than recorded as a failed point.
    for point in snake_order(grid):
        mission, sail = rendezvous_problem(point)
        mission.check_sail(sail)
        mission.spiral_guess(sail)  # the first guess's own check: a thrust too weak to fly the spiral
    if args.out:
        check_table_path("--out", args.out)
        _check_resumable("--out", args.out)
    execution = Execution(
        backend=args.backend, workers=args.workers, scheduler=args.scheduler, progress=args.progress, out=args.out
    )
    # The sweep (pandas, the solver) is imported once every point is checked.
    import pandas as pd

    from esail_ocp.studies.sweep import SweepOptions, sweep

    table = sweep(
        grid,
        options=SweepOptions(indirect=args.indirect, refine=args.refine),
        execution=execution,
        retry_failed=args.retry_failed,
    )
    columns = [
        c
        for c in (
            "propulsion",
            "rf_au",
            "kappa",
            "alpha_max_deg",
            "pitch_max_deg",
            "a0_mm_s2",
            "status",
            "tf_days",
            "iterations",
            "relative_difference_tf",
            "tf_refined_days",
        )
        if c in table
    ]
    with pd.option_context("display.width", 200, "display.max_rows", 10_000):
        print(table[columns].to_string(index=False, float_format=lambda v: f"{v:.6g}"))
    failed = int((table["status"] != "optimal").sum())
    if failed:
        first = table[table["status"] != "optimal"].iloc[0]
        print(
            f"esail-ocp: {failed} of {len(table)} points failed (status and message in the table; the first: "
            f"{first['status']}, {first.get('message')})",
            file=sys.stderr,
        )
    return EXIT_OK if failed == 0 else EXIT_SOLVE_FAILED


def _check_resumable(flag: str, path: Path) -> None:
    """``ValueError`` naming ``flag`` and the file when an existing table to resume cannot be read
    as one (random bytes, a cut-off binary file), before any solve (:func:`esail_ocp.io.read_table`
    words it)."""
    if path.is_file() and path.stat().st_size > 0:
        read_table(path, flag)


def _reproduce(args) -> int:
    from esail_ocp.options import Execution
    from esail_ocp.studies.figures import FIGURES, reproduce

    if args.list or not (args.name or args.all):
        width = max(len(n) for n in FIGURES)
        for name, figure in FIGURES.items():
            print(f"{name:{width}s}  {figure.title}" + (f"  [{figure.note}]" if figure.note else ""))
        if not args.list:
            print("esail-ocp reproduce: give a NAME from the list above", file=sys.stderr)
        return EXIT_OK if args.list else EXIT_BAD_INPUT
    if args.all and args.name:
        print("esail-ocp reproduce: give a NAME or --all, not both", file=sys.stderr)
        return EXIT_BAD_INPUT
    names = list(FIGURES) if args.all else [args.name]
    if args.catalogue is not None and not any("catalogue" in FIGURES[n].parameters for n in names if n in FIGURES):
        print(
            f"esail-ocp reproduce: --catalogue applies to the near-Earth-asteroid figures only "
            f"({', '.join(n for n, f in FIGURES.items() if 'catalogue' in f.parameters)})",
            file=sys.stderr,
        )
        return EXIT_BAD_INPUT
    status = EXIT_OK
    for name in names:
        parameters = (
            {"catalogue": args.catalogue}
            if args.catalogue is not None and name in FIGURES and "catalogue" in FIGURES[name].parameters
            else None
        )
        try:
            execution = Execution(backend="serial" if args.serial else "processes", progress=args.progress)
            result = reproduce(name, args.out, parameters=parameters, execution=execution)
        except RuntimeError as exc:  # a solve that failed with nothing to draw; with --all, go on
            print(f"esail-ocp reproduce {name}: {exc}", file=sys.stderr)
            status = EXIT_SOLVE_FAILED
            continue
        print(f"{name}: {result.summary}")
        print(f"  figure {result.figure_path}, table {result.table_path} ({len(result.table)} rows)", flush=True)
        if not result.ok:
            print(f"esail-ocp reproduce {name}: not every check passed (see the table)", file=sys.stderr)
            status = EXIT_SOLVE_FAILED
    return status


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``esail-ocp`` command."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "rendezvous":
            return _rendezvous(args)
        if args.command == "transfer":
            return cli_transfer.run(args)
        if args.command == "design":
            return _design(args)
        if args.command in ("escape", "distance", "resonance"):
            return cli_radial.run(args)
        if args.command == "reproduce":
            return _reproduce(args)
        if args.command == "nea":
            return cli_nea.run(args)
        if args.command == "sweep":
            return _sweep(args)
        return _demo(args)
    except (ValueError, OSError) as exc:
        # OSError: an output file that passed the checks but still could not be written.
        print(f"esail-ocp: error: {with_flags(str(exc), *flags_of(parser, args))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:  # Ctrl-C: a stop, not a failure; a table of --out is whole and resumes
        import signal

        if argv is None:  # the command itself: a second Ctrl-C while the interpreter ends changes nothing
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        print(
            "esail-ocp: interrupted (Ctrl-C): stopped; a table written with --out keeps every point finished, "
            "and the same command resumes it",
            file=sys.stderr,
        )
        return 128 + signal.SIGINT  # 130: the shells' status of a command ended by SIGINT


if __name__ == "__main__":
    sys.exit(main())
