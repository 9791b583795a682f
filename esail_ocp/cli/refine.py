"""Command-line pieces shared by every command with a minimum-time direct solve: ``--refine``,
the ``--indirect`` check's report and the exit status."""

from __future__ import annotations

import sys

from esail_ocp._validate import in_range
from esail_ocp.options import (
    INDIRECT_MAX_ITERATIONS,
    REFINE_TOLERANCE,
    REFINE_TOLERANCE_RANGE,
    IndirectOptions,
    RefineOptions,
)


def add_refine_arguments(parser) -> None:
    """``--refine`` and ``--tolerance``, shared by every command with a minimum-time direct solve."""
    parser.add_argument(
        "--refine",
        action="store_true",
        help="refine the direct solution: switching structure as phases with free durations, "
        "mesh refined to --tolerance (JSON: 'refinement')",
    )
    parser.add_argument(
        "--tolerance",
        type=float,
        default=None,
        help=f"with --refine: local-error tolerance, canonical units ({REFINE_TOLERANCE:g})",
    )


def check_refine_arguments(args) -> None:
    """Reject --tolerance without --refine, a tolerance out of range, and --refine with a solar
    sail (the refinement knows the E-sail's control laws only), before any solve."""
    propulsion = getattr(args, "propulsion", None) or "esail"
    if args.refine and propulsion not in ("esail", "esail-huo"):
        raise ValueError(
            f"--refine is out of range for --propulsion {propulsion}: the switching-structure refinement "
            "knows the E-sail's control laws only (esail, esail-huo)"
        )
    if args.tolerance is None:
        return
    if not args.refine:
        raise ValueError(f"--tolerance = {args.tolerance!r} is out of range: it applies only with --refine")
    in_range("--tolerance", args.tolerance, *REFINE_TOLERANCE_RANGE)


def check_indirect_arguments(args) -> None:
    """Reject ``--indirect-max-iterations`` without ``--indirect`` (it would do nothing)."""
    if args.indirect_max_iterations is not None and not args.indirect:
        raise ValueError(
            f"--indirect-max-iterations = {args.indirect_max_iterations!r} is out of range without --indirect: "
            "it limits the shooting's Newton iterations"
        )


def require_a0(args, names: tuple, purpose: str) -> None:
    """Refuse sail options (``names``, argparse dests) given without ``--a0-mm-s2``: they set
    ``purpose``, which is not solved without it."""
    given = [name for name in names if getattr(args, name, None) is not None]
    if given and args.a0_mm_s2 is None:
        option = "--" + given[0].replace("_", "-")
        raise ValueError(f"{option} = {getattr(args, given[0])!r} is out of range without --a0-mm-s2: it sets {purpose}")


def run_refinement(args, solution):
    """The refined solution when ``--refine`` was given and the plain solve succeeded, else None."""
    from esail_ocp.direct.refine import refine

    if not args.refine or not solution.success:
        return None
    return refine(solution, RefineOptions() if args.tolerance is None else RefineOptions(tolerance=args.tolerance))


def refine_and_check(args, solution, report: dict) -> tuple:
    """``--refine``, ``--csv`` and ``--indirect`` after a direct solve, shared by the commands:
    the refinement's and the shooting's summaries added to the JSON ``report``, the time
    histories (the refined ones where there are) written; (refined or None, indirect or None)."""
    from esail_ocp.indirect import solve_indirect
    from esail_ocp.io import write_csv

    refined = run_refinement(args, solution)
    if refined is not None:
        report["refinement"] = refined.refinement_dict()
    best = refined if refined is not None and refined.success else solution
    if solution.success and args.csv:
        write_csv(best.to_dataframe(), args.csv)
    indirect = None
    if args.indirect:
        indirect = (
            solve_indirect(best, options=IndirectOptions(max_iterations=args.indirect_max_iterations or INDIRECT_MAX_ITERATIONS))
            if solution.success
            else None
        )
        indirect_report(report, solution, refined, indirect)
    return refined, indirect


def refined_line(refined) -> str:
    """One line of text on a successful refinement: flight time, arcs, switches, errors."""
    return (
        f"  refined: tf = {refined.tf_days:.6f} days, arcs {' | '.join(a.label for a in refined.arcs)}, "
        f"switches [days]: {', '.join(f'{t:.4f}' for t in refined.switch_times_days) or 'none'}; "
        f"local error {refined.max_local_error:.1e} <= {refined.tolerance:g}, re-simulated final-state "
        f"error {refined.verification.final_state_error:.1e}"
    )


#: Exit status of a failed solve, refinement or shooting.
EXIT_SOLVE_FAILED = 1


def indirect_report(report: dict, solution, refined, indirect) -> None:
    """Add the ``--indirect`` check to the JSON ``report``: the shooting's summary (or why it was
    not attempted), and the relative flight-time differences of the plain and the refined solve."""
    report["indirect"] = (
        indirect.to_dict()
        if indirect is not None
        else {
            "status": "not_attempted",
            "message": "the direct solve failed, so there are no costates to start from",
            "tf_days": None,
            "residual": None,
        }
    )
    ok = indirect is not None and indirect.success
    report["relative_difference_tf"] = (indirect.tf_days - solution.tf_days) / solution.tf_days if ok else None
    if refined is not None:
        report["refinement"]["relative_difference_tf"] = (
            (indirect.tf_days - refined.tf_days) / refined.tf_days if ok and refined.success else None
        )


def failure_status(solution, refined, indirect) -> int | None:
    """:data:`EXIT_SOLVE_FAILED` with one line on stderr for the first of the plain solve, the
    refinement and the shooting that failed; None when none did."""
    if not solution.success:
        print(f"esail-ocp: solve failed: {solution.message}: {solution.hint}", file=sys.stderr)
        return EXIT_SOLVE_FAILED
    if refined is not None and not refined.success:
        print(f"esail-ocp: refinement failed: {refined.message}: {refined.hint}", file=sys.stderr)
        return EXIT_SOLVE_FAILED
    if indirect is not None and not indirect.success:
        print(
            f"esail-ocp: indirect solve failed: {indirect.message} (residual {indirect.residual:.3e}): {indirect.hint}",
            file=sys.stderr,
        )
        return EXIT_SOLVE_FAILED
    return None
