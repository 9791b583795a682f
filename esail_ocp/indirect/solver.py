"""The indirect solution of a minimum-time mission: :func:`solve_indirect`.

Shooting on Pontryagin's necessary conditions (Mengali, Quarta & Janhunen 2008, Eqs. (20)-(28);
:mod:`esail_ocp.indirect.shooting`), seeded by a direct solution's costate estimates
(:mod:`esail_ocp.indirect.costates`). The single shot comes first; when it fails the solve falls
back on multiple shooting from the direct solution and on continuation from a solved neighbour
(:mod:`esail_ocp.indirect.strategies`). An answer is accepted only when the control law holds on
every arc of its re-integration (:mod:`esail_ocp.indirect.result`).
"""

from __future__ import annotations

import time

from esail_ocp.indirect.result import IndirectSolution, _extremal_check, _hint, _law_violation, _Outcome, _package
from esail_ocp.indirect.shooting import Shooting
from esail_ocp.indirect.strategies import _as_guess, _continuation, _multiple_then_single
from esail_ocp.models.esail import Sail
from esail_ocp.options import IndirectOptions
from esail_ocp.solution import Solution, TrajectoryResult


def solve_indirect(
    mission,
    sail: Sail | None = None,
    guess=None,
    *,
    neighbour: IndirectSolution | None = None,
    options: IndirectOptions | None = None,
) -> IndirectSolution:
    """Solve the minimum-time problem by shooting on the necessary conditions.

    ``solve_indirect(solution)`` takes the mission and the sail from a guess that carries them
    (a direct :class:`Solution` or an :class:`IndirectSolution`); ``solve_indirect(mission, sail,
    guess)`` names them.

    Parameters
    ----------
    mission
        The mission (e.g. :class:`esail_ocp.Rendezvous`), or the guess when it is the only
        argument.
    sail : Sail, optional
        Thrust law and cone half-angle; by default the guess's.
    guess : Solution, IndirectSolution or ShootingGuess
        Initial guess; a direct :class:`Solution` is turned into costates through its defect
        multipliers (:func:`costates_from_direct`).
    neighbour : IndirectSolution, optional
        A solved neighbouring problem (same mission and kappa, another a0 or alpha_max). If the
        single shot from ``guess`` fails, the solve continues from the neighbour's sail to
        ``sail`` in steps, halving the step on failure.
    options : IndirectOptions, optional
        The convergence threshold, the Newton iterations per attempt and the density of the
        returned histories (:class:`esail_ocp.options.IndirectOptions`; its defaults when None).

    Returns
    -------
    IndirectSolution
        ``status == "failed"`` with ``tf_days = None`` and the final residual when no attempt
        converged; ``attempts`` lists what was tried.

    Examples
    --------
    Earth to Venus (Mengali et al. 2008: 327 days), shot from the direct solution's costate estimates:

    >>> from esail_ocp import Rendezvous, Sail, solve, solve_indirect
    >>> direct = solve(Rendezvous.to_target("venus"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> indirect = solve_indirect(direct)
    >>> indirect.status, round(indirect.tf_days)
    ('optimal', 327)
    >>> indirect.residual < 1e-10
    True

    A looser threshold and denser histories:

    >>> from esail_ocp.options import IndirectOptions
    >>> solve_indirect(direct, options=IndirectOptions(tolerance=1e-9, samples_per_day=4.0)).status
    'optimal'
    """
    if guess is None and sail is None:  # solve_indirect(solution)
        guess = mission
        if not isinstance(guess, TrajectoryResult):  # a direct or an indirect solution carries both
            raise ValueError(
                f"guess = {type(guess).__name__} carries no mission and sail: call solve_indirect(mission, sail, guess)"
            )
        mission, sail = guess.mission, guess.sail
    elif guess is None or sail is None:
        raise ValueError("solve_indirect takes (guess) or (mission, sail, guess): got a mission without both sail and guess")
    mission.check_sail(sail)
    if options is None:
        options = IndirectOptions()
    elif not isinstance(options, IndirectOptions):
        raise ValueError(f"options = {options!r} is out of range: must be an IndirectOptions or None")
    tol = options.tolerance
    if neighbour is not None:
        _check_neighbour(mission, sail, neighbour)
    t_start = time.perf_counter()
    shooting = Shooting(mission, sail)
    start = _as_guess(guess)
    if start.nu.size != shooting.q:
        raise ValueError(f"guess.nu has {start.nu.size} entries: must have {shooting.q} (one per terminal constraint)")
    if start.lam0.size != shooting.n:
        raise ValueError(f"guess.lam0 has {start.lam0.size} entries: must have {shooting.n} (one per state component)")
    if (start.departure_anomaly is not None) != shooting.free_departure:
        need = "a departure_anomaly (the mission's departure anomaly is free)" if shooting.free_departure else "none"
        raise ValueError(f"guess.departure_anomaly = {start.departure_anomaly!r} is out of range: must be {need}")
    if start.departure().size != shooting.n_free:
        raise ValueError(
            f"guess.departure_unknowns = {start.departure_unknowns!r} is out of range: the mission's departure has "
            f"{shooting.n_free} unknowns ({', '.join(shooting.ends.names) or 'none'})"
        )
    attempts = []
    p, norm, iterations, message = shooting.newton(start.unknowns(), options=options)
    ok, message, prop = _extremal_check(shooting, p, norm, message, tol)
    attempts.append(f"single shot from the {start.source}: {message}")

    if not ok and isinstance(guess, Solution):
        p_m, norm_m, iterations_m, message_m, steps, multiple = _multiple_then_single(shooting, guess, options)
        ok_m, message_m, prop_m = _extremal_check(shooting, p_m, norm_m, message_m, tol)
        attempts.extend(steps if ok_m or norm_m >= tol else [*steps, f"check of that extremal: {message_m}"])
        if ok_m:
            p, norm, iterations, message, ok, prop = p_m, norm_m, iterations_m, message_m, True, prop_m
        elif multiple is not None:
            # The single shot from the multiple-shooting extremal failed: over many revolutions
            # lambda(0) alone is too sensitive. The multiple-shooting extremal itself satisfies
            # the same necessary conditions (continuity at the cuts to tol) and is adopted,
            # after the same check of the control law on every arc.
            P, fractions, norm_ms, iterations_ms = multiple
            prop_ms = shooting.multiple_propagation(P, fractions)
            violation = _law_violation(prop_ms, shooting.system) if prop_ms.ok else prop_ms.message
            if violation:
                attempts.append(f"the multiple-shooting extremal itself: {violation}")
            else:
                p = shooting.single_unknowns(P, fractions)
                norm, iterations, ok, prop = norm_ms, iterations_ms, True, prop_ms
                message = f"converged (multiple shooting on {len(fractions) - 1} arcs)"
                attempts.append(f"adopted the multiple-shooting extremal ({len(fractions) - 1} arcs, residual {norm_ms:.1e})")

    if not ok and neighbour is not None:
        p_c, norm_c, iterations_c, message_c, steps = _continuation(mission, sail, neighbour, options)
        ok_c, message_c, prop_c = _extremal_check(shooting, p_c, norm_c, message_c, tol)
        attempts.extend(steps if norm_c >= tol or ok_c else [*steps, f"check of that extremal: {message_c}"])
        if norm_c >= tol:
            attempts.append(message_c)
        # Adopt only a converged continuation: a stalled one ends at another sail's problem.
        if ok_c:
            p, norm, iterations, message, ok, prop = p_c, norm_c, iterations_c, message_c, True, prop_c
    elapsed = time.perf_counter() - t_start
    outcome = _Outcome(p, norm, iterations, message, ok, prop, tuple(attempts), elapsed)
    return _package(shooting, outcome, options, _hint(guess))


def _check_neighbour(mission, sail: Sail, neighbour) -> None:
    """``ValueError`` unless ``neighbour`` is a converged solution continuation can start from."""
    if not isinstance(neighbour, IndirectSolution) or not neighbour.success:
        raise ValueError(f"neighbour = {type(neighbour).__name__}: must be a converged IndirectSolution")
    if (
        neighbour.sail.kappa != sail.kappa
        or neighbour.sail.law != sail.law
        or type(neighbour.sail) is not type(sail)
        or neighbour.sail.pitch_max_deg != sail.pitch_max_deg
    ):
        raise ValueError(
            f"neighbour.sail = {neighbour.sail!r} is out of range: must have the thrust law of sail = {sail!r} "
            "(continuation moves a0 and alpha_max only, in one propulsion model)"
        )
    if neighbour.mission != mission:
        raise ValueError(f"neighbour.mission = {neighbour.mission!r} must be the mission being solved, {mission!r}")
