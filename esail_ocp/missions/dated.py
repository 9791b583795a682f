"""Minimum-time missions between bodies on dates: rendezvous or flyby, the departure date fixed or free.

The mission of docs/method.md, section 22. Depart from a body (:class:`~esail_ocp.missions.ephemeris.Ephemeris`:
a planet, ``"earth"`` being the Earth-Moon barycentre, or an asteroid) at a date t0, from its
state there plus, optionally, a launcher's excess velocity w with |w| <= V in any direction; arrive
at another body at t0 + tf, matching its position and velocity (rendezvous) or its position only
(flyby, the relative speed reported). The departure date is fixed, or free in a window
[depart, depart + window]. The objective is the flight time tf or, for ``objective="arrival"``,
the arrival date t0 + tf.

Time inside is canonical and counted from ``depart_days`` (TDB days from J2000): the departure is
at tau0 in [0, window] (canonical), the arrival at tau0 + tf, so that the dynamics stay autonomous
(the Sun's gravity and a thrust that depends on r) and the dates enter only the end conditions.
The bodies' numbers enter a built problem as parameters (:meth:`BodyTransfer.departure_vector`,
:meth:`BodyTransfer.target_vector`): one built problem serves every pair of bodies and dates.

A solved problem's mission carries its solution's dates (:meth:`BodyTransfer.solved`), so that
its end conditions, re-simulation and indirect check read them without further arguments.

The mission knows nothing about the transcription or the solver.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import AU_M, TU_DAYS, VU_M_S
from esail_ocp.missions.base import MissionBase
from esail_ocp.missions.ends import DatedDeparture
from esail_ocp.missions.ephemeris import Ephemeris, body_ephemeris, ephemeris_state, format_date, mean_longitude, parse_date
from esail_ocp.missions.orbits import KeplerOrbit
from esail_ocp.missions.phasing import DateStart, phasing_dates
from esail_ocp.missions.transfer import NEAR_POLAR_DEG, OrbitTransfer
from esail_ocp.models.cartesian3d import CARTESIAN_3D
from esail_ocp.models.components import stack
from esail_ocp.models.cylindrical3d import CYLINDRICAL_3D

#: The smallest step of a scan [days]: a tenth of a day, finer than the dates' meaning (the
#: ephemerides are mean elements) and a thousand dates in a 100-day window.
MIN_STEP_DAYS = 0.1
#: What a mission minimises: the flight time, or the arrival date.
OBJECTIVES = ("flight_time", "arrival")
#: The largest launcher excess speed accepted [km/s] (a C3 of 100 km^2/s^2).
MAX_V_INF_KM_S = 10.0
#: The state models a dated mission can be posed in.
STATE_MODELS = (CARTESIAN_3D, CYLINDRICAL_3D)
#: The shortest flight the date checks assume (:meth:`BodyTransfer.earliest_flight_days`), as a
#: fraction of the orbit-to-orbit flight-time estimate (no solve). A dated rendezvous without a
#: launcher flies no faster than the orbit-to-orbit optimum between the bodies' orbits (its ends
#: are restricted to the bodies' dates); measured from 2030-01-01, the estimate was 0.56 to 1.12
#: times that optimum (Earth to Mars at 0.3 and 1 mm/s^2, to Venus, 433 Eros and Jupiter at
#: 1 mm/s^2, cone 20 deg: 970/866, 352/428, 209/266, 464/429 and 1894/3365 days), so half the
#: estimate stays below every flight measured.
EARLIEST_FLIGHT_FRACTION = 0.5


@dataclass(frozen=True)
class BodyTransfer(MissionBase):
    """Minimum-time transfer from one body to another on dates (module docstring).

    Parameters
    ----------
    origin, target : Ephemeris
        The bodies departed from and arrived at (:func:`esail_ocp.missions.ephemeris.body_ephemeris`).
    depart_days : float
        The departure date, or the start of its window: TDB days from J2000
        (:func:`esail_ocp.missions.ephemeris.parse_date`).
    window_days : float
        0 for a fixed departure date; > 0 for a departure free in [depart, depart + window_days].
    flyby : bool
        Match the target's position only (True) or its position and velocity (False, rendezvous).
    launch_v_inf_km_s : float
        The launcher's largest excess speed V [km/s], in [0, :data:`MAX_V_INF_KM_S`]; 0 (default):
        the departure is at the body's velocity.
    objective : str
        ``"flight_time"`` (default) or ``"arrival"`` (the earliest arrival date).
    departure_guess_days : float, optional
        Where a free departure date starts (TDB days from J2000, inside the window; default its
        start). With a fixed date it must be None or that date.
    state_model : CartesianState3D or CylindricalState3D, optional
        The coordinates (:class:`~esail_ocp.missions.transfer.OrbitTransfer`'s rule: cylindrical
        unless a body's orbit is near-polar).
    start_dates_days : sequence of float, optional
        The departure dates (TDB days from J2000, in the window) :func:`esail_ocp.solve` starts
        from (:class:`~esail_ocp.missions.phasing.DateStart`); by default the phasing dates of the
        orbit-to-orbit optimum (:func:`~esail_ocp.missions.phasing.phasing_dates`), or the fixed date.
    reference_solution : Solution, optional
        The orbit-to-orbit optimum the phased guesses are turned from (:meth:`reference`'s
        solution); solved by :func:`esail_ocp.solve` when not given.
    solved_departure_days, solved_tf, solved_v_inf : optional
        The dates and the excess velocity of a solution (set by :meth:`solved`), read by the end
        conditions when no others are given; ``solved_tf`` canonical, ``solved_v_inf`` the
        Cartesian excess velocity, canonical.

    Examples
    --------
    >>> from esail_ocp import BodyTransfer, parse_date, planet_ephemeris
    >>> mission = BodyTransfer(planet_ephemeris("earth"), planet_ephemeris("mars"), parse_date("2030-01-01"), window_days=365.0)
    >>> mission.free_date, mission.flyby, mission.objective
    (True, False, 'flight_time')
    >>> mission.reference().target.name  # the orbit-to-orbit problem its first guesses come from
    'Mars'
    """

    origin: Ephemeris
    target: Ephemeris
    depart_days: float
    window_days: float = 0.0
    flyby: bool = False
    launch_v_inf_km_s: float = 0.0
    objective: str = "flight_time"
    departure_guess_days: float | None = None
    state_model: object = None
    solved_departure_days: float | None = None
    solved_tf: float | None = None
    solved_v_inf: tuple | None = None
    start_dates_days: tuple | None = None
    reference_solution: object = field(default=None, repr=False, compare=False)

    #: Dates enter the end conditions (:mod:`esail_ocp.direct.departure` reads this).
    dated = True

    def __post_init__(self) -> None:
        for name in ("origin", "target"):
            if not isinstance(getattr(self, name), Ephemeris):
                raise ValueError(f"{name} = {getattr(self, name)!r} is out of range: must be an Ephemeris")
        if self.origin.vector().tolist() == self.target.vector().tolist():
            raise ValueError(f"target = {self.target.name!r} is out of range: it is the origin")
        object.__setattr__(self, "depart_days", _validate.finite("depart_days", self.depart_days))
        window = _validate.finite("window_days", self.window_days)
        if window < 0.0:
            raise ValueError(
                f"window_days = {self.window_days!r} is out of range: must be > 0 for a free departure date, or 0 for a fixed one"
            )
        object.__setattr__(self, "window_days", window)
        v_inf = _validate.in_range("launch_v_inf_km_s", self.launch_v_inf_km_s, 0.0, MAX_V_INF_KM_S)
        object.__setattr__(self, "launch_v_inf_km_s", v_inf)
        if self.objective not in OBJECTIVES:
            raise ValueError(f"objective = {self.objective!r} is out of range: must be one of {list(OBJECTIVES)}")
        if self.objective == "arrival" and window == 0.0:
            raise ValueError(
                "objective = 'arrival' is out of range with window_days = 0: with a fixed departure date the earliest "
                "arrival is the shortest flight (objective = 'flight_time')"
            )
        if self.start_dates_days is not None:
            dates = tuple(_validate.finite("start_dates_days", d) for d in np.ravel(self.start_dates_days))
            end = self.depart_days + window
            if not dates or any(not self.depart_days <= d <= end for d in dates):
                raise ValueError(
                    f"start_dates_days = {self.start_dates_days!r} is out of range: must be at least one date in the window "
                    f"[{format_date(self.depart_days)}, {format_date(end)}]"
                )
            object.__setattr__(self, "start_dates_days", dates)
        if self.departure_guess_days is not None:
            guess = _validate.finite("departure_guess_days", self.departure_guess_days)
            if not self.depart_days <= guess <= self.depart_days + window:
                raise ValueError(
                    f"departure_guess_days = {guess!r} is out of range: must be in the departure window "
                    f"[{self.depart_days:g}, {self.depart_days + window:g}]"
                )
        if not isinstance(self.flyby, bool):
            raise ValueError(f"flyby = {self.flyby!r} is out of range: must be True or False")
        for body in (self.origin, self.target):
            try:
                body.check_time(np.array([self.depart_days, self.depart_days + window]))
            except ValueError as exc:
                raise ValueError(f"depart_days = {self.depart_days!r}, window_days = {window!r}: {exc}") from None
        if self.state_model is None:
            object.__setattr__(self, "state_model", self._default_state_model())
        if self.state_model not in STATE_MODELS:
            raise ValueError(
                f"state_model = {self.state_model!r} is out of range: must be one of {[m.shape_key() for m in STATE_MODELS]}"
            )
        if self.state_model is CYLINDRICAL_3D and self._default_state_model() is not CYLINDRICAL_3D:
            raise ValueError(
                f"state_model = {self.state_model.shape_key()!r} is out of range: an orbit of the mission is near-polar; "
                "use the Cartesian model (CARTESIAN_3D)"
            )

    def _default_state_model(self):
        near_polar = any(abs(90.0 - float(b.elements[2])) < 90.0 - NEAR_POLAR_DEG for b in (self.origin, self.target))
        return CARTESIAN_3D if near_polar else CYLINDRICAL_3D

    # -- dates -------------------------------------------------------------------------------
    @property
    def free_date(self) -> bool:
        """Whether the departure date is a decision variable (a window of positive length)."""
        return self.window_days > 0.0

    @property
    def window_tu(self) -> float:
        """The window's length, canonical."""
        return self.window_days / TU_DAYS

    @property
    def v_inf(self) -> float:
        """The launcher's largest excess speed, canonical."""
        return self.launch_v_inf_km_s * 1e3 / VU_M_S

    def departure_offset_guess(self) -> float:
        """tau0 (canonical, from ``depart_days``) of the first guess: the solved one, the guess
        date, or the window's start."""
        if self.solved_departure_days is not None:
            return (self.solved_departure_days - self.depart_days) / TU_DAYS
        if self.departure_guess_days is not None:
            return (self.departure_guess_days - self.depart_days) / TU_DAYS
        return 0.0

    def v_inf_guess(self) -> np.ndarray:
        """The excess velocity of the first guess (canonical, Cartesian): the solved one, or V along
        the origin's velocity (outwards) or against it (inwards)."""
        if self.solved_v_inf is not None:
            return np.asarray(self.solved_v_inf, dtype=float)
        if self.v_inf == 0.0:
            return np.zeros(3)
        v = ephemeris_state(self.origin.vector(), self.depart_days + TU_DAYS * self.departure_offset_guess())[3:]
        outward = float(self.target.elements[0]) >= float(self.origin.elements[0])
        return (1.0 if outward else -1.0) * self.v_inf * v / np.linalg.norm(v)

    def departure_date(self) -> str:
        """The departure date (ISO, TDB) of a solved mission, or of the first guess."""
        return format_date(self.depart_days + TU_DAYS * self.departure_offset_guess())

    def arrival_date(self) -> str | None:
        """The arrival date (ISO, TDB) of a solved mission; None before it is solved."""
        if self.solved_tf is None:
            return None
        return format_date(self.depart_days + TU_DAYS * (self.departure_offset_guess() + self.solved_tf))

    def solved(self, tau0: float, tf: float, v_inf=None) -> "BodyTransfer":
        """This mission with a solution's departure offset ``tau0`` and flight time ``tf``
        (canonical) and excess velocity (canonical, Cartesian), which its end conditions then read."""
        return replace(
            self,
            solved_departure_days=self.depart_days + TU_DAYS * float(tau0),
            solved_tf=float(tf),
            solved_v_inf=None if v_inf is None else tuple(float(v) for v in np.ravel(v_inf)),
        )

    def dates_outside_ephemeris(self) -> str:
        """Why the solved departure or arrival date is outside a body's ephemeris ('' if neither
        is, or before it is solved)."""
        if self.solved_tf is None:
            return ""
        start = self.depart_days + TU_DAYS * self.departure_offset_guess()
        for label, t, body in (("departure", start, self.origin), ("arrival", start + TU_DAYS * self.solved_tf, self.target)):
            span = body.valid_days
            if span is not None and not span[0] <= t <= span[1]:
                return (
                    f"the {label} on {format_date(t)} is outside the ephemeris of {body.name} "
                    f"(valid from {body.valid[0]} to {body.valid[1]}): choose earlier dates"
                )
        return ""

    def earliest_flight_days(self, sail) -> float:
        """A lower bound on the flight time [days], for checking dates before any solve.

        For a rendezvous without a launcher, :data:`EARLIEST_FLIGHT_FRACTION` of the orbit-to-orbit
        flight-time estimate; a flyby or a launcher's excess speed may fly faster than the
        orbit-to-orbit optimum, so for them no more than that any flight takes time (0).

        Parameters
        ----------
        sail
            The propulsion model.

        Returns
        -------
        float
            Days.
        """
        if self.flyby or self.launch_v_inf_km_s > 0.0:
            return 0.0
        return EARLIEST_FLIGHT_FRACTION * TU_DAYS * self.flight_time_estimate(sail)

    def latest_departure_days(self, sail) -> float | None:
        """The latest departure (TDB days from J2000) from which a flight can arrive before the
        target's ephemeris ends: its end less :meth:`earliest_flight_days`; None for a target
        whose ephemeris has no end (an asteroid)."""
        span = self.target.valid_days
        return None if span is None else span[1] - self.earliest_flight_days(sail)

    def at_date(self, depart_days: float, window_days: float = 0.0) -> "BodyTransfer":
        """This mission departing on ``depart_days`` (fixed, or the start of a new window), unsolved."""
        return replace(
            self,
            depart_days=float(depart_days),
            window_days=float(window_days),
            departure_guess_days=None,
            solved_departure_days=None,
            solved_tf=None,
            solved_v_inf=None,
            objective=self.objective if window_days > 0 else "flight_time",
        )

    # -- the mission interface ----------------------------------------------------------------
    def reference(self) -> OrbitTransfer | None:
        """The orbit-to-orbit transfer between the bodies' orbits at the window's middle (a planet's
        mean orbit), departure and arrival points free: the phasing's reference, and the lower
        bound the dated transfers approach (docs/method.md, section 22); None when
        :attr:`reference_solution` is given."""
        if self.reference_solution is not None:
            return None
        origin, target = self.orbits_at(self.depart_days + 0.5 * self.window_days)
        return OrbitTransfer(target=target, departure=origin)

    def starts(self, sail, reference=None) -> list:
        """Where :func:`esail_ocp.solve` starts: on each of :attr:`start_dates_days`, by default the
        phasing dates of the orbit-to-orbit optimum ``reference`` (for a fixed date, that date),
        from the optimum turned to depart from the origin (:class:`~esail_ocp.missions.phasing.DateStart`).

        Parameters
        ----------
        sail
            The propulsion model.
        reference : Solution, optional
            The solution of :meth:`reference` (or :attr:`reference_solution`).

        Returns
        -------
        list
            The starts, one per date.
        """
        reference = self.reference_solution if reference is None else reference
        if self.start_dates_days is not None:
            dates = self.start_dates_days
        else:
            dates = [self.depart_days] if not self.free_date else phasing_dates(self, reference)
        return [DateStart(self, day, reference) for day in dates]

    def ends(self) -> DatedDeparture:
        """The departure from the origin on a date, the arrival at the target's date
        (:class:`~esail_ocp.missions.ends.DatedDeparture`)."""
        return DatedDeparture(self)

    def final_velocity_free(self) -> bool:
        """Whether the arrival leaves the velocity free (a flyby): the conditions need the dates,
        so the mission says, rather than the default's count at the initial state."""
        return self.flyby

    def figure_of_merit_days(self, solution) -> float:
        """What the mission minimises, in days: the flight time, or for the earliest arrival the
        arrival date (TDB days from J2000) of the solved mission."""
        if self.objective == "arrival":
            return solution.mission.solved_departure_days + solution.tf_days
        return solution.tf_days

    @property
    def name(self) -> str:
        """Short description, e.g. ``"Earth-Moon barycentre -> Mars (rendezvous)"``."""
        return f"{self.origin.name} -> {self.target.name} ({'flyby' if self.flyby else 'rendezvous'})"

    def shape_key(self) -> str:
        """What a built problem bakes in besides the numbers (which are parameters)."""
        return (
            f"dated flyby={self.flyby} free_date={self.free_date} v_inf={self.v_inf > 0.0} "
            f"objective={self.objective} state={self.state_model.shape_key()}"
        )

    def check_sail(self, sail) -> None:
        """``ValueError`` for radial thrust: it cannot turn the orbit plane towards another body's."""
        if sail.alpha_max_deg <= 0.0:
            raise ValueError(
                f"alpha_max_deg = {sail.alpha_max_deg!r} is out of range for a transfer between bodies: must be > 0 "
                "(radial thrust conserves the angular momentum's direction)"
            )

    @property
    def radius_floor_au(self) -> float:
        """Lower bound on ``|r|`` imposed by the direct solver: a guard against r = 0, never active."""
        perihelia = [float(b.elements[0]) * (1.0 - float(b.elements[1])) for b in (self.origin, self.target)]
        return 0.1 * min(perihelia)

    def departure_vector(self) -> np.ndarray:
        """The origin's :meth:`~esail_ocp.missions.ephemeris.Ephemeris.vector`, then ``depart_days``."""
        return np.append(self.origin.vector(), self.depart_days)

    def target_vector(self) -> np.ndarray:
        """The target's :meth:`~esail_ocp.missions.ephemeris.Ephemeris.vector`, then ``depart_days``
        (the origin of the problem's time, a parameter as every number is)."""
        return np.append(self.target.vector(), self.depart_days)

    def departure_state(self, tau0, v_inf=None, departure=None):
        """x(0) (the mission's state model, canonical) for a departure at tau0 (canonical, from
        ``depart_days``) with the excess velocity ``v_inf`` (Cartesian, canonical; none by default);
        numbers or CasADi symbols (``departure``: symbols in place of :meth:`departure_vector`).

        The cylindrical model's theta(0) is put within half a turn of the origin's mean longitude
        at the date, which moves with it without a jump (a departure date that moves by a year
        keeps theta continuous).
        """
        vector = self.departure_vector() if departure is None else departure
        t_days = vector[13] + TU_DAYS * tau0
        x = ephemeris_state(vector[0:13], t_days)
        if v_inf is not None:
            x = x + stack([0.0, 0.0, 0.0, v_inf[0], v_inf[1], v_inf[2]])
        return self.state_model.from_cartesian(x, theta_ref=mean_longitude(vector[0:13], t_days))

    def initial_state(self) -> np.ndarray:
        """x(0) of the first guess (or of the solution), canonical."""
        return np.asarray(self.departure_state(self.departure_offset_guess(), self.v_inf_guess()), dtype=float).ravel()

    def target_state(self, arrival_tau, target=None):
        """The target's Cartesian state at the time ``arrival_tau`` (canonical, from ``depart_days``)."""
        vector = self.target_vector() if target is None else target
        return ephemeris_state(vector[0:13], vector[13] + TU_DAYS * arrival_tau)

    def _solved_times(self, tau0, tf) -> tuple:
        if tau0 is None:
            tau0 = self.departure_offset_guess()
        if tf is None:
            if self.solved_tf is None:
                raise ValueError("tf = None is out of range for an unsolved dated mission: pass the flight time")
            tf = self.solved_tf
        return tau0, tf

    def terminal_constraints(self, xf, target=None, tau0=None, tf=None) -> list:
        """Terminal conditions psi(x(tf), t0 + tf) = 0: the target's position (flyby), and its
        velocity too (rendezvous), at the arrival date.

        Parameters
        ----------
        xf : ndarray (6,) or CasADi column (6,)
            Final state in the mission's state model, canonical.
        target : CasADi column, optional
            Symbols in place of :meth:`target_vector`.
        tau0, tf : optional
            The departure offset and the flight time (canonical; numbers or symbols); by default
            the solved ones (:meth:`solved`).

        Returns
        -------
        list: 3 (flyby) or 6 (rendezvous)
        """
        tau0, tf = self._solved_times(tau0, tf)
        xf = self.state_model.to_cartesian(xf)
        goal = self.target_state(tau0 + tf, target)
        return [xf[k] - goal[k] for k in range(3 if self.flyby else 6)]

    def relative_speed_km_s(self, xf) -> float:
        """``|v - v_target|`` [km/s] at the (solved) arrival of the final state ``xf``: a flyby's encounter speed."""
        xf = np.asarray(self.state_model.to_cartesian(np.asarray(xf, dtype=float)), dtype=float)
        tau0, tf = self._solved_times(None, None)
        goal = self.target_state(tau0 + tf)
        return float(np.linalg.norm(xf[3:] - goal[3:])) * VU_M_S * 1e-3

    def terminal_miss(self, xf) -> tuple[float, float]:
        """(distance [km], speed difference [m/s]) of ``xf`` from the target at the solved arrival;
        for a flyby the speed difference is 0 (it is not asked for: :meth:`relative_speed_km_s`)."""
        xf = np.asarray(self.state_model.to_cartesian(np.asarray(xf, dtype=float)), dtype=float)
        tau0, tf = self._solved_times(None, None)
        goal = self.target_state(tau0 + tf)
        speed = 0.0 if self.flyby else float(np.linalg.norm(xf[3:] - goal[3:])) * VU_M_S
        return float(np.linalg.norm(xf[:3] - goal[:3])) * AU_M * 1e-3, speed

    def orbits_at(self, t_days: float | None = None) -> tuple[KeplerOrbit, KeplerOrbit]:
        """The origin's and the target's orbits of their elements at ``t_days`` (default: the
        guess's departure): a planet's mean orbit at the date, an asteroid's two-body orbit
        (:meth:`~esail_ocp.missions.ephemeris.Ephemeris.orbit_at`)."""
        t = self.depart_days + TU_DAYS * self.departure_offset_guess() if t_days is None else t_days
        return self.origin.orbit_at(t), self.target.orbit_at(t)

    def orbit_transfer(self) -> OrbitTransfer:
        """The orbit-to-orbit problem between the bodies' orbits (:meth:`orbits_at`) at the guess's departure,
        departing where the origin is then (the shape of :meth:`initial_guess`)."""
        origin, target = self.orbits_at()
        x0 = ephemeris_state(self.origin.vector(), self.depart_days + TU_DAYS * self.departure_offset_guess())
        return OrbitTransfer(
            target=target,
            departure=origin,
            departure_anomaly_deg=math.degrees(origin.anomaly_of(x0)),  # where the origin is
            state_model=CARTESIAN_3D,
        )

    def flight_time_estimate(self, sail) -> float:
        """Rough flight time (canonical): the orbit-to-orbit estimate between the bodies' orbits at the date (:meth:`orbits_at`)."""
        return self.orbit_transfer().flight_time_estimate(sail)

    def initial_guess(self, sail, n: int = 201):
        """A first guess: the orbit-to-orbit spiral (:meth:`OrbitTransfer.initial_guess`) from the
        origin's state at the guess's date towards the target's orbit; its phasing with the target
        is not matched (:func:`esail_ocp.direct.dated.solve_dated` picks dates where it nearly is)."""
        from esail_ocp.missions.guess import Guess

        guess = self.orbit_transfer().initial_guess(sail, n)
        x = np.asarray(guess.x, dtype=float)
        x[:, 0] = CARTESIAN_3D.from_cartesian(self.initial_state_cartesian())
        x_model = np.asarray(self.state_model.from_cartesian(x), dtype=float)
        u_model = self.state_model.from_orbital_frame(x_model, CARTESIAN_3D.to_orbital_frame(x, guess.u))
        if hasattr(self.state_model, "aligned"):
            x_model = self.state_model.aligned(x_model, self.initial_state())
        return Guess(tf=guess.tf, s=guess.s, x=x_model, u=u_model)

    def initial_state_cartesian(self) -> np.ndarray:
        """:meth:`initial_state` in Cartesian coordinates."""
        return np.asarray(self.state_model.to_cartesian(self.initial_state()), dtype=float)

    def swept_angle(self, x) -> float:
        """The angle [rad] swept about the Sun by the states ``x`` (the mission's state model)."""
        return float(np.asarray(self.state_model.polar_angle(np.asarray(x, dtype=float)))[-1])

    def to_dict(self) -> dict:
        """The mission's parameters and, once solved, its dates, JSON-ready."""
        out = {
            "mission": "body_transfer",
            "origin": self.origin.name,
            "target": self.target.name,
            "flyby": self.flyby,
            "depart": format_date(self.depart_days),
            "window_days": self.window_days,
            "launch_v_inf_km_s": self.launch_v_inf_km_s,
            "objective": self.objective,
            "state_model": self.state_model.shape_key(),
            "departure_date": self.departure_date() if self.solved_tf is not None else None,
            "arrival_date": self.arrival_date(),
        }
        if self.solved_v_inf is not None:
            out["launch_v_inf_used_km_s"] = float(np.linalg.norm(self.solved_v_inf)) * VU_M_S * 1e-3
        return out


def body_transfer(
    origin: str | Ephemeris,
    target: str | Ephemeris,
    depart: str | float,
    window_days: float = 0.0,
    **options,
) -> BodyTransfer:
    """A :class:`BodyTransfer` from names and an ISO date, e.g.
    ``body_transfer("earth", "mars", "2030-01-01", window_days=1095)``.

    Parameters
    ----------
    origin, target : str or Ephemeris
        Planets (``"earth"`` is the Earth-Moon barycentre) or asteroids of the shipped MPC
        catalogue by designation (:func:`esail_ocp.missions.ephemeris.body_ephemeris`).
    depart : str or float
        The departure date (ISO, TDB) or the window's start, or TDB days from J2000.
    window_days : float
        The window's length [days]; 0 fixes the date.
    **options
        The other fields of :class:`BodyTransfer`.

    Returns
    -------
    BodyTransfer
        The mission, its bodies' ephemerides found by :func:`esail_ocp.missions.ephemeris.body_ephemeris`.

    Examples
    --------
    >>> from esail_ocp import body_transfer, format_date
    >>> mission = body_transfer("earth", "mars", "2030-01-01", window_days=1095, flyby=True)
    >>> mission.origin.name, mission.target.name, mission.flyby
    ('Earth-Moon barycentre', 'Mars', True)
    >>> format_date(mission.depart_days + mission.window_days)  # the window's end
    '2032-12-31T00:00:00'
    """
    bodies = [b if isinstance(b, Ephemeris) else body_ephemeris(b) for b in (origin, target)]
    days = parse_date(depart, "depart") if isinstance(depart, str) else _validate.finite("depart", depart)
    return BodyTransfer(bodies[0], bodies[1], days, window_days, **options)


def check_step(name: str, step_days, window_days: float) -> float:
    """The step of a scan of a window of ``window_days``, checked before any solve: finite, in
    [:data:`MIN_STEP_DAYS`, window]; ``ValueError`` naming ``name`` otherwise.

    Examples
    --------
    >>> from esail_ocp.missions.dated import check_step
    >>> check_step("step_days", 10, 100.0)
    10.0
    >>> check_step("step_days", 0, 100.0)
    Traceback (most recent call last):
    ...
    ValueError: step_days = 0 is out of range: must be in [0.1, 100]
    """
    return _validate.in_range(name, step_days, MIN_STEP_DAYS, window_days)
