"""What the indirect solve tries: where a shot starts, and what it tries when the single shot fails.

The single shot from the guess (a direct solution's costate estimates, an indirect solution or
unknowns given) comes first (:func:`esail_ocp.indirect.solver.solve_indirect`). When it fails,
multiple shooting from the direct solution (a long coast makes the trajectory too sensitive to
lambda(0) alone), and continuation from a solved neighbouring sail along a straight line in
(a0, alpha_max), each step from a tangent predictor (Mengali, Quarta & Janhunen 2008,
Eqs. (20)-(28) on every problem of the path).
"""

from __future__ import annotations

import math
from dataclasses import fields, replace

import numpy as np

from esail_ocp.constants import TU_DAYS
from esail_ocp.indirect.costates import ShootingGuess, costates_from_direct
from esail_ocp.indirect.result import IndirectSolution
from esail_ocp.indirect.shooting import Shooting
from esail_ocp.models.esail import Sail
from esail_ocp.options import IndirectOptions
from esail_ocp.solution import Solution

#: Multiple shooting cuts the flight into arcs of about this length [canonical, ~ 58 days] ...
MULTIPLE_SHOOTING_ARC = 1.0
#: ... and into this many arcs at least / at most.
MULTIPLE_SHOOTING_ARCS = (4, 40)


def _as_guess(guess) -> ShootingGuess:
    """The shooting's unknowns from ``guess``: given, an indirect solution's, or a direct solution's
    costate estimates (:func:`esail_ocp.indirect.costates.costates_from_direct`)."""
    if isinstance(guess, ShootingGuess):
        return guess
    if isinstance(guess, IndirectSolution):
        if not guess.success:
            raise ValueError(f"guess = IndirectSolution with status {guess.status!r}: must be optimal")
        return ShootingGuess(
            guess.lam0,
            guess.tf_days / TU_DAYS,
            guess.nu,
            source="indirect solution",
            departure_anomaly=guess.departure_anomaly,
            departure_unknowns=guess.departure_unknowns,
        )
    if isinstance(guess, Solution):
        return costates_from_direct(guess).guess
    raise ValueError(f"guess = {type(guess).__name__} is not supported: must be a Solution, IndirectSolution or ShootingGuess")


def _multiple_then_single(shooting: Shooting, direct: Solution, options: IndirectOptions):
    """Multiple shooting from the direct solution, then a single shot from its lambda(0).

    The fallback when the single shot diverges because the trajectory is too sensitive to
    lambda(0) (typically a long coast arc ended by a slowly rising switching function). The
    direct solution supplies the state and the costate estimate at every cut. The answer is
    kept only if the single shot from the multiple-shooting lambda(0), tf and nu converges too,
    so what is returned is always one integrated extremal.
    """
    estimate = costates_from_direct(direct)
    tf = estimate.guess.tf
    lo, hi = MULTIPLE_SHOOTING_ARCS
    arcs = int(min(hi, max(lo, math.ceil(tf / MULTIPLE_SHOOTING_ARC))))
    fractions = np.linspace(0.0, 1.0, arcs + 1)
    t_cuts = fractions[1:-1] * tf
    x_cuts = np.vstack([np.interp(t_cuts, direct.t, row) for row in direct.x])
    lam_cuts = np.vstack([np.interp(t_cuts, estimate.t, row) for row in estimate.lam])
    P0 = np.concatenate(
        [estimate.guess.lam0, np.vstack([x_cuts, lam_cuts]).T.ravel(), [tf], estimate.guess.nu, estimate.guess.departure()]
    )
    P, norm, iterations, message = shooting.multiple_newton(P0, fractions, options=options)
    steps = [f"multiple shooting on {arcs} arcs from the direct solution: {message}"]
    if norm >= options.tolerance:
        return P, norm, iterations, message, steps, None
    multiple = (P, fractions, norm, iterations)
    p0 = shooting.single_unknowns(P, fractions)
    p, norm, iterations_s, message = shooting.newton(p0, options=options)
    steps.append(f"single shot from the multiple-shooting solution: {message}")
    return p, norm, iterations + iterations_s, message, steps, multiple


def _continuation(mission, sail: Sail, neighbour: IndirectSolution, options: IndirectOptions):
    """Walk from the neighbour's sail to ``sail`` along a straight line in (a0, alpha_max).

    Each step starts from a tangent predictor, p(s) + ds dp/ds with dp/ds = -J^-1 dR/ds (dR/ds
    by a finite difference in s), then runs Newton; a failed step is halved, a successful one
    lets the next double. Without the predictor a step as small as 2 % in a0 can move the old
    extremal's switching structure enough (the coast arc vanishes) for Newton to fail.
    """
    a_from, a_to = neighbour.sail.a0_mm_s2, sail.a0_mm_s2
    c_from, c_to = neighbour.sail.alpha_max_deg, sail.alpha_max_deg

    # A model whose cone is not one of its parameters (the attitude model's follows from its
    # pitch limit, which _check_neighbour holds fixed) moves in a0 only.
    cone_is_a_parameter = any(f.name == "alpha_max_deg" and f.init for f in fields(sail))

    def shooting_at(s: float) -> Shooting:
        moved = {"a0_mm_s2": a_from + s * (a_to - a_from)}
        if cone_is_a_parameter:
            moved["alpha_max_deg"] = c_from + s * (c_to - c_from)
        return Shooting(mission, replace(sail, **moved))

    p = _as_guess(neighbour).unknowns()
    s, ds, steps = 0.0, 0.25, []
    current = shooting_at(0.0)
    tangent = _tangent(current, shooting_at, s, p)
    norm, iterations, message = math.inf, 0, "not started"
    while s < 1.0:
        s_next = min(1.0, s + ds)
        step = shooting_at(s_next)
        p_try, norm, iterations, message = step.newton(p + (s_next - s) * tangent, options=options)
        steps.append(
            f"continuation to a0 = {step.sail.a0_mm_s2:.6g} mm/s^2, alpha_max = {step.sail.alpha_max_deg:.6g} deg: {message}"
        )
        if norm < options.tolerance:
            p, s, ds = p_try, s_next, 2 * ds
            if s < 1.0:
                tangent = _tangent(step, shooting_at, s, p)
        else:
            ds *= 0.5
            if ds < 1.0 / 64:
                return p_try, norm, iterations, f"continuation stalled at step {s:.4g} -> {s_next:.4g}: {message}", steps
    return p, norm, iterations, message, steps


def _tangent(shooting: Shooting, shooting_at, s: float, p: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """dp/ds along the continuation path at a converged point (zeros if it cannot be formed)."""
    res, jac = shooting.residual(p, jacobian=True)
    shifted = shooting_at(min(1.0, s + eps)).residual(p)
    d_res = (shifted - res) / eps
    if jac is None or not np.all(np.isfinite(d_res)):
        return np.zeros_like(p)
    return np.linalg.lstsq(jac, -d_res, rcond=None)[0]
