"""The contracts between the package's parts: what a solver asks of a mission, of a propulsion
model and of a state model, as :class:`typing.Protocol` classes.

The solvers (direct, indirect, re-simulation) call these methods and nothing else: they never ask
an object whether it has an attribute or what its type is. Optional behaviour has its default in
one place, a base class a new model or mission derives from (pykep's ``planet`` adapter is the
model: a body states its required method and inherits the optional ones):

- :class:`esail_ocp.models.base.PropulsionBase` for propulsion models,
- :class:`esail_ocp.models.base.StateModelBase` for state models,
- :class:`esail_ocp.missions.base.MissionBase` for missions.

What a mission's departure and end conditions are (a fixed state, a departure orbit with its
anomaly free, a body on a date free in a window, with a launcher's excess speed) is an object the
mission returns, :meth:`Mission.ends` (:mod:`esail_ocp.missions.ends`). Where a problem has local
optima, the mission also says where to start, :meth:`Mission.starts`; one multi-start driver
(:mod:`esail_ocp.direct.multistart`) solves them all and keeps the best.

docs/method.md, section 5 describes the contracts in the method's terms.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable


@runtime_checkable
class StateModel(Protocol):
    """What the state vector x is and how it moves under a thrust acceleration
    (:mod:`esail_ocp.models.state_model` describes each member; numpy and CasADi alike)."""

    n_states: int
    n_controls: int
    #: How many terminal conditions fix an arrival orbit with the position along it free.
    orbit_conditions: int
    #: Whether the thrust direction is (cos alpha, sin alpha) in the orbit plane (planar polar).
    in_plane_steering: bool

    def shape_key(self) -> str:
        """What names the model in a built problem's cache key."""

    def dynamics(self, x, u, acceleration):
        """x' for the thrust direction u and the full-throttle acceleration magnitude ``acceleration(r)``."""

    def radius(self, x):
        """The Sun distance."""

    def revolutions(self, x) -> float:
        """How many times the samples x (n_states, m) wind around the Sun."""

    def thrust_angle(self, u):
        """The thrust's angle from the Sun line (planar: alpha, signed; in 3D the cone angle)."""

    def thrust_columns(self, x, accel) -> dict:
        """The thrust acceleration as named columns in mission units."""

    def aligned(self, x, reference):
        """The samples ``x`` on the branch of ``reference`` for angle states (identity for others)."""


@runtime_checkable
class Propulsion(Protocol):
    """A propulsion model: its thrust law, its direct control set, its control law for Pontryagin's
    principle and its first-guess steering (:class:`esail_ocp.Sail` is the reference model)."""

    a0_mm_s2: float
    alpha_max: float
    alpha_max_deg: float
    kappa: float
    #: A name for tables ("esail", "esail-huo", "solar"); never a branch of a solver.
    propulsion: str
    #: Whether the switching-structure refinement knows this model's arcs.
    refinable: bool
    #: Whether the cone half-angle is a parameter of the model (the attitude model has its own).
    cone_is_a_parameter: bool
    #: Whether the thrust follows from a sail attitude (the attitude model's arcs), not a cone.
    steers_by_attitude: bool
    #: Solve the relaxed control set first, then the exact one where it differs (a solar sail).
    relaxed_first: bool
    #: Flight-time stretches of extra first guesses (a solar sail's local optima).
    guess_stretches: tuple
    #: Whether the first guess is flown by integration (a steered guess) rather than drawn.
    guess_is_flown: bool

    def acceleration(self, r):
        """The full-throttle acceleration magnitude at Sun distance ``r`` (canonical)."""

    def thrust_shape(self, u):
        """The thrust direction (times throttle) of control ``u``, in the control frame."""

    def throttle(self, u):
        """The throttle of controls ``u`` (n_controls, m), in [0, 1]."""

    def pitch(self, u):
        """The sail normal's pitch from the Sun line [rad] where the model has an attitude, else None."""

    def direct_parameters(self):
        """The model's numbers as a vector: the direct problem's parameter (a built problem is re-solved for any)."""

    def direct_shape(self) -> str:
        """What a built direct problem bakes in of the model (its cache key)."""

    def parametric_acceleration(self, r, p):
        """:meth:`acceleration` with the model's numbers ``p`` a parameter."""

    def direct_control_set(self, u_r, u_theta, p, relaxed: bool = False, variable=None) -> list:
        """The planar control set as constraints; ``variable(name, size)`` adds the model's own variables."""

    def direct_control_set_3d(self, u, p, relaxed: bool = False, variable=None) -> list:
        """The control set in three dimensions (u in the model's control frame)."""

    def direct_control_initial(self, u) -> dict:
        """Starting values of the model's own planar control variables (none by default)."""

    def direct_control_initial_3d(self, u) -> dict:
        """Starting values of the model's own 3D control variables (none by default)."""

    def relaxation_is_exact(self, u) -> bool:
        """Whether a relaxed answer's controls already lie in the exact set."""

    def control_law(self):
        """The planar control law of Pontryagin's principle."""

    def control_law_3d(self):
        """The control law in three dimensions."""

    def guess_angle(self) -> float:
        """The steering angle of first guesses [rad]."""

    def guess_steering(self, u_thrust, sign: float):
        """The first guess's control for thrust direction ``u_thrust`` (a vector or a steering law)."""

    def guess_steering_label(self, u_thrust) -> str:
        """How the first guess steers, for messages."""

    def thrust_law_label(self) -> str:
        """The thrust law, for tables."""


@runtime_checkable
class MissionEnds(Protocol):
    """A mission's departure and end conditions, as the direct problem is built on them
    (:mod:`esail_ocp.missions.ends`: a fixed state, a departure orbit, a dated body)."""

    #: Whether dates enter the end conditions (the indirect shooting's departure unknowns are dates then).
    dated: bool
    #: Whether x(0) moves along a departure orbit with a free anomaly.
    free_anomaly: bool

    def departure(self, b, state):
        """x(0) (and the date and excess velocity where they are free) of a problem being built by ``b``."""

    def parameters(self) -> dict:
        """The values of the parameters :meth:`departure` declared."""

    def initial_values(self, x0_guess) -> dict:
        """Starting values of the variables :meth:`departure` declared."""

    def terminal(self, xf, target, departure, tf) -> list:
        """psi(x(tf)) = 0 of a problem being built."""

    def objective_offset(self, departure):
        """What the objective adds to the flight time (canonical), or None."""

    def solved(self, run):
        """The mission as solved by a converged ``run`` (a dated mission with its dates)."""

    def outside_ephemeris(self, mission) -> str:
        """Why a solved mission's dates are outside its bodies' ephemerides ('' when they are not)."""

    def coast_is_a_later_departure(self) -> bool:
        """Whether a coast at the departure is the same as departing later (the refinement then drops it)."""


@runtime_checkable
class Mission(Protocol):
    """A mission: its state model, boundary conditions, first guesses and starts
    (:class:`esail_ocp.Rendezvous` is the reference mission)."""

    state_model: StateModel

    @property
    def radius_floor_au(self) -> float:
        """The smallest Sun distance the solvers allow (a safeguard against r = 0)."""

    @property
    def name(self) -> str:
        """A label for tables and messages."""

    def check_sail(self, sail: Propulsion) -> None:
        """``ValueError`` for a sail this mission cannot be flown with."""

    def initial_state(self):
        """x(0) (for a mission with a free departure: its first guess's)."""

    def target_vector(self):
        """The target's numbers: a parameter of the built problem."""

    def terminal_constraints(self, xf, target=None) -> list:
        """psi(x(tf)) = 0 (planar and orbit missions; a dated mission's need its dates: :meth:`ends`)."""

    def terminal_miss(self, xf) -> tuple:
        """How far the final state ``xf`` is from the target, in mission units (re-simulation's report)."""

    def initial_guess(self, sail: Propulsion):
        """The mission's own first guess; raises :class:`esail_ocp.Unreachable` when it never arrives."""

    def shape_key(self) -> str:
        """What a built problem bakes in of the mission beyond its type ('' by default)."""

    def ends(self) -> MissionEnds:
        """The departure and end conditions (a fixed state by default)."""

    def starts(self, sail: Propulsion, reference=None) -> list:
        """Where a multi-start solve starts (:mod:`esail_ocp.missions.starts`; the mission's own first guess by default)."""

    def reference(self):
        """A mission whose solution :meth:`starts` needs (a dated mission's orbit-to-orbit optimum), or None."""

    def final_velocity_free(self) -> bool:
        """Whether the terminal conditions leave the final velocity free."""

    def figure_of_merit_days(self, solution) -> float:
        """What the mission minimises, in days (the flight time; the arrival date for the earliest arrival)."""

    def to_dict(self) -> dict:
        """JSON-ready description."""


def members(protocol: type) -> tuple[str, ...]:
    """The public members a protocol declares: its annotated attributes, methods and properties."""
    own = vars(protocol)
    names = set(own.get("__annotations__", {})) | {k for k in own if not k.startswith("_")}
    return tuple(sorted(names))


def require(obj, protocol: type, name: str) -> None:
    """``ValueError`` naming what ``obj`` (the argument ``name``) lacks of ``protocol``, at the boundary.

    A user-written model or mission that derives from the base classes has every optional member;
    this names the required ones it lacks before anything is built, instead of an
    ``AttributeError`` deep in a solver.
    """
    missing = sorted(m for m in members(protocol) if not hasattr(obj, m))
    if missing:
        raise ValueError(
            f"{name} = {obj!r} is out of range: the {protocol.__name__} contract (esail_ocp.contracts) "
            f"needs {', '.join(missing)}; derive it from the base class to get the optional members"
        )
