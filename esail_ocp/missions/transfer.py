"""Minimum-time transfers between two Keplerian orbits in three dimensions.

The mission of docs/method.md, section 16: depart from one orbit (by default the 1 AU circle in
the ecliptic, as in the papers), arrive on another, both given by classical elements
(:class:`esail_ocp.missions.orbits.KeplerOrbit`), posed in the cylindrical state model
(:mod:`esail_ocp.models.cylindrical3d`) or, for near-polar orbits or when asked, the Cartesian one
(:mod:`esail_ocp.models.cartesian3d`); the orbits' conditions are written on the Cartesian state,
which the cylindrical model converts to. Each anomaly is free or fixed:

- a free departure anomaly is one more decision variable of the direct problem, x(0) =
  x_dep(f0), and one more unknown of the shooting, with the transversality condition
  lambda(0) . dx_dep/df0 = 0;
- arrival with the anomaly free is the five conditions h = h_target, e . P = e, e . Q = 0
  (:func:`esail_ocp.missions.orbits.arrival_residuals_on`); with it fixed, the six components
  of the target's state there.

Besides a rendezvous with the target orbit, a mission may ask only for its plane (h . P =
h . Q = 0) or only for an inclination (h_z = |h| cos i). The numbers of the departure and the
target enter a built problem as parameters (:meth:`OrbitTransfer.departure_vector`,
:meth:`OrbitTransfer.target_vector`), so a sweep over the target's inclination builds it once.

The mission knows nothing about the transcription or the solver.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from esail_ocp import _validate
from esail_ocp.constants import AU_M, VU_M_S
from esail_ocp.missions.base import MissionBase
from esail_ocp.missions.ends import FixedDeparture, OrbitDeparture
from esail_ocp.missions.first_guess import full_thrust
from esail_ocp.missions.guess import Guess
from esail_ocp.missions.orbits import KeplerOrbit, arrival_residuals_on, plane_residuals_on, state_on
from esail_ocp.missions.rendezvous import Rendezvous
from esail_ocp.missions.starts import START_MAX_ITER
from esail_ocp.models.cartesian3d import CARTESIAN_3D, local_frame
from esail_ocp.models.cylindrical3d import CYLINDRICAL_3D

#: What the arrival asks for: the target orbit, only its plane, or only an inclination.
ARRIVALS = ("orbit", "plane", "inclination")
#: Departure longitudes [deg] from the target's ascending node tried by default
#: (:func:`esail_ocp.direct.transfer.solve_transfer`).
DEFAULT_DEPARTURE_LONGITUDES_DEG = tuple(float(k) for k in range(0, 360, 30))

#: The 1 AU circle in the ecliptic: the papers' departure (a C3 = 0 Earth escape).
ONE_AU_CIRCLE = KeplerOrbit(1.0, 0.0, 0.0, 0.0, 0.0, "1 AU circle")


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation matrix about the unit ``axis`` by ``angle`` [rad]."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


#: The state models an orbit transfer can be posed in.
STATE_MODELS = (CARTESIAN_3D, CYLINDRICAL_3D)
#: An orbit inclined by more than this [deg] from the ecliptic (and less than 180 minus it) is
#: near-polar: it passes within R cos(i) of the cylindrical model's axis, and a transfer to or from
#: it is posed in the Cartesian model by default.
NEAR_POLAR_DEG = 60.0


@dataclass(frozen=True)
class OrbitTransfer(MissionBase):
    """Minimum-time transfer from a departure orbit to a target orbit (module docstring).

    Parameters
    ----------
    target : KeplerOrbit
        The orbit to arrive on (its plane, with ``arrival="plane"``).
    departure : KeplerOrbit
        The orbit departed from; the 1 AU circle in the ecliptic by default.
    departure_anomaly_deg : float or None
        The departure's true anomaly [deg], or None (default) for a free one.
    arrival_anomaly_deg : float or None
        The arrival's true anomaly on the target [deg], or None (default) for a free one; only
        with ``arrival="orbit"``.
    arrival : str
        ``"orbit"`` (rendezvous with the target orbit), ``"plane"`` (reach its plane, any orbit
        in it) or ``"inclination"`` (reach ``inclination_deg``, any node and orbit).
    inclination_deg : float or None
        With ``arrival="inclination"``: the inclination to reach [deg], in [0, 180].
    departure_longitude_deg : float
        Where a free departure anomaly starts (the first guess), and the departure point of a
        fixed one is not taken from it: the angle [deg] in the departure plane from the target's
        ascending node on it (:meth:`departure_anomaly_at`).
    start_longitudes_deg : sequence of float, optional
        The departure longitudes [deg] from the target's ascending node that :func:`esail_ocp.solve`
        starts from when the departure anomaly is free (:class:`LongitudeStart`); by default
        :data:`DEFAULT_DEPARTURE_LONGITUDES_DEG`.
    state_model : CartesianState3D or CylindricalState3D, optional
        The coordinates the problem is posed in: :data:`esail_ocp.models.cylindrical3d.CYLINDRICAL_3D`
        (the planar polar model's conditioning: about half the Cartesian model's IPOPT iterations,
        docs/method.md, section 18) or :data:`esail_ocp.models.cartesian3d.CARTESIAN_3D`. By
        default the cylindrical one, unless an orbit of the problem is near-polar (inclined by
        between :data:`NEAR_POLAR_DEG` and 180 deg minus it: the cylindrical model is singular on
        its axis, which such an orbit passes close to, and is refused there): then the Cartesian one.

    Examples
    --------
    To Mars's J2000 mean orbit from the 1 AU circle, the departure point free:

    >>> from esail_ocp import OrbitTransfer
    >>> from esail_ocp.missions import planet
    >>> mission = OrbitTransfer(planet("mars"))
    >>> mission.departure.a_au, mission.free_departure
    (1.0, True)

    ``esail_ocp.solve(mission, sail)`` solves it from several departure longitudes.
    """

    target: KeplerOrbit
    departure: KeplerOrbit = ONE_AU_CIRCLE
    departure_anomaly_deg: float | None = None
    arrival_anomaly_deg: float | None = None
    arrival: str = "orbit"
    inclination_deg: float | None = None
    departure_longitude_deg: float = 0.0
    start_longitudes_deg: tuple | None = None
    state_model: object = None
    _reference: float = field(init=False, repr=False, compare=False, default=0.0)

    def __post_init__(self) -> None:
        for name in ("target", "departure"):
            if not isinstance(getattr(self, name), KeplerOrbit):
                raise ValueError(f"{name} = {getattr(self, name)!r} is out of range: must be a KeplerOrbit")
        if self.arrival not in ARRIVALS:
            raise ValueError(f"arrival = {self.arrival!r} is out of range: must be one of {list(ARRIVALS)}")
        for name in ("departure_anomaly_deg", "arrival_anomaly_deg"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, _validate.finite(name, value, "a finite angle in degrees, or None (free)"))
        object.__setattr__(
            self, "departure_longitude_deg", _validate.finite("departure_longitude_deg", self.departure_longitude_deg)
        )
        if self.start_longitudes_deg is not None:
            starts = self.start_longitudes_deg
            if np.ndim(starts) != 1 or np.size(starts) == 0:
                raise ValueError(f"start_longitudes_deg = {starts!r} is out of range: must be a sequence of at least one angle")
            valid = "finite angles in degrees"
            object.__setattr__(
                self, "start_longitudes_deg", tuple(_validate.finite("start_longitudes_deg", v, valid) for v in starts)
            )
        if self.arrival_anomaly_deg is not None and self.arrival != "orbit":
            raise ValueError(
                f"arrival_anomaly_deg = {self.arrival_anomaly_deg!r} is out of range with arrival = {self.arrival!r}: "
                "an arrival anomaly is fixed only on the target orbit (arrival = 'orbit')"
            )
        if self.arrival == "inclination":
            if self.inclination_deg is None:
                raise ValueError("inclination_deg = None is out of range with arrival = 'inclination': must be in (0, 180)")
            # At 0 and 180 deg the condition h_z = |h| cos i has a zero gradient at its solutions
            # (h along the z axis), so LICQ fails: that plane is arrival = 'plane' with an ecliptic target.
            valid = _validate.in_range("inclination_deg", self.inclination_deg, 0.0, 180.0, low_open=True, high_open=True)
            object.__setattr__(self, "inclination_deg", valid)
        elif self.inclination_deg is not None:
            raise ValueError(
                f"inclination_deg = {self.inclination_deg!r} is out of range with arrival = {self.arrival!r}: "
                "it is the target only with arrival = 'inclination'"
            )
        if self.state_model is None:
            object.__setattr__(self, "state_model", self._default_state_model())
        if self.state_model not in STATE_MODELS:
            raise ValueError(
                f"state_model = {self.state_model!r} is out of range: must be one of the 3D models "
                f"{[m.shape_key() for m in STATE_MODELS]}"
            )
        if self.state_model is CYLINDRICAL_3D and self._default_state_model() is not CYLINDRICAL_3D:
            raise ValueError(
                f"state_model = {self.state_model.shape_key()!r} is out of range for an orbit inclined by "
                f"{NEAR_POLAR_DEG:g} to {180 - NEAR_POLAR_DEG:g} deg: the cylindrical model is singular on its "
                "axis, which such an orbit passes close to; use the Cartesian model (CARTESIAN_3D)"
            )
        self._refuse_no_transfer()
        object.__setattr__(self, "_reference", self._node_angle())

    def _default_state_model(self):
        """Cylindrical unless an orbit of the problem is near-polar (class docstring)."""
        inclinations = [self.departure.i_deg, self.target.i_deg]
        if self.inclination_deg is not None:
            inclinations.append(self.inclination_deg)
        near_polar = any(abs(90.0 - i) < 90.0 - NEAR_POLAR_DEG for i in inclinations)
        return CARTESIAN_3D if near_polar else CYLINDRICAL_3D

    def _refuse_no_transfer(self) -> None:
        """``ValueError`` where the arrival conditions can hold at the departure (no time to fly)."""
        w0, wt = self.departure.axes()[2], self.target.axes()[2]
        if self.arrival == "plane" and np.linalg.norm(np.cross(w0, wt)) < 1e-12:
            raise ValueError(f"target = {self.target!r} is out of range with arrival = 'plane': it is the departure's plane")
        if self.arrival == "inclination" and abs(self.departure.i_deg - self.inclination_deg) < 1e-9:
            raise ValueError(
                f"inclination_deg = {self.inclination_deg!r} is out of range: it is the departure orbit's inclination"
            )
        if self.arrival != "orbit":
            return
        same = max(abs(float(r)) for r in arrival_residuals_on(self.target.vector(), self.departure.state(0.0))) < 1e-12
        both_fixed = self.departure_anomaly_deg is not None and self.arrival_anomaly_deg is not None
        if same and not (both_fixed and (self.departure_anomaly_deg - self.arrival_anomaly_deg) % 360.0 > 1e-9):
            raise ValueError(
                f"target = {self.target!r} is out of range: it is the departure orbit (a transfer to it takes no time; "
                "a phasing along it needs both anomalies fixed and different)"
            )

    def _departure_symmetric(self) -> bool:
        """Whether the problem does not change when the departure point moves along its orbit: a
        circular departure with an arrival that does not depend on where it is reached in the
        departure's own frame (an inclination only; a circle in the departure's plane, its anomaly
        free). The departure anomaly is then no decision (and the shooting Jacobian would be
        singular in it), so it stays where the first guess puts it."""
        if self.departure.e >= 1e-12 or self.departure_anomaly_deg is not None:
            return False
        if self.arrival == "inclination":
            return True
        coplanar = np.linalg.norm(np.cross(self.departure.axes()[2], self.target.axes()[2])) < 1e-12
        return self.arrival == "orbit" and self.arrival_anomaly_deg is None and self.target.e < 1e-12 and coplanar

    # -- geometry -----------------------------------------------------------------------------

    def _target_normal(self) -> np.ndarray:
        """The orbit normal the arrival aims at (for ``"inclination"``: tilted from the departure's
        normal about its node line, or about the x axis for a departure in the ecliptic)."""
        if self.arrival != "inclination":
            return self.target.axes()[2]
        w0 = self.departure.axes()[2]
        node = np.array([-w0[1], w0[0], 0.0])
        node = node / np.linalg.norm(node) if np.linalg.norm(node) > 1e-12 else np.array([1.0, 0.0, 0.0])
        i, k = math.radians(self.inclination_deg), np.array([0.0, 0.0, 1.0])
        return math.cos(i) * k + math.sin(i) * np.cross(node, k)  # the normal of node line `node`, inclination i

    def _node_angle(self) -> float:
        """The angle [rad] in the departure plane from its P axis to the target's ascending node on
        it (W_dep x W_target); the target's own node line, projected, where the planes are parallel."""
        p0, q0, w0 = self.departure.axes()
        line = np.cross(w0, self._target_normal())
        if np.linalg.norm(line) < 1e-9:
            node = math.radians(self.target.node_deg)
            line = np.array([math.cos(node), math.sin(node), 0.0])
            line = line - (line @ w0) * w0
            if np.linalg.norm(line) < 1e-9:
                line = p0
        return math.atan2(float(line @ q0), float(line @ p0))

    def departure_anomaly_at(self, longitude_deg: float) -> float:
        """The departure's true anomaly [rad] at ``longitude_deg`` from the target's node."""
        return self._reference + math.radians(longitude_deg)

    def departure_longitude_of(self, anomaly_rad: float) -> float:
        """The longitude [deg] from the target's node, in [0, 360), of a departure anomaly."""
        return math.degrees(anomaly_rad - self._reference) % 360.0

    @property
    def free_departure(self) -> bool:
        """Whether the departure anomaly is a decision variable: not when it is given, nor when the
        problem is symmetric in it (:meth:`_departure_symmetric`; the first guess's is then kept)."""
        return self.departure_anomaly_deg is None and not self._departure_symmetric()

    def departure_anomaly_guess(self) -> float:
        """The departure anomaly [rad] of the first guess (the fixed one, or the start of a free one)."""
        if self.departure_anomaly_deg is not None:
            return math.radians(self.departure_anomaly_deg)
        return self.departure_anomaly_at(self.departure_longitude_deg)

    def with_departure_longitude(self, longitude_deg: float) -> "OrbitTransfer":
        """This mission with a free departure anomaly started at ``longitude_deg``."""
        return replace(self, departure_anomaly_deg=None, departure_longitude_deg=longitude_deg)

    def fixed_at_longitude(self, longitude_deg: float) -> "OrbitTransfer":
        """This mission with its departure anomaly fixed at ``longitude_deg`` from the target's node."""
        anomaly_deg = math.degrees(self.departure_anomaly_at(longitude_deg))
        return replace(self, departure_anomaly_deg=anomaly_deg, departure_longitude_deg=longitude_deg)

    # -- the mission interface ----------------------------------------------------------------

    def starts(self, sail, reference=None) -> list:
        """Where :func:`esail_ocp.solve` starts: with the departure anomaly free, at each of
        :attr:`start_longitudes_deg` (held, then released: :class:`LongitudeStart`); with it fixed,
        the mission's own first guess.

        Parameters
        ----------
        sail
            The propulsion model.
        reference : Solution, optional
            Unused (an orbit transfer needs none).

        Returns
        -------
        list
            The starts.
        """
        if not self.free_departure:
            return super().starts(sail)
        longitudes = self.start_longitudes_deg or DEFAULT_DEPARTURE_LONGITUDES_DEG
        return [LongitudeStart(self, longitude) for longitude in longitudes]

    def ends(self) -> FixedDeparture:
        """The departure orbit with its anomaly free (:class:`~esail_ocp.missions.ends.OrbitDeparture`)
        where :attr:`free_departure`, else x(0) given."""
        return OrbitDeparture(self) if self.free_departure else FixedDeparture(self)

    @property
    def name(self) -> str:
        """Short description, e.g. ``"transfer 1 AU circle -> mars"``."""
        target = self.target.name or f"a={self.target.a_au:g} AU e={self.target.e:g} i={self.target.i_deg:g} deg"
        what = (
            f" (i = {self.inclination_deg:g} deg)"
            if self.arrival == "inclination"
            else {"orbit": "", "plane": " (plane)"}[self.arrival]
        )
        return f"transfer {self.departure.name or 'orbit'} -> {target}{what}"

    def shape_key(self) -> str:
        """What a built direct problem bakes in besides the numbers: which anomalies are free and
        which arrival is asked for (the orbits' numbers are parameters)."""
        return f"arrival={self.arrival} departure_free={self.free_departure} arrival_free={self.arrival_anomaly_deg is None}"

    def check_sail(self, sail) -> None:
        """``ValueError`` for radial thrust only: it conserves the angular momentum's direction,
        so no plane or orbit other than a coplanar one of the same momentum is reachable."""
        if sail.alpha_max_deg <= 0.0:
            raise ValueError(
                f"alpha_max_deg = {sail.alpha_max_deg!r} is out of range for an orbit transfer: must be > 0 "
                "(radial thrust conserves the angular momentum)"
            )

    @property
    def radius_floor_au(self) -> float:
        """Lower bound on ``|r|`` imposed by the direct solver: a guard against r = 0, never active."""
        perihelia = [o.a_au * (1.0 - o.e) for o in (self.departure, self.target)]
        return 0.1 * min(perihelia)

    def departure_vector(self) -> np.ndarray:
        """The departure orbit's numbers (p, e, P, Q) (:meth:`KeplerOrbit.vector`), then the
        longitude [rad] of the first guess's departure point: the cylindrical model's theta(0) is
        kept within half a turn of it (:meth:`CylindricalState3D.from_cartesian`)."""
        x0 = self.departure.state(self.departure_anomaly_guess())
        return np.append(self.departure.vector(), math.atan2(x0[1], x0[0]))

    def departure_state(self, anomaly, departure=None):
        """x(0) on the departure orbit at true anomaly ``anomaly`` [rad]; numbers or CasADi symbols
        (``departure``: symbols in place of :meth:`departure_vector`)."""
        vector = self.departure_vector() if departure is None else departure
        return self.state_model.from_cartesian(state_on(vector[0:8], anomaly), theta_ref=vector[8])

    def initial_state(self) -> np.ndarray:
        """The state at the guess's (or the fixed) departure anomaly, canonical."""
        return self.departure_state(self.departure_anomaly_guess())

    def departure_anomaly_of(self, x0) -> float:
        """The departure anomaly [rad] of a departure state ``x0`` (on the departure orbit)."""
        return self.departure.anomaly_of(self.state_model.to_cartesian(np.asarray(x0, dtype=float)))

    def target_vector(self) -> np.ndarray:
        """The numbers of the terminal conditions: the target's (p, e, P, Q), then the arrival
        anomaly [rad] (fixed arrival) or cos(inclination) (``"inclination"``)."""
        if self.arrival == "inclination":
            return np.array([math.cos(math.radians(self.inclination_deg))])
        vector = self.target.vector()
        if self.arrival_anomaly_deg is not None:
            return np.concatenate([vector, [math.radians(self.arrival_anomaly_deg)]])
        return vector

    def terminal_constraints(self, xf, target=None) -> list:
        """Terminal conditions psi(x(tf)) = 0 (module docstring).

        Parameters
        ----------
        xf : ndarray (6,) or CasADi column (6,)
            Final state in the mission's state model, canonical.
        target : CasADi column, optional
            Symbols in place of :meth:`target_vector` (a built problem's parameter).

        Returns
        -------
        list: 5 (orbit, anomaly free), 6 (orbit, anomaly fixed), 2 (plane) or 1 (inclination)
        """
        vector = self.target_vector() if target is None else target
        xf = self.state_model.to_cartesian(xf)
        if self.arrival == "inclination":
            h = [xf[1] * xf[5] - xf[2] * xf[4], xf[2] * xf[3] - xf[0] * xf[5], xf[0] * xf[4] - xf[1] * xf[3]]
            h_norm = (h[0] ** 2 + h[1] ** 2 + h[2] ** 2) ** 0.5
            return [h[2] - h_norm * vector[0]]
        if self.arrival == "plane":
            return plane_residuals_on(vector, xf)
        if self.arrival_anomaly_deg is not None:
            goal = state_on(vector[0:8], vector[8])
            return [xf[k] - goal[k] for k in range(6)]
        return arrival_residuals_on(vector, xf)

    def terminal_miss(self, xf) -> tuple[float, float]:
        """How far the state ``xf`` (canonical) is from what the arrival asks for.

        Returns
        -------
        (position_error_km, velocity_error_m_s) : tuple of float
            On the target orbit: the distance and speed difference to its point in the direction
            of ``xf``'s position (at the fixed anomaly, if one is given); for the plane: the
            position's and the velocity's out-of-plane components; for an inclination: 0 and the
            speed times the inclination's error.
        """
        xf = np.asarray(self.state_model.to_cartesian(np.asarray(xf, dtype=float)), dtype=float)
        if self.arrival == "plane":
            w = self.target.axes()[2]
            return abs(float(xf[:3] @ w)) * AU_M * 1e-3, abs(float(xf[3:] @ w)) * VU_M_S
        if self.arrival == "inclination":
            h = np.cross(xf[:3], xf[3:])
            i = math.atan2(math.hypot(h[0], h[1]), h[2])
            return 0.0, float(np.linalg.norm(xf[3:])) * abs(i - math.radians(self.inclination_deg)) * VU_M_S
        f = math.radians(self.arrival_anomaly_deg) if self.arrival_anomaly_deg is not None else self.target.anomaly_of(xf)
        goal = self.target.state(f)
        return float(np.linalg.norm(xf[:3] - goal[:3])) * AU_M * 1e-3, float(np.linalg.norm(xf[3:] - goal[3:])) * VU_M_S

    def _plane_change(self) -> float:
        """The angle [rad] between the departure's and the target's orbit normals."""
        w0, wt = self.departure.axes()[2], self._target_normal()
        return math.atan2(float(np.linalg.norm(np.cross(w0, wt))), float(w0 @ wt))

    def _target_radius(self) -> float:
        return self.target.a_au if self.arrival == "orbit" else float(np.linalg.norm(self.initial_state()[:3]))

    def flight_time_estimate(self, sail) -> float:
        """Rough flight time (canonical) used to scale the problem and seed the guess.

        The planar estimate of :meth:`Rendezvous.flight_time_estimate` between the departure's and
        the target's radii, combined in quadrature with the time to turn the orbit plane by the
        angle between the normals at the mean circular speed with the normal component
        a sin(alpha_max) over the (pi / 2) of Edelbaum's averaged plane change. Only a scale.
        """
        r0 = float(np.linalg.norm(self.initial_state()[:3]))
        rf = self._target_radius()
        t_planar = Rendezvous(rf_au=rf, r0_au=r0).flight_time_estimate(sail) if abs(rf - r0) > 1e-6 * r0 else 0.0
        r_mean = 0.5 * (r0 + rf)
        a_normal = sail.acceleration(r_mean) * max(sail.transverse_fraction(), math.sin(math.radians(2.0)))
        t_plane = 0.5 * math.pi * math.sqrt(1.0 / r_mean) * self._plane_change() / a_normal
        return max(math.hypot(t_planar, t_plane), 0.05)

    def initial_guess(self, sail, n: int = 201) -> Guess:
        """A first guess: a spiral whose radius follows a smoothstep from the departure's to the
        target's and whose plane turns at a constant rate from the departure's to the target's,
        at the local circular speed, thrust at the cone's edge split between the along-track and
        the normal direction as the radius and the plane must change."""
        tf = self.flight_time_estimate(sail)
        x0 = self.departure.state(self.departure_anomaly_guess())  # Cartesian; converted at the end
        r0_vec, v0 = x0[:3], x0[3:]
        r0 = float(np.linalg.norm(r0_vec))
        rf = self._target_radius()
        s = np.linspace(0.0, 1.0, n)
        blend = 3.0 * s**2 - 2.0 * s**3
        r = r0 + (rf - r0) * blend
        v_r = (rf - r0) * (6.0 * s - 6.0 * s**2) / tf
        rate = np.sqrt(1.0 / r**3)
        theta = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(s) * tf)])
        w0 = _unit(np.cross(r0_vec, v0))
        e1 = r0_vec / r0
        e2 = np.cross(w0, e1)
        wt = self._target_normal()
        axis = np.cross(w0, wt)
        turn = self._plane_change()
        axis = axis / np.linalg.norm(axis) if np.linalg.norm(axis) > 1e-12 else np.array([0.0, 0.0, 1.0])
        x = np.empty((6, n))
        for k in range(n):
            rot = _rotation(axis, turn * s[k])
            radial = rot @ (math.cos(theta[k]) * e1 + math.sin(theta[k]) * e2)
            along = rot @ (-math.sin(theta[k]) * e1 + math.cos(theta[k]) * e2)
            x[:3, k] = r[k] * radial
            x[3:, k] = v_r[k] * radial + r[k] * rate[k] * along
        x[:, 0] = x0
        # Thrust on the cone's edge; its transverse part split between along-track (radius) and
        # normal (plane) in proportion to the speed changes each needs.
        dv_radius = abs(1.0 / math.sqrt(r0) - 1.0 / math.sqrt(rf))
        dv_plane = 0.5 * math.pi * math.sqrt(2.0 / (r0 + rf)) * turn
        _, t_hat, n_hat = local_frame(x)
        t_hat, n_hat = np.array(t_hat), np.array(n_hat)
        # dh/dt = r x a: a normal thrust a_n n_hat turns h by -a_n |r| t_hat, so a_n ~ -t_hat . (axis x W)
        turning = np.cross(axis, n_hat.T).T
        normal_sign = -np.sign(np.sum(t_hat * turning, axis=0))
        along_part = math.copysign(dv_radius, rf - r0) if dv_radius > 0 else 0.0
        transverse = np.vstack([np.full(n, along_part), normal_sign * dv_plane])
        norm = np.linalg.norm(transverse, axis=0)
        transverse = np.where(norm > 0, transverse / np.where(norm > 0, norm, 1.0), np.array([[1.0], [0.0]]))
        angle = sail.guess_angle()
        edge = full_thrust(sail, angle)  # (cos, sin) for the cone model; shorter for the attitude model
        u = np.vstack([np.full(n, edge[0]), edge[1] * transverse])
        x_model = np.asarray(self.state_model.from_cartesian(x), dtype=float)
        return Guess(tf=tf, s=s, x=x_model, u=self.state_model.from_orbital_frame(x_model, u))

    def to_dict(self) -> dict:
        """The mission's parameters, JSON-ready."""

        def elements(o: KeplerOrbit) -> dict:
            return {"name": o.name, "a_au": o.a_au, "e": o.e, "i_deg": o.i_deg, "node_deg": o.node_deg, "argp_deg": o.argp_deg}

        return {
            "mission": "transfer",
            "departure": elements(self.departure),
            "target": elements(self.target),
            "arrival": self.arrival,
            "inclination_deg": self.inclination_deg,
            "departure_anomaly_deg": self.departure_anomaly_deg,
            "arrival_anomaly_deg": self.arrival_anomaly_deg,
            "first_guess_longitude_deg": self.departure_longitude_deg,
            "state_model": self.state_model.shape_key(),
        }


@dataclass(frozen=True)
class LongitudeStart:
    """An orbit transfer started at a departure longitude: held there, then released.

    Parameters
    ----------
    transfer : OrbitTransfer
        The transfer, its departure anomaly free.
    longitude_deg : float
        The start's departure longitude from the target's ascending node [deg].
    """

    transfer: object
    longitude_deg: float
    max_iter: int | None = START_MAX_ITER
    retries: bool = False

    @property
    def start(self) -> float:
        """The start's longitude [deg]."""
        return self.longitude_deg

    def first(self) -> tuple:
        """The transfer with its departure held at the longitude, from its own first guess."""
        return self.transfer.fixed_at_longitude(self.longitude_deg), None

    def release(self, held) -> tuple:
        """The departure anomaly released from the held solution (or, where it failed, from the
        mission's first guess)."""
        return self.transfer.with_departure_longitude(self.longitude_deg), held if held.success else None

    def found(self, solution) -> float:
        """The departure longitude [deg, 0-360) the start converged to."""
        mission = solution.mission
        return mission.departure_longitude_of(mission.departure_anomaly_of(solution.x[:, 0]))
