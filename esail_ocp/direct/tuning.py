"""The direct solvers' tuning, chosen by the structure of a problem rather than by its mission's class.

A mission states its boundary conditions; how finely to mesh it and how to drive IPOPT is the
solver's business. The one structural fact that calls for other settings today is a *free final
velocity*: fewer terminal conditions psi(x(tf)) = 0 than fix the arrival orbit (the state model's
``orbit_conditions``; in planar polar coordinates the three a rendezvous sets, r, v_r and
v_theta), i.e. an escape energy, a Sun distance, a resonant energy, or a node and an energy,
flown from a parking orbit. Its settings, and why:

- intervals no longer than :data:`FREE_VELOCITY_MAX_INTERVAL_DAYS`: slow radial climbs past the
  unstable orbit r_t need it (escape at alpha_max = 0, a0 = 1.5 mm/s^2 takes 1931 days; on 101
  nodes, 19 days apart, the direct tf is 1.7e-4 too long, with a spurious coast at the start; on
  201 nodes it is within 1e-7 of the quadrature);
- at least :data:`FREE_VELOCITY_MIN_NODES` nodes: from an eccentric orbit the optimum may coast
  first (escape from e0 = 0.3, theta0 = 270 deg, radial thrust at 2 mm/s^2), and the switch
  costs collocation first-order accuracy, 1.1e-4 relative on 101 nodes, 2.3e-5 on 201;
- IPOPT's adaptive barrier update (:data:`FREE_VELOCITY_IPOPT_OPTIONS`): with psi = r - R the
  costate of the velocity vanishes at arrival, so the last controls hardly matter and the
  monotone update wanders (distance 5.2 AU at 1.5 mm/s^2, 20 deg on 201 nodes: 111 iterations and
  153 s; adaptive: 13 iterations and 0.6 s).
"""

from __future__ import annotations

from dataclasses import dataclass, field

#: Longest mesh interval of the automatic mesh for a free final velocity, days.
FREE_VELOCITY_MAX_INTERVAL_DAYS = 10.0
#: Fewest mesh points of the automatic mesh for a free final velocity.
FREE_VELOCITY_MIN_NODES = 201
#: IPOPT settings for a free final velocity, over the solver's defaults and under the caller's.
FREE_VELOCITY_IPOPT_OPTIONS = {"mu_strategy": "adaptive"}


@dataclass(frozen=True)
class Tuning:
    """How the direct solver meshes and solves one problem.

    Attributes
    ----------
    max_interval_days : float or None
        Longest interval of the automatic mesh, days (None: no bound beyond the revolutions rule).
    min_nodes : int or None
        Fewest nodes of the automatic mesh (None: the solver's default).
    ipopt_options : dict
        IPOPT settings over the solver's defaults; the caller's own options override them.
    """

    max_interval_days: float | None = None
    min_nodes: int | None = None
    ipopt_options: dict = field(default_factory=dict)


def has_free_final_velocity(mission) -> bool:
    """Whether ``mission``'s terminal conditions psi(x(tf)) = 0 leave the final velocity free, as
    the mission says (:meth:`esail_ocp.missions.base.MissionBase.final_velocity_free`)."""
    return bool(mission.final_velocity_free())


def tuning_for(mission) -> Tuning:
    """The :class:`Tuning` of ``mission``'s problem."""
    if has_free_final_velocity(mission):
        return Tuning(FREE_VELOCITY_MAX_INTERVAL_DAYS, FREE_VELOCITY_MIN_NODES, dict(FREE_VELOCITY_IPOPT_OPTIONS))
    return Tuning()
