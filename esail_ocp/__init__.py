"""esail_ocp: electric solar-wind sail mission design by optimal control.

The public API:

>>> from esail_ocp import Sail, Rendezvous, compare, solve, solve_indirect
>>> sol = solve(Rendezvous.to_target("mars"), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0))
>>> sol.status, round(sol.tf_days)  # doctest: +SKIP
('optimal', 587)
>>> ind = solve_indirect(sol)  # Pontryagin shooting, seeded by sol (its mission and sail)  # doctest: +SKIP
>>> compare(sol, ind).relative_difference_tf  # doctest: +SKIP
5.7e-07

Radial-thrust missions (Mengali, Quarta & Aliasi 2012), closed form and direct, any kappa:

>>> from esail_ocp.analytic import radial
>>> from esail_ocp.direct import radial as radial_direct
>>> round(radial.distance(1.524, kappa=1.0).beta_min, 6)
0.140292
>>> radial_direct.solve_distance(1.524, kappa=1.0).beta_min  # doctest: +SKIP
0.1402915593...

Orbit-to-orbit transfers in three dimensions, the departure longitude scanned:

>>> from esail_ocp import KeplerOrbit, OrbitTransfer, solve_transfer
>>> from esail_ocp.missions import planet
>>> best = solve_transfer(OrbitTransfer(planet("mars")), Sail(0.5, 20.0))  # doctest: +SKIP
>>> len(best.starts)  # every start tried, with what it found  # doctest: +SKIP
12
"""

from esail_ocp._version import __version__ as __version__
from esail_ocp.analytic.parking import ParkingOrbit
from esail_ocp.analytic.radial import RadialResult
from esail_ocp.constants import AU_M, GM_SUN_M3_S2, TU_DAYS
from esail_ocp.direct import DEFAULT_NODES, solve
from esail_ocp.direct.radial import RadialDirectSolution
from esail_ocp.direct.refined import RefinedSolution
from esail_ocp.direct.transfer import solve_transfer
from esail_ocp.indirect import IndirectSolution, ShootingGuess, solve_indirect
from esail_ocp.missions import (
    TARGETS_AU,
    DistanceMission,
    EscapeMission,
    Guess,
    KeplerOrbit,
    NodalFlybyMission,
    OrbitTransfer,
    Rendezvous,
    ResonanceMission,
    Unreachable,
)
from esail_ocp.models.esail import KAPPA_DEFAULT, Sail
from esail_ocp.models.esail_huo import HuoSail
from esail_ocp.solution import Solution
from esail_ocp.verification.comparison import Comparison, compare

__all__ = [
    "AU_M",
    "GM_SUN_M3_S2",
    "TU_DAYS",
    "DEFAULT_NODES",
    "KAPPA_DEFAULT",
    "TARGETS_AU",
    "Comparison",
    "DistanceMission",
    "EscapeMission",
    "NodalFlybyMission",
    "ParkingOrbit",
    "RadialDirectSolution",
    "RefinedSolution",
    "RadialResult",
    "ResonanceMission",
    "Unreachable",
    "Guess",
    "HuoSail",
    "IndirectSolution",
    "KeplerOrbit",
    "OrbitTransfer",
    "Rendezvous",
    "Sail",
    "ShootingGuess",
    "Solution",
    "compare",
    "solve",
    "solve_indirect",
    "solve_transfer",
]
