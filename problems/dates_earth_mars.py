"""Earth to Mars on real dates: the flight time against the departure date, and the best departure.

The E-sail (a0 = 1 mm/s^2, alpha_max = 20 deg) leaves the Earth-Moon barycentre (JPL's approximate
elements, Standish Table 1) for a rendezvous with Mars, departing between 2030-01-01 and
2032-12-31 (longer than the 780-day synodic period). The scan fixes the date every ``step_days``
and follows every family of local optima from date to date, each point checked by the indirect
solution (:func:`esail_ocp.studies.departures.scan_departures`); then the departure date is set
free (:func:`esail_ocp.direct.dated.solve_dated`), refined and shot indirectly. No paper gives this
transfer: the indirect solution is the check, and the orbit-to-orbit minimum between the mean
orbits (no phasing) the lower bound (docs/method.md, section 22).

Early in each opportunity the scan's flight time falls by one day per day: the fixed-date
optimum coasts along the Earth's orbit (a coast from the Earth is the Earth's own orbit) to the
departure date of the earliest arrival and flies that date's transfer, so its arrival date stays
put; the shooting, which needs a switching function away from zero, does not converge on such a
waiting arc, and those points are left unconfirmed.

Run: ``python problems/dates_earth_mars.py [figure.png]`` (about 10 minutes on 2 cores).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

from esail_ocp import Sail
from esail_ocp.direct.dated import orbit_to_orbit, solve_dated
from esail_ocp.direct.refine import refine
from esail_ocp.indirect import solve_indirect
from esail_ocp.missions.dated import BodyTransfer, body_transfer
from esail_ocp.missions.ephemeris import parse_date
from esail_ocp.studies.departures import DepartureScan, scan_departures

#: No published value: the indirect solution is the check.
REFERENCE = None
START, END = "2030-01-01", "2032-12-31"


@dataclass(frozen=True)
class DatedResult:
    """The scan, the best free-date solution (refined) and its indirect check."""

    scan: DepartureScan
    best: object
    indirect: object

    @property
    def success(self) -> bool:
        return bool(self.best.success and self.indirect.success)

    @property
    def tf_days(self) -> float | None:
        return self.best.tf_days


def setup(start: str = START, end: str = END) -> tuple[BodyTransfer, Sail]:
    """The mission (departure free in [start, end]) and the sail."""
    window = parse_date(end) - parse_date(start)
    return body_transfer("earth", "mars", start, window_days=window), Sail(a0_mm_s2=1.0, alpha_max_deg=20.0)


def main(
    plot_path: str | None = None,
    step_days: float = 10.0,
    start: str = START,
    end: str = END,
    reference_longitudes_deg: tuple[float, ...] | None = None,
) -> DatedResult:
    """Scan, solve the free date, refine, check by shooting, print, optionally draw.

    ``reference_longitudes_deg``: the departure longitudes of the orbit-to-orbit reference's
    starts (by default those of :func:`esail_ocp.solve_transfer`, 12; fewer make a quick run).
    """
    mission, sail = setup(start, end)
    reference = orbit_to_orbit(mission, sail, longitudes_deg=reference_longitudes_deg)  # None: the default starts
    scan = scan_departures(mission, sail, step_days=step_days, reference=reference)
    best = refine(solve_dated(mission, sail, reference=reference))
    indirect = solve_indirect(best)
    checked = scan.table[scan.table["indirect_status"] == "optimal"]
    print(f"{mission.name}, departure in [{start}, {end}], a0 = 1 mm/s^2, alpha_max = 20 deg")
    print(f"  orbit to orbit (no phasing): {reference.tf_days:.3f} days")
    print(
        f"  scan: {scan.table['depart_days'].nunique()} dates, {scan.table['family'].nunique()} families, "
        f"{len(checked)} points confirmed by the indirect solution"
    )
    if best.success:
        print(
            f"  best: tf = {best.tf_days:.4f} days, departs {best.mission.departure_date()}, arrives "
            f"{best.mission.arrival_date()}; re-simulated final-state error {best.verification.final_state_error:.1e}"
        )
    if indirect.success:
        rel = (indirect.tf_days - best.tf_days) / best.tf_days
        print(
            f"  indirect: tf = {indirect.tf_days:.4f} days, departs {indirect.mission.departure_date()}, relative difference {rel:.1e}"
        )
    result = DatedResult(scan, best, indirect)
    if plot_path and best.success:
        plot(result, reference.tf_days, plot_path)
    return result


def plot(result: DatedResult, reference_tf_days: float, path: str) -> None:
    """The scan and the best trajectory with both orbits."""
    from esail_ocp.plotting import plot_dated_transfer, plot_departure_scan, save_figure, subplots

    fig, axes = subplots(1, 2, (13, 5.5), "Earth to Mars, E-sail 1 mm/s^2, 20 deg")
    plot_departure_scan(result.scan.table, reference_tf_days, ax=axes[0])
    plot_dated_transfer(result.best, ax=axes[1])
    save_figure(fig, path)


if __name__ == "__main__":
    outcome = main(sys.argv[1] if len(sys.argv) > 1 else None)
    sys.exit(0 if outcome.success else 1)
