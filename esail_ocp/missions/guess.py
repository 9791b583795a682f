"""The first guess a solver starts from, and the error of a target no first guess reaches.

Every mission, planar (:mod:`esail_ocp.missions.planar`), three-dimensional
(:mod:`esail_ocp.missions.transfer`) or between bodies on dates (:mod:`esail_ocp.missions.dated`),
hands the direct solver a :class:`Guess` on a normalised time grid, or raises
:class:`Unreachable` when the sail cannot get there at all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from esail_ocp import _validate


@dataclass(frozen=True)
class Guess:
    """A first guess on a normalised time grid s = t / tf in [0, 1].

    Parameters
    ----------
    tf : float
        Flight time, canonical units.
    s : ndarray (n,)
        Normalised times, increasing from 0 to 1.
    x : ndarray (n_states, n)
        States at ``s`` (canonical), in the mission's state model (planar polar: (4, n)).
    u : ndarray (n_controls, n)
        Controls at ``s`` (planar polar: (u_r, u_theta), (2, n)).

    Examples
    --------
    The direct solver's own first guess for Earth to Mars, handed back to it:

    >>> from esail_ocp import Rendezvous, Sail, solve
    >>> mission, sail = Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)
    >>> guess = mission.initial_guess(sail)
    >>> guess.x.shape  # planar polar state (r, theta, v_r, v_theta) on 201 samples
    (4, 201)
    >>> solve(mission, sail, guess=guess).status
    'optimal'
    """

    tf: float
    s: np.ndarray
    x: np.ndarray
    u: np.ndarray

    def __post_init__(self) -> None:
        _validate.positive("guess.tf", self.tf)
        s, x, u = (np.asarray(a, dtype=float) for a in (self.s, self.x, self.u))
        n = s.shape[0] if s.ndim == 1 else -1
        if n < 2 or x.ndim != 2 or u.ndim != 2 or x.shape[1] != n or u.shape[1] != n or min(x.shape[0], u.shape[0]) < 1:
            raise ValueError(
                f"guess shapes s {s.shape}, x {x.shape}, u {u.shape} are invalid: must be (n,), (n_states, n), "
                "(n_controls, n) with n >= 2 (planar polar: (4, n) and (2, n))"
            )
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(x)) and np.all(np.isfinite(u))):
            raise ValueError("guess contains NaN or inf values: every s, x and u sample must be finite")
        if np.any(np.diff(s) <= 0) or abs(s[0]) > 1e-9 or abs(s[-1] - 1.0) > 1e-9:
            raise ValueError(f"guess.s = [{s[0]:g} ... {s[-1]:g}] is invalid: must increase strictly from 0 to 1")
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "u", u)

    def at(self, s_new: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States and controls linearly interpolated at normalised times ``s_new``."""
        x = np.vstack([np.interp(s_new, self.s, row) for row in self.x])
        u = np.vstack([np.interp(s_new, self.s, row) for row in self.u])
        return x, u


class Unreachable(ValueError):
    """The sail cannot reach the target at all; the message says why.

    Examples
    --------
    With radial thrust the angular momentum is kept, so no coast orbit from the 1 AU circle
    comes inside 0.5 AU (Mengali et al. 2012, Eq. (30)): the direct solver says so, with no number.

    >>> from esail_ocp import DistanceMission, Sail, Unreachable, solve
    >>> sol = solve(DistanceMission(distance_au=0.4), Sail(a0_mm_s2=1.0, alpha_max_deg=0.0))
    >>> sol.status, sol.tf_days
    ('unreachable', None)
    >>> try:
    ...     DistanceMission(distance_au=0.4).initial_guess(Sail(a0_mm_s2=1.0, alpha_max_deg=0.0))
    ... except Unreachable as exc:
    ...     print("unreachable:", "Eq. (30)" in str(exc))
    unreachable: True
    """
