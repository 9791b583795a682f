"""The defaults of the propulsion-model and state-model contracts, in one place.

A propulsion model derives from :class:`PropulsionBase` and a state model from
:class:`StateModelBase` (:mod:`esail_ocp.contracts` states what each must and may provide); the
solvers call every member of the contract and never ask whether a model has one.
"""

from __future__ import annotations

import numpy as np

from esail_ocp.constants import canonical_to_mm_s2


class PropulsionBase:
    """The optional members of :class:`esail_ocp.contracts.Propulsion`, with their defaults.

    Examples
    --------
    >>> from esail_ocp import Sail
    >>> Sail(0.5, 20.0).pitch([[1.0], [0.0]]) is None  # the cone model has no attitude
    True
    """

    #: The switching-structure refinement knows the model's arcs (the E-sail models do).
    refinable = False
    #: The cone half-angle is a parameter of the model (not of the attitude model).
    cone_is_a_parameter = True
    #: The thrust follows from a sail attitude (the attitude model's arcs), not a cone.
    steers_by_attitude = False
    #: The largest pitch of the sail normal from the Sun line [rad], where the model limits it.
    pitch_max = None
    #: :attr:`pitch_max` in degrees (None: no limit, or no attitude).
    pitch_max_deg = None

    def throttle(self, u) -> np.ndarray:
        """The throttle of controls ``u`` (n_controls, m): ``|u|`` (the cone models' full thrust is ``|u| = 1``)."""
        return np.sqrt(np.sum(np.asarray(u, dtype=float) ** 2, axis=0))

    def pitch(self, u):
        """The sail normal's pitch from the Sun line [rad] at controls ``u``; None for a model without an attitude."""
        return None

    def direct_control_initial(self, u) -> dict:
        """Starting values of the model's own planar control variables: none."""
        return {}

    def direct_control_initial_3d(self, u) -> dict:
        """Starting values of the model's own 3D control variables: none."""
        return {}

    def control_law_3d(self):
        """The control law in three dimensions: ``ValueError`` for a model that has none (the
        E-sail and solar-sail models have theirs)."""
        raise ValueError(
            f"sail = {self!r} is out of range for a state model in three dimensions: "
            "its propulsion model has no control law in three dimensions (control_law_3d)"
        )

    def full_thrust(self, alpha: float) -> np.ndarray:
        """The full-throttle planar control at thrust angle ``alpha`` [rad]: (cos alpha, sin alpha)."""
        return np.array([np.cos(alpha), np.sin(alpha)])


class StateModelBase:
    """The optional members of :class:`esail_ocp.contracts.StateModel`, with their defaults."""

    #: The thrust direction is (cos alpha, sin alpha) in the orbit plane (the planar polar model).
    in_plane_steering = False

    def thrust_angle(self, u) -> np.ndarray:
        """The thrust's angle from the Sun line [rad] of planar controls ``u`` (u_r, u_theta): alpha, signed."""
        return np.arctan2(np.asarray(u[1], dtype=float), np.asarray(u[0], dtype=float))

    def thrust_columns(self, x, accel) -> dict:
        """The thrust acceleration ``accel`` (in the control frame: radial, circumferential) in mm/s^2."""
        return {"accel_r_mm_s2": canonical_to_mm_s2(accel[0]), "accel_theta_mm_s2": canonical_to_mm_s2(accel[1])}

    def aligned(self, x: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """The samples ``x`` on the branch of ``reference``: unchanged for a state without angles."""
        return x
