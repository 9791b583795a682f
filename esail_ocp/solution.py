"""The result of a solve: a frozen dataclass with figures of merit and time histories."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from esail_ocp.constants import TU_DAYS, rate_canonical_to_deg_day
from esail_ocp.missions import Guess, Rendezvous
from esail_ocp.models.esail import Sail
from esail_ocp.models.state_model import state_model_of

#: Throttle below which a sample counts as coasting when coast arcs are located.
COAST_THRESHOLD = 0.5
#: Throttle below which the thrust angle has no meaning and is reported as NaN.
ALPHA_UNDEFINED_BELOW = 1e-2

#: Columns of :meth:`Solution.to_dataframe`, in order, for the planar polar state model (another
#: state model has its own state columns, ``state_model.columns``, in place of r_au ... vtheta_km_s).
DATAFRAME_COLUMNS = (
    "t_days",
    "r_au",
    "theta_deg",
    "vr_km_s",
    "vtheta_km_s",
    "alpha_deg",
    "throttle",
    "accel_r_mm_s2",
    "accel_theta_mm_s2",
    "sail_rate_deg_day",
    "is_node",
)


def throttle_of(sail, u) -> np.ndarray:
    """The throttle of controls ``u`` (n_controls, m): the propulsion model's ``throttle(u)``
    (``|u|``, or the attitude model's, whose full-throttle ``|u|`` is not 1)."""
    return np.asarray(sail.throttle(u), dtype=float)


def find_coast_arcs(t: np.ndarray, throttle: np.ndarray, threshold: float = COAST_THRESHOLD):
    """Intervals where ``throttle`` < ``threshold``, ends located by linear interpolation.

    Parameters
    ----------
    t : ndarray (m,)
        Increasing sample times.
    throttle : ndarray (m,)
        Throttle tau at ``t``, in [0, 1].
    threshold : float
        Throttle below which a sample coasts (0.5: half-way between the bang-bang values).

    Returns
    -------
    tuple of (start, end)
        Coast arcs in the units of ``t``; an arc touching either end starts or ends there.
    """
    coasting = throttle < threshold
    arcs = []
    start = t[0] if coasting[0] else None
    for k in range(1, len(t)):
        if coasting[k] == coasting[k - 1]:
            continue
        # crossing between samples k-1 and k
        w = (threshold - throttle[k - 1]) / (throttle[k] - throttle[k - 1])
        tc = t[k - 1] + w * (t[k] - t[k - 1])
        if coasting[k]:
            start = tc
        else:
            arcs.append((float(start), float(tc)))
            start = None
    if start is not None:
        arcs.append((float(start), float(t[-1])))
    return tuple(arcs)


def sail_inertial_rate(t: np.ndarray, theta: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """Angular rate of the thrust direction in the inertial frame, d(theta + alpha)/dt.

    Mengali et al. 2008, Fig. 11. Differentiated (second order, ``np.gradient``) on each run of
    samples where ``alpha`` is defined; NaN elsewhere.
    """
    rate = np.full_like(t, np.nan)
    defined = np.isfinite(alpha)
    k = 0
    while k < len(t):
        if not defined[k]:
            k += 1
            continue
        j = k
        while j + 1 < len(t) and defined[j + 1]:
            j += 1
        if j > k:
            rate[k : j + 1] = np.gradient(theta[k : j + 1] + alpha[k : j + 1], t[k : j + 1])
        k = j + 1
    return rate


class TrajectoryResult:
    """What every solver result with histories ``t``, ``x``, ``u`` and a ``status`` offers."""

    @property
    def success(self) -> bool:
        """True when the solver converged (``status == "optimal"``)."""
        return self.status == "optimal"

    @property
    def t_days(self) -> np.ndarray:
        """Times of the samples in days from departure."""
        return self.t * TU_DAYS

    @property
    def alpha(self) -> np.ndarray:
        """Thrust angle [rad] at every sample (the state model's ``thrust_angle``: planar, alpha
        signed; in 3D, the cone angle); NaN where the throttle is ~0 (coasting)."""
        state = state_model_of(self.mission)
        angle = state.thrust_angle(self.u)
        return np.where(self.throttle < ALPHA_UNDEFINED_BELOW, np.nan, angle)

    @property
    def throttle(self) -> np.ndarray:
        """Throttle tau at every sample, in [0, 1]: ``|u|``, or the propulsion model's (:func:`throttle_of`)."""
        return throttle_of(self.sail, self.u)

    def as_guess(self) -> Guess:
        """This trajectory as an initial guess for a neighbouring problem (continuation): a
        direct solution's, or an indirect one's (its samples and the law's controls).

        Returns
        -------
        Guess
            Also for a failed solve that has a last iterate (e.g. to retry with more iterations).
        """
        if self.t.size < 2:
            raise ValueError(
                f"guess = {type(self).__name__} with status {self.status!r} ({self.message}) has no trajectory to start from"
            )
        tf = self.t[-1]
        # an indirect solution samples both sides of each switch at one time: keep the first
        keep = np.concatenate([[True], np.diff(self.t) > 0])
        return Guess(tf=float(tf), s=self.t[keep] / tf, x=self.x[:, keep].copy(), u=self.u[:, keep].copy())

    def _trajectory_columns(self) -> dict:
        """The state and control columns shared by every ``to_dataframe``, in mission units (the
        state's as the mission's state model names them)."""
        columns = {
            "t_days": self.t_days,
            **state_model_of(self.mission).columns(self.x),
            "alpha_deg": np.degrees(self.alpha),
            "throttle": self.throttle,
        }
        pitch = self.sail.pitch(self.u)
        if pitch is not None:  # the attitude model: the sail normal's pitch from the Sun line, NaN while coasting
            columns["pitch_deg"] = np.where(self.throttle < ALPHA_UNDEFINED_BELOW, np.nan, np.degrees(pitch))
        return columns


@dataclass(frozen=True)
class Solution(TrajectoryResult):
    """Outcome of one optimal-control solve.

    Attributes
    ----------
    status : str
        ``"optimal"`` when IPOPT converged (``Solve_Succeeded``), ``"failed"`` otherwise.
    message : str
        IPOPT's own return status, e.g. ``"Maximum_Iterations_Exceeded"``.
    hint : str
        For a failure, what to change; empty on success.
    mission, sail : object
        The problem that was solved.
    method : str
        Transcription name.
    nodes : int
        Mesh points (the mesh has ``nodes - 1`` intervals).
    tf_days : float or None
        Minimum flight time in days; ``None`` unless ``status == "optimal"``.
    iterations : int
        IPOPT iterations.
    build_time_s, solve_time_s : float
        Wall time to build the Opti problem, and to run ``opti.solve()`` (which includes
        CasADi's construction of the NLP solver).
    t : ndarray (m,)
        Canonical times of every collocation point (the last iterate when the solve failed).
    x : ndarray (n_states, m)
        States in the mission's state model, canonical: planar polar (r, theta, v_r, v_theta),
        or the 3D model's (cylindrical or Cartesian) in three dimensions.
    u : ndarray (n_controls, m)
        Controls in the state model's frame: (u_r, u_theta) planar; in three dimensions the 3D
        model's control frame (the Sun line first; ``state_model.to_orbital_frame`` turns them
        into the orbital frame, as ``to_dataframe``'s thrust columns are).
    is_node : ndarray (m,) of bool
        Mesh nodes versus interior collocation points.
    defect_multipliers : ndarray (n_states, nodes - 1)
        Multipliers of the collocation defects (costate estimates, CasADi's sign convention).
    coast_arcs_days : tuple of (start, end)
        Coast arcs (throttle < 0.5), in days from departure.
    attempts : tuple of str
        When the first IPOPT solve failed: each attempt of the retry policy and its outcome
        (:data:`esail_ocp.direct.RETRY_POLICY`); empty when the first solve succeeded.
    verification : esail_ocp.verification.resimulation.Resimulation or None
        The control history flown again by an independent integrator, the compiled RK4 flight or
        DOP853 (:func:`esail_ocp.verification.resimulation.resimulate`): boundary-condition error
        and largest state deviation. Set on every optimal solution :func:`~esail_ocp.solve` returns.
    duals : ndarray or None
        Every constraint multiplier of the converged NLP (``opti.lam_g``): what a neighbouring
        solve on the same mesh warm-starts from.
    timings : dict
        Where the time of the solve went, in seconds: ``solver_s`` (getting the built solver:
        0 from memory, a load from the disk cache, or the symbolic build; ``solver_origin`` says
        which), ``ipopt_s`` (IPOPT's own time), ``solve_call_s``, ``pack_s``,
        ``resimulation_s`` and ``total_s``; where several first guesses were tried, ``starts``
        and ``all_starts_s`` (the time of all of them).
    problem_key : str
        The shape key of the built problem it was solved as (:mod:`esail_ocp.direct.core`): a neighbour's
        ``duals`` warm-start a solve only when the keys match.
    dual_warm_start : bool
        True when the solve started from a neighbouring Solution's multipliers as well as its
        trajectory (:func:`esail_ocp.solve`, ``guess``).
    starts : tuple
        Where several first guesses were solved and the fastest kept
        (:func:`esail_ocp.direct.transfer.solve_transfer`), each of them and what it found
        (:class:`esail_ocp.direct.multistart.StartResult`); empty for a single solve.

    Examples
    --------
    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
    >>> table = sol.to_dataframe()
    >>> list(table.columns[:3])
    ['t_days', 'r_au', 'theta_deg']
    >>> len(sol.coast_arcs_days)  # one coast arc (Mengali et al. 2008, Fig. 9)
    1
    """

    status: str
    message: str
    mission: Rendezvous
    sail: Sail
    method: str
    nodes: int
    tf_days: float | None
    iterations: int
    build_time_s: float
    solve_time_s: float
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    u: np.ndarray = field(repr=False)
    is_node: np.ndarray = field(repr=False)
    defect_multipliers: np.ndarray = field(repr=False)
    coast_arcs_days: tuple = ()
    hint: str = ""
    verification: object = field(default=None, repr=False)
    attempts: tuple = ()
    duals: np.ndarray | None = field(default=None, repr=False)
    dual_warm_start: bool = False
    timings: dict = field(default_factory=dict, repr=False, compare=False)
    problem_key: str = field(default="", repr=False, compare=False)
    starts: tuple = field(default=(), repr=False, compare=False)

    def to_dataframe(self, allow_failed: bool = False) -> pd.DataFrame:
        """Time histories in mission units, one row per collocation point.

        Parameters
        ----------
        allow_failed : bool
            Return the last iterate of a failed solve instead of raising.

        Returns
        -------
        pandas.DataFrame
            Columns :data:`DATAFRAME_COLUMNS`; ``alpha_deg`` and ``sail_rate_deg_day`` are NaN on
            coast arcs, where the thrust direction is undefined.

        Raises
        ------
        RuntimeError
            If the solve failed and ``allow_failed`` is False.
        """
        if not self.success and not allow_failed:
            raise RuntimeError(f"solve failed ({self.message}); pass allow_failed=True to inspect the last iterate")
        state = state_model_of(self.mission)
        accel = self.sail.acceleration(state.radius(self.x))
        shape = np.asarray(self.sail.thrust_shape(self.u))  # the control itself for an E-sail; a solar sail's force model
        thrust = state.thrust_columns(self.x, accel * shape)
        if "out_of_plane_deg" in thrust:  # an angle of the thrust direction: undefined while coasting, as alpha
            thrust["out_of_plane_deg"] = np.where(self.throttle < ALPHA_UNDEFINED_BELOW, np.nan, thrust["out_of_plane_deg"])
        data = {**self._trajectory_columns(), **thrust}
        if state.in_plane_steering:  # the sail's inertial rate d(theta + alpha)/dt needs alpha in the orbit plane
            data["sail_rate_deg_day"] = rate_canonical_to_deg_day(self._sail_rate())
        data["is_node"] = self.is_node
        return pd.DataFrame(data)

    def _sail_rate(self) -> np.ndarray:
        """d(theta + alpha)/dt [canonical] at every sample, theta the state model's polar angle:
        alpha the angle of the sail's own axis from the Sun line (the thrust angle for the cone
        model, whose thrust is along it; the normal's pitch for the attitude model, whose
        thrust is not)."""
        pitch = self.sail.pitch(self.u)
        angle = self.alpha if pitch is None else np.where(np.isnan(self.alpha), np.nan, pitch)
        return sail_inertial_rate(self.t, state_model_of(self.mission).polar_angle(self.x), angle)

    def control_segments(self) -> list:
        """The control history as the transcription represents it: [(t_start, t_end, u(t))].

        One segment here (the transcription's interpolant over the whole flight); a refined
        solution has one per phase. Re-simulation (:func:`esail_ocp.verification.resimulation.resimulate`)
        integrates segment by segment.
        """
        from esail_ocp.transcriptions import get_transcription

        interpolate = get_transcription(self.method).interpolate_controls
        t, u = self.t, self.u
        return [(float(t[0]), float(t[-1]), lambda tq: interpolate(t, u, tq))]

    def to_dict(self) -> dict:
        """JSON-ready summary (no time histories)."""
        return {
            "status": self.status,
            "message": self.message,
            "hint": self.hint,
            "tf_days": self.tf_days,
            "iterations": self.iterations,
            "coast_arcs_days": [list(arc) for arc in self.coast_arcs_days],
            "build_time_s": self.build_time_s,
            "solve_time_s": self.solve_time_s,
            "method": self.method,
            "nodes": self.nodes,
            **self.mission.to_dict(),
            "propulsion": self.sail.propulsion,
            "a0_mm_s2": self.sail.a0_mm_s2,
            # null for a model whose cone is not a parameter (the attitude model: its own cone,
            # limited only through the pitch)
            "alpha_max_deg": self.sail.alpha_max_deg if self.sail.cone_is_a_parameter else None,
            **({"pitch_max_deg": self.sail.pitch_max_deg} if self.sail.steers_by_attitude else {}),
            "kappa": self.sail.kappa,
            "thrust_law": self.sail.thrust_law_label(),
            "verification": None if self.verification is None else self.verification.to_dict(),
            "attempts": list(self.attempts),
            "dual_warm_start": self.dual_warm_start,
            **({"starts": [start.to_dict() for start in self.starts]} if self.starts else {}),
        }

    def __post_init__(self) -> None:
        if self.tf_days is not None and not math.isfinite(self.tf_days):
            raise ValueError(f"tf_days = {self.tf_days!r} must be finite or None")
