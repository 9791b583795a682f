"""The defaults of the mission contract (:class:`esail_ocp.contracts.Mission`), in one place.

A mission derives from :class:`MissionBase` and overrides what differs: the solvers call every
member of the contract and never ask whether a mission has one.
"""

from __future__ import annotations

from esail_ocp.missions.ends import FixedDeparture
from esail_ocp.missions.starts import EXTRA_START_MAX_ITER, GuessStart
from esail_ocp.models.polar import PLANAR_POLAR


class MissionBase:
    """The optional members of a mission, with their defaults: planar polar, x(0) given, the
    flight time minimised, no first guesses besides the mission's own.

    Examples
    --------
    >>> from esail_ocp import Rendezvous
    >>> mission = Rendezvous.to_target("mars")
    >>> mission.shape_key(), mission.extra_first_guesses(None), mission.final_velocity_free()
    ('', [], False)
    """

    #: The state model (:mod:`esail_ocp.models.state_model`): planar polar unless the mission says otherwise.
    state_model = PLANAR_POLAR

    @property
    def name(self) -> str:
        """A label for tables and messages: the mission's class name."""
        return type(self).__name__

    def shape_key(self) -> str:
        """What a built problem bakes in of the mission beyond its type: nothing."""
        return ""

    def extra_first_guesses(self, sail) -> list:
        """First guesses the solver tries besides :meth:`initial_guess`, keeping the fastest: none."""
        return []

    def starts(self, sail, reference=None) -> list:
        """Where :func:`esail_ocp.solve` starts (:mod:`esail_ocp.missions.starts`): the mission's own
        first guess, then each of :meth:`extra_first_guesses` (capped at
        :data:`~esail_ocp.missions.starts.EXTRA_START_MAX_ITER` iterations, without retries: an
        extra start that fails is dropped, not rescued).

        Parameters
        ----------
        sail
            The propulsion model.
        reference : Solution, optional
            The solution of :meth:`reference` (unused here).

        Returns
        -------
        list
            The starts, the first one first.
        """
        extras = self.extra_first_guesses(sail)
        own = GuessStart("first guess", self)
        return [own] + [GuessStart(f"extra {k + 1}", self, g, EXTRA_START_MAX_ITER, False) for k, g in enumerate(extras)]

    def reference(self):
        """A mission whose solution :meth:`starts` needs (a dated mission's orbit-to-orbit optimum): none."""
        return None

    def ends(self):
        """The departure and end conditions (:mod:`esail_ocp.missions.ends`): x(0) given."""
        return FixedDeparture(self)

    def final_velocity_free(self) -> bool:
        """Whether the terminal conditions psi(x(tf)) = 0 leave the final velocity free: fewer of
        them than the state model's ``orbit_conditions`` (counted at the initial state)."""
        return len(self.terminal_constraints(self.initial_state())) < self.state_model.orbit_conditions

    def figure_of_merit_days(self, solution) -> float:
        """What the mission minimises, in days: the flight time."""
        return solution.tf_days
