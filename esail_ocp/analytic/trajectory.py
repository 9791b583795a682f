"""Radial-thrust trajectories integrated numerically, and the Keplerian orbit flown after the jettison.

The closed forms of Mengali, Quarta & Aliasi 2012 (:mod:`esail_ocp.analytic.radial`) give the
minimum acceleration and the jettison point; their trajectory figures (Figs. 2, 3, 5, 10, 12, 14,
15) are the motion itself: Eqs. (1)-(3), the package's polar dynamics with the thrust radial,
integrated from the parking orbit with the thrust on until the jettison and off after it, and the
conic the coast then follows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from esail_ocp import _validate
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.well import _kappa
from esail_ocp.constants import TU_DAYS
from esail_ocp.models.esail import KAPPA_DEFAULT


@dataclass(frozen=True)
class RadialTrajectory:
    """A thrust-on (then coasting) radial-thrust trajectory, integrated numerically.

    Attributes
    ----------
    t_days : ndarray (m,)
        Sample times [days].
    x : ndarray (4, m)
        Canonical states (r, theta, v_r, v_theta).
    phase : ndarray (m,)
        0 while the thrust is on, 1 after the jettison.
    orbit : ParkingOrbit
        The parking orbit flown from.
    """

    t_days: np.ndarray
    x: np.ndarray
    phase: np.ndarray
    orbit: ParkingOrbit

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame({"t_days": self.t_days, "phase": self.phase, "r_au": self.x[0], "theta_deg": np.degrees(self.x[1])})


def propagate(
    beta: float,
    orbit: ParkingOrbit | None = None,
    kappa: float = KAPPA_DEFAULT,
    *,
    t_days: float,
    jettison_au: float | None = None,
    samples: int = 2000,
) -> RadialTrajectory:
    """Integrate Eqs. (1)-(3) (the package's polar dynamics with radial thrust) for ``t_days``.

    The thrust is on from switch-on until the spacecraft first reaches ``jettison_au`` (if given),
    then off. This is how the trajectory figures (Figs. 2, 3, 5, 10, 12, 14, 15) are drawn.
    """
    from scipy.integrate import solve_ivp

    from esail_ocp.models.esail import power_law_acceleration
    from esail_ocp.models.polar import polar_dynamics

    orbit = orbit or ParkingOrbit()
    beta = _validate.in_range("beta", beta, 0.0, math.inf)
    kappa = _kappa(kappa)
    t_end = _validate.positive("t_days", t_days) / TU_DAYS
    t_grid = np.linspace(0.0, t_end, samples)

    def rhs(throttle):
        return lambda _t, x: polar_dynamics(x, [throttle, 0.0], lambda r: power_law_acceleration(r, beta, kappa))

    x0 = orbit.state()
    t_jet = t_end
    if jettison_au is not None:
        target = _validate.positive("jettison_au", jettison_au)

        def reach(_t, x):
            return x[0] - target

        def turn(_t, x):  # the first aphelion: where a target at an apsis is touched, not crossed
            return x[2]

        reach.terminal = True
        turn.terminal = True
        turn.direction = -1.0
        first = solve_ivp(rhs(1.0), (0.0, t_end), x0, method="DOP853", rtol=1e-11, atol=1e-12, events=[reach, turn])
        if first.t_events[0].size:
            t_jet = float(first.t_events[0][0])
        elif first.t_events[1].size and first.y_events[1][0][0] >= target * (1.0 - 1e-6):
            t_jet = float(first.t_events[1][0])
    on = solve_ivp(rhs(1.0), (0.0, t_jet), x0, method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)
    t_on = t_grid[t_grid <= t_jet]
    parts_t, parts_x, parts_p = [t_on], [on.sol(t_on)], [np.zeros(t_on.size, dtype=int)]
    if t_jet < t_end:
        off = solve_ivp(rhs(0.0), (t_jet, t_end), on.sol(t_jet), method="DOP853", rtol=1e-11, atol=1e-12, dense_output=True)
        t_off = np.concatenate([[t_jet], t_grid[t_grid > t_jet]])
        parts_t.append(t_off)
        parts_x.append(off.sol(t_off))
        parts_p.append(np.ones(t_off.size, dtype=int))
    return RadialTrajectory(np.concatenate(parts_t) * TU_DAYS, np.hstack(parts_x), np.concatenate(parts_p), orbit)


def keplerian_orbit_xy(state, samples: int = 721) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) [AU] of the whole Keplerian orbit through the canonical polar state ``state`` (mu = 1).

    For drawing the coast after a jettison: ``state`` is (r, theta, v_r, v_theta) at the jettison.
    """
    r, theta, v_r, v_t = (float(v) for v in state)
    h = r * v_t
    p = h * h
    ecos, esin = p / r - 1.0, v_r * h
    e = np.hypot(ecos, esin)
    periapsis = theta - np.arctan2(esin, ecos)
    th = np.linspace(0.0, 2.0 * np.pi, samples)
    rr = p / (1.0 + e * np.cos(th - periapsis))
    return rr * np.cos(th), rr * np.sin(th)
