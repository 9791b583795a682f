"""The phasing of a dated mission: its starts on the dates where the orbit-to-orbit optimum,
turned to depart from the origin, meets the target (docs/method.md, section 22).

A dated transfer (:class:`esail_ocp.missions.dated.BodyTransfer`) is the orbit-to-orbit transfer
between the bodies' orbits with the phasing added: the target must be where the spacecraft
arrives. Its first guess is therefore the orbit-to-orbit optimum (free departure and arrival
points) between the bodies' orbits, turned about the ecliptic's pole so that it departs from where
the origin is at the date (:func:`phased_guess`), on the dates where that turned optimum's end
meets the target (:func:`phasing_dates`: once per synodic period). From a spiral guess whose end
is not phased, IPOPT converges to local optima far from the best (Earth to Mars at 1 mm/s^2,
20 deg: 560 to 830 days from four dates of 2030, against 427.6 days orbit to orbit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from esail_ocp.missions.ephemeris import ephemeris_state, format_date
from esail_ocp.missions.guess import Guess
from esail_ocp.models.cartesian3d import CARTESIAN_3D

#: The phasing is searched on a grid of this step [days].
PHASING_STEP_DAYS = 1.0


@dataclass(frozen=True)
class DateStart:
    """A dated mission started on a date with a phased first guess: held there, then (with a
    window) the date released.

    Parameters
    ----------
    mission : BodyTransfer
        The dated mission.
    depart_days : float
        The start's departure date (TDB days from J2000).
    reference : Solution
        The orbit-to-orbit optimum the guess is turned from (:func:`phased_guess`).
    """

    mission: object
    depart_days: float
    reference: object = field(repr=False, compare=False)
    max_iter: int | None = None
    retries: bool = True

    @property
    def start(self) -> str:
        """The start's date (ISO, TDB)."""
        return format_date(self.depart_days)

    def first(self) -> tuple:
        """The mission on the date, from the phased guess."""
        return self.mission.at_date(self.depart_days), phased_guess(self.mission, self.reference, self.depart_days)

    def release(self, held) -> tuple | None:
        """With a window, the date released from the held solution (or, where it failed, from the
        phased guess); with a fixed date nothing."""
        if not self.mission.free_date:
            return None
        free = replace(self.mission, departure_guess_days=self.depart_days)
        if held.success:
            return replace(free, solved_v_inf=held.mission.solved_v_inf), held
        return free, phased_guess(self.mission, self.reference, self.depart_days)

    def found(self, solution) -> str:
        """The departure date the start converged to."""
        return solution.mission.departure_date()


def _longitude(x_cartesian) -> np.ndarray:
    return np.arctan2(x_cartesian[1], x_cartesian[0])


def _reference_geometry(reference) -> tuple[float, float, float]:
    """(departure longitude [rad], swept angle [rad], flight time [days]) of an orbit-to-orbit solution."""
    state = reference.mission.state_model
    x = np.asarray(state.to_cartesian(reference.x), dtype=float)
    return float(_longitude(x[:, 0])), float(state.polar_angle(reference.x)[-1]), float(reference.tf_days)


def phasing_dates(mission, reference) -> list[float]:
    """The departure dates (TDB days from J2000) in the mission's window where the orbit-to-orbit
    optimum ``reference``, turned to depart from the origin, ends at the target's longitude
    (one per synodic period); for a window without one (or a fixed date), the date of the
    smallest mismatch in it.

    Parameters
    ----------
    mission : BodyTransfer
        The dated mission.
    reference : Solution
        The orbit-to-orbit optimum between the bodies' orbits.

    Returns
    -------
    list of float
        The dates, in order.
    """
    _, sweep, tf_days = _reference_geometry(reference)
    days = mission.depart_days + np.arange(0.0, mission.window_days + PHASING_STEP_DAYS, PHASING_STEP_DAYS)
    days = days[days <= mission.depart_days + mission.window_days]
    lon_origin = _longitude(ephemeris_state(mission.origin.vector(), days))
    lon_target = _longitude(ephemeris_state(mission.target.vector(), days + tf_days))
    mismatch = np.angle(np.exp(1j * (lon_target - lon_origin - sweep)))
    mismatch = np.atleast_1d(mismatch)
    # a zero of the mismatch in either direction (it falls for an outer target, rises for an inner
    # one), not its jump at +-pi
    sign_change = np.sign(mismatch[:-1]) != np.sign(mismatch[1:])
    crossing = np.flatnonzero(sign_change & (np.abs(np.diff(mismatch)) < math.pi))
    if crossing.size:
        # linear interpolation between the grid's days
        k = crossing
        return [float(days[i] - mismatch[i] * (days[i + 1] - days[i]) / (mismatch[i + 1] - mismatch[i])) for i in k]
    return [float(np.atleast_1d(days)[int(np.argmin(np.abs(mismatch)))])]


def phased_guess(mission, reference, depart_days: float) -> Guess:
    """The orbit-to-orbit solution ``reference`` turned about the ecliptic's pole to depart from
    where the origin is on ``depart_days``, in the mission's state model, its first state the
    origin's (with the guess's excess velocity).

    Parameters
    ----------
    mission : BodyTransfer
        The dated mission.
    reference : Solution
        The orbit-to-orbit optimum between the bodies' orbits.
    depart_days : float
        The departure date (TDB days from J2000).

    Returns
    -------
    Guess
        The turned trajectory and its controls.
    """
    lon0, _, _ = _reference_geometry(reference)
    state = reference.mission.state_model
    x = np.asarray(state.to_cartesian(reference.x), dtype=float)
    u_frame = state.to_orbital_frame(reference.x, reference.u)  # thrust in the orbital frame: turns with x
    at = mission.at_date(depart_days)
    turn = float(_longitude(ephemeris_state(mission.origin.vector(), depart_days))) - lon0
    c, s = math.cos(turn), math.sin(turn)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    x = np.vstack([rot @ x[:3], rot @ x[3:]])
    x[:, 0] = np.asarray(at.state_model.to_cartesian(at.initial_state()), dtype=float)
    model = at.state_model
    x_model = model.aligned(np.asarray(model.from_cartesian(x), dtype=float), at.initial_state())
    u_model = (
        model.from_orbital_frame(x_model, u_frame) if model is not CARTESIAN_3D else CARTESIAN_3D.from_orbital_frame(x, u_frame)
    )
    return Guess(tf=reference.t[-1], s=reference.t / reference.t[-1], x=x_model, u=np.asarray(u_model, dtype=float))
