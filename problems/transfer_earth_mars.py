"""Minimum-time transfer from the 1 AU circle to Mars's real orbit (J2000 mean elements).

Mars's orbit is inclined (1.85 deg) and eccentric (e = 0.093), so the papers' circle of
1.52368 AU becomes a three-dimensional orbit-to-orbit transfer with the departure and arrival
anomalies free (:class:`esail_ocp.OrbitTransfer`); a0 = 0.5 mm/s^2 and alpha_max = 20 deg are the
paper's low-performance E-sail. No paper gives this transfer, so the answer is checked by the
indirect (Pontryagin) solution in 3D instead: the departure scan, its refinement to the switching
structure, and the shooting seeded by the refined costates (:mod:`esail_ocp.studies.transfers`).

Run: ``python problems/transfer_earth_mars.py [figure.png]`` (about 2 minutes on 2 cores: twelve
departure longitudes, each solved held and released).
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
    return OrbitTransfer(body_orbit("mars")), Sail(a0_mm_s2=0.5, alpha_max_deg=20.0)


def main(plot_path: str | None = None, longitudes_deg=DEFAULT_DEPARTURE_LONGITUDES_DEG) -> CheckedTransfer:
    """Scan, refine, check by shooting, print, optionally draw; return the checked transfer."""
    mission, sail = setup()
    result = checked_transfer(mission, sail, longitudes_deg=longitudes_deg)
    print(result.summary("Earth -> Mars (J2000 mean orbit)"))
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
