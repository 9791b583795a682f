"""Minimum-time transfer from the 1 AU circle to the orbit of the near-Earth asteroid 433 Eros.

Eros's orbit (a = 1.458 AU, e = 0.223, i = 10.8 deg) is read from the Minor Planet Center's NEA
catalogue that ships with the package (``esail_ocp.data``); the E-sail has a0 = 1 mm/s^2 and
alpha_max = 30 deg. Rendezvous with the orbit, both anomalies free; no paper gives this transfer,
so the direct answer is checked by the indirect solution in 3D (:mod:`esail_ocp.studies.transfers`).

Run: ``python problems/transfer_earth_eros.py [figure.png]`` (about 2 minutes on 2 cores).
"""

from __future__ import annotations

import sys

from esail_ocp import Sail
from esail_ocp.missions.orbits import body_orbit
from esail_ocp.missions.transfer import DEFAULT_DEPARTURE_LONGITUDES_DEG, OrbitTransfer
from esail_ocp.studies.transfers import CheckedTransfer, checked_transfer

#: No published value: the indirect solution is the check (docs/method.md, section 17).
REFERENCE = None


def setup() -> tuple[OrbitTransfer, Sail]:
    """The transfer and the sail."""
    return OrbitTransfer(body_orbit("433 Eros")), Sail(a0_mm_s2=1.0, alpha_max_deg=30.0)


def main(plot_path: str | None = None, longitudes_deg=DEFAULT_DEPARTURE_LONGITUDES_DEG) -> CheckedTransfer:
    """Scan, refine, check by shooting, print, optionally draw; return the checked transfer."""
    mission, sail = setup()
    result = checked_transfer(mission, sail, longitudes_deg=longitudes_deg)
    print(result.summary(f"Earth -> {mission.target.name} (MPC catalogue)"))
    if plot_path and result.plain.success:
        plot(result, plot_path)
    return result


def plot(result: CheckedTransfer, path: str) -> None:
    """The 3D trajectory with both orbits and the control history (the refined solution)."""
    from esail_ocp.plotting import plot_transfer_3d, save_figure

    save_figure(plot_transfer_3d(result.best), path)


if __name__ == "__main__":
    outcome = main(sys.argv[1] if len(sys.argv) > 1 else None)
    sys.exit(0 if outcome.success else 1)
