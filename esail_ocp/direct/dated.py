"""Missions between bodies on dates: first guesses phased with the target, starts, the fastest kept.

A dated transfer (:class:`esail_ocp.missions.dated.BodyTransfer`) is the orbit-to-orbit transfer
between the bodies' orbits with the phasing added: the target must be where the spacecraft
arrives. Its first guess is therefore the orbit-to-orbit optimum (free departure and arrival
points, :func:`esail_ocp.direct.transfer.solve_transfer`) between the bodies' orbits,
turned about the ecliptic's pole so that it departs from where the origin is at the date
(:func:`phased_guess`), on the dates where that turned optimum's end meets the target
(:func:`phasing_dates`: once per synodic period). From a spiral guess whose end is not phased,
IPOPT converges to local optima far from the best (Earth to Mars at 1 mm/s^2, 20 deg: 560 to 830
days from four dates of 2030, against 427.6 days orbit to orbit; docs/method.md, section 22).

Each start is two solves, as :func:`esail_ocp.direct.transfer.solve_transfer`'s: the departure
held at the start's date (well-posed from the phased guess), then, with a window, the date
released from that solution. The fastest converged answer is kept and every start is listed
(:class:`DateStart`); a failed start is recorded and the search goes on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from esail_ocp import _validate
from esail_ocp.direct.solver import solve
from esail_ocp.direct.transfer import solve_transfer
from esail_ocp.missions.dated import BodyTransfer
from esail_ocp.missions.ephemeris import ephemeris_state, format_date
from esail_ocp.missions.guess import Guess
from esail_ocp.missions.transfer import OrbitTransfer
from esail_ocp.models.cartesian3d import CARTESIAN_3D
from esail_ocp.solution import Solution

#: IPOPT's barrier update for the release of the date from a fixed-date solution (as
#: :data:`esail_ocp.direct.transfer.RELEASE_IPOPT_OPTIONS`: the adaptive update stays next to its start).
RELEASE_IPOPT_OPTIONS = {"mu_strategy": "adaptive"}
#: The phasing is searched on a grid of this step [days].
PHASING_STEP_DAYS = 1.0


@dataclass(frozen=True)
class DateStart:
    """One start of :func:`solve_dated`.

    Attributes
    ----------
    start_date : str
        The departure date of the phased first guess (ISO, TDB).
    status, message : str
        The (released) solve's status and IPOPT's message.
    tf_days : float or None
        Its flight time where it converged.
    departure_date : str or None
        The departure date it converged to.
    fixed_tf_days : float or None
        The flight time with the departure held at the start's date (None where that solve failed).
    solution : Solution or None
        The start's answer.
    """

    start_date: str
    status: str
    message: str
    tf_days: float | None
    departure_date: str | None
    fixed_tf_days: float | None = None
    solution: Solution | None = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict:
        """JSON-ready."""
        return {
            "start_date": self.start_date,
            "status": self.status,
            "message": self.message,
            "tf_days": self.tf_days,
            "departure_date": self.departure_date,
            "fixed_tf_days": self.fixed_tf_days,
        }


def orbit_to_orbit(mission: BodyTransfer, sail, **solve_options) -> Solution:
    """The orbit-to-orbit optimum between the bodies' orbits at the window's middle (a planet's mean orbit),
    departure and arrival points free (:func:`esail_ocp.direct.transfer.solve_transfer`): the
    phasing's reference, and the lower bound the dated transfers approach (docs/method.md, section 22)."""
    middle = mission.depart_days + 0.5 * mission.window_days
    origin, target = mission.orbits_at(middle)
    return solve_transfer(OrbitTransfer(target=target, departure=origin), sail, **solve_options)


def _longitude(x_cartesian) -> np.ndarray:
    return np.arctan2(x_cartesian[1], x_cartesian[0])


def _reference_geometry(reference: Solution) -> tuple[float, float, float]:
    """(departure longitude [rad], swept angle [rad], flight time [days]) of an orbit-to-orbit solution."""
    state = reference.mission.state_model
    x = np.asarray(state.to_cartesian(reference.x), dtype=float)
    return float(_longitude(x[:, 0])), float(state.polar_angle(reference.x)[-1]), float(reference.tf_days)


def phasing_dates(mission: BodyTransfer, reference: Solution) -> list[float]:
    """The departure dates (TDB days from J2000) in the mission's window where the orbit-to-orbit
    optimum ``reference``, turned to depart from the origin, ends at the target's longitude
    (one per synodic period); for a window without one (or a fixed date), the date of the
    smallest mismatch in it."""
    _, sweep, tf_days = _reference_geometry(reference)
    days = mission.depart_days + np.arange(0.0, mission.window_days + PHASING_STEP_DAYS, PHASING_STEP_DAYS)
    days = days[days <= mission.depart_days + mission.window_days]
    lon_origin = _longitude(ephemeris_state(mission.origin.vector(), days))
    lon_target = _longitude(ephemeris_state(mission.target.vector(), days + tf_days))
    mismatch = np.angle(np.exp(1j * (lon_target - lon_origin - sweep)))
    mismatch = np.atleast_1d(mismatch)
    # a zero of the mismatch in either direction (it falls for an outer target, rises for an inner
    # one), not its jump at +-pi
    sign_change = np.sign(mismatch[:-1]) != np.sign(mismatch[1:])
    crossing = np.flatnonzero(sign_change & (np.abs(np.diff(mismatch)) < math.pi))
    if crossing.size:
        # linear interpolation between the grid's days
        k = crossing
        return [float(days[i] - mismatch[i] * (days[i + 1] - days[i]) / (mismatch[i + 1] - mismatch[i])) for i in k]
    return [float(np.atleast_1d(days)[int(np.argmin(np.abs(mismatch)))])]


def phased_guess(mission: BodyTransfer, reference: Solution, depart_days: float) -> Guess:
    """The orbit-to-orbit solution ``reference`` turned about the ecliptic's pole to depart from
    where the origin is on ``depart_days``, in the mission's state model, its first state the
    origin's (with the guess's excess velocity)."""
    lon0, _, _ = _reference_geometry(reference)
    state = reference.mission.state_model
    x = np.asarray(state.to_cartesian(reference.x), dtype=float)
    u_frame = state.to_orbital_frame(reference.x, reference.u)  # thrust in the orbital frame: turns with x
    at = mission.at_date(depart_days)
    turn = float(_longitude(ephemeris_state(mission.origin.vector(), depart_days))) - lon0
    c, s = math.cos(turn), math.sin(turn)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    x = np.vstack([rot @ x[:3], rot @ x[3:]])
    x[:, 0] = np.asarray(at.state_model.to_cartesian(at.initial_state()), dtype=float)
    model = at.state_model
    x_model = np.asarray(model.from_cartesian(x), dtype=float)
    if hasattr(model, "aligned"):
        x_model = model.aligned(x_model, at.initial_state())
    u_model = (
        model.from_orbital_frame(x_model, u_frame) if model is not CARTESIAN_3D else CARTESIAN_3D.from_orbital_frame(x, u_frame)
    )
    return Guess(tf=reference.t[-1], s=reference.t / reference.t[-1], x=x_model, u=np.asarray(u_model, dtype=float))


def _solve_start(mission: BodyTransfer, sail, depart_days: float, reference: Solution, options: dict) -> tuple:
    """(fixed-date solution, released solution or None) of the start on ``depart_days``."""
    fixed = solve(mission.at_date(depart_days), sail, guess=phased_guess(mission, reference, depart_days), **options)
    if not mission.free_date:
        return fixed, fixed
    free = replace(mission, departure_guess_days=depart_days)
    if fixed.success:
        user = dict(options.get("ipopt_options") or {})
        release = {**options, "guess": fixed, "ipopt_options": {**RELEASE_IPOPT_OPTIONS, **user}}
        free = replace(free, solved_v_inf=fixed.mission.solved_v_inf)
        return fixed, solve(free, sail, **release)
    return fixed, solve(free, sail, guess=phased_guess(mission, reference, depart_days), **options)


def solve_dated(mission: BodyTransfer, sail, *, reference: Solution | None = None, dates_days=None, **solve_options) -> Solution:
    """The fastest of the direct solves of a dated ``mission`` from phased first guesses.

    Parameters
    ----------
    mission : BodyTransfer
        The mission; its date fixed, or free in its window.
    sail : Sail
        The propulsion model.
    reference : Solution, optional
        The orbit-to-orbit optimum the guesses are made from (:func:`orbit_to_orbit`, computed
        when not given).
    dates_days : sequence of float, optional
        The start dates (TDB days from J2000, in the window); by default :func:`phasing_dates`
        (for a fixed date: that date).
    **solve_options
        Passed to :func:`esail_ocp.solve` for every solve (``nodes``, ``ipopt_options``, ...). With
        ``refine=True`` (and optionally ``tolerance``) the fastest start alone is refined
        (:func:`esail_ocp.direct.refine.refine`).

    Returns
    -------
    Solution
        The fastest converged start's solution (its mission carries its dates:
        :meth:`BodyTransfer.solved`), with ``starts`` listing every start (:class:`DateStart`);
        if none converged, the first start's failure with that list.
    """
    if not isinstance(mission, BodyTransfer):
        raise ValueError(f"mission = {mission!r} is out of range: must be a BodyTransfer")
    mission.check_sail(sail)
    solve_options = dict(solve_options)
    refined = solve_options.pop("refine", False)
    if not isinstance(refined, bool):
        raise ValueError(f"refine = {refined!r} is out of range: must be True or False")
    tolerance = solve_options.pop("tolerance", None)
    if tolerance is not None and not refined:
        raise ValueError(f"tolerance = {tolerance!r} is out of range: it applies only with refine=True")
    if refined:
        from esail_ocp.direct.refine import DEFAULT_TOLERANCE, TOLERANCE_RANGE, _require_esail

        _require_esail(sail, mission)
        tolerance = _validate.in_range("tolerance", DEFAULT_TOLERANCE if tolerance is None else tolerance, *TOLERANCE_RANGE)
    if reference is None:
        reference = orbit_to_orbit(mission, sail)
    if not reference.success:
        return replace(reference, hint=f"the orbit-to-orbit reference failed ({reference.message}): {reference.hint}")
    if dates_days is None:
        dates = [mission.depart_days] if not mission.free_date else phasing_dates(mission, reference)
    else:
        dates = [float(d) for d in np.ravel(dates_days)]
        end = mission.depart_days + mission.window_days
        outside = [d for d in dates if not mission.depart_days <= d <= end]
        if outside or not dates:
            raise ValueError(
                f"dates_days = {dates_days!r} is out of range: must be at least one date in the window "
                f"[{format_date(mission.depart_days)}, {format_date(end)}]"
            )
    starts, best, first = [], None, None
    for day in dates:
        fixed, solution = _solve_start(mission, sail, day, reference, solve_options)
        first = first or solution
        found = solution.mission.departure_date() if solution.success else None
        starts.append(
            DateStart(format_date(day), solution.status, solution.message, solution.tf_days, found, fixed.tf_days, solution)
        )
        if solution.success and (best is None or _objective(solution) < _objective(best)):
            best = solution
    if best is None:
        return replace(first, starts=tuple(starts))
    best = replace(best, starts=tuple(starts))
    if not refined:
        return best
    from esail_ocp.direct.refine import refine

    return replace(refine(best, tolerance=tolerance, ipopt_options=solve_options.get("ipopt_options")), starts=tuple(starts))


def _objective(solution: Solution) -> float:
    """What the mission minimises, in days: the flight time, or the arrival date."""
    mission = solution.mission
    if mission.objective == "arrival":
        return mission.solved_departure_days + solution.tf_days
    return solution.tf_days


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
    reference: Solution | None = None,
    a0_max_mm_s2: float = A0_SEARCH_MAX_MM_S2,
    tolerance_days: float = ARRIVAL_TOLERANCE_DAYS,
    **solve_options,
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
        replaced by the earliest arrival.
    sail : Sail
        The propulsion model; its a0 is where the search starts.
    arrive_days : float
        The arrival date, TDB days from J2000, after the window's start.
    reference : Solution, optional
        The orbit-to-orbit optimum for the sail (:func:`orbit_to_orbit`).
    a0_max_mm_s2 : float
        The largest a0 tried [mm/s^2].
    tolerance_days : float
        How close to the date the earliest arrival must come [days], in [1e-6, 1].

    Returns
    -------
    Solution
        The minimum-time (earliest-arrival) solution of the smallest a0 found (``sail.a0_mm_s2``),
        arriving on the date to ``tolerance_days`` (or, where EA(a0) jumps across the date between
        opportunities, arriving early, which ``hint`` says); ``attempts`` lists every a0 tried and its
        arrival. Where no a0 up to ``a0_max_mm_s2`` arrives by the date, status ``"failed"`` with
        message ``"No_A0_Found"``: that none was found, which is no proof that none exists (the
        direct solver finds local optima).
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
    a0_max = _validate.in_range("a0_max_mm_s2", a0_max_mm_s2, sail.a0_mm_s2, 1e3)
    goal = replace(mission, objective="arrival") if mission.free_date else mission
    log, solved = [], {}

    def arrival_of(a0: float) -> float | None:
        """EA(a0) in days, or None where the solve failed."""
        trial = replace(sail, a0_mm_s2=a0)
        if not solved:
            solution = solve_dated(goal, trial, reference=reference, **solve_options)
        else:
            near = min(solved, key=lambda k: abs(math.log(k / a0)))
            prev = solved[near]
            start = replace(goal, departure_guess_days=prev.mission.solved_departure_days) if goal.free_date else goal
            solution = solve(start, trial, guess=prev, **solve_options)
            if not solution.success:  # from the phased guess, all starts
                solution = solve_dated(goal, trial, **solve_options)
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
            from esail_ocp.direct.solver import _empty_failure

            last = _empty_failure(goal, sail, "hermite-simpson", 0, status="failed", message="No_A0_Found", hint=hint)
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
