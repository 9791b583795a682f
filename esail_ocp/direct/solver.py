"""Direct minimum-time solver: transcription on CasADi's Opti stack, solved by IPOPT."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from esail_ocp import contracts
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
from esail_ocp.missions import Guess, Unreachable
from esail_ocp.models.polar import sail_dynamics_function
from esail_ocp.models.state_model import require_same_state, state_model_of
from esail_ocp.options import MAX_NODES, SolveOptions
from esail_ocp.solution import Solution, TrajectoryResult, find_coast_arcs, throttle_of
from esail_ocp.transcriptions import get_transcription, uniform_mesh
from esail_ocp.verification.resimulation import resimulate  # SciPy loads with the solver, not in a first solve

#: Fewest mesh points chosen automatically (intervals + 1); Earth-Mars and Earth-Venus use it.
DEFAULT_NODES = 101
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


def solve_one(mission, sail, options: SolveOptions, guess: Guess | TrajectoryResult | None = None) -> Solution:
    """One direct solve of ``mission`` for ``sail`` from one first guess, not yet re-simulated.

    :func:`esail_ocp.solve` is the verb: it checks the input, solves every start the mission
    supplies through this function (:mod:`esail_ocp.direct.multistart`), keeps the best,
    re-simulates it (:func:`verified`) and refines it when asked.

    Parameters
    ----------
    mission, sail
        The mission and its propulsion model (checked by :func:`esail_ocp.solve`).
    options : SolveOptions
        Mesh, transcription, IPOPT options, retries, warm start.
    guess : Guess, Solution or IndirectSolution, optional
        The first guess; by default the mission's own (``mission.initial_guess(sail)``). A
        neighbouring :class:`Solution` of the same problem shape also gives its constraint
        multipliers: a primal-dual warm start (:data:`WARM_START_OPTIONS`).

    Returns
    -------
    Solution
        ``status == "optimal"`` with ``tf_days`` set when IPOPT converged; ``"unreachable"``
        (reason in ``hint``) when the mission's first-guess flight never meets the target;
        otherwise ``"failed"`` with IPOPT's return status in ``message``. A converged solution on a
        mesh with fewer than :data:`MIN_INTERVALS_PER_REV` intervals per revolution is reported as
        failed (``Mesh_Too_Coarse``), and one beyond :data:`MAX_AUTO_NODES` is not attempted.

    Examples
    --------
    >>> from esail_ocp import Rendezvous, Sail
    >>> from esail_ocp.options import SolveOptions
    >>> one = solve_one(Rendezvous.to_target("mars"), Sail(0.5, 20.0), SolveOptions())
    >>> one.status, round(one.tf_days), one.verification is None
    ('optimal', 587, True)
    """
    get_transcription(options.method)
    return _solve_from(mission, sail, options, guess)


def verified(solution: Solution) -> Solution:
    """A converged ``solution`` with its re-simulation attached (its time in ``timings``); any other as it is.

    Every answer verifies itself: the control history flown again by an independent integrator,
    so the user sees the miss, not just a number. It runs once, on the answer returned, not on the
    intermediate solves (a solar sail's relaxed problem, the starts not kept), whose flights were
    thrown away: with a kink in the thrust law (a sail turning edge-on) the compiled flight's error
    estimate is not met and DOP853 takes seconds.

    Parameters
    ----------
    solution : Solution
        A direct solution.

    Returns
    -------
    Solution
        With ``verification`` set where it converged.
    """
    if not solution.success or solution.verification is not None:
        return solution
    t_resim = time.perf_counter()
    verification = resimulate(solution)
    resimulation_s = time.perf_counter() - t_resim
    timings = {**solution.timings, "resimulation_s": resimulation_s}
    timings["total_s"] = timings.get("total_s", 0.0) + resimulation_s
    return replace(solution, verification=verification, timings=timings)


def check_interfaces(mission, sail) -> None:
    """``ValueError`` naming what a user-written model or mission lacks of its contract
    (:mod:`esail_ocp.contracts`), before anything is built.

    Parameters
    ----------
    mission, sail
        The mission and the propulsion model given to :func:`esail_ocp.solve`.
    """
    contracts.require(sail, contracts.Propulsion, "sail")
    contracts.require(mission, contracts.Mission, "mission")


@dataclass(frozen=True)
class _Posed:
    """A problem posed on a mesh: what every solve of the retry policy shares."""

    mission: object
    sail: object
    nodes: int


def _solve_from(mission, sail, options: SolveOptions, guess) -> Solution:
    """:func:`solve_one` (the mission's own first guess when ``guess`` is None)."""
    method = options.method
    if guess is None:
        try:
            guess = mission.initial_guess(sail)
        except Unreachable as exc:
            return _empty_failure(_Posed(mission, sail, 0), method, status="unreachable", message="Unreachable", hint=str(exc))
    neighbour = None
    state = state_model_of(mission)
    if isinstance(guess, Solution):
        require_same_state(guess.mission, mission, "guess")
        neighbour = guess if options.dual_warm_start and guess.duals is not None else None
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
    if options.nodes is not None:
        return _solve_retrying(_Posed(mission, sail, options.nodes), options, guess, neighbour)

    # Automatic mesh: enough intervals for the revolutions the guess predicts ...
    auto = _nodes_for(state.revolutions(guess.x))
    # ... and, where the problem's structure asks for it (direct.tuning), shorter intervals and more nodes.
    tuning = tuning_for(mission)
    if tuning.max_interval_days is not None:
        auto = max(auto, int(np.ceil(guess.tf * TU_DAYS / tuning.max_interval_days)) + 1)
    auto = max(auto, tuning.min_nodes or DEFAULT_NODES)
    if auto > MAX_AUTO_NODES:
        return _not_attempted(_Posed(mission, sail, auto), method, state.revolutions(guess.x))
    solution = _solve_retrying(_Posed(mission, sail, auto), options, guess, neighbour)
    # ... and once more if the optimum turned out to wind more than predicted.
    if solution.message == "Mesh_Too_Coarse":
        auto = _nodes_for(state.revolutions(solution.x))
        if auto > MAX_AUTO_NODES:
            return _not_attempted(_Posed(mission, sail, auto), method, state.revolutions(solution.x))
        solution = _solve_retrying(_Posed(mission, sail, auto), options, solution.as_guess())
    return solution


#: What :func:`solve_one` tries, in order, after IPOPT fails: (description, IPOPT options, start).
#: Options the caller set are never overridden. Starts: the same guess, the failed attempt's
#: last iterate, or the guess with its flight time stretched by 30 %.
RETRY_POLICY = (
    ("adaptive barrier update (mu_strategy adaptive)", {"mu_strategy": "adaptive"}, "guess"),
    ("three times the iterations, from the last iterate", {"max_iter": 3 * IPOPT_DEFAULTS["max_iter"]}, "last iterate"),
    ("flight time of the guess stretched by 30 %, adaptive barrier", {"mu_strategy": "adaptive"}, "stretched guess"),
)


def _solve_retrying(posed: _Posed, options: SolveOptions, guess, neighbour=None) -> Solution:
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
    sail = posed.sail
    if not sail.relaxed_first:
        return _solve_retrying_once(posed, options, guess, neighbour)
    relaxed = _solve_retrying_once(posed, options, guess, neighbour, relaxed=True)
    if not relaxed.success or sail.relaxation_is_exact(relaxed.u):
        return relaxed
    return _solve_retrying_once(posed, options, relaxed.as_guess())


def _solve_retrying_once(posed: _Posed, options: SolveOptions, guess, neighbour=None, relaxed: bool = False) -> Solution:
    """:func:`_solve_once`, then the retry policy while IPOPT keeps failing.

    Only the first attempt is warm-started from ``neighbour``'s multipliers: the retries are
    meant to start differently.
    """
    first = _solve_once(posed, options, guess, neighbour, relaxed)
    if first.success or not options.retries or first.message in ("Mesh_Too_Coarse", "Not_Attempted", "Outside_Ephemeris"):
        return first
    user = dict(options.ipopt_options or {})
    asked = "the caller's options" if user else "the default options"
    attempts = [f"IPOPT with {asked}: {first.message}"]
    last = first
    tuned = tuning_for(posed.mission).ipopt_options.get("mu_strategy", "monotone")
    for description, retry, start in RETRY_POLICY:
        if retry.get("mu_strategy") == "adaptive" and tuned == "adaptive":
            # The problem's own setting was the adaptive update already: the other one is the retry.
            description = description.replace("adaptive barrier", "monotone barrier").replace("adaptive", "monotone")
            retry = {**retry, "mu_strategy": "monotone"}
        merged = {**retry, **user}  # the caller's settings win
        kept = sorted(k for k in retry if k in user)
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
        if all(merged.get(k) == user.get(k, IPOPT_DEFAULTS.get(k)) for k in merged) and start == "guess":
            continue  # nothing would change
        attempt = _solve_once(posed, replace(options, ipopt_options=merged), start_guess, relaxed=relaxed)
        note = f" (kept the caller's {', '.join(kept)})" if kept else ""
        attempts.append(f"{description}{note}: {attempt.message}")
        if attempt.success:
            return replace(attempt, attempts=tuple(attempts))
        if attempt.t.size >= 2:
            last = attempt
    tried = "; ".join(attempts)
    return replace(first, attempts=tuple(attempts), hint=f"{first.hint}. Tried: {tried}")


def _not_attempted(posed: _Posed, method: str, revolutions: float) -> Solution:
    """A failed Solution for a spiral too long for the automatic mesh (``posed.nodes`` the mesh it needs)."""
    needed_nodes = posed.nodes
    # nodes=N is advice only where N is a mesh the solver accepts (MAX_NODES)
    explicit = f"pass nodes={needed_nodes} explicitly (slow), or " if needed_nodes <= MAX_NODES else ""
    hint = (
        f"the transfer spirals about {revolutions:.0f} times around the Sun and needs about "
        f"{needed_nodes} nodes, more than the automatic limit of {MAX_AUTO_NODES}"
        + ("" if explicit else f" and than any mesh accepted (MAX_NODES = {MAX_NODES})")
        + f"; {explicit}raise a0_mm_s2 or alpha_max_deg"
    )
    return _empty_failure(posed, method, status="failed", message="Not_Attempted", hint=hint)


def _empty_failure(posed: _Posed, method: str, *, status: str, message: str, hint: str) -> Solution:
    """A Solution without a trajectory: not attempted, or the target is unreachable."""
    empty = np.zeros((0,))
    mission, sail, nodes = posed.mission, posed.sail, posed.nodes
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


def _solve_once(posed: _Posed, solve_options: SolveOptions, guess, neighbour=None, relaxed: bool = False) -> Solution:
    """One IPOPT solve on a mesh of ``posed.nodes`` points (the problem built once per shape)."""
    mission, sail, nodes = posed.mission, posed.sail, posed.nodes
    ipopt_options = solve_options.ipopt_options
    options = dict(IPOPT_DEFAULTS)
    options.update(tuning_for(mission).ipopt_options)  # the problem's own settings, below the user's
    if solve_options.verbose:
        options["print_level"] = 5
    options.update(ipopt_options or {})

    t_start = time.perf_counter()
    method = get_transcription(solve_options.method).name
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
