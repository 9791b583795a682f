"""Direct (collocation) formulations of the radial-thrust minimum-acceleration missions.

Each mission is posed as Mengali, Quarta & Aliasi 2012 pose it (docs/method.md, section 9): the thrust is
radial (alpha = 0) and on at full throttle from switch-on until one jettison, after which the
spacecraft coasts on a Keplerian orbit. The decision variables are the characteristic
acceleration beta (the objective), the two phase durations and the collocated states; the
dynamics are the package's single :func:`esail_ocp.models.polar.polar_dynamics` with the power law
of :mod:`esail_ocp.models.esail`. Nothing here uses the closed-form analysis of
:mod:`esail_ocp.analytic.radial`: the guess comes from integrating the motion with a generic beta, so the
two answers are independent.

Phases:

* ``distance``: powered phase, then a coast that ends at r = R with v_r = 0, i.e. R is an apsis
  of the coast orbit (its aphelion for an outward target; for an inward one, its perihelion,
  reached after the coast's aphelion);
* ``resonance``: the same, with R the aphelion of the target orbit (Eq. (36)): with the parking
  orbit's angular momentum kept, the orbit with that aphelion is the target orbit;
* ``escape``: powered phase ending on the energy V_inf^2 / 2, no coast.

The powered phase lasts at most ``max_powered_days``. Where the minimum is an infimum (escape, and
targets beyond the tangency radius r_t) the bound is active and the answer approaches the infimum
from above as the bound grows; the result says so (``bound_active``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from esail_ocp import _validate
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.radial import parse_ratio
from esail_ocp.analytic.well import KAPPA_MAX, V_INF_MAX_KM_S
from esail_ocp.constants import AU_M, TU_DAYS, VU_M_S, canonical_to_km_s, canonical_to_mm_s2, days_to_tu
from esail_ocp.direct import core
from esail_ocp.direct.core import IPOPT_DEFAULTS as DIRECT_IPOPT_DEFAULTS
from esail_ocp.models.esail import KAPPA_DEFAULT, power_law_acceleration
from esail_ocp.models.polar import polar_dynamics
from esail_ocp.options import DEFAULT_MAX_POWERED_DAYS, check_nodes
from esail_ocp.transcriptions import uniform_mesh

#: Mesh points per phase.
DEFAULT_NODES = 101
#: IPOPT settings: the direct solver's, with fewer iterations (the solves that succeed take
#: 10-60 iterations; a hopeless one should fail in seconds, not after 3000).
IPOPT_DEFAULTS = {**DIRECT_IPOPT_DEFAULTS, "max_iter": 150}
#: A converged solution one of whose mesh intervals, re-integrated from its collocated start node,
#: misses the next node by more than this fraction of the largest Sun distance reached is reported
#: as failed (``Mesh_Too_Coarse``).
RESIM_RTOL = 1e-6
#: Characteristic acceleration (canonical) of the first guess; doubled until the guess arrives.
GUESS_BETA = 0.3


def _phase_function(powered: bool) -> ca.Function:
    """(x, u, p) -> x' with u = [beta] and p = [kappa]; the thrust is radial and on (powered) or
    off (coast)."""
    x = ca.SX.sym("x", 4)
    u = ca.SX.sym("beta", 1)
    p = ca.SX.sym("kappa", 1)
    throttle = 1.0 if powered else 0.0
    xdot = polar_dynamics(x, [throttle, 0.0], lambda r: power_law_acceleration(r, u[0], p[0]))
    return ca.Function("f", [x, u, p], [xdot], ["x", "u", "p"], ["xdot"])


def _energy(x):
    """Specific orbital energy (canonical) of a state column."""
    return 0.5 * (x[2] ** 2 + x[3] ** 2) - 1.0 / x[0]


@dataclass(frozen=True)
class RadialDirectSolution:
    """A direct solution of a radial minimum-acceleration mission.

    Attributes
    ----------
    mission : str
        The mission's kind: ``"escape"``, ``"distance"`` or ``"resonance"``.
    target : dict
        What the mission reaches (the distance [AU], the period ratio, the excess speed), by name.
    kappa : float
        Exponent of the thrust law (1 AU / r)^kappa.
    orbit : ParkingOrbit
        The parking orbit the sail starts from.
    status : str
        ``"optimal"`` or ``"failed"``; ``message`` holds IPOPT's return status.
    message : str
        IPOPT's return status (or the package's own, e.g. ``"Mesh_Too_Coarse"``).
    beta_min : float or None
        Minimum dimensionless characteristic acceleration (None unless optimal), the closed
        form's :attr:`esail_ocp.analytic.radial.RadialResult.beta_min`.
    jettison_au : float or None
        Sun distance at the end of the powered phase.
    powered_days, coast_days : float or None
        Phase durations.
    bound_active : bool
        True when the powered phase runs into ``max_powered_days``: the optimum is then an
        infimum that a longer bound would lower.
    max_powered_days : float
        The bound on the powered phase's duration [days] (escape and targets beyond r_t need one).
    nodes, iterations : int
        Mesh points per phase, and IPOPT's iterations.
    solve_time_s : float
        Wall time of the solve [s].
    t_days, x, phase : ndarray
        Samples of both phases in time order: time, canonical state (4, m) and phase index
        (0 powered, 1 coast).
    max_position_error_km, max_velocity_error_m_s : float or None
        Largest distance between the collocated trajectory and the same beta and phase durations
        re-integrated with DOP853 (rtol 1e-12), named like those of
        :class:`esail_ocp.verification.resimulation.Resimulation`. Shown, not judged: near the
        unstable circular orbit r_t a re-integration amplifies any difference. The solve is failed
        instead when one mesh interval re-integrated from its start node misses the next node by
        more than ``RESIM_RTOL`` times the largest Sun distance.
    hint : str
        What to change when the solve failed; empty otherwise.

    Examples
    --------
    The 1.524-AU radial-thrust mission by collocation (Mengali et al. 2012: beta = 0.140291):

    >>> from esail_ocp.direct import radial as radial_direct
    >>> sol = radial_direct.solve_distance(1.524, kappa=1.0)
    >>> sol.status, round(sol.beta_min, 5)
    ('optimal', 0.14029)
    """

    mission: str
    target: dict
    kappa: float
    orbit: ParkingOrbit
    status: str
    message: str
    beta_min: float | None
    jettison_au: float | None
    powered_days: float | None
    coast_days: float | None
    max_powered_days: float
    bound_active: bool
    nodes: int
    iterations: int
    solve_time_s: float
    t_days: np.ndarray
    x: np.ndarray
    phase: np.ndarray
    max_position_error_km: float | None = None
    max_velocity_error_m_s: float | None = None
    hint: str = ""

    @property
    def success(self) -> bool:
        return self.status == "optimal"

    @property
    def a0_mm_s2(self) -> float | None:
        return None if self.beta_min is None else float(canonical_to_mm_s2(self.beta_min))

    def to_dict(self) -> dict:
        """JSON-ready summary (no histories)."""
        return {
            "status": self.status,
            "message": self.message,
            "beta_min": self.beta_min,
            "a0_mm_s2": self.a0_mm_s2,
            "jettison_au": self.jettison_au,
            "powered_days": self.powered_days,
            "coast_days": self.coast_days,
            "max_powered_days": self.max_powered_days,
            "bound_active": self.bound_active,
            "nodes": self.nodes,
            "iterations": self.iterations,
            "solve_time_s": self.solve_time_s,
            "max_position_error_km": self.max_position_error_km,
            "max_velocity_error_m_s": self.max_velocity_error_m_s,
            "hint": self.hint,
        }

    def to_dataframe(self) -> pd.DataFrame:
        """Time histories: t_days, phase, r_au, theta_deg, vr_km_s, vtheta_km_s, energy_km2_s2 (specific orbital energy)."""
        return pd.DataFrame(
            {
                "t_days": self.t_days,
                "phase": np.where(self.phase == 0, "powered", "coast"),
                "r_au": self.x[0],
                "theta_deg": np.degrees(self.x[1]),
                "vr_km_s": canonical_to_km_s(self.x[2]),
                "vtheta_km_s": canonical_to_km_s(self.x[3]),
                "energy_km2_s2": _energy(self.x) * canonical_to_km_s(1.0) ** 2,
            }
        )


def _simulate(x0, beta, t_max, event, direction=0.0, kappa=1.0):
    """Integrate the radial motion under beta (0: a coast) until ``event(x)`` crosses zero in
    ``direction``, or t_max."""
    accel = (lambda r: power_law_acceleration(r, beta, kappa)) if beta > 0.0 else (lambda r: 0.0)
    u = [1.0 if beta > 0.0 else 0.0, 0.0]

    def rhs(_t, x):
        return polar_dynamics(x, u, accel)

    def ev(_t, x):
        return event(x)

    ev.terminal = True
    ev.direction = direction
    out = solve_ivp(rhs, (0.0, t_max), x0, method="DOP853", rtol=1e-11, atol=1e-12, events=ev, dense_output=True)
    if out.status != 1:
        return None, None
    return float(out.t_events[0][0]), out.sol


def _guess(x0, kappa, e_jettison, max_tu, apsis_direction):
    """A feasible first trajectory: a generic beta (doubled until it is enough), thrust until the
    energy reaches ``e_jettison``, then (if ``apsis_direction``) coast to the next apsis of that
    kind (-1: aphelion, +1: perihelion)."""
    beta = GUESS_BETA
    for _ in range(12):
        t1, sol1 = _simulate(x0, beta, max_tu, lambda x: _energy(x) - e_jettison, kappa=kappa)
        if t1 is not None:
            break
        beta *= 2.0
    else:
        raise ValueError(
            f"no first guess reaches the energy {e_jettison:g} within the powered-phase bound, even with beta = {beta:g}"
        )
    if apsis_direction == 0:
        return beta, t1, sol1, 0.0, None
    x1 = sol1(t1)
    if abs(x1[2]) < 1e-12:  # already at the apsis
        return beta, t1, sol1, 0.0, None
    t2, sol2 = _simulate(x1, 0.0, 1e3, lambda x: x[2], direction=apsis_direction)
    if t2 is None:
        raise ValueError("the first guess's coast never reaches the target apsis")
    return beta, t1, sol1, t2, sol2


def _define(b: core.Builder, nodes: int, two_phase: bool) -> None:
    """The radial problem: a powered phase of one beta, then (two_phase) a coast to an apsis;
    every number (kappa, the start, the target, the guess's scales) a parameter."""
    kappa = b.parameter("kappa")
    x0 = b.parameter("x0", 4)
    beta_scale, t1_scale = b.parameter("beta_scale"), b.parameter("t1_scale")
    t1_max_ratio, floor = b.parameter("t1_max_ratio"), b.parameter("radius_floor")
    beta_ratio = b.variable("beta_ratio")
    beta = beta_scale * beta_ratio
    t1_ratio = b.variable("t1_ratio")
    T1 = t1_scale * t1_ratio
    powered = b.phase("powered", _phase_function(True), nodes - 1, T1, parameters=kappa)
    b.subject_to("powered.beta", powered.u_all == beta)  # one characteristic acceleration for the whole phase
    b.subject_to("initial", powered.x_nodes[:, 0] == x0)
    b.subject_to("t1_bounds", ca.Opti.bounded(1e-3, t1_ratio, t1_max_ratio))
    b.subject_to("beta_floor", beta_ratio >= 1e-4)
    b.subject_to("powered.radius_floor", powered.x_nodes[0, :] >= floor)
    x_jet = powered.x_nodes[:, -1]
    b.output("beta", beta)
    b.output("T1", T1)
    if two_phase:
        t2_scale, t2_max_ratio, R = b.parameter("t2_scale"), b.parameter("t2_max_ratio"), b.parameter("apsis")
        t2_ratio = b.variable("t2_ratio")
        b.subject_to("t2_bounds", ca.Opti.bounded(0.0, t2_ratio, t2_max_ratio))
        T2 = t2_scale * t2_ratio
        coast = b.phase("coast", _phase_function(False), nodes - 1, T2, parameters=kappa)
        b.subject_to("coast.off", coast.u_all == 0)
        b.subject_to("linkage", coast.x_nodes[:, 0] == x_jet)
        b.subject_to("coast.radius_floor", coast.x_nodes[0, :] >= floor)
        # arrive at R as an apsis of the coast (v_r = 0): the paper's optimal strategies all do,
        # and it keeps the constraint Jacobian regular where r(t) peaks at R
        b.subject_to("apsis_radius", coast.x_nodes[0, -1] == R)
        b.subject_to("apsis", coast.x_nodes[2, -1] == 0)
        b.output("T2", T2)
    else:
        b.subject_to("escape", _energy(x_jet) >= b.parameter("escape_energy"))
    b.minimize(beta_ratio)


@dataclass(frozen=True)
class _Posed:
    """A radial mission as posed: its name and target (for the result), the parking orbit, the
    law's exponent, the coast's final apsis [AU] or (escape) the final energy, the bound on the
    powered time, the mesh and IPOPT's options."""

    mission: str
    target: dict
    orbit: ParkingOrbit
    kappa: float
    apsis_au: float | None
    e_escape: float | None
    max_powered_days: float
    nodes: int
    ipopt_options: object = None


def _solve(posed: _Posed) -> RadialDirectSolution:
    """Two-phase problem ending at the apsis ``apsis_au`` of the coast, or (escape) one phase
    ending on the energy ``e_escape``."""
    mission, target, orbit, kappa = posed.mission, posed.target, posed.orbit, posed.kappa
    apsis_au, e_escape, max_powered_days = posed.apsis_au, posed.e_escape, posed.max_powered_days
    nodes, ipopt_options = posed.nodes, posed.ipopt_options
    x0 = orbit.state()
    max_tu = days_to_tu(max_powered_days)
    h = x0[0] * x0[3]  # conserved angular momentum under radial thrust (Eq. (2))
    if apsis_au is not None:
        # Jettison on the energy of the Keplerian orbit with angular momentum h and an apsis at R;
        # the coast to that apsis then ends exactly at R with v_r = 0: a feasible first guess.
        R = apsis_au
        e_apsis = 0.5 * h * h / R**2 - 1.0 / R
        inward = R < x0[0]
        beta_g, t1g, sol1, t2g, sol2 = _guess(x0, kappa, e_apsis, max_tu, +1 if inward else -1)
    else:
        beta_g, t1g, sol1, t2g, sol2 = _guess(x0, kappa, e_escape, max_tu, 0)
    two_phase = apsis_au is not None
    key = f"radial | two_phase={two_phase} | nodes={nodes}"
    problem = core.problem(key, lambda b: _define(b, nodes, two_phase))
    t2_scale = 1.0
    parameters = {
        "kappa": kappa,
        "x0": x0,
        "beta_scale": beta_g,
        "t1_scale": t1g,
        "t1_max_ratio": max_tu / t1g,
        "radius_floor": 0.1 * orbit.r0_au,
        "powered.mesh": uniform_mesh(nodes - 1),
    }
    if two_phase:
        t2_scale = t2g if t2g > 1e-6 else 1.0
        parameters.update(
            {"t2_scale": t2_scale, "t2_max_ratio": 1e3 / t2_scale, "apsis": R, "coast.mesh": uniform_mesh(nodes - 1)}
        )
    else:
        parameters["escape_energy"] = e_escape

    def initial(problem):
        mesh = uniform_mesh(nodes - 1)
        values = {
            "beta_ratio": 1.0,
            "t1_ratio": 1.0,
            **problem.phase_initial("powered", mesh, lambda s: sol1(s * t1g), lambda s: np.full((1, np.size(s)), beta_g)),
        }
        if two_phase:
            x1g = sol1(t1g)
            x2_guess = (lambda s: sol2(s * t2g)) if sol2 is not None else (lambda s: np.tile(x1g[:, None], (1, np.size(s))))
            values["t2_ratio"] = t2g / t2_scale
            values.update(problem.phase_initial("coast", mesh, x2_guess, lambda s: np.zeros((1, np.size(s)))))
        return values

    options = dict(IPOPT_DEFAULTS)
    options.update(ipopt_options or {})
    run = problem.solve(parameters, initial, options)
    message, ok, stats, elapsed = run.message, run.converged, run.stats, run.solve_time_s
    mesh = uniform_mesh(nodes - 1)
    s1 = run.phase_samples("powered", mesh)
    T1v = run.output("T1")
    t_all, x_all, ph, node = [s1.s * T1v], [s1.x], [np.zeros(s1.s.size, dtype=int)], [s1.is_node]
    T2v = 0.0
    if two_phase:
        s2 = run.phase_samples("coast", mesh)
        T2v = run.output("T2")
        t_all.append(T1v + s2.s * T2v)
        x_all.append(s2.x)
        ph.append(np.ones(s2.s.size, dtype=int))
        node.append(s2.is_node)
    beta_v = run.output("beta")
    t = np.concatenate(t_all)
    x = np.hstack(x_all)
    phase = np.concatenate(ph)
    is_node = np.concatenate(node)
    pos_dev = vel_dev = None
    hint = "" if ok else f"IPOPT stopped with {message}; try more nodes (nodes={nodes} now) or another max_powered_days"
    if ok:
        pos_dev, vel_dev, local = _resimulation_deviation(x0, (beta_v, kappa), (T1v, T2v), (t, x, phase, is_node))
        limit_km = RESIM_RTOL * float(np.max(x[0])) * AU_M * 1e-3
        if local > limit_km:
            ok, message = False, "Mesh_Too_Coarse"
            hint = (
                f"IPOPT converged, but re-integrating one mesh interval of beta = {beta_v:.6g} from its "
                f"collocated start misses the next node by {local:.3g} km (limit {limit_km:.3g} km, "
                f"{RESIM_RTOL:g} of the largest distance): pass more nodes (nodes={nodes} now)"
            )
    return RadialDirectSolution(
        mission=mission,
        target=target,
        kappa=kappa,
        orbit=orbit,
        status="optimal" if ok else "failed",
        message=message,
        beta_min=beta_v if ok else None,
        jettison_au=float(s1.x[0, -1]) if ok else None,
        powered_days=T1v * TU_DAYS if ok else None,
        coast_days=(T2v * TU_DAYS if ok else None),
        max_powered_days=max_powered_days,
        bound_active=bool(ok and T1v >= max_tu * (1.0 - 1e-6)),
        nodes=nodes,
        iterations=int(stats.get("iter_count", 0)),
        solve_time_s=elapsed,
        t_days=t * TU_DAYS,
        x=x,
        phase=phase,
        max_position_error_km=pos_dev,
        max_velocity_error_m_s=vel_dev,
        hint=hint,
    )


def _resimulation_deviation(x0, law: tuple, durations: tuple, samples: tuple) -> tuple[float, float, float]:
    """Re-integrate the solved law ``(beta, kappa)`` and phase durations ``(T1, T2)`` from ``x0``
    with DOP853 (rtol 1e-12), against the collocated ``samples`` ``(t, x, phase, is_node)``.

    Returns the largest position [km] and velocity [m/s] distance of the whole re-integrated
    flight from the collocated samples, and the largest position error [km] over one mesh
    interval (each interval re-integrated from its collocated start node). The first shows the
    user how far the trajectory can be trusted; the second is the collocation's local error,
    which an unstable arc (the non-Keplerian orbit near r_t) does not amplify, and decides whether
    the mesh resolves the flight.
    """
    from esail_ocp.verification.resimulation import position_difference_km, velocity_difference_m_s

    (beta, kappa), (T1, T2), (t, x, phase, is_node) = law, durations, samples
    x_int = np.empty_like(x)
    start = x0
    local = 0.0
    for k, (t0, duration) in enumerate(((0.0, T1), (T1, T2))):
        mask = phase == k
        if not mask.any():
            continue
        accel = (lambda r: power_law_acceleration(r, beta, kappa)) if k == 0 else (lambda r: 0.0)
        u = [1.0 if k == 0 else 0.0, 0.0]
        if duration <= 0.0:
            x_int[:, mask] = start[:, None]
            continue

        def rhs(_t, y, u=u, accel=accel):
            return polar_dynamics(y, u, accel)

        out = solve_ivp(rhs, (t0, t0 + duration), start, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
        x_int[:, mask] = out.sol(np.clip(t[mask], t0, t0 + duration))
        start = out.sol(t0 + duration)
        nodes = np.flatnonzero(mask & is_node)
        for a, b in zip(nodes[:-1], nodes[1:]):
            step = solve_ivp(rhs, (t[a], t[b]), x[:, a], method="DOP853", rtol=1e-12, atol=1e-13)
            local = max(local, float(position_difference_km(step.y[:, -1:], x[:, b : b + 1])[0]))
    return float(position_difference_km(x, x_int).max()), float(velocity_difference_m_s(x, x_int).max()), local


def _common(orbit, kappa, nodes, max_powered_days):
    orbit = orbit or ParkingOrbit()
    kappa = _validate.in_range("kappa", kappa, 0.0, KAPPA_MAX, low_open=True)
    nodes = check_nodes(nodes)
    max_days = _validate.positive("max_powered_days", max_powered_days)
    return orbit, kappa, nodes, max_days


def solve_distance(
    distance_au: float,
    orbit: ParkingOrbit | None = None,
    kappa: float = KAPPA_DEFAULT,
    *,
    nodes: int = DEFAULT_NODES,
    max_powered_days: float = DEFAULT_MAX_POWERED_DAYS,
    ipopt_options=None,
) -> RadialDirectSolution:
    """Minimum beta to reach the Sun distance ``distance_au`` (powered phase, then coast to r = R).

    See :func:`esail_ocp.analytic.radial.distance` for the closed-form answer it is checked against.
    """
    orbit, kappa, nodes, max_days = _common(orbit, kappa, nodes, max_powered_days)
    R = _validate.positive("distance_au", distance_au)
    if R <= 0.5 * orbit.r0_au:
        raise ValueError(f"distance_au = {distance_au!r} is out of range: must exceed r0/2 = {0.5 * orbit.r0_au:g} AU (Eq. (30))")
    return _solve(_Posed("distance", {"distance_au": R}, orbit, kappa, R, None, max_days, nodes, ipopt_options))


def solve_resonance(
    ratio,
    orbit: ParkingOrbit | None = None,
    kappa: float = KAPPA_DEFAULT,
    *,
    nodes: int = DEFAULT_NODES,
    max_powered_days: float = DEFAULT_MAX_POWERED_DAYS,
    ipopt_options=None,
) -> RadialDirectSolution:
    """Minimum beta to reach the Keplerian orbit of period ratio ``ratio`` (Eq. (37) energy).

    The coast ends at the target orbit's aphelion (Eq. (36)): with the parking orbit's angular
    momentum kept, that is the orbit of energy -1 / (2 a_k), a_k = ratio^(2/3) a.
    """
    orbit, kappa, nodes, max_days = _common(orbit, kappa, nodes, max_powered_days)
    q = parse_ratio(ratio)
    if q <= 1.0:
        raise ValueError(f"ratio = {ratio!r} is out of range: must be > 1 (outward thrust only lengthens the period)")
    if not orbit.is_circular:
        raise ValueError(f"e0 = {orbit.e0!r} is out of range for a resonance mission: must be 0 (circular parking orbit)")
    a_k = q ** (2.0 / 3.0) * orbit.a_au
    # the target orbit keeps the parking orbit's semilatus rectum p0 = a: its aphelion, Eq. (36)
    r_a = a_k * (1.0 + math.sqrt(1.0 - orbit.a_au / a_k))
    return _solve(_Posed("resonance", {"ratio": q}, orbit, kappa, r_a, None, max_days, nodes, ipopt_options))


def solve_escape(
    orbit: ParkingOrbit | None = None,
    kappa: float = KAPPA_DEFAULT,
    *,
    v_inf_km_s: float = 0.0,
    nodes: int = DEFAULT_NODES,
    max_powered_days: float = DEFAULT_MAX_POWERED_DAYS,
    ipopt_options=None,
) -> RadialDirectSolution:
    """Minimum beta to reach the energy V_inf^2 / 2 within ``max_powered_days``.

    The unbounded-time minimum beta* is an infimum (docs/method.md, section 9); this bounded problem's
    answer lies above it and approaches it as the bound grows.
    """
    orbit, kappa, nodes, max_days = _common(orbit, kappa, nodes, max_powered_days)
    v_inf = _validate.in_range("v_inf_km_s", v_inf_km_s, 0.0, V_INF_MAX_KM_S)
    v = v_inf * 1e3 / VU_M_S
    return _solve(_Posed("escape", {"v_inf_km_s": v_inf}, orbit, kappa, None, 0.5 * v * v, max_days, nodes, ipopt_options))
