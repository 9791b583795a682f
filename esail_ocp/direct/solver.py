"""Direct minimum-time solver: transcription on CasADi's Opti stack, solved by IPOPT."""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Mapping

import casadi as ca
import numpy as np

from esail_ocp import _validate, contracts
from esail_ocp.constants import TU_DAYS
from esail_ocp.direct import core
from esail_ocp.direct.core import IPOPT_DEFAULTS
from esail_ocp.direct.departure import (
    departure_expression,
    initial_state_parameters,
    initial_state_values,
    objective_offset,
    outside_ephemeris,
    solved_mission,
    terminal_expression,
)
from esail_ocp.direct.tuning import tuning_for
from esail_ocp.missions import Guess, Rendezvous, Unreachable
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import sail_dynamics_function
from esail_ocp.models.state_model import require_same_state, state_model_of
from esail_ocp.solution import Solution, TrajectoryResult, find_coast_arcs, throttle_of
from esail_ocp.transcriptions import get_transcription, uniform_mesh

#: Fewest mesh points chosen automatically (intervals + 1); Earth-Mars and Earth-Venus use it.
DEFAULT_NODES = 101
#: Fewest mesh points accepted.
MIN_NODES = 11
#: Mesh intervals per revolution about the Sun chosen automatically for many-revolution spirals.
AUTO_INTERVALS_PER_REV = 40
#: Below this many intervals per revolution a converged NLP is not trusted (reported as failed).
MIN_INTERVALS_PER_REV = 20
#: The objective is OBJECTIVE_SCALE * tf / t_scale (the same minimiser for any scale). Measured with
#: IPOPT's default settings at tol 1e-10 (docs/method.md, section 4), scale 1 / 10: Earth-Mars
#: 41 / 30 iterations, Earth-Venus 42 / 36, Mars at 0.2 mm/s^2 53 / 47, Venus at 0.3 mm/s^2 and
#: 30 deg 67 / 50, a solar sail to Mars 39 / 30; never more. At scale 1 the barrier term of the
#: 705 control-set inequalities outweighs the objective's pull on each control sample for longer
#: (IPOPT's mu is absolute), and the last barrier value is reached in a state where tf is off
#: the NLP's exact optimum by 3.8e-9 (relative); at scale 10 by 3.8e-10.
OBJECTIVE_SCALE = 10.0
#: Largest mesh chosen automatically; longer spirals need an explicit ``nodes``.
MAX_AUTO_NODES = 2001


def _nodes_for(revolutions: float) -> int:
    return max(DEFAULT_NODES, int(np.ceil(AUTO_INTERVALS_PER_REV * revolutions)) + 1)


def solve(
    mission: Rendezvous,
    sail: Sail,
    *,
    nodes: int | None = None,
    method: str = "hermite-simpson",
    guess: Guess | TrajectoryResult | None = None,
    ipopt_options: Mapping | None = None,
    verbose: bool = False,
    retries: bool = True,
    refine: bool = False,
    tolerance: float | None = None,
    dual_warm_start: bool = True,
) -> Solution:
    """Solve the minimum-time problem of ``mission`` for ``sail`` by direct collocation.

    Parameters
    ----------
    mission : Rendezvous
        Boundary conditions and terminal constraints.
    sail : Sail
        Thrust law and thrust-cone half-angle.
    nodes : int, optional
        Mesh points (>= 11); the mesh has ``nodes - 1`` uniform intervals. By default
        ``DEFAULT_NODES``, or 40 intervals per revolution about the Sun for long spirals (the
        guess's revolutions, then the solution's); beyond ``MAX_AUTO_NODES`` the solve is not
        attempted and the returned failure says which nodes to pass.
    method : str
        Transcription, a key of :data:`esail_ocp.transcriptions.TRANSCRIPTIONS`.
    guess : Guess, Solution or IndirectSolution, optional
        Initial guess; by default the mission's own (:meth:`Rendezvous.initial_guess`) and, for a
        solar sail on a rendezvous, the extra starts of :meth:`Rendezvous.extra_first_guesses`
        too, the fastest answer kept (its problem has local optima with feathered arcs). A solved
        neighbour makes a good guess (continuation). A neighbouring :class:`Solution` of the same
        kind of mission on the same mesh also gives its constraint multipliers: a primal-dual
        warm start (:data:`WARM_START_OPTIONS`), which typically saves a third to a half of the
        IPOPT iterations; ``Solution.dual_warm_start`` says whether it was used.
    ipopt_options : mapping, optional
        IPOPT options overriding :data:`IPOPT_DEFAULTS`, e.g. ``{"max_iter": 50}``.
    verbose : bool
        Print IPOPT's iteration log.
    retries : bool
        When IPOPT fails, try again by :data:`RETRY_POLICY` (another barrier strategy, more
        iterations from the last iterate, a stretched guess), keeping every option the caller
        set. The Solution's ``attempts`` lists what was tried; if all fail, the first failure is
        returned with that list in its hint. The policy is deterministic: identical inputs give
        identical outputs.
    refine : bool
        Refine the converged solution to its switching structure and a local-error tolerance
        (:func:`esail_ocp.direct.refine.refine`) and return the :class:`~esail_ocp.direct.refine.RefinedSolution`
        (its ``plain`` is this solve). A failed refinement is returned as such, with status
        ``"failed"``; a failed plain solve is returned unrefined.
    tolerance : float, optional
        With ``refine``: the local-error tolerance, canonical, in [1e-11, 1e-3]
        (default :data:`esail_ocp.direct.refine.DEFAULT_TOLERANCE`).
    dual_warm_start : bool
        Use a neighbouring Solution's multipliers when its NLP has the same shape (default);
        False starts the multipliers from IPOPT's own initialisation (primal warm start only).

    Returns
    -------
    Solution or RefinedSolution
        A :class:`~esail_ocp.RefinedSolution` (a Solution with the arcs, switch times and the
        refinement's history) with ``refine=True`` and a successful plain solve, else a
        :class:`Solution`: ``status == "optimal"`` with ``tf_days`` set when IPOPT converged;
        ``status == "unreachable"`` (reason in ``hint``) when the mission's first-guess flight
        never meets the target (e.g. radial thrust below beta*); otherwise ``status == "failed"``,
        ``message`` holding IPOPT's return status, ``tf_days = None``.
        A converged solution on a mesh with fewer than ``MIN_INTERVALS_PER_REV`` intervals per
        revolution is also reported as failed (message ``Mesh_Too_Coarse``).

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
    if nodes is not None:
        nodes = _validate.integer_at_least("nodes", nodes, MIN_NODES)
    if tolerance is not None and not refine:
        raise ValueError(f"tolerance = {tolerance!r} is out of range: it applies only with refine=True")
    if refine:
        from esail_ocp.direct.refine import _require_esail
        from esail_ocp.options import REFINE_TOLERANCE, RefineOptions

        _require_esail(sail, mission)
        refine_options = RefineOptions(
            tolerance=REFINE_TOLERANCE if tolerance is None else tolerance, ipopt_options=ipopt_options
        )
        plain = solve(
            mission,
            sail,
            nodes=nodes,
            method=method,
            guess=guess,
            ipopt_options=ipopt_options,
            verbose=verbose,
            retries=retries,
            dual_warm_start=dual_warm_start,
        )
        if not plain.success:
            return plain
        from esail_ocp.direct.refine import refine as refine_solution

        return refine_solution(plain, refine_options)
    get_transcription(method)
    _check_interfaces(mission, sail)
    mission.check_sail(sail)
    first = _solve_from(mission, sail, nodes, method, guess, ipopt_options, verbose, retries, dual_warm_start)
    extras = mission.extra_first_guesses(sail) if guess is None else []
    if not extras or first.status == "unreachable":
        return _verified(first)
    # Other starts, the fastest answer kept. An extra start that fails is dropped, not rescued,
    # and it fails fast: from a poor start IPOPT can spend thousands of iterations in
    # restoration before it reports infeasibility.
    extra_options = {"max_iter": EXTRA_START_MAX_ITER, **(ipopt_options or {})}
    candidates = [first] + [
        _solve_from(mission, sail, nodes, method, g, extra_options, verbose, False, dual_warm_start) for g in extras
    ]
    good = [c for c in candidates if c.success]
    best = min(good, key=lambda c: c.tf_days) if good else first
    verified = _verified(best)  # only the answer kept is flown again: the others are discarded
    # the time of every start, not only the kept one's
    spent = sum(c.timings.get("total_s", 0.0) for c in candidates if c is not best) + verified.timings.get("total_s", 0.0)
    return replace(verified, timings={**verified.timings, "starts": len(candidates), "all_starts_s": spent})


def _verified(solution: Solution) -> Solution:
    """A converged ``solution`` with its re-simulation attached (its time in ``timings``); any other as it is.

    Every answer verifies itself: the control history flown again by an independent integrator,
    so the user sees the miss, not just a number. It runs once, on the answer returned, not on the
    intermediate solves (a solar sail's relaxed problem, the starts not kept), whose flights were
    thrown away: with a kink in the thrust law (a sail turning edge-on) the compiled flight's error
    estimate is not met and DOP853 takes seconds.
    """
    if not solution.success or solution.verification is not None:
        return solution
    from esail_ocp.verification.resimulation import resimulate

    t_resim = time.perf_counter()
    verification = resimulate(solution)
    resimulation_s = time.perf_counter() - t_resim
    timings = {**solution.timings, "resimulation_s": resimulation_s}
    timings["total_s"] = timings.get("total_s", 0.0) + resimulation_s
    return replace(solution, verification=verification, timings=timings)


#: IPOPT iterations allowed to each extra start (:meth:`Rendezvous.extra_first_guesses`).
EXTRA_START_MAX_ITER = 300


def _check_interfaces(mission, sail) -> None:
    """``ValueError`` naming what a user-written model or mission lacks of its contract
    (:mod:`esail_ocp.contracts`), before anything is built."""
    contracts.require(sail, contracts.Propulsion, "sail")
    contracts.require(mission, contracts.Mission, "mission")


def _solve_from(mission, sail, nodes, method, guess, ipopt_options, verbose, retries, dual_warm_start) -> Solution:
    """:func:`solve` from one first guess (the mission's own when ``guess`` is None)."""
    if guess is None:
        try:
            guess = mission.initial_guess(sail)
        except Unreachable as exc:
            return _empty_failure(mission, sail, method, 0, status="unreachable", message="Unreachable", hint=str(exc))
    neighbour = None
    state = state_model_of(mission)
    if isinstance(guess, Solution):
        require_same_state(guess.mission, mission, "guess")
        neighbour = guess if dual_warm_start and guess.duals is not None else None
        guess = guess.as_guess()
    elif isinstance(guess, TrajectoryResult):  # an indirect solution: its trajectory, no multipliers
        require_same_state(guess.mission, mission, "guess")
        guess = guess.as_guess()
    elif not isinstance(guess, Guess):
        raise ValueError(f"guess = {type(guess).__name__}: must be a Guess, a Solution or an IndirectSolution")
    if guess.x.shape[0] != state.n_states or guess.u.shape[0] != state.n_controls:
        raise ValueError(
            f"guess shapes x {guess.x.shape}, u {guess.u.shape} are out of range: the mission's state model "
            f"({state.shape_key()}) needs ({state.n_states}, n) and ({state.n_controls}, n)"
        )
    if nodes is not None:
        return _solve_retrying(mission, sail, nodes, method, guess, ipopt_options, verbose, retries, neighbour)

    # Automatic mesh: enough intervals for the revolutions the guess predicts ...
    auto = _nodes_for(state.revolutions(guess.x))
    # ... and, where the problem's structure asks for it (direct.tuning), shorter intervals and more nodes.
    tuning = tuning_for(mission)
    if tuning.max_interval_days is not None:
        auto = max(auto, int(np.ceil(guess.tf * TU_DAYS / tuning.max_interval_days)) + 1)
    auto = max(auto, tuning.min_nodes or DEFAULT_NODES)
    if auto > MAX_AUTO_NODES:
        return _not_attempted(mission, sail, method, auto, state.revolutions(guess.x))
    solution = _solve_retrying(mission, sail, auto, method, guess, ipopt_options, verbose, retries, neighbour)
    # ... and once more if the optimum turned out to wind more than predicted.
    if solution.message == "Mesh_Too_Coarse":
        auto = _nodes_for(state.revolutions(solution.x))
        if auto > MAX_AUTO_NODES:
            return _not_attempted(mission, sail, method, auto, state.revolutions(solution.x))
        solution = _solve_retrying(mission, sail, auto, method, solution.as_guess(), ipopt_options, verbose, retries)
    return solution


#: What :func:`solve` tries, in order, after IPOPT fails: (description, IPOPT options, start).
#: Options the caller set are never overridden. Starts: the same guess, the failed attempt's
#: last iterate, or the guess with its flight time stretched by 30 %.
RETRY_POLICY = (
    ("adaptive barrier update (mu_strategy adaptive)", {"mu_strategy": "adaptive"}, "guess"),
    ("three times the iterations, from the last iterate", {"max_iter": 3 * IPOPT_DEFAULTS["max_iter"]}, "last iterate"),
    ("flight time of the guess stretched by 30 %, adaptive barrier", {"mu_strategy": "adaptive"}, "stretched guess"),
)


def _solve_retrying(mission, sail, nodes, method, guess, ipopt_options, verbose, retries, neighbour=None) -> Solution:
    """:func:`_solve_retrying_once`; for a model with ``relaxed_first`` (a solar sail), the relaxed
    problem first, then the exact one where the model says the relaxed answer is not exact.

    A solar sail's normal n must be a unit vector, a non-convex set (a circle arc): posed so,
    IPOPT stops at local optima with feathered arcs (Earth-Mars, ideal sail, 0.5 mm/s^2: 637
    days instead of 560). Relaxed to |n| <= 1 the attainable accelerations fill the sail's
    convex "bubble" {cos^2(alpha) n} and its throttled copies, and the optimum of a
    minimum-time problem lies on the bubble (maximising lambda_v . g over s n, g cubic in s,
    takes s = 1 wherever some admissible n gives lambda_v . g > 0, which feathering guarantees
    at alpha_max = 90 deg). Where the relaxed optimum still has |n| < 1 somewhere (a cone
    bound, or a degenerate primer), it is polished with |n| = 1 from there.
    """
    if not sail.relaxed_first:
        return _solve_retrying_once(mission, sail, nodes, method, guess, ipopt_options, verbose, retries, neighbour)
    relaxed = _solve_retrying_once(mission, sail, nodes, method, guess, ipopt_options, verbose, retries, neighbour, relaxed=True)
    if not relaxed.success or sail.relaxation_is_exact(relaxed.u):
        return relaxed
    return _solve_retrying_once(mission, sail, nodes, method, relaxed.as_guess(), ipopt_options, verbose, retries, relaxed=False)


def _solve_retrying_once(
    mission, sail, nodes, method, guess, ipopt_options, verbose, retries, neighbour=None, relaxed: bool = False
) -> Solution:
    """:func:`_solve_once`, then the retry policy while IPOPT keeps failing.

    Only the first attempt is warm-started from ``neighbour``'s multipliers: the retries are
    meant to start differently.
    """
    first = _solve_once(mission, sail, nodes, method, guess, ipopt_options, verbose, neighbour, relaxed)
    if first.success or not retries or first.message in ("Mesh_Too_Coarse", "Not_Attempted", "Outside_Ephemeris"):
        return first
    user = dict(ipopt_options or {})
    asked = "the caller's options" if user else "the default options"
    attempts = [f"IPOPT with {asked}: {first.message}"]
    last = first
    tuned = tuning_for(mission).ipopt_options.get("mu_strategy", "monotone")
    for description, options, start in RETRY_POLICY:
        if options.get("mu_strategy") == "adaptive" and tuned == "adaptive":
            # The problem's own setting was the adaptive update already: the other one is the retry.
            description = description.replace("adaptive barrier", "monotone barrier").replace("adaptive", "monotone")
            options = {**options, "mu_strategy": "monotone"}
        merged = {**options, **user}  # the caller's settings win
        kept = sorted(k for k in options if k in user)
        if start == "last iterate":
            # a failed iterate can end with a flight time that is no guess (IPOPT leaves the
            # bounds' interior only for a last infeasible point, e.g. tf < 0): that retry is skipped
            if last.t.size < 2 or not (math.isfinite(last.t[-1]) and last.t[-1] > 0.0) or not np.all(np.isfinite(last.x)):
                continue
            start_guess = last.as_guess()
        elif start == "stretched guess":
            start_guess = Guess(tf=1.3 * guess.tf, s=guess.s, x=guess.x, u=guess.u)
        else:
            start_guess = guess
        if all(merged.get(k) == (ipopt_options or {}).get(k, IPOPT_DEFAULTS.get(k)) for k in merged) and start == "guess":
            continue  # nothing would change
        attempt = _solve_once(mission, sail, nodes, method, start_guess, merged, verbose, relaxed=relaxed)
        note = f" (kept the caller's {', '.join(kept)})" if kept else ""
        attempts.append(f"{description}{note}: {attempt.message}")
        if attempt.success:
            return replace(attempt, attempts=tuple(attempts))
        if attempt.t.size >= 2:
            last = attempt
    tried = "; ".join(attempts)
    return replace(first, attempts=tuple(attempts), hint=f"{first.hint}. Tried: {tried}")


def _not_attempted(mission, sail, method, needed_nodes: int, revolutions: float) -> Solution:
    """A failed Solution for a spiral too long for the automatic mesh."""
    hint = (
        f"the transfer spirals about {revolutions:.0f} times around the Sun and needs about "
        f"{needed_nodes} nodes, more than the automatic limit of {MAX_AUTO_NODES}; pass "
        f"nodes={needed_nodes} explicitly (slow), or raise a0_mm_s2 or alpha_max_deg"
    )
    return _empty_failure(mission, sail, method, needed_nodes, status="failed", message="Not_Attempted", hint=hint)


def _empty_failure(mission, sail, method, nodes: int, *, status: str, message: str, hint: str) -> Solution:
    """A Solution without a trajectory: not attempted, or the target is unreachable."""
    empty = np.zeros((0,))
    state = state_model_of(mission)
    return Solution(
        status=status,
        message=message,
        hint=hint,
        mission=mission,
        sail=sail,
        method=method,
        nodes=nodes,
        tf_days=None,
        iterations=0,
        build_time_s=0.0,
        solve_time_s=0.0,
        t=empty,
        x=np.zeros((state.n_states, 0)),
        u=np.zeros((state.n_controls, 0)),
        is_node=np.zeros((0,), dtype=bool),
        defect_multipliers=np.zeros((state.n_states, 0)),
    )


#: IPOPT options of a primal-dual warm start (the caller's options win). The pushes keep the
#: neighbour's point and multipliers almost where they are, and a small initial barrier
#: parameter (small against the objective's scale, OBJECTIVE_SCALE) does not throw them back to
#: the centre of the feasible region. Measured on
#: Earth-Mars, a0 0.5 -> 0.51 / 0.55 / 0.7 mm/s^2: 19 / 19 / 30 iterations, against 32 / 25 / 31
#: from the neighbour's trajectory alone (benchmarks/bench_refine.py prints the comparison).
#: mu_init 3e-4: 1e-4 gives 19 / 25 / 32, 1e-5 15 / 23 / 43; 1e-3 ends on a larger last
#: barrier value, 3e-9 from the cold answer in tf.
WARM_START_OPTIONS = {
    "warm_start_init_point": "yes",
    "warm_start_bound_push": 1e-6,
    "warm_start_mult_bound_push": 1e-6,
    "mu_init": 3e-4,
}


def _compatible_duals(neighbour, problem_key: str):
    """The neighbour's multipliers if it was solved as a problem of exactly this shape, else None."""
    if neighbour is None or neighbour.duals is None:
        return None
    return neighbour.duals if neighbour.problem_key == problem_key else None


def _shape_key(mission, sail, nodes: int, method: str, relaxed: bool) -> str:
    """Everything a plain problem bakes in; the numbers are parameters (:func:`_define_plain`)."""
    state_key = state_model_of(mission).shape_key()
    mission_key = mission.shape_key()
    return (
        f"plain | mission={type(mission).__module__}.{type(mission).__qualname__} {mission_key} | state={state_key} "
        f"| {sail.direct_shape()} | method={method} | nodes={nodes} | relaxed={relaxed}"
    )


def _control_set(b, sail, state, u, model, relaxed: bool) -> list:
    """The propulsion model's direct control set on the controls ``u`` (n_controls, m) of ``state``
    (the model may add variables of its own through ``b.variable``: the attitude model does)."""
    if state.n_controls == 3:
        return sail.direct_control_set_3d(u, model, relaxed=relaxed, variable=b.variable)
    return sail.direct_control_set(u[0, :], u[1, :], model, relaxed=relaxed, variable=b.variable)


def _define_plain(builder: core.Builder, mission, sail, nodes: int, method: str, relaxed: bool) -> None:
    """The minimum-time problem on one phase, every number a parameter."""
    b = builder
    state = state_model_of(mission)
    t_scale = b.parameter("t_scale")
    departure = departure_expression(b, mission, state)
    target = b.parameter("target", mission.target_vector().size)
    floor = b.parameter("radius_floor")
    model = b.parameter("model", sail.direct_parameters().size)
    # Canonical scaling: the flight time is tf = t_scale * tf_ratio with tf_ratio ~ 1.
    tf_ratio = b.variable("tf_ratio")
    tf = t_scale * tf_ratio
    flight = b.phase("flight", sail_dynamics_function(sail, state), nodes - 1, tf, method=method, parameters=model)
    x, u = flight.x_nodes, flight.u_all
    b.subject_to("initial", x[:, 0] == departure.x0)
    b.subject_to("terminal", ca.vertcat(*terminal_expression(mission, x[:, -1], target, departure, tf)) == 0)
    for k, constraint in enumerate(_control_set(b, sail, state, u, model, relaxed)):
        b.subject_to(f"control.{k}", constraint)
    # Safeguard against the r = 0 singularity only; never active on a sensible transfer.
    b.subject_to("radius_floor", state.radius(x) >= floor)
    b.subject_to("tf_ratio_floor", tf_ratio >= 1e-3)
    offset = objective_offset(mission, departure)  # the departure offset, for the earliest arrival
    b.minimize(OBJECTIVE_SCALE * (tf_ratio if offset is None else tf_ratio + offset / t_scale))
    b.output("tf", tf)


def plain_problem(mission, sail, nodes: int, method: str = "hermite-simpson", relaxed: bool = False) -> core.Problem:
    """The built plain minimum-time problem of this shape (built once per process, cached on disk)."""
    name = get_transcription(method).name
    return core.problem(
        _shape_key(mission, sail, nodes, name, relaxed), lambda b: _define_plain(b, mission, sail, nodes, name, relaxed)
    )


def _solve_once(mission, sail, nodes, method, guess, ipopt_options, verbose, neighbour=None, relaxed: bool = False) -> Solution:
    """One IPOPT solve on a mesh of ``nodes`` points (the problem built once per shape)."""
    options = dict(IPOPT_DEFAULTS)
    options.update(tuning_for(mission).ipopt_options)  # the problem's own settings, below the user's
    if verbose:
        options["print_level"] = 5
    options.update(ipopt_options or {})

    t_start = time.perf_counter()
    method = get_transcription(method).name
    problem = plain_problem(mission, sail, nodes, method, relaxed)
    # an angle state: the guess on the branch of this mission's x(0) (other states: unchanged)
    guess = Guess(tf=guess.tf, s=guess.s, x=mission.state_model.aligned(guess.x, mission.initial_state()), u=guess.u)
    mesh = uniform_mesh(nodes - 1)
    t_scale = float(guess.tf)
    parameters = {
        "t_scale": t_scale,
        "target": mission.target_vector(),
        "radius_floor": mission.radius_floor_au,
        "model": sail.direct_parameters(),
        "flight.mesh": mesh,
        **initial_state_parameters(mission),
    }
    state = state_model_of(mission)
    duals = _compatible_duals(neighbour, problem.key)
    if duals is not None:
        options = {**options, **{k: v for k, v in WARM_START_OPTIONS.items() if k not in (ipopt_options or {})}}

    def initial(problem):
        values = {**problem.phase_initial("flight", mesh, lambda s: guess.at(s)[0], lambda s: guess.at(s)[1]), "tf_ratio": 1.0}
        values.update(initial_state_values(mission, guess.x[:, 0]))
        controls = problem.phase_control_values("flight", values)
        values.update(
            sail.direct_control_initial_3d(controls) if state.n_controls == 3 else sail.direct_control_initial(controls)
        )
        return values

    run = problem.solve(parameters, initial, options, lam_g0=duals)
    solver_s = run.solver_time_s
    t_pack = time.perf_counter()
    message, converged = run.message, run.converged
    samples = run.phase_samples("flight", mesh)
    tf_value = run.output("tf")
    t = samples.s * tf_value
    throttle = throttle_of(sail, samples.u)
    hint = ""
    revolutions = state_model_of(mission).revolutions(samples.x)
    intervals_per_rev = (nodes - 1) / max(revolutions, 1e-12)
    if converged and intervals_per_rev < MIN_INTERVALS_PER_REV:
        converged = False
        message = "Mesh_Too_Coarse"
        hint = (
            f"IPOPT converged, but the trajectory winds {revolutions:.1f} times "
            f"around the Sun on {nodes - 1} intervals ({intervals_per_rev:.1f} per revolution, "
            f"fewer than {MIN_INTERVALS_PER_REV}); pass nodes >= "
            f"{_nodes_for(revolutions)}"
        )
    elif converged and outside_ephemeris(solved_mission(mission, run)):
        converged, message = False, "Outside_Ephemeris"
        hint = outside_ephemeris(solved_mission(mission, run))
    elif not converged:
        hint = (
            f"IPOPT stopped with {message} after {run.iterations} iterations; "
            f"try more nodes (nodes={nodes} now), a larger ipopt max_iter, or a guess from a solved "
            "neighbouring problem (guess=solution)"
        )
    timings = {
        "solver_s": solver_s,
        "solver_origin": run.solver_origin,
        "ipopt_s": run.ipopt_time_s,
        "solve_call_s": run.solve_time_s,
    }
    solution = Solution(
        status="optimal" if converged else "failed",
        message=message,
        hint=hint,
        mission=solved_mission(mission, run) if converged else mission,
        sail=sail,
        method=method,
        nodes=nodes,
        tf_days=tf_value * TU_DAYS if converged else None,
        iterations=run.iterations,
        build_time_s=solver_s,
        solve_time_s=run.solve_time_s,
        t=t,
        x=samples.x,
        u=samples.u,
        is_node=samples.is_node,
        defect_multipliers=run.phase_defect_multipliers("flight"),
        coast_arcs_days=find_coast_arcs(t * TU_DAYS, throttle) if converged else (),
        duals=run.lam_g.copy() if converged else None,
        dual_warm_start=duals is not None,
        problem_key=problem.key,
    )
    timings["pack_s"] = time.perf_counter() - t_pack
    timings["total_s"] = time.perf_counter() - t_start
    return replace(solution, timings=timings)  # re-simulated by solve (_verified) if it is the answer
