"""Missions between bodies on dates: :func:`solve_dated` (a convenience over :func:`esail_ocp.solve`)
and the smallest sail for an arrival date (:func:`solve_arriving`).

:func:`esail_ocp.solve` starts a dated transfer (:class:`esail_ocp.missions.dated.BodyTransfer`)
on the dates where the orbit-to-orbit optimum between the bodies' orbits, turned to depart from
the origin, meets the target (:mod:`esail_ocp.missions.phasing`), each held on its date then,
with a window, released, and keeps the fastest (docs/method.md, section 22).
"""

from __future__ import annotations

import math
from dataclasses import replace

from esail_ocp import _validate
from esail_ocp.direct.multistart import solve
from esail_ocp.direct.transfer import solve_transfer
from esail_ocp.missions.dated import BodyTransfer
from esail_ocp.missions.ephemeris import format_date
from esail_ocp.models.esail import MAX_A0_MM_S2
from esail_ocp.options import SolveOptions
from esail_ocp.solution import Solution


def orbit_to_orbit(mission: BodyTransfer, sail, options: SolveOptions | None = None, *, longitudes_deg=None) -> Solution:
    """The orbit-to-orbit optimum between the bodies' orbits at the window's middle
    (:meth:`BodyTransfer.reference`): the phasing's reference, and the lower bound the dated
    transfers approach (docs/method.md, section 22).

    Parameters
    ----------
    mission : BodyTransfer
        The dated mission.
    sail : Sail
        The propulsion model.
    options : SolveOptions, optional
        As for :func:`esail_ocp.solve`.
    longitudes_deg : sequence of float, optional
        The departure longitudes of its starts (:func:`~esail_ocp.direct.transfer.solve_transfer`).

    Returns
    -------
    Solution
    """
    return solve_transfer(replace(mission, reference_solution=None).reference(), sail, options, longitudes_deg=longitudes_deg)


def solve_dated(mission: BodyTransfer, sail, options: SolveOptions | None = None, *, reference=None, dates_days=None) -> Solution:
    """:func:`esail_ocp.solve` of a dated ``mission`` from a given reference or dates (a convenience).

    Parameters
    ----------
    mission : BodyTransfer
        The mission; its date fixed, or free in its window.
    sail : Sail
        The propulsion model.
    options : SolveOptions, optional
        As for :func:`esail_ocp.solve` (``refine`` refines the fastest start alone).
    reference : Solution, optional
        The orbit-to-orbit optimum the guesses are made from (:attr:`BodyTransfer.reference_solution`;
        :func:`orbit_to_orbit`, solved when not given).
    dates_days : sequence of float, optional
        The start dates (TDB days from J2000, in the window: :attr:`BodyTransfer.start_dates_days`);
        by default the phasing dates (for a fixed date: that date).

    Returns
    -------
    Solution
        The fastest converged start's solution (its mission carries its dates:
        :meth:`BodyTransfer.solved`), with ``starts`` listing every start where there were several
        (:class:`~esail_ocp.direct.multistart.StartResult`); if none converged, the first start's failure.

    Examples
    --------
    A dated transfer from two given start dates (the solves, a minute or so, are skipped here):

    >>> from esail_ocp import Sail, body_transfer, parse_date, solve_dated
    >>> mission = body_transfer("earth", "mars", "2030-01-01", window_days=365)
    >>> dates = [parse_date("2030-03-01"), parse_date("2030-09-01")]
    >>> sol = solve_dated(mission, Sail(1.0, 20.0), dates_days=dates)  # doctest: +SKIP
    >>> sol.status, len(sol.starts)  # doctest: +SKIP
    ('optimal', 2)

    Only a dated mission is accepted:

    >>> from esail_ocp import Rendezvous
    >>> solve_dated(Rendezvous.to_target("mars"), Sail(1.0, 20.0))
    Traceback (most recent call last):
    ...
    ValueError: mission = ... is out of range: must be a BodyTransfer
    """
    if not isinstance(mission, BodyTransfer):
        raise ValueError(f"mission = {mission!r} is out of range: must be a BodyTransfer")
    if reference is not None:
        mission = replace(mission, reference_solution=reference)
    if dates_days is not None:
        mission = replace(mission, start_dates_days=dates_days)
    return solve(mission, sail, options)


#: The largest a0 [mm/s^2] :func:`solve_arriving` tries before it reports that none was found.
A0_SEARCH_MAX_MM_S2 = 10.0
#: :func:`solve_arriving` stops when the earliest arrival is within this many days of the date asked.
ARRIVAL_TOLERANCE_DAYS = 1e-3
#: The factor by which :func:`solve_arriving` widens its a0 bracket, and its most solves.
A0_SEARCH_FACTOR = 1.5
A0_SEARCH_MAX_SOLVES = 40


def solve_arriving(
    mission: BodyTransfer,
    sail,
    arrive_days: float,
    *,
    a0_max_mm_s2: float = A0_SEARCH_MAX_MM_S2,
    tolerance_days: float = ARRIVAL_TOLERANCE_DAYS,
    options: SolveOptions | None = None,
) -> Solution:
    """The smallest a0 whose earliest arrival is the date ``arrive_days``, and its trajectory.

    With the arrival date fixed, a faster sail arrives earlier than asked and may wait; the
    question is the least sail that makes the date. The earliest arrival EA(a0) (over the window,
    :attr:`BodyTransfer.objective` ``"arrival"``, or the shortest flight from a fixed date)
    decreases with a0, so the answer is the root of EA(a0) = arrive_days: bracketed by factors of
    :data:`A0_SEARCH_FACTOR` from the sail's a0, then found by the Illinois variant of regula falsi
    in log a0, each solve started from its nearest solved neighbour.

    Parameters
    ----------
    mission : BodyTransfer
        The departure (fixed, or free in the window) and the arrival body; its objective is
        replaced by the earliest arrival. Its :attr:`~BodyTransfer.reference_solution`, where
        given, is the orbit-to-orbit optimum of the first solve's phasing.
    sail : Sail
        The propulsion model; its a0 is where the search starts.
    arrive_days : float
        The arrival date, TDB days from J2000, after the window's start.
    a0_max_mm_s2 : float
        The largest a0 tried [mm/s^2], at most :data:`esail_ocp.models.esail.MAX_A0_MM_S2`.
    tolerance_days : float
        How close to the date the earliest arrival must come [days], in [1e-6, 1].
    options : SolveOptions, optional
        As for :func:`esail_ocp.solve`, for every solve of the search.

    Returns
    -------
    Solution
        The minimum-time (earliest-arrival) solution of the smallest a0 found (``sail.a0_mm_s2``),
        arriving on the date to ``tolerance_days`` (or, where EA(a0) jumps across the date between
        opportunities, arriving early, which ``hint`` says); ``attempts`` lists every a0 tried and its
        arrival. Where no a0 up to ``a0_max_mm_s2`` arrives by the date, status ``"failed"`` with
        message ``"No_A0_Found"``: that none was found, which is no proof that none exists (the
        direct solver finds local optima).

    Examples
    --------
    The least sail that reaches Mars by a date (a search of several solves, minutes, skipped here):

    >>> from esail_ocp import Sail, body_transfer, parse_date, solve_arriving
    >>> mission = body_transfer("earth", "mars", "2030-01-01", window_days=365)
    >>> sol = solve_arriving(mission, Sail(1.0, 20.0), parse_date("2031-06-01"))  # doctest: +SKIP
    >>> sol.status, sol.sail.a0_mm_s2 <= 10.0  # the search's largest a0  # doctest: +SKIP
    ('optimal', True)

    An arrival before the departure is refused at once:

    >>> solve_arriving(mission, Sail(1.0, 20.0), parse_date("2029-01-01"))
    Traceback (most recent call last):
    ...
    ValueError: arrive = 2029-01-01T00:00:00 is out of range: must be after the departure window opens (2030-01-01T00:00:00)
    """
    if not isinstance(mission, BodyTransfer):
        raise ValueError(f"mission = {mission!r} is out of range: must be a BodyTransfer")
    arrive = _validate.finite("arrive_days", arrive_days)
    if arrive <= mission.depart_days:
        raise ValueError(
            f"arrive = {format_date(arrive)} is out of range: must be after the departure "
            f"{'window opens' if mission.free_date else 'date'} ({format_date(mission.depart_days)})"
        )
    for body in (mission.origin, mission.target):
        body.check_time(arrive)
    tolerance_days = _validate.in_range("tolerance_days", tolerance_days, 1e-6, 1.0)
    a0_max = _validate.in_range("a0_max_mm_s2", a0_max_mm_s2, sail.a0_mm_s2, MAX_A0_MM_S2)  # a Sail's own range
    goal = replace(mission, objective="arrival") if mission.free_date else mission
    log, solved = [], {}

    def arrival_of(a0: float) -> float | None:
        """EA(a0) in days, or None where the solve failed."""
        trial = replace(sail, a0_mm_s2=a0)
        if not solved:
            solution = solve(goal, trial, options)
        else:
            near = min(solved, key=lambda k: abs(math.log(k / a0)))
            prev = solved[near]
            start = replace(goal, departure_guess_days=prev.mission.solved_departure_days) if goal.free_date else goal
            solution = solve(start, trial, options, guess=prev)
            if not solution.success:  # from the phased guess, all starts
                solution = solve(goal, trial, options)
        if not solution.success:
            log.append(f"a0 = {a0:.6g} mm/s^2: {solution.status} ({solution.message})")
            return None
        solved[a0] = solution
        ea = solution.mission.solved_departure_days + solution.tf_days
        log.append(f"a0 = {a0:.6g} mm/s^2: arrives {format_date(ea)} ({ea - arrive:+.4f} days)")
        return ea

    def done(a0: float) -> Solution:
        return replace(solved[a0], attempts=tuple(log))

    def not_found(why: str) -> Solution:
        last = next(iter(solved.values()), None)
        hint = f"{why}; this is not a proof that no sail can (the direct solver finds local optima)"
        if last is None:
            from esail_ocp.direct.solver import _empty_failure, _Posed

            last = _empty_failure(_Posed(goal, sail, 0), "hermite-simpson", status="failed", message="No_A0_Found", hint=hint)
        return replace(last, status="failed", message="No_A0_Found", hint=hint, tf_days=None, attempts=tuple(log))

    a0 = sail.a0_mm_s2
    ea = arrival_of(a0)
    if ea is None:
        return not_found(f"the solve at the starting a0 = {a0:g} mm/s^2 failed")
    if abs(ea - arrive) <= tolerance_days:
        return done(a0)
    # bracket [lo, hi]: EA(lo) > arrive >= EA(hi)
    lo = hi = None
    if ea > arrive:
        lo, f_lo = a0, ea - arrive
        while hi is None:
            a0 = min(a0 * A0_SEARCH_FACTOR, a0_max)
            ea = arrival_of(a0)
            if ea is not None and ea <= arrive:
                hi, f_hi = a0, ea - arrive
            elif a0 >= a0_max or len(log) >= A0_SEARCH_MAX_SOLVES:
                return not_found(f"no a0 up to {a0_max:g} mm/s^2 arrives by {format_date(arrive)}")
            elif ea is not None:
                lo, f_lo = a0, ea - arrive
    else:
        hi, f_hi = a0, ea - arrive
        while lo is None:
            a0 = a0 / A0_SEARCH_FACTOR
            ea = arrival_of(a0)
            if ea is not None and ea > arrive:
                lo, f_lo = a0, ea - arrive
            elif len(log) >= A0_SEARCH_MAX_SOLVES or ea is None:
                return not_found(f"the bracket below a0 = {hi:g} mm/s^2 could not be closed")
            else:
                hi, f_hi = a0, ea - arrive
    # Illinois regula falsi in log a0
    side = 0
    while len(log) < A0_SEARCH_MAX_SOLVES:
        x_lo, x_hi = math.log(lo), math.log(hi)
        x = x_hi - f_hi * (x_hi - x_lo) / (f_hi - f_lo)
        a0 = math.exp(x)
        ea = arrival_of(a0)
        if ea is None:
            a0 = math.sqrt(lo * hi)  # bisect past a failed solve
            ea = arrival_of(a0)
            if ea is None:
                return not_found(f"solves failed inside the bracket [{lo:g}, {hi:g}] mm/s^2")
        f = ea - arrive
        if abs(f) <= tolerance_days:
            return done(a0)
        if f > 0:
            lo, f_lo = a0, f
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = a0, f
            if side == 1:
                f_lo *= 0.5
            side = 1
        if (hi - lo) / hi < 1e-10:
            # EA(a0) jumps across the date (from one opportunity, or local optimum, to another):
            # the least a0 found that makes it arrives early and waits
            early = arrive - (solved[hi].mission.solved_departure_days + solved[hi].tf_days)
            log.append(f"the earliest arrival jumps across the date at a0 = {hi:.6g} mm/s^2: it arrives {early:.3f} days early")
            return replace(done(hi), hint=log[-1])
    return not_found(f"no convergence in {A0_SEARCH_MAX_SOLVES} solves (bracket [{lo:g}, {hi:g}] mm/s^2)")
