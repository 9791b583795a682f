"""The second and third papers' missions: minimum time from a parking orbit.

Mengali, Quarta & Janhunen 2012 (with Aliasi for the nodal flyby): the sail is switched on at a
point of a Keplerian parking orbit (:class:`esail_ocp.analytic.radial.ParkingOrbit`) and flies
to one scalar terminal condition psi(x(tf)) = 0 (an energy, a distance, a period) or, for the
nodal flyby, to a distance with an energy, the final polar angle free. A mission knows where the
trajectory starts, which terminal conditions it must meet, and how to draw a first guess of the
trajectory for a given sail (:mod:`esail_ocp.missions.first_guess`). It knows nothing about the
transcription or the solver; the direct solver (:mod:`esail_ocp.direct`) poses it as a
minimum-time problem. The first paper's rendezvous is :mod:`esail_ocp.missions.rendezvous`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from esail_ocp import _validate
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.radial import distance as radial_distance
from esail_ocp.analytic.radial import escape as radial_escape
from esail_ocp.analytic.radial import parse_ratio, ratio_label
from esail_ocp.analytic.radial import resonance as radial_resonance
from esail_ocp.analytic.well import V_INF_MAX_KM_S, tangency
from esail_ocp.constants import AU_M, TU_DAYS, VU_M_S
from esail_ocp.missions.base import MissionBase
from esail_ocp.missions.first_guess import MAX_GUESS_TU, assemble, fly, full_thrust
from esail_ocp.missions.guess import Guess, Unreachable
from esail_ocp.missions.starts import GuessStart
from esail_ocp.models.esail import Sail
from esail_ocp.models.polar import PLANAR_POLAR, PolarState


def _energy(x):
    """Specific orbital energy (canonical) of the state ``x`` (numpy or CasADi)."""
    return 0.5 * (x[2] ** 2 + x[3] ** 2) - 1.0 / x[0]


@dataclass(frozen=True)
class _ParkingOrbitMission(MissionBase):
    """Common part of the minimum-time missions that start from a parking orbit.

    The thrust is switched on at the orbit's ``theta0_deg``; the final polar angle is free. The
    terminal condition is one scalar psi(x(tf)) = 0 (:meth:`terminal_constraints`).
    """

    theta_free: ClassVar[bool] = True
    #: The state the mission is posed in (:mod:`esail_ocp.models.state_model`).
    state_model: ClassVar[PolarState] = PLANAR_POLAR

    def initial_state(self) -> np.ndarray:
        """State at switch-on, Mengali et al. 2012, Eq. (6), canonical."""
        return self.orbit.state()

    def check_sail(self, sail: Sail) -> None:
        """Every cone, alpha_max = 0 included, is accepted; reachability is decided by the guess."""

    @property
    def r0_au(self) -> float:
        return self.orbit.r0_au

    @property
    def radius_floor_au(self) -> float:
        return 0.1 * min(self.orbit.r0_au, self._target_radius())

    def _target_radius(self) -> float:
        return self.orbit.r0_au

    def _steering_sign(self) -> float:
        """+1: prograde circumferential thrust (raise the energy); -1: retrograde."""
        return 1.0

    def flight_time_estimate(self, sail: Sail) -> float:
        return self.initial_guess(sail).tf

    def initial_guess(self, sail: Sail, n: int = 201) -> Guess:
        """Fly full thrust at the cone edge (a solar sail: at its angle of largest circumferential
        thrust), prograde, or retrograde to fall inwards, until psi = 0, integrating the package's
        dynamics; with a radial-only sail and an inward
        target, thrust until the energy of an orbit through the target, then coast.

        Raises
        ------
        Unreachable
            If that flight never meets the target within ``MAX_GUESS_TU``.
        """
        x0 = self.initial_state()
        alpha = self._steering_sign() * sail.guess_angle()  # the cone edge for an E-sail
        u_thrust = full_thrust(sail, alpha)
        psi = lambda x: float(self.terminal_constraints(x)[0])  # noqa: E731
        two_phase = sail.alpha_max == 0.0 and self._steering_sign() < 0 and self._psi_is_radius
        if two_phase:
            h = x0[0] * x0[3]
            R = self._target_radius()
            e_R = 0.5 * h * h / R**2 - 1.0 / R
            if R <= 0.5 * h * h:
                raise Unreachable(
                    f"unreachable: with radial thrust the angular momentum is kept, and no coast orbit of the "
                    f"parking orbit's semilatus rectum {h * h:g} AU reaches {R:g} AU (at most half of it, Mengali et al. 2012, Eq. (30))"
                )
            e_jet = e_R + 0.1 * (0.0 - e_R)
            first = lambda x: _energy(x) - e_jet  # noqa: E731
        else:
            first = psi
        steer = sail.guess_steering(u_thrust, self._steering_sign())
        t1, sol1 = fly(x0, steer, sail, first, MAX_GUESS_TU)
        if t1 is None:
            raise Unreachable(self._unreachable_reason(sail, u_thrust))
        arcs = [(t1, sol1, steer)]
        if two_phase:
            t2, sol2 = fly(sol1(t1), np.zeros(2), sail, psi, MAX_GUESS_TU)
            if t2 is None:
                raise Unreachable(self._unreachable_reason(sail, u_thrust))
            arcs.append((t2, sol2, np.zeros(2)))
        return assemble(arcs, n)

    def dive_guess(self, sail: Sail, perihelion_au: float, n: int = 201) -> Guess:
        """A first guess that falls towards the Sun before it climbs: full thrust at the cone edge
        retrograde until the osculating perihelion is ``perihelion_au``, a coast to the next
        perihelion passage (a whole revolution later if the dive ends past it), then full thrust
        prograde until psi = 0.

        The thrust grows as (1 AU / r)^kappa, so a pass close to the Sun can pay for the dive:
        steered escape has local optima, and the prograde spiral of :meth:`initial_guess` is one
        of them (docs/method.md, section 20). ``solve(mission, sail, guess=mission.dive_guess(sail,
        0.5))`` starts from this one.

        Parameters
        ----------
        sail : Sail
            A sail that can steer (alpha_max > 0).
        perihelion_au : float
            The dive's perihelion [AU], above the mission's radius floor and the Sun's radius
            (:data:`esail_ocp._validate.PERIHELION_FLOOR_AU`), below the parking orbit's perihelion.
        n : int
            Samples of the guess.

        Returns
        -------
        Guess
            The flown trajectory and its controls on ``n`` samples.

        Raises
        ------
        ValueError
            For a sail that cannot steer, or a perihelion out of range.
        Unreachable
            If the dive or the climb never ends within ``MAX_GUESS_TU``.
        """
        if sail.alpha_max <= 0.0:
            raise ValueError(
                f"sail.alpha_max_deg = {sail.alpha_max_deg!r} is out of range for a dive: must be > 0 (retrograde thrust)"
            )
        x0 = self.initial_state()
        start = _perihelion(x0)
        floor = max(self.radius_floor_au, _validate.PERIHELION_FLOOR_AU)  # never into the Sun
        rp = _validate.in_range("perihelion_au", perihelion_au, floor, start, low_open=True, high_open=True)
        angle = sail.guess_angle()
        retro = sail.guess_steering(full_thrust(sail, -angle), -1.0)
        pro = sail.guess_steering(full_thrust(sail, angle), 1.0)
        t1, sol1 = fly(x0, retro, sail, lambda x: _perihelion(x) - rp, MAX_GUESS_TU)
        if t1 is None:
            raise Unreachable(f"unreachable by the dive: retrograde thrust does not bring the perihelion to {rp:g} AU")
        # coast to the perihelion: v_r crossing zero upwards
        t2, sol2 = fly(sol1(t1), np.zeros(2), sail, lambda x: x[2], MAX_GUESS_TU, direction=1.0)
        if t2 is None:
            raise Unreachable(f"unreachable by the dive: no perihelion after the dive to {rp:g} AU")
        t3, sol3 = fly(sol2(t2), pro, sail, lambda x: float(self.terminal_constraints(x)[0]), MAX_GUESS_TU)
        if t3 is None:
            raise Unreachable(f"unreachable by the dive: the climb from {rp:g} AU does not reach the {self.name} target")
        return assemble([(t1, sol1, retro), (t2, sol2, np.zeros(2)), (t3, sol3, pro)], n)

    def _unreachable_reason(self, sail: Sail, u_thrust: np.ndarray) -> str:
        within = f"does not reach the {self.name} target within {MAX_GUESS_TU * TU_DAYS / 365.25:.0f} years"
        if callable(sail.guess_steering(u_thrust, self._steering_sign())):
            # a steered guess (a solar sail's): its failure says nothing about the optimum
            return (
                f"unreachable by the first guess: {sail.guess_steering_label(u_thrust)} {within}. This is a "
                "limit of the first guess, not a proof that the target cannot be reached"
            )
        text = f"unreachable: {sail.guess_steering_label(u_thrust)} {within}"
        if sail.alpha_max == 0.0 and sail.law is None:
            try:
                need = self._radial_analysis(sail.kappa)
            except ValueError:  # outside the closed form's range (e.g. kappa > 3, elliptic distance)
                need = None
            if need is not None and need.reachable:
                text += (
                    f"; with radial thrust the energy line of a0 = {sail.a0_mm_s2:g} mm/s^2 (beta = {sail.a0:.6g}) meets "
                    f"the potential well first: this target needs beta {'>=' if need.attained else '>'} {need.beta_min:.6g} ({need.a0_min_mm_s2:.6g} "
                    f"mm/s^2, beta* = {need.tangency.beta_star:.6g}; Mengali et al. 2012, case {need.case})"
                )
            else:
                tan = tangency(self.orbit, sail.kappa)
                text += f" with radial thrust (beta* = {tan.beta_star:.6g}, {tan.a0_star_mm_s2:.6g} mm/s^2; Mengali et al. 2012, section 3)"
        return text

    def _radial_analysis(self, kappa: float):
        """The closed-form minimum of this target with radial thrust (esail_ocp.analytic.radial)."""
        return radial_escape(self.orbit, kappa)

    def terminal_miss(self, xf) -> tuple[float, float]:
        """(radius error [km], velocity error [m/s]) of ``xf`` against the target condition.

        An energy condition is converted to the speed change |psi| / |v| that would meet it.
        """
        xf = np.asarray(xf, dtype=float)
        value = abs(float(self.terminal_constraints(xf)[0]))
        if self._psi_is_radius:
            return value * AU_M * 1e-3, 0.0
        return 0.0, value / math.hypot(xf[2], xf[3]) * VU_M_S


#: Perihelia [AU] of the dive starts of a steered escape (:meth:`EscapeMission.starts`): 0.7 AU
#: reaches the fast extremal from the 1 AU circle (docs/method.md, section 20; a dive to 0.3 AU
#: converged to slower solutions).
DIVE_PERIHELIA_AU = (0.7,)


@dataclass(frozen=True)
class EscapeMission(_ParkingOrbitMission):
    """Minimum-time escape from the Sun: reach the energy V_inf^2 / 2.

    Parameters
    ----------
    orbit : ParkingOrbit
        Where the sail is switched on.
    v_inf_km_s : float
        Hyperbolic excess speed, km/s, >= 0 (0: parabolic escape, Mengali et al. 2012, Eq. (24)).

    Examples
    --------
    Minimum-time escape with a steered sail, checked by the indirect solution:

    >>> from esail_ocp import EscapeMission, Sail, compare, solve, solve_indirect
    >>> direct = solve(EscapeMission(), Sail(a0_mm_s2=1.5, alpha_max_deg=20.0))
    >>> direct.status
    'optimal'
    >>> abs(compare(direct, solve_indirect(direct)).relative_difference_tf) < 1e-4  # docs/method.md, section 10
    True

    With radial thrust alone the smallest escape acceleration is in closed form
    (Mengali et al. 2012, Eq. (20), kappa = 1: beta* = 0.2036):

    >>> from esail_ocp.analytic import radial
    >>> round(radial.escape(kappa=1.0).beta_min, 4)
    0.2036
    """

    orbit: ParkingOrbit = ParkingOrbit()
    v_inf_km_s: float = 0.0
    _psi_is_radius: ClassVar[bool] = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "v_inf_km_s", _validate.in_range("v_inf_km_s", self.v_inf_km_s, 0.0, V_INF_MAX_KM_S))

    @property
    def name(self) -> str:
        return f"escape from {_orbit_label(self.orbit)} (V_inf = {self.v_inf_km_s:g} km/s)"

    def _radial_analysis(self, kappa: float):
        return radial_escape(self.orbit, kappa, self.v_inf_km_s)

    def starts(self, sail: Sail, reference=None) -> list:
        """Where :func:`esail_ocp.solve` starts: the prograde spiral (:meth:`initial_guess`) and,
        for a sail that can steer, the dive towards the Sun to each of :data:`DIVE_PERIHELIA_AU`
        that lies inside the parking orbit (:meth:`dive_guess`): steered escape has local optima,
        and the dive's is about twice as fast at 1 mm/s^2 (docs/method.md, section 20). A dive
        whose flight never escapes is not a start.

        Parameters
        ----------
        sail : Sail
            The propulsion model.
        reference : Solution, optional
            Unused (an escape needs none).

        Returns
        -------
        list
            The spiral's start first, then the dives'.
        """
        own = super().starts(sail)
        if sail.alpha_max <= 0.0:
            return own  # radial thrust cannot turn retrograde
        start = _perihelion(self.initial_state())
        dives = []
        floor = max(self.radius_floor_au, _validate.PERIHELION_FLOOR_AU)
        for rp in DIVE_PERIHELIA_AU:
            if not floor < rp < start:
                continue
            try:
                dives.append(GuessStart(f"dive to {rp:g} AU", self, self.dive_guess(sail, rp)))
            except Unreachable:
                continue
        return own + dives

    def target_vector(self) -> np.ndarray:
        """The number of the terminal condition: (V_inf^2 / 2,), canonical."""
        v = self.v_inf_km_s * 1e3 / VU_M_S
        return np.array([0.5 * v * v])

    def terminal_constraints(self, xf, target=None) -> list:
        """[E(xf) - V_inf^2 / 2] with E the specific orbital energy (canonical); ``target`` as
        :meth:`Rendezvous.terminal_constraints`."""
        energy = self.target_vector()[0] if target is None else target[0]
        return [_energy(xf) - energy]

    def to_dict(self) -> dict:
        return {"mission": "escape", **self.orbit.to_dict(), "v_inf_km_s": self.v_inf_km_s}


@dataclass(frozen=True)
class DistanceMission(_ParkingOrbitMission):
    """Minimum-time flight to the Sun distance R (any velocity on arrival).

    Parameters
    ----------
    distance_au : float
        Target distance R in AU, finite, at least the Sun's radius
        (:data:`esail_ocp._validate.PERIHELION_FLOOR_AU`), different from the switch-on distance.
    orbit : ParkingOrbit
        Where the sail is switched on (the 1 AU circle by default).

    Examples
    --------
    Reach 1.524 AU in minimum time, steered:

    >>> from esail_ocp import DistanceMission, Sail, solve
    >>> sol = solve(DistanceMission(distance_au=1.524), Sail(a0_mm_s2=1.5, alpha_max_deg=20.0))
    >>> sol.status
    'optimal'

    With radial thrust alone, the smallest acceleration in closed form (Mengali et al. 2012, the
    1.524-AU case, kappa = 1: beta = 0.140291):

    >>> from esail_ocp.analytic import radial
    >>> round(radial.distance(1.524, kappa=1.0).beta_min, 5)
    0.14029
    """

    distance_au: float = 1.524
    orbit: ParkingOrbit = ParkingOrbit()
    _psi_is_radius: ClassVar[bool] = True

    def __post_init__(self) -> None:
        R = _validate.sun_distance("distance_au", self.distance_au)
        if abs(R - self.orbit.r0_au) <= 1e-9 * R:
            raise ValueError(
                f"distance_au = {self.distance_au!r} is out of range: must differ from the switch-on distance {self.orbit.r0_au:g} AU"
            )
        object.__setattr__(self, "distance_au", R)

    @property
    def name(self) -> str:
        return f"distance {self.orbit.r0_au:g} AU -> {self.distance_au:g} AU"

    @property
    def rf_au(self) -> float:
        return self.distance_au

    def _target_radius(self) -> float:
        return self.distance_au

    def _steering_sign(self) -> float:
        return 1.0 if self.distance_au > self.orbit.r0_au else -1.0

    def _radial_analysis(self, kappa: float):
        return radial_distance(self.distance_au, self.orbit, kappa)

    def target_vector(self) -> np.ndarray:
        """The number of the terminal condition: (R,) [AU]."""
        return np.array([self.distance_au])

    def terminal_constraints(self, xf, target=None) -> list:
        """[r(tf) - R]; ``target`` as :meth:`Rendezvous.terminal_constraints`."""
        return [xf[0] - (self.distance_au if target is None else target[0])]

    def to_dict(self) -> dict:
        return {"mission": "distance", **self.orbit.to_dict(), "distance_au": self.distance_au}


@dataclass(frozen=True)
class ResonanceMission(_ParkingOrbitMission):
    """Minimum-time flight to an orbit of period ratio T / T_0 with the parking orbit.

    The target is any Keplerian orbit with that period: energy -1 / (2 a_k), a_k = ratio^(2/3) a
    (Mengali et al. 2012, Eqs. (34), (37)); with steering its angular momentum is free.

    Parameters
    ----------
    ratio : float or str
        T / T_0, as a number or ``"p:q"``, positive and not 1. Below 1 the sail must lower its
        energy by retrograde thrust, which needs alpha_max > 0.
    orbit : ParkingOrbit
        Where the sail is switched on (the 1 AU circle by default).

    Examples
    --------
    Reach the 3:2 resonant orbit in minimum time, steered:

    >>> from esail_ocp import ResonanceMission, Sail, solve
    >>> sol = solve(ResonanceMission(ratio=1.5), Sail(a0_mm_s2=1.5, alpha_max_deg=20.0))
    >>> sol.status
    'optimal'

    With radial thrust alone (Mengali et al. 2012, Table 1, kappa = 1: 0.1776):

    >>> from esail_ocp.analytic import radial
    >>> round(radial.resonance("3:2", kappa=1.0).beta_min, 4)
    0.1776
    """

    ratio: float = 1.5
    orbit: ParkingOrbit = ParkingOrbit()
    _psi_is_radius: ClassVar[bool] = False

    def __post_init__(self) -> None:
        q = parse_ratio(self.ratio)
        if abs(q - 1.0) <= 1e-9:
            raise ValueError(
                f"ratio = {self.ratio!r} is out of range: must differ from 1 (ratio 1 is the parking orbit's period)"
            )
        object.__setattr__(self, "ratio", q)

    def _steering_sign(self) -> float:
        # a shorter period needs a lower energy: retrograde thrust (a radial-only sail cannot)
        return 1.0 if self.ratio > 1.0 else -1.0

    def initial_guess(self, sail: Sail, n: int = 201) -> Guess:
        if self.ratio < 1.0 and sail.alpha_max == 0.0:
            raise Unreachable(
                f"unreachable: ratio = {self.ratio:g} < 1 needs a lower orbital energy, and outward radial thrust "
                "(alpha_max = 0) only raises it (Mengali et al. 2012, section 5)"
            )
        return super().initial_guess(sail, n)

    @property
    def a_k_au(self) -> float:
        return self.ratio ** (2.0 / 3.0) * self.orbit.a_au

    @property
    def name(self) -> str:
        return f"resonance {ratio_label(self.ratio)} with the orbit {_orbit_label(self.orbit)}"

    def _radial_analysis(self, kappa: float):
        return radial_resonance(self.ratio, self.orbit, kappa)

    def target_vector(self) -> np.ndarray:
        """The number of the terminal condition: (E_k,) = (-1 / (2 a_k),), canonical."""
        return np.array([-0.5 / self.a_k_au])

    def terminal_constraints(self, xf, target=None) -> list:
        """[E(xf) + 1 / (2 a_k)]; ``target`` as :meth:`Rendezvous.terminal_constraints`."""
        return [_energy(xf) - (self.target_vector()[0] if target is None else target[0])]

    def to_dict(self) -> dict:
        return {"mission": "resonance", **self.orbit.to_dict(), "ratio": self.ratio}


@dataclass(frozen=True)
class NodalFlybyMission(_ParkingOrbitMission):
    """Minimum-time flight to a nodal flyby: pass the Sun distance of an asteroid's node with the
    energy of the orbit in period resonance with it.

    The steered (alpha_max > 0) counterpart of the nodal-flyby analysis of Mengali, Quarta &
    Aliasi 2012, section 6: arrive at r = ``node_au`` (Eq. (41)) with the energy -1 / (2 a_k) of
    the orbit of period ratio T_k / T_0 = ``ratio`` (Eqs. (34), (37)). The angular momentum and the
    polar angle at arrival are free: with steering the coast orbit's semilatus rectum need not be
    the parking orbit's, and the ephemeris (where the asteroid is) is neglected, as in the paper.

    Parameters
    ----------
    ratio : float or str
        T_k / T_0 = q T_n / T_0, the period of the coast orbit over the parking orbit's, positive
        and not 1. Below 1 the sail must lower its energy by retrograde thrust, which needs
        alpha_max > 0 (with radial thrust the paper calls it infeasible).
    node_au : float
        Sun distance of the node to be passed, AU, finite and at least the Sun's radius.
    orbit : ParkingOrbit
        The parking orbit, circular (the paper's 1 AU circle by default).

    Examples
    --------
    An orbit of period ratio 1.5 whose node is at 1.2 AU, reached in minimum time:

    >>> from esail_ocp import NodalFlybyMission, Sail, solve
    >>> sol = solve(NodalFlybyMission(ratio=1.5, node_au=1.2), Sail(a0_mm_s2=1.5, alpha_max_deg=20.0))
    >>> sol.status
    'optimal'
    """

    ratio: float = 1.5
    node_au: float = 1.2
    orbit: ParkingOrbit = ParkingOrbit()
    _psi_is_radius: ClassVar[bool] = False

    def __post_init__(self) -> None:
        q = parse_ratio(self.ratio)
        if abs(q - 1.0) <= 1e-9:
            raise ValueError(
                f"ratio = {self.ratio!r} is out of range: must differ from 1 (ratio 1 is the parking orbit's period)"
            )
        object.__setattr__(self, "ratio", q)
        object.__setattr__(self, "node_au", _validate.sun_distance("node_au", self.node_au))
        _require_circular_orbit(self.orbit, "nodal flyby")

    @property
    def a_k_au(self) -> float:
        """Semimajor axis of the resonant orbit, ratio^(2/3) r0 (Eq. (37))."""
        return self.ratio ** (2.0 / 3.0) * self.orbit.a_au

    @property
    def energy_k(self) -> float:
        """Specific energy of the resonant orbit, canonical, -1 / (2 a_k) (Eq. (34))."""
        return -0.5 / self.a_k_au

    @property
    def name(self) -> str:
        return (
            f"nodal flyby at {self.node_au:.6g} AU, resonance {ratio_label(self.ratio)} with the orbit {_orbit_label(self.orbit)}"
        )

    @property
    def rf_au(self) -> float:
        return self.node_au

    def _target_radius(self) -> float:
        return self.node_au

    def _radial_analysis(self, kappa: float):
        return radial_resonance(self.ratio, self.orbit, kappa)

    def target_vector(self) -> np.ndarray:
        """The numbers of the terminal conditions: (r_node [AU], E_k canonical)."""
        return np.array([self.node_au, self.energy_k])

    def terminal_constraints(self, xf, target=None) -> list:
        """[r(tf) - r_node, E(xf) + 1 / (2 a_k)]; ``target`` as :meth:`Rendezvous.terminal_constraints`."""
        node, energy = (self.node_au, self.energy_k) if target is None else (target[0], target[1])
        return [xf[0] - node, _energy(xf) - energy]

    def terminal_miss(self, xf) -> tuple[float, float]:
        """(radius error [km], speed change [m/s] that would meet the energy) of ``xf``."""
        xf = np.asarray(xf, dtype=float)
        r_err, e_err = (abs(float(v)) for v in self.terminal_constraints(xf))
        return r_err * AU_M * 1e-3, e_err / math.hypot(xf[2], xf[3]) * VU_M_S

    def _steering_sign(self) -> float:
        # a shorter period needs a lower energy: retrograde thrust (a radial-only sail cannot)
        return 1.0 if self.ratio > 1.0 else -1.0

    def initial_guess(self, sail: Sail, n: int = 201) -> Guess:
        """Thrust until the energy of the resonant orbit, then coast to the node.

        Two thrust arcs are tried, full thrust at the cone edge (prograde, or retrograde for a
        ratio below 1) and, for a ratio above 1, radial thrust (which keeps the parking orbit's
        angular momentum, so the coast orbit is the paper's, with perihelion r_p and aphelion r_a,
        Eqs. (35)-(36)); the faster one that meets the node within one coast period is the guess.

        Raises
        ------
        Unreachable
            If neither reaches the node.
        """
        if not sail.can_coast:
            raise ValueError(f"sail = {sail!r} is out of range: the nodal flyby is posed for an E-sail (a sail that can coast)")
        if self.ratio < 1.0 and sail.alpha_max == 0.0:
            raise Unreachable(
                f"unreachable: ratio = {self.ratio:g} < 1 needs a lower orbital energy, and outward radial thrust "
                "(alpha_max = 0) only raises it: infeasible (Mengali et al. 2012, section 6)"
            )
        x0 = self.initial_state()
        energy = lambda x: _energy(x) - self.energy_k  # noqa: E731
        radius = lambda x: x[0] - self.node_au  # noqa: E731
        coast_max = 2.0 * math.pi * self.a_k_au**1.5
        best = None
        angles = (sail.guess_angle(), 0.0) if self.ratio > 1.0 else (-sail.guess_angle(),)
        for alpha in dict.fromkeys(angles):
            u_thrust = full_thrust(sail, alpha)
            t1, sol1 = fly(x0, u_thrust, sail, energy, MAX_GUESS_TU)
            if t1 is None:
                continue
            t2, sol2 = fly(sol1(t1), np.zeros(2), sail, radius, coast_max)
            if t2 is not None and (best is None or t1 + t2 < best[0] + best[2]):
                best = (t1, sol1, t2, sol2, u_thrust)
        if best is None:
            raise Unreachable(
                f"unreachable by the first guess: neither full thrust at the cone edge nor radial thrust, up to the energy of "
                f"the {ratio_label(self.ratio)} resonant orbit and then a coast, passes {self.node_au:g} AU (a limit of "
                "the first guess, not a proof)" + self._radial_hint(sail)
            )
        t1, sol1, t2, sol2, u_thrust = best
        tf = t1 + t2
        s = np.linspace(0.0, 1.0, n)
        t = s * tf
        on = t <= t1
        x = np.empty((4, n))
        u = np.zeros((2, n))
        x[:, on] = sol1(t[on])
        x[:, ~on] = sol2(t[~on] - t1)
        u[:, on] = u_thrust[:, None]
        return Guess(tf=tf, s=s, x=x, u=u)

    def _radial_hint(self, sail: Sail) -> str:
        need = self._radial_analysis(sail.kappa)
        if not need.reachable:
            return f" ({need.reason})"
        r_p, r_a = need.target_apsides_au
        where = "inside" if r_p <= self.node_au <= r_a else "outside"
        return (
            f"; with radial thrust it needs beta {'>=' if need.attained else '>'} {need.beta_min:.6g} "
            f"({need.a0_min_mm_s2:.6g} mm/s^2; this sail has {sail.a0_mm_s2:g}), and the node is {where} the "
            f"radial-thrust coast orbit's [r_p, r_a] = [{r_p:.4g}, {r_a:.4g}] AU (Mengali et al. 2012, Eqs. (35)-(39))"
        )

    def to_dict(self) -> dict:
        return {"mission": "nodal_flyby", **self.orbit.to_dict(), "ratio": self.ratio, "node_au": self.node_au}


def _require_circular_orbit(orbit: ParkingOrbit, mission: str) -> None:
    if not orbit.is_circular:
        raise ValueError(
            f"e0 = {orbit.e0!r} is out of range for a {mission} mission: must be 0 (Mengali et al. 2012, section 6, "
            "starts from a circular parking orbit)"
        )


def _orbit_label(orbit: ParkingOrbit) -> str:
    if orbit.is_circular:
        return f"{orbit.a_au:g} AU"
    return f"a = {orbit.a_au:g} AU, e0 = {orbit.e0:g}, theta0 = {orbit.theta0_deg:g} deg"


def _perihelion(x) -> float:
    """The osculating perihelion [AU] of the planar polar state ``x`` (canonical; mu = 1)."""
    h = x[0] * x[3]
    e = math.sqrt(max(1.0 + 2.0 * float(_energy(x)) * h * h, 0.0))
    return h * h / (1.0 + e)
