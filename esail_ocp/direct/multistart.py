"""The verb: :func:`solve` answers every mission, from every start the mission supplies.

A minimum-time problem has local optima: in the departure longitude of an orbit transfer
(docs/method.md, section 16), in the phasing date of a dated mission (section 22), between a
spiral and a dive towards the Sun in a steered escape (section 20), between feathered and
unfeathered arcs of a solar sail. One solve from one first guess proves nothing. So a mission
says where to start (:meth:`esail_ocp.missions.base.MissionBase.starts`:
:mod:`esail_ocp.missions.starts`), and one driver here solves every start, keeps the best by the
mission's own figure of merit, lists every start with what it found (``Solution.starts``,
:class:`StartResult`), re-simulates the answer kept and refines it when asked. A failed start is
recorded and the search goes on.

The search is still local: the best of the starts tried. The answer says how many starts it
took (``Solution.starts``; a single solve lists none), and ``SolveOptions(multi_start=False)``
solves from the mission's first start alone.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

from esail_ocp.direct.solver import check_interfaces, solve_one, verified
from esail_ocp.options import SolveOptions
from esail_ocp.solution import Solution
from esail_ocp.transcriptions import get_transcription

#: IPOPT's barrier update for the release from a held solution: the adaptive update stays next
#: to its start (the monotone one's first large barrier parameter throws it into another
#: optimum, as in the refinement: :data:`esail_ocp.direct.refine.REFINE_IPOPT_OPTIONS`).
RELEASE_IPOPT_OPTIONS = {"mu_strategy": "adaptive"}


@dataclass(frozen=True)
class StartResult:
    """One start of a multi-start solve and what it found.

    Attributes
    ----------
    start : float or str
        Where it started: a departure longitude [deg] from the target's node, a date (ISO, TDB),
        or a first guess's name.
    status, message : str
        The (released) solve's status and IPOPT's message.
    tf_days : float or None
        Its flight time where it converged.
    found : float, str or None
        What the released variable converged to (a departure longitude [deg, 0-360), a departure
        date), where it converged and the start has one.
    fixed_tf_days : float or None
        The flight time with the variable held at the start (None where that solve failed or the
        start holds nothing).
    solution : Solution or None
        The start's answer (its local optimum, to continue from: :mod:`esail_ocp.studies.inclination`).

    Examples
    --------
    Built by the multi-start solvers (:func:`esail_ocp.solve_transfer`, :func:`esail_ocp.solve`
    of a dated mission), one per start, in :attr:`Solution.starts`:

    >>> from esail_ocp import StartResult
    >>> start = StartResult(start=90.0, status="failed", message="Infeasible_Problem_Detected", tf_days=None, found=None)
    >>> sorted(start.to_dict())
    ['fixed_tf_days', 'found', 'message', 'start', 'status', 'tf_days']
    """

    start: float | str
    status: str
    message: str
    tf_days: float | None
    found: float | str | None
    fixed_tf_days: float | None = None
    solution: Solution | None = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {
            "start": self.start,
            "status": self.status,
            "message": self.message,
            "tf_days": self.tf_days,
            "found": self.found,
            "fixed_tf_days": self.fixed_tf_days,
        }


def solve(mission, sail, options: SolveOptions | None = None, *, guess=None) -> Solution:
    """Solve the minimum-time problem of ``mission`` for ``sail`` by direct collocation.

    Every mission kind: circle to circle, radial and steered parking-orbit missions, 3D orbit to
    orbit, dated body to body. The mission supplies its starts (module docstring): the fastest
    converged start is kept, re-simulated, and refined when ``options.refine`` is set.

    Parameters
    ----------
    mission
        The mission (:class:`esail_ocp.Rendezvous`, :class:`esail_ocp.OrbitTransfer`, a dated
        :class:`~esail_ocp.missions.dated.BodyTransfer`, ...; the contract:
        :class:`esail_ocp.contracts.Mission`).
    sail
        The propulsion model (:class:`esail_ocp.Sail`, :class:`esail_ocp.HuoSail`, a solar sail;
        :class:`esail_ocp.contracts.Propulsion`).
    options : SolveOptions, optional
        Mesh, transcription, IPOPT options, retries, warm start, multi-start, refinement
        (:class:`esail_ocp.options.SolveOptions`; its defaults when None).
    guess : Guess, Solution or IndirectSolution, optional
        Solve from this first guess alone instead of the mission's starts (a local search:
        continuation from a solved neighbour, whose multipliers also warm-start IPOPT when its
        problem has the same shape; ``Solution.dual_warm_start`` says whether they did).

    Returns
    -------
    Solution or RefinedSolution
        The best start's solution, re-simulated (``verification``), with ``starts`` listing every
        start where there were several (:class:`StartResult`); its
        :class:`~esail_ocp.direct.refined.RefinedSolution` (the plain solve in ``plain``) with
        ``options.refine``. ``status == "optimal"`` with ``tf_days`` when IPOPT converged;
        ``"unreachable"`` (reason in ``hint``) when the mission's first guess never meets the
        target; otherwise ``"failed"`` with IPOPT's return status in ``message`` (if no start
        converged, the first start's failure).

    Examples
    --------
    Earth to Mars, the first paper's case (Mengali et al. 2008, "Numerical Simulations": 587 days):

    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> sol.status, round(sol.tf_days)
    ('optimal', 587)
    >>> sol.verification.terminal_radius_error_km < 100  # re-simulated: within the paper's 100 km
    True
    """
    options = SolveOptions() if options is None else options
    if not isinstance(options, SolveOptions):
        raise ValueError(f"options = {options!r} is out of range: must be a SolveOptions or None")
    get_transcription(options.method)
    check_interfaces(mission, sail)
    mission.check_sail(sail)
    if options.refine is not None:
        from esail_ocp.direct.refine import _require_esail

        _require_esail(sail, mission)
    if guess is not None:
        best = solve_one(mission, sail, options, guess)
    else:
        best = _best_of_starts(mission, sail, options)
    if options.verify:
        best = verified(best)  # only the answer kept is flown again: the other starts are discarded
    if options.refine is None or not best.success:
        return best
    from esail_ocp.direct.refine import refine

    refine_options = options.refine
    if refine_options.ipopt_options is None:  # the refinement's IPOPT options default to the solve's
        refine_options = replace(refine_options, ipopt_options=options.ipopt_options)
    return replace(refine(best, refine_options), starts=best.starts)


def _start_options(options: SolveOptions, start) -> SolveOptions:
    """The options of a start's solves: its iteration cap under the caller's own IPOPT options,
    and no retries where the start says so (one of several fails fast instead)."""
    user = dict(options.ipopt_options or {})
    ipopt = {"max_iter": start.max_iter, **user} if start.max_iter is not None else user
    return replace(options, ipopt_options=ipopt or None, retries=options.retries and start.retries, refine=None)


def _best_of_starts(mission, sail, options: SolveOptions) -> Solution:
    """The best of the solves from every start ``mission`` supplies, with the list of starts."""
    needed = mission.reference()
    reference = None
    if needed is not None:
        # the phasing's reference (a dated mission's orbit-to-orbit optimum), by its own starts and defaults
        reference = solve(needed, sail)
        if not reference.success:
            return replace(reference, hint=f"the reference ({needed.name}) failed ({reference.message}): {reference.hint}")
    starts = list(mission.starts(sail, reference))
    if not options.multi_start:
        starts = starts[:1]
    t_start = time.perf_counter()
    records, best, first, released = [], None, None, False
    for start in starts:
        solution, held = _solve_start(start, sail, _start_options(options, start))
        released = released or held is not None
        if first is None:
            first = solution
            if solution.status == "unreachable":
                return solution  # the mission's own first guess never meets the target: say so
        records.append(
            StartResult(
                start.start,
                solution.status,
                solution.message,
                solution.tf_days,
                start.found(solution) if solution.success else None,
                None if held is None else held.tf_days,
                solution,
            )
        )
        if solution.success and (best is None or mission.figure_of_merit_days(solution) < mission.figure_of_merit_days(best)):
            best = solution
    answer = first if best is None else best
    if len(starts) < 2 and not released:
        return answer  # the mission's own first guess, solved once: nothing to list
    spent = time.perf_counter() - t_start
    return replace(answer, starts=tuple(records), timings={**answer.timings, "starts": len(starts), "all_starts_s": spent})


def _solve_start(start, sail, options: SolveOptions) -> tuple[Solution, Solution | None]:
    """(answer, held solution or None) of one start: its first solve, then the release from it."""
    held_mission, held_guess = start.first()
    held = solve_one(held_mission, sail, options, held_guess)
    released = start.release(held)
    if released is None:
        return held, None
    free, guess = released
    release_options = options.with_ipopt(**RELEASE_IPOPT_OPTIONS) if guess is held else options
    return solve_one(free, sail, release_options, guess), held
