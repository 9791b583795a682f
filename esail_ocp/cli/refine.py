"""Command-line pieces shared by every command with a minimum-time direct solve: ``--refine``."""

from __future__ import annotations

from esail_ocp._validate import in_range
from esail_ocp.direct.refine import DEFAULT_TOLERANCE, TOLERANCE_RANGE, refine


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
        help=f"with --refine: local-error tolerance, canonical units ({DEFAULT_TOLERANCE:g})",
    )


def check_refine_arguments(args) -> None:
    """Reject --tolerance without --refine, a tolerance out of range, and --refine with a solar
    sail (the refinement knows the E-sail's control law only), before any solve."""
    propulsion = getattr(args, "propulsion", "esail")
    if args.refine and propulsion != "esail":
        raise ValueError(
            f"--refine is out of range for --propulsion {propulsion}: the switching-structure refinement "
            "knows the E-sail's control law only"
        )
    if args.tolerance is None:
        return
    if not args.refine:
        raise ValueError(f"--tolerance = {args.tolerance!r} is out of range: it applies only with --refine")
    in_range("--tolerance", args.tolerance, *TOLERANCE_RANGE)


def run_refinement(args, solution):
    """The refined solution when ``--refine`` was given and the plain solve succeeded, else None."""
    if not args.refine or not solution.success:
        return None
    return refine(solution, tolerance=DEFAULT_TOLERANCE if args.tolerance is None else args.tolerance)
